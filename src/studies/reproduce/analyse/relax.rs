//! The relaxation fit of a run's time series and its steady-state window.

use super::runs::Run;
use crate::studies::reproduce::fit;
use std::collections::BTreeMap;

/// The relaxation fit of one column of a run and its steady-state window.
#[derive(Clone, Debug)]
pub struct Relaxed {
    /// Fitted to generations n ≥ `fit_start` as a function of n − `fit_start`.
    pub fit: Option<fit::Relaxation>,
    pub fit_start: usize,
    /// First generation of the steady state.
    pub steady_start: usize,
    pub relaxation_times: f64,
}

/// Shortest relaxation time that a run sampled once per generation resolves: at
/// n0 = 0.5 the transient is still exp(−2) = 14 % of its amplitude at n = 1; a faster one
/// is over before the first sample and its fitted n0 is a bound, not a measurement.
pub const N0_RESOLVED_MIN: f64 = 0.5;

/// Fit `values[n]` for n ≥ 1 and choose the steady window (see the module documentation).
/// An n0 below [`N0_RESOLVED_MIN`] or above the run's length is reported as NaN (the
/// asymptote is kept).
pub fn relax(values: &[f64]) -> Relaxed {
    let g = values.len().saturating_sub(1);
    let half = g / 2 + 1;
    // Start of the fit: the generation of 1..=G/4 farthest from the second-half mean. For a
    // monotone approach (the off-lattice h_n) that is generation 1; where the first cut of
    // the dense initial state overshoots and comes back (the lattice's ν_n dips at n = 1,
    // rises, then decays slowly) it is the turning point, so that the exponential follows
    // the approach to the steady state rather than the first cut's jump.
    let late = steady_mean(values, half);
    let fit_start = (1..=(g / 4).max(1).min(g))
        .max_by(|&a, &b| {
            (values[a] - late)
                .abs()
                .total_cmp(&(values[b] - late).abs())
                .then(b.cmp(&a))
        })
        .unwrap_or(1);
    let n: Vec<f64> = (fit_start..=g).map(|k| (k - fit_start) as f64).collect();
    let fit = fit::relaxation(&n, &values[fit_start.min(values.len())..]).map(|mut f| {
        if !(f.n0 >= N0_RESOLVED_MIN && f.n0 <= g as f64) {
            f.n0 = f64::NAN;
        }
        f
    });
    // The later of fit start + 3 n0 and the run's midpoint: a single exponential can miss a
    // slow tail, which the second half leaves out.
    let start = match fit {
        Some(f) if f.n0.is_finite() => (fit_start + (3.0 * f.n0).ceil() as usize).max(half),
        _ => half,
    };
    Relaxed {
        fit_start,
        steady_start: start.min(g.max(1)),
        relaxation_times: fit.map_or(f64::NAN, |f| g as f64 / f.n0),
        fit,
    }
}

pub(super) fn steady_mean(v: &[f64], start: usize) -> f64 {
    let w: Vec<f64> = v[start.min(v.len())..]
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .collect();
    if w.is_empty() {
        f64::NAN
    } else {
        w.iter().sum::<f64>() / w.len() as f64
    }
}

/// Sum of `v[start..]`; NaN when that is empty (a column the run did not write).
pub(super) fn sum_from(v: &[f64], start: usize) -> f64 {
    let w = &v[start.min(v.len())..];
    if w.is_empty() {
        f64::NAN
    } else {
        w.iter().sum()
    }
}

/// Σ num / Σ den over generations ≥ `start` (a count as a share of the fragments).
pub(super) fn steady_share(num: &[f64], den: &[f64], start: usize) -> f64 {
    sum_from(num, start) / sum_from(den, start)
}

/// Steady-state mass histogram of a run: (mass, count) summed over generations ≥ start.
pub(super) fn steady_histogram(run: &Run, start: usize) -> Vec<(u64, u64)> {
    let mut h: BTreeMap<u64, u64> = BTreeMap::new();
    for &(g, m, c) in &run.masses {
        if g as usize >= start {
            *h.entry(m).or_default() += c;
        }
    }
    h.into_iter().collect()
}
