//! The off-lattice figures (the paper's Figs. 2–5, the bulk solid fraction, and the
//! relaxation of h_n), drawn from the per-run table and the fitted quantities of
//! [`super::offlattice`]: nothing is fitted here but the lines drawn.

use super::figures::{
    anchored, deviation_plot, exponent_panel, fit_line, log_log, pm, points, relaxation_plot,
    relaxation_time_panel, SysOf,
};
use super::quantities::Fitted;
use super::relax::steady_histogram;
use super::runs::Run;
use super::table::{n, Table};
use crate::core::paper;
use crate::io::plot::{self as plots, power_line, Series};
use crate::studies::reproduce::fit;
use std::collections::BTreeMap;
use std::path::Path;

const MESH: &str = "mesh size l (mean radii)";

/// Every off-lattice figure of [`super::offlattice::FIGURES`] into `plots_dir`.
pub(super) fn draw(
    plots_dir: &Path,
    runs: &[Run],
    t: &Table,
    f: &Fitted,
    sys: &SysOf,
) -> Result<(), String> {
    fig2(plots_dir, t, f, sys)?;
    fig3(plots_dir, t, f, sys)?;
    fig4(plots_dir, runs, t, f)?;
    fig5(plots_dir, t, f)?;
    solid_fraction(plots_dir, t, f, sys)?;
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
    Ok(())
}

/// Fig. 2: h_∞(l) with the fitted α, and the relaxation times (inset).
fn fig2(plots_dir: &Path, t: &Table, f: &Fitted, sys: &SysOf) -> Result<(), String> {
    let (alpha, alpha_pref) = (f.get("alpha"), f.prefactor("alpha"));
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
            relaxation_time_panel(t, "Fig. 2 inset: relaxation time", MESH, f, sys),
        ],
    )?;
    Ok(())
}

/// Fig. 3: M/N_f(l), and M/N_p(l) (Eq. (3)).
fn fig3(plots_dir: &Path, t: &Table, f: &Fitted, sys: &SysOf) -> Result<(), String> {
    let (l0, l1) = (t.meshes[0], t.largest_mesh());
    let fme = f.get("fragment_mass_exponent");
    let fme_pref = f.prefactor("fragment_mass_exponent");
    let pme = f.get("portion_mass_exponent");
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
                (
                    "paper: M/N_f ∝ l (slope only)",
                    paper::FRAGMENT_MASS_EXPONENT.value,
                ),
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
    Ok(())
}

/// Fig. 4: f(m) pooled over seeds per mesh, and the collapse with the fitted τ and each
/// mesh's m_c.
fn fig4(plots_dir: &Path, runs: &[Run], t: &Table, f: &Fitted) -> Result<(), String> {
    let meshes = &t.meshes;
    let tau = f.get("tau");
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
    Ok(())
}

/// Fig. 5: m_c(l), its fit and the paper's m_c = 0.304 l^1.695.
fn fig5(plots_dir: &Path, t: &Table, f: &Fitted) -> Result<(), String> {
    let (l0, l1) = (t.meshes[0], t.largest_mesh());
    let (mce, mcp) = (f.get("m_c_exponent"), f.prefactor("m_c_exponent"));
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
    Ok(())
}

/// The steady-state bulk solid fraction against l, with the slope the paper implies.
fn solid_fraction(plots_dir: &Path, t: &Table, f: &Fitted, sys: &SysOf) -> Result<(), String> {
    let (l0, l1) = (t.meshes[0], t.largest_mesh());
    let sfe = f.get("solid_fraction_exponent");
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
                    anchored(&sp, paper::SOLID_FRACTION_EXPONENT.value, l0, l1),
                ),
            ],
        )],
    )?;
    Ok(())
}
