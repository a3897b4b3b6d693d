//! The fits of `crumble analyse` against synthetic data with known parameters (drawn with
//! fixed seeds): an exponential relaxation with noise, power laws, a fragment mass
//! distribution m^−τ f̃(m/m_c), and box counts of fractals with a known dimension. The
//! ± of the analysis (standard error over seeds) must cover the truth at the rate of
//! Student's t with S − 1 degrees of freedom inside ±1: exactly 1/√3 for S = 3 seeds
//! (closed form of the t distribution with 2 degrees of freedom), 0.6368 for S = 6.

use crumble::core::rng::Rng;
use crumble::lattice::analysis::box_counts_pow2;
use crumble::lattice::bits::Lattice;
use crumble::studies::reproduce::fit;

/// Binomial tolerance: 4 standard deviations of a rate p measured from n trials.
fn rate_tol(p: f64, n: usize) -> f64 {
    4.0 * (p * (1.0 - p) / n as f64).sqrt()
}

fn covered(e: fit::Estimate, truth: f64) -> bool {
    (e.value - truth).abs() <= e.se
}

#[test]
fn relaxation_fit_recovers_h_inf_and_n0_and_its_errors_cover_at_the_stated_rate() {
    let (h_inf, a, n0, sigma) = (1000.0, 600.0, 7.0, 5.0);
    let mut rng = Rng::new(61, 0);
    let groups = 600;
    let (mut cov_h, mut cov_n0) = (0, 0);
    let mut worst: f64 = 0.0;
    for _ in 0..groups {
        let mut hs = Vec::new();
        let mut ns = Vec::new();
        for _ in 0..3 {
            let n: Vec<f64> = (1..=60).map(|k| k as f64).collect();
            let h: Vec<f64> = n
                .iter()
                .map(|&k| h_inf - a * (-k / n0).exp() + sigma * rng.normal())
                .collect();
            let f = fit::relaxation(&n, &h).expect("fit");
            worst = worst.max((f.n0 - n0).abs() / n0);
            hs.push(f.h_inf);
            ns.push(f.n0);
        }
        cov_h += covered(fit::mean_se(&hs), h_inf) as usize;
        cov_n0 += covered(fit::mean_se(&ns), n0) as usize;
    }
    // Each single fit is close (noise 5 on an amplitude of 600).
    assert!(worst < 0.1, "worst relative n0 error {worst}");
    let p = 1.0 / 3f64.sqrt();
    for (what, c) in [("h_inf", cov_h), ("n0", cov_n0)] {
        let r = c as f64 / groups as f64;
        assert!(
            (r - p).abs() < rate_tol(p, groups),
            "{what}: coverage {r} against {p}"
        );
    }
}

#[test]
fn relaxation_fit_is_exact_on_noise_free_data() {
    let n: Vec<f64> = (1..=40).map(|k| k as f64).collect();
    let h: Vec<f64> = n
        .iter()
        .map(|&k| 300.0 - 120.0 * (-k / 4.5).exp())
        .collect();
    let f = fit::relaxation(&n, &h).unwrap();
    assert!(
        (f.n0 - 4.5).abs() < 1e-6 && (f.h_inf - 300.0).abs() < 1e-6 && (f.a - 120.0).abs() < 1e-4
    );
}

#[test]
fn power_law_exponents_over_seeds_cover_the_truth_at_the_t_rate() {
    let meshes = [5.0, 10.0, 20.0, 40.0, 80.0];
    let (c, e, sigma) = (2.5, 0.327, 0.05);
    let mut rng = Rng::new(62, 0);
    for (seeds, p) in [(3usize, 1.0 / 3f64.sqrt()), (6, 0.63678)] {
        let groups = 2000;
        let mut cov = 0;
        let mut mean_err = 0.0;
        for _ in 0..groups {
            let y: Vec<Vec<f64>> = (0..seeds)
                .map(|_| {
                    meshes
                        .iter()
                        .map(|&l: &f64| c * l.powf(e) * (sigma * rng.normal()).exp())
                        .collect()
                })
                .collect();
            let (est, pref) = fit::power_law_over_seeds(&meshes, &y);
            cov += covered(est, e) as usize;
            mean_err += (est.value - e) / groups as f64;
            assert!((pref.value / c - 1.0).abs() < 0.3);
        }
        let r = cov as f64 / groups as f64;
        assert!(
            (r - p).abs() < rate_tol(p, groups),
            "{seeds} seeds: coverage {r} against {p}"
        );
        assert!(mean_err.abs() < 0.003, "bias {mean_err}");
    }
}

