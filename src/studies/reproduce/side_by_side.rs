//! `crumble side-by-side`: two analyses of the same profile (e.g. two readings of the
//! model, such as the mesh offset fixed and random) in one table: every quantity of
//! both `analysis.json` files, each with its stat and sys, and their difference in units
//! of the combined standard errors; then the relaxation times per mesh; and, where the
//! folders hold the sweeps' runs, the relaxation exponent z of h_n, of the bulk density and
//! of the number of fragments by every estimator, the late-approach fits
//! ([`fit::late_exponential`]) among them.

use crate::studies::reproduce::analyse::{
    read_sweep_model, relax, AnalysisFile, Columns, EstimateFile, MeshRow, N0_RESOLVED_MIN,
};
use crate::studies::reproduce::fit;
use std::fmt::Write as _;
use std::path::Path;

/// `v ± se` with se to two significant digits and v to the same decimal place.
fn pm(v: f64, se: f64) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    if !(se.is_finite() && se > 0.0) {
        return format!("{}", round_sig(v, 4));
    }
    let digits = (1 - se.log10().floor() as i32).clamp(0, 8) as usize;
    format!("{v:.digits$} ± {se:.digits$}")
}

fn round_sig(v: f64, sig: i32) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let digits = (sig - 1 - v.abs().log10().floor() as i32).clamp(0, 10) as usize;
    format!("{v:.digits$}")
}

