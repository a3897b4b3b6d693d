//! Whitespace-separated numbers, one disc a line, with a column map (columns counted
//! from 1) for codes that write neither CSV nor LAMMPS dumps: e.g. Yade's
//! `export.text("pack.txt")` writes `x y z r` with z vertical, read as
//! `Columns(x: 1, y: 3, size: Radius(4))`. Lines starting with `#` and blank lines are
//! skipped, and so are the first `skip_lines` lines (a header).

use super::precision::Precision;
use super::{line_error, Raw, Size};
use crate::core::error::SceneError;
use std::path::Path;

pub fn read(
    text: &str,
    path: &Path,
    x: usize,
    y: usize,
    size: Size,
    skip_lines: usize,
) -> Result<Raw, SceneError> {
    let (s, diameter) = match size {
        Size::Radius(c) => (c, false),
        Size::Diameter(c) => (c, true),
    };
    let need = x.max(y).max(s);
    let mut raw = Raw::default();
    let mut precision = Precision::default();
    for (n, line) in text.lines().enumerate().skip(skip_lines) {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() < need {
            return Err(line_error(
                path,
                n + 1,
                format!(
                    "expected at least {need} columns (x: {x}, y: {y}, size: {s}), found `{line}`"
                ),
            ));
        }
        let mut num = |c: usize, what: &str| -> Result<f64, SceneError> {
            let v = f[c - 1].parse::<f64>().map_err(|_| {
                line_error(
                    path,
                    n + 1,
                    format!("column {c} ({what}) = `{}` is not a number", f[c - 1]),
                )
            })?;
            precision.observe(f[c - 1], v);
            Ok(v)
        };
        let (xv, yv, sv) = (num(x, "x")?, num(y, "y")?, num(s, "size")?);
        raw.discs
            .push((xv, yv, if diameter { 0.5 * sv } else { sv }));
    }
    raw.precision = precision;
    raw.source = format!(
        "columns of {}: x = column {x}, y (vertical) = column {y}, {} = column {s}",
        path.display(),
        if diameter { "diameter" } else { "radius" }
    );
    Ok(raw)
}
