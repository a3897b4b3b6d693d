//! `crumble-bench off-lattice`: speed and memory of the off-lattice model.
//!
//! For N = 10^5 (width 400) and 10^6 (width 4000), mesh 20 (so both have the same height
//! and their costs per disc can be compared), it reports the sedimentation rate of the
//! initial packing, the cost of the cycles in µs per disc per generation (mean of the
//! last generations run, once the packing has loosened), and the peak resident memory in
//! bytes per disc. It also times the fall of fragments by parry's shape cast against the
//! closed-form fall crumble uses, on the same deposit. Single-threaded figures: the
//! settling is sequential; only the fragmentation uses rayon.

use crumble::core::rng::Rng;
use crumble::io::output::{peak_rss_bytes, Progress};
use crumble::offlattice::cycles::Simulation;
use crumble::offlattice::model::deposit::Deposit;
use crumble::scene::{OffLatticeScene, Scene};
use std::fmt::Write;
use std::time::Instant;

struct Case {
    discs: usize,
    width: f64,
    generations: u32,
    measured: u32,
}

pub fn offlattice(quick: bool) -> String {
    let stamp = crumble::io::output::Stamp::start();
    // The targets are for one core: everything but the last column runs in a pool of one
    // thread; the last column times a few more generations with two.
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("thread pool");
    stamp.stamp(&one.install(|| offlattice_one_thread(quick)))
}

fn offlattice_one_thread(quick: bool) -> String {
    let cases = if quick {
        vec![Case {
            discs: 20_000,
            width: 80.0,
            generations: 6,
            measured: 3,
        }]
    } else {
        vec![
            Case {
                discs: 100_000,
                width: 400.0,
                generations: 30,
                measured: 5,
            },
            Case {
                discs: 1_000_000,
                width: 4000.0,
                generations: 30,
                measured: 5,
            },
        ]
    };
    let mut out = String::new();
    let base = peak_rss_bytes().unwrap_or(0);
    writeln!(
        out,
        "# crumble-bench off-lattice{}\n",
        if quick { " --quick" } else { "" }
    )
    .unwrap();
    writeln!(out, "Command: `cargo run --release -p crumble-bench -- off-lattice{}`. One thread (a rayon pool of 1) for everything but the last column, which times 5 more generations with 2 threads (the cut runs in parallel; the settling is sequential by nature).\n", if quick { " --quick" } else { "" }).unwrap();
    writeln!(out, "Targets: sedimentation >= 750,000 discs/s; cycles <= 1 µs per disc per generation; <= 300 bytes per disc; cost per disc within 1.5x between 10^5 and 10^6.\n").unwrap();
    writeln!(out, "| discs | width | mesh | sedimentation (discs/s, best of 3) | generations run | cycles (µs/disc/generation, mean of last {}) | solid fraction (last) | fragments (last) | jammed+frozen (last) | of which hooked | peak RSS (bytes/disc) | cycles, 2 threads (µs/disc/generation) |", cases[0].measured).unwrap();
    writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|---|").unwrap();
    let mut costs = Vec::new();
    for c in &cases {
        let scene = Scene::from_ron(&format!(
            "OffLattice(discs: {}, width: {:.1}, mesh: 20.0, generations: {}, seed: 1, output: (pictures: false))",
            c.discs, c.width, c.generations
        ))
        .expect("bench scene");
        let Scene::OffLattice(s) = scene else {
            unreachable!()
        };
        // Sedimentation: the best of three runs (the machine's timing noise is about 10 %).
        let mut best = f64::INFINITY;
        let mut kept = None;
        for _ in 0..3 {
            drop(kept.take()); // one packing alive at a time: the memory figure stays honest
            let mut progress = Progress::new("bench sedimentation", c.discs as u64, "discs", true);
            let t = Instant::now();
            let (sim, _) = Simulation::new(&s, &mut progress).expect("bench packing");
            best = best.min(t.elapsed().as_secs_f64());
            kept = Some(sim);
        }
        let mut sim = kept.unwrap();
        let sed = c.discs as f64 / best;
        let mut per_gen = Vec::new();
        let mut last = None;
        for g in 1..=c.generations {
            let (st, _) = sim.generation(g);
            per_gen.push(st.seconds * 1e6 / c.discs as f64);
            crumble::io::output::say(&format!(
                "bench N={}: generation {g}: {:.3} µs/disc, solid fraction {:.4}",
                c.discs,
                per_gen[per_gen.len() - 1],
                st.solid_fraction_bulk
            ));
            last = Some(st);
        }
        let m = c.measured as usize;
        let cost = per_gen[per_gen.len() - m..].iter().sum::<f64>() / m as f64;
        costs.push(cost);
        let peak = peak_rss_bytes().unwrap_or(0);
        let last = last.unwrap();
        let two = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .expect("thread pool");
        let two_threads = two.install(|| {
            (1..=5)
                .map(|k| sim.generation(c.generations + k).0.seconds * 1e6 / c.discs as f64)
                .sum::<f64>()
                / 5.0
        });
        writeln!(
            out,
            "| {} | {} | 20 | {:.0} | {} | {:.3} | {:.4} | {} | {} | {} | {:.0} | {:.3} |",
            c.discs,
            c.width,
            sed,
            c.generations,
            cost,
            last.solid_fraction_bulk,
            last.fragments,
            last.rests.frozen + last.rests.jammed,
            last.rests.jammed_hooked,
            peak.saturating_sub(base) as f64 / c.discs as f64,
            two_threads
        )
        .unwrap();
        drop(sim);
    }
    if costs.len() == 2 {
        writeln!(
            out,
            "\nCost per disc, 10^6 over 10^5: {:.2}x.",
            costs[1] / costs[0]
        )
        .unwrap();
    }
    writeln!(out, "\nPeak RSS is the process high-water mark (VmHWM) less its value at the start ({:.1} MB), divided by N; the 10^6 row includes the 10^5 run's freed memory only where the allocator kept it.", base as f64 / 1e6).unwrap();
    out.push_str(&fall_parry_vs_closed_form(if quick {
        2_000
    } else {
        100_000
    }));
    out
}

