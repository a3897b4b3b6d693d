//! `crumble-bench dynamics`: where the rigid-body dynamics' time goes, in the plain method
//! (stepped free fall, a world per fragment, rapier's sleep) and with each of the default's
//! speed-ups added (ballistic start, world kept, equilibrium gate, shorter sleep, compound
//! collider), on the same fragments in one process, and how often its rests are static
//! equilibria at their own friction.
//!
//! **Per fragment.** A kinematic run of the shipped dynamics scene's system
//! (`scenes/dynamics_small.ron`: 1,200 discs, width 60, mesh 10, seed 1) is taken to
//! generation `warm`; the fragments of the next generation are released from the run's own
//! poses onto the same (kinematic) deposit, grown fragment by fragment, and settled by
//! `Kinematic` and by each dynamics setting in turn, at μ = 0.5 and μ = 0: the plain dynamics
//! (stepped free fall, a world built per fragment, no equilibrium gate, sleep after 0.5 s),
//! then each speed-up added on its own, then the default. For each
//! setting: the cost per fragment and its ratio to the kinematic rule's on the same
//! fragments (robust to the machine's load, unlike the wall times), the steps split into
//! free fall / contact motion / the sleep tail, the wall time split into world
//! construction, rapier's steps, corridor growth and the equilibrium gate, and the final
//! pose against the plain dynamics' (and, as the noise of that comparison, the plain
//! dynamics at half its time step against itself).
//!
//! **Equilibria.** Whole runs of the shipped dynamics scene by the default `Dynamics`
//! (μ = 0.5 and μ = 0, several seeds): every settled fragment's rest is checked by the
//! predicate the method gates its freezing with (non-negative least squares,
//! `settle::balance`) and by the brute force over contact-force vertices that shares no code
//! with it (`checks::vertex_balance`), both at the run's own friction.

/// The report (Markdown, with the stamp).
pub fn bench(quick: bool) -> String {
    #[cfg(feature = "dynamics")]
    return crate::report::stamped(|| imp::run(quick));
    #[cfg(not(feature = "dynamics"))]
    crate::report::needs_dynamics("dynamics", quick)
}

mod settings;

#[cfg(feature = "dynamics")]
mod imp {
    use super::settings::{settings, Setting};
    use crumble::core::rng::Rng;
    use crumble::io::output::Progress;
    use crumble::offlattice::checks::vertex_balance;
    use crumble::offlattice::cycles::packing::RestCounts;
    use crumble::offlattice::cycles::Simulation;
    use crumble::offlattice::model::deposit::Deposit;
    use crumble::offlattice::model::fragments;
    use crumble::offlattice::settle::balance::{
        equilibrium_tol_for, in_equilibrium, supports_from_contacts,
    };
    use crumble::offlattice::settle::dynamics::DynamicsParams;
    use crumble::offlattice::settle::dynamics::{Dynamics, LastRun, Speedups};
    use crumble::offlattice::settle::kinematic::Settler;
    use crumble::offlattice::settle::{
        centre_of_mass, find_contacts_tol, Fragment, Outcome, Release, Rest, SettlingMethod,
    };
    use crumble::scene::{OffLatticeScene, Scene};
    use std::fmt::Write;
    use std::time::Instant;

    /// The plain dynamics, the baseline every speed-up is measured against (sleep after
    /// 0.5 s below the thresholds, rapier's order).
    pub const BEFORE: DynamicsParams = DynamicsParams {
        contact_recycling: true,
        ..crumble::studies::speed_accuracy::STRICT_SLEEP
    };

    /// Fragments within this distance (radii) of the plain dynamics' pose "agree" (the
    /// speed–accuracy chart's `agree`, `compare::MOVED_TOL`).
    const AGREE: f64 = crumble::studies::compare::MOVED_TOL;

    #[derive(Default, Clone)]
    struct Tally {
        secs: f64,
        n: u64,
        steps: u64,
        fall: u64,
        tail: u64,
        creep: u64,
        build: f64,
        step: f64,
        grow: f64,
        gate: f64,
        finish: f64,
        built: u64,
        wakeups: u64,
        step_cap: u64,
        violations: u64,
        /// Rests failing the gate's predicate / the vertex check at their own friction.
        fail_nnls: u64,
        fail_vertex: u64,
        /// |COM − COM of the plain dynamics| per fragment.
        dist: Vec<f64>,
        /// |COM − COM of the reference| per fragment.
        dist_ref: Vec<f64>,
    }

