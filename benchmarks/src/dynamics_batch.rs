//! `crumble-bench dynamics-batch`: what settling fragments in batches (`Dynamics(batch:
//! K)`, one rapier world for K bodies) costs per body-step against the bodies per world,
//! and whole runs of a wide system against the kinematic rule on the same scene in the same
//! process.
//!
//! **Per body-step.** The fragments of generation 1 of a kinematic run (width 1000, mesh
//! 20) are settled onto that run's generation-1 deposit, as it stood when the generation
//! ended, in batches of K by [`Dynamics::batch`] (no commit: every batch on the same deposit,
//! so K changes nothing but the sharing of the world). Per K: CPU time per body-step (a
//! body-step being one step of one awake body) and per fragment.
//!
//! **Whole runs.** The same scene run by `Kinematic`, by `Dynamics` one fragment per world,
//! and by `Dynamics(batch: K)`: CPU seconds per disc and generation of the cycles (generation
//! 0 apart), its ratio to the kinematic rule's, and the share of batched fragments kept.

/// The report (Markdown, with the stamp).
pub fn bench(quick: bool) -> String {
    #[cfg(feature = "dynamics")]
    return crate::report::stamped(|| imp::run(quick));
    #[cfg(not(feature = "dynamics"))]
    crate::report::needs_dynamics("dynamics-batch", quick)
}

#[cfg(feature = "dynamics")]
mod imp {
    use crumble::core::rng::Rng;
    use crumble::io::output::{thread_cpu_seconds, Progress};
    use crumble::offlattice::cycles::Simulation;
    use crumble::offlattice::model::fragments;
    use crumble::offlattice::settle::dynamics::Dynamics;
    use crumble::offlattice::settle::dynamics::DynamicsParams;
    use crumble::offlattice::settle::{Fragment, Release};
    use crumble::scene::{OffLatticeScene, Scene};
    use std::fmt::Write;

    fn scene(discs: usize, width: f64, gens: u32, settling: &str) -> OffLatticeScene {
        match Scene::from_ron(&format!(
            "OffLattice(discs: {discs}, width: {width:?}, mesh: 20.0, generations: {gens}, seed: 1, settling: {settling}, output: (pictures: false))"
        )) {
            Ok(Scene::OffLattice(s)) => s,
            other => panic!("built-in scene: {other:?}"),
        }
    }

