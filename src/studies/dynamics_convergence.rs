//! `crumble bench dynamics-convergence`: are the statistics of whole dynamics runs converged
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
//! reference) / the combined standard error. The cost is the CPU time of the run's thread.

/// The report (Markdown, with the stamp).
pub fn bench(quick: bool) -> String {
    #[cfg(feature = "dynamics")]
    return crate::studies::bench_dynamics::stamped(|| imp::run(quick));
    #[cfg(not(feature = "dynamics"))]
    crate::studies::bench_dynamics::needs_dynamics("dynamics-convergence", quick)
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

/// (a − b) in combined standard errors; 0 where both are exact and equal.
pub fn delta(a: (f64, f64), b: (f64, f64)) -> f64 {
    let se = (a.1 * a.1 + b.1 * b.1).sqrt();
    if se > 0.0 {
        (a.0 - b.0) / se
    } else if a.0 == b.0 {
        0.0
    } else {
        f64::INFINITY.copysign(a.0 - b.0)
    }
}

/// P(χ² ≥ x) for `k` degrees of freedom: the regularized upper incomplete gamma function
/// Q(k/2, x/2), by its series below a + 1 and its continued fraction above (Numerical
/// Recipes' `gammq`), to about 1e-12.
pub fn chi2_sf(x: f64, k: usize) -> f64 {
    if k == 0 {
        return 1.0;
    }
    let a = k as f64 / 2.0;
    let x = x / 2.0;
    if x <= 0.0 {
        return 1.0;
    }
    let front = (-x + a * x.ln() - ln_gamma(a)).exp();
    if x < a + 1.0 {
        let (mut term, mut sum, mut n) = (1.0 / a, 1.0 / a, a);
        while term.abs() > sum.abs() * 1e-15 {
            n += 1.0;
            term *= x / n;
            sum += term;
        }
        1.0 - sum * front
    } else {
        // Lentz's method for the continued fraction of Q.
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..1000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-15 {
                break;
            }
        }
        front * h
    }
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
    use super::chi2_sf;

    #[test]
    fn chi2_survival_matches_its_closed_forms_for_even_degrees() {
        for x in [0.1, 1.0, 2.5, 7.0, 20.0, 60.0] {
            let two = (-x / 2.0f64).exp();
            let four = two * (1.0 + x / 2.0);
            let six = two * (1.0 + x / 2.0 + x * x / 8.0);
            for (k, exact) in [(2, two), (4, four), (6, six)] {
                let got = chi2_sf(x, k);
                assert!(
                    (got - exact).abs() <= 1e-12 * exact.max(1e-300) + 1e-15,
                    "k = {k}, x = {x}: {got} against {exact}"
                );
            }
        }
        // k = 1 at the 5 % point of the normal: P(|Z| ≥ 1.959964) = 0.05.
        assert!((chi2_sf(1.959_963_984_540_054f64.powi(2), 1) - 0.05).abs() < 1e-9);
    }
}

#[cfg(feature = "dynamics")]
mod imp {
    use super::{delta, mean_se};
    use crate::io::output::{thread_cpu_seconds, Progress};
    use crate::offlattice::cycles::Simulation;
    use crate::scene::{DynamicsParams, OffLatticeScene, Settling, SleepSpeed};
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
        let mut s = match crate::scene::Scene::from_ron(&format!(
            "OffLattice(discs: {discs}, width: 60.0, mesh: 10.0, generations: {gens}, seed: {seed}, settling: Dynamics(), output: (pictures: false))"
        )) {
            Ok(crate::scene::Scene::OffLattice(s)) => s,
            other => panic!("built-in scene: {other:?}"),
        };
        s.settling = Settling::Dynamics(p.clone());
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

