//! `crumble local-slopes`: the local exponent d ln q / d ln l between neighbouring meshes of
//! a per-run quantity q (h_∞ for α, m_c for the chunk-mass exponent), from one or more
//! analyses per reading (e.g. the paper profile and a sweep at larger meshes), so that a
//! drift of the exponent with l is seen mesh by mesh rather than averaged into one fit.
//!
//! The estimate: at each mesh the mean over seeds of ln q and its standard error s/√S;
//! the slope between meshes a < b is (⟨ln q_b⟩ − ⟨ln q_a⟩) / ln(b / a), its se
//! √(se_a² + se_b²) / ln(b / a). The runs of different meshes are independent simulations
//! (a seed number names a stream, but the packings of two meshes share nothing after the
//! first cut), and two analyses of one reading are independent too, so the errors add in
//! quadrature whether the two meshes come from one sweep or two.

use crate::io::plot::{figure, Panel, Series};
use serde_json::Value;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// One analysis of a reading: its name (e.g. `Fixed(0, 0)`) and the folder `crumble
/// analyse` wrote (or its `analysis.json`).
#[derive(Clone, Debug)]
pub struct Source {
    pub reading: String,
    pub path: PathBuf,
}

impl std::str::FromStr for Source {
    type Err = String;
    /// `NAME=PATH`, split at the last `=` (a reading name may hold one, as in `W = 1920`).
    fn from_str(s: &str) -> Result<Source, String> {
        let (reading, path) = s
            .rsplit_once('=')
            .filter(|(r, p)| !r.is_empty() && !p.is_empty())
            .ok_or_else(|| format!("`{s}`: expected READING=ANALYSIS_DIR"))?;
        Ok(Source {
            reading: reading.to_string(),
            path: PathBuf::from(path),
        })
    }
}

/// The quantities whose local exponent the command knows, with the paper's value of it.
pub fn paper_exponent(key: &str) -> Option<(&'static str, crate::core::paper::PaperValue)> {
    use crate::core::paper::{ALPHA, M_C_EXPONENT, Z};
    match key {
        "h_inf" | "h_inf_2com" => Some(("α", ALPHA)),
        "m_c" => Some(("m_c exponent", M_C_EXPONENT)),
        // n0 of one exponential fitted from n_s (the analysis's `z_exp`), n0 ∝ l^z.
        "n0" => Some(("z", Z)),
        _ => None,
    }
}

/// ln q at one mesh: mean over seeds, its se, the seeds, and the analysis it came from.
#[derive(Clone, Debug)]
struct AtMesh {
    mean: f64,
    se: f64,
    seeds: usize,
    source: PathBuf,
}

/// One row of the output: the slope between two neighbouring meshes of one reading.
#[derive(Clone, Debug, PartialEq)]
pub struct Slope {
    pub reading: String,
    pub l_low: f64,
    pub l_high: f64,
    pub slope: f64,
    pub se: f64,
    pub seeds_low: usize,
    pub seeds_high: usize,
    pub source_low: PathBuf,
    pub source_high: PathBuf,
}

/// Mean and standard error of ln of the positive finite values.
fn log_mean_se(values: &[f64]) -> (f64, f64, usize) {
    let logs: Vec<f64> = values
        .iter()
        .filter(|v| v.is_finite() && **v > 0.0)
        .map(|v| v.ln())
        .collect();
    let e = crate::studies::reproduce::fit::mean_se(&logs);
    (e.value, e.se, e.n)
}

/// ln `key` per mesh of the model's runs in one analysis.
fn per_mesh(
    a: &Value,
    model: &str,
    key: &str,
    source: &Path,
) -> Result<Vec<(f64, AtMesh)>, String> {
    let runs = a[model]["runs"]
        .as_array()
        .ok_or_else(|| format!("{}: no {model} runs in this analysis", source.display()))?;
    let mut by_mesh: BTreeMap<u64, (f64, Vec<f64>)> = BTreeMap::new();
    for r in runs {
        let (Some(l), Some(v)) = (r["mesh"].as_f64(), r.get(key)) else {
            return Err(format!(
                "{}: a run without `mesh` or `{key}`",
                source.display()
            ));
        };
        // null: the analysis could not estimate it for this run (NaN in its tables).
        let v = v.as_f64().unwrap_or(f64::NAN);
        by_mesh.entry(l.to_bits()).or_insert((l, vec![])).1.push(v);
    }
    let mut out: Vec<(f64, AtMesh)> = by_mesh
        .into_values()
        .map(|(l, vs)| {
            let (mean, se, seeds) = log_mean_se(&vs);
            let source = source.to_path_buf();
            (
                l,
                AtMesh {
                    mean,
                    se,
                    seeds,
                    source,
                },
            )
        })
        .collect();
    out.sort_by(|x, y| x.0.total_cmp(&y.0));
    Ok(out)
}

