//! The off-lattice model's observables (Figs. 2–5 of the paper): the asymptotic filling
//! height h_∞ and relaxation time n0, the masses per portion and per fragment, the
//! fragment mass distribution f(m) with its dust exponent τ and chunk mass m_c, and the
//! bulk solid fraction.

use super::figures::{
    anchored, deviation_plot, exponent_panel, fit_line, log_log, output_dirs, pm, points,
    relaxation_plot, relaxation_time_panel, SysOf,
};
use super::relax::{relax_with, steady_histogram, steady_mean, steady_share, sum_from};
use super::runs::Run;
use super::systematics::Choices;
use super::table::{csv_write, key, mesh_range, n, upper, ModelAnalysis, Quantity, Table};
use crate::core::paper;
use crate::studies::reproduce::fit::{self, Estimate};
use crate::studies::reproduce::plots::{self, power_line, Series};
use std::collections::BTreeMap;
use std::path::Path;

/// The columns of `tables/offlattice_runs.csv` and of each run in analysis.json.
const RUN_KEYS: [&str; 30] = [
    "generations",
    "n0",
    "n_int",
    "n_frac",
    "n_slow",
    "n_fast",
    "slow_share",
    "relaxation_times",
    "fit_start",
    "steady_start",
    "h_inf",
    "h_inf_2com",
    "n0_2com",
    "h_steady",
    "solid_fraction",
    "portion_mass",
    "fragment_mass",
    "fragments_per_portion",
    "tau",
    "m_c",
    "seconds",
    "jammed_share",
    "jammed_hooked_share",
    "hanging_share",
    "frozen_cap_share",
    "step_cap_share",
    "frozen_cap_count",
    "step_cap_count",
    "violations",
    "seconds_per_disc_generation",
];

const MESH: &str = "mesh size l (mean radii)";

/// a / b per generation, NaN where b is 0.
fn ratio(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter()
        .zip(b)
        .map(|(x, y)| if *y > 0.0 { x / y } else { f64::NAN })
        .collect()
}

/// The off-lattice analysis; writes its tables and plots under `out`.
pub fn offlattice(runs: &[Run], out: &Path) -> Result<ModelAnalysis, String> {
    offlattice_with(runs, Some(out), &Choices::NOMINAL, &SysOf::new())
}