    impl Tally {
        /// Counts one settling from its outcome `out` and the method's record of it, `l`
        /// (its cost and the judgement of its rest are added by the caller).
        fn add(&mut self, out: &Outcome, l: &LastRun) {
            self.n += 1;
            self.steps += out.steps.sim_steps as u64;
            self.fall += l.fall_steps as u64;
            self.tail += l.tail_steps as u64;
            self.creep += l.creep_steps as u64;
            self.build += l.build_secs;
            self.step += l.step_secs;
            self.grow += l.grow_secs;
            self.gate += l.gate_secs;
            self.finish += l.finish_secs;
            self.built += l.built as u64;
            self.wakeups += l.wakeups as u64;
            self.step_cap += (out.rest == Rest::StepCap) as u64;
            self.violations += out.steps.violations as u64;
        }
    }

    fn scene(discs: usize, generations: u32, seed: u64, settling: &str) -> OffLatticeScene {
        let ron = format!(
            "OffLattice(discs: {discs}, width: 60.0, mesh: 10.0, generations: {generations}, seed: {seed}, settling: {settling})"
        );
        match Scene::from_ron(&ron) {
            Ok(Scene::OffLattice(s)) => s,
            other => panic!("built-in scene: {other:?}"),
        }
    }

    /// Gate predicate and vertex check of the rest whose discs are `world` on `deposit`
    /// (the fragment not in it) at friction `mu`: (fails NNLS, fails vertex).
    fn judge(world: &[(f64, f64, f64)], deposit: &Deposit, mu: f64, tol: f64) -> (bool, bool) {
        let mut contacts = Vec::new();
        find_contacts_tol(world, deposit, tol, &mut contacts);
        let sup = supports_from_contacts(world, &contacts);
        let res_tol = equilibrium_tol_for(tol);
        let nnls = in_equilibrium(centre_of_mass(world), &sup, mu, res_tol);
        let vertex =
            vertex_balance::balanced(world, deposit.discs(), deposit.width(), tol, mu, res_tol);
        (!nnls, !vertex)
    }

    pub fn run(quick: bool) -> String {
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("thread pool");
        one.install(|| run_one(quick))
    }

    fn run_one(quick: bool) -> String {
        let (discs, warm, gens, seeds): (usize, u32, u32, Vec<u64>) = if quick {
            (400, 2, 2, vec![1])
        } else {
            (1200, 5, 10, vec![1, 2, 3])
        };
        let t_all = Instant::now();
        let pf = per_fragment(discs, warm);
        let mut md = String::new();
        per_fragment_intro(&mut md, quick, discs, &pf);
        per_fragment_table(&mut md, &pf);
        floor_section(&mut md, quick, &pf);
        equilibria_section(&mut md, discs, gens, &seeds);
        recycling_runs(&mut md, discs, gens, quick);
        md.replace(
            "{SECONDS}",
            &format!("{:.0}", t_all.elapsed().as_secs_f64()),
        )
    }

    /// What the part "per fragment" measured: the `nfrag` fragments of generation `g`,
    /// the kinematic rule's mean cost on them (µs), and each setting with its method and
    /// tally.
    struct PerFragment {
        g: u32,
        nfrag: usize,
        kin_us: f64,
        all: Vec<(Setting, Dynamics, Tally)>,
    }

    /// The method of setting `s`, with an empty tally.
    fn method(s: Setting) -> (Setting, Dynamics, Tally) {
        let mut d = Dynamics::new(s.params.clone());
        d.speedups = Speedups {
            ballistic: s.ballistic,
            reuse: s.reuse,
            equilibrium_gate: s.gate,
            own_sleep: !s.rapier_sleep,
            compound: s.compound,
        };
        (s, d, Tally::default())
    }

