//! The lattice model's observables (Figs. 7–8 of the paper): the steady bulk density ν
//! and its relaxation time n0, and the box-counting dimension below the mesh size.
//! Declared here as data: [`COLUMNS`], [`QUANTITIES`] and [`FIGURES`], as the off-lattice
//! model's ([`super::offlattice`]).

use super::figures::{
    deviation_plot, exponent_panel, fit_line, log_log, output_dirs, pm, relaxation_plot,
    relaxation_time_panel, SysOf,
};
use super::quantities::{
    column_keys, fit_all, run_row, z_quantity, Extract, Fit, Fitted, FittedQuantity, RunColumn,
};
use super::relax::{relax_with, steady_mean, Relaxed};
use super::runs::Run;
use super::systematics::Choices;
use super::table::{csv_write, n, ModelAnalysis, Table};
use crate::core::paper;
use crate::io::plot::{self as plots, power_line, Panel, Series};
use crate::studies::reproduce::fit;
use std::path::Path;

/// What the lattice analysis derives once per run: the relaxation of its bulk density ν_n
/// (`density_bulk`), which sets the steady state, and those of its height h_n and of its
/// number of fragments, whose relaxation times are fitted as well (the paper's n0 ∝ l
/// does not say of which observable; they differ on the lattice).
pub(super) struct LatticeRun {
    rel: Relaxed,
    rel_h: Relaxed,
    rel_fragments: Relaxed,
}

/// The columns of `tables/lattice_runs.csv` and of each run in analysis.json, after the
/// relaxation columns both models share.
pub(super) const COLUMNS: &[RunColumn<LatticeRun>] = &[
    RunColumn {
        key: "nu_inf",
        value: Extract::Run(|_, d| d.rel.fit.map_or(f64::NAN, |f| f.h_inf)),
    },
    RunColumn {
        key: "nu",
        value: Extract::Run(|r, d| steady_mean(r.column("density_bulk"), d.rel.steady_start)),
    },
    RunColumn {
        key: "h_steady",
        value: Extract::Run(|r, d| {
            steady_mean(r.column("height_mean_surface"), d.rel.steady_start)
        }),
    },
    // Box counting of the bulk slab of the last generation over 2 ≤ ε ≤ l/2.
    RunColumn {
        key: "boxcount_d_f",
        value: Extract::Run(|r, _| {
            r.boxcount
                .as_ref()
                .map_or(f64::NAN, |c| fit::box_dimension(c, 2.0, r.mesh / 2.0))
        }),
    },
    // n0 of one exponential from n_s of h_n and of the number of fragments.
    RunColumn {
        key: "n0_h",
        value: Extract::Run(|_, d| d.rel_h.fit.map_or(f64::NAN, |f| f.n0)),
    },
    RunColumn {
        key: "n0_fragments",
        value: Extract::Run(|_, d| d.rel_fragments.fit.map_or(f64::NAN, |f| f.n0)),
    },
    RunColumn {
        key: "seconds",
        value: Extract::Run(|r, _| r.seconds),
    },
];

/// The lattice quantities of the report, in its order.
pub(super) const QUANTITIES: &[FittedQuantity] = &[
    FittedQuantity {
        key: "nu_exponent",
        what: "steady bulk density ν ∝ l^(d_f − 2) (Fig. 7)",
        fit: Fit::Exponent("nu"),
        paper: paper::LATTICE_NU_EXPONENT,
        paper_note: "Fig. 7",
        plot: Some("fig7_density"),
    },
    FittedQuantity {
        key: "boxcount_d_f",
        what: "box-counting dimension below l (Fig. 8)",
        fit: Fit::AtLargestMesh {
            column: "boxcount_d_f",
            range: |l| format!("l = {}, 2 ≤ ε ≤ l/2 = {}", n(l), n(l / 2.0)),
            alt_range: |l| format!("l = {}, 2 ≤ ε ≤ {}", n(l), n(l / 2.0)),
        },
        paper: paper::LATTICE_BOXCOUNT_D_F,
        paper_note: "Fig. 8",
        plot: Some("fig8_boxcount"),
    },
    z_quantity(0, "lattice_relaxation_time"),
    z_quantity(1, "lattice_relaxation_time"),
    z_quantity(2, "lattice_relaxation_time"),
    z_quantity(3, "lattice_relaxation_time"),
    z_quantity(4, "lattice_relaxation_time"),
    z_quantity(5, "lattice_relaxation_time"),
    FittedQuantity {
        key: "z_h",
        what: "n0 ∝ l^z, n0 of h_n (one exponential from n_s)",
        fit: Fit::Exponent("n0_h"),
        paper: paper::Z,
        paper_note: "z = 1",
        plot: None,
    },
    FittedQuantity {
        key: "z_fragments",
        what: "n0 ∝ l^z, n0 of the number of fragments (one exponential from n_s)",
        fit: Fit::Exponent("n0_fragments"),
        paper: paper::Z,
        paper_note: "z = 1",
        plot: None,
    },
];

