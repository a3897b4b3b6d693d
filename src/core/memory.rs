//! Resource bounds: the memory a scene needs, estimated before anything is allocated, so
//! that a scene too big for the machine is refused with a named error (by `crumble check`
//! as by `crumble run`) instead of aborting on allocation or panicking on a capacity
//! overflow (`width: 1e300`, `width: 1e12`, `radius: Fixed(1e-300)`, a packing-file
//! disc at y = 1e11, a lattice 2^30 wide).
//!
//! The estimate is an upper bound of the structures that grow with the scene, each in
//! f64 (no overflow whatever the input):
//! - off-lattice: the deposit's grid columns (two containers: the packing and the next
//!   one), the surface-height columns of the analysis, the discs (two containers, the cut's
//!   fragments and its sort keys), the cut's portion index (rows of the mesh up to the
//!   height a packing can reach, times the cells of a row), the picture, the VTK file;
//! - lattice: the two lattices (1 bit per site up to the height a packing can reach), the
//!   column heights, the fragment runs of a cell row, the mass histogram, the picture,
//!   the VTK file;
//! - both: a working set per rayon thread.
//!
//! The height a packing can reach is bounded by the given discs' top and by the height of
//! its discs (sites) spread over the width at the solid fraction [`MIN_SOLID_FRACTION`];
//! never more than all of them stacked in one column.
//!
//! This file holds what both models share: the machine's memory, the estimate's type and
//! its common parts, and the refusal; each model estimates its own structures
//! (`offlattice/model/memory.rs`, `lattice/memory.rs`).

use crate::core::error::SceneError;

/// Lowest solid fraction (area fraction; lattice: site density) assumed for the height a
/// packing can reach. The loosest packings crumble makes are well above it (the fractal
/// steady states of the README's benchmarks); 0.05 leaves a margin of several times.
pub const MIN_SOLID_FRACTION: f64 = 0.05;

/// Memory assumed when the machine's cannot be read (no /proc/meminfo): 16 GiB.
pub const FALLBACK_MEMORY_BYTES: u64 = 16 << 30;

/// Working set per rayon thread: its stack and scratch buffers.
pub const BYTES_PER_THREAD: f64 = 8.0 * 1024.0 * 1024.0;

/// The program itself: code, libraries, allocator arenas.
pub const BYTES_BASELINE: f64 = 32.0 * 1024.0 * 1024.0;

/// Where the machine's memory figure comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MachineMemory {
    pub bytes: u64,
    /// `/proc/meminfo` MemTotal, or the fixed fallback.
    pub source: &'static str,
}

/// The machine's memory: MemTotal of /proc/meminfo, else [`FALLBACK_MEMORY_BYTES`].
pub fn machine_memory() -> MachineMemory {
    let total = std::fs::read_to_string("/proc/meminfo").ok().and_then(|t| {
        let line = t.lines().find(|l| l.starts_with("MemTotal:"))?;
        let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kb * 1024)
    });
    match total {
        Some(bytes) => MachineMemory {
            bytes,
            source: "MemTotal of /proc/meminfo",
        },
        None => MachineMemory {
            bytes: FALLBACK_MEMORY_BYTES,
            source: "fixed cap (no /proc/meminfo)",
        },
    }
}

/// An estimate of a scene's memory, by part (bytes, as f64: never overflows).
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    pub parts: Vec<(&'static str, f64)>,
}

impl Estimate {
    pub fn bytes(&self) -> f64 {
        self.parts.iter().map(|p| p.1).sum()
    }

    /// The largest part, for the error message.
    fn largest(&self) -> (&'static str, f64) {
        self.parts
            .iter()
            .copied()
            .fold(("", 0.0), |a, b| if b.1 > a.1 { b } else { a })
    }
}

/// Human form of a byte count.
pub fn human(bytes: f64) -> String {
    const UNITS: [&str; 6] = ["B", "KiB", "MiB", "GiB", "TiB", "PiB"];
    let mut v = bytes;
    for u in UNITS {
        if v < 1024.0 {
            return format!("{v:.1} {u}");
        }
        v /= 1024.0;
    }
    format!("{bytes:.3e} B")
}

/// The parts every scene's estimate ends with: VTK snapshots of `points` points (when
/// `vtk`), the worker threads, the program.
pub fn common_parts(vtk: bool, points: f64, threads: usize) -> [(&'static str, f64); 3] {
    [
        (
            "VTK snapshots",
            if vtk {
                VTK_BYTES_PER_POINT * points
            } else {
                0.0
            },
        ),
        ("threads", BYTES_PER_THREAD * threads as f64),
        ("program", BYTES_BASELINE),
    ]
}

/// A point of a VTK snapshot in memory while it is written: its coordinates and arrays
/// (36 B), their base64 text (4/3 of that) and the XML document holding it.
pub const VTK_BYTES_PER_POINT: f64 = 160.0;

/// The estimate, or the named error when it exceeds the machine's memory. Scene
/// validation calls it before its own allocations (the overlap check of given discs
/// builds a deposit grid).
pub fn refuse_if_too_big(est: Estimate) -> Result<Estimate, SceneError> {
    let mem = machine_memory();
    let bytes = est.bytes();
    if !(bytes.is_finite() && bytes <= mem.bytes as f64) {
        let (part, b) = est.largest();
        return Err(SceneError::Resources(format!(
            "the scene needs an estimated {} (largest part: {part}, {}), more than the machine's memory, {} ({}); make the container narrower or lower, or use fewer discs or particles",
            human(bytes),
            human(b),
            human(mem.bytes as f64),
            mem.source
        )));
    }
    Ok(est)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn human_sizes() {
        assert_eq!(human(512.0), "512.0 B");
        assert_eq!(human(3.0 * 1024.0 * 1024.0), "3.0 MiB");
        assert!(human(f64::INFINITY).contains("inf"));
    }
}
