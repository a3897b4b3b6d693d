//! Packings written by other programs, read into discs `(x, y, r)` in the scene's frame.

use crate::scene::SceneError;

/// Read a packing file: one disc `x,y,r` per line; a header line, blank lines and lines
/// starting with `#` are skipped.
pub fn read_packing_file(path: &std::path::Path) -> Result<Vec<(f64, f64, f64)>, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        SceneError::File(format!("cannot read packing file {}: {e}", path.display()))
    })?;
    // A UTF-8 byte order mark (spreadsheets write one) is not part of the first line.
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let mut out = Vec::new();
    let mut header_allowed = true;
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if std::mem::take(&mut header_allowed) && line.starts_with(|c: char| c.is_alphabetic()) {
            continue; // the header line, `x,y,r`
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
        match parsed {
            Ok(v) if v.len() == 3 => out.push((v[0], v[1], v[2])),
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
