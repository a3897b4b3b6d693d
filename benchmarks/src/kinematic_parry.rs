//! `crumble-bench kinematic-parry`: the kinematic rule with crumble's closed forms
//! (`Kinematic`), with parry2d-f64 doing the fall and the contacts (`KinematicParry`), and
//! with parry's rotational cast for the pivot turn (`KinematicParryNonlinearPivot`), side
//! by side on the same fragments.
//!
//! A kinematic run of a small scene is taken to generation `warm`; then, for each of the
//! next generations, every fragment of the cut is released from the same pose (the run's
//! own random numbers) onto the same deposit (the kinematic one, grown fragment by fragment)
//! and settled by each method in turn: the cost per fragment is the wall time of each
//! method's `settle` on identical inputs, and the outcomes are compared per fragment
//! (rest kind, largest disc position difference against `Kinematic`, the method's own
//! violation count). The nonlinear cast is also measured on the closed form's own turns
//! (a `KinematicParry` whose every pivot turn is solved by both, moving by the closed form):
//! how often it misses a contact the closed form finds within the turn, reports it later or
//! earlier. Last, the same scene is run to the end by `Kinematic` and by `KinematicParry`
//! (each its own packing), to show how far whole runs part. Single-threaded; wall times
//! depend on the machine's load.

use crumble::core::rng::Rng;
use crumble::io::output::Progress;
use crumble::offlattice::cycles::Simulation;
use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::model::fragments;
use crumble::offlattice::settle::kinematic::{pivot_sweep, Settler};
use crumble::offlattice::settle::kinematic_parry::{
    KinematicParry, ParryGeometry, PivotObserver, PivotTurn, NONLINEAR_ANGLE_TOL,
};
use crumble::offlattice::settle::{Fragment, Release, Rest, SettlingMethod};
use crumble::scene::{OffLatticeScene, Scene};
use std::fmt::Write;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How a pivot turn's first contact by parry's rotational cast compared with the closed
/// form, over the turns a [`Shadow`] watched.
#[derive(Clone, Copy, Debug, Default)]
struct NonlinearStats {
    /// Pivot turns solved.
    turns: u64,
    /// Turns whose closed-form first contact lies within the turn (≤ its limit).
    closed_contacts: u64,
    /// Of those, turns where the cast found no contact within the turn.
    missed: u64,
    /// Of those, turns where the cast found a contact later than the closed form.
    later: u64,
    /// Turns where the cast found a contact earlier than the closed form (within the turn).
    earlier: u64,
    /// Of the closed form's contacts, those pressed at once (turning angle 0), and how many
    /// of these the cast did not report at 0.
    closed_blocked: u64,
    missed_blocked: u64,
    /// Seconds in the closed-form sweep and in the rotational casts.
    closed_secs: f64,
    cast_secs: f64,
}

/// Solves each pivot turn a `KinematicParry` makes by the solver the method did not use
/// (the rotational cast for the closed-form method, the closed form for the
/// `KinematicParryNonlinearPivot` one) and tallies how the two compare; the method still
/// moves by its own answer. For the nonlinear method its answer is the cast as it moves by
/// it: a cast within `NONLINEAR_ANGLE_TOL` of the start counts as 0.
struct Shadow(Arc<Mutex<NonlinearStats>>);

impl PivotObserver for Shadow {
    fn pivot_turn(&mut self, g: &ParryGeometry, t: &PivotTurn<'_>, answer: f64, secs: f64) {
        let t0 = Instant::now();
        let (closed, cast, closed_secs, cast_secs) = if g.nonlinear_pivot {
            let closed = pivot_sweep(t.world, t.pivot, t.sense, t.limit, t.deposit);
            (closed, answer, t0.elapsed().as_secs_f64(), secs)
        } else {
            let cast = g.nonlinear_pivot_contact(t.world, t.pivot, t.sense, t.limit, t.deposit);
            (answer, cast, secs, t0.elapsed().as_secs_f64())
        };
        let mut st = self.0.lock().expect("the stats' lock");
        st.closed_secs += closed_secs;
        st.cast_secs += cast_secs;
        st.turns += 1;
        let cast_in = cast <= t.limit;
        if closed <= t.limit {
            st.closed_contacts += 1;
            if closed == 0.0 {
                st.closed_blocked += 1;
                st.missed_blocked += (cast > NONLINEAR_ANGLE_TOL) as u64;
            }
            if !cast_in {
                st.missed += 1;
            } else if cast > closed + NONLINEAR_ANGLE_TOL {
                st.later += 1;
            }
        }
        if cast_in && cast < closed - NONLINEAR_ANGLE_TOL {
            st.earlier += 1;
        }
    }
}

