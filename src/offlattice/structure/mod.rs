//! The structure of an off-lattice packing measured directly on the discs of a snapshot:
//! the paper infers the fractal dimension d_f only from h_∞ ∝ l^α and from the
//! chunk mass m_c ∝ l^{d_f}; these estimators measure it on the packing itself.
//!
//! - [`boxcount`]: box counting of the bulk slab, exact disc–square intersection;
//! - [`mass_radius`]: mass against radius of gyration of the fragments (grouped by the
//!   snapshot's `fragment` column);
//! - [`sandbox`]: cumulative mass within R of disc centres of the bulk;
//! - [`pair_correlation`]: g(r) of the disc centres of the bulk, slab-edge corrected;
//! - [`coordination`]: contacts per disc (gap below the contact tolerance);
//! - [`porosity`]: solid fraction in thin slabs against height.
//!
//! Every estimator takes a [`Snapshot`] (or its discs); [`report`] runs them all on a run
//! directory (`crumble structure`), [`table`] sets several run directories side by side.
//! Lengths are in mean radii, masses in discs. The **bulk slab** is the one of
//! [`analysis::BULK_SLAB`]: heights 0.25 h … 0.75 h, h the mean surface height.

pub mod boxcount;
pub mod coordination;
pub mod mass_radius;
pub mod pair_correlation;
pub mod porosity;
pub mod report;
pub mod sandbox;
pub mod table;

use crate::offlattice::cycles::packing::RestKind;
use crate::offlattice::model::analysis;
use crate::offlattice::model::deposit::{Deposit, Disc};
use std::path::Path;

/// The discs of one snapshot (`packing_NNNN.csv`) and what the run directory says about it.
#[derive(Clone, Debug)]
pub struct Snapshot {
    pub generation: u32,
    /// Container width W (periodic in x).
    pub width: f64,
    pub discs: Vec<Disc>,
    /// Fragment index of each disc (-1: none, e.g. a given packing); empty when the file
    /// has no `fragment` column (a file of an older crumble, or not written by crumble).
    pub fragment: Vec<i64>,
    /// Rest kind of each disc; empty when the file has no `rest` column.
    pub rest: Vec<RestKind>,
}

impl Snapshot {
    /// A snapshot of discs without fragment or rest columns.
    pub fn from_discs(width: f64, discs: Vec<Disc>) -> Snapshot {
        Snapshot {
            generation: 0,
            width,
            discs,
            fragment: Vec::new(),
            rest: Vec::new(),
        }
    }

    /// Read `packing_NNNN.csv` (columns found by header name: `x,y,r` and, if present,
    /// `fragment`, `rest`).
    pub fn read(path: &Path, generation: u32, width: f64) -> Result<Snapshot, String> {
        let text = crate::io::input::read_text(path, "snapshot")?;
        let mut lines = text.lines();
        let header: Vec<&str> = lines
            .next()
            .ok_or_else(|| format!("{}: empty file", path.display()))?
            .split(',')
            .map(str::trim)
            .collect();
        let col = |n: &str| header.iter().position(|&h| h == n);
        let (Some(cx), Some(cy), Some(cr)) = (col("x"), col("y"), col("r")) else {
            return Err(format!(
                "{}: header must name columns x, y, r",
                path.display()
            ));
        };
        let (cf, cs) = (col("fragment"), col("rest"));
        let mut s = Snapshot::from_discs(width, Vec::new());
        s.generation = generation;
        for (n, line) in lines.enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let f: Vec<&str> = line.split(',').map(str::trim).collect();
            let bad = || format!("{}:{}: cannot read `{line}`", path.display(), n + 2);
            let get = |c: usize| f.get(c).and_then(|v| v.parse::<f64>().ok()).ok_or_else(bad);
            s.discs.push(Disc {
                x: get(cx)?,
                y: get(cy)?,
                r: get(cr)?,
            });
            if let Some(c) = cf {
                s.fragment.push(
                    f.get(c)
                        .and_then(|v| v.parse::<i64>().ok())
                        .ok_or_else(bad)?,
                );
            }
            if let Some(c) = cs {
                s.rest.push(
                    f.get(c)
                        .and_then(|v| RestKind::from_word(v))
                        .ok_or_else(bad)?,
                );
            }
        }
        Ok(s)
    }

    /// Mean surface height h ([`analysis::height_mean_surface`]).
    pub fn height(&self) -> f64 {
        analysis::height_mean_surface(&self.discs, self.width)
    }

    /// The bulk slab [0.25 h, 0.75 h].
    pub fn bulk_slab(&self) -> (f64, f64) {
        let h = self.height();
        (analysis::BULK_SLAB.0 * h, analysis::BULK_SLAB.1 * h)
    }

    /// The discs in a neighbour grid (periodic in x), indices as in `discs`.
    pub fn grid(&self) -> Deposit {
        let rmax = self.discs.iter().map(|d| d.r).fold(1e-6, f64::max);
        let mut dep = Deposit::with_capacity(self.width, rmax, self.discs.len());
        for d in &self.discs {
            dep.insert(d.x.rem_euclid(self.width), d.y, d.r);
        }
        dep
    }
}