/// The lattice figures (`plots/<stem>.*`) and their captions in REPORT.md.
pub(super) const FIGURES: &[(&str, &str)] = &[
    ("fig7_density", "Fig. 7: ν(l), lattice"),
    (
        "fig8_boxcount",
        "Fig. 8: box counting and local slopes, lattice",
    ),
    ("lattice_relaxation_time", "n0(l), lattice"),
    (
        "lattice_density_deviation",
        "|ν_n − ν_∞| against n on a log axis, lattice",
    ),
    (
        "lattice_density_relaxation",
        "ν_n against n for every mesh, lattice",
    ),
];

const MESH: &str = "mesh size l (lattice constants)";

/// The lattice analysis; writes its tables and plots under `out`.
pub fn lattice(runs: &[Run], out: &Path) -> Result<ModelAnalysis, String> {
    lattice_with(runs, Some(out), &Choices::NOMINAL, &SysOf::new())
}

/// The lattice analysis under the choices `c`; its tables and plots under `out` if given.
/// The plots' legends show the systematic uncertainties `sys` beside the statistical ones.
pub fn lattice_with(
    runs: &[Run],
    out: Option<&Path>,
    c: &Choices,
    sys: &SysOf,
) -> Result<ModelAnalysis, String> {
    let mut t = Table::new(runs);
    for r in runs {
        let d = LatticeRun {
            rel: relax_with(r.column("density_bulk"), c),
            rel_h: relax_with(r.column("height_mean_surface"), c),
            rel_fragments: relax_with(r.column("fragments"), c),
        };
        t.insert(r, run_row(r, &d.rel, &d, COLUMNS));
    }
    let fitted = fit_all(QUANTITIES, FIGURES, &t);
    let keys = column_keys(COLUMNS);
    if let Some(out) = out {
        let (tables, plots_dir) = output_dirs(out)?;
        t.write_runs(&tables.join("lattice_runs.csv"), runs, &keys)?;
        csv_write(
            &tables.join("lattice_boxcount.csv"),
            "mesh,seed,epsilon,boxes,local_slope_to_2epsilon",
            &boxcount_rows(runs),
        )?;
        draw(&plots_dir, runs, &t, &fitted, sys)?;
    }
    let system = t.system(runs, "particles");
    Ok(t.finish("lattice", fitted.quantities, system, &keys, FIGURES))
}

/// `tables/lattice_boxcount.csv`: every run's box counts with their local slopes.
fn boxcount_rows(runs: &[Run]) -> Vec<String> {
    let mut rows = Vec::new();
    for r in runs {
        if let Some(c) = &r.boxcount {
            let slopes = fit::local_slopes(c);
            for (i, &(e, b)) in c.iter().enumerate() {
                let s = slopes.get(i).map_or(f64::NAN, |x| x.1);
                rows.push(format!(
                    "{},{},{},{},{}",
                    n(r.mesh),
                    r.seed,
                    n(e),
                    n(b),
                    n(s)
                ));
            }
        }
    }
    rows
}

/// Every lattice figure of [`FIGURES`] into `plots_dir`.
fn draw(
    plots_dir: &Path,
    runs: &[Run],
    t: &Table,
    fitted: &Fitted,
    sys: &SysOf,
) -> Result<(), String> {
    let (nu_e, nu_p) = (fitted.get("nu_exponent"), fitted.prefactor("nu_exponent"));
    plots::figure(
        &plots_dir.join("fig7_density"),
        &[exponent_panel(
            t,
            "nu",
            ["Fig. 7: steady-state bulk density, lattice", MESH, "ν"],
            "crumble, mean ± se over seeds",
            fit_line(
                format!(
                    "fit slope {}",
                    pm(nu_e.key, nu_e.value.value, nu_e.value.se, 3, sys)
                ),
                &nu_e,
                nu_p,
                &t,
            ),
            (
                "paper: slope −0.387 (slope only)",
                paper::LATTICE_NU_EXPONENT.value,
            ),
        )],
    )?;
    boxcount_figure(plots_dir, runs, t)?;
    plots::figure(
        &plots_dir.join("lattice_relaxation_time"),
        &[relaxation_time_panel(
            t,
            "Lattice: relaxation time of ν",
            MESH,
            fitted,
            sys,
        )],
    )?;
    relaxation_plot(
        &plots_dir.join("lattice_density_relaxation"),
        runs,
        &t,
        "density_bulk",
        "Lattice: bulk density ν_n, mean over seeds",
        "ν_n",
        "nu_inf",
    )?;
    deviation_plot(
        &plots_dir.join("lattice_density_deviation"),
        runs,
        &t,
        "density_bulk",
        "Lattice: |ν_n − ν_∞|, mean over seeds (ν_∞ the steady mean)",
        "|ν_n − ν_∞|",
        "nu",
    )?;
    Ok(())
}

