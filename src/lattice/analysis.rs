//! Measurements of a lattice state: heights, bulk density, box counting.

use super::bits::{any_in, Lattice};

/// The figures of one state (see the module documentation for the definitions).
#[derive(Clone, Debug, PartialEq)]
pub struct StateStats {
    pub particles: u64,
    /// Mean over columns of the column height (top occupied row + 1).
    pub height_mean_surface: f64,
    /// Twice the mean of (row + 0.5) over the particles.
    pub height_2com: f64,
    /// Highest column height (= rows of the lattice).
    pub height_max: u32,
    /// The bulk slab, rows `[slab.0, slab.1)`.
    pub slab: (u32, u32),
    /// Occupied fraction of the sites of the bulk slab (NaN if the slab is empty).
    pub density_bulk: f64,
}

/// The bulk slab of a state whose mean surface height is `h`: rows
/// `[floor(h / 4), floor(3 h / 4))`.
pub fn bulk_slab(height_mean_surface: f64) -> (u32, u32) {
    (
        (0.25 * height_mean_surface).floor() as u32,
        (0.75 * height_mean_surface).floor() as u32,
    )
}

pub fn state_stats(lattice: &Lattice, heights: &[u32]) -> StateStats {
    let rc = lattice.row_counts();
    let particles: u64 = rc.iter().map(|&c| c as u64).sum();
    let w = lattice.width as f64;
    let height_mean_surface = heights.iter().map(|&h| h as f64).sum::<f64>() / w;
    let moment: f64 = rc
        .iter()
        .enumerate()
        .map(|(y, &c)| c as f64 * (y as f64 + 0.5))
        .sum();
    let height_2com = if particles > 0 {
        2.0 * moment / particles as f64
    } else {
        0.0
    };
    let slab = bulk_slab(height_mean_surface);
    let in_slab: u64 = rc
        .iter()
        .take(slab.1 as usize)
        .skip(slab.0 as usize)
        .map(|&c| c as u64)
        .sum();
    let sites = (slab.1 - slab.0) as f64 * w;
    StateStats {
        particles,
        height_mean_surface,
        height_2com,
        height_max: heights.iter().copied().max().unwrap_or(0),
        slab,
        density_bulk: if sites > 0.0 {
            in_slab as f64 / sites
        } else {
            f64::NAN
        },
    }
}

/// Number of `eps × eps` boxes holding at least one particle, over the rows `[y0, y1)`
/// and the full width. Boxes are aligned at (x = 0, y = y0); boxes cut by the top of the
/// slab or by the right side (when `eps` does not divide the width) count their part
/// inside.
pub fn box_count(lattice: &Lattice, y0: u32, y1: u32, eps: u32) -> u64 {
    assert!(eps > 0);
    let y1 = y1.min(lattice.rows);
    if y0 >= y1 {
        return 0;
    }
    if eps == 1 {
        return (y0..y1)
            .map(|y| {
                lattice
                    .row(y)
                    .iter()
                    .map(|w| w.count_ones() as u64)
                    .sum::<u64>()
            })
            .sum();
    }
    let width = lattice.width as usize;
    let mut band = vec![0u64; lattice.words_per_row];
    let mut boxes = 0;
    let mut yb = y0;
    while yb < y1 {
        band.fill(0);
        for y in yb..(yb + eps).min(y1) {
            for (b, &w) in band.iter_mut().zip(lattice.row(y)) {
                *b |= w;
            }
        }
        let e = eps as usize;
        let mut x = 0;
        while x < width {
            if any_in(&band, x, (x + e).min(width)) {
                boxes += 1;
            }
            x += e;
        }
        yb = yb.saturating_add(eps);
    }
    boxes
}

/// Box counts for eps = 1, 2, 4, … up to the width, over rows `[y0, y1)`.
pub fn box_counts_pow2(lattice: &Lattice, y0: u32, y1: u32) -> Vec<(u32, u64)> {
    let mut v = Vec::new();
    let mut eps = 1u32;
    while eps <= lattice.width {
        v.push((eps, box_count(lattice, y0, y1, eps)));
        match eps.checked_mul(2) {
            Some(e) => eps = e,
            None => break,
        }
    }
    v
}

/// Least-squares slope of log(boxes) against log(1/eps).
pub fn box_dimension(counts: &[(u32, u64)]) -> f64 {
    let pts: Vec<(f64, f64)> = counts
        .iter()
        .filter(|(_, n)| *n > 0)
        .map(|&(e, n)| (-(e as f64).ln(), (n as f64).ln()))
        .collect();
    let k = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / k, sy / k);
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (x, y) in &pts {
        sxy += (x - mx) * (y - my);
        sxx += (x - mx) * (x - mx);
    }
    sxy / sxx
}
