//! The sandbox method: the mean mass M(R) within distance R of a disc centre of the bulk,
//! M ∝ R^{d_f} over the fractal range. The mass is the disc area inside the circle of
//! radius R (exact circle–disc intersection, the centre disc included), in units of π (a
//! disc of radius 1 weighs 1): counting whole discs by their centres instead makes M(R)
//! jump at the contact distance and the shells of neighbours, which biases the slope over
//! the few diameters the packing's fractal range spans (on a Sierpinski carpet of discs
//! it reads 1.79 for 1.89 over R = 2 … 45).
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
    /// (R, mean M(R)), M in disc areas of radius 1 (area / π).
    pub mass: Vec<(f64, f64)>,
    pub fit: Option<Fit>,
}

/// Largest R: twice the mesh, within a quarter of the bulk slab's height and W / 2.
pub fn r_max(s: &Snapshot, mesh: f64) -> f64 {
    let (a, b) = s.bulk_slab();
    (2.0 * mesh).min((b - a) / 4.0).min(s.width / 2.0)
}

/// Sum over the centres of M(R) for each R of `radii` (ascending), and the number of centres.
pub fn sums(s: &Snapshot, radii: &[f64]) -> (Vec<f64>, usize) {
    let (a, b) = s.bulk_slab();
    let rmax = radii.last().copied().unwrap_or(0.0);
    let inner: Vec<usize> = (0..s.discs.len())
        .filter(|&j| s.discs[j].y >= a + rmax && s.discs[j].y <= b - rmax)
        .collect();
    let step = inner.len().div_ceil(MAX_CENTRES).max(1);
    let grid = s.grid();
    let mut out = vec![0.0; radii.len()];
    let mut n = 0;
    let reach = rmax + grid.rmax();
    for &j in inner.iter().step_by(step) {
        n += 1;
        let c = s.discs[j];
        grid.for_each_near(c.x, c.y, reach, |_, xi, d| {
            let q = ((xi - c.x).powi(2) + (d.y - c.y).powi(2)).sqrt();
            // Radii beyond q + r hold the whole disc; below q − r none of it.
            let k0 = radii.partition_point(|&rr| rr <= q - d.r);
            for (k, &rr) in radii.iter().enumerate().skip(k0) {
                out[k] += if rr >= q + d.r {
                    d.r * d.r
                } else {
                    lens_area(rr, d.r, q) / std::f64::consts::PI
                };
            }
        });
    }
    (out, n)
}

/// Area of the intersection of circles of radii `a` and `b` whose centres are `d` apart.
pub fn lens_area(a: f64, b: f64, d: f64) -> f64 {
    use std::f64::consts::PI;
    if d >= a + b {
        return 0.0;
    }
    if d <= (a - b).abs() {
        return PI * a.min(b).powi(2);
    }
    let ca = ((d * d + a * a - b * b) / (2.0 * d * a)).clamp(-1.0, 1.0);
    let cb = ((d * d + b * b - a * a) / (2.0 * d * b)).clamp(-1.0, 1.0);
    let k = ((-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b)).max(0.0);
    a * a * ca.acos() + b * b * cb.acos() - 0.5 * k.sqrt()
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
        // No centre: a mean over nothing is NaN (the fit leaves it out), never 0.
        .map(|(&r, &m)| (r, if n > 0 { m / n as f64 } else { f64::NAN }))
        .collect();
    let fit = fit_loglog(&mass, 2.0, mesh);
    Sandbox {
        centres: n,
        mass,
        fit,
    }
}
