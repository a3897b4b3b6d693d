//! Disk bounds: the bytes a run writes into its directory, estimated before it starts, so
//! that a scene that would fill the disk (`generations: 1000000000` with
//! `snapshot_every: 5`: some 2·10^8 snapshots) is refused with the numbers by `crumble
//! check` as by `crumble run`, instead of filling the filesystem for days.
//!
//! The estimate is an upper bound of the run directory at its largest: the snapshots
//! (their number × each file's largest size), `generations.csv` and
//! `fragment_masses.csv` (rows × the widest cells), `scene.ron`, `summary.json`, and the
//! checkpoint twice (the new one is written beside the old before it replaces it). Numbers
//! are written with Rust's shortest round-trip `{}`, which never uses an exponent: a cell
//! is bounded by [`num_chars`] from the range of its values. A PNG is bounded by its raw
//! pixels (deflate never grows data by more than its stored blocks' headers), so a run
//! with pictures is estimated well above what it writes; without pictures the estimate is
//! within a few times the directory's size (tested).
//!
//! This file holds what both models share: the estimate's type, the snapshot count, the
//! free space of a directory's filesystem and the refusal; each model estimates its own
//! files (`offlattice/model/memory.rs`, `lattice/memory.rs`, beside their memory).

use crate::core::error::SceneError;
use crate::core::memory::human;
use std::path::{Path, PathBuf};

/// One part of a run's disk estimate.
#[derive(Clone, Debug, PartialEq)]
pub struct DiskPart {
    pub what: &'static str,
    pub bytes: f64,
    /// The scene field that sets it, for the refusal.
    pub change: &'static str,
}

/// What a run of either model writes besides its snapshot files and pictures: the VTK
/// snapshots (`vtk`: `snapshots` of `points` points), the two tables, and `scene.ron`,
/// `summary.json` (growing with the `rows` of the run) and two checkpoints of `checkpoint`
/// bytes. `size_field` names the scene field that sets the size (`discs`, `particles`).
#[allow(clippy::too_many_arguments)]
pub fn common_parts(
    vtk: bool,
    snapshots: f64,
    points: f64,
    tables: f64,
    scene_bytes: f64,
    rows: f64,
    checkpoint: f64,
    size_field: &'static str,
) -> [DiskPart; 3] {
    [
        DiskPart {
            what: "VTK snapshots",
            bytes: if vtk {
                snapshots * (4096.0 + VTK_DISK_BYTES_PER_POINT * points)
            } else {
                0.0
            },
            change: "output.vtk (false), or output.snapshot_every",
        },
        DiskPart {
            what: "generations.csv and fragment_masses.csv",
            bytes: tables,
            change: "generations",
        },
        DiskPart {
            what: "scene.ron, summary.json and two checkpoints",
            bytes: scene_bytes
                + SUMMARY_BYTES
                + SUMMARY_BYTES_PER_GENERATION * rows
                + 2.0 * checkpoint
                + SLACK_BYTES,
            change: size_field,
        },
    ]
}

/// The bytes a run writes, by part (f64: never overflows).
#[derive(Clone, Debug, PartialEq)]
pub struct DiskEstimate {
    pub parts: Vec<DiskPart>,
    /// Snapshots the run writes (generation 0 and the last included).
    pub snapshots: f64,
}

impl DiskEstimate {
    pub fn bytes(&self) -> f64 {
        self.parts.iter().map(|p| p.bytes).sum()
    }

    /// The largest part, for the refusal.
    pub fn largest(&self) -> Option<&DiskPart> {
        self.parts
            .iter()
            .fold(None, |a: Option<&DiskPart>, b| match a {
                Some(a) if a.bytes >= b.bytes => Some(a),
                _ => Some(b),
            })
    }
}

/// Files of a few kilobytes besides (the lock, the progress of a sweep's partial folder).
pub const SLACK_BYTES: f64 = 16.0 * 1024.0;

/// Largest `summary.json` per generation of the run, and its fixed part (the load report
/// of an imported packing included).
pub const SUMMARY_BYTES: f64 = 64.0 * 1024.0;
pub const SUMMARY_BYTES_PER_GENERATION: f64 = 64.0;

/// Widest cell of `generations.csv` and `fragment_masses.csv` that is not a length (a
/// count below 2^64 is 20 digits; a fraction or a time in seconds, as `{}` writes it, at
/// most 17 significant digits after at most 12 zeros, `0.` and a sign).
pub const CELL_CHARS: f64 = 40.0;

/// Snapshots of a run of `generations` generations: generation 0, the last, those listed
/// in `listed`, every `every`-th (0: none).
pub fn snapshot_count(listed: &[u32], every: u32, generations: u32) -> f64 {
    let every_part = if every > 0 {
        (generations / every) as f64 + 1.0
    } else {
        1.0
    };
    let is_counted = |g: u32| g == 0 || (every > 0 && g.is_multiple_of(every));
    let last = if is_counted(generations) { 0.0 } else { 1.0 };
    let mut extra: Vec<u32> = listed
        .iter()
        .copied()
        .filter(|&g| g <= generations && g != generations && !is_counted(g))
        .collect();
    extra.sort_unstable();
    extra.dedup();
    every_part + last + extra.len() as f64
}