/// A `KinematicParry` (nonlinear pivot or not) watched by a [`Shadow`], and its tally.
fn shadowed(max_pivot_steps: u32, nonlinear: bool) -> (KinematicParry, Arc<Mutex<NonlinearStats>>) {
    let mut m = KinematicParry::new(Settler::new(max_pivot_steps), nonlinear);
    let stats = Arc::new(Mutex::new(NonlinearStats::default()));
    m.geometry.observe(Box::new(Shadow(stats.clone())));
    (m, stats)
}

#[derive(Default)]
struct Tally {
    time: Duration,
    fragments: u64,
    discs: u64,
    pivots: u64,
    same_rest: u64,
    /// Fragments whose discs end more than 1e-9 from Kinematic's.
    moved: u64,
    worst: f64,
    violations: u64,
    jammed: u64,
    hanging: u64,
    frozen: u64,
}

pub fn kinematic_parry(quick: bool) -> String {
    let stamp = crumble::io::output::Stamp::start();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("thread pool");
    stamp.stamp(&one.install(|| run(quick)))
}

/// The methods compared, in the order each fragment is settled by them (the first is the
/// reference the others are compared with).
const NAMES: [&str; 3] = [
    "Kinematic",
    "KinematicParry",
    "KinematicParryNonlinearPivot",
];

/// The benchmark's scene: its size, the generations of warm-up and those measured.
struct Sizes {
    discs: usize,
    width: f64,
    warm: u32,
    measured: u32,
}

impl Sizes {
    fn new(quick: bool) -> Self {
        let (discs, width, warm, measured) = if quick {
            (1500, 60.0, 2, 1)
        } else {
            (4000, 100.0, 4, 3)
        };
        Sizes {
            discs,
            width,
            warm,
            measured,
        }
    }

    /// The scene, as RON (the whole runs change its settling).
    fn ron(&self) -> String {
        format!(
            "OffLattice(discs: {}, width: {:.1}, mesh: 10.0, generations: {}, seed: 1)",
            self.discs,
            self.width,
            self.warm + self.measured
        )
    }
}

fn run(quick: bool) -> String {
    let sizes = Sizes::new(quick);
    let ron = sizes.ron();
    let scene: OffLatticeScene = match Scene::from_ron(&ron) {
        Ok(Scene::OffLattice(s)) => s,
        _ => unreachable!("the benchmark scene is valid"),
    };
    let m = measure(&scene, sizes.warm, sizes.measured);
    let mut out = String::new();
    header(&mut out, quick, &sizes);
    methods_table(&mut out, &m.tally);
    cast_table(&mut out, &m.shadow, &m.own);
    let _ = writeln!(out, "\n{}", whole_runs(&ron, sizes.warm + sizes.measured));
    out
}

/// What the measured generations gave: each method's tally (in the order of [`NAMES`]),
/// and how the rotational cast compared with the closed form on the closed form's own
/// turns (`shadow`) and on the nonlinear method's (`own`).
struct Measured {
    tally: [Tally; 3],
    shadow: NonlinearStats,
    own: NonlinearStats,
}

