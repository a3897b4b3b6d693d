//! `crumble side-by-side`: two analyses of the same profile (e.g. two readings of the
//! model, such as the mesh offset fixed and random) in one table: every quantity of
//! both `analysis.json` files, each with its stat and sys, and their difference in units
//! of the combined standard errors; then the relaxation times per mesh.

use serde_json::Value;
use std::fmt::Write as _;
use std::path::Path;

/// The `analysis.json` of an analysis folder (or the file itself).
fn read_analysis(path: &Path) -> Result<Value, String> {
    let file = if path.is_dir() {
        path.join("analysis.json")
    } else {
        path.to_path_buf()
    };
    let text = std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
    serde_json::from_str(&text)
        .map_err(|e| format!("{}: not an analysis.json: {e}", file.display()))
}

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

fn num(v: &Value, key: &str) -> f64 {
    v.get(key).and_then(Value::as_f64).unwrap_or(f64::NAN)
}

/// The side-by-side report of analyses `a` and `b` (folders `crumble analyse` wrote, or
/// their `analysis.json`), named `names`; `command` is the command line that asked for it.
pub fn side_by_side(
    a: &Path,
    b: &Path,
    names: (&str, &str),
    command: &str,
) -> Result<String, String> {
    let stamp = crate::io::output::Stamp::start();
    let (ja, jb) = (read_analysis(a)?, read_analysis(b)?);
    let (na, nb) = names;
    let mut md = String::new();
    let _ = writeln!(md, "# Side by side: {na} and {nb}\n");
    let _ = writeln!(
        md,
        "Written by `{command}`, from the analyses in `{}` ({na}) and `{}` ({nb}).\n",
        a.display(),
        b.display()
    );
    for (n, j) in [(na, &ja), (nb, &jb)] {
        if let Some(c) = j.get("command").and_then(Value::as_str) {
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
        let (Some(ma), Some(mb)) = (ja.get(model), jb.get(model)) else {
            continue;
        };
        any = true;
        let _ = writeln!(md, "## {model}\n");
        for (n, m) in [(na, ma), (nb, mb)] {
            if let Some(s) = m.get("system").and_then(Value::as_str) {
                let _ = writeln!(md, "- {n}: {s}");
            }
        }
        let _ = writeln!(
            md,
            "\n| quantity | key | paper | {na} ± stat | sys | {nb} ± stat | sys | Δ | Δ/stat | Δ/σ | fit range |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|");
        let empty = serde_json::Map::new();
        let qa = ma
            .get("quantities")
            .and_then(Value::as_object)
            .unwrap_or(&empty);
        let qb = mb
            .get("quantities")
            .and_then(Value::as_object)
            .unwrap_or(&empty);
        for (key, x) in qa {
            let Some(y) = qb.get(key) else {
                let _ = writeln!(md, "| | `{key}` | | | | (not in {nb}) | | | | | |");
                continue;
            };
            let (va, sa, ya) = (num(x, "value"), num(x, "se"), num(x, "sys"));
            let (vb, sb, yb) = (num(y, "value"), num(y, "se"), num(y, "sys"));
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
            let paper = match (x.get("paper").and_then(Value::as_f64), num(x, "paper_se")) {
                (Some(p), se) if se > 0.0 => pm(p, se),
                (Some(p), _) => round_sig(p, 4),
                (None, _) => String::new(),
            };
            let what = x.get("what").and_then(Value::as_str).unwrap_or("");
            let range = x.get("fit_range").and_then(Value::as_str).unwrap_or("");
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
            "\nRelaxation times per mesh (generations; mean over seeds ± stat): `n0` one exponential, `n_int` integrated, `n_frac` time to within 10 % / ln 10, `n_slow` slow time of two exponentials.\n"
        );
        let _ = writeln!(
            md,
            "| l | n0 {na} | n0 {nb} | n_int {na} | n_int {nb} | n_frac {na} | n_frac {nb} | n_slow {na} | n_slow {nb} |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
        let pa = ma.get("per_mesh").and_then(Value::as_array);
        let pb = mb.get("per_mesh").and_then(Value::as_array);
        if let (Some(pa), Some(pb)) = (pa, pb) {
            for x in pa {
                let l = x
                    .get("mesh")
                    .and_then(|m| m.get("value"))
                    .and_then(Value::as_f64)
                    .unwrap_or(f64::NAN);
                let y = pb.iter().find(|y| {
                    y.get("mesh")
                        .and_then(|m| m.get("value"))
                        .and_then(Value::as_f64)
                        == Some(l)
                });
                let cell = |v: Option<&Value>, k: &str| {
                    v.and_then(|v| v.get(k))
                        .map(|q| pm(num(q, "value"), num(q, "se")))
                        .unwrap_or_else(|| "n/a".into())
                };
                let _ = write!(md, "| {l} |");
                for k in ["n0", "n_int", "n_frac", "n_slow"] {
                    let _ = write!(md, " {} | {} |", cell(Some(x), k), cell(y, k));
                }
                md.push('\n');
            }
        }
        md.push('\n');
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
