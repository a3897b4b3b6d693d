//! `crumble-bench dynamics-parallel`: what the speculative parallel settling of
//! `Dynamics(parallel: true)` (`offlattice::cycles::parallel`) costs and gains.
//!
//! Whole runs of two systems at μ = 0.5 (the shipped dynamics scene's, and a wider one with
//! larger fragments), each three ways in one process: the default `Dynamics` (one rapier
//! world kept between fragments) on one thread, `parallel: true` on one thread (the plain
//! sequential loop with a world per fragment: what the parallel settling must reproduce)
//! and `parallel: true` on two threads. For each: the wall and CPU time (the process's,
//! every thread's: CLOCK_PROCESS_CPUTIME_ID) of the sedimentation (generation 0, single
//! discs) and of the cycles, the speculation's counts (kept, rejected because the deposit's
//! top rose, rejected because a disc committed before lies in a column the settling
//! searched), and whether the two-thread run's packings equal the one-thread run's bit for
//! bit.

/// The report (Markdown, with the stamp).
pub fn bench(quick: bool) -> String {
    #[cfg(feature = "dynamics")]
    return crate::report::stamped(|| imp::run(quick));
    #[cfg(not(feature = "dynamics"))]
    crate::report::needs_dynamics("dynamics-parallel", quick)
}

#[cfg(feature = "dynamics")]
mod imp {
    use crumble::io::output::{process_cpu_seconds, Progress};
    use crumble::offlattice::cycles::{Simulation, Speculation};
    use crumble::scene::{OffLatticeScene, Scene};
    use std::fmt::Write;
    use std::time::Instant;

    struct System {
        discs: usize,
        width: f64,
        mesh: f64,
        generations: u32,
    }

    struct Row {
        setting: &'static str,
        threads: usize,
        wall0: f64,
        cpu0: f64,
        wall: f64,
        cpu: f64,
        fragments: usize,
        spec0: Speculation,
        spec: Speculation,
        initial: Vec<[u64; 3]>,
        last: Vec<[u64; 3]>,
    }

    fn scene(s: &System, parallel: bool) -> OffLatticeScene {
        let ron = format!(
            "OffLattice(discs: {}, width: {:?}, mesh: {:?}, generations: {}, seed: 1, settling: Dynamics(friction: 0.5, parallel: {parallel}))",
            s.discs, s.width, s.mesh, s.generations
        );
        match Scene::from_ron(&ron) {
            Ok(Scene::OffLattice(s)) => s,
            other => panic!("built-in scene: {other:?}"),
        }
    }

    fn one(s: &System, setting: &'static str, parallel: bool, threads: usize) -> Row {
        let scene = scene(s, parallel);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        pool.install(|| {
            let (w, c) = (Instant::now(), process_cpu_seconds());
            let mut progress = Progress::new("bench", 0, "discs", true);
            let (mut sim, _) = Simulation::new(&scene, &mut progress).expect("built-in scene");
            let (wall0, cpu0) = (w.elapsed().as_secs_f64(), process_cpu_seconds() - c);
            let spec0 = sim.speculation;
            let initial = sim.deposit.bits();
            let (w, c) = (Instant::now(), process_cpu_seconds());
            let mut fragments = 0;
            for g in 1..=s.generations {
                fragments += sim.generation(g).0.fragments;
            }
            let (wall, cpu) = (w.elapsed().as_secs_f64(), process_cpu_seconds() - c);
            // The cycles' own counts: the simulation's sum less the sedimentation's.
            let spec = sim.speculation.since(&spec0);
            Row {
                setting,
                threads,
                wall0,
                cpu0,
                wall,
                cpu,
                fragments,
                spec0,
                spec,
                initial,
                last: sim.deposit.bits(),
            }
        })
    }

    fn counts(s: &Speculation) -> String {
        if s.speculated == 0 {
            return "— | — | — | —".into();
        }
        let share = |k: u64| 100.0 * k as f64 / s.speculated as f64;
        format!(
            "{} | {:.0} % | {:.0} % | {:.0} %",
            s.speculated,
            share(s.accepted),
            share(s.rejected_top),
            share(s.rejected_columns)
        )
    }

