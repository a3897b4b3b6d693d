//! The relaxation-time estimators of `crumble analyse` that do not rest on one exponential
//! fitted from generation 1: the integrated relaxation time, the time to come
//! within `RELAXED_FRACTION` of the asymptote, and the two-exponential fit's slow time.
//! Each against synthetic series with known times: a single exponential (closed form
//! ½ coth(1/(2 n0)) for the integrated time, n0 ln(1/f) for the fraction time), two
//! exponentials (the amplitude-weighted mean of the closed forms; both times of the fit),
//! and the same with Gaussian noise from a seeded stream (the estimators' mean over many
//! series within its own standard error of the truth, or within a stated bias).

use crumble::core::rng::Rng;
use crumble::studies::reproduce::fit;

/// ½ coth(1/(2 n0)): Σ_{k≥0} exp(−k/n0) − ½ in closed form.
fn int_closed(n0: f64) -> f64 {
    0.5 / (0.5 / n0).tanh()
}

fn series(g: usize, x_inf: f64, parts: &[(f64, f64)]) -> Vec<f64> {
    (0..=g)
        .map(|k| {
            x_inf
                - parts
                    .iter()
                    .map(|(a, t)| a * (-(k as f64) / t).exp())
                    .sum::<f64>()
        })
        .collect()
}

#[test]
fn integrated_time_of_one_exponential_is_half_coth() {
    for n0 in [0.8f64, 3.0, 12.0, 40.0] {
        // Long enough that the truncated tail exp(−G/n0) is below 1e-12.
        let g = (30.0 * n0).ceil() as usize;
        let x = series(g, 5.0, &[(2.0, n0)]);
        let t = fit::integrated_time(&x, 5.0);
        assert!(
            (t - int_closed(n0)).abs() < 1e-9,
            "n0 {n0}: {t} against {}",
            int_closed(n0)
        );
        // And n0 itself to within 1/(12 n0) + O(n0^−3).
        assert!((t - n0).abs() < 1.0 / (12.0 * n0) + 0.01, "n0 {n0}: {t}");
        // An approach from above gives the same.
        let down = series(g, 5.0, &[(-2.0, n0)]);
        assert!((fit::integrated_time(&down, 5.0) - t).abs() < 1e-12);
    }
}

#[test]
fn integrated_time_of_two_exponentials_is_their_amplitude_weighted_mean() {
    let (a1, t1, a2, t2) = (0.8, 4.0, 0.2, 60.0);
    let x = series(3000, 1.0, &[(a1, t1), (a2, t2)]);
    let want = (a1 * int_closed(t1) + a2 * int_closed(t2)) / (a1 + a2);
    let t = fit::integrated_time(&x, 1.0);
    assert!((t - want).abs() < 1e-9, "{t} against {want}");
    // The slow tail of a fifth of the amplitude takes the estimate far above the fast time.
    assert!(t > 3.0 * t1);
}

#[test]
fn time_to_fraction_of_one_exponential_is_n0_ln_one_over_f() {
    for n0 in [0.7f64, 2.5, 9.0, 33.0] {
        let x = series((20.0 * n0).ceil() as usize, -3.0, &[(7.0, n0)]);
        let t = fit::time_to_fraction(&x, -3.0, fit::RELAXED_FRACTION);
        let want = n0 * fit::relaxed_fraction_log();
        // Log interpolation between generations is exact for an exponential.
        assert!((t - want).abs() < 1e-9, "n0 {n0}: {t} against {want}");
    }
    // Never within the fraction: NaN, not a number of generations.
    let x = series(10, 1.0, &[(1.0, 100.0)]);
    assert!(fit::time_to_fraction(&x, 1.0, fit::RELAXED_FRACTION).is_nan());
}

#[test]
fn time_to_fraction_of_two_exponentials_follows_the_slow_tail() {
    // Slow part 30 % of the amplitude: the 10 % crossing is on the slow exponential,
    // where 0.3 exp(−k/50) + 0.7 exp(−k/3) = 0.1, i.e. k ≈ 50 ln 3 (the fast part is
    // exp(−18) by then); solved here by bisection, independently of the estimator.
    let (a1, t1, a2, t2) = (0.7, 3.0, 0.3, 50.0);
    let x = series(1000, 0.0, &[(a1, t1), (a2, t2)]);
    let r = |k: f64| a1 * (-k / t1).exp() + a2 * (-k / t2).exp() - fit::RELAXED_FRACTION;
    let (mut lo, mut hi) = (0.0, 1000.0);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if r(m) > 0.0 {
            lo = m
        } else {
            hi = m
        }
    }
    let t = fit::time_to_fraction(&x, 0.0, fit::RELAXED_FRACTION);
    // Between generations the interpolation is in log r, exact only for one exponential:
    // within a hundredth of a generation here.
    assert!((t - lo).abs() < 0.01, "{t} against {lo}");
    assert!(t > 10.0 * t1);
}

