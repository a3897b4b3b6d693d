//! Packings written by other programs, read into discs `(x, y, r)` in the scene's frame.

use crate::scene::SceneError;

/// Read a packing file: one disc `x,y,r` per line; a header line, blank lines and lines
/// starting with `#` are skipped. Columns beyond the first three are ignored (crumble's
/// own snapshots add `fragment,rest`); a header naming `x`, `y` and `r` picks them by name.
pub fn read_packing_file(path: &std::path::Path) -> Result<Vec<(f64, f64, f64)>, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        SceneError::File(format!("cannot read packing file {}: {e}", path.display()))
    })?;
    let mut out = Vec::new();
    let mut header_allowed = true;
    let mut cols = [0usize, 1, 2];
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if std::mem::take(&mut header_allowed) && line.starts_with(|c: char| c.is_alphabetic()) {
            // The header line, `x,y,r[,...]`.
            let names: Vec<&str> = line.split(',').map(str::trim).collect();
            let at = |n: &str| names.iter().position(|&h| h == n);
            if let (Some(x), Some(y), Some(r)) = (at("x"), at("y"), at("r")) {
                cols = [x, y, r];
            }
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed: Result<Vec<f64>, _> = cols
            .iter()
            .map(|&c| fields.get(c).map_or(Ok(f64::NAN), |f| f.parse::<f64>()))
            .collect();
        match parsed {
            Ok(v) if v.iter().all(|c| !c.is_nan()) => out.push((v[0], v[1], v[2])),
            _ => {
                return Err(SceneError::File(format!(
                    "{}:{}: expected three numbers `x,y,r`, found `{line}`",
                    path.display(),
                    n + 1
                )))
            }
        }
    }
    Ok(out)
}
