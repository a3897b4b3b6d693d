//! Porosity profile: the solid fraction in horizontal slabs of thickness [`DZ`] from the
//! floor to the top of the packing ([`analysis::solid_fraction_in_slab`], disc areas cut
//! exactly at the slab edges), beside the mean surface height and the bulk slab; the
//! porosity is one minus it.

use super::Snapshot;
use crate::offlattice::model::analysis;

/// Slab thickness: one mean diameter.
pub const DZ: f64 = 2.0;

#[derive(Clone, Debug, serde::Serialize)]
pub struct Profile {
    pub height_mean_surface: f64,
    pub bulk_slab: (f64, f64),
    /// (lower edge z, solid fraction in [z, z + DZ)).
    pub solid_fraction: Vec<(f64, f64)>,
}

/// Solid fraction in the slabs [k DZ, (k+1) DZ) for k = 0 .. up to the highest point.
pub fn profile(s: &Snapshot) -> Profile {
    let top = s.discs.iter().map(|d| d.y + d.r).fold(0.0, f64::max);
    let n = (top / DZ).ceil() as usize;
    // Discs sorted by the bottom of their span so that each slab scans only its own.
    let mut order: Vec<_> = s.discs.clone();
    order.sort_by(|a, b| (a.y - a.r).total_cmp(&(b.y - b.r)));
    let rmax = s.discs.iter().map(|d| d.r).fold(0.0, f64::max);
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let (z0, z1) = (k as f64 * DZ, (k + 1) as f64 * DZ);
        let from = order.partition_point(|d| d.y - d.r < z0 - 2.0 * rmax);
        let to = order.partition_point(|d| d.y - d.r < z1);
        out.push((
            z0,
            analysis::solid_fraction_in_slab(&order[from..to], s.width, z0, z1),
        ));
    }
    Profile {
        height_mean_surface: s.height(),
        bulk_slab: s.bulk_slab(),
        solid_fraction: out,
    }
}