/// Runs `scene` by `Kinematic` to generation `warm`, then, for each of the `measured`
/// generations after it, settles every fragment of the cut by each method (and by the
/// shadowed `KinematicParry`) from the same release onto the same deposit, grown by
/// `Kinematic`'s rests.
fn measure(scene: &OffLatticeScene, warm: u32, measured: u32) -> Measured {
    let mut progress = Progress::new("kinematic-parry bench", 0, "discs", true);
    let (mut sim, _) = Simulation::new(scene, &mut progress).expect("scene runs");
    for g in 1..=warm {
        sim.generation(g);
    }
    let mut kin = Settler::new(scene.max_pivot_steps);
    let mut par = KinematicParry::new(Settler::new(scene.max_pivot_steps), false);
    let (mut non, non_stats) = shadowed(scene.max_pivot_steps, true);
    let (mut shadow, shadow_stats) = shadowed(scene.max_pivot_steps, false);
    let mut tally: [Tally; 3] = Default::default();
    for g in warm + 1..=warm + measured {
        let cut = fragments::cut(&sim.deposit, scene.mesh, sim.bond_gap);
        let mut rng = Rng::new(scene.seed, g as u64);
        let mut dep = Deposit::with_capacity(scene.width, sim.rmax, sim.deposit.len());
        for discs in &cut.fragments {
            let frag = Fragment::from_world(discs.iter().copied());
            let angle = rng.uniform() * std::f64::consts::TAU;
            let x = rng.uniform() * scene.width;
            let rel = Release { x, angle };
            let methods: [&mut dyn SettlingMethod; 3] = [&mut kin, &mut par, &mut non];
            let reference = settle_each(methods, &frag, rel, &dep, &mut tally);
            shadow.settle(&frag, rel, &dep);
            for &(x, y, r) in &reference {
                dep.insert(x, y, r);
            }
        }
        sim.generation(g);
    }
    let shadow = *shadow_stats.lock().expect("the stats' lock");
    let own = *non_stats.lock().expect("the stats' lock");
    Measured { tally, shadow, own }
}

/// Settles `frag` by each of `methods` in turn from `rel` onto `dep`, each timed and
/// compared with the first's rest into its tally; returns the first's discs (the
/// reference, which the deposit grows by).
fn settle_each(
    methods: [&mut dyn SettlingMethod; 3],
    frag: &Fragment,
    rel: Release,
    dep: &Deposit,
    tally: &mut [Tally; 3],
) -> Vec<(f64, f64, f64)> {
    let mut reference: Vec<(f64, f64, f64)> = Vec::new();
    let mut ref_rest = Rest::Stable;
    for (k, m) in methods.into_iter().enumerate() {
        let t0 = Instant::now();
        let out = m.settle(frag, rel, dep);
        let t = &mut tally[k];
        t.time += t0.elapsed();
        t.fragments += 1;
        t.discs += frag.len() as u64;
        t.pivots += out.steps.pivots as u64;
        t.violations += out.steps.violations as u64;
        t.jammed += (out.rest == Rest::Jammed) as u64;
        t.hanging += (out.rest == Rest::Hanging) as u64;
        t.frozen += (out.rest == Rest::Frozen) as u64;
        if k == 0 {
            reference = m.world().to_vec();
            ref_rest = out.rest;
        }
        let d = reference
            .iter()
            .zip(m.world())
            .map(|(p, q)| (p.0 - q.0).abs().max((p.1 - q.1).abs()))
            .fold(0.0f64, f64::max);
        t.worst = t.worst.max(d);
        t.moved += (d > 1e-9) as u64;
        t.same_rest += (out.rest == ref_rest) as u64;
    }
    reference
}

/// The report's title and what was measured on what.
fn header(out: &mut String, quick: bool, sizes: &Sizes) {
    let Sizes {
        discs,
        width,
        warm,
        measured,
    } = *sizes;
    let _ = writeln!(
        out,
        "# Kinematic rule: closed forms against parry2d-f64\n\n\
         Written by `crumble-bench kinematic-parry{}` (benchmarks/src/kinematic_parry.rs).\n\
         Scene: {discs} discs, width {width}, mesh 10, seed 1, radii Gaussian (mean 1, 10 % sd);\n\
         a kinematic run to generation {warm}, then generations {}–{} measured: every fragment\n\
         released from the same pose onto the same (kinematic) deposit and settled by each\n\
         method. One thread, release build; wall times taken under the load the stamp\n\
         above gives: where it is high, compare the ratios, not the absolute figures.\n",
        if quick { " --quick" } else { "" },
        warm + 1,
        warm + measured
    );
}

