//! Resource bounds: the memory a scene needs, estimated before anything is allocated, so
//! that a scene too big for the machine is refused with a named error (by `crumble check`
//! as by `crumble run`) instead of aborting on allocation or panicking on a capacity
//! overflow (issue 8: `width: 1e300`, `width: 1e12`, `radius: Fixed(1e-300)`, a packing-file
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

use crate::scene::{OffLatticeScene, Scene, SceneError};

/// Lowest solid fraction (area fraction; lattice: site density) assumed for the height a
/// packing can reach. The loosest packings crumble makes are well above it (the fractal
/// steady states of the README's benchmarks); 0.05 leaves a margin of several times.
pub const MIN_SOLID_FRACTION: f64 = 0.05;

/// Memory assumed when the machine's cannot be read (no /proc/meminfo): 16 GiB.
pub const FALLBACK_MEMORY_BYTES: u64 = 16 << 30;

/// Working set per rayon thread: its stack and scratch buffers.
const BYTES_PER_THREAD: f64 = 8.0 * 1024.0 * 1024.0;

/// Bytes per disc: two containers (the disc, 24 B, and its grid entry, 32 B, each), the
/// fragment id (4 B), the cut's fragment lists (24 B + list headers) and its sort keys and
/// order (8 B), the vectors' growth (up to twice their length). Measured: 274 B per disc
/// (peak RSS of 200,000 and 20,000 discs, 3 generations, no pictures); twice that here.
const BYTES_PER_DISC: f64 = 512.0;

/// The program itself: code, libraries, allocator arenas.
const BYTES_BASELINE: f64 = 32.0 * 1024.0 * 1024.0;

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

/// Memory of an off-lattice scene; `given`: its discs (packing file or list), if any.
pub fn estimate_offlattice(
    s: &OffLatticeScene,
    given: Option<&[(f64, f64, f64)]>,
    threads: usize,
) -> Estimate {
    let discs = given.unwrap_or(&[]);
    let n = match given {
        Some(d) => d.len() as f64,
        None => s.discs.unwrap_or(0) as f64,
    };
    let rmax = s.radius_range(discs).1;
    let rmean = if discs.is_empty() {
        s.radius.mean()
    } else {
        discs.iter().map(|d| d.2).sum::<f64>() / n
    };
    let w = s.width;
    let grid_columns = (w / (2.0 * rmax)).floor().max(1.0);
    let given_top = discs.iter().map(|d| d.1 + d.2).fold(0.0f64, f64::max);
    let spread = n * std::f64::consts::PI * rmean * rmean / (w * MIN_SOLID_FRACTION);
    let stacked = n * 2.0 * rmax;
    let height = given_top.max(spread.min(stacked)) + 2.0 * s.mesh;
    let portions = (height / s.mesh).floor().max(1.0) * (w / s.mesh).round().max(1.0);
    Estimate {
        parts: vec![
            (
                "deposit grid columns (width / largest diameter)",
                2.0 * 32.0 * grid_columns,
            ),
            (
                "surface-height columns (width / 1)",
                8.0 * (w / crate::offlattice::analysis::SURFACE_COLUMN_WIDTH).max(1.0),
            ),
            ("discs", BYTES_PER_DISC * n),
            (
                "portions of the cut (mesh cells up to the packing's height)",
                16.0 * portions,
            ),
            (
                "pictures",
                if s.output.pictures {
                    offlattice_picture_bytes(w, height)
                } else {
                    0.0
                },
            ),
        ]
        .into_iter()
        .chain(common_parts(s.output.vtk, n, threads))
        .collect(),
    }
}

