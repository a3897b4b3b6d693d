//! Mass against radius of gyration of the fragments of a snapshot.
//!
//! The discs with the same `fragment` index settled together as one rigid body (the
//! fragments of the cut that built the generation), so grouping a snapshot by that column
//! gives back the fragments. Mass m = number of discs; radius of gyration R_g from the
//! area-weighted second moment about the centre of mass, each disc's own moment included
//! (R_g² = Σ r_i² (|c_i − c|² + r_i² / 2) / Σ r_i²; a single disc has R_g = r / √2).
//! x is unwrapped across the periodic side against the fragment's first disc (a fragment
//! is smaller than a mesh cell, far below W / 2). For a fractal, m ∝ R_g^{d_f}: d_f is the
//! slope of ln m against ln R_g over the fragments of at least [`MIN_MASS`] discs (the
//! chunks; smaller ones are a handful of discs whose R_g is set by the disc size).

use super::{fit_line, wrap_dx, Fit, Snapshot};
use std::collections::BTreeMap;

/// Fragments of fewer discs are left out of the fit: a few discs are compact at the scale
/// of a disc (m ∝ R_g² for 1 … ~10 discs), not yet a fractal.
pub const MIN_MASS: usize = 10;

/// Mass and radius of gyration of one fragment.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct FragmentSize {
    pub fragment: i64,
    pub mass: usize,
    pub radius_of_gyration: f64,
}

/// The fragments of a snapshot (by `fragment` index; discs with index −1 left out), in
/// index order.
pub fn fragments(s: &Snapshot) -> Vec<FragmentSize> {
    let mut groups: BTreeMap<i64, Vec<usize>> = BTreeMap::new();
    for (j, &f) in s.fragment.iter().enumerate() {
        if f >= 0 {
            groups.entry(f).or_default().push(j);
        }
    }
    groups
        .into_iter()
        .map(|(f, idx)| {
            let x0 = s.discs[idx[0]].x;
            let pts: Vec<(f64, f64, f64)> = idx
                .iter()
                .map(|&j| {
                    let d = s.discs[j];
                    (x0 + wrap_dx(d.x - x0, s.width), d.y, d.r)
                })
                .collect();
            FragmentSize {
                fragment: f,
                mass: idx.len(),
                radius_of_gyration: radius_of_gyration(&pts),
            }
        })
        .collect()
}

/// Area-weighted radius of gyration of discs (x, y, r), each disc's own moment included.
pub fn radius_of_gyration(discs: &[(f64, f64, f64)]) -> f64 {
    let (cx, cy) = crate::offlattice::settle::centre_of_mass(discs);
    let (mut m, mut i) = (0.0, 0.0);
    for &(x, y, r) in discs {
        let w = r * r;
        m += w;
        i += w * ((x - cx).powi(2) + (y - cy).powi(2) + r * r / 2.0);
    }
    (i / m).sqrt()
}

/// Log-binned mass–radius relation and the fit of the chunks.
#[derive(Clone, Debug, serde::Serialize)]
pub struct MassRadius {
    pub fragments: usize,
    /// Fragments of at least [`MIN_MASS`] discs.
    pub chunks: usize,
    /// Bins of mass [2^k, 2^{k+1}): (lower mass, count, mean mass, geometric-mean R_g).
    pub bins: Vec<(usize, usize, f64, f64)>,
    /// Slope of ln m against ln R_g over the chunks (x range: their R_g).
    pub fit: Option<Fit>,
}

/// Mass–radius relation of fragments (pooled from any number of snapshots).
pub fn mass_radius(frags: &[FragmentSize]) -> MassRadius {
    let mut bins: BTreeMap<u32, (usize, f64, f64)> = BTreeMap::new();
    for f in frags {
        let k = usize::BITS - 1 - f.mass.max(1).leading_zeros();
        let b = bins.entry(k).or_insert((0, 0.0, 0.0));
        b.0 += 1;
        b.1 += f.mass as f64;
        b.2 += f.radius_of_gyration.ln();
    }
    let chunks: Vec<(f64, f64)> = frags
        .iter()
        .filter(|f| f.mass >= MIN_MASS)
        .map(|f| (f.radius_of_gyration.ln(), (f.mass as f64).ln()))
        .collect();
    let fit = fit_line(&chunks).map(|(slope, slope_se, intercept)| Fit {
        slope,
        slope_se,
        intercept,
        x_min: chunks
            .iter()
            .map(|p| p.0)
            .fold(f64::INFINITY, f64::min)
            .exp(),
        x_max: chunks
            .iter()
            .map(|p| p.0)
            .fold(f64::NEG_INFINITY, f64::max)
            .exp(),
        points: chunks.len(),
    });
    MassRadius {
        fragments: frags.len(),
        chunks: chunks.len(),
        bins: bins
            .into_iter()
            .map(|(k, (n, m, lr))| (1usize << k, n, m / n as f64, (lr / n as f64).exp()))
            .collect(),
        fit,
    }
}
