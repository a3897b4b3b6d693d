//! Observables of an off-lattice packing (lengths in mean radii).
//!
//! - `height_mean_surface`: the surface height h(x) is the highest point of any disc above
//!   x (0 where no disc covers x), sampled at the centres of columns of width
//!   [`SURFACE_COLUMN_WIDTH`]; its mean over the columns.
//! - `height_2com`: twice the mean height of the disc centres (for a uniform slab of
//!   height h it is h).
//! - `solid_fraction_bulk`: the area fraction covered by discs in the horizontal slab
//!   [`BULK_SLAB`]·h (h = `height_mean_surface`), away from the floor and the rough surface;
//!   disc areas are cut exactly at the slab's edges.

use crate::offlattice::model::deposit::Disc;
use std::collections::BTreeMap;

/// Width of the columns over which the surface height is sampled: half a mean diameter,
/// narrow enough to see the gaps between surface discs.
pub const SURFACE_COLUMN_WIDTH: f64 = 1.0;

/// The bulk slab, as fractions of the mean surface height.
pub const BULK_SLAB: (f64, f64) = (0.25, 0.75);

/// Mean surface height over columns of width [`SURFACE_COLUMN_WIDTH`] (periodic in x).
pub fn height_mean_surface(discs: &[Disc], width: f64) -> f64 {
    let ncol = (width / SURFACE_COLUMN_WIDTH).round().max(1.0) as usize;
    let w = width / ncol as f64;
    let mut top = vec![0.0f64; ncol];
    for d in discs {
        // Column centres x_k = (k + 1/2) w within r of the disc centre (and their images).
        let k0 = ((d.x - d.r) / w - 0.5).ceil() as i64;
        let k1 = ((d.x + d.r) / w - 0.5).floor() as i64;
        for k in k0..=k1 {
            let xk = (k as f64 + 0.5) * w;
            let dx = xk - d.x;
            let h2 = d.r * d.r - dx * dx;
            if h2 >= 0.0 {
                let c = k.rem_euclid(ncol as i64) as usize;
                top[c] = top[c].max(d.y + h2.sqrt());
            }
        }
    }
    top.iter().sum::<f64>() / ncol as f64
}

/// Twice the mean centre height.
pub fn height_2com(discs: &[Disc]) -> f64 {
    if discs.is_empty() {
        return 0.0;
    }
    2.0 * discs.iter().map(|d| d.y).sum::<f64>() / discs.len() as f64
}

/// Area of the part of a disc of radius r centred at height 0 that lies below height y.
fn disc_area_below(y: f64, r: f64) -> f64 {
    if y <= -r {
        return 0.0;
    }
    if y >= r {
        return std::f64::consts::PI * r * r;
    }
    // ∫_{-r}^{y} 2 sqrt(r² - t²) dt
    let t = y / r;
    r * r * (t * (1.0 - t * t).sqrt() + t.asin() + std::f64::consts::FRAC_PI_2)
}

/// Area fraction of discs in the slab a <= y <= b of a container of width `width`.
pub fn solid_fraction_in_slab(discs: &[Disc], width: f64, a: f64, b: f64) -> f64 {
    if b <= a {
        return 0.0;
    }
    let area: f64 = discs
        .iter()
        .filter(|d| d.y + d.r > a && d.y - d.r < b)
        .map(|d| disc_area_below(b - d.y, d.r) - disc_area_below(a - d.y, d.r))
        .sum();
    area / (width * (b - a))
}

/// Solid fraction in the bulk slab [`BULK_SLAB`] of the mean surface height `h`.
pub fn solid_fraction_bulk(discs: &[Disc], width: f64, h: f64) -> f64 {
    solid_fraction_in_slab(discs, width, BULK_SLAB.0 * h, BULK_SLAB.1 * h)
}

/// Histogram mass → count of fragment masses (mass = number of discs).
pub fn mass_histogram(masses: impl IntoIterator<Item = u64>) -> BTreeMap<u64, u64> {
    let mut h = BTreeMap::new();
    for m in masses {
        *h.entry(m).or_insert(0) += 1;
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disc_area_below_is_exact() {
        let r = 1.3;
        assert!((disc_area_below(0.0, r) - std::f64::consts::PI * r * r / 2.0).abs() < 1e-12);
        assert_eq!(disc_area_below(-2.0, r), 0.0);
    }

    #[test]
    fn square_lattice_of_discs_has_packing_fraction_pi_over_4() {
        // Discs of radius 1 on a square lattice of spacing 2: solid fraction π/4 in any
        // slab made of whole rows, and surface height = number of rows × 2.
        let mut discs = Vec::new();
        for i in 0..10 {
            for k in 0..20 {
                discs.push(Disc {
                    x: 1.0 + 2.0 * i as f64,
                    y: 1.0 + 2.0 * k as f64,
                    r: 1.0,
                });
            }
        }
        let phi = solid_fraction_in_slab(&discs, 20.0, 4.0, 30.0);
        assert!((phi - std::f64::consts::FRAC_PI_4).abs() < 1e-12, "{phi}");
        let h = height_mean_surface(&discs, 20.0);
        // Column centres at 0.5, 1.5: tops 39 + sqrt(1 - 0.25) over every column.
        assert!((h - (39.0 + 0.75f64.sqrt())).abs() < 1e-12, "{h}");
        assert!((height_2com(&discs) - 40.0).abs() < 1e-12);
    }
}