/// A straight-line fit of ln y against ln x: the exponent (slope) with its standard error.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Fit {
    pub slope: f64,
    /// Standard error of the slope from the residuals (NaN with fewer than 3 points).
    pub slope_se: f64,
    pub intercept: f64,
    /// Range of x the fit used (inclusive).
    pub x_min: f64,
    pub x_max: f64,
    pub points: usize,
}

/// Least-squares fit of ln y on ln x over the points with x in [lo, hi] and x, y > 0;
/// None with fewer than 2 such points.
pub fn fit_loglog(points: &[(f64, f64)], lo: f64, hi: f64) -> Option<Fit> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|&&(x, y)| x >= lo * (1.0 - 1e-9) && x <= hi * (1.0 + 1e-9) && x > 0.0 && y > 0.0)
        .map(|&(x, y)| (x.ln(), y.ln()))
        .collect();
    fit_line(&pts).map(|(slope, slope_se, intercept)| Fit {
        slope,
        slope_se,
        intercept,
        x_min: pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min).exp(),
        x_max: pts
            .iter()
            .map(|p| p.0)
            .fold(f64::NEG_INFINITY, f64::max)
            .exp(),
        points: pts.len(),
    })
}

/// Least-squares line y = a + b x: (b, standard error of b, a).
pub fn fit_line(pts: &[(f64, f64)]) -> Option<(f64, f64, f64)> {
    let n = pts.len();
    if n < 2 {
        return None;
    }
    let k = n as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / k;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / k;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let b = sxy / sxx;
    let a = my - b * mx;
    let se = if n > 2 {
        let ss: f64 = pts.iter().map(|p| (p.1 - a - b * p.0).powi(2)).sum();
        (ss / (k - 2.0) / sxx).sqrt()
    } else {
        f64::NAN
    };
    Some((b, se, a))
}

/// Local slopes d ln y / d ln x between consecutive points (at their geometric mean x).
pub fn local_slopes(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    points
        .windows(2)
        .filter(|w| w[0].1 > 0.0 && w[1].1 > 0.0 && w[0].0 > 0.0 && w[1].0 != w[0].0)
        .map(|w| {
            (
                (w[0].0 * w[1].0).sqrt(),
                (w[1].1 / w[0].1).ln() / (w[1].0 / w[0].0).ln(),
            )
        })
        .collect()
}

/// Geometric sequence lo, lo·q, lo·q², … ≤ hi.
pub fn geometric(lo: f64, hi: f64, q: f64) -> Vec<f64> {
    let mut v = Vec::new();
    let mut x = lo;
    while x <= hi * (1.0 + 1e-12) {
        v.push(x);
        x *= q;
    }
    v
}

/// Minimal periodic image of a horizontal separation.
#[inline]
pub fn wrap_dx(dx: f64, width: f64) -> f64 {
    dx - width * (dx / width).round()
}
