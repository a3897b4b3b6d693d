//! LAMMPS/LIGGGHTS `dump custom` text, read by hand (the format is a few `ITEM:` blocks per
//! snapshot):
//!
//! ```text
//! ITEM: TIMESTEP
//! 5000
//! ITEM: NUMBER OF ATOMS
//! 3000
//! ITEM: BOX BOUNDS pp fm pp
//! 0.0 0.1
//! 0.0 0.2
//! -0.0005 0.0005
//! ITEM: ATOMS id type x y z radius
//! 1 1 0.0123 0.00098 0 0.00051
//! ...
//! ```
//!
//! Columns are found by name on the `ITEM: ATOMS` line: `x` (or `xu`, or the scaled `xs`,
//! `xsu`: x = xlo + xs·(xhi − xlo)), the same for `y`, and `radius` or `diameter`; `id`
//! names discs in messages. y is the vertical (a 2D pour, `dimension 2`, gravity along −y).
//! The last snapshot is read unless a timestep is chosen. The box gives the width (its x
//! extent) and whether x is periodic (flag `pp`); triclinic boxes are refused.

use super::precision::Precision;
use super::{line_error, BoxBounds, Raw};
use crate::core::error::SceneError;
use std::path::Path;

/// The fewest bytes one atom line of a dump can take: the `ITEM: ATOMS` line names at
/// least three columns (x, y and radius or diameter), each value at least one character
/// followed by a space or the line's end: `1 1 1\n` is 6 bytes. A file of `len` bytes
/// therefore holds at most `(len + 1) / 6` atom lines (the last may lack its newline): a
/// declared `NUMBER OF ATOMS` above that is a broken or hostile header, refused before
/// anything is allocated for it (10^12 atoms aborted on an 8 TB allocation).
pub const MIN_BYTES_PER_ATOM_LINE: usize = 6;

/// The most atom lines a dump of `len` bytes can hold (see [`MIN_BYTES_PER_ATOM_LINE`]).
pub fn max_atoms_in(len: usize) -> usize {
    (len + 1) / MIN_BYTES_PER_ATOM_LINE
}

struct Snapshot {
    timestep: u64,
    natoms: usize,
    /// Line number (1-based) of the count, for messages.
    natoms_line: usize,
    bounds: Option<BoxBounds>,
    /// Line index (0-based) of the `ITEM: ATOMS` line.
    atoms_at: Option<usize>,
}