    /// A kinematic run of `discs` discs to generation `warm`; the fragments of the next
    /// generation released from the run's own poses onto the same deposit, grown by the
    /// kinematic rule's rests, and settled by `Kinematic` and by every setting in turn.
    fn per_fragment(discs: usize, warm: u32) -> PerFragment {
        let base = scene(discs, warm + 1, 1, "Kinematic");
        let mut progress = Progress::new("dynamics bench", 0, "discs", true);
        let (mut sim, _) = Simulation::new(&base, &mut progress).expect("scene runs");
        for g in 1..=warm {
            sim.generation(g);
        }
        let cut = fragments::cut(&sim.deposit, base.mesh, sim.bond_gap);
        let g = warm + 1;
        let mut kin = Settler::new(base.max_pivot_steps);
        let mut kin_tally = Tally::default();
        let mut all: Vec<(Setting, Dynamics, Tally)> = [0.5, 0.0]
            .into_iter()
            .flat_map(settings)
            .map(method)
            .collect();
        let mut rng = Rng::new(base.seed, g as u64);
        let mut dep = Deposit::with_capacity(base.width, sim.rmax, sim.deposit.len());
        let nfrag = cut.fragments.len();
        for (k, discs) in cut.fragments.iter().enumerate() {
            let frag = Fragment::from_world(discs.iter().copied());
            let angle = rng.uniform() * std::f64::consts::TAU;
            let x = rng.uniform() * base.width;
            let rel = Release { x, angle };
            let t0 = cpu_now();
            kin.settle(&frag, rel, &dep);
            kin_tally.secs += cpu_now() - t0;
            kin_tally.n += 1;
            settle_all(&mut all, &frag, rel, &dep);
            for &(x, y, r) in kin.world() {
                dep.insert(x, y, r);
            }
            if k % 50 == 0 {
                eprintln!("bench dynamics: fragment {k} of {nfrag}");
            }
        }
        PerFragment {
            g,
            nfrag,
            kin_us: kin_tally.secs / kin_tally.n as f64 * 1e6,
            all,
        }
    }

    /// Settles `frag` from `rel` onto `dep` by every setting's method in turn, into its
    /// tally: the cost, the method's figures, the judgement of the rest, and the final
    /// COM's distances from the plain dynamics' and from the reference's at the same
    /// friction.
    fn settle_all(
        all: &mut [(Setting, Dynamics, Tally)],
        frag: &Fragment,
        rel: Release,
        dep: &Deposit,
    ) {
        let mut before: [(f64, f64); 2] = [(0.0, 0.0); 2];
        let mut poses = Vec::with_capacity(all.len());
        for (i, (s, d, t)) in all.iter_mut().enumerate() {
            let t0 = cpu_now();
            let out = d.settle(frag, rel, dep);
            t.secs += cpu_now() - t0;
            t.add(&out, &d.last);
            let (a, b) = judge(d.world(), dep, s.params.friction, s.params.contact_tol);
            t.fail_nnls += a as u64;
            t.fail_vertex += b as u64;
            let per_mu = i / (all_len_per_mu());
            if i % all_len_per_mu() == 0 {
                before[per_mu] = (out.pose.x, out.pose.y);
            }
            let (bx, by) = before[per_mu];
            t.dist
                .push(((out.pose.x - bx).powi(2) + (out.pose.y - by).powi(2)).sqrt());
            poses.push((out.pose.x, out.pose.y));
        }
        let per = all_len_per_mu();
        for (i, (_, _, t)) in all.iter_mut().enumerate() {
            let (rx, ry) = poses[(i / per) * per + per - 1];
            let (x, y) = poses[i];
            t.dist_ref
                .push(((x - rx).powi(2) + (y - ry).powi(2)).sqrt());
        }
    }

