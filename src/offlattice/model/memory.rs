//! The memory an off-lattice scene needs, estimated before anything is allocated
//! (the parts are listed in `core/memory.rs`), and the disk its run writes
//! (`core/disk.rs`).

use crate::core::disk::{self, DiskEstimate, DiskPart};
use crate::core::memory::{common_parts, Estimate, MIN_SOLID_FRACTION};
use crate::scene::OffLatticeScene;

/// Bytes per disc: two containers (the disc, 24 B, and its grid entry, 32 B, each), the
/// fragment id (4 B), the cut's fragment lists (24 B + list headers), its fragment of each
/// disc (4 B) and its sort keys and order (8 B), the vectors' growth (up to twice their
/// length). Measured: 138 B per disc at l = 20 and 228 at l = 160 (peak RSS of 10^6 discs
/// on one thread, `results/parallel_scaling.md`); more than twice that here, for the
/// methods and imports that bench does not run.
const BYTES_PER_DISC: f64 = 512.0;

/// Bytes per disc of each speculative lane past the first (`crumble run`, unless `--no-lanes`): its
/// replica of the deposit (the disc and its column entry, with the columns' growth), the
/// committed fragments it has yet to replay, the results waiting for their turn. Measured:
/// about 110 B per disc per extra lane (peak RSS of 10^6 discs, l = 20, 2 lanes against
/// one thread, `results/parallel_scaling.md`); about twice that here, as for
/// [`BYTES_PER_DISC`].
const LANE_BYTES_PER_DISC: f64 = 256.0;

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

/// Memory of an off-lattice scene; `given`: its discs (packing file or list), if any;
/// `lane_replicas`: the deposit replicas of the speculative lanes (threads past the first
/// when the run settles in lanes, else 0).
pub fn estimate_offlattice(
    s: &OffLatticeScene,
    given: Option<&[(f64, f64, f64)]>,
    threads: usize,
    lane_replicas: usize,
) -> Estimate {
    let Bounds {
        n, rmax, height, ..
    } = bounds(s, given);
    let w = s.width;
    let grid_columns = (w / (2.0 * rmax)).floor().max(1.0);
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
                "replicas of the deposit for the speculative lanes (one per thread past the first; --no-lanes: none)",
                LANE_BYTES_PER_DISC * n * lane_replicas as f64,
            ),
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

/// What bounds a scene's packing: its discs, their radii, the height it can reach.
struct Bounds {
    n: f64,
    rmin: f64,
    rmax: f64,
    /// Above the top of any packing of the run (the given discs' top, or its discs spread
    /// over the width at [`MIN_SOLID_FRACTION`], never more than all stacked), plus two
    /// meshes.
    height: f64,
}

fn bounds(s: &OffLatticeScene, given: Option<&[(f64, f64, f64)]>) -> Bounds {
    let discs = given.unwrap_or(&[]);
    let n = match given {
        Some(d) => d.len() as f64,
        None => s.discs.unwrap_or(0) as f64,
    };
    let (rmin, rmax) = s.radius_range(discs);
    let rmean = if discs.is_empty() {
        s.radius.mean()
    } else {
        discs.iter().map(|d| d.2).sum::<f64>() / n
    };
    let w = s.width;
    let given_top = discs.iter().map(|d| d.1 + d.2).fold(0.0f64, f64::max);
    let spread = n * std::f64::consts::PI * rmean * rmean / (w * MIN_SOLID_FRACTION);
    let stacked = n * 2.0 * rmax;
    let height = given_top.max(spread.min(stacked)) + 2.0 * s.mesh;
    Bounds {
        n,
        rmin,
        rmax,
        height,
    }
}

/// The picture of an off-lattice packing of height `height` (RGB, and its PNG encoding),
/// at the scale of `offlattice/picture.rs`: at most 2000 pixels across and 4000
/// high, between 0.25 and 8 pixels per mean radius, at most 16000 pixels high.
fn offlattice_picture_bytes(width: f64, height: f64) -> f64 {
    let (pw, ph) = picture_pixels(width, height);
    2.0 * 3.0 * pw * ph
}

/// Pixels across and high of the picture of a packing of height `height`.
fn picture_pixels(width: f64, height: f64) -> (f64, f64) {
    let h = height.max(1.0) * 1.02;
    let s = (2000.0 / width).min(4000.0 / h).clamp(0.25, 8.0);
    ((width * s).ceil(), (h * s).ceil().min(16000.0))
}

/// The disk a run of an off-lattice scene writes (an upper bound, `core/disk.rs`);
/// `columns`: the columns of its `generations.csv`, `scene_bytes`: its `scene.ron`.
pub fn disk_offlattice(
    s: &OffLatticeScene,
    given: Option<&[(f64, f64, f64)]>,
    columns: usize,
    scene_bytes: f64,
) -> DiskEstimate {
    let Bounds {
        n, rmin, height, ..
    } = bounds(s, given);
    let w = s.width;
    let o = &s.output;
    let snapshots = disk::snapshot_count(&o.snapshots, o.snapshot_every, s.generations);
    let rows = s.generations as f64 + 1.0;
    let number = disk::num_chars(rmin, w.max(height));
    // x, y, r, the fragment (u32, or -1), the rest's word (8 at most), 5 separators.
    let packing = 64.0 + n * (3.0 * number + 10.0 + 8.0 + 5.0);
    let (pw, ph) = picture_pixels(w, height);
    let generations_csv = 1024.0 + rows * columns as f64 * disk::CELL_CHARS.max(number + 1.0);
    // A generation's masses: distinct masses m with Σ m ≤ n, at most √(2n) of them.
    let masses_csv = 64.0 + rows * (2.0 * n).sqrt().ceil().min(n).max(1.0) * 63.0;
    let checkpoint = 4096.0 + scene_bytes + generations_csv + masses_csv + 40.0 * n + 512.0 * rows;
    let snapshot_change =
        "output.snapshot_every or output.snapshots (fewer snapshots), or generations";
    DiskEstimate {
        snapshots,
        parts: vec![
            DiskPart {
                what: "packing CSV snapshots",
                bytes: snapshots * packing,
                change: snapshot_change,
            },
            DiskPart {
                what: "PNG pictures of the snapshots",
                bytes: if o.pictures {
                    snapshots * disk::png_bytes(pw, ph)
                } else {
                    0.0
                },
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
            rows,
            checkpoint,
            "discs or generations",
        ))
        .collect(),
    }
}
