//! Pair correlation g(r) of the disc centres of the bulk slab, periodic in x, corrected for
//! the slab's edges.
//!
//! Both centres of a pair are in the slab [a, b]. For a reference centre at height y the
//! circle of radius r lies inside the slab over the fraction f(y, r) = (asin β − asin α) / π
//! of its circumference (α, β = (a − y) / r, (b − y) / r clamped to [−1, 1]), so the count
//! expected in the shell [r₁, r₂) of an ideal gas of the slab's density ρ is
//! ρ π (r₂² − r₁²) f(y, r_mid); g is the observed count over that, summed over the
//! references (at most [`MAX_REFERENCES`], evenly in disc order). g → 1 at large r for any
//! structure homogeneous beyond r; r ≤ W / 2 (one image per pair).

use super::Snapshot;

pub const MAX_REFERENCES: usize = 4000;
/// Shell width: a twentieth of a mean radius, to resolve the contact peak at 2.
pub const DR: f64 = 0.05;

#[derive(Clone, Debug, serde::Serialize)]
pub struct PairCorrelation {
    pub references: usize,
    pub density: f64,
    /// (r at the shell's middle, g(r)).
    pub g: Vec<(f64, f64)>,
}

/// Fraction of the circle of radius r about height y inside the slab [a, b].
pub fn inside_fraction(y: f64, r: f64, a: f64, b: f64) -> f64 {
    let lo = ((a - y) / r).clamp(-1.0, 1.0);
    let hi = ((b - y) / r).clamp(-1.0, 1.0);
    (hi.asin() - lo.asin()) / std::f64::consts::PI
}

/// Observed and expected pair counts per shell of [0, r_max) (for pooling snapshots).
pub fn counts(s: &Snapshot, slab: (f64, f64), r_max: f64) -> (Vec<f64>, Vec<f64>, usize, f64) {
    let (a, b) = slab;
    let nbins = (r_max / DR).floor() as usize;
    let inside: Vec<usize> = (0..s.discs.len())
        .filter(|&j| s.discs[j].y >= a && s.discs[j].y <= b)
        .collect();
    let rho = inside.len() as f64 / (s.width * (b - a));
    let step = inside.len().div_ceil(MAX_REFERENCES).max(1);
    let grid = s.grid();
    let mut obs = vec![0.0; nbins];
    let mut exp = vec![0.0; nbins];
    let mut n = 0;
    for &j in inside.iter().step_by(step) {
        n += 1;
        let c = s.discs[j];
        grid.for_each_near(c.x, c.y, r_max, |k, xi, d| {
            if k as usize == j || d.y < a || d.y > b {
                return;
            }
            let q = ((xi - c.x).powi(2) + (d.y - c.y).powi(2)).sqrt();
            let bin = (q / DR) as usize;
            if bin < nbins {
                obs[bin] += 1.0;
            }
        });
        for (bin, e) in exp.iter_mut().enumerate() {
            let (r1, r2) = (bin as f64 * DR, (bin + 1) as f64 * DR);
            let rm = 0.5 * (r1 + r2);
            *e += rho * std::f64::consts::PI * (r2 * r2 - r1 * r1) * inside_fraction(c.y, rm, a, b);
        }
    }
    (obs, exp, n, rho)
}

/// g(r) from pooled counts.
pub fn finish(obs: &[f64], exp: &[f64], references: usize, density: f64) -> PairCorrelation {
    PairCorrelation {
        references,
        density,
        g: obs
            .iter()
            .zip(exp)
            .enumerate()
            .map(|(k, (&o, &e))| ((k as f64 + 0.5) * DR, if e > 0.0 { o / e } else { 0.0 }))
            .collect(),
    }
}

/// g(r) of the bulk slab of a snapshot, up to `r_max` (capped at W / 2 and the slab height).
pub fn of_snapshot(s: &Snapshot, r_max: f64) -> PairCorrelation {
    let slab = s.bulk_slab();
    let r_max = r_max.min(s.width / 2.0).min(slab.1 - slab.0);
    let (o, e, n, rho) = counts(s, slab, r_max);
    finish(&o, &e, n, rho)
}