/// The parts every scene's estimate ends with: VTK snapshots of `points` points (when
/// `vtk`), the worker threads, the program.
fn common_parts(vtk: bool, points: f64, threads: usize) -> [(&'static str, f64); 3] {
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
const VTK_BYTES_PER_POINT: f64 = 160.0;

/// The picture of an off-lattice packing of height `height` (RGB, and its PNG encoding),
/// at the scale of [`crate::offlattice::picture`]: at most 2000 pixels across and 4000
/// high, between 0.25 and 8 pixels per mean radius, at most 16000 pixels high.
fn offlattice_picture_bytes(width: f64, height: f64) -> f64 {
    let h = height.max(1.0) * 1.02;
    let s = (2000.0 / width).min(4000.0 / h).clamp(0.25, 8.0);
    let (pw, ph) = ((width * s).ceil(), (h * s).ceil().min(16000.0));
    2.0 * 3.0 * pw * ph
}

/// Memory of a lattice scene.
pub fn estimate_lattice(s: &crate::scene::LatticeScene, threads: usize) -> Estimate {
    let w = s.width as f64;
    let n = s.particles as f64;
    let rows = (n / (w * MIN_SOLID_FRACTION)).min(n) + 2.0 * s.mesh as f64;
    let words = (w / 64.0).ceil();
    Estimate {
        parts: vec![
            (
                "two lattices (1 bit per site up to the packing's height)",
                2.0 * 8.0 * words * rows,
            ),
            // Column heights of the container and of the next one, the deposition's
            // scratch profiles, the analysis' bands.
            ("column heights and profiles (width)", 32.0 * w),
            // Runs of the cell rows in flight (pipelined: two cell rows), 6 B each, at most
            // one per particle of a cell row.
            (
                "fragment runs of two cell rows",
                2.0 * 8.0 * (w * s.mesh as f64).min(n),
            ),
            (
                "mass histogram (mesh^2 masses)",
                8.0 * (s.mesh as f64).powi(2).min(n),
            ),
            (
                "pictures",
                if s.output.pictures {
                    // One pixel per s x s sites, no side above 4096 (lattice::io::picture).
                    let scale = (rows.max(w) / 4096.0).ceil().max(1.0);
                    2.0 * 3.0 * (w / scale).ceil() * (rows / scale).ceil()
                } else {
                    0.0
                },
            ),
        ]
        .into_iter()
        .chain(common_parts(s.output.vtk, n, threads))
        .collect(),
    }
}

/// Refuse a scene whose estimate exceeds the machine's memory; `given`: the discs of an
/// off-lattice scene that gives them (read by [`OffLatticeScene::given_discs`]).
pub fn check(
    scene: &Scene,
    given: Option<&[(f64, f64, f64)]>,
    threads: usize,
) -> Result<Estimate, SceneError> {
    let est = match scene {
        Scene::OffLattice(s) => estimate_offlattice(s, given, threads),
        Scene::Lattice(s) => estimate_lattice(s, threads),
    };
    refuse_if_too_big(est)
}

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

/// Everything `crumble run` checks before it writes a file, in the order it does: the
/// scene's fields, the given discs (packing file or list), the memory. `crumble check`
/// calls the same, so it accepts exactly what `run` accepts.
pub fn check_runnable(scene: &Scene, threads: usize) -> Result<Estimate, SceneError> {
    scene.validate()?;
    let given = match scene {
        Scene::OffLattice(s) => s.given_discs()?,
        Scene::Lattice(_) => None,
    };
    check(scene, given.as_deref(), threads)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_scene_fits_and_a_huge_width_does_not() {
        let s = Scene::default_scene();
        let est = check(&s, None, 2).expect("the default scene fits");
        assert!(est.bytes() > 1e6 && est.bytes() < 1e9, "{}", est.bytes());
        let Scene::OffLattice(mut o) = s else {
            panic!()
        };
        o.width = 1e300;
        let e = check(&Scene::OffLattice(o), None, 2)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("estimated") && e.contains("machine's memory"),
            "{e}"
        );
    }

    #[test]
    fn human_sizes() {
        assert_eq!(human(512.0), "512.0 B");
        assert_eq!(human(3.0 * 1024.0 * 1024.0), "3.0 MiB");
        assert!(human(f64::INFINITY).contains("inf"));
    }
}