/// The methods' table (cost and outcomes against Kinematic's) and their cost ratios.
fn methods_table(out: &mut String, tally: &[Tally; 3]) {
    let _ = writeln!(
        out,
        "| method | fragments | µs per fragment | µs per disc | pivot steps per fragment | rest kind as Kinematic | fragments moved > 1e-9 from Kinematic | largest position difference | jammed | hanging | frozen | violations |\n|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for (name, t) in NAMES.iter().zip(tally) {
        let _ = writeln!(
            out,
            "| {name} | {} | {:.1} | {:.2} | {:.2} | {} | {} | {:.1e} | {} | {} | {} | {} |",
            t.fragments,
            t.time.as_secs_f64() * 1e6 / t.fragments as f64,
            t.time.as_secs_f64() * 1e6 / t.discs as f64,
            t.pivots as f64 / t.fragments as f64,
            t.same_rest,
            t.moved,
            t.worst,
            t.jammed,
            t.hanging,
            t.frozen,
            t.violations
        );
    }
    let base = tally[0].time.as_secs_f64();
    let _ = writeln!(
        out,
        "\nCost ratio against Kinematic: KinematicParry {:.1}×, KinematicParryNonlinearPivot {:.0}×.\n",
        tally[1].time.as_secs_f64() / base,
        tally[2].time.as_secs_f64() / base
    );
}

/// The section on parry's rotational cast: how its first contacts compare with the closed
/// form's on the closed form's own turns (`shadow`) and on the nonlinear method's (`own`),
/// and what a turn costs by each.
fn cast_table(out: &mut String, shadow: &NonlinearStats, own: &NonlinearStats) {
    let _ = writeln!(
        out,
        "## parry's rotational cast for the pivot turn\n\n\
         Each pivot turn's first contact solved by the closed form (law of cosines over the\n\
         windowed sweep) and by parry's `cast_shapes_nonlinear` (each fragment ball turning\n\
         about the pivot against the deposit's composite shape and the floor). *Missed*: the\n\
         closed form finds a contact within the turn, the cast none; *later* / *earlier*: the\n\
         cast's contact more than {:.0e} rad after / before the closed form's. Shadow: on the\n\
         closed form's own turns (the fragment moves by the closed form); own turns: the\n\
         `KinematicParryNonlinearPivot` method, which moves by the cast.\n\n\
         | run | turns solved | closed-form contacts within the turn | missed | later | earlier | closed form blocked at once | of those, cast not at 0 |\n|---|---|---|---|---|---|---|---|",
        NONLINEAR_ANGLE_TOL
    );
    let _ = writeln!(out, "| shadow (closed form's turns) {}", cast_row(shadow));
    let _ = writeln!(out, "| own turns {}", cast_row(own));
    let turns = shadow.turns.max(1) as f64;
    let _ = writeln!(
        out,
        "\nCost per pivot turn (shadow): closed form {:.2} µs, rotational cast {:.0} µs.",
        shadow.closed_secs * 1e6 / turns,
        shadow.cast_secs * 1e6 / turns
    );
}

/// The cells of one row of the cast's table after its name.
fn cast_row(s: &NonlinearStats) -> String {
    let pct = |a: u64, b: u64| 100.0 * a as f64 / b.max(1) as f64;
    format!(
        "| {} | {} | {} ({:.1} %) | {} ({:.1} %) | {} ({:.1} %) | {} | {} ({:.1} %) |",
        s.turns,
        s.closed_contacts,
        s.missed,
        pct(s.missed, s.closed_contacts),
        s.later,
        pct(s.later, s.closed_contacts),
        s.earlier,
        pct(s.earlier, s.turns),
        s.closed_blocked,
        s.missed_blocked,
        pct(s.missed_blocked, s.closed_blocked)
    )
}

