//! The systematic spread of `crumble analyse` against synthetic data with a
//! known answer. A power law with a drifting local exponent, log y = ln c + a x + b x²
//! (x = ln l, meshes doubling), has a least-squares slope a + b (x_first + x_last) over
//! any run of equally spaced meshes (the design is symmetric about its mean, so
//! cov(x, x²) = 2 x̄ var x): dropping the smallest mesh moves it by +b ln 2, dropping the
//! largest by −b ln 2, so the fit-range half-range is b ln 2 exactly. Together with a
//! second source of known variants the total must be their quadrature sum.

use crumble::studies::reproduce::analyse::{systematic, SOURCES};
use crumble::studies::reproduce::fit;

#[test]
fn fit_range_spread_of_a_drifting_exponent_is_b_ln2_and_sources_add_in_quadrature() {
    let meshes = [5.0f64, 10.0, 20.0, 40.0, 80.0];
    let (c, a, b) = (0.7, 0.33, 0.02);
    let y: Vec<f64> = meshes
        .iter()
        .map(|l: &f64| c * (a * l.ln() + b * l.ln().powi(2)).exp())
        .collect();
    let slope = |m: &[f64], y: &[f64]| fit::power_law(m, y).unwrap().exponent;
    let nominal = slope(&meshes, &y);
    let (x1, x5) = (meshes[0].ln(), meshes[4].ln());
    assert!(
        (nominal - (a + b * (x1 + x5))).abs() < 1e-12,
        "closed form of the slope"
    );
    let small = slope(&meshes[1..], &y[1..]);
    let large = slope(&meshes[..4], &y[..4]);
    // A second source with a known spread: one variant 0.01 above the nominal, one 0.03
    // below; half-range 0.02.
    let s = systematic(
        nominal,
        &[
            ("fit range in l", small),
            ("fit range in l", large),
            ("other", nominal + 0.01),
            ("other", nominal - 0.03),
        ],
    );
    let want_range = b * 2f64.ln();
    assert_eq!(s.sources.len(), 2);
    let got = |name: &str| s.sources.iter().find(|x| x.0 == name).unwrap().1;
    assert!((got("fit range in l") - want_range).abs() < 1e-12, "{s:?}");
    assert!((got("other") - 0.02).abs() < 1e-12, "{s:?}");
    assert!((s.total - (want_range.powi(2) + 0.02f64.powi(2)).sqrt()).abs() < 1e-12);
    // Largest source first.
    assert_eq!(s.sources[0].0, "other");
}

#[test]
fn a_pure_power_law_has_no_fit_range_spread() {
    let meshes = [16.0f64, 32.0, 64.0, 128.0];
    let y: Vec<f64> = meshes.iter().map(|l| 3.0 * l.powf(-0.387)).collect();
    let e = |m: &[f64], y: &[f64]| fit::power_law(m, y).unwrap().exponent;
    let s = systematic(
        e(&meshes, &y),
        &[
            ("fit range in l", e(&meshes[1..], &y[1..])),
            ("fit range in l", e(&meshes[..3], &y[..3])),
        ],
    );
    assert!(s.total < 1e-12, "{s:?}");
}

#[test]
fn the_nominal_value_is_inside_every_sources_range_and_nan_variants_do_not_count() {
    // Both variants above the nominal: the range runs from the nominal to the highest.
    let s = systematic(1.0, &[("a", 1.2), ("a", 1.1), ("b", f64::NAN), ("b", 1.0)]);
    assert_eq!(s.sources.len(), 1);
    assert!(
        s.sources[0].0 == "a" && (s.sources[0].1 - 0.1).abs() < 1e-15,
        "{s:?}"
    );
    assert!((s.total - 0.1).abs() < 1e-15);
    // No finite nominal: no spread can be given.
    assert_eq!(systematic(f64::NAN, &[("a", 1.0)]).total, 0.0);
}

#[test]
fn every_source_varies_one_choice_and_names_distinct_variants() {
    // Consistency check of the table of variants (restates its rule): each variant differs
    // from the nominal in exactly one choice, or only in the meshes it keeps.
    use crumble::studies::reproduce::analyse::Choices;
    let n = Choices::NOMINAL;
    for v in SOURCES {
        let c = v.choices;
        let changed = [
            c.fit_start_shift != n.fit_start_shift,
            c.steady != n.steady,
            c.bins_per_octave != n.bins_per_octave,
            c.dust_lo != n.dust_lo,
            c.dust_hi_div != n.dust_hi_div,
            c.chunk != n.chunk,
            v.drop_mesh != 0,
        ]
        .iter()
        .filter(|x| **x)
        .count();
        assert_eq!(changed, 1, "{v:?}");
    }
}