/// The off-lattice analysis under the choices `c`; its tables and plots under `out` if
/// given (a variant of the systematic spread writes none); the plots' legends show the
/// systematic uncertainties `sys` beside the statistical ones.
pub fn offlattice_with(
    runs: &[Run],
    out: Option<&Path>,
    c: &Choices,
    sys: &SysOf,
) -> Result<ModelAnalysis, String> {
    let mut t = Table::new(runs);
    let mut dists: BTreeMap<(u64, u64), fit::MassDistribution> = BTreeMap::new();
    let mut relax_rows = Vec::new();
    for r in runs {
        let col = |c: &str| r.columns.get(c).cloned().unwrap_or_default();
        let h = col("height_mean_surface");
        let rel = relax_with(&h, c);
        let rel2 = relax_with(&col("height_2com"), c);
        let st = rel.steady_start;
        let discs = col("discs");
        let portions = col("portions");
        let frags = col("fragments");
        let mut m = BTreeMap::new();
        let f = rel.fit;
        m.insert("h_inf", f.map_or(f64::NAN, |f| f.h_inf));
        m.insert("n0", f.map_or(f64::NAN, |f| f.n0));
        super::relax::insert_times(&mut m, &rel);
        m.insert("h_inf_2com", rel2.fit.map_or(f64::NAN, |f| f.h_inf));
        m.insert("n0_2com", rel2.fit.map_or(f64::NAN, |f| f.n0));
        m.insert("relaxation_times", rel.relaxation_times);
        m.insert("steady_start", st as f64);
        m.insert("fit_start", rel.fit_start as f64);
        m.insert("generations", r.generations as f64);
        m.insert("h_steady", steady_mean(&h, st));
        m.insert(
            "solid_fraction",
            steady_mean(&col("solid_fraction_bulk"), st),
        );
        let pm = steady_mean(&ratio(&discs, &portions), st);
        m.insert("portion_mass", pm);
        m.insert("fragment_mass", steady_mean(&ratio(&discs, &frags), st));
        m.insert(
            "fragments_per_portion",
            steady_mean(&ratio(&frags, &portions), st),
        );
        m.insert("seconds", r.seconds);
        // Rest kinds of the steady state as shares of its fragments, the capped and
        // faulty outcomes as counts over every generation (the initial sedimentation,
        // generation 0, included), and the cost per disc and
        // generation (each generation's `seconds`: settling and cutting; generation 0,
        // the initial packing, left out).
        for (k, c) in [
            ("jammed_share", "jammed"),
            ("jammed_hooked_share", "jammed_hooked"),
            ("hanging_share", "hanging"),
            ("frozen_cap_share", "frozen_cap"),
            ("step_cap_share", "step_cap"),
        ] {
            m.insert(k, steady_share(&col(c), &frags, st));
        }
        for (k, c) in [
            ("frozen_cap_count", "frozen_cap"),
            ("step_cap_count", "step_cap"),
            ("violations", "violations"),
        ] {
            m.insert(k, sum_from(&col(c), 0));
        }
        m.insert(
            "seconds_per_disc_generation",
            sum_from(&col("seconds"), 1) / sum_from(&discs, 1),
        );
        let d = fit::log_binned_with(&steady_histogram(r, st), c.bins_per_octave);
        m.insert("tau", fit::dust_tau(&d, c.dust_lo, pm / c.dust_hi_div));
        dists.insert(key(r.mesh, r.seed), d);
        t.insert(r, m);
        for (g, v) in h.iter().enumerate() {
            let fitted = f.map_or(f64::NAN, |f| {
                if g >= rel.fit_start {
                    f.h_inf - f.a * (-((g - rel.fit_start) as f64) / f.n0).exp()
                } else {
                    f64::NAN
                }
            });
            relax_rows.push(format!(
                "{},{},{g},{},{}",
                n(r.mesh),
                r.seed,
                n(*v),
                n(fitted)
            ));
        }
    }
    let lmax = t.largest_mesh();
    // τ of each seed from the largest mesh; m_c of every run with its seed's τ.
    let taus: BTreeMap<u64, f64> = t
        .seeds
        .iter()
        .map(|&s| (s, t.get(lmax, s, "tau")))
        .collect();
    let tau_of = |s: u64| taus.get(&s).copied().unwrap_or(f64::NAN);
    for l in t.meshes.clone() {
        for s in t.seeds.clone() {
            let pm = t.get(l, s, "portion_mass");
            let mc = dists.get(&key(l, s)).map_or(f64::NAN, |d| {
                fit::chunk_mass_with(d, tau_of(s), pm / c.dust_hi_div, c.chunk)
            });
            t.set(l, s, "m_c", mc);
        }
    }
    let meshes = &t.meshes;
    let (alpha, alpha_pref) = t.exponent(
        "alpha",
        "h_∞ ∝ l^α (Fig. 2)",
        "h_inf",
        (
            paper::ALPHA.value,
            paper::ALPHA.se,
            "best fit; ± from d_f = 1.67 ± 0.03",
        ),
    );
    let (alpha2, _) = t.exponent(
        "alpha_2com",
        "α from height_2com (check)",
        "h_inf_2com",
        (paper::ALPHA.value, paper::ALPHA.se, "as α"),
    );
    let zs = super::table::z_quantities(&t);
    let alpha_seeds: Vec<f64> = t
        .per_seed("h_inf")
        .iter()
        .map(|y| fit::power_law(meshes, y).map_or(f64::NAN, |p| 2.0 - p.exponent))
        .collect();
    let d_f = Quantity::new(
        "d_f",
        "d_f = 2 − α",
        fit::mean_se(&alpha_seeds),
        (paper::D_F.value, paper::D_F.se, "Eq. (3)"),
        t.mesh_range(),
        alpha.alt.as_ref().map(|(e, r)| {
            (
                Estimate {
                    value: 2.0 - e.value,
                    ..*e
                },
                r.clone(),
            )
        }),
    );
    let (pme, _) = t.exponent(
        "portion_mass_exponent",
        "M/N_p ∝ l^d_f, portions counted in the cut",
        "portion_mass",
        (paper::D_F.value, paper::D_F.se, "= d_f"),
    );
    let (fme, fme_pref) = t.exponent(
        "fragment_mass_exponent",
        "M/N_f ∝ l (Fig. 3)",
        "fragment_mass",
        (
            paper::FRAGMENT_MASS_EXPONENT.value,
            paper::FRAGMENT_MASS_EXPONENT.se,
            "M/N_f ∝ l",
        ),
    );
    let (fpp, _) = t.exponent(
        "fragments_per_portion_exponent",
        "N_f/N_p ∝ l^(d_f − 1), Eq. (4)",
        "fragments_per_portion",
        (
            paper::FRAGMENTS_PER_PORTION_EXPONENT.value,
            paper::FRAGMENTS_PER_PORTION_EXPONENT.se,
            "d_f − 1",
        ),
    );
    let tau = t.at_largest_mesh(
        "tau",
        "dust exponent τ (Fig. 4)",
        "tau",
        (
            paper::TAU.value,
            paper::TAU.se,
            "from d_f (2 − τ) = 1 with d_f = 1.695",
        ),
        format!("l = {}, 1 ≤ m ≤ (M/N_p)/10", n(lmax)),
        |l2| format!("l = {}", n(l2)),
    );
    let mc_seed = t.per_seed("m_c");
    let (mce, mcp) = t.exponent(
        "m_c_exponent",
        "m_c ∝ l^d_f (Fig. 5)",
        "m_c",
        (
            paper::M_C_EXPONENT.value,
            paper::M_C_EXPONENT.se,
            "m_c = 0.304 l^1.695",
        ),
    );
    let mc_pref = Quantity::new(
        "m_c_prefactor",
        "prefactor of m_c (Fig. 5)",
        mcp,
        (
            paper::M_C_PREFACTOR.value,
            paper::M_C_PREFACTOR.se,
            "m_c = 0.304 l^1.695",
        ),
        format!("{}, meshes with an interior maximum", t.mesh_range()),
        upper(meshes, &mc_seed).map(|(m, y)| (fit::power_law_over_seeds(&m, &y).1, mesh_range(&m))),
    );
    // d_f (2 − τ) of each seed, d_f its m_c exponent over `meshes`.
    let scaling = |meshes: &[f64], mc_seed: &[Vec<f64>]| -> Estimate {
        let v: Vec<f64> = t
            .seeds
            .iter()
            .zip(mc_seed)
            .map(|(&s, y)| {
                fit::power_law(meshes, y).map_or(f64::NAN, |p| p.exponent * (2.0 - tau_of(s)))
            })
            .collect();
        fit::mean_se(&v)
    };
    let scaling_q = Quantity::new(
        "scaling_relation",
        "d_f (2 − τ), d_f = m_c exponent, Eq. (6)",
        scaling(meshes, &mc_seed),
        (1.0, 0.0, "d_f (2 − τ) = 1"),
        "as m_c_exponent and tau".into(),
        upper(meshes, &mc_seed).map(|(m, y)| {
            (
                scaling(&m, &y),
                format!("m_c exponent over {}", mesh_range(&m)),
            )
        }),
    );
    let (sfe, _) = t.exponent(
        "solid_fraction_exponent",
        "bulk solid fraction ∝ l^(d_f − 2)",
        "solid_fraction",
        (
            paper::SOLID_FRACTION_EXPONENT.value,
            paper::SOLID_FRACTION_EXPONENT.se,
            "implied: d_f − 2 with d_f = 1.67 ± 0.03",
        ),
    );

    if let Some(out) = out {
        let (tables, plots_dir) = output_dirs(out)?;
        t.write_runs(&tables.join("offlattice_runs.csv"), runs, &RUN_KEYS)?;
        csv_write(
            &tables.join("offlattice_relaxation.csv"),
            "mesh,seed,generation,height_mean_surface,fit",
            &relax_rows,
        )?;
        t.write_per_mesh(&tables.join("offlattice_per_mesh.csv"), &RUN_KEYS)?;

        let (l0, l1) = (meshes[0], lmax);
        plots::figure(
            &plots_dir.join("fig2_height"),
            &[
                exponent_panel(
                    &t,
                    "h_inf",
                    [
                        "Fig. 2: asymptotic filling height",
                        MESH,
                        "h_∞ (mean radii)",
                    ],
                    "crumble, mean ± se over seeds",
                    fit_line(
                        format!(
                            "fit α = {}",
                            pm("alpha", alpha.value.value, alpha.value.se, 3, sys)
                        ),
                        &alpha,
                        alpha_pref,
                        &t,
                    ),
                    ("paper: α = 0.327 (slope only)", paper::ALPHA.value),
                ),
                relaxation_time_panel(&t, "Fig. 2 inset: relaxation time", MESH, &zs, sys),
            ],
        )?;
        let (pp, pe) = points(&t, "portion_mass");
        plots::figure(
            &plots_dir.join("fig3_fragment_mass"),
            &[
                exponent_panel(
                    &t,
                    "fragment_mass",
                    [
                        "Fig. 3: mean fragment mass, steady state",
                        MESH,
                        "M/N_f (discs)",
                    ],
                    "crumble",
                    fit_line(
                        format!(
                            "fit slope {}",
                            pm(fme.key, fme.value.value, fme.value.se, 3, sys)
                        ),
                        &fme,
                        fme_pref,
                        &t,
                    ),
                    ("paper: M/N_f ∝ l (slope only)", 1.0),
                ),
                log_log(
                    "Eq. (3): mass per portion",
                    MESH,
                    "M/N_p (discs)",
                    vec![
                        Series::points(
                            format!(
                                "crumble, slope {}",
                                pm(pme.key, pme.value.value, pme.value.se, 3, sys)
                            ),
                            pp.clone(),
                            pe,
                        ),
                        Series::paper(
                            "paper: d_f = 1.67 (slope only)",
                            anchored(&pp, paper::D_F.value, l0, l1),
                        ),
                    ],
                ),
            ],
        )?;
        // Fig. 4: f(m) pooled over seeds per mesh, and the collapse.
        let mut f_series = Vec::new();
        let mut c_series = Vec::new();
        let tau_v = tau.value.value;
        let mcs = t.per_mesh("m_c");
        for (i, &l) in meshes.iter().enumerate() {
            let mut h: BTreeMap<u64, u64> = BTreeMap::new();
            for r in runs.iter().filter(|r| r.mesh == l) {
                let st = t.get(l, r.seed, "steady_start") as usize;
                for (m, c) in steady_histogram(r, st) {
                    *h.entry(m).or_default() += c;
                }
            }
            let d = fit::log_binned(&h.into_iter().collect::<Vec<_>>());
            let p: Vec<(f64, f64)> = d.m.iter().copied().zip(d.f.iter().copied()).collect();
            f_series.push(Series::line(format!("l = {}", n(l)), p.clone()));
            let mc = mcs[i].value;
            if mc.is_finite() && tau_v.is_finite() {
                c_series.push(Series::line(
                    format!("l = {}", n(l)),
                    p.iter()
                        .map(|&(m, f)| (m / mc, m.powf(tau_v) * f))
                        .collect(),
                ));
            }
        }
        let anchor_f = f_series.last().and_then(|s| s.points.first().copied());
        let mmax = f_series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .fold(1.0, f64::max);
        if let Some((m1, f1)) = anchor_f {
            f_series.push(Series::paper(
                "paper: m^−1.41 dust (slope only)",
                power_line(f1 * m1.powf(paper::TAU.value), -paper::TAU.value, 1.0, mmax),
            ));
        }
        plots::figure(
            &plots_dir.join("fig4_mass_distribution"),
            &[
                log_log(
                    "Fig. 4: fragment mass distribution, steady state",
                    "fragment mass m (discs)",
                    "f(m)",
                    f_series,
                ),
                log_log(
                    &format!("Fig. 4 inset: collapse, τ = {tau_v:.3}, measured m_c"),
                    "m / m_c",
                    "m^τ f(m)",
                    c_series,
                ),
            ],
        )?;
        let (cp, ce) = points(&t, "m_c");
        plots::figure(
            &plots_dir.join("fig5_chunk_mass"),
            &[log_log(
                "Fig. 5: chunk mass",
                MESH,
                "m_c (discs)",
                vec![
                    Series::points("crumble", cp, ce),
                    fit_line(
                        format!("fit {:.3} l^{:.3}", mcp.value, mce.value.value),
                        &mce,
                        mcp,
                        &t,
                    ),
                    Series::paper(
                        "paper: 0.304 l^1.695",
                        power_line(
                            paper::M_C_PREFACTOR.value,
                            paper::M_C_EXPONENT.value,
                            l0,
                            l1,
                        ),
                    ),
                ],
            )],
        )?;
        let (sp, se) = points(&t, "solid_fraction");
        plots::figure(
            &plots_dir.join("solid_fraction"),
            &[log_log(
                "Steady-state bulk solid fraction",
                MESH,
                "solid fraction",
                vec![
                    Series::points(
                        format!(
                            "crumble, slope {}",
                            pm(sfe.key, sfe.value.value, sfe.value.se, 3, sys)
                        ),
                        sp.clone(),
                        se,
                    ),
                    Series::paper(
                        "paper (implied): slope d_f − 2 = −0.33",
                        anchored(&sp, -0.33, l0, l1),
                    ),
                ],
            )],
        )?;
        relaxation_plot(
            &plots_dir.join("height_relaxation"),
            runs,
            &t,
            "height_mean_surface",
            "Off-lattice: filling height h_n, mean over seeds",
            "h_n (mean radii)",
            "h_inf",
        )?;
        deviation_plot(
            &plots_dir.join("height_deviation"),
            runs,
            &t,
            "height_mean_surface",
            "Off-lattice: h_∞ − h_n, mean over seeds (h_∞ the steady mean)",
            "h_∞ − h_n (mean radii)",
            "h_steady",
        )?;
    }
    let mut quantities = vec![alpha, alpha2];
    quantities.extend(zs.into_iter().map(|q| q.0));
    quantities.extend([d_f, pme, fme, fpp, tau, mce, mc_pref, scaling_q, sfe]);
    let system = t.system(runs, "discs");
    Ok(t.finish("offlattice", quantities, system, &RUN_KEYS))
}
