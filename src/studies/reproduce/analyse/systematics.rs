//! The analysis choices and the systematic uncertainty they carry: the
//! analysis is run once with the nominal [`Choices`] and once per variant of each
//! [`SOURCES`] entry (one choice changed at a time); a quantity's systematic uncertainty
//! from one source is the half-range of its values over that source's variants and the
//! nominal, the sources are added in quadrature, and the σ that compares crumble with the
//! paper is √(stat² + sys²).

/// Where the steady state of a run starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Steady {
    /// max(n_s + 3 n0, G/2 + 1): three relaxation times, and the second half.
    Nominal,
    /// G/2 + 1, whatever the fit says.
    SecondHalf,
    /// max(n_s + 3 n0, 2G/3 + 1): the last third.
    LastThird,
}

pub use crate::studies::reproduce::fit::ChunkEstimator;

/// Every choice of the analysis that the paper leaves open.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Choices {
    /// Generations added to the start n_s of the relaxation fit (0: n_s itself).
    pub fit_start_shift: usize,
    pub steady: Steady,
    /// Bins per factor 2 of f(m).
    pub bins_per_octave: f64,
    /// Dust range of τ: m_lo ≤ m ≤ (M/N_p) / `dust_hi_div`; m_c is searched above
    /// (M/N_p) / `dust_hi_div` too.
    pub dust_lo: f64,
    pub dust_hi_div: f64,
    pub chunk: ChunkEstimator,
}

impl Choices {
    pub const NOMINAL: Choices = Choices {
        fit_start_shift: 0,
        steady: Steady::Nominal,
        bins_per_octave: 4.0,
        dust_lo: 1.0,
        dust_hi_div: 10.0,
        chunk: ChunkEstimator::Parabola3,
    };
}

/// A variant of the analysis: the nominal choices with one changed, or the nominal
/// choices on the runs of fewer meshes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variant {
    pub source: &'static str,
    pub label: &'static str,
    pub choices: Choices,
    /// Leave out the smallest (−1) or the largest (+1) mesh; 0: every mesh.
    pub drop_mesh: i8,
}

const N: Choices = Choices::NOMINAL;

/// The sources of systematic uncertainty and their variants (the nominal analysis is the
/// third member of every source).
pub const SOURCES: &[Variant] = &[
    Variant {
        source: "fit range in l",
        label: "without the smallest mesh",
        choices: N,
        drop_mesh: -1,
    },
    Variant {
        source: "fit range in l",
        label: "without the largest mesh",
        choices: N,
        drop_mesh: 1,
    },
    Variant {
        source: "steady-state start",
        label: "second half",
        choices: Choices {
            steady: Steady::SecondHalf,
            ..N
        },
        drop_mesh: 0,
    },
    Variant {
        source: "steady-state start",
        label: "last third",
        choices: Choices {
            steady: Steady::LastThird,
            ..N
        },
        drop_mesh: 0,
    },
    Variant {
        source: "relaxation-fit start",
        label: "n_s + 1",
        choices: Choices {
            fit_start_shift: 1,
            ..N
        },
        drop_mesh: 0,
    },
    Variant {
        source: "relaxation-fit start",
        label: "n_s + 2",
        choices: Choices {
            fit_start_shift: 2,
            ..N
        },
        drop_mesh: 0,
    },
    Variant {
        source: "binning of f(m)",
        label: "2 bins per factor 2",
        choices: Choices {
            bins_per_octave: 2.0,
            ..N
        },
        drop_mesh: 0,
    },
    Variant {
        source: "binning of f(m)",
        label: "8 bins per factor 2",
        choices: Choices {
            bins_per_octave: 8.0,
            ..N
        },
        drop_mesh: 0,
    },
    Variant {
        source: "dust range of τ",
        label: "m ≤ (M/N_p)/5",
        choices: Choices {
            dust_hi_div: 5.0,
            ..N
        },
        drop_mesh: 0,
    },
    Variant {
        source: "dust range of τ",
        label: "m ≤ (M/N_p)/20",
        choices: Choices {
            dust_hi_div: 20.0,
            ..N
        },
        drop_mesh: 0,
    },
    Variant {
        source: "dust range of τ",
        label: "m ≥ 2",
        choices: Choices { dust_lo: 2.0, ..N },
        drop_mesh: 0,
    },
    Variant {
        source: "m_c estimator",
        label: "highest bin",
        choices: Choices {
            chunk: ChunkEstimator::HighestBin,
            ..N
        },
        drop_mesh: 0,
    },
    Variant {
        source: "m_c estimator",
        label: "5-point parabola",
        choices: Choices {
            chunk: ChunkEstimator::Parabola5,
            ..N
        },
        drop_mesh: 0,
    },
];

pub use super::uncertainty::{systematic, Systematic};

/// Run `analyse` (one model's analysis under given choices, writing nothing) for every
/// variant of [`SOURCES`] and set the systematic uncertainty of each quantity of
/// `nominal`; the z quantities get the "z estimator" source too (the spread of the first
/// [`Z_ESTIMATOR_SPREAD`](super::table::Z_ESTIMATOR_SPREAD) estimators' nominal values).
/// The model's JSON is rewritten with them.
pub(super) fn apply(
    nominal: &mut super::table::ModelAnalysis,
    runs: &[super::runs::Run],
    analyse: impl Fn(&[super::runs::Run], &Choices) -> Result<super::table::ModelAnalysis, String>,
) -> Result<(), String> {
    use super::table::{Z_ESTIMATORS, Z_ESTIMATOR_SPREAD};
    let meshes = &nominal.meshes;
    let mut values: Vec<(&'static str, std::collections::BTreeMap<&'static str, f64>)> = vec![];
    for v in SOURCES {
        let kept: Vec<super::runs::Run> = runs
            .iter()
            .filter(|r| match v.drop_mesh {
                -1 => r.mesh != meshes[0],
                1 => r.mesh != *meshes.last().unwrap(),
                _ => true,
            })
            .cloned()
            .collect();
        // Fewer than three meshes left: an exponent over them is not a check of the range.
        if v.drop_mesh != 0 && meshes.len() < 4 {
            continue;
        }
        let a = analyse(&kept, &v.choices)?;
        values.push((
            v.source,
            a.quantities
                .iter()
                .map(|q| (q.key, q.value.value))
                .collect(),
        ));
    }
    let z_values: Vec<f64> = Z_ESTIMATORS[..Z_ESTIMATOR_SPREAD]
        .iter()
        .filter_map(|(_, k, _)| nominal.quantities.iter().find(|q| q.key == *k))
        .map(|q| q.value.value)
        .collect();
    for q in &mut nominal.quantities {
        let mut vs: Vec<(&str, f64)> = values
            .iter()
            .map(|(s, m)| (*s, m.get(q.key).copied().unwrap_or(f64::NAN)))
            .collect();
        if Z_ESTIMATORS[..Z_ESTIMATOR_SPREAD]
            .iter()
            .any(|z| z.1 == q.key)
        {
            vs.extend(z_values.iter().map(|&z| ("z estimator", z)));
        }
        q.sys = systematic(q.value.value, &vs);
        nominal.json["quantities"][q.key] = q.json();
    }
    Ok(())
}