    fn rows() -> Vec<Row> {
        let d = DynamicsParams::DEFAULT;
        let mut rows = Vec::new();
        let mut family =
            |family: &'static str, reference: usize, settings: Vec<(String, DynamicsParams)>| {
                for (i, (label, params)) in settings.into_iter().enumerate() {
                    let default = params == d;
                    rows.push(Row {
                        family,
                        label,
                        params,
                        reference: i == reference,
                        default,
                    });
                }
            };
        let with = |f: &dyn Fn(&mut DynamicsParams)| {
            let mut p = d.clone();
            f(&mut p);
            p
        };
        family(
            "dt, the default's substeps",
            3,
            [60.0, 120.0, 240.0, 480.0]
                .iter()
                .map(|&h| {
                    (
                        format!("dt = 1/{h}"),
                        with(&|p| {
                            p.dt = 1.0 / h;
                            p.max_steps = same_cap(p.dt)
                        }),
                    )
                })
                .collect(),
        );
        family(
            "dt, substep 1/480 s",
            3,
            [(60.0, 8), (120.0, 4), (240.0, 2), (480.0, 1)]
                .iter()
                .map(|&(h, n)| {
                    (
                        format!("dt = 1/{h}, {n} substeps"),
                        with(&|p| {
                            p.dt = 1.0 / h;
                            p.max_steps = same_cap(p.dt);
                            p.solver_iterations = n
                        }),
                    )
                })
                .collect(),
        );
        family(
            "substeps at dt = 1/120",
            3,
            [1u32, 2, 4, 8]
                .iter()
                .map(|&n| (format!("{n} substeps"), with(&|p| p.solver_iterations = n)))
                .collect(),
        );
        family(
            "PGS iterations",
            2,
            [1u32, 2, 4]
                .iter()
                .map(|&n| {
                    (
                        format!("{n} PGS iterations"),
                        with(&|p| p.pgs_iterations = n),
                    )
                })
                .collect(),
        );
        family(
            "contact natural frequency",
            3,
            [60.0, 120.0, 240.0, 480.0]
                .iter()
                .map(|&f| (format!("{f} Hz"), with(&|p| p.contact_frequency = f)))
                .collect(),
        );
        family(
            "contact damping ratio (no finer end: the default is the reference)",
            1,
            [5.0, 10.0, 20.0]
                .iter()
                .map(|&z| (format!("damping {z}"), with(&|p| p.contact_damping = z)))
                .collect(),
        );
        family(
            "prediction distance (no finer end: the default is the reference)",
            1,
            [0.01, 0.02, 0.05]
                .iter()
                .map(|&x| {
                    (
                        format!("prediction {x}"),
                        with(&|p| p.prediction_distance = x),
                    )
                })
                .collect(),
        );
        family(
            "contact recycling (off: every pair recomputed every step, the finest)",
            0,
            [false, true]
                .iter()
                .map(|&r| {
                    (
                        format!("recycling {}", if r { "on" } else { "off" }),
                        with(&|p| p.contact_recycling = r),
                    )
                })
                .collect(),
        );
        family(
            "sleep thresholds (× the default's 0.05 radii/s and 0.5 rad/s)",
            0,
            [0.25, 0.5, 1.0, 4.0]
                .iter()
                .map(|&k| {
                    (
                        format!("thresholds × {k}"),
                        with(&|p| {
                            p.sleep_linear = DynamicsParams::DEFAULT.sleep_linear * k;
                            p.sleep_angular = DynamicsParams::DEFAULT.sleep_angular * k
                        }),
                    )
                })
                .collect(),
        );
        family(
            "sleep duration",
            3,
            [0.05, 0.1, 0.2, 0.4]
                .iter()
                .map(|&t| (format!("{t} s"), with(&|p| p.time_until_sleep = t)))
                .collect(),
        );
        family(
            "sleep speed judged at",
            1,
            [SleepSpeed::CentreOfMass, SleepSpeed::FarthestPoint]
                .iter()
                .map(|&s| (format!("{s:?}"), with(&|p| p.sleep_speed = s)))
                .collect(),
        );
        family(
            "bond tolerance = contact tolerance (radii; no finer end: the default is the reference)",
            2,
            [0.005, 0.01, 0.02, 0.05]
                .iter()
                .map(|&t| (format!("contact_tol {t}"), with(&|p| p.contact_tol = t)))
                .collect(),
        );
        rows
    }

    /// The rows run at μ = 0 too: the switches the packing was found to depend on, and the
    /// time step and substeps the default is chosen on.
    fn frictionless(row: &Row) -> bool {
        [
            "contact recycling",
            "bond tolerance",
            "substeps",
            "dt, the default's",
        ]
        .iter()
        .any(|f| row.family.starts_with(f))
    }

    pub fn run(quick: bool) -> String {
        let (discs, gens, nseeds) = if quick { (300, 4, 2) } else { (1200, 10, 10) };
        let seeds: Vec<u64> = (1..=nseeds).collect();
        let t_all = std::time::Instant::now();
        let mut md = String::new();
        let _ = write!(
            md,
            "# Whole-run statistics of the dynamics against its numerical settings\n\n\
Written by `crumble bench dynamics-convergence{}` (src/studies/dynamics_convergence.rs) in {{SECONDS}} s, release build, runs spread over the machine's cores (each run on one thread).\n\n\
System: {discs} discs, width 60, mesh 10, {gens} generations (the shipped `scenes/dynamics_small.ron`), whole runs (generation 0 sedimented by the same dynamics), seeds {}–{}. Each row changes one setting of the default `Dynamics` alone (rows of another `dt` scale `max_steps` to cap the same simulated time, {:.0} s). Per run: the bulk solid fraction, the mean fragment mass and the mean surface height averaged over generations {}–{gens}, and the shares of the fragments of generations 1–{gens} frozen by the step cap and overlapping the deposit beyond `contact_tol`; mean ± standard error over the seeds. Δ = (row − reference) / combined standard error, the reference (**ref**) being the finest value of the family's setting, or the default (*) where the setting has no finer end. ✓: every |Δ| ≤ 1 (the criterion of the default's choice; with five statistics and no real change it holds only about 0.68⁵ ≈ 15 % of the time, so a missing ✓ alone is no evidence of a change). p (χ²): the probability of a χ² = Σ Δ² at least as large over the statistics that vary, were the row's setting no different from the reference's (the rows' seeds are independent runs); ≈: p ≥ 0.05, consistent with no change at the 5 % level. Cost: mean CPU seconds of a run's thread.\n\n",
            if quick { " --quick" } else { "" },
            seeds[0],
            seeds[seeds.len() - 1],
            DynamicsParams::DEFAULT.max_steps as f64 * DynamicsParams::DEFAULT.dt,
            gens / 2 + 1,
        );
        let all = rows();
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
                    let s = one_run(discs, gens, seed, &p);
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
                "## μ = {mu}\n\n| family | setting | {} | cost (s) | p (χ²) | |\n|---|---|{}---:|---:|---|\n",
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
                for j in i..end {
                    let s = summary(&per_row[j]);
                    let cost = per_row[j].iter().map(|r| r.cpu).sum::<f64>() / seeds.len() as f64;
                    let ds: Vec<f64> = (0..5).map(|k| delta(s[k], ref_stats[k])).collect();
                    let within = ds.iter().all(|d| d.abs() <= 1.0 || d.is_nan());
                    // χ² over the statistics that vary (a share that is 0 ± 0 in both rows
                    // says nothing).
                    let varying: Vec<f64> = (0..5)
                        .filter(|&k| s[k].1 > 0.0 || ref_stats[k].1 > 0.0)
                        .map(|k| ds[k])
                        .collect();
                    let chi2: f64 = varying.iter().map(|d| d * d).sum();
                    let p_value = super::chi2_sf(chi2, varying.len());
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