/// The local slopes of `key` (a per-run column of the analysis, e.g. `h_inf`, `m_c`) of
/// `model` for every reading, in the order the readings are first named. A mesh given by
/// two analyses of one reading is refused (which one would be meant is not clear).
pub fn local_slopes(sources: &[Source], model: &str, key: &str) -> Result<Vec<Slope>, String> {
    let mut readings: Vec<(String, Vec<(f64, AtMesh)>)> = Vec::new();
    for s in sources {
        let a = read_analysis(&s.path)?;
        let meshes = per_mesh(&a, model, key, &s.path)?;
        let at = match readings.iter().position(|(r, _)| *r == s.reading) {
            Some(i) => i,
            None => {
                readings.push((s.reading.clone(), vec![]));
                readings.len() - 1
            }
        };
        let have = &mut readings[at].1;
        for (l, m) in meshes {
            if let Some((_, old)) = have.iter().find(|(x, _)| *x == l) {
                return Err(format!(
                    "reading `{}`: mesh {l} is in both {} and {}; give each mesh of a reading once",
                    s.reading,
                    old.source.display(),
                    m.source.display()
                ));
            }
            have.push((l, m));
        }
    }
    let mut out = Vec::new();
    for (reading, mut meshes) in readings {
        meshes.sort_by(|x, y| x.0.total_cmp(&y.0));
        for w in meshes.windows(2) {
            let ((la, a), (lb, b)) = (&w[0], &w[1]);
            let d = (lb / la).ln();
            out.push(Slope {
                reading: reading.clone(),
                l_low: *la,
                l_high: *lb,
                slope: (b.mean - a.mean) / d,
                se: a.se.hypot(b.se) / d,
                seeds_low: a.seeds,
                seeds_high: b.seeds,
                source_low: a.source.clone(),
                source_high: b.source.clone(),
            });
        }
    }
    Ok(out)
}

/// The CSV: `l_low,l_high,slope,se` first (the columns a user plots), then where each came
/// from.
pub fn csv(slopes: &[Slope]) -> String {
    use crate::io::output::num;
    let mut s =
        String::from("l_low,l_high,slope,se,reading,seeds_low,seeds_high,source_low,source_high\n");
    for r in slopes {
        let q = |p: &Path| format!("\"{}\"", p.display().to_string().replace('"', "\"\""));
        let _ = writeln!(
            s,
            "{},{},{},{},\"{}\",{},{},{},{}",
            num(r.l_low),
            num(r.l_high),
            num(r.slope),
            num(r.se),
            r.reading.replace('"', "\"\""),
            r.seeds_low,
            r.seeds_high,
            q(&r.source_low),
            q(&r.source_high)
        );
    }
    s
}

/// The Markdown report: command, stamp, the table, and where the paper's value lies.
pub fn report(slopes: &[Slope], key: &str, command: &str, note: Option<&str>) -> String {
    let (name, paper) = paper_exponent(key).map_or((key, None), |(n, p)| (n, Some(p)));
    let mut md = format!("# Local slopes of ln {key} against ln l ({name})\n\n");
    let _ = writeln!(md, "Written by `{command}`.\n");
    if let Some(n) = note {
        let _ = writeln!(md, "{n}\n");
    }
    let _ = writeln!(md, "Slope between neighbouring meshes a < b: (⟨ln q_b⟩ − ⟨ln q_a⟩) / ln(b/a), means over seeds, se = √(se_a² + se_b²) / ln(b/a) (standard errors over seeds; the runs of two meshes are independent).{}\n",
        paper.map_or(String::new(), |p| format!(" Paper: {name} = {} ± {}; (slope − paper)/σ uses the slope's se and the paper's ±.", p.value, p.se)));
    let _ = writeln!(
        md,
        "| reading | l_low | l_high | slope ± se | (slope − paper)/σ | seeds | analyses |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    for r in slopes {
        // A mesh with one seed has no spread over seeds: no se, no deviation in σ.
        let dev = match paper {
            Some(p) if r.se.is_finite() => {
                format!("{:+.1}", (r.slope - p.value) / r.se.hypot(p.se))
            }
            _ => "–".to_string(),
        };
        let value = if !r.slope.is_finite() {
            "n/a (no seed has a value at one of the two meshes)".to_string()
        } else if r.se.is_finite() {
            format!("{:.4} ± {:.4}", r.slope, r.se)
        } else {
            format!("{:.4} (no se: one seed at a mesh)", r.slope)
        };
        let src = if r.source_low == r.source_high {
            format!("`{}`", r.source_low.display())
        } else {
            format!(
                "`{}`, `{}`",
                r.source_low.display(),
                r.source_high.display()
            )
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {value} | {dev} | {}, {} | {src} |",
            r.reading,
            crate::io::output::num(r.l_low),
            crate::io::output::num(r.l_high),
            r.seeds_low,
            r.seeds_high
        );
    }
    md
}