/// The side-by-side report of analyses `a` and `b` (folders `crumble analyse` wrote, or
/// their `analysis.json`), named `names`; `command` is the command line that asked for it,
/// `note` a paragraph put under the title.
pub fn side_by_side(
    a: &Path,
    b: &Path,
    names: (&str, &str),
    command: &str,
    note: Option<&str>,
) -> Result<String, String> {
    let stamp = crate::io::output::Stamp::start();
    let (ja, jb) = (AnalysisFile::read(a)?, AnalysisFile::read(b)?);
    let (na, nb) = names;
    let mut md = String::new();
    let _ = writeln!(md, "# Side by side: {na} and {nb}\n");
    let _ = writeln!(
        md,
        "Written by `{command}`, from the analyses in `{}` ({na}) and `{}` ({nb}).\n",
        a.display(),
        b.display()
    );
    if let Some(n) = note {
        let _ = writeln!(md, "{n}\n");
    }
    for (n, j) in [(na, &ja), (nb, &jb)] {
        if let Some(c) = &j.command {
            let _ = writeln!(md, "- {n}: made by `{c}`");
        }
    }
    let _ = writeln!(
        md,
        "\nEach value is crumble's mean over seeds ± stat (standard error over seeds), then \
         sys (the spread over the analysis choices, as in each REPORT.md). Δ = {nb} − {na}; \
         Δ/stat = Δ / √(stat_a² + stat_b²) (the seeds of the two readings are independent \
         runs; the analysis choices are the same for both, so their sys largely cancels in \
         Δ); Δ/σ = Δ / √(σ_a² + σ_b²), σ² = stat² + sys² (the conservative reading).\n"
    );
    let mut any = false;
    for model in ["offlattice", "lattice"] {
        let (Some(ma), Some(mb)) = (ja.model(model), jb.model(model)) else {
            continue;
        };
        any = true;
        let _ = writeln!(md, "## {model}\n");
        for (n, m) in [(na, ma), (nb, mb)] {
            if let Some(s) = &m.system {
                let _ = writeln!(md, "- {n}: {s}");
            }
        }
        let _ = writeln!(
            md,
            "\n| quantity | key | paper | {na} ± stat | sys | {nb} ± stat | sys | Δ | Δ/stat | Δ/σ | fit range |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|");
        let (qa, qb) = (&ma.quantities, &mb.quantities);
        for (key, x) in qa {
            let Some(y) = qb.get(key) else {
                let _ = writeln!(md, "| | `{key}` | | | | (not in {nb}) | | | | | |");
                continue;
            };
            let (va, sa, ya) = (x.value.get(), x.se.get(), x.sys.get());
            let (vb, sb, yb) = (y.value.get(), y.se.get(), y.sys.get());
            let d = vb - va;
            let stat = (sa * sa + sb * sb).sqrt();
            let sig = (sa * sa + ya * ya + sb * sb + yb * yb).sqrt();
            let ratio = |s: f64| {
                if s > 0.0 && d.is_finite() {
                    format!("{:+.1}", d / s)
                } else {
                    "n/a".into()
                }
            };
            let (p, se) = (x.paper.get(), x.paper_se.get());
            let paper = if p.is_nan() {
                String::new()
            } else if se > 0.0 {
                pm(p, se)
            } else {
                round_sig(p, 4)
            };
            let (what, range) = (&x.what, &x.fit_range);
            let _ = writeln!(
                md,
                "| {what} | `{key}` | {paper} | {} | {} | {} | {} | {} | {} | {} | {range} |",
                pm(va, sa),
                round_sig(ya, 2),
                pm(vb, sb),
                round_sig(yb, 2),
                pm(d, stat),
                ratio(stat),
                ratio(sig),
            );
        }
        for key in qb.keys().filter(|k| !qa.contains_key(*k)) {
            let _ = writeln!(md, "| | `{key}` | | (not in {na}) | | | | | | | |");
        }
        // Relaxation times per mesh: the one exponential n0 of h_n, the integrated time, the
        // time to within 10 % (÷ ln 10), the two-exponential slow time.
        let _ = writeln!(
            md,
            "\nRelaxation times per mesh of the column the analysis fits (off-lattice h_n, lattice ν_n; generations; mean over seeds ± stat): `n0` one exponential, `n_int` integrated, `n_frac` time to within 10 % / ln 10, `n_slow` slow time of two exponentials.\n"
        );
        let _ = writeln!(
            md,
            "| l | n0 {na} | n0 {nb} | n_int {na} | n_int {nb} | n_frac {na} | n_frac {nb} | n_slow {na} | n_slow {nb} |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
        for x in &ma.per_mesh {
            let l = x.mesh.get();
            let y = mb.per_mesh.iter().find(|y| y.mesh.get() == l);
            let cell = |v: Option<&MeshRow>, k: &TimeColumn| {
                v.map(|v| k(&v.columns))
                    .map(|q| pm(q.value.get(), q.se.get()))
                    .unwrap_or_else(|| "n/a".into())
            };
            let _ = write!(md, "| {l} |");
            for k in &RELAXATION_TIMES {
                let _ = write!(md, " {} | {} |", cell(Some(x), k), cell(y, k));
            }
            md.push('\n');
        }
        md.push('\n');
        late_section(&mut md, model, (a, b), names)?;
    }
    if !any {
        return Err(format!(
            "{} and {}: no model analysed in both",
            a.display(),
            b.display()
        ));
    }
    Ok(stamp.stamp(&md))
}

/// A per-mesh relaxation time of the analysis (mean ± se over seeds).
type TimeColumn = fn(&Columns<EstimateFile>) -> EstimateFile;

/// The relaxation times of the per-mesh table: `n0`, `n_int`, `n_frac`, `n_slow`.
const RELAXATION_TIMES: [TimeColumn; 4] = [|c| c.n0, |c| c.n_int, |c| c.n_frac, |c| c.n_slow];

/// The columns whose approach to the steady state the relaxation section fits: the filling
/// height, the bulk density, the number of fragments per cut.
fn relaxing_columns(model: &str) -> [&'static str; 3] {
    match model {
        "lattice" => ["height_mean_surface", "density_bulk", "fragments"],
        _ => ["height_mean_surface", "solid_fraction_bulk", "fragments"],
    }
}

/// The relaxation-time estimators of the section, in its order.
const ESTIMATORS: [&str; 5] = [
    "one exponential from n_s",
    "integrated time",
    "two exponentials, slow time",
    "one exponential from 50 % covered",
    "one exponential from 75 % covered",
];

/// n0 of each estimator for one run's column (NaN where not resolved): the fit start n_s
/// and the steady mean x_∞ as the analysis chooses them ([`relax`]).
fn times(values: &[f64]) -> [f64; 5] {
    let g = values.len().saturating_sub(1);
    let rel = relax(values);
    let approach = &values[rel.fit_start.min(values.len())..];
    let resolved = |t: f64| {
        if t >= N0_RESOLVED_MIN && t <= g as f64 {
            t
        } else {
            f64::NAN
        }
    };
    let late = |share: f64| {
        fit::late_exponential(approach, rel.x_steady, share)
            .map_or(f64::NAN, |(r, _)| resolved(r.n0))
    };
    [
        rel.fit.map_or(f64::NAN, |f| f.n0),
        rel.n_int,
        rel.n_slow,
        late(fit::LATE_SHARES[0]),
        late(fit::LATE_SHARES[1]),
    ]
}

/// Per column and estimator: n0 per mesh (mean ± se over seeds) and z (the mean over seeds
/// of each seed's power-law exponent of n0 against l, ± se).
type Times = Vec<(String, Vec<(f64, fit::Estimate)>, fit::Estimate)>;

fn sweep_times(dir: &Path, model: &str) -> Result<Option<Times>, String> {
    let runs = read_sweep_model(dir, model)?.runs;
    if runs.is_empty() {
        return Ok(None);
    }
    let mut meshes: Vec<f64> = runs.iter().map(|r| r.mesh).collect();
    meshes.sort_by(f64::total_cmp);
    meshes.dedup();
    let mut seeds: Vec<u64> = runs.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let mut out = Vec::new();
    for col in relaxing_columns(model) {
        // t[e][s][i]: estimator e, seed s, mesh i.
        let mut t = vec![vec![vec![f64::NAN; meshes.len()]; seeds.len()]; ESTIMATORS.len()];
        for r in &runs {
            let Some(v) = r.columns.get(col) else {
                continue;
            };
            let i = meshes.iter().position(|&l| l == r.mesh).unwrap_or(0);
            let s = seeds.iter().position(|&s| s == r.seed).unwrap_or(0);
            for (e, n0) in times(v).into_iter().enumerate() {
                t[e][s][i] = n0;
            }
        }
        for (e, name) in ESTIMATORS.iter().enumerate() {
            let per_mesh = (0..meshes.len())
                .map(|i| {
                    let v: Vec<f64> = t[e].iter().map(|seed| seed[i]).collect();
                    (meshes[i], fit::mean_se(&v))
                })
                .collect();
            let (z, _) = fit::power_law_over_seeds(&meshes, &t[e]);
            out.push((format!("{col}: {name}"), per_mesh, z));
        }
    }
    Ok(Some(out))
}

/// `t`'s rows with every time and z unknown (NaN): the column of a reading whose runs are
/// not on disk.
fn empty_times(t: &Times) -> Times {
    let nan = fit::Estimate {
        value: f64::NAN,
        se: f64::NAN,
        n: 0,
    };
    t.iter()
        .map(|(name, per_mesh, _)| {
            (
                name.clone(),
                per_mesh.iter().map(|(l, _)| (*l, nan)).collect(),
                nan,
            )
        })
        .collect()
}

/// The relaxation section of one model, when a folder holds its runs.
fn late_section(
    md: &mut String,
    model: &str,
    dirs: (&Path, &Path),
    names: (&str, &str),
) -> Result<(), String> {
    let (ta, tb) = (sweep_times(dirs.0, model)?, sweep_times(dirs.1, model)?);
    let (na, nb) = names;
    // A folder whose runs are not on disk (an analysis kept without them) leaves its
    // column empty: the other reading's estimators are still a measurement.
    let (ta, tb) = match (ta, tb) {
        (None, None) => return Ok(()),
        (Some(a), Some(b)) => (a, b),
        (Some(a), None) => {
            let _ = writeln!(
                md,
                "The runs of {nb} are not in its folder: its column is empty.\n"
            );
            let b = empty_times(&a);
            (a, b)
        }
        (None, Some(b)) => {
            let _ = writeln!(
                md,
                "The runs of {na} are not in its folder: its column is empty.\n"
            );
            let a = empty_times(&b);
            (a, b)
        }
    };
    let _ = writeln!(
        md,
        "Relaxation exponent z (n0 ∝ l^z; per seed a power law over the meshes, then mean ± stat over seeds) of each column by each estimator, from the runs. n_s and the steady mean x_∞ are the analysis's (`relax`); \"from 50 % / 75 % covered\": one exponential fitted from the first generation at which that share of the distance |x_∞ − x_(n_s)| is covered (`fit::late_exponential`), so that the fast front of the first cuts is left out. A seed with n0 not resolved at a mesh (NaN) is fitted over its other meshes.\n"
    );
    let _ = writeln!(
        md,
        "| column: estimator | z {na} | z {nb} | Δ/stat | n0 per mesh, {na} | n0 per mesh, {nb} |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for ((name, pa, za), (_, pb, zb)) in ta.iter().zip(&tb) {
        let d = zb.value - za.value;
        let stat = (za.se * za.se + zb.se * zb.se).sqrt();
        let ratio = if stat > 0.0 && d.is_finite() {
            format!("{:+.1}", d / stat)
        } else {
            "n/a".into()
        };
        let list = |p: &Vec<(f64, fit::Estimate)>| {
            p.iter()
                .map(|(l, e)| format!("{l}: {}", pm(e.value, e.se)))
                .collect::<Vec<_>>()
                .join("; ")
        };
        let _ = writeln!(
            md,
            "| {name} | {} | {} | {ratio} | {} | {} |",
            pm(za.value, za.se),
            pm(zb.value, zb.se),
            list(pa),
            list(pb)
        );
    }
    md.push('\n');
    Ok(())
}
