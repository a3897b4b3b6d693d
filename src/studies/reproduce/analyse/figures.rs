//! Pieces of the analysis' plots that both models draw: measured points over the meshes,
//! fitted and paper power laws, the relaxation of a column against the generation.

use super::quantities::Fitted;
use super::runs::Run;
use super::table::{n, Quantity, Table};
use crate::io::plot::{self as plots, power_line, Panel, Series};
use crate::studies::reproduce::fit::{self, Estimate};
use std::path::{Path, PathBuf};

/// `out/tables` and `out/plots`, made.
pub(super) fn output_dirs(out: &Path) -> Result<(PathBuf, PathBuf), String> {
    let tables = out.join("tables");
    let plots_dir = out.join("plots");
    for d in [&tables, &plots_dir] {
        crate::io::ownership::create_dir_all(d).map_err(|e| e.to_string())?;
    }
    Ok((tables, plots_dir))
}

/// Points (mesh, mean over seeds) of column `k`, and their standard errors.
pub(super) fn points(t: &Table, k: &str) -> (Vec<(f64, f64)>, Vec<f64>) {
    pts(&t.meshes, &t.per_mesh(k))
}

pub(super) fn pts(meshes: &[f64], e: &[Estimate]) -> (Vec<(f64, f64)>, Vec<f64>) {
    (
        meshes.iter().zip(e).map(|(&l, e)| (l, e.value)).collect(),
        e.iter().map(|e| e.se).collect(),
    )
}

/// A line of slope `e` through the geometric means of the finite points (for drawing the
/// paper's exponent when the paper gives no prefactor).
pub fn anchored(points: &[(f64, f64)], e: f64, x0: f64, x1: f64) -> Vec<(f64, f64)> {
    let ok: Vec<&(f64, f64)> = points
        .iter()
        .filter(|p| p.0 > 0.0 && p.1 > 0.0 && p.1.is_finite())
        .collect();
    if ok.is_empty() {
        return vec![];
    }
    let lx = ok.iter().map(|p| p.0.ln()).sum::<f64>() / ok.len() as f64;
    let ly = ok.iter().map(|p| p.1.ln()).sum::<f64>() / ok.len() as f64;
    power_line((ly - e * lx).exp(), e, x0, x1)
}

/// The fitted power law of an exponent quantity `q` with prefactor `pref`, over the
/// meshes of `t`.
pub(super) fn fit_line(label: String, q: &Quantity, pref: Estimate, t: &Table) -> Series {
    Series::line(
        label,
        power_line(pref.value, q.value.value, t.meshes[0], t.largest_mesh()),
    )
}

/// The paper's exponent `e` drawn through the geometric mean of `points` (the paper gives
/// no prefactor), over the meshes of `t`.
pub(super) fn paper_slope(label: &str, points: &[(f64, f64)], e: f64, t: &Table) -> Series {
    Series::paper(label, anchored(points, e, t.meshes[0], t.largest_mesh()))
}

/// A panel with both axes logarithmic.
pub(super) fn log_log(title: &str, x_label: &str, y_label: &str, series: Vec<Series>) -> Panel {
    Panel {
        title: title.into(),
        x_label: x_label.into(),
        y_label: y_label.into(),
        log_x: true,
        log_y: true,
        series,
    }
}

/// Column `column` of the runs against the generation, mean over seeds per mesh, with
/// the fitted asymptote `inf_key` of each mesh.
pub(super) fn relaxation_plot(
    stem: &Path,
    runs: &[Run],
    t: &Table,
    column: &str,
    title: &str,
    y_label: &str,
    inf_key: &str,
) -> Result<(), String> {
    let meshes = &t.meshes;
    let mut series = Vec::new();
    for &l in meshes {
        let rs: Vec<&Run> = runs.iter().filter(|r| r.mesh == l).collect();
        let g = rs
            .iter()
            .map(|r| r.columns[column].len())
            .min()
            .unwrap_or(0);
        let p: Vec<(f64, f64)> = (0..g)
            .map(|k| {
                (
                    k as f64,
                    rs.iter().map(|r| r.columns[column][k]).sum::<f64>() / rs.len() as f64,
                )
            })
            .collect();
        series.push(Series::line(format!("l = {}", n(l)), p));
        let inf = fit::mean_se(
            &rs.iter()
                .map(|r| t.get(l, r.seed, inf_key))
                .collect::<Vec<_>>(),
        );
        if inf.value.is_finite() && g > 1 {
            let mut a = Series::paper(
                format!("fitted asymptote (mean over seeds), l = {}", n(l)),
                vec![(1.0, inf.value), ((g - 1) as f64, inf.value)],
            );
            // One legend entry for all the asymptotes.
            a.legend = l == meshes[0];
            series.push(a);
        }
    }
    plots::figure(
        stem,
        &[Panel {
            title: title.into(),
            x_label: "generation n".into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            series,
        }],
    )
}

