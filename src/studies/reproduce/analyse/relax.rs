//! The relaxation fit of a run's time series and its steady-state window.

use super::runs::Run;
use super::systematics::{Choices, Steady};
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
    /// The steady-state mean, the asymptote of the model-free estimators below.
    pub x_steady: f64,
    /// Integrated relaxation time Σ (x_∞ − x_n)/(x_∞ − x_s) − ½ over n ≥ n_s, x_∞ the
    /// steady mean ([`fit::integrated_time`]); NaN where not resolved.
    pub n_int: f64,
    /// Generations after n_s to come within [`fit::RELAXED_FRACTION`] of x_∞, divided by
    /// ln(1/f) (n0 for one exponential: [`fit::time_to_fraction`]); NaN where not resolved.
    pub n_frac: f64,
    /// One exponential fitted from where half (`n_late50`) or three quarters (`n_late75`)
    /// of the distance from x_{n_s} to x_∞ is covered ([`fit::late_relaxation_time`]): the
    /// late approach, apart from the front; NaN where not resolved.
    pub n_late50: f64,
    pub n_late75: f64,
    /// Two-exponential fit from n_s ([`fit::two_exponentials`]).
    pub two: Option<fit::TwoExponentials>,
    /// Its slow time; NaN where not resolved (outside [N0_RESOLVED_MIN, G], an amplitude
    /// share below [`SLOW_SHARE_MIN`], or at the bound n_slow = 2 n_fast).
    pub n_slow: f64,
}

/// Smallest share |a_slow| / (|a_fast| + |a_slow|) of the amplitude for which the slow time
/// of a two-exponential fit counts as measured: below it the slow term is a correction
/// fitted to the noise of the steady state.
pub const SLOW_SHARE_MIN: f64 = 0.02;

/// A slow time within this factor of [`fit::TWO_EXP_MIN_RATIO`] times the fast one is at
/// the bound of the search (the golden section stops within 1e-6 of it; 1 % leaves room
/// for a bound reached from a coarser step): the data show one time, not two.
const SLOW_AT_BOUND: f64 = 1.01;

/// A relaxation time between [`N0_RESOLVED_MIN`] and the run's `g` generations, else NaN.
fn resolved(t: f64, g: usize) -> f64 {
    if t >= N0_RESOLVED_MIN && t <= g as f64 {
        t
    } else {
        f64::NAN
    }
}

/// Shortest relaxation time that a run sampled once per generation resolves: at
/// n0 = 0.5 the transient is still exp(−2) = 14 % of its amplitude at n = 1; a faster one
/// is over before the first sample and its fitted n0 is a bound, not a measurement.
pub const N0_RESOLVED_MIN: f64 = 0.5;

/// Fit `values[n]` for n ≥ 1 and choose the steady window (see the module documentation).
/// An n0 below [`N0_RESOLVED_MIN`] or above the run's length is reported as NaN (the
/// asymptote is kept).
pub fn relax(values: &[f64]) -> Relaxed {
    relax_with(values, &Choices::NOMINAL)
}

/// [`relax`] under the analysis choices `c` (start of the fit, start of the steady state).
pub fn relax_with(values: &[f64], c: &Choices) -> Relaxed {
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
    let fit_start = (fit_start + c.fit_start_shift).min(g.max(1));
    let n: Vec<f64> = (fit_start..=g).map(|k| (k - fit_start) as f64).collect();
    let fit = fit::relaxation(&n, &values[fit_start.min(values.len())..]).map(|mut f| {
        if !(f.n0 >= N0_RESOLVED_MIN && f.n0 <= g as f64) {
            f.n0 = f64::NAN;
        }
        f
    });
    // The later of fit start + 3 n0 and the run's midpoint: a single exponential can miss a
    // slow tail, which the second half leaves out.
    let floor = match c.steady {
        Steady::LastThird => 2 * g / 3 + 1,
        _ => half,
    };
    let start = match fit {
        Some(f) if f.n0.is_finite() && c.steady != Steady::SecondHalf => {
            (fit_start + (3.0 * f.n0).ceil() as usize).max(floor)
        }
        _ => floor,
    };
    let steady_start = start.min(g.max(1));
    let approach = &values[fit_start.min(values.len())..];
    let x_steady = steady_mean(values, steady_start);
    let two = fit::two_exponentials(&n, approach);
    let n_slow = two.map_or(f64::NAN, |t| {
        let share = t.a_slow.abs() / (t.a_fast.abs() + t.a_slow.abs());
        // At the bound n_slow = TWO_EXP_MIN_RATIO n_fast the fit found no second time.
        let pinned = t.n_slow <= SLOW_AT_BOUND * fit::TWO_EXP_MIN_RATIO * t.n_fast;
        if share >= SLOW_SHARE_MIN && !pinned {
            resolved(t.n_slow, g)
        } else {
            f64::NAN
        }
    });
    Relaxed {
        fit_start,
        steady_start,
        relaxation_times: fit.map_or(f64::NAN, |f| g as f64 / f.n0),
        fit,
        x_steady,
        n_int: resolved(fit::integrated_time(approach, x_steady), g),
        n_frac: resolved(
            fit::time_to_fraction(approach, x_steady, fit::RELAXED_FRACTION)
                / fit::relaxed_fraction_log(),
            g,
        ),
        n_late50: resolved(fit::late_relaxation_time(approach, x_steady, 0.5), g),
        n_late75: resolved(fit::late_relaxation_time(approach, x_steady, 0.75), g),
        two,
        n_slow,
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