/// Read the snapshot `timestep` (the last if None); `admit` is asked about its declared
/// number of atoms before anything is allocated for them.
pub fn read(
    text: &str,
    path: &Path,
    timestep: Option<u64>,
    admit: &dyn Fn(usize) -> Result<(), SceneError>,
) -> Result<Raw, SceneError> {
    let lines: Vec<&str> = text.lines().collect();
    let mut snaps: Vec<Snapshot> = Vec::new();
    let mut k = 0;
    let next = |k: usize, what: &str| -> Result<&str, SceneError> {
        lines
            .get(k)
            .map(|l| l.trim())
            .ok_or_else(|| line_error(path, k + 1, format!("file ends where {what} was expected")))
    };
    while k < lines.len() {
        let line = lines[k].trim();
        if line.starts_with('#') {
            k += 1; // comments (LAMMPS writes none; a file made by hand may have them)
            continue;
        }
        let Some(item) = line.strip_prefix("ITEM:") else {
            if snaps.is_empty() && !line.is_empty() {
                return Err(line_error(
                    path,
                    k + 1,
                    format!("not a LAMMPS dump: expected `ITEM: TIMESTEP`, found `{line}`"),
                ));
            }
            k += 1; // atom lines, skipped here, read for the chosen snapshot below
            continue;
        };
        let item = item.trim();
        if item == "TIMESTEP" {
            let t = next(k + 1, "the timestep")?;
            let t = t.parse::<u64>().map_err(|_| {
                line_error(path, k + 2, format!("timestep `{t}` is not a whole number"))
            })?;
            snaps.push(Snapshot {
                timestep: t,
                natoms: 0,
                natoms_line: 0,
                bounds: None,
                atoms_at: None,
            });
            k += 2;
            continue;
        }
        let Some(snap) = snaps.last_mut() else {
            return Err(line_error(
                path,
                k + 1,
                format!("not a LAMMPS dump: `{line}` before the first `ITEM: TIMESTEP`"),
            ));
        };
        if item.starts_with("NUMBER OF ATOMS") {
            let t = next(k + 1, "the number of atoms")?;
            snap.natoms = t.parse().map_err(|_| {
                line_error(
                    path,
                    k + 2,
                    format!("number of atoms `{t}` is not a whole number"),
                )
            })?;
            snap.natoms_line = k + 2;
            let most = max_atoms_in(text.len());
            if snap.natoms > most {
                return Err(line_error(
                    path,
                    k + 2,
                    format!(
                        "`ITEM: NUMBER OF ATOMS` declares {} atoms; a file of {} bytes holds at most {most} (an atom line is at least {MIN_BYTES_PER_ATOM_LINE} bytes)",
                        snap.natoms,
                        text.len()
                    ),
                ));
            }
            k += 2;
        } else if let Some(flags) = item.strip_prefix("BOX BOUNDS") {
            let flags: Vec<&str> = flags.split_whitespace().collect();
            if flags.iter().any(|f| matches!(*f, "xy" | "xz" | "yz")) {
                return Err(line_error(
                    path,
                    k + 1,
                    "triclinic box (xy xz yz): not supported, only orthogonal boxes",
                ));
            }
            let mut lo_hi = [(0.0, 0.0); 2];
            for (d, slot) in lo_hi.iter_mut().enumerate() {
                let t = next(k + 1 + d, "the box bounds")?;
                let v: Vec<f64> = t
                    .split_whitespace()
                    .filter_map(|s| s.parse().ok())
                    .collect();
                if v.len() < 2 || v[1].partial_cmp(&v[0]) != Some(std::cmp::Ordering::Greater) {
                    return Err(line_error(
                        path,
                        k + 2 + d,
                        format!("box bounds `{t}`: expected `lo hi` with lo < hi"),
                    ));
                }
                *slot = (v[0], v[1]);
            }
            snap.bounds = Some(BoxBounds {
                xlo: lo_hi[0].0,
                xhi: lo_hi[0].1,
                ylo: lo_hi[1].0,
                yhi: lo_hi[1].1,
                x_periodic: flags.first() == Some(&"pp"),
            });
            k += 2; // a third line (z) for a 3D box is skipped as an atom-less line
        } else if item.starts_with("ATOMS") {
            snap.atoms_at = Some(k);
            // The rows of the block run to the next `ITEM:` line or the file's end
            // (blank lines at the very end aside). A count that disagrees with them is an
            // error, not a note: a dump cut short or two dumps written into one file are
            // a wrong input, and reading the declared count of rows would take some of
            // the discs silently (or take the next snapshot's header for atoms).
            let end = lines[k + 1..]
                .iter()
                .position(|l| l.trim_start().starts_with("ITEM:"))
                .map_or(lines.len(), |p| k + 1 + p);
            let rows = lines[k + 1..end]
                .iter()
                .rposition(|l| !l.trim().is_empty())
                .map_or(0, |p| p + 1);
            if rows != snap.natoms {
                let declared = match snap.natoms_line {
                    0 => "no `ITEM: NUMBER OF ATOMS` precedes it (0 atoms)".to_string(),
                    l => format!(
                        "`ITEM: NUMBER OF ATOMS` (line {l}) declares {} atoms",
                        snap.natoms
                    ),
                };
                let found = match rows {
                    0 => "no atom line follows `ITEM: ATOMS`".to_string(),
                    n => format!(
                        "{n} atom lines follow `ITEM: ATOMS` (lines {}..={})",
                        k + 2,
                        k + 1 + n
                    ),
                };
                return Err(line_error(
                    path,
                    k + 1,
                    format!(
                        "timestep {}: {declared}, but {found}: a dump cut short or two dumps in one file; make the count and the rows agree",
                        snap.timestep
                    ),
                ));
            }
            k = end;
        } else {
            k += 1; // other ITEMs (none in dump custom): ignored
        }
    }
    if snaps.is_empty() {
        return Err(SceneError::File(format!(
            "{}: empty dump (no `ITEM: TIMESTEP`)",
            path.display()
        )));
    }
    let count = snaps.len();
    let snap = match timestep {
        None => snaps.last().unwrap(),
        Some(t) => snaps.iter().find(|s| s.timestep == t).ok_or_else(|| {
            let have: Vec<String> = snaps.iter().map(|s| s.timestep.to_string()).collect();
            SceneError::field(
                "initial.format.timestep",
                t,
                format!("a timestep in the dump: {}", have.join(", ")),
            )
        })?,
    };
    let at = snap.atoms_at.ok_or_else(|| {
        SceneError::File(format!(
            "{}: timestep {} has no `ITEM: ATOMS` block",
            path.display(),
            snap.timestep
        ))
    })?;
    let names: Vec<&str> = lines[at].trim()["ITEM:".len()..].trim()["ATOMS".len()..]
        .split_whitespace()
        .collect();
    let mut seen = std::collections::HashMap::new();
    if let Some((a, b)) = names
        .iter()
        .enumerate()
        .find_map(|(b, n)| seen.insert(*n, b).map(|a| (a, b)))
    {
        return Err(line_error(
            path,
            at + 1,
            format!(
                "`ITEM: ATOMS {}` names column `{}` twice (columns {} and {}): each column once",
                names.join(" "),
                names[a],
                a + 1,
                b + 1
            ),
        ));
    }
    fn col(names: &[&str], cands: &[&'static str]) -> Option<(usize, &'static str)> {
        cands
            .iter()
            .find_map(|c| names.iter().position(|n| n == c).map(|p| (p, *c)))
    }
    let missing = |what: &str| {
        line_error(
            path,
            at + 1,
            format!("`ITEM: ATOMS {}` has no {what} column", names.join(" ")),
        )
    };
    let (cx, nx) =
        col(&names, &["x", "xu", "xs", "xsu"]).ok_or_else(|| missing("x (x, xu, xs or xsu)"))?;
    let (cy, ny) =
        col(&names, &["y", "yu", "ys", "ysu"]).ok_or_else(|| missing("y (y, yu, ys or ysu)"))?;
    let (cs, ns) =
        col(&names, &["radius", "diameter"]).ok_or_else(|| missing("radius or diameter"))?;
    let cid = col(&names, &["id"]).map(|c| c.0);
    // z is dropped (crumble is 2D): a 3D dump is projected onto the x–y plane, said in
    // the load report with the largest |z| (a 2D pour, `dimension 2`, writes z = 0).
    let cz = col(&names, &["z", "zu", "zs", "zsu"]);
    let mut max_z = (0.0f64, 0usize);
    let scaled_x = nx.starts_with("xs");
    let scaled_y = ny.starts_with("ys");
    if (scaled_x || scaled_y) && snap.bounds.is_none() {
        return Err(missing("box (ITEM: BOX BOUNDS) for the scaled coordinates"));
    }
    admit(snap.natoms)?;
    let b = snap.bounds;
    let mut raw = Raw::default();
    let mut precision = Precision::default();
    let mut ids = cid.map(|_| Vec::with_capacity(snap.natoms));
    for k in at + 1..at + 1 + snap.natoms {
        let Some(line) = lines.get(k) else {
            return Err(line_error(
                path,
                k + 1,
                format!("file ends after {} of {} atoms", k - at - 1, snap.natoms),
            ));
        };
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() != names.len() {
            return Err(line_error(
                path,
                k + 1,
                format!(
                    "expected {} columns ({}), found `{}`",
                    names.len(),
                    names.join(" "),
                    line.trim()
                ),
            ));
        }
        let num = |c: usize, mul: f64, precision: &mut Precision| -> Result<f64, SceneError> {
            let v = f[c].parse::<f64>().map_err(|_| {
                line_error(
                    path,
                    k + 1,
                    format!("column `{}` = `{}` is not a number", names[c], f[c]),
                )
            })?;
            precision.observe(f[c], v * mul);
            Ok(v)
        };
        let (lx, ly) = b.map_or((1.0, 1.0), |b| (b.xhi - b.xlo, b.yhi - b.ylo));
        let mut x = num(cx, if scaled_x { lx } else { 1.0 }, &mut precision)?;
        let mut y = num(cy, if scaled_y { ly } else { 1.0 }, &mut precision)?;
        let s = num(cs, 1.0, &mut precision)?;
        if scaled_x {
            x = b.unwrap().xlo + x * lx;
        }
        if scaled_y {
            y = b.unwrap().ylo + y * ly;
        }
        if let Some((c, _)) = cz {
            if let Ok(z) = f[c].parse::<f64>() {
                if z.abs() > max_z.0 || z.is_nan() {
                    max_z = (z.abs(), k + 1);
                }
            }
        }
        if let (Some(ids), Some(c)) = (ids.as_mut(), cid) {
            ids.push(f[c].parse::<i64>().map_err(|_| {
                line_error(
                    path,
                    k + 1,
                    format!("atom id `{}` is not a whole number", f[c]),
                )
            })?);
        }
        raw.discs
            .push((x, y, if ns == "diameter" { 0.5 * s } else { s }));
    }
    raw.ids = ids;
    if let Some((_, nz)) = cz {
        if max_z.0 != 0.0 {
            raw.notes.push(format!(
                "note: column {nz} is not 0: the discs are projected onto the x–y plane (z dropped); the largest |{nz}| is {} (line {})",
                max_z.0, max_z.1
            ));
        }
    }
    raw.bounds = b;
    raw.precision = precision;
    raw.source = format!(
        "LAMMPS dump {}, timestep {} ({} of {count} snapshots), columns {nx} {ny} {ns}{}",
        path.display(),
        snap.timestep,
        if timestep.is_some() {
            "chosen"
        } else {
            "the last"
        },
        match b {
            Some(b) if b.x_periodic => ", x periodic (pp)",
            Some(_) => ", x not periodic",
            None => ", no box",
        }
    );
    Ok(raw)
}