    pub fn run(quick: bool) -> String {
        let t0 = Instant::now();
        let systems = if quick {
            vec![
                System {
                    discs: 400,
                    width: 40.0,
                    mesh: 10.0,
                    generations: 1,
                },
                System {
                    discs: 800,
                    width: 80.0,
                    mesh: 20.0,
                    generations: 1,
                },
            ]
        } else {
            vec![
                System {
                    discs: 1200,
                    width: 60.0,
                    mesh: 10.0,
                    generations: 3,
                },
                System {
                    discs: 4000,
                    width: 160.0,
                    mesh: 20.0,
                    generations: 2,
                },
            ]
        };
        let mut table = String::new();
        let mut ratios = String::new();
        for s in &systems {
            let rows = [
                one(s, "default (world kept)", false, 1),
                one(s, "parallel: true", true, 1),
                one(s, "parallel: true", true, 2),
            ];
            let same = rows[2].initial == rows[1].initial && rows[2].last == rows[1].last;
            let sys = format!(
                "{} discs, width {}, mesh {}, {} generations",
                s.discs, s.width, s.mesh, s.generations
            );
            for r in &rows {
                let _ = writeln!(
                    table,
                    "| {sys} | {} | {} | {:.2} | {:.2} | {} | {:.2} | {:.2} | {} | {} | {} |",
                    r.setting,
                    r.threads,
                    r.wall0,
                    r.cpu0,
                    counts(&r.spec0),
                    r.wall,
                    r.cpu,
                    r.fragments,
                    counts(&r.spec),
                    if r.threads == 2 {
                        if same {
                            "yes"
                        } else {
                            "**NO**"
                        }
                    } else {
                        "—"
                    }
                );
            }
            let (d, p1, p2) = (&rows[0], &rows[1], &rows[2]);
            // The elapsed time on two free cores: what is not settling (run serially) plus
            // the slowest lane of each batch.
            let free = |cpu: f64, sp: &Speculation| cpu - sp.lane_seconds + sp.critical_seconds;
            let _ = writeln!(
                ratios,
                "| {sys} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
                p1.cpu0 / d.cpu0,
                p1.cpu / d.cpu,
                p2.wall0 / p1.wall0,
                p2.cpu0 / p1.cpu0,
                free(p2.cpu0, &p2.spec0) / p1.cpu0,
                p2.wall / p1.wall,
                p2.cpu / p1.cpu,
                free(p2.cpu, &p2.spec) / p1.cpu,
            );
        }
        let mut md = String::new();
        let _ = writeln!(
            md,
            "# Rigid-body dynamics settled in parallel: speculation kept and rejected\n\n\
Written by `crumble-bench dynamics-parallel{}` (benchmarks/src/dynamics_parallel.rs) in {:.0} s. Release build. \
The machine was shared with other jobs (see the stamp's load): wall times are the least reliable figures here; \
CPU times (the process's, every thread's: CLOCK_PROCESS_CPUTIME_ID) do not count the time a thread waited for a core, \
and the ratios are of runs in this one process.\n\n\
Each system is run three ways at μ = 0.5, seed 1: the default `Dynamics` (one rapier world kept between fragments) on one thread; \
`Dynamics(parallel: true)` on one thread (the plain sequential loop with a world of its own per fragment: \
the result the parallel settling must reproduce); and `parallel: true` on two threads (batches of two fragments, \
the second settled speculatively on the deposit without the first, kept only if the deposit's top is unchanged and \
no disc of the first lies in a column its searches visited, else settled again in the next batch; it is stopped as \
soon as the first is done if the first raised the top, or as soon as one of its searches visits a column of one of \
the first's discs). \
**spec.** = fragments settled speculatively; **kept**, **top**, **columns** = their shares kept, rejected because the \
fragment before raised the deposit's top (its release height, hence its fall, moves), rejected because the fragment \
before lies in its columns. **same** = the two-thread run's sedimented and final packings equal the one-thread run's \
bit for bit.\n",
            if quick { " --quick" } else { "" },
            t0.elapsed().as_secs_f64()
        );
        let _ = writeln!(
            md,
            "| system | setting | threads | gen. 0 wall s | gen. 0 CPU s | gen. 0 spec. | kept | top | columns | cycles wall s | cycles CPU s | fragments | spec. | kept | top | columns | same |\n\
|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n{table}"
        );
        let _ = writeln!(
            md,
            "## Ratios\n\n\
**world per fragment / world kept**: CPU time of `parallel: true` on one thread over the default's (the price of \
giving up the kept world, which the exactness of the speculation needs). **2 threads / 1 thread**: `parallel: true` \
on two threads over one (wall: < 1 is a gain in elapsed time, if the machine had a core free; CPU: > 1 is the work \
thrown away with the rejected speculations, and the threads' overhead). **2 free cores** = the elapsed time the \
two-thread run would take with a core free for each thread, over the one-thread run's CPU time: the two-thread run's \
CPU time less its lanes' settling CPU time (the serial rest), plus the sum over the batches of the slower lane's CPU \
time, a speculation stopped under way counted until it stopped (each lane timed on its own thread's clock). It is \
the figure the machine's load cancels out of, as far as the threads do not slow each other down (shared caches and \
memory bandwidth are not counted) and the loaded machine did not stop a speculation later than two free cores would \
have (it is stopped when the first lane ends: its CPU time until then is about the first lane's, loaded or not).\n\n\
| system | world per fragment / kept: gen. 0 CPU | cycles CPU | 2 / 1 threads: gen. 0 wall | gen. 0 CPU | gen. 0 on 2 free cores | cycles wall | cycles CPU | cycles on 2 free cores |\n\
|---|---:|---:|---:|---:|---:|---:|---:|---:|\n{ratios}"
        );
        md
    }
}
