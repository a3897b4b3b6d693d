//! The load report of an imported packing: what was read and applied, its size and
//! density, its contacts (coordination number, largest overlaps) and a histogram of the
//! gaps near contact, so that a user can see where to put `bond_gap`. `crumble check`
//! prints it; a run's `summary.json` holds it (`load_report`).

use super::analysis;
use super::deposit::Disc;
use super::import_frame::Loaded;
use super::overlaps::for_each_near_pair;
use serde::Serialize;
use std::fmt;

/// Pairs with a gap below this (mean radii) are "near contact" in the histogram.
pub const NEAR_CONTACT: f64 = 0.1;

/// How many of the largest overlaps the report lists.
pub const LARGEST_OVERLAPS: usize = 5;

/// One bin of the gap histogram: pairs with a gap in [lo, hi) (mean radii; negative: an
/// overlap).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct GapBin {
    pub lo: f64,
    pub hi: f64,
    pub pairs: u64,
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Overlap {
    pub disc: String,
    pub with: String,
    pub overlap: f64,
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct LoadReport {
    pub source: String,
    pub discs: usize,
    /// Radii after the frame (mean radii).
    pub radius_mean: f64,
    pub radius_relative_sd: f64,
    pub radius_min: f64,
    pub radius_max: f64,
    pub width: f64,
    /// Highest point of any disc.
    pub height_max: f64,
    pub height_mean_surface: f64,
    pub solid_fraction_bulk: f64,
    pub overlap_tolerance: f64,
    pub bond_gap: f64,
    /// Rounding of a gap computed from the printed numbers (estimate, mean radii).
    pub rounding: f64,
    /// Disc–disc contacts: pairs with a gap below `bond_gap` (overlaps included).
    pub contacts: u64,
    /// Discs touching the floor (lowest point below `bond_gap`).
    pub floor_contacts: u64,
    /// 2 · contacts / discs (floor contacts not counted).
    pub coordination_number: f64,
    /// Discs with no contact at all (floor included).
    pub discs_without_contact: u64,
    /// Pairs overlapping by more than the contact tolerance (inherited overlaps).
    pub overlapping_pairs: usize,
    pub largest_overlaps: Vec<Overlap>,
    /// Discs below the floor by more than the contact tolerance, accepted as touching it.
    pub below_floor: usize,
    pub deepest_below_floor: f64,
    pub wrapped: usize,
    /// Pairs with a gap below [`NEAR_CONTACT`], by decade of |gap|.
    pub gap_histogram: Vec<GapBin>,
    /// What was read and applied, one line each.
    pub applied: Vec<String>,
}

impl LoadReport {
    pub fn of(l: &Loaded) -> LoadReport {
        let n = l.discs.len();
        let discs: Vec<Disc> = l.discs.iter().map(|&(x, y, r)| Disc { x, y, r }).collect();
        let mean = discs.iter().map(|d| d.r).sum::<f64>() / n as f64;
        let var = discs.iter().map(|d| (d.r - mean).powi(2)).sum::<f64>() / n as f64;
        let rmax = discs.iter().map(|d| d.r).fold(0.0, f64::max);
        let rmin = discs.iter().map(|d| d.r).fold(f64::INFINITY, f64::min);
        let h = analysis::height_mean_surface(&discs, l.width);
        // Decades of |gap| from 1e-12 to NEAR_CONTACT, both signs, and |gap| < 1e-12.
        let edges: Vec<f64> = (-12..=-1).map(|e| 10f64.powi(e)).collect();
        let mut over = vec![0u64; edges.len()]; // over[k]: overlap in [edges[k], edges[k+1]) (last: >= 0.1)
        let mut under = vec![0u64; edges.len()]; // under[k]: gap in [edges[k], edges[k+1])
        let mut tiny = 0u64;
        let mut contacts = 0u64;
        let mut touched = vec![false; n];
        let mut largest: Vec<(f64, usize, usize)> = Vec::new();
        for_each_near_pair(&l.discs, l.width, rmax, NEAR_CONTACT, |i, j, gap| {
            if gap < l.bond_gap {
                contacts += 1;
                touched[i] = true;
                touched[j] = true;
            }
            let a = gap.abs();
            if a < edges[0] {
                tiny += 1;
            } else {
                let k = edges.iter().rposition(|&e| a >= e).unwrap();
                if gap < 0.0 {
                    over[k] += 1;
                } else {
                    under[k] += 1;
                }
            }
            if gap < 0.0 {
                largest.push((-gap, i, j));
                if largest.len() > 4 * LARGEST_OVERLAPS {
                    largest.sort_by(|a, b| b.0.total_cmp(&a.0));
                    largest.truncate(LARGEST_OVERLAPS);
                }
            }
        });
        largest.sort_by(|a, b| b.0.total_cmp(&a.0));
        largest.truncate(LARGEST_OVERLAPS);
        let mut floor_contacts = 0;
        for (i, d) in discs.iter().enumerate() {
            if d.y - d.r < l.bond_gap {
                floor_contacts += 1;
                touched[i] = true;
            }
        }
        let mut gap_histogram = Vec::new();
        for k in (0..edges.len()).rev() {
            let lo = if k + 1 < edges.len() {
                -edges[k + 1]
            } else {
                f64::NEG_INFINITY
            };
            gap_histogram.push(GapBin {
                lo,
                hi: -edges[k],
                pairs: over[k],
            });
        }
        gap_histogram.push(GapBin {
            lo: -edges[0],
            hi: edges[0],
            pairs: tiny,
        });
        for k in 0..edges.len() {
            let hi = if k + 1 < edges.len() {
                edges[k + 1]
            } else {
                NEAR_CONTACT
            };
            if edges[k] < NEAR_CONTACT {
                gap_histogram.push(GapBin {
                    lo: edges[k],
                    hi,
                    pairs: under[k],
                });
            }
        }
        LoadReport {
            source: l.source.clone(),
            discs: n,
            radius_mean: mean,
            radius_relative_sd: var.sqrt() / mean,
            radius_min: rmin,
            radius_max: rmax,
            width: l.width,
            height_max: discs.iter().map(|d| d.y + d.r).fold(0.0, f64::max),
            height_mean_surface: h,
            solid_fraction_bulk: analysis::solid_fraction_bulk(&discs, l.width, h),
            overlap_tolerance: l.overlap_tolerance,
            bond_gap: l.bond_gap,
            rounding: l.rounding,
            contacts,
            floor_contacts,
            coordination_number: 2.0 * contacts as f64 / n as f64,
            discs_without_contact: touched.iter().filter(|&&t| !t).count() as u64,
            overlapping_pairs: l.inherited.len(),
            largest_overlaps: largest
                .iter()
                .map(|&(ov, i, j)| Overlap {
                    disc: l.name(i),
                    with: l.name(j),
                    overlap: ov,
                })
                .collect(),
            below_floor: l.below_floor.len(),
            deepest_below_floor: l.below_floor.iter().map(|b| b.1).fold(0.0, f64::max),
            wrapped: l.wrapped,
            gap_histogram,
            applied: l.notes.clone(),
        }
    }
}

impl fmt::Display for LoadReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "Load report (lengths in mean radii)")?;
        for a in &self.applied {
            writeln!(f, "  {a}")?;
        }
        writeln!(f, "  discs                 {}", self.discs)?;
        writeln!(
            f,
            "  radius                mean {:.6}, relative sd {:.4}, min {:.4}, max {:.4}",
            self.radius_mean, self.radius_relative_sd, self.radius_min, self.radius_max
        )?;
        writeln!(f, "  width                 {}", self.width)?;
        writeln!(
            f,
            "  height                max {:.3}, mean surface {:.3}",
            self.height_max, self.height_mean_surface
        )?;
        writeln!(f, "  solid fraction (bulk) {:.4}", self.solid_fraction_bulk)?;
        writeln!(
            f,
            "  contacts (gap < bond_gap {:e}): {} disc-disc, {} floor; coordination number {:.3}; {} discs without contact",
            self.bond_gap, self.contacts, self.floor_contacts, self.coordination_number, self.discs_without_contact
        )?;
        writeln!(
            f,
            "  overlaps              {} pairs beyond the contact tolerance (overlap_tolerance {}); {} discs below the floor (deepest {:.4})",
            self.overlapping_pairs, self.overlap_tolerance, self.below_floor, self.deepest_below_floor
        )?;
        for o in &self.largest_overlaps {
            writeln!(f, "    {:.6e}  {} with {}", o.overlap, o.disc, o.with)?;
        }
        writeln!(
            f,
            "  gaps near contact (pairs by gap, mean radii; negative: overlap):"
        )?;
        let first = self.gap_histogram.iter().position(|b| b.pairs > 0);
        let last = self.gap_histogram.iter().rposition(|b| b.pairs > 0);
        if let (Some(a), Some(b)) = (first, last) {
            let bins = &self.gap_histogram[a..=b];
            let mut k = 0;
            while k < bins.len() {
                // A run of three or more empty bins is one line.
                let run = bins[k..].iter().take_while(|b| b.pairs == 0).count();
                if run >= 3 {
                    let (lo, hi) = (bins[k].lo, bins[k + run - 1].hi);
                    writeln!(f, "    [{lo:>9.0e}, {hi:>9.0e})  {:>8}", 0)?;
                    k += run;
                    continue;
                }
                let bin = &bins[k];
                // Bar: 1 + log2 of the count, so that counts from 1 to 10^5 all show.
                let bar = if bin.pairs > 0 {
                    "#".repeat(1 + (bin.pairs as f64).log2() as usize)
                } else {
                    String::new()
                };
                let (lo, hi, n) = (bin.lo, bin.hi, bin.pairs);
                writeln!(f, "    [{lo:>9.0e}, {hi:>9.0e})  {n:>8}  {bar}")?;
                k += 1;
            }
        } else {
            writeln!(f, "    (no pair within {NEAR_CONTACT})")?;
        }
        Ok(())
    }
}
