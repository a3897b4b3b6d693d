//! `x,y,r` rows, comma separated (the `csv` crate reads them): with or without a header,
//! any float format Rust parses (`1`, `1.0`, `1e-3`, `-4.2E+02`), spaces around fields
//! allowed, `#` lines comments. A header names the columns: `x`, `y`, and `r`/`radius` or
//! `d`/`diameter` (diameters are halved), in any order; without one the columns are
//! `x,y,r`.

use super::precision::Precision;
use super::{line_error, Raw};
use crate::core::error::SceneError;
use std::path::Path;

pub fn read(text: &str, path: &Path) -> Result<Raw, SceneError> {
    let mut reader = ::csv::ReaderBuilder::new()
        .has_headers(false)
        .comment(Some(b'#'))
        .trim(::csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut raw = Raw::default();
    let mut precision = Precision::default();
    // Column of x, y and the size, and whether the size is a diameter.
    let mut cols = (0usize, 1usize, 2usize, false);
    let mut first = true;
    let mut has_header = false;
    for record in reader.records() {
        let record =
            record.map_err(|e| SceneError::File(format!("{}: not CSV: {e}", path.display())))?;
        let line = record.position().map_or(0, |p| p.line() as usize);
        if record.iter().all(str::is_empty) {
            continue;
        }
        if std::mem::take(&mut first)
            && record
                .iter()
                .any(|f| f.starts_with(|c: char| c.is_alphabetic()) && f.parse::<f64>().is_err())
        {
            cols = header(&record, path, line)?;
            has_header = true;
            continue;
        }
        let mut field = |k: usize| -> Result<f64, SceneError> {
            let f = record.get(k).ok_or_else(|| {
                line_error(
                    path,
                    line,
                    format!("expected three numbers `x,y,r`, found `{}`", join(&record)),
                )
            })?;
            let v = f.parse::<f64>().map_err(|_| {
                line_error(
                    path,
                    line,
                    format!("expected three numbers `x,y,r`, found `{}`", join(&record)),
                )
            })?;
            precision.observe(f, v);
            Ok(v)
        };
        let (x, y, s) = (field(cols.0)?, field(cols.1)?, field(cols.2)?);
        let width = record.len();
        if width != 3 && !has_header {
            return Err(line_error(
                path,
                line,
                format!(
                    "expected three numbers `x,y,r`, found {width} fields `{}`",
                    join(&record)
                ),
            ));
        }
        raw.discs.push((x, y, if cols.3 { 0.5 * s } else { s }));
    }
    raw.precision = precision;
    raw.source = format!(
        "CSV {}{}",
        path.display(),
        if cols.3 { " (diameters halved)" } else { "" }
    );
    Ok(raw)
}

fn join(record: &::csv::StringRecord) -> String {
    record.iter().collect::<Vec<_>>().join(",")
}

fn header(
    record: &::csv::StringRecord,
    path: &Path,
    line: usize,
) -> Result<(usize, usize, usize, bool), SceneError> {
    let find = |names: &[&str]| {
        record
            .iter()
            .position(|f| names.iter().any(|n| f.eq_ignore_ascii_case(n)))
    };
    let missing = || {
        line_error(
            path,
            line,
            format!(
                "header `{}` must name columns x, y, and r (or radius) or d (or diameter)",
                join(record)
            ),
        )
    };
    // A column named twice (`x,y,r,r`, or `r` and `radius`) is ambiguous: taking either
    // one would read a quantity the file may not mean, without a word.
    let key = |f: &str| {
        let group = [&["x"][..], &["y"], &["r", "radius"], &["d", "diameter"]]
            .into_iter()
            .position(|g| g.iter().any(|n| f.eq_ignore_ascii_case(n)));
        group.map_or_else(|| f.to_ascii_lowercase(), |g| format!("\0{g}"))
    };
    let mut seen = std::collections::HashMap::new();
    for (b, fb) in record.iter().enumerate().filter(|(_, f)| !f.is_empty()) {
        if let Some(a) = seen.insert(key(fb), b) {
            let fa = &record[a];
            return Err(line_error(
                path,
                line,
                format!(
                    "header `{}` names column `{fa}` twice (column {} `{fa}` and column {} `{fb}`): name each column once",
                    join(record),
                    a + 1,
                    b + 1,
                ),
            ));
        }
    }
    let x = find(&["x"]).ok_or_else(missing)?;
    let y = find(&["y"]).ok_or_else(missing)?;
    if let Some(r) = find(&["r", "radius"]) {
        Ok((x, y, r, false))
    } else if let Some(d) = find(&["d", "diameter"]) {
        Ok((x, y, d, true))
    } else {
        Err(missing())
    }
}
