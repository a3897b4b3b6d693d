//! Coordination numbers: contacts per disc, a contact being a pair whose gap
//! |c_i − c_j| − r_i − r_j is below the contact tolerance (by default
//! [`CONTACT_TOL`](crate::core::tolerances::CONTACT_TOL), the bond gap of the cut; periodic in x).
//! Floor contacts are not counted (the bulk slab never reaches the floor). The
//! distribution is taken over the discs whose centres are in the bulk slab; their partners
//! may be anywhere.

use super::Snapshot;

#[derive(Clone, Debug, serde::Serialize)]
pub struct Coordination {
    pub discs: usize,
    /// `count[z]` = number of discs with z contacts.
    pub histogram: Vec<u64>,
    pub mean: f64,
}

/// Contacts of each disc of the slab [a, b] (pooled by adding histograms).
pub fn histogram(s: &Snapshot, slab: (f64, f64), tol: f64) -> Vec<u64> {
    let grid = s.grid();
    let rmax = grid.rmax();
    let mut hist = vec![0u64; 8];
    for (j, c) in s.discs.iter().enumerate() {
        if c.y < slab.0 || c.y > slab.1 {
            continue;
        }
        let mut z = 0usize;
        grid.for_each_near(c.x, c.y, c.r + rmax + tol, |k, xi, d| {
            if k as usize != j {
                let gap = ((xi - c.x).powi(2) + (d.y - c.y).powi(2)).sqrt() - c.r - d.r;
                if gap < tol {
                    z += 1;
                }
            }
        });
        if z >= hist.len() {
            hist.resize(z + 1, 0);
        }
        hist[z] += 1;
    }
    hist
}

pub fn finish(hist: Vec<u64>) -> Coordination {
    let n: u64 = hist.iter().sum();
    let s: u64 = hist.iter().enumerate().map(|(z, &c)| z as u64 * c).sum();
    Coordination {
        discs: n as usize,
        // No disc in the slab: a mean over nothing is NaN (null in JSON), never 0.
        mean: if n > 0 { s as f64 / n as f64 } else { f64::NAN },
        histogram: hist,
    }
}

/// Coordination of the discs of a snapshot's bulk slab.
pub fn of_snapshot(s: &Snapshot, tol: f64) -> Coordination {
    finish(histogram(s, s.bulk_slab(), tol))
}
