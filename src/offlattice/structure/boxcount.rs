//! Box counting of a horizontal slab of the packing.
//!
//! Boxes ε × ε tile the slab [y0, y1] × [0, W): columns anchored at x = 0 (ε is adjusted
//! to W / round(W / ε) so that the columns close up across the periodic side), rows
//! anchored at y0, the top row cut by y1 (it counts the part inside, as the lattice
//! model's box counting does). A box counts when **any disc intersects it** — exact
//! disc–square intersection: the disc's centre is closer than r to the box (its part
//! inside the slab). N(ε) against ε: slope −2 for a solid slab at every ε, −1 for a line of
//! discs at ε ≫ r (and 2 at ε ≪ r, where each disc is itself a solid), −d_f over the
//! range where the structure is fractal. The fit of the packing's dimension uses ε from a
//! disc diameter to the mesh size ([`fit_range`]).

use super::{fit_loglog, geometric, local_slopes, Fit, Snapshot};
use crate::offlattice::model::deposit::Disc;

/// Smallest box: an eighth of a mean diameter, finer than a disc.
pub const EPS_MIN: f64 = 0.25;
/// Ratio of successive box sizes.
pub const EPS_RATIO: f64 = std::f64::consts::SQRT_2;

/// Box counts N(ε) over a slab, with the local slopes and the fit.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BoxCount {
    pub slab: (f64, f64),
    /// (ε, N(ε)), ε ascending.
    pub counts: Vec<(f64, f64)>,
    /// (ε, −d ln N / d ln ε) between consecutive box sizes.
    pub local_slopes: Vec<(f64, f64)>,
    /// Dimension fitted over [`fit_range`] (slope of ln N against ln 1/ε).
    pub fit: Option<Fit>,
}

/// The ε range of the fitted dimension: from one mean diameter (2) to the mesh size l.
pub fn fit_range(mesh: f64) -> (f64, f64) {
    (2.0, mesh)
}

/// Number of ε × ε boxes of the slab [y0, y1] × [0, W) that some disc intersects.
pub fn box_count(discs: &[Disc], width: f64, y0: f64, y1: f64, eps: f64) -> u64 {
    let nx = ((width / eps).round() as usize).max(1);
    let ex = width / nx as f64;
    let ny = (((y1 - y0) / eps).ceil() as usize).max(1);
    let mut covered = vec![0u64; (nx * ny).div_ceil(64)];
    for d in discs {
        if d.y + d.r <= y0 || d.y - d.r >= y1 {
            continue;
        }
        let j0 = (((d.y - d.r - y0) / eps).floor().max(0.0)) as usize;
        let j1 = ((((d.y + d.r - y0) / eps).floor()) as usize).min(ny - 1);
        let i0 = ((d.x - d.r) / ex).floor() as i64;
        let i1 = ((d.x + d.r) / ex).floor() as i64;
        for j in j0..=j1 {
            let by0 = y0 + j as f64 * eps;
            let by1 = (by0 + eps).min(y1);
            let dy = (by0 - d.y).max(d.y - by1).max(0.0);
            for i in i0..=i1 {
                let bx0 = i as f64 * ex;
                let dx = (bx0 - d.x).max(d.x - (bx0 + ex)).max(0.0);
                if dx * dx + dy * dy < d.r * d.r {
                    let k = j * nx + i.rem_euclid(nx as i64) as usize;
                    covered[k / 64] |= 1 << (k % 64);
                }
            }
        }
    }
    covered.iter().map(|w| w.count_ones() as u64).sum()
}

/// The column width actually used for a nominal box size ε (W / round(W / ε)).
pub fn actual_eps(width: f64, eps: f64) -> f64 {
    width / ((width / eps).round().max(1.0))
}

/// Box counting of the slab [y0, y1] for ε = [`EPS_MIN`] · √2^k up to the smaller of the
/// slab height and W / 2, the dimension fitted over [lo, hi].
pub fn box_counting(discs: &[Disc], width: f64, slab: (f64, f64), lo: f64, hi: f64) -> BoxCount {
    let emax = (slab.1 - slab.0).min(width / 2.0);
    let counts: Vec<(f64, f64)> = geometric(EPS_MIN, emax, EPS_RATIO)
        .into_iter()
        .map(|e| {
            let e = actual_eps(width, e);
            (e, box_count(discs, width, slab.0, slab.1, e) as f64)
        })
        .collect();
    finish(slab, counts, lo, hi)
}

/// Local slopes and fit of given counts (e.g. averaged over snapshots).
pub fn finish(slab: (f64, f64), counts: Vec<(f64, f64)>, lo: f64, hi: f64) -> BoxCount {
    let local = local_slopes(&counts)
        .into_iter()
        .map(|(e, s)| (e, -s))
        .collect();
    let fit = fit_loglog(&counts, lo, hi).map(|f| Fit {
        slope: -f.slope,
        ..f
    });
    BoxCount {
        slab,
        counts,
        local_slopes: local,
        fit,
    }
}

/// Box counting of a snapshot's bulk slab, fitted from a diameter to the mesh.
pub fn of_snapshot(s: &Snapshot, mesh: f64) -> BoxCount {
    let (lo, hi) = fit_range(mesh);
    box_counting(&s.discs, s.width, s.bulk_slab(), lo, hi)
}