    /// The report's title and the explanation of the part "per fragment".
    fn per_fragment_intro(md: &mut String, quick: bool, discs: usize, pf: &PerFragment) {
        let PerFragment {
            g, nfrag, kin_us, ..
        } = *pf;
        let _ = write!(
            md,
            "# Rigid-body dynamics: where the time goes, the plain method and its speed-ups\n\n\
Written by `crumble-bench dynamics{}` (benchmarks/src/dynamics.rs) in {{SECONDS}} s. One thread, release build.\n\n\
## Per fragment, same fragments, one process\n\n\
Fragments: the {nfrag} fragments of generation {g} of a kinematic run ({discs} discs, width 60, mesh 10, seed 1: the system of `scenes/dynamics_small.ron`), each released from the run's own pose onto the same kinematic deposit (grown fragment by fragment) and settled by `Kinematic` and by every setting below, in turn. \
**ratio** = mean cost per fragment / the kinematic rule's on the same fragments in this process ({kin_us:.1} µs per fragment here): the figure that the machine's load cancels out of. Costs are the settling thread's CPU time (CLOCK_THREAD_CPUTIME_ID: the time it waited for a core on the loaded machine is not counted; caches shared with other jobs still are); the shares of the phases are of the method's wall time inside the call. \
`before` is the plain dynamics: free fall stepped from the release (1 radius above the deposit's top), a rapier world built per fragment, frozen as soon as rapier puts it to sleep, sleep after {} s below the thresholds, a ball collider per disc of the fragment; the rows after `before` add one change each, and from `default` on the fragment is one compound collider of balls (one broad-phase leaf; same shape, mass and inertia). \
Steps: **fall** = steps before the first contact changes the velocity (free fall), **tail** = the last stretch of steps below the sleep thresholds before the body is frozen (the sleep countdown), **contact** = the rest (bouncing, rolling, sliding). \
Time shares of the dynamics' own wall time: **world** = building (or checking and reusing) the world and putting the body in, **steps** = rapier's steps, **grow** = corridor growth, **gate** = equilibrium checks of sleeping bodies, the remainder (final contacts, violations, the method's bookkeeping) not shown. \
**agree** = fraction of fragments whose final COM is within {AGREE} radii of `before`'s (per μ); mean d = mean distance from it (radii). `before at dt/2` against `before` is the noise of this comparison: two equally valid integrations of the same motion, whose chaotic rolling parts in some fragments. \
**not eq. (NNLS / vertex)**: rests that are not static equilibria at their own friction by the gate's predicate (`settle::balance`, NNLS) and by the independent brute force over contact-force vertices (`checks::vertex_balance`), contacts within `contact_tol`.\n\n",
            if quick { " --quick" } else { "" },
            BEFORE.time_until_sleep
        );
    }