    pub fn run(quick: bool) -> String {
        let (discs, width, gens) = if quick {
            (4000, 400.0, 2)
        } else {
            (20_000, 1000.0, 3)
        };
        let t_all = std::time::Instant::now();
        let mut md = String::new();
        let _ = write!(
            md,
            "# Dynamics in batches: cost per body-step and whole runs\n\n\
Written by `crumble-bench dynamics-batch{}` (benchmarks/src/dynamics_batch.rs) in {{SECONDS}} s, one thread, release build. CPU times are the thread's own clock.\n\n",
            if quick { " --quick" } else { "" }
        );
        // Per body-step: generation 1's fragments onto the deposit they built.
        let ks = scene(discs, width, 1, "Kinematic");
        let mut progress = Progress::new("bench", 0, "discs", true);
        let (mut sim, _) = Simulation::new(&ks, &mut progress).expect("the scene runs");
        let cut = fragments::cut(&sim.deposit, ks.mesh, sim.bond_gap);
        sim.generation(1);
        let deposit = &sim.deposit;
        let mut rng = Rng::new(7, 1);
        let nfrag = if quick { 256 } else { 1024 }.min(cut.fragments.len());
        let frags: Vec<Fragment> = cut.fragments[..nfrag]
            .iter()
            .map(|d| Fragment::from_world(d.iter().copied()))
            .collect();
        let releases: Vec<Release> = frags
            .iter()
            .map(|_| Release {
                angle: rng.uniform() * std::f64::consts::TAU,
                x: rng.uniform() * width,
            })
            .collect();
        let _ = write!(
            md,
            "## Cost per body-step against bodies per world\n\n\
The first {nfrag} fragments of generation 1 of a kinematic run ({discs} discs, width {width}, mesh 20, seed 1), released at random x and angle onto the deposit of that generation, settled by `Dynamics` (μ = 0.5, the defaults) in batches of K bodies per world, every batch on the same deposit. µs per body-step: CPU time over the steps of every awake body.\n\n\
| K (bodies per world) | batches | body-steps | µs per body-step | µs per fragment |\n|---:|---:|---:|---:|---:|\n"
        );
        for k in [1usize, 2, 4, 8, 16, 32, 64, 128] {
            let mut m = Dynamics::new(DynamicsParams::DEFAULT);
            let t = thread_cpu_seconds();
            let mut body_steps = 0u64;
            let mut batches = 0;
            for (f, r) in frags.chunks(k).zip(releases.chunks(k)) {
                let out = m.batch(f, r, deposit);
                body_steps += out
                    .iter()
                    .map(|b| b.outcome.steps.sim_steps as u64)
                    .sum::<u64>();
                batches += 1;
            }
            let secs = thread_cpu_seconds() - t;
            let _ = writeln!(
                md,
                "| {k} | {batches} | {body_steps} | {:.3} | {:.0} |",
                secs / body_steps as f64 * 1e6,
                secs / nfrag as f64 * 1e6
            );
            eprintln!("bench dynamics-batch: K = {k} done");
        }
        // Whole runs.
        let _ = write!(
            md,
            "\n## Whole runs against the kinematic rule\n\n\
{discs} discs, width {width}, mesh 20, {gens} generations, seed 1, each setting one run on one thread. Cost: CPU µs per disc and generation of generations 1–{gens} (the cycles; generation 0, the sedimentation of single discs, in its own column); ratio: to the kinematic rule's. Kept: batched fragments kept of those settled speculatively (the rest were settled again).\n\n\
| settling | cycles: µs per disc and generation | ratio to Kinematic | generation 0: µs per disc | kept | bulk solid fraction, last generation |\n|---|---:|---:|---:|---:|---:|\n"
        );
        let mut kinematic = f64::NAN;
        for mu in [0.5, 0.0] {
            let mut settings = vec![
                ("Kinematic".to_string(), "Kinematic".to_string()),
                (
                    format!("Dynamics μ = {mu}"),
                    format!("Dynamics(friction: {mu:?})"),
                ),
            ];
            for k in [8, 32] {
                settings.push((
                    format!("Dynamics μ = {mu}, batch {k}"),
                    format!("Dynamics(friction: {mu:?}, batch: {k})"),
                ));
            }
            if mu == 0.0 {
                settings.remove(0);
            }
            for (name, settling) in settings {
                let sc = scene(discs, width, gens, &settling);
                let t0 = thread_cpu_seconds();
                let mut progress = Progress::new("bench", 0, "discs", true);
                let (mut sim, _) = Simulation::new(&sc, &mut progress).expect("the scene runs");
                let gen0 = thread_cpu_seconds() - t0;
                let t1 = thread_cpu_seconds();
                let mut phi = 0.0;
                for g in 1..=gens {
                    phi = sim.generation(g).0.solid_fraction_bulk;
                }
                let cycles = (thread_cpu_seconds() - t1) / (discs as f64 * gens as f64) * 1e6;
                if name == "Kinematic" {
                    kinematic = cycles;
                }
                let sp = sim.speculation;
                let kept = if sp.speculated > 0 {
                    format!("{:.2}", sp.accepted as f64 / sp.speculated as f64)
                } else {
                    "–".into()
                };
                let _ = writeln!(
                    md,
                    "| {name} | {cycles:.2} | {:.0}× | {:.1} | {kept} | {phi:.4} |",
                    cycles / kinematic,
                    gen0 / discs as f64 * 1e6,
                );
                eprintln!("bench dynamics-batch: {name} done");
            }
        }
        md.replace(
            "{SECONDS}",
            &format!("{:.0}", t_all.elapsed().as_secs_f64()),
        )
    }
}
