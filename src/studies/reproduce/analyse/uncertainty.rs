//! The systematic uncertainty of one quantity from its values under the analysis's
//! variants, and its combination with the statistical one: the arithmetic the tables and
//! the variants' runner ([`super::systematics`]) share, apart from both.

/// The systematic uncertainty of one quantity.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Systematic {
    /// √(Σ half-range²) over the sources.
    pub total: f64,
    /// (source, half-range), every source that moved the quantity, largest first.
    pub sources: Vec<(String, f64)>,
}

/// The systematic uncertainty of a quantity of nominal value `nominal` from its values
/// under the variants, `(source, value)`: per source the half-range of the nominal and that
/// source's finite values, the total their quadrature sum. A variant that gives no value
/// (NaN: e.g. too few meshes left) counts as not moving it.
pub fn systematic(nominal: f64, variants: &[(&str, f64)]) -> Systematic {
    let mut by: Vec<(String, f64, f64)> = Vec::new();
    for &(s, v) in variants {
        if !v.is_finite() || !nominal.is_finite() {
            continue;
        }
        match by.iter_mut().find(|b| b.0 == s) {
            Some(b) => {
                b.1 = b.1.min(v);
                b.2 = b.2.max(v);
            }
            None => by.push((s.to_string(), v.min(nominal), v.max(nominal))),
        }
    }
    let mut sources: Vec<(String, f64)> = by
        .into_iter()
        .map(|(s, lo, hi)| (s, 0.5 * (hi - lo)))
        .filter(|s| s.1 > 0.0)
        .collect();
    sources.sort_by(|a, b| b.1.total_cmp(&a.1));
    Systematic {
        total: sources.iter().map(|s| s.1 * s.1).sum::<f64>().sqrt(),
        sources,
    }
}

/// √(stat² + sys²); a NaN statistical error (one seed) stays NaN.
pub fn combined(stat: f64, sys: f64) -> f64 {
    (stat * stat + sys * sys).sqrt()
}