/// The systematic uncertainty of each quantity (by key), known once the variants of
/// [`super::systematics`] are run; empty before (and for the variants themselves).
pub use super::table::SysOf;

/// `value ± se (stat)` for a legend, with ` ± sys (sys)` when the quantity `key` has a
/// systematic uncertainty in `sys` (a legend's ± is not only the statistical one).
pub fn pm(key: &str, value: f64, se: f64, digits: usize, sys: &SysOf) -> String {
    match sys.get(key) {
        Some(s) if s.is_finite() => {
            format!("{value:.digits$} ± {se:.digits$} (stat) ± {s:.digits$} (sys)")
        }
        _ => format!("{value:.digits$} ± {se:.digits$} (stat)"),
    }
}

/// A log–log panel (`labels`: title, x, y) of column `k` over the meshes: crumble's points
/// (mean ± se over seeds, labelled `crumble`), the fitted power law `fit`, and the paper's
/// exponent `paper.1` through the points (labelled `paper.0`).
pub(super) fn exponent_panel(
    t: &Table,
    k: &str,
    labels: [&str; 3],
    crumble: &str,
    fit: Series,
    paper: (&str, f64),
) -> Panel {
    let (p, e) = points(t, k);
    let [title, x_label, y_label] = labels;
    log_log(
        title,
        x_label,
        y_label,
        vec![
            Series::points(crumble, p.clone(), e),
            fit,
            paper_slope(paper.0, &p, paper.1, t),
        ],
    )
}

/// The relaxation times of every estimator of [`super::table::Z_ESTIMATORS`] over the
/// meshes (mean ± se over seeds), each with its fitted power law (its z quantity in
/// `fitted`), against the paper's z = 1.
pub(super) fn relaxation_time_panel(
    t: &Table,
    title: &str,
    x_label: &str,
    fitted: &Fitted,
    sys: &SysOf,
) -> Panel {
    let mut series = Vec::new();
    let mut all = Vec::new();
    for (col, key, _) in super::table::Z_ESTIMATORS {
        let (q, pref) = (fitted.get(key), fitted.prefactor(key));
        let (p, e) = points(t, col);
        all.extend(p.iter().copied());
        let name = match col {
            "n_int" => "integrated",
            "n_frac" => "to 10 %, / ln 10",
            "n_slow" => "two-exp. slow",
            "n_late50" => "from 50 %",
            "n_late75" => "from 75 %",
            _ => "one exp.",
        };
        series.push(Series::points(
            format!(
                "{name}: z = {}",
                pm(q.key, q.value.value, q.value.se, 2, sys)
            ),
            p,
            e,
        ));
        let mut f = fit_line(String::new(), q, pref, t);
        f.legend = false;
        f.same_colour = true;
        series.push(f);
    }
    series.push(paper_slope("paper: z = 1 (slope only)", &all, 1.0, t));
    log_log(title, x_label, "n0 (generations)", series)
}

/// |x_∞ − x_n| against n − n_s on a logarithmic axis, mean over the seeds of each mesh
/// (x_∞ the steady mean of each run): a single exponential is a straight line, and a fast
/// drop followed by a slow tail shows as two slopes. Points at or below zero (the steady
/// state's noise around x_∞) are left out, which the log axis could not show.
pub(super) fn deviation_plot(
    stem: &Path,
    runs: &[Run],
    t: &Table,
    column: &str,
    title: &str,
    y_label: &str,
    steady_key: &str,
) -> Result<(), String> {
    let mut series = Vec::new();
    for &l in &t.meshes {
        let rs: Vec<&Run> = runs.iter().filter(|r| r.mesh == l).collect();
        let g = rs
            .iter()
            .map(|r| r.columns[column].len())
            .min()
            .unwrap_or(0);
        let mut p = Vec::new();
        for k in 1..g {
            let v: Vec<f64> = rs
                .iter()
                .map(|r| (t.get(l, r.seed, steady_key) - r.columns[column][k]).abs())
                .collect();
            let m = v.iter().sum::<f64>() / v.len() as f64;
            if m > 0.0 && m.is_finite() {
                p.push((k as f64, m));
            }
        }
        series.push(Series::line(format!("l = {}", n(l)), p));
    }
    plots::figure(
        stem,
        &[Panel {
            title: title.into(),
            x_label: "generation n".into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: true,
            series,
        }],
    )
}
