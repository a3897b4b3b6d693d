//! The memory an off-lattice scene needs, estimated before anything is allocated
//! (the parts are listed in `core/memory.rs`).

use crate::core::memory::{common_parts, Estimate, MIN_SOLID_FRACTION};
use crate::scene::OffLatticeScene;

/// Bytes per disc: two containers (the disc, 24 B, and its grid entry, 32 B, each), the
/// fragment id (4 B), the cut's fragment lists (24 B + list headers) and its sort keys and
/// order (8 B), the vectors' growth (up to twice their length). Measured: 274 B per disc
/// (peak RSS of 200,000 and 20,000 discs, 3 generations, no pictures); twice that here.
const BYTES_PER_DISC: f64 = 512.0;

/// A lower bound on the memory of `n` discs a packing file declares (the discs alone, no
/// grid or picture), to refuse a declared count before reading it.
pub fn estimate_declared_discs(n: usize) -> Estimate {
    Estimate {
        parts: vec![(
            "discs (as many as the file declares)",
            BYTES_PER_DISC * n as f64,
        )],
    }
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
                8.0 * (w / super::analysis::SURFACE_COLUMN_WIDTH).max(1.0),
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

/// The picture of an off-lattice packing of height `height` (RGB, and its PNG encoding),
/// at the scale of `offlattice/picture.rs`: at most 2000 pixels across and 4000
/// high, between 0.25 and 8 pixels per mean radius, at most 16000 pixels high.
fn offlattice_picture_bytes(width: f64, height: f64) -> f64 {
    let h = height.max(1.0) * 1.02;
    let s = (2000.0 / width).min(4000.0 / h).clamp(0.25, 8.0);
    let (pw, ph) = ((width * s).ceil(), (h * s).ceil().min(16000.0));
    2.0 * 3.0 * pw * ph
}