/// The scaling function of the test distribution: constant c0 + (bump) for x ≪ 1, the
/// maximum at x = 1, a Gaussian tail beyond.
fn f_tilde(x: f64) -> f64 {
    let (c0, w) = (1.0, 0.35);
    let g = (-(x - 1.0).powi(2) / (2.0 * w * w)).exp();
    if x <= 1.0 {
        c0 + 3.0 * g
    } else {
        (c0 + 3.0) * g
    }
}

#[test]
fn dust_exponent_and_chunk_mass_are_recovered_from_a_sampled_distribution() {
    let (tau, m_c) = (1.41, 2000.0);
    let m_max = (m_c * 3.0) as u64;
    let w: Vec<f64> = (1..=m_max)
        .map(|m| (m as f64).powf(-tau) * f_tilde(m as f64 / m_c))
        .collect();
    let total: f64 = w.iter().sum();
    let mut cdf = Vec::with_capacity(w.len());
    let mut acc = 0.0;
    for x in &w {
        acc += x / total;
        cdf.push(acc);
    }
    let mut rng = Rng::new(63, 0);
    let mut hist = std::collections::BTreeMap::<u64, u64>::new();
    for _ in 0..2_000_000 {
        let u = rng.uniform();
        let m = cdf.partition_point(|&c| c < u) as u64 + 1;
        *hist.entry(m.min(m_max)).or_default() += 1;
    }
    let d = fit::log_binned(&hist.into_iter().collect::<Vec<_>>());
    // The dust range well below m_c: f̃ ≈ c0 + a negligible bump there.
    let t = fit::dust_tau(&d, 1.0, m_c / 10.0);
    assert!((t - tau).abs() < 0.02, "tau {t}");
    let mc = fit::chunk_mass(&d, t, m_c / 10.0);
    assert!((mc / m_c - 1.0).abs() < 0.1, "m_c {mc}");
    // Normalisation: Σ f × integers per bin = 1.
    assert!(d.counts.iter().sum::<u64>() == 2_000_000);
}

#[test]
fn box_counting_gives_the_dimension_of_a_sierpinski_triangle() {
    // Site (x, y) of a 256 × 256 square occupied iff x & y == 0: Pascal's triangle mod 2,
    // N(2^k) = 3^(8 − k) boxes exactly, dimension log2 3.
    let sites: Vec<(u32, u32)> = (0..256u32)
        .flat_map(|y| (0..256u32).filter(move |x| x & y == 0).map(move |x| (x, y)))
        .collect();
    let lat = Lattice::from_sites(256, &sites);
    let counts: Vec<(f64, f64)> = box_counts_pow2(&lat, 0, 256)
        .into_iter()
        .map(|(e, n)| (e as f64, n as f64))
        .collect();
    for &(e, n) in &counts {
        assert_eq!(n, 3f64.powi(8 - (e.log2() as i32)));
    }
    let d = fit::box_dimension(&counts, 2.0, 64.0);
    assert!((d - 3f64.log2()).abs() < 1e-12, "{d}");
    for (_, s) in fit::local_slopes(&counts) {
        assert!((s - 3f64.log2()).abs() < 1e-12);
    }
}

#[test]
fn box_counting_of_random_cantor_dust_covers_its_dimension() {
    // Fractal percolation: each occupied 2^k box keeps each of its 4 sub-boxes with
    // probability p; E N(2^k) = (4p)^(K − k), dimension log2(4 p).
    let (levels, p) = (9u32, 0.8f64);
    let side = 1u32 << levels;
    let truth = (4.0 * p).log2();
    let mut rng = Rng::new(64, 0);
    let mut est = Vec::new();
    for _ in 0..6 {
        let mut boxes = vec![(0u32, 0u32)];
        for k in (0..levels).rev() {
            let s = 1u32 << k;
            let mut next = Vec::new();
            for &(x, y) in &boxes {
                for (dx, dy) in [(0, 0), (s, 0), (0, s), (s, s)] {
                    if rng.uniform() < p {
                        next.push((x + dx, y + dy));
                    }
                }
            }
            boxes = next;
        }
        let lat = Lattice::from_sites(side, &boxes);
        let counts: Vec<(f64, f64)> = box_counts_pow2(&lat, 0, side)
            .into_iter()
            .map(|(e, n)| (e as f64, n as f64))
            .collect();
        est.push(fit::box_dimension(&counts, 1.0, 64.0));
    }
    let e = fit::mean_se(&est);
    assert!(
        (e.value - truth).abs() < 4.0 * e.se.max(1e-3),
        "{e:?} against {truth}"
    );
}