/// The local slopes against √(l_low l_high), one series per reading, the paper's value as
/// a line (`stem.svg`, `.png`, `.csv`).
pub fn plot(stem: &Path, slopes: &[Slope], key: &str) -> Result<(), String> {
    let mut series: Vec<Series> = Vec::new();
    let mut names: Vec<&str> = Vec::new();
    for r in slopes {
        if !names.contains(&r.reading.as_str()) {
            names.push(&r.reading);
        }
    }
    for n in &names {
        let rows: Vec<&Slope> = slopes.iter().filter(|r| r.reading == *n).collect();
        let pts = rows
            .iter()
            .map(|r| ((r.l_low * r.l_high).sqrt(), r.slope))
            .collect();
        let err = rows.iter().map(|r| r.se).collect();
        series.push(Series::points(n.to_string(), pts, err));
    }
    let (lo, hi) = slopes.iter().fold((f64::INFINITY, 0.0f64), |(a, b), r| {
        (a.min(r.l_low), b.max(r.l_high))
    });
    let (name, paper) = paper_exponent(key).map_or((key, None), |(n, p)| (n, Some(p)));
    if let Some(p) = paper {
        series.push(Series::paper(
            format!("paper: {name} = {}", p.value),
            vec![(lo, p.value), (hi, p.value)],
        ));
    }
    figure(
        stem,
        &[Panel {
            title: format!("local slope d ln {key} / d ln l"),
            x_label: "√(l_low l_high)".into(),
            y_label: format!("local {name}"),
            log_x: true,
            log_y: false,
            series,
        }],
    )
}

/// The `analysis.json` of an analysis folder (or the file itself), untyped: the column
/// whose local slope is taken is the user's choice (`--quantity`), any of the model's.
fn read_analysis(path: &Path) -> Result<Value, String> {
    let file = if path.is_dir() {
        path.join("analysis.json")
    } else {
        path.to_path_buf()
    };
    let text =
        crate::io::input::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
    serde_json::from_str(&text)
        .map_err(|e| format!("{}: not an analysis.json: {e}", file.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An analysis.json with runs of q = c l^e (1 + noise) at the given meshes and seeds.
    fn analysis(dir: &Path, meshes: &[f64], e: f64, noise: &[f64]) -> PathBuf {
        let mut runs = Vec::new();
        for &l in meshes {
            for (s, n) in noise.iter().enumerate() {
                runs.push(
                    serde_json::json!({"mesh": l, "seed": s, "h_inf": 3.0 * l.powf(e) * (1.0 + n)}),
                );
            }
        }
        let p = dir.join(format!("a{}.json", meshes[0]));
        let a = serde_json::json!({"offlattice": {"runs": runs}});
        std::fs::write(&p, a.to_string()).unwrap();
        p
    }

    #[test]
    fn a_pure_power_law_gives_its_exponent_at_every_pair_and_errors_add_in_quadrature() {
        let d = tempfile::tempdir().unwrap();
        let noise = [0.01, -0.01, 0.0];
        let a = analysis(d.path(), &[5.0, 10.0, 20.0], 0.35, &noise);
        let b = analysis(d.path(), &[40.0], 0.35, &noise);
        let src = |p: &PathBuf| Source {
            reading: "r".into(),
            path: p.clone(),
        };
        let s = local_slopes(&[src(&a), src(&b)], "offlattice", "h_inf").unwrap();
        assert_eq!(s.len(), 3);
        // Hand-worked: the same relative noise at every mesh cancels in the difference of
        // the log means; each mesh's se is that of ln(1 + n) over the three seeds.
        let logs: Vec<f64> = noise.iter().map(|n: &f64| n.ln_1p()).collect();
        let m = logs.iter().sum::<f64>() / 3.0;
        let sd = (logs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / 2.0).sqrt();
        let se = sd / 3f64.sqrt() * 2f64.sqrt() / 2f64.ln();
        for r in &s {
            assert!((r.slope - 0.35).abs() < 1e-12, "{r:?}");
            assert!((r.se - se).abs() < 1e-12, "{} vs {se}", r.se);
        }
        assert_eq!((s[2].l_low, s[2].l_high), (20.0, 40.0));
        assert_ne!(s[2].source_low, s[2].source_high);
    }

    #[test]
    fn a_mesh_given_twice_in_one_reading_is_refused() {
        let d = tempfile::tempdir().unwrap();
        let a = analysis(d.path(), &[5.0, 10.0], 0.3, &[0.0, 0.01]);
        let src = Source {
            reading: "r".into(),
            path: a,
        };
        let e = local_slopes(&[src.clone(), src], "offlattice", "h_inf").unwrap_err();
        assert!(e.contains("mesh 5 is in both"), "{e}");
    }

    #[test]
    fn readings_are_kept_apart() {
        let d = tempfile::tempdir().unwrap();
        let a = analysis(d.path(), &[5.0, 10.0], 0.3, &[0.0, 0.01]);
        let b = analysis(d.path(), &[6.0, 12.0], 0.4, &[0.0, 0.01]);
        let s = local_slopes(
            &[
                Source {
                    reading: "x".into(),
                    path: a,
                },
                Source {
                    reading: "y".into(),
                    path: b,
                },
            ],
            "offlattice",
            "h_inf",
        )
        .unwrap();
        assert_eq!(s.len(), 2);
        assert!((s[0].slope - 0.3).abs() < 1e-12 && (s[1].slope - 0.4).abs() < 1e-12);
        assert!(csv(&s).starts_with("l_low,l_high,slope,se,"));
    }
}