/// Largest distance from a disc of `a` to the nearest disc of `b` (x periodic): the two
/// packings compared as sets of discs (their order differs where equal heights tie).
fn set_distance(a: &[crumble::offlattice::model::deposit::Disc], b: &Deposit) -> f64 {
    let mut worst = 0.0f64;
    for p in a {
        let mut best = f64::INFINITY;
        b.for_each_near(p.x, p.y, 2.0 * b.rmax(), |_, x, q| {
            best = best.min((p.x - x).abs().max((p.y - q.y).abs()));
        });
        worst = worst.max(best);
    }
    worst
}

/// The same scene run to the end by `Kinematic` and by `KinematicParry`: wall time of the
/// sedimentation and of the cycles, and how far the packings part, generation by
/// generation.
fn whole_runs(ron: &str, generations: u32) -> String {
    let mut sims = Vec::new();
    let mut seconds = Vec::new();
    let mut snaps: Vec<Vec<Vec<crumble::offlattice::model::deposit::Disc>>> = Vec::new();
    for settling in ["Kinematic", "KinematicParry"] {
        let text = ron.replacen("seed: 1", &format!("seed: 1, settling: {settling}"), 1);
        let scene: OffLatticeScene = match Scene::from_ron(&text) {
            Ok(Scene::OffLattice(s)) => s,
            _ => unreachable!("the benchmark scene is valid"),
        };
        let mut progress = Progress::new("kinematic-parry bench", 0, "discs", true);
        let (sim, st) = Simulation::new(&scene, &mut progress).expect("scene runs");
        seconds.push(vec![st.seconds]);
        snaps.push(vec![sim.deposit.discs().to_vec()]);
        sims.push((sim, vec![st]));
    }
    for g in 1..=generations {
        for (k, (sim, stats)) in sims.iter_mut().enumerate() {
            let (st, _) = sim.generation(g);
            seconds[k].push(st.seconds);
            snaps[k].push(sim.deposit.discs().to_vec());
            stats.push(st);
        }
    }
    let mut out = String::new();
    let n = sims[0].0.deposit.len() as f64;
    let _ = writeln!(
        out,
        "## Whole runs\n\n\
         The same scene run by each method from the start (its own packing at every step).\n\
         Sedimentation: Kinematic {:.2} µs per disc, KinematicParry {:.2} µs per disc; cycles:\n\
         Kinematic {:.2} µs, KinematicParry {:.2} µs per disc per generation.\n\
         The packings part as the rule amplifies the geometries' rounding (~1e-14): a contact\n\
         met at a shallow angle moves by δ / sin α, until a decision of the rule (a bond of the\n\
         cut within CONTACT_TOL, a pivot or rest kind) flips.\n\n\
         | generation | solid fraction, Kinematic | solid fraction, KinematicParry | fragments (K / KP) | jammed (K / KP) | largest distance between the packings (as sets) |\n|---|---|---|---|---|---|",
        seconds[0][0] * 1e6 / n,
        seconds[1][0] * 1e6 / n,
        seconds[0][1..].iter().sum::<f64>() * 1e6 / (n * generations as f64),
        seconds[1][1..].iter().sum::<f64>() * 1e6 / (n * generations as f64),
    );
    let (a, b) = (&snaps[0], &snaps[1]);
    for g in 0..=generations as usize {
        let mut dep = Deposit::new(sims[1].0.scene.width, sims[1].0.rmax);
        for d in &b[g] {
            dep.insert(d.x, d.y, d.r);
        }
        let (sa, sb) = (&sims[0].1[g], &sims[1].1[g]);
        let dist = if a[g].len() == b[g].len() {
            set_distance(&a[g], &dep)
        } else {
            f64::INFINITY
        };
        let _ = writeln!(
            out,
            "| {g} | {:.4} | {:.4} | {} / {} | {} / {} | {} |",
            sa.solid_fraction_bulk,
            sb.solid_fraction_bulk,
            sa.fragments,
            sb.fragments,
            sa.rests.jammed,
            sb.rests.jammed,
            if dist.is_finite() {
                format!("{dist:.1e}")
            } else {
                "parted (a disc with no counterpart within 2 r_max)".to_string()
            }
        );
    }
    out
}
