//! `crumble-bench dynamics-convergence`: are the statistics of whole dynamics runs converged
//! in rapier's numerical settings? The pose of one rolling fragment is chaotic (two equally
//! valid integrations end apart), so what is compared is what a user reads off a run: the
//! bulk solid fraction, the mean fragment mass and the height of the emergent packing, and
//! the shares of fragments frozen by the step cap or overlapping the deposit.
//!
//! The system is the shipped dynamics scene's (`scenes/dynamics_small.ron`: 1,200 discs,
//! width 60, mesh 10, 10 generations), whole runs (generation 0 sedimented by the same
//! dynamics), over seeds. Each row changes one setting of the default alone; per run the
//! statistics are averaged over the generations of the second half, then mean ± standard
//! error over the seeds. Each family of rows is compared with its reference (the finest
//! value of the setting, or the default where the setting has no finer end): Δ = (row −
//! reference) / its standard error, the difference taken seed by seed (the rows share their
//! seeds). The cost is the CPU time of the run's thread.

// The statistics below serve the dynamics build only; their unit tests run in every build.
#![cfg_attr(not(feature = "dynamics"), allow(dead_code))]

/// The report (Markdown, with the stamp).
pub fn bench(quick: bool, family: Option<&str>) -> String {
    #[cfg(feature = "dynamics")]
    return crate::report::stamped(|| imp::run(quick, family));
    #[cfg(not(feature = "dynamics"))]
    {
        let _ = family;
        crate::report::needs_dynamics("dynamics-convergence", quick)
    }
}

/// Mean and standard error of the mean (0 for a single value).
pub fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, (var / n).sqrt())
}

/// The paired comparison of one statistic of a row with its reference over the same
/// seeds: the mean difference, its standard error, Δ = mean / se (a t statistic with
/// n − 1 degrees of freedom) and its two-sided p-value. The rows share their seeds (the
/// same release draws of every generation), so the runs of a row and of its reference are
/// paired: the per-seed difference carries whatever they share, which a combined standard
/// error of two independent means would not.
pub fn paired(row: &[f64], reference: &[f64]) -> (f64, f64, f64, f64) {
    let d: Vec<f64> = row.iter().zip(reference).map(|(a, b)| a - b).collect();
    let (m, se) = mean_se(&d);
    let t = if se > 0.0 {
        m / se
    } else if m == 0.0 {
        0.0
    } else {
        f64::INFINITY.copysign(m)
    };
    let p = if t.is_finite() {
        t_two_sided(t, d.len().saturating_sub(1).max(1) as f64)
    } else {
        0.0
    };
    (m, se, t, p)
}

/// P(|T| ≥ |t|) for Student's t with `dof` degrees of freedom: I_{dof/(dof+t²)}(dof/2, 1/2).
pub fn t_two_sided(t: f64, dof: f64) -> f64 {
    inc_beta(dof / (dof + t * t), dof / 2.0, 0.5)
}

/// The regularized incomplete beta function I_x(a, b), by its continued fraction
/// (Numerical Recipes' `betai`/`betacf`, Lentz's method), to about 1e-12.
pub fn inc_beta(x: f64, a: f64, b: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front =
        (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    // The fraction converges fast for x < (a + 1) / (a + b + 2); use the symmetry above.
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_fraction(x, a, b) / a
    } else {
        1.0 - front * beta_fraction(1.0 - x, b, a) / b
    }
}