#[test]
fn two_exponential_fit_recovers_both_times_of_noise_free_data() {
    let (x_inf, a1, t1, a2, t2) = (0.3, 0.05, 2.5, 0.02, 40.0);
    let x = series(200, x_inf, &[(a1, t1), (a2, t2)]);
    let n: Vec<f64> = (0..x.len()).map(|k| k as f64).collect();
    let f = fit::two_exponentials(&n, &x).expect("fit");
    assert!((f.n_fast - t1).abs() < 1e-3 * t1, "{f:?}");
    assert!((f.n_slow - t2).abs() < 1e-3 * t2, "{f:?}");
    assert!(
        (f.a_slow - a2).abs() < 1e-3 * a2 && (f.x_inf - x_inf).abs() < 1e-6,
        "{f:?}"
    );
}

#[test]
fn noisy_series_give_the_known_times_on_average() {
    // Two exponentials with noise of 1 % of the amplitude, 200 series from a seeded stream:
    // the two-exponential slow time and the integrated time (x_∞ from the second-half mean,
    // as the analysis takes it) must average to the truth within 4 standard errors of
    // their mean, plus a stated bias for the integrated time (the noise of x_0, the
    // normaliser, enters at second order: below 2 % here).
    let (x_inf, a1, t1, a2, t2, sigma) = (1.0, 0.6, 3.0, 0.4, 25.0, 0.01);
    let g = 250;
    let mut rng = Rng::new(1818, 0);
    let (mut slow, mut int, mut frac) = (vec![], vec![], vec![]);
    for _ in 0..200 {
        let x: Vec<f64> = series(g, x_inf, &[(a1, t1), (a2, t2)])
            .into_iter()
            .map(|v| v + sigma * rng.normal())
            .collect();
        let n: Vec<f64> = (0..x.len()).map(|k| k as f64).collect();
        let f = fit::two_exponentials(&n, &x).expect("fit");
        slow.push(f.n_slow);
        let late = x[g / 2 + 1..].iter().sum::<f64>() / (g - g / 2) as f64;
        int.push(fit::integrated_time(&x, late));
        frac.push(fit::time_to_fraction(&x, late, fit::RELAXED_FRACTION));
    }
    let check = |name: &str, v: &[f64], truth: f64, bias: f64| {
        let e = fit::mean_se(v);
        assert!(e.n == v.len(), "{name}: a NaN among the estimates");
        assert!(
            (e.value - truth).abs() <= 4.0 * e.se + bias * truth,
            "{name}: mean {} ± {} against {truth}",
            e.value,
            e.se
        );
    };
    check("slow time", &slow, t2, 0.0);
    let want_int = (a1 * int_closed(t1) + a2 * int_closed(t2)) / (a1 + a2);
    check("integrated time", &int, want_int, 0.02);
    // The fraction time: the crossing of 0.6 e^(−k/3) + 0.4 e^(−k/25) = 0.1, by bisection.
    let r = |k: f64| a1 * (-k / t1).exp() + a2 * (-k / t2).exp() - fit::RELAXED_FRACTION;
    let (mut lo, mut hi) = (0.0, g as f64);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if r(m) > 0.0 {
            lo = m
        } else {
            hi = m
        }
    }
    // Noise of 1 % against a threshold of 10 % crosses a little early on the slow tail,
    // whose slope there is 0.1/25 per generation: a bias of up to ~3 generations (7 %).
    check("fraction time", &frac, lo, 0.1);
}

/// The first k at which the series has covered `share` of its initial distance to x_∞,
/// by scanning the closed form of the parts (independent of the estimator's search).
fn crossing(parts: &[(f64, f64)], share: f64) -> usize {
    let total: f64 = parts.iter().map(|p| p.0).sum();
    (0..)
        .find(|&k| {
            parts
                .iter()
                .map(|(a, t)| a * (-(k as f64) / t).exp())
                .sum::<f64>()
                <= (1.0 - share) * total
        })
        .unwrap()
}

