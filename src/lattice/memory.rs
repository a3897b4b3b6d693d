//! The memory a lattice scene needs, estimated before anything is allocated (the parts
//! are listed in `core/memory.rs`), and the disk its run writes (`core/disk.rs`).

use crate::core::disk::{self, DiskEstimate, DiskPart};
use crate::core::memory::{common_parts, Estimate, MIN_SOLID_FRACTION};

/// Rows above any packing of the run: its particles spread over the width at
/// [`MIN_SOLID_FRACTION`] (never more than all stacked), plus two meshes.
fn rows_bound(s: &crate::scene::LatticeScene) -> f64 {
    let (w, n) = (s.width as f64, s.particles as f64);
    (n / (w * MIN_SOLID_FRACTION)).min(n) + 2.0 * s.mesh as f64
}

/// The largest picture of a packing at most `rows` high, in pixels (width, height): one
/// pixel per `s × s` sites with s = ⌈max(rows, W) / 4096⌉ ([`super::io::picture_scale`]).
/// Not the picture of `rows` itself: a shorter packing is drawn at a finer scale and can
/// have more pixels (W = 1024, 3,800 rows: 1024 × 3800 pixels at s = 1; 20,000 rows:
/// 205 × 4000 at s = 5), so the bound is that of s = 1 with each side capped at 4096.
fn picture_pixels_bound(w: f64, rows: f64) -> (f64, f64) {
    let side = super::io::MAX_PICTURE_SIDE as f64;
    (w.min(side).max(1.0), rows.min(side).max(1.0))
}

/// The disk a run of a lattice scene writes (an upper bound, `core/disk.rs`); `columns`:
/// the columns of its `generations.csv`, `scene_bytes`: its `scene.ron`.
pub fn disk_lattice(
    s: &crate::scene::LatticeScene,
    columns: usize,
    scene_bytes: f64,
) -> DiskEstimate {
    let (w, n) = (s.width as f64, s.particles as f64);
    let rows = rows_bound(s);
    let words = (w / 64.0).ceil();
    let o = &s.output;
    let snapshots = disk::snapshot_count(&o.snapshots, o.snapshot_every, s.generations);
    let lines = s.generations as f64 + 1.0;
    // lattice_NNNN.bin: the header and the rows of bits.
    let bin = 32.0 + 8.0 * words * rows;
    // One pixel per scale × scale sites, no side above 4096 (lattice::io).
    let (pw, ph) = picture_pixels_bound(w, rows);
    let png = disk::png_bytes(pw, ph);
    // boxcount_NNNN.csv: one line per power of 2 up to the larger side.
    let boxcount = 32.0 + (rows.max(w).log2().ceil() + 2.0) * 2.0 * disk::CELL_CHARS;
    let number = disk::num_chars(0.0, rows.max(n));
    let generations_csv = 1024.0 + lines * columns as f64 * disk::CELL_CHARS.max(number + 1.0);
    // A generation's masses: distinct masses m with Σ m ≤ n, at most √(2n) of them.
    let masses_csv = 64.0 + lines * (2.0 * n).sqrt().ceil().min(n).max(1.0) * 63.0;
    let checkpoint =
        4096.0 + scene_bytes + generations_csv + masses_csv + bin + 8.0 * w + 64.0 * lines;
    let snapshot_change =
        "output.snapshot_every or output.snapshots (fewer snapshots), or generations";
    DiskEstimate {
        snapshots,
        parts: vec![
            DiskPart {
                what: "lattice .bin and box-count snapshots",
                bytes: snapshots * (bin + boxcount),
                change: snapshot_change,
            },
            DiskPart {
                what: "PNG pictures of the snapshots",
                bytes: if o.pictures { snapshots * png } else { 0.0 },
                change: "output.pictures (false), or output.snapshot_every",
            },
        ]
        .into_iter()
        .chain(disk::common_parts(
            o.vtk,
            snapshots,
            n,
            generations_csv + masses_csv,
            scene_bytes,
            lines,
            checkpoint,
            "particles or generations",
        ))
        .collect(),
    }
}

/// Memory of a lattice scene.
pub fn estimate_lattice(s: &crate::scene::LatticeScene, threads: usize) -> Estimate {
    let w = s.width as f64;
    let n = s.particles as f64;
    let rows = rows_bound(s);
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
                    // One pixel per s x s sites, no side above 4096 (lattice::io): the
                    // colour sums of the coloured picture while it is painted (16 B per
                    // pixel), the picture and its PNG (3 B each).
                    // Where each fragment of a pictured generation went (8 B each, at
                    // most one fragment per particle, twice for the vector's growth).
                    let (pw, ph) = picture_pixels_bound(w, rows);
                    (16.0 + 2.0 * 3.0) * pw * ph + 2.0 * 8.0 * n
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
