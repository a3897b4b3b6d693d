//! The lattice model's observables (Figs. 7–8 of the paper): the steady bulk density ν
//! and its relaxation time n0, and the box-counting dimension below the mesh size.

use super::figures::{
    deviation_plot, exponent_panel, fit_line, log_log, output_dirs, pm, relaxation_plot,
    relaxation_time_panel, SysOf,
};
use super::relax::{relax_with, steady_mean};
use super::runs::Run;
use super::systematics::Choices;
use super::table::{csv_write, n, ModelAnalysis, Table};
use crate::core::paper;
use crate::studies::reproduce::fit;
use crate::studies::reproduce::plots::{self, power_line, Panel, Series};
use std::collections::BTreeMap;
use std::path::Path;

/// The columns of `tables/lattice_runs.csv` and of each run in analysis.json.
const RUN_KEYS: [&str; 15] = [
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
    "nu_inf",
    "nu",
    "h_steady",
    "boxcount_d_f",
    "seconds",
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
    let lmax = t.largest_mesh();
    let mut bc_rows = Vec::new();
    for r in runs {
        let col = |c: &str| r.columns.get(c).cloned().unwrap_or_default();
        let nu = col("density_bulk");
        let rel = relax_with(&nu, c);
        let mut m = BTreeMap::new();
        m.insert("nu_inf", rel.fit.map_or(f64::NAN, |f| f.h_inf));
        m.insert("n0", rel.fit.map_or(f64::NAN, |f| f.n0));
        super::relax::insert_times(&mut m, &rel);
        m.insert("relaxation_times", rel.relaxation_times);
        m.insert("steady_start", rel.steady_start as f64);
        m.insert("fit_start", rel.fit_start as f64);
        m.insert("generations", r.generations as f64);
        m.insert("nu", steady_mean(&nu, rel.steady_start));
        m.insert(
            "h_steady",
            steady_mean(&col("height_mean_surface"), rel.steady_start),
        );
        let d = r
            .boxcount
            .as_ref()
            .map_or(f64::NAN, |c| fit::box_dimension(c, 2.0, r.mesh / 2.0));
        m.insert("boxcount_d_f", d);
        m.insert("seconds", r.seconds);
        if let Some(c) = &r.boxcount {
            let slopes = fit::local_slopes(c);
            for (i, &(e, b)) in c.iter().enumerate() {
                let s = slopes.get(i).map_or(f64::NAN, |x| x.1);
                bc_rows.push(format!(
                    "{},{},{},{},{}",
                    n(r.mesh),
                    r.seed,
                    n(e),
                    n(b),
                    n(s)
                ));
            }
        }
        t.insert(r, m);
    }
    let (nu_e, nu_p) = t.exponent(
        "nu_exponent",
        "steady bulk density ν ∝ l^(d_f − 2) (Fig. 7)",
        "nu",
        (
            paper::LATTICE_NU_EXPONENT.value,
            paper::LATTICE_NU_EXPONENT.se,
            "Fig. 7",
        ),
    );
    let bc = t.at_largest_mesh(
        "boxcount_d_f",
        "box-counting dimension below l (Fig. 8)",
        "boxcount_d_f",
        (1.5, 0.1, "Fig. 8"),
        format!("l = {}, 2 ≤ ε ≤ l/2 = {}", n(lmax), n(lmax / 2.0)),
        |l2| format!("l = {}, 2 ≤ ε ≤ {}", n(l2), n(l2 / 2.0)),
    );
    let zs = super::table::z_quantities(&t);

    if let Some(out) = out {
        let (tables, plots_dir) = output_dirs(out)?;
        t.write_runs(&tables.join("lattice_runs.csv"), runs, &RUN_KEYS)?;
        csv_write(
            &tables.join("lattice_boxcount.csv"),
            "mesh,seed,epsilon,boxes,local_slope_to_2epsilon",
            &bc_rows,
        )?;
        plots::figure(
            &plots_dir.join("fig7_density"),
            &[exponent_panel(
                &t,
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
        // Fig. 8: box counts (mean over seeds) and local slopes, per mesh.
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
        plots::figure(
            &plots_dir.join("lattice_relaxation_time"),
            &[relaxation_time_panel(
                &t,
                "Lattice: relaxation time of ν",
                MESH,
                &zs,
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
    }
    let system = t.system(runs, "particles");
    let mut q = vec![nu_e, bc];
    q.extend(zs.into_iter().map(|z| z.0));
    Ok(t.finish("lattice", q, system, &RUN_KEYS))
}