// ---- Plots: power laws straight in log–log, ticks at round values ----------------------

use crumble::io::plot as plots;

#[test]
fn a_fitted_power_law_is_sampled_collinear_in_log_log_and_drawn_as_one_segment() {
    for (c, e, x0, x1) in [
        (0.304, 1.695, 5.0, 80.0),
        (3.1, -0.387, 16.0, 256.0),
        (1.0, 1.0, 0.01, 1e4),
    ] {
        let pts = plots::power_line(c, e, x0, x1);
        let (a, b) = (pts[0], pts[pts.len() - 1]);
        let slope = (b.1.ln() - a.1.ln()) / (b.0.ln() - a.0.ln());
        assert!((slope - e).abs() < 1e-12);
        for p in &pts {
            // Distance from the line through the ends, in log–log: the closed form c x^e.
            let off = (p.1.ln() - a.1.ln()) - e * (p.0.ln() - a.0.ln());
            assert!(off.abs() < 1e-9, "{p:?} off by {off}");
        }
        assert!(plots::collinear(&pts, true, true));
        assert_eq!(plots::drawn_points(&pts, true, true), vec![a, b]);
        // On linear axes the same points are a curve, drawn through every point.
        if e != 1.0 {
            assert_eq!(plots::drawn_points(&pts, false, false).len(), pts.len());
        }
    }
}

/// A tick value is round when it is m × 10^k with m an integer from 1 to 9.
fn round_value(v: f64) -> bool {
    let k = v.log10().floor();
    let m = v / 10f64.powf(k);
    (m - m.round()).abs() < 1e-9 && (1.0..=9.0).contains(&m.round())
}

#[test]
fn log_axis_ticks_are_round_and_labelled_as_such() {
    // Among them ranges of the paper profile's figures, whose ticks must not fall on 614.4
    // and 1228.8.
    for (lo, hi) in [
        (4.3, 93.0),
        (480.0, 1720.0),
        (0.45, 13.0),
        (3e-4, 0.4),
        (1.0, 1e6),
        (600.0, 1300.0),
        (0.092, 0.215),
    ] {
        let t = plots::log_ticks(lo, hi);
        assert!(t.len() >= 2, "{lo}..{hi}: {t:?}");
        for &v in &t {
            assert!(v >= lo && v <= hi && round_value(v), "{lo}..{hi}: {v}");
            let label = plots::tick(v);
            // The label reads back as the value, with at most one significant digit.
            assert_eq!(label.parse::<f64>().unwrap(), v, "{label}");
            let digits = label
                .chars()
                .filter(|c| c.is_ascii_digit() && *c != '0')
                .count();
            assert!(digits <= 2, "{label}"); // one digit, plus one in an exponent
        }
    }
}

#[test]
fn the_emitted_svg_labels_log_axes_with_round_values_only() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("p");
    let pts = vec![
        (5.0, 540.0),
        (10.0, 690.0),
        (20.0, 890.0),
        (40.0, 1130.0),
        (80.0, 1480.0),
    ];
    plots::figure(
        &stem,
        &[plots::Panel {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            log_x: true,
            log_y: true,
            series: vec![
                plots::Series::points("data", pts, vec![10.0; 5]),
                plots::Series::line("fit", plots::power_line(250.0, 0.363, 5.0, 80.0)),
            ],
        }],
    )
    .unwrap();
    let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
    // Every text element that is a number is a round value.
    let mut numbers = 0;
    for chunk in svg.split("<text").skip(1) {
        let body = chunk
            .split('>')
            .nth(1)
            .unwrap_or("")
            .split('<')
            .next()
            .unwrap_or("");
        if let Ok(v) = body.trim().parse::<f64>() {
            numbers += 1;
            assert!(round_value(v), "tick label {body}");
        }
    }
    assert!(numbers >= 4, "{numbers} numeric labels");
    // The fit is one segment: a polyline of two points.
    let polylines: Vec<&str> = svg.split("<polyline").skip(1).collect();
    assert!(
        polylines.iter().any(|p| {
            let pts = p
                .split("points=\"")
                .nth(1)
                .unwrap_or("")
                .split('"')
                .next()
                .unwrap_or("");
            pts.split_whitespace().count() == 2
        }),
        "no two-point polyline for the power law"
    );
}
