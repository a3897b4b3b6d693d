//! The sandbox method: the mean number of disc centres M(R) within distance R of a disc
//! centre of the bulk (the centre disc included), M ∝ R^{d_f} over the fractal range.
//! Centres are those of the bulk slab at least R_max from both of its edges, so that every
//! circle stays inside the bulk (periodic in x: no side edge); at most [`MAX_CENTRES`]
//! of them, taken evenly in the snapshot's order. d_f is fitted over R from a diameter
//! to the mesh size.

use super::{fit_loglog, geometric, Fit, Snapshot};

/// Centres used at most (evenly spaced in disc order): enough for a smooth M(R).
pub const MAX_CENTRES: usize = 4000;
/// Smallest and ratio of the radii R.
pub const R_MIN: f64 = 1.0;
pub const R_RATIO: f64 = std::f64::consts::SQRT_2;

#[derive(Clone, Debug, serde::Serialize)]
pub struct Sandbox {
    pub centres: usize,
    /// (R, mean M(R)).
    pub mass: Vec<(f64, f64)>,
    pub fit: Option<Fit>,
}

/// Largest R: twice the mesh, within a quarter of the bulk slab's height and W / 2.
pub fn r_max(s: &Snapshot, mesh: f64) -> f64 {
    let (a, b) = s.bulk_slab();
    (2.0 * mesh).min((b - a) / 4.0).min(s.width / 2.0)
}

/// Sum over the centres of M(R) for each R of `radii`, and the number of centres.
pub fn sums(s: &Snapshot, radii: &[f64]) -> (Vec<f64>, usize) {
    let (a, b) = s.bulk_slab();
    let rmax = radii.last().copied().unwrap_or(0.0);
    let inner: Vec<usize> = (0..s.discs.len())
        .filter(|&j| s.discs[j].y >= a + rmax && s.discs[j].y <= b - rmax)
        .collect();
    let step = inner.len().div_ceil(MAX_CENTRES).max(1);
    let grid = s.grid();
    let r2: Vec<f64> = radii.iter().map(|r| r * r).collect();
    let mut hist = vec![0u64; radii.len()];
    let mut n = 0;
    for &j in inner.iter().step_by(step) {
        n += 1;
        let c = s.discs[j];
        grid.for_each_near(c.x, c.y, rmax, |_, xi, d| {
            let q = (xi - c.x).powi(2) + (d.y - c.y).powi(2);
            let k = r2.partition_point(|&e| e < q);
            if k < hist.len() {
                hist[k] += 1;
            }
        });
    }
    let mut acc = 0u64;
    let out = hist
        .iter()
        .map(|&h| {
            acc += h;
            acc as f64
        })
        .collect();
    (out, n)
}

pub fn radii(rmax: f64) -> Vec<f64> {
    geometric(R_MIN, rmax, R_RATIO)
}

/// The sandbox of one snapshot: R from [`R_MIN`] to [`r_max`], fitted over [2, l].
pub fn of_snapshot(s: &Snapshot, mesh: f64) -> Sandbox {
    let rs = radii(r_max(s, mesh));
    let (m, n) = sums(s, &rs);
    finish(&rs, &m, n, mesh)
}

/// From summed M(R) over `n` centres.
pub fn finish(radii: &[f64], sums: &[f64], n: usize, mesh: f64) -> Sandbox {
    let mass: Vec<(f64, f64)> = radii
        .iter()
        .zip(sums)
        .map(|(&r, &m)| (r, if n > 0 { m / n as f64 } else { 0.0 }))
        .collect();
    let fit = fit_loglog(&mass, 2.0, mesh);
    Sandbox {
        centres: n,
        mass,
        fit,
    }
}