    /// The table of the part "per fragment": a row per setting, and the parameters.
    fn per_fragment_table(md: &mut String, pf: &PerFragment) {
        md.push_str("| setting | µs per fragment | ratio | steps | fall | contact | of which creep | tail | world | steps | grow | gate | worlds built | wakeups | step cap | violations | agree | mean d | mean d ref | p90 d ref | not eq. NNLS | not eq. vertex |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
        for (s, _, t) in &pf.all {
            let n = t.n as f64;
            // Shares of the method's wall time inside its calls (the phases are timed in
            // wall time; dividing by the CPU-time cost would exceed 100 % under load).
            let own = (t.build + t.step + t.grow + t.gate + t.finish).max(1e-12);
            let us = t.secs / n * 1e6;
            let agree = t.dist.iter().filter(|&&d| d <= AGREE).count() as f64 / n;
            let mean_d = t.dist.iter().sum::<f64>() / n;
            let mean_r = t.dist_ref.iter().sum::<f64>() / n;
            let mut sorted = t.dist_ref.clone();
            sorted.sort_by(f64::total_cmp);
            let p90_r = crumble::studies::compare::quantile(&sorted, 0.9);
            let _ = writeln!(
                md,
                "| {} | {us:.0} | {:.1} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} % | {:.0} % | {:.1} % | {:.1} % | {} | {} | {} | {} | {agree:.2} | {mean_d:.3} | {mean_r:.3} | {p90_r:.3} | {} | {} |",
                s.name,
                us / pf.kin_us,
                t.steps as f64 / n,
                t.fall as f64 / n,
                (t.steps - t.fall - t.tail) as f64 / n,
                t.creep as f64 / n,
                t.tail as f64 / n,
                100.0 * t.build / own,
                100.0 * t.step / own,
                100.0 * t.grow / own,
                100.0 * t.gate / own,
                t.built,
                t.wakeups,
                t.step_cap,
                t.violations,
                t.fail_nnls,
                t.fail_vertex,
            );
        }
        let _ = writeln!(
            md,
            "\nThe default's settings: `{:?}`; before: `{:?}` (friction per row).\n",
            DynamicsParams::DEFAULT,
            BEFORE
        );
    }

    /// The floor of one rapier step, and what it leaves of the 30× target: measured, then
    /// set against the default's own steps on the fragments of the part "per fragment".
    fn floor_section(md: &mut String, quick: bool, pf: &PerFragment) {
        let kin_us = pf.kin_us;
        let floor_steps = if quick { 2_000 } else { 20_000 };
        let floor = step_floor(floor_steps);
        let budget = 30.0 * kin_us;
        let _ = write!(
            md,
            "## The floor of a rapier step\n\n\
CPU time per rapier step (`PhysicsPipeline::step`) of the smallest world a settling has: the floor slab and one disc resting on it, awake, at the default parameters, {floor_steps} steps after 100 to settle the contact: **{floor:.2} µs per step**. \
A mean cost of 30× the kinematic rule ({budget:.0} µs per fragment here) therefore allows at most **{:.0} steps per fragment** even if nothing but that floor were in the world. \
Below, the default's own figures on the fragments above (µs per step: the world of a real settling, with the deposit's discs and several contacts).\n\n\
The last column is the ratio to the kinematic rule of the default's rapier steps alone (their share of its time, column `steps` above) if each step cost only its part above the one-disc world's step: an estimate of what the settling's own contacts and body cost, not a bound (the one-disc world's step also solves one contact).\n\n\
| default | µs per step | steps per fragment | of which after the first contact | simulated seconds after the first contact | steps the 30× target allows at the floor | at the default's µs per step | ratio of its steps above the one-disc step |\n|---|---:|---:|---:|---:|---:|---:|---:|\n",
            budget / floor
        );
        for (s, _, t) in pf
            .all
            .iter()
            .filter(|(s, _, _)| s.name.contains("default (all"))
        {
            let n = t.n as f64;
            let us = t.secs / n * 1e6;
            let per_step = us / (t.steps as f64 / n);
            let contact = (t.steps - t.fall) as f64 / n;
            // The rapier steps' own CPU per step (their share of the method's time).
            let own = (t.build + t.step + t.grow + t.gate + t.finish).max(1e-12);
            let steps_per = t.steps as f64 / n;
            let rapier_per_step = us * (t.step / own) / steps_per;
            let above_floor = (rapier_per_step - floor).max(0.0) * steps_per / kin_us;
            let _ = writeln!(
                md,
                "| {} | {per_step:.2} | {:.0} | {contact:.0} | {:.2} | {:.0} | {:.0} | {:.0} |",
                s.name,
                t.steps as f64 / n,
                contact * s.params.dt,
                budget / floor,
                budget / per_step,
                above_floor,
            );
        }
        md.push('\n');
    }

    /// The rests of whole runs at one friction, judged as they are frozen, and what the
    /// runs' statistics counted.
    #[derive(Default)]
    struct Judged {
        n: u64,
        wake: u64,
        cap: u64,
        viol: u64,
        f_nnls: u64,
        f_vertex: u64,
        /// Seconds of the runs, summed.
        secs: f64,
    }

    impl Judged {
        /// Judges the rest whose discs are `world` on `deposit` ([`judge`]).
        fn judge(&mut self, world: &[(f64, f64, f64)], deposit: &Deposit, mu: f64, tol: f64) {
            let (a, b) = judge(world, deposit, mu, tol);
            self.n += 1;
            self.f_nnls += a as u64;
            self.f_vertex += b as u64;
        }

        /// Adds a phase's wakeups, step caps and violations.
        fn rests(&mut self, r: &RestCounts) {
            self.wake += r.wakeups;
            self.cap += r.step_cap;
            self.viol += r.violations;
        }
    }

    /// Whole runs by the default `Dynamics` at μ = 0.5 and μ = 0 over `seeds`: how many of
    /// their rests are static equilibria at their own friction.
    fn equilibria_section(md: &mut String, discs: usize, gens: u32, seeds: &[u64]) {
        let _ = write!(
            md,
            "## Rests of whole dynamics runs: static equilibria at their own friction\n\n\
Runs of the shipped dynamics scene's system ({discs} discs, width 60, mesh 10, {gens} generations, seeds {seeds:?}) by the default `Dynamics` at μ = 0.5 and μ = 0, generation 0 (single discs) included. Every fragment's rest, at the moment it is frozen, against the deposit it settled on: checked by the gate's own predicate (NNLS; circular for the gated method, shown for completeness) and by the independent vertex brute force, both at the run's friction with contacts within `contact_tol`. Wakeups: times a body fell asleep out of equilibrium and was woken (the `wakeups` column of generations.csv).\n\n\
| μ | fragments | wakeups | step cap | violations | not eq. NNLS | not eq. vertex | equilibria (vertex) | seconds per run |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
        );
        for mu in [0.5, 0.0] {
            let mut j = Judged::default();
            for &seed in seeds {
                judged_run(&mut j, discs, gens, seed, mu);
            }
            let Judged {
                n,
                wake,
                cap,
                viol,
                f_nnls,
                f_vertex,
                secs,
            } = j;
            let _ = writeln!(
                md,
                "| {mu} | {n} | {wake} | {cap} | {viol} | {f_nnls} | {f_vertex} | {:.4} | {:.1} |",
                1.0 - f_vertex as f64 / n as f64,
                secs / seeds.len() as f64
            );
        }
    }

    /// A whole run by the default `Dynamics` at friction `mu`, every rest judged into `j`
    /// at the moment it is frozen.
    fn judged_run(j: &mut Judged, discs: usize, gens: u32, seed: u64, mu: f64) {
        let sc = scene(discs, gens, seed, &format!("Dynamics(friction: {mu:?})"));
        let tol = sc
            .settling
            .get::<DynamicsParams>()
            .expect("a Dynamics scene")
            .contact_tol;
        let t0 = Instant::now();
        let mut progress = Progress::new("dynamics run", 0, "discs", true);
        let (mut sim, s0) = Simulation::new(&sc, &mut progress).expect("scene runs");
        j.rests(&s0.rests);
        // Generation 0's rests: the deposit's discs one by one, each against those
        // before it (every one settled alone, in order).
        let d0 = &sim.deposit;
        let mut prefix = Deposit::with_capacity(sc.width, sim.rmax, d0.len());
        for disc in d0.discs() {
            let w = [(disc.x, disc.y, disc.r)];
            j.judge(&w, &prefix, mu, tol);
            prefix.insert(disc.x, disc.y, disc.r);
        }
        for g in 1..=gens {
            let (st, _) = sim.generation_observed(g, &mut |s| {
                let before = s.deposit.len() - s.fragment.len();
                let mut prior = Deposit::with_capacity(s.deposit.width(), s.deposit.rmax(), before);
                for d in &s.deposit.discs()[..before] {
                    prior.insert(d.x, d.y, d.r);
                }
                j.judge(s.world, &prior, mu, tol);
            });
            j.rests(&st.rests);
        }
        j.secs += t0.elapsed().as_secs_f64();
        eprintln!("bench dynamics: run μ = {mu} seed {seed} done");
    }

    /// Mean and standard error of the mean.
    fn mean_se(v: &[f64]) -> (f64, f64) {
        let n = v.len() as f64;
        let m = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
        (m, (var / n).sqrt())
    }

    /// Whole runs with rapier's contact recycling off (the default) and on: the emergent
    /// packing's solid fraction and fragment mass, over seeds.
    fn recycling_runs(md: &mut String, discs: usize, gens: u32, quick: bool) {
        let seeds: Vec<u64> = if quick { vec![1, 2] } else { (1..=8).collect() };
        let first = gens / 2 + 1;
        let _ = write!(
            md,
            "\n## Contact recycling: whole runs\n\n\
rapier recycles a contact pair's points while the pair's relative pose has drifted less than 0.05 radii since its last full update (its default, for speed in quasi-static scenes); `contact_recycling: false` (crumble's default since it was measured here) recomputes every pair every step. Runs of the shipped dynamics scene's system ({discs} discs, width 60, mesh 10, {gens} generations, seeds {}–{}) by the default `Dynamics` and by the default with `contact_recycling: true` (crumble's default up to 3922492), at μ = 0.5 and 0. Per run: the bulk solid fraction and the mean fragment mass averaged over generations {first}–{gens}; mean ± standard error over the seeds. Δ = (on − off) / the combined standard error.\n\n\
| μ | contact recycling | runs | bulk solid fraction | Δ | mean fragment mass | Δ | seconds per run |\n|---:|---|---:|---:|---:|---:|---:|---:|\n",
            seeds[0],
            seeds[seeds.len() - 1]
        );
        for mu in [0.5, 0.0] {
            let mut rows = Vec::new();
            for recycling in [false, true] {
                let (mut phi, mut mass, mut secs) = (Vec::new(), Vec::new(), 0.0);
                for &seed in &seeds {
                    let sc = scene(
                        discs,
                        gens,
                        seed,
                        &format!("Dynamics(friction: {mu:?}, contact_recycling: {recycling})"),
                    );
                    let t0 = Instant::now();
                    let mut progress = Progress::new("dynamics run", 0, "discs", true);
                    let (mut sim, _) = Simulation::new(&sc, &mut progress).expect("scene runs");
                    let (mut p, mut m) = (0.0, 0.0);
                    for g in 1..=gens {
                        let (st, _) = sim.generation(g);
                        if g >= first {
                            p += st.solid_fraction_bulk;
                            m += st.mean_fragment_mass;
                        }
                    }
                    let k = (gens - first + 1) as f64;
                    phi.push(p / k);
                    mass.push(m / k);
                    secs += t0.elapsed().as_secs_f64();
                    eprintln!("bench dynamics: recycling {recycling}, μ = {mu} seed {seed} done");
                }
                rows.push((
                    recycling,
                    mean_se(&phi),
                    mean_se(&mass),
                    secs / seeds.len() as f64,
                ));
            }
            let (off_p, off_m) = (rows[0].1, rows[0].2);
            for (recycling, p, m, secs) in &rows {
                let d = |a: (f64, f64), b: (f64, f64)| {
                    if *recycling {
                        format!("{:+.1}", (a.0 - b.0) / (a.1 * a.1 + b.1 * b.1).sqrt())
                    } else {
                        "–".into()
                    }
                };
                let _ = writeln!(
                    md,
                    "| {mu} | {} | {} | {:.4} ± {:.4} | {} | {:.2} ± {:.2} | {} | {secs:.1} |",
                    if *recycling { "on" } else { "off (default)" },
                    seeds.len(),
                    p.0,
                    p.1,
                    d(*p, off_p),
                    m.0,
                    m.1,
                    d(*m, off_m),
                );
            }
        }
    }

    use crumble::io::output::thread_cpu_seconds as cpu_now;

    /// CPU µs per rapier step of the smallest world of a settling: the floor and one disc
    /// of radius 1 resting on it (never put to sleep), at the default parameters.
    fn step_floor(n: u32) -> f64 {
        use crumble::offlattice::settle::dynamics::world::World;
        let dep = Deposit::with_capacity(60.0, 1.0, 0);
        let mut w = World::new(&dep, &DynamicsParams::DEFAULT, 1.0);
        w.begin(&[(0.0, 0.0, 1.0)], (30.0, 1.0, 0.0), 0.0, false, true, &dep);
        for _ in 0..100 {
            w.physics.step();
        }
        let t0 = cpu_now();
        for _ in 0..n {
            w.physics.step();
        }
        let us = (cpu_now() - t0) / n as f64 * 1e6;
        // The disc rests on the floor: the world stepped was the intended one.
        let y = w.body().translation().y;
        assert!(
            (y - 1.0).abs() < 0.01,
            "the floor disc rests at y = 1, not {y}"
        );
        us
    }

    /// Settings per friction (the first of each is `before`).
    fn all_len_per_mu() -> usize {
        settings(0.5).len()
    }
}