#[test]
fn late_exponential_of_one_exponential_is_n0_from_every_share() {
    for n0 in [1.5f64, 6.0, 25.0] {
        let g = (30.0 * n0).ceil() as usize;
        let x = series(g, 5.0, &[(2.0, n0)]);
        for share in fit::LATE_SHARES {
            let (r, ks) = fit::late_exponential(&x, 5.0, share).expect("fits");
            // Closed form of the crossing: the first k with exp(−k/n0) ≤ 1 − share.
            assert_eq!(ks, (n0 * (1.0 / (1.0 - share)).ln()).ceil() as usize);
            // The fit of an exact exponential is exact, up to the golden-section
            // tolerance in log n0 (1e-6 leaves room for it).
            assert!(
                (r.n0 / n0 - 1.0).abs() < 1e-6,
                "n0 {n0}, share {share}: {}",
                r.n0
            );
            assert!((r.h_inf - 5.0).abs() < 1e-6);
        }
    }
}

/// Two exponentials of equal amplitude, times 1 and 30: a fast front and a slow approach.
/// From three quarters covered the fast term has decayed to exp(−k_s (1 − 1/30)) of the
/// slow one (k_s ≈ 21: 1e-9), so the late fit is the slow time 30 in closed form; from
/// half covered (k_s = 3) the fast term is still 5 % of the slow one, a loose bound on the
/// relative bias of the fit; one exponential from generation 0 is not the slow time.
#[test]
fn late_exponential_of_two_exponentials_finds_the_slow_time() {
    let parts = [(1.0, 1.0), (1.0, 30.0)];
    let x = series(400, 5.0, &parts);
    let (late75, ks75) = fit::late_exponential(&x, 5.0, 0.75).unwrap();
    assert_eq!(ks75, crossing(&parts, 0.75));
    let eps75 = (-(ks75 as f64) * (1.0 - 1.0 / 30.0)).exp();
    assert!(eps75 < 1e-8, "fast share at k_s: {eps75}");
    assert!((late75.n0 / 30.0 - 1.0).abs() < 1e-6, "75 %: {}", late75.n0);
    let (late50, ks50) = fit::late_exponential(&x, 5.0, 0.5).unwrap();
    assert_eq!(ks50, crossing(&parts, 0.5));
    assert_eq!(ks50, 3);
    // Loose bound: the fast term's share of the distance left at k_s (it weighs only the
    // first few points of the tail, so its pull on n0 is far smaller).
    let eps50 = (-(ks50 as f64)).exp() / (-(ks50 as f64) / 30.0).exp();
    assert!(
        (late50.n0 / 30.0 - 1.0).abs() <= eps50,
        "50 %: {} (fast share {eps50})",
        late50.n0
    );
    let n: Vec<f64> = (0..x.len()).map(|k| k as f64).collect();
    let whole = fit::relaxation(&n, &x).unwrap();
    assert!(
        (whole.n0 / 30.0 - 1.0).abs() > 1e-3,
        "one exponential from 0: {}",
        whole.n0
    );
    // No crossing, no fit: a series that never covers the share.
    let flat = vec![1.0; 50];
    assert!(fit::late_exponential(&flat, 2.0, 0.5).is_none());
    assert!(fit::late_exponential(&x, 5.0, 1.0).is_none());
}

#[test]
fn the_late_approach_of_two_exponentials_is_the_slow_one() {
    // x_n = 10 − 6 e^(−n/2) − 4 e^(−n/30): the fast front covers 60 % of the way in a few
    // generations; past 75 % covered the fast term is below 1e-3 of the slow one after
    // about 20 more generations, so the fit sees the slow time, n0 = 30.
    let x: Vec<f64> = (0..400)
        .map(|n| {
            let n = n as f64;
            10.0 - 6.0 * (-n / 2.0).exp() - 4.0 * (-n / 30.0).exp()
        })
        .collect();
    let late = fit::late_relaxation_time(&x, 10.0, 0.75);
    assert!((late - 30.0).abs() < 0.5, "{late}");
    // A single exponential is its own late approach, from any share.
    let y: Vec<f64> = (0..200)
        .map(|n| 5.0 - 3.0 * (-(n as f64) / 12.0).exp())
        .collect();
    for c in [0.5, 0.75] {
        let t = fit::late_relaxation_time(&y, 5.0, c);
        assert!((t - 12.0).abs() < 1e-3, "{c}: {t}");
    }
    // Never 75 % of the way: not measured.
    assert!(fit::late_relaxation_time(&[1.0, 1.1, 1.2, 1.25], 2.0, 0.75).is_nan());
}