/// Most characters `{}` writes for a finite f64 whose magnitude is at most `hi` and, when
/// it is not 0, at least `lo`: a sign, the integer digits, the point, the zeros after it,
/// 17 significant digits.
pub fn num_chars(lo: f64, hi: f64) -> f64 {
    let int_digits = if hi >= 1.0 {
        hi.log10().floor() + 1.0
    } else {
        1.0
    };
    let zeros = if lo > 0.0 && lo < 1.0 {
        (-lo.log10()).ceil()
    } else {
        0.0
    };
    1.0 + int_digits + 1.0 + zeros + 17.0
}

/// Largest PNG of a `pw × ph` RGB picture: the raw rows (a filter byte each), deflate's
/// stored-block headers, the chunks' headers.
pub fn png_bytes(pw: f64, ph: f64) -> f64 {
    let raw = (3.0 * pw + 1.0) * ph;
    raw * 1.01 + 4096.0
}

/// A VTK snapshot point on disk: coordinates, connectivity, offset and the arrays, in the
/// XML file's inline encoding (base64 or text), with room to spare.
pub const VTK_DISK_BYTES_PER_POINT: f64 = 256.0;

/// The nearest existing ancestor of `path` (itself if it exists), where its files will be.
pub fn existing_ancestor(path: &Path) -> PathBuf {
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir()
            .map(|d| d.join(path))
            .unwrap_or_else(|_| path.to_path_buf())
    };
    let mut p = abs.as_path();
    loop {
        if p.exists() {
            return p.to_path_buf();
        }
        match p.parent() {
            Some(q) => p = q,
            None => return abs,
        }
    }
}

/// Bytes free to an unprivileged process on the filesystem holding `dir` (statvfs
/// `f_bavail × f_frsize`); `None` where it cannot be read.
#[cfg(target_os = "linux")]
pub fn free_bytes(dir: &Path) -> Option<f64> {
    use std::os::unix::ffi::OsStrExt;
    let c = std::ffi::CString::new(dir.as_os_str().as_bytes()).ok()?;
    let mut st: libc::statvfs = unsafe { std::mem::zeroed() };
    // SAFETY: `c` is a NUL-terminated path and `st` a writable statvfs.
    let rc = unsafe { libc::statvfs(c.as_ptr(), &mut st) };
    (rc == 0).then(|| st.f_bavail as f64 * st.f_frsize as f64)
}

#[cfg(not(target_os = "linux"))]
pub fn free_bytes(_dir: &Path) -> Option<f64> {
    None
}

/// The free space a run into `out` may fill: where it is measured, and how much.
#[derive(Clone, Debug, PartialEq)]
pub struct FreeSpace {
    pub at: PathBuf,
    pub bytes: Option<f64>,
}

/// The free space of `out`'s filesystem (that of its nearest existing ancestor).
pub fn free_space(out: &Path) -> FreeSpace {
    let at = existing_ancestor(out);
    let bytes = free_bytes(&at);
    FreeSpace { at, bytes }
}

/// Bytes of the files directly in `dir` (0 when it is not a directory).
fn files_bytes(dir: &Path) -> f64 {
    std::fs::read_dir(dir).map_or(0.0, |entries| {
        entries
            .filter_map(|e| e.ok()?.metadata().ok())
            .filter(|m| m.is_file())
            .map(|m| m.len() as f64)
            .sum()
    })
}

/// The estimate, or the named error when what it leaves to write (the estimate less the
/// files `out` holds already) exceeds the free space of `out`'s filesystem (not refused
/// where the free space cannot be read).
pub fn refuse_if_disk_too_small(
    est: DiskEstimate,
    out: &Path,
) -> Result<(DiskEstimate, FreeSpace), SceneError> {
    let free = free_space(out);
    let bytes = est.bytes();
    // What `out` holds already (a run resumed, or found finished) is part of the estimate
    // and takes no more space.
    let need = (bytes - files_bytes(out)).max(0.0);
    let fits = match free.bytes {
        Some(f) => bytes.is_finite() && need <= f,
        None => bytes.is_finite(),
    };
    if !fits {
        let (what, b, change) = est
            .largest()
            .map_or(("", 0.0, ""), |p| (p.what, p.bytes, p.change));
        return Err(SceneError::Resources(format!(
            "the run would write an estimated {} ({} snapshots; largest part: {what}, {}) into {}, more than the {} free on its filesystem ({}); change {change}",
            human(bytes),
            format!("{:.0}", est.snapshots),
            human(b),
            out.display(),
            free.bytes.map_or("unknown".into(), human),
            free.at.display(),
        )));
    }
    Ok((est, free))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapshots_are_counted_once() {
        assert_eq!(snapshot_count(&[], 0, 10), 2.0);
        assert_eq!(snapshot_count(&[], 5, 10), 3.0);
        assert_eq!(snapshot_count(&[], 5, 12), 4.0);
        assert_eq!(snapshot_count(&[3, 3, 5, 12, 40], 5, 12), 5.0);
        assert_eq!(snapshot_count(&[], 5, 1_000_000_000), 200_000_001.0);
        assert_eq!(snapshot_count(&[], 0, 0), 1.0);
    }

    #[test]
    fn number_widths_bound_what_display_writes() {
        for v in [
            0.0,
            1e-7,
            0.1234567890123,
            3.0,
            12.345678901234567,
            1e20,
            959.9999,
        ] {
            let s = format!("{v}");
            assert!(s.len() as f64 <= num_chars(1e-7, 1e20), "{s}");
        }
    }
}