fn beta_fraction(x: f64, a: f64, b: f64) -> f64 {
    let tiny = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < tiny {
        d = tiny;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..1000 {
        let m = m as f64;
        let m2 = 2.0 * m;
        for aa in [
            m * (b - m) * x / ((qam + m2) * (a + m2)),
            -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)),
        ] {
            d = 1.0 + aa * d;
            if d.abs() < tiny {
                d = tiny;
            }
            c = 1.0 + aa / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            h *= d * c;
        }
        if (d * c - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// Holm's adjusted p-value of the smallest of `ps`: the probability bound, were no
/// statistic different, that any of them shows a difference this large.
pub fn holm_min(ps: &[f64]) -> f64 {
    let m = ps.len() as f64;
    ps.iter().fold(1.0f64, |acc, &p| acc.min(p * m)).min(1.0)
}

/// ln Γ(a) for a > 0 (Lanczos, g = 7, 9 terms: relative error below 1e-14).
fn ln_gamma(a: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if a < 0.5 {
        // Reflection: Γ(a) Γ(1 − a) = π / sin(πa).
        return (std::f64::consts::PI / (std::f64::consts::PI * a).sin()).ln() - ln_gamma(1.0 - a);
    }
    let a = a - 1.0;
    let mut sum = G[0];
    for (i, g) in G.iter().enumerate().skip(1) {
        sum += g / (a + i as f64);
    }
    let t = a + 7.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (a + 0.5) * t.ln() - t + sum.ln()
}

#[cfg(test)]
mod tests {
    use super::{holm_min, paired, t_two_sided};

    #[test]
    fn t_test_p_values_match_their_closed_forms() {
        for t in [0.0, 0.3, 1.0, 2.0, 4.5, 12.7, 60.0] {
            // One degree of freedom (Cauchy): 1 − (2/π) atan|t|.
            let one = 1.0 - 2.0 / std::f64::consts::PI * f64::atan(t);
            // Two: 1 − |t| / √(2 + t²).
            let two = 1.0 - t / (2.0 + t * t).sqrt();
            for (dof, exact) in [(1.0, one), (2.0, two)] {
                let got = t_two_sided(t, dof);
                assert!(
                    (got - exact).abs() < 1e-10,
                    "dof {dof}, t {t}: {got} against {exact}"
                );
            }
        }
        // Tables: the two-sided 5 % point of t with 9 degrees of freedom is 2.262157.
        assert!((t_two_sided(2.262_157_162_8, 9.0) - 0.05).abs() < 1e-8);
    }

    #[test]
    fn a_paired_difference_sees_through_what_two_runs_share() {
        // Two rows sharing a large seed-to-seed spread, one shifted by 0.1 throughout: the
        // pairs show the shift at once, a combined standard error would hide it.
        let a = [1.0, 5.0, 9.0, 3.0, 7.0];
        let b: Vec<f64> = a.iter().map(|x| x + 0.1 + 0.001 * x).collect();
        let (m, _, t, p) = paired(&b, &a);
        assert!(
            (m - 0.105).abs() < 1e-12 && t > 10.0 && p < 1e-3,
            "{m} {t} {p}"
        );
        assert_eq!(holm_min(&[0.02, 0.5, 0.9]), 0.06);
    }
}

#[cfg(feature = "dynamics")]
mod imp {
    use super::{holm_min, mean_se, paired};
    use crumble::io::output::{thread_cpu_seconds, Progress};
    use crumble::offlattice::cycles::Simulation;
    use crumble::offlattice::settle::dynamics::{DynamicsParams, SleepSpeed};
    use crumble::scene::{OffLatticeScene, Settling};
    use rayon::prelude::*;
    use std::fmt::Write;

    /// The statistics of one run.
    #[derive(Clone, Copy, Debug, Default)]
    struct RunStats {
        phi: f64,
        mass: f64,
        height: f64,
        step_cap: f64,
        violations: f64,
        cpu: f64,
    }

    const NAMES: [&str; 5] = [
        "bulk solid fraction",
        "mean fragment mass",
        "height",
        "step-capped share",
        "overlapping share",
    ];

    impl RunStats {
        fn values(&self) -> [f64; 5] {
            [
                self.phi,
                self.mass,
                self.height,
                self.step_cap,
                self.violations,
            ]
        }
    }

    /// A row: one setting changed from the default, at friction `mu`.
    struct Row {
        family: &'static str,
        label: String,
        params: DynamicsParams,
        /// The reference of its family.
        reference: bool,
        default: bool,
    }

    fn scene(discs: usize, gens: u32, seed: u64, p: &DynamicsParams) -> OffLatticeScene {
        let mut s = match crumble::scene::Scene::from_ron(&format!(
            "OffLattice(discs: {discs}, width: 60.0, mesh: 10.0, generations: {gens}, seed: {seed}, settling: Dynamics(), output: (pictures: false))"
        )) {
            Ok(crumble::scene::Scene::OffLattice(s)) => s,
            other => panic!("built-in scene: {other:?}"),
        };
        s.settling = Settling::new(p.clone());
        s
    }

    fn one_run(discs: usize, gens: u32, seed: u64, p: &DynamicsParams) -> RunStats {
        let sc = scene(discs, gens, seed, p);
        let t0 = thread_cpu_seconds();
        let mut progress = Progress::new("dynamics run", 0, "discs", true);
        let (mut sim, _) = Simulation::new(&sc, &mut progress).expect("the scene runs");
        let first = gens / 2 + 1;
        let mut out = RunStats::default();
        let (mut frags, mut capped, mut overlapping) = (0u64, 0u64, 0u64);
        for g in 1..=gens {
            let (st, _) = sim.generation(g);
            frags += st.fragments as u64;
            capped += st.rests.step_cap;
            overlapping += st.rests.violations;
            if g >= first {
                out.phi += st.solid_fraction_bulk;
                out.mass += st.mean_fragment_mass;
                out.height += st.height_mean_surface;
            }
        }
        let k = (gens - first + 1) as f64;
        out.phi /= k;
        out.mass /= k;
        out.height /= k;
        out.step_cap = capped as f64 / frags.max(1) as f64;
        out.violations = overlapping as f64 / frags.max(1) as f64;
        out.cpu = thread_cpu_seconds() - t0;
        out
    }

    /// The step cap at time step `dt` that caps the same simulated time as the default's
    /// (a cap in steps would stop fragments earlier in simulated time at a smaller dt).
    fn same_cap(dt: f64) -> u32 {
        let d = DynamicsParams::DEFAULT;
        (d.max_steps as f64 * d.dt / dt).round() as u32
    }

    /// Appends to `rows` a family of `settings` (label, parameters), the one at index
    /// `reference` being its reference.
    fn family(
        rows: &mut Vec<Row>,
        family: &'static str,
        reference: usize,
        settings: Vec<(String, DynamicsParams)>,
    ) {
        for (i, (label, params)) in settings.into_iter().enumerate() {
            let default = params == DynamicsParams::DEFAULT;
            rows.push(Row {
                family,
                label,
                params,
                reference: i == reference,
                default,
            });
        }
    }

    /// The default with one change, `f`.
    fn with(f: impl FnOnce(&mut DynamicsParams)) -> DynamicsParams {
        let mut p = DynamicsParams::DEFAULT;
        f(&mut p);
        p
    }

    fn rows() -> Vec<Row> {
        let mut rows = Vec::new();
        time_step_families(&mut rows);
        contact_families(&mut rows);
        sleep_families(&mut rows);
        family(
            &mut rows,
            "CCD (on: no fall through a disc between two steps, the finest)",
            0,
            [true, false]
                .iter()
                .map(|&c| {
                    (
                        format!("CCD {}", if c { "on" } else { "off" }),
                        with(|p| p.ccd = c),
                    )
                })
                .collect(),
        );
        family(
            &mut rows,
            "bond tolerance = contact tolerance (radii; no finer end: the default is the reference)",
            2,
            [0.005, 0.01, 0.02, 0.05]
                .iter()
                .map(|&t| (format!("contact_tol {t}"), with(|p| p.contact_tol = t)))
                .collect(),
        );
        rows
    }

    /// The families of the integration: the time step (at the default's substeps and at a
    /// fixed substep), the substeps and the PGS iterations.
    fn time_step_families(rows: &mut Vec<Row>) {
        family(
            rows,
            "dt, the default's substeps",
            3,
            [60.0, 120.0, 240.0, 480.0]
                .iter()
                .map(|&h| {
                    (
                        format!("dt = 1/{h}"),
                        with(|p| {
                            p.dt = 1.0 / h;
                            p.max_steps = same_cap(p.dt)
                        }),
                    )
                })
                .collect(),
        );
        family(
            rows,
            "dt, substep 1/960 s",
            3,
            [(60.0, 16), (120.0, 8), (240.0, 4), (480.0, 2)]
                .iter()
                .map(|&(h, n)| {
                    (
                        format!("dt = 1/{h}, {n} substeps"),
                        with(|p| {
                            p.dt = 1.0 / h;
                            p.max_steps = same_cap(p.dt);
                            p.solver_iterations = n
                        }),
                    )
                })
                .collect(),
        );
        family(
            rows,
            "substeps at dt = 1/120",
            4,
            [1u32, 2, 4, 8, 16]
                .iter()
                .map(|&n| (format!("{n} substeps"), with(|p| p.solver_iterations = n)))
                .collect(),
        );
        family(
            rows,
            "PGS iterations",
            2,
            [1u32, 2, 4]
                .iter()
                .map(|&n| {
                    (
                        format!("{n} PGS iterations"),
                        with(|p| p.pgs_iterations = n),
                    )
                })
                .collect(),
        );
    }

    /// The families of the contacts: their natural frequency and damping ratio, the
    /// prediction distance and rapier's contact recycling.
    fn contact_families(rows: &mut Vec<Row>) {
        family(
            rows,
            "contact natural frequency",
            3,
            [60.0, 120.0, 240.0, 480.0]
                .iter()
                .map(|&f| (format!("{f} Hz"), with(|p| p.contact_frequency = f)))
                .collect(),
        );
        family(
            rows,
            "contact damping ratio (no finer end: the default is the reference)",
            1,
            [5.0, 10.0, 20.0]
                .iter()
                .map(|&z| (format!("damping {z}"), with(|p| p.contact_damping = z)))
                .collect(),
        );
        family(
            rows,
            "prediction distance (no finer end: the default is the reference)",
            1,
            [0.01, 0.02, 0.05]
                .iter()
                .map(|&x| {
                    (
                        format!("prediction {x}"),
                        with(|p| p.prediction_distance = x),
                    )
                })
                .collect(),
        );
        family(
            rows,
            "contact recycling (off: every pair recomputed every step, the finest)",
            0,
            [false, true]
                .iter()
                .map(|&r| {
                    (
                        format!("recycling {}", if r { "on" } else { "off" }),
                        with(|p| p.contact_recycling = r),
                    )
                })
                .collect(),
        );
    }

    /// The families of the sleep: its thresholds, its duration and where the speed is
    /// judged.
    fn sleep_families(rows: &mut Vec<Row>) {
        family(
            rows,
            "sleep thresholds (× the default's 0.05 radii/s and 0.5 rad/s)",
            0,
            [0.25, 0.5, 1.0, 4.0]
                .iter()
                .map(|&k| {
                    (
                        format!("thresholds × {k}"),
                        with(|p| {
                            p.sleep_linear = DynamicsParams::DEFAULT.sleep_linear * k;
                            p.sleep_angular = DynamicsParams::DEFAULT.sleep_angular * k
                        }),
                    )
                })
                .collect(),
        );
        family(
            rows,
            "sleep duration",
            3,
            [0.05, 0.1, 0.2, 0.4]
                .iter()
                .map(|&t| (format!("{t} s"), with(|p| p.time_until_sleep = t)))
                .collect(),
        );
        family(
            rows,
            "sleep speed judged at",
            1,
            [SleepSpeed::CentreOfMass, SleepSpeed::FarthestPoint]
                .iter()
                .map(|&s| (format!("{s:?}"), with(|p| p.sleep_speed = s)))
                .collect(),
        );
    }

    /// The rows run at μ = 0 too: the switches the packing was found to depend on, and the
    /// time step and substeps the default is chosen on.
    fn frictionless(row: &Row) -> bool {
        [
            "contact recycling",
            "CCD",
            "bond tolerance",
            "substeps",
            "dt, the default's",
        ]
        .iter()
        .any(|f| row.family.starts_with(f))
    }

    pub fn run(quick: bool, only: Option<&str>) -> String {
        let (discs, gens, nseeds) = if quick { (300, 4, 2) } else { (1200, 10, 10) };
        let seeds: Vec<u64> = (1..=nseeds).collect();
        let t_all = std::time::Instant::now();
        let mut md = String::new();
        let _ = write!(
            md,
            "# Whole-run statistics of the dynamics against its numerical settings\n\n\
Written by `crumble-bench dynamics-convergence{}{}` (benchmarks/src/dynamics_convergence.rs) in {{SECONDS}} s, release build, runs spread over the machine's cores (each run on one thread).\n\n\
System: {discs} discs, width 60, mesh 10, {gens} generations (the shipped `scenes/dynamics_small.ron`), whole runs (generation 0 sedimented by the same dynamics), seeds {}–{}. Each row changes one setting of the default `Dynamics` alone (rows of another `dt` scale `max_steps` to cap the same simulated time, {:.0} s). Per run: the bulk solid fraction, the mean fragment mass and the mean surface height averaged over generations {}–{gens}, and the shares of the fragments of generations 1–{gens} frozen by the step cap and overlapping the deposit beyond `contact_tol`; mean ± standard error over the seeds. Δ: the mean over seeds of the per-seed difference row − reference, over its standard error (a paired t statistic, 9 degrees of freedom with 10 seeds: the rows share their seeds, so their runs share the release draws of every generation), the reference (**ref**) being the finest value of the family's setting, or the default (*) where the setting has no finer end. ✓: every |Δ| ≤ 1 (the criterion of the default's choice; it is a noisy one: with no real change each |Δ| exceeds 1 about a third of the time, and the statistics are correlated). p (Holm): the smallest two-sided p-value of the paired t-tests of the statistics that vary, times their number (Holm's bound that any of them differs this much by chance); ≈: p ≥ 0.05, no difference at the 5 % level. The shares are rare counts (0.0001 is one fragment in the ten runs): their tests are rough. Cost: mean CPU seconds of a run's thread.\n\n",
            if quick { " --quick" } else { "" },
            only.map_or(String::new(), |f| format!(" --family {f:?}")),
            seeds[0],
            seeds[seeds.len() - 1],
            DynamicsParams::DEFAULT.max_steps as f64 * DynamicsParams::DEFAULT.dt,
            gens / 2 + 1,
        );
        let all: Vec<Row> = rows()
            .into_iter()
            .filter(|r| only.is_none_or(|f| r.family.starts_with(f)))
            .collect();
        if all.is_empty() {
            return format!("No family of rows starts with {:?}.\n", only.unwrap_or(""));
        }
        for mu in [0.5, 0.0] {
            let rows: Vec<&Row> = all
                .iter()
                .filter(|r| mu == 0.5 || frictionless(r))
                .collect();
            let jobs: Vec<(usize, u64)> = (0..rows.len())
                .flat_map(|i| seeds.iter().map(move |&s| (i, s)))
                .collect();
            let stats: Vec<RunStats> = jobs
                .par_iter()
                .map(|&(i, seed)| {
                    let p = DynamicsParams {
                        friction: mu,
                        ..rows[i].params.clone()
                    };
                    // A pool of one thread: a run's own parallel loops must not pick up
                    // another run, whose time its thread's clock would then count.
                    let s = rayon::ThreadPoolBuilder::new()
                        .num_threads(1)
                        .build()
                        .expect("a one-thread pool")
                        .install(|| one_run(discs, gens, seed, &p));
                    eprintln!(
                        "dynamics-convergence: μ = {mu} {} seed {seed} done ({:.1} s)",
                        rows[i].label, s.cpu
                    );
                    s
                })
                .collect();
            let per_row: Vec<Vec<RunStats>> =
                stats.chunks(seeds.len()).map(|c| c.to_vec()).collect();
            let summary = |runs: &[RunStats]| -> Vec<(f64, f64)> {
                (0..5)
                    .map(|k| mean_se(&runs.iter().map(|r| r.values()[k]).collect::<Vec<_>>()))
                    .collect()
            };
            let _ = write!(
                md,
                "## μ = {mu}\n\n| family | setting | {} | cost (s) | p (Holm) | |\n|---|---|{}---:|---:|---|\n",
                NAMES
                    .iter()
                    .map(|n| format!("{n} | Δ"))
                    .collect::<Vec<_>>()
                    .join(" | "),
                "---:|---:|".repeat(5),
            );
            let mut i = 0;
            while i < rows.len() {
                let fam = rows[i].family;
                let end = (i..rows.len())
                    .find(|&j| rows[j].family != fam)
                    .unwrap_or(rows.len());
                let reference = (i..end)
                    .find(|&j| rows[j].reference)
                    .expect("every family has a reference");
                let ref_stats = summary(&per_row[reference]);
                let column = |runs: &[RunStats], k: usize| -> Vec<f64> {
                    runs.iter().map(|r| r.values()[k]).collect()
                };
                for j in i..end {
                    let s = summary(&per_row[j]);
                    let cost = per_row[j].iter().map(|r| r.cpu).sum::<f64>() / seeds.len() as f64;
                    let tests: Vec<(f64, f64, f64, f64)> = (0..5)
                        .map(|k| paired(&column(&per_row[j], k), &column(&per_row[reference], k)))
                        .collect();
                    let ds: Vec<f64> = tests.iter().map(|t| t.2).collect();
                    let within = ds.iter().all(|d| d.abs() <= 1.0);
                    // Over the statistics that vary (a share that is 0 in every run of both
                    // rows says nothing).
                    let ps: Vec<f64> = (0..5)
                        .filter(|&k| {
                            s[k].1 > 0.0 || ref_stats[k].1 > 0.0 || s[k].0 != ref_stats[k].0
                        })
                        .map(|k| tests[k].3)
                        .collect();
                    let p_value = holm_min(&ps);
                    let cells: Vec<String> = (0..5)
                        .map(|k| {
                            let prec = [4, 2, 2, 4, 4][k];
                            let d = if j == reference {
                                "–".to_string()
                            } else {
                                format!("{:+.1}", ds[k])
                            };
                            format!("{:.prec$} ± {:.prec$} | {d}", s[k].0, s[k].1)
                        })
                        .collect();
                    let (p_cell, flags) = if j == reference {
                        ("–".to_string(), String::new())
                    } else {
                        (
                            format!("{p_value:.2}"),
                            format!(
                                "{}{}",
                                if within { "✓" } else { "" },
                                if p_value >= 0.05 { " ≈" } else { "" }
                            ),
                        )
                    };
                    let _ = writeln!(
                        md,
                        "| {} | {}{}{} | {} | {cost:.2} | {p_cell} | {flags} |",
                        if j == i { fam } else { "" },
                        rows[j].label,
                        if rows[j].default { " *" } else { "" },
                        if j == reference { " **ref**" } else { "" },
                        cells.join(" | "),
                    );
                }
                i = end;
            }
            md.push('\n');
        }
        md.replace(
            "{SECONDS}",
            &format!("{:.0}", t_all.elapsed().as_secs_f64()),
        )
    }
}