/// Fig. 8: box counts (mean over seeds) and local slopes, per mesh.
fn boxcount_figure(plots_dir: &Path, runs: &[Run], t: &Table) -> Result<(), String> {
    let lmax = t.largest_mesh();
    let mut counts_series = Vec::new();
    let mut slope_series = Vec::new();
    for &l in &t.meshes {
        let rs: Vec<&Run> = runs
            .iter()
            .filter(|r| r.mesh == l && r.boxcount.is_some())
            .collect();
        if rs.is_empty() {
            continue;
        }
        let k = rs
            .iter()
            .map(|r| r.boxcount.as_ref().unwrap().len())
            .min()
            .unwrap();
        let mean: Vec<(f64, f64)> = (0..k)
            .map(|i| {
                let e = rs[0].boxcount.as_ref().unwrap()[i].0;
                let b = rs
                    .iter()
                    .map(|r| r.boxcount.as_ref().unwrap()[i].1)
                    .sum::<f64>()
                    / rs.len() as f64;
                (e, b)
            })
            .collect();
        slope_series.push(Series::line(
            format!("l = {}", n(l)),
            fit::local_slopes(&mean)
                .into_iter()
                .map(|(e, s)| (e / l, s))
                .collect(),
        ));
        counts_series.push(Series::line(format!("l = {}", n(l)), mean));
    }
    if let Some((e1, b1)) = counts_series.last().and_then(|s| s.points.get(1).copied()) {
        counts_series.push(Series::paper(
            "paper: d_f = 1.5 below l (slope only)",
            power_line(b1 * e1.powf(1.5), -1.5, 1.0, lmax),
        ));
    }
    slope_series.push(Series::paper(
        "paper: 1.5 below l",
        vec![(1.0 / lmax, 1.5), (1.0, 1.5)],
    ));
    let slopes = Panel {
        title: "local slopes log2 N(ε)/N(2ε)".into(),
        x_label: "√(ε·2ε) / l".into(),
        y_label: "local dimension".into(),
        log_x: true,
        log_y: false,
        series: slope_series,
    };
    plots::figure(
        &plots_dir.join("fig8_boxcount"),
        &[
            log_log(
                "Fig. 8: box counting, bulk slab, last generation",
                "box size ε (lattice constants)",
                "boxes N(ε)",
                counts_series,
            ),
            slopes,
        ],
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// Runs whose h_n relaxes with n0 = l / 4, their number of fragments with
    /// n0 = 2 l^0.8 and their ν_n with n0 = 3 (no l): exact exponentials from n = 1.
    fn runs() -> Vec<Run> {
        let mut out = Vec::new();
        for l in [16.0, 32.0, 64.0, 128.0] {
            for seed in 1..=3 {
                let g = 400u32;
                let series = |inf: f64, a: f64, n0: f64| -> Vec<f64> {
                    (0..=g)
                        .map(|n| match n {
                            0 => inf - 2.0 * a,
                            _ => inf - a * (-(n as f64 - 1.0) / n0).exp(),
                        })
                        .collect()
                };
                let mut columns = BTreeMap::new();
                columns.insert("generation".into(), (0..=g).map(f64::from).collect());
                columns.insert("height_mean_surface".into(), series(500.0, 200.0, l / 4.0));
                columns.insert("fragments".into(), series(900.0, 300.0, 2.0 * l.powf(0.8)));
                columns.insert("density_bulk".into(), series(0.3, 0.1, 3.0));
                out.push(Run {
                    mesh: l,
                    seed,
                    generations: g,
                    width: 1024.0,
                    size: 1e5,
                    columns,
                    masses: Vec::new(),
                    boxcount: None,
                    seconds: 1.0,
                });
            }
        }
        out
    }

    #[test]
    fn the_relaxation_exponents_of_h_and_of_the_fragments_are_those_of_their_own_n0() {
        let m = lattice_with(&runs(), None, &Choices::NOMINAL, &SysOf::new()).unwrap();
        let z = |key: &str| {
            m.quantities
                .iter()
                .find(|q| q.key == key)
                .unwrap_or_else(|| panic!("no {key}"))
                .value
                .value
        };
        // Exact exponentials: n0 ∝ l (h), ∝ l^0.8 (fragments), constant (ν).
        assert!((z("z_h") - 1.0).abs() < 1e-3, "z_h = {}", z("z_h"));
        assert!(
            (z("z_fragments") - 0.8).abs() < 1e-3,
            "z_fragments = {}",
            z("z_fragments")
        );
        assert!(z("z_exp").abs() < 1e-3, "z_exp = {}", z("z_exp"));
    }
}
