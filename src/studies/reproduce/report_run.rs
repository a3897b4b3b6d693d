//! `crumble report-run RUNDIR --out FILE`: a Markdown summary of one run directory, written
//! whole by the command (so that a file such as `results/lattice_paper_scale.md` is a
//! command's output, not assembled by hand): the resolved scene, every figure of
//! `summary.json`, every k-th row of `generations.csv` (about ten rows), and for a lattice
//! run the box counts of the last generation with their local slopes.

use super::analyse::read_run;
use super::fit;
use std::fmt::Write as _;
use std::path::Path;

fn flatten(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, String)>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, x, out);
            }
        }
        other => out.push((prefix.to_string(), other.to_string())),
    }
}

/// The report of the run in `dir`; `command` is quoted at its top, `note` (e.g. the load of
/// the machine during the run) printed under the title.
pub fn report_run(dir: &Path, command: &str, note: Option<&str>) -> Result<String, String> {
    let stamp = crate::io::output::Stamp::start();
    let run = read_run(dir)?;
    let scene = crate::io::input::read_to_string(dir.join("scene.ron"))
        .map_err(|e| format!("{}: {e}", dir.join("scene.ron").display()))?;
    let summary: serde_json::Value = serde_json::from_str(
        &crate::io::input::read_to_string(dir.join("summary.json"))
            .map_err(|e| format!("{}: {e}", dir.join("summary.json").display()))?,
    )
    .map_err(|e| e.to_string())?;
    let mut md = String::new();
    writeln!(md, "Command: `{command}`\n").unwrap();
    writeln!(
        md,
        "# Run `{}`: mesh {}, seed {}, {} generations\n",
        dir.display(),
        crate::io::output::num(run.mesh),
        run.seed,
        run.generations
    )
    .unwrap();
    writeln!(md, "Written whole by `crumble report-run` from the run directory. Timings are of the machine that made the run (see the run's `summary.json`); on the project's shared 2-core machine other jobs may have been running.\n").unwrap();
    if let Some(n) = note {
        writeln!(md, "Note: {n}\n").unwrap();
    }
    writeln!(
        md,
        "## Scene (`scene.ron`)\n\n```ron\n{}\n```\n",
        scene.trim_end()
    )
    .unwrap();
    writeln!(
        md,
        "## Summary (`summary.json`)\n\n| figure | value |\n|---|---|"
    )
    .unwrap();
    let mut rows = Vec::new();
    flatten("", &summary, &mut rows);
    for (k, v) in rows {
        writeln!(md, "| `{k}` | {v} |").unwrap();
    }
    let g = run.generations as usize;
    let step = g.div_ceil(10).max(1);
    writeln!(
        md,
        "\n## Generations (every {step}th, and the last; `generations.csv`)\n"
    )
    .unwrap();
    let cols: Vec<&String> = run.columns.keys().collect();
    // Columns in the file's order.
    let header = crate::io::input::read_to_string(dir.join("generations.csv"))
        .map_err(|e| format!("{}: {e}", dir.join("generations.csv").display()))?
        .lines()
        .next()
        .unwrap_or_default()
        .to_string();
    let order: Vec<&str> = header
        .split(',')
        .filter(|c| cols.iter().any(|k| k == c))
        .collect();
    writeln!(md, "| {} |", order.join(" | ")).unwrap();
    writeln!(md, "|{}", "---|".repeat(order.len())).unwrap();
    let n_rows = run.columns.get("generation").map_or(0, |c| c.len());
    for i in (0..n_rows).filter(|i| i % step == 0 || *i + 1 == n_rows) {
        let cells: Vec<String> = order
            .iter()
            .map(|c| {
                let v = run.columns[*c][i];
                if v.fract() == 0.0 && v.abs() < 1e15 {
                    format!("{v:.0}")
                } else {
                    format!("{v:.4}")
                }
            })
            .collect();
        writeln!(md, "| {} |", cells.join(" | ")).unwrap();
    }
    if let Some(c) = &run.boxcount {
        writeln!(
            md,
            "\n## Box counting of the bulk slab, generation {g} (`boxcount_{g:04}.csv`)\n\nLocal slope = log2(N(ε) / N(2ε)); the paper finds d_f ≈ 1.5 below l and 2 above.\n\n| ε | boxes | local slope to 2ε |\n|---|---|---|"
        )
        .unwrap();
        let slopes = fit::local_slopes(c);
        for (i, (e, b)) in c.iter().enumerate() {
            let s = slopes
                .get(i)
                .map_or(String::new(), |s| format!("{:.3}", s.1));
            writeln!(md, "| {e} | {b} | {s} |").unwrap();
        }
        writeln!(
            md,
            "\nBox-counting dimension over 2 ≤ ε ≤ l/2: {:.3}.",
            fit::box_dimension(c, 2.0, run.mesh / 2.0)
        )
        .unwrap();
    }
    Ok(stamp.stamp(&md))
}
