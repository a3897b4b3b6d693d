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
    let snaps = scan(text, &lines, path)?;
    let count = snaps.len();
    let snap = choose(&snaps, timestep)?;
    let at = snap.atoms_at.ok_or_else(|| {
        SceneError::File(format!(
            "{}: timestep {} has no `ITEM: ATOMS` block",
            path.display(),
            snap.timestep
        ))
    })?;
    let cols = columns(lines[at], at, path, snap.bounds.is_some())?;
    admit(snap.natoms)?;
    let mut raw = atoms(&lines, at, snap, &cols, path)?;
    raw.bounds = snap.bounds;
    raw.source = format!(
        "LAMMPS dump {}, timestep {} ({} of {count} snapshots), columns {} {} {}{}",
        path.display(),
        snap.timestep,
        if timestep.is_some() {
            "chosen"
        } else {
            "the last"
        },
        cols.x.1,
        cols.y.1,
        cols.size.1,
        match snap.bounds {
            Some(b) if b.x_periodic => ", x periodic (pp)",
            Some(_) => ", x not periodic",
            None => ", no box",
        }
    );
    Ok(raw)
}

/// Every snapshot's header (timestep, declared atoms, box, where its atoms start), each
/// atom block checked against its declared count.
fn scan(text: &str, lines: &[&str], path: &Path) -> Result<Vec<Snapshot>, SceneError> {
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
            snap.bounds = Some(box_bounds(flags, k, &next, path)?);
            k += 2; // a third line (z) for a 3D box is skipped as an atom-less line
        } else if item.starts_with("ATOMS") {
            snap.atoms_at = Some(k);
            k = atom_block_end(lines, k, snap, path)?;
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
    Ok(snaps)
}

/// The box of an `ITEM: BOX BOUNDS` line at `k` (its flags given) and the two lines after.
fn box_bounds<'a>(
    flags: &str,
    k: usize,
    next: &dyn Fn(usize, &str) -> Result<&'a str, SceneError>,
    path: &Path,
) -> Result<BoxBounds, SceneError> {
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
    Ok(BoxBounds {
        xlo: lo_hi[0].0,
        xhi: lo_hi[0].1,
        ylo: lo_hi[1].0,
        yhi: lo_hi[1].1,
        x_periodic: flags.first() == Some(&"pp"),
    })
}

/// The line after the atom block of the `ITEM: ATOMS` line at `k`, its rows checked
/// against the snapshot's declared count. The rows run to the next `ITEM:` line or the
/// file's end (blank lines at the very end aside). A count that disagrees with them is an
/// error, not a note: a dump cut short or two dumps written into one file are a wrong
/// input, and reading the declared count of rows would take some of the discs silently
/// (or take the next snapshot's header for atoms).
fn atom_block_end(
    lines: &[&str],
    k: usize,
    snap: &Snapshot,
    path: &Path,
) -> Result<usize, SceneError> {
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
    Ok(end)
}

/// The snapshot of `timestep` (the last if None).
fn choose(snaps: &[Snapshot], timestep: Option<u64>) -> Result<&Snapshot, SceneError> {
    match timestep {
        None => Ok(snaps.last().expect("scan returns at least one snapshot")),
        Some(t) => snaps.iter().find(|s| s.timestep == t).ok_or_else(|| {
            let have: Vec<String> = snaps.iter().map(|s| s.timestep.to_string()).collect();
            SceneError::field(
                "initial.format.timestep",
                t,
                format!("a timestep in the dump: {}", have.join(", ")),
            )
        }),
    }
}

/// The columns of an `ITEM: ATOMS` line: index and name of x, y and the size, the id and
/// z if present, and the names of all.
struct Columns<'a> {
    names: Vec<&'a str>,
    x: (usize, &'static str),
    y: (usize, &'static str),
    size: (usize, &'static str),
    id: Option<usize>,
    z: Option<(usize, &'static str)>,
}

/// Find the columns by name on the `ITEM: ATOMS` line `line` (at index `at`); `has_box`:
/// whether the snapshot has a box (scaled coordinates need one).
fn columns<'a>(
    line: &'a str,
    at: usize,
    path: &Path,
    has_box: bool,
) -> Result<Columns<'a>, SceneError> {
    let names: Vec<&str> = line.trim()["ITEM:".len()..].trim()["ATOMS".len()..]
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
    let x =
        col(&names, &["x", "xu", "xs", "xsu"]).ok_or_else(|| missing("x (x, xu, xs or xsu)"))?;
    let y =
        col(&names, &["y", "yu", "ys", "ysu"]).ok_or_else(|| missing("y (y, yu, ys or ysu)"))?;
    let size = col(&names, &["radius", "diameter"]).ok_or_else(|| missing("radius or diameter"))?;
    let id = col(&names, &["id"]).map(|c| c.0);
    // z is dropped (crumble is 2D): a 3D dump is projected onto the x–y plane, said in
    // the load report with the largest |z| (a 2D pour, `dimension 2`, writes z = 0).
    let z = col(&names, &["z", "zu", "zs", "zsu"]);
    if (x.1.starts_with("xs") || y.1.starts_with("ys")) && !has_box {
        return Err(missing("box (ITEM: BOX BOUNDS) for the scaled coordinates"));
    }
    Ok(Columns {
        names,
        x,
        y,
        size,
        id,
        z,
    })
}

/// The atom rows of `snap` (its `ITEM: ATOMS` line at `at`), in the file's units.
fn atoms(
    lines: &[&str],
    at: usize,
    snap: &Snapshot,
    cols: &Columns,
    path: &Path,
) -> Result<Raw, SceneError> {
    let names = &cols.names;
    let scaled_x = cols.x.1.starts_with("xs");
    let scaled_y = cols.y.1.starts_with("ys");
    let b = snap.bounds;
    let mut max_z = (0.0f64, 0usize);
    let mut raw = Raw::default();
    let mut precision = Precision::default();
    let mut ids = cols.id.map(|_| Vec::with_capacity(snap.natoms));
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
        let mut x = num(cols.x.0, if scaled_x { lx } else { 1.0 }, &mut precision)?;
        let mut y = num(cols.y.0, if scaled_y { ly } else { 1.0 }, &mut precision)?;
        let s = num(cols.size.0, 1.0, &mut precision)?;
        if scaled_x {
            x = b.unwrap().xlo + x * lx;
        }
        if scaled_y {
            y = b.unwrap().ylo + y * ly;
        }
        if let Some((c, _)) = cols.z {
            if let Ok(z) = f[c].parse::<f64>() {
                if z.abs() > max_z.0 || z.is_nan() {
                    max_z = (z.abs(), k + 1);
                }
            }
        }
        if let (Some(ids), Some(c)) = (ids.as_mut(), cols.id) {
            ids.push(f[c].parse::<i64>().map_err(|_| {
                line_error(
                    path,
                    k + 1,
                    format!("atom id `{}` is not a whole number", f[c]),
                )
            })?);
        }
        let r = if cols.size.1 == "diameter" {
            0.5 * s
        } else {
            s
        };
        raw.discs.push((x, y, r));
    }
    raw.ids = ids;
    if let Some((_, nz)) = cols.z {
        if max_z.0 != 0.0 {
            raw.notes.push(format!(
                "note: column {nz} is not 0: the discs are projected onto the x–y plane (z dropped); the largest |{nz}| is {} (line {})",
                max_z.0, max_z.1
            ));
        }
    }
    raw.precision = precision;
    Ok(raw)
}
