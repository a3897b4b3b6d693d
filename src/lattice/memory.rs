//! The memory a lattice scene needs, estimated before anything is allocated (the parts
//! are listed in `core/memory.rs`).

use crate::core::memory::{common_parts, Estimate, MIN_SOLID_FRACTION};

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