/// Time the fall of 10-disc fragments onto a sedimented deposit: parry's shape cast of the
/// fragment compound against a compound of the deposit, and the closed form.
fn fall_parry_vs_closed_form(n: usize) -> String {
    use parry2d_f64::math::{Pose, Vector};
    use parry2d_f64::query::{cast_shapes, ShapeCastOptions};
    use parry2d_f64::shape::{Ball, Compound, SharedShape};
    let width = (n as f64 / 250.0).max(40.0);
    let scene: OffLatticeScene = match Scene::from_ron(&format!(
        "OffLattice(discs: {n}, width: {width:.1}, mesh: 20.0, generations: 0, seed: 3)"
    ))
    .unwrap()
    {
        Scene::OffLattice(s) => s,
        _ => unreachable!(),
    };
    let mut progress = Progress::new("", n as u64, "discs", true);
    let (sim, _) = Simulation::new(&scene, &mut progress).unwrap();
    let dep: &Deposit = &sim.deposit;
    // The deposit as one parry compound (periodic images are left out: drops keep clear of
    // the sides), and a floor.
    let mut shapes: Vec<(Pose, SharedShape)> = dep
        .discs()
        .iter()
        .map(|d| {
            (
                Pose::translation(d.x, d.y),
                SharedShape::new(Ball::new(d.r)),
            )
        })
        .collect();
    shapes.push((
        Pose::translation(width / 2.0, -50.0),
        SharedShape::cuboid(width, 50.0),
    ));
    let t = Instant::now();
    let deposit_shape = Compound::new(shapes);
    let build = t.elapsed().as_secs_f64();
    let mut rng = Rng::new(9, 0);
    let drops = 2000;
    let frags: Vec<Vec<(f64, f64, f64)>> = (0..drops)
        .map(|_| {
            let x0 = 10.0 + rng.uniform() * (width - 20.0);
            let y0 = dep.top() + 5.0;
            (0..10)
                .map(|k| {
                    (
                        x0 + 2.0 * (k % 4) as f64 - 3.0,
                        y0 + 2.0 * (k / 4) as f64,
                        1.0,
                    )
                })
                .collect()
        })
        .collect();
    let t = Instant::now();
    let mut sum_closed = 0.0;
    for f in &frags {
        sum_closed += f
            .iter()
            .map(|&(x, y, r)| dep.fall_distance(x, y, r))
            .fold(f64::INFINITY, f64::min);
    }
    let closed = t.elapsed().as_secs_f64() / drops as f64;
    let compounds: Vec<Compound> = frags
        .iter()
        .map(|f| {
            Compound::new(
                f.iter()
                    .map(|&(x, y, r)| (Pose::translation(x, y), SharedShape::new(Ball::new(r))))
                    .collect(),
            )
        })
        .collect();
    let opts = ShapeCastOptions {
        max_time_of_impact: f64::MAX,
        target_distance: 0.0,
        stop_at_penetration: false,
        compute_impact_geometry_on_penetration: true,
    };
    let t = Instant::now();
    let mut sum_parry = 0.0;
    for c in &compounds {
        let hit = cast_shapes(
            &Pose::IDENTITY,
            Vector::new(0.0, -1.0),
            c,
            &Pose::IDENTITY,
            Vector::ZERO,
            &deposit_shape,
            opts,
        )
        .unwrap()
        .expect("a drop always lands");
        sum_parry += hit.time_of_impact;
    }
    let parry = t.elapsed().as_secs_f64() / drops as f64;
    format!(
        "\n## Fall: parry shape cast vs closed form\n\n{drops} drops of a 10-disc fragment onto {n} sedimented discs (width {width}).\n\n| method | µs per fragment fall | mean fall distance |\n|---|---|---|\n| parry `cast_shapes` (fragment Compound vs deposit Compound + floor cuboid; building the deposit Compound: {:.1} ms, not counted) | {:.2} | {:.9} |\n| closed form over the deposit grid (`Deposit::fall_distance`) | {:.2} | {:.9} |\n",
        build * 1e3,
        parry * 1e6,
        sum_parry / drops as f64,
        closed * 1e6,
        sum_closed / drops as f64
    )
}
