//! The two kinds of declaration a model's analysis is made of, and how each is evaluated:
//! a per-run column (its key in `tables/<model>_runs.csv`, `_per_mesh.csv` and
//! analysis.json, and how it is extracted from one run) and a fitted quantity (its key,
//! what it is, which fit over the runs' table, the paper's value, the figure it is drawn
//! in). Each model lists its own in [`super::offlattice`] and [`super::lattice`]; a new
//! column or quantity is one entry there, and the tables, the JSON, REPORT.md and the
//! systematic spread take it from the list.
//!
//! Fitting is apart from plotting: [`fit_all`] turns the declarations into [`Fitted`]
//! values, which the figures then look up by key.

use super::relax::Relaxed;
use super::runs::Run;
use super::table::{mesh_range, upper, Quantity, Table, Z_ESTIMATORS};
use crate::core::paper::{self, PaperValue};
use crate::studies::reproduce::fit::{self, Estimate};
use std::collections::BTreeMap;

/// One column of a model's per-run table. `D` is what the model derives once per run
/// (its relaxation fits, ratios, mass distribution) for the columns to read.
pub(super) struct RunColumn<D> {
    pub key: &'static str,
    pub value: Extract<D>,
}

/// How a per-run column is extracted.
pub(super) enum Extract<D> {
    /// From the run alone (and what the model derived of it).
    Run(fn(&Run, &D) -> f64),
    /// Set by the model once every run is in the table, because it needs other runs (the
    /// chunk mass m_c needs the τ of its seed at the largest mesh).
    AcrossRuns,
}

/// The columns both models start their per-run table with: the run's length and the
/// relaxation fit of the column the model relaxes (off-lattice h_n, lattice ν_n).
pub(super) const RELAXATION_COLUMNS: &[RunColumn<Relaxed>] = &[
    RunColumn {
        key: "generations",
        value: Extract::Run(|r, _| r.generations as f64),
    },
    RunColumn {
        key: "n0",
        value: Extract::Run(|_, rel| rel.fit.map_or(f64::NAN, |f| f.n0)),
    },
    RunColumn {
        key: "n_int",
        value: Extract::Run(|_, rel| rel.n_int),
    },
    RunColumn {
        key: "n_frac",
        value: Extract::Run(|_, rel| rel.n_frac),
    },
    RunColumn {
        key: "n_slow",
        value: Extract::Run(|_, rel| rel.n_slow),
    },
    RunColumn {
        key: "n_late50",
        value: Extract::Run(|_, rel| rel.n_late50),
    },
    RunColumn {
        key: "n_late75",
        value: Extract::Run(|_, rel| rel.n_late75),
    },
    RunColumn {
        key: "n_fast",
        value: Extract::Run(|_, rel| rel.two.map_or(f64::NAN, |t| t.n_fast)),
    },
    // The slow term's share of the two-exponential amplitude.
    RunColumn {
        key: "slow_share",
        value: Extract::Run(|_, rel| {
            rel.two.map_or(f64::NAN, |t| {
                t.a_slow.abs() / (t.a_fast.abs() + t.a_slow.abs())
            })
        }),
    },
    RunColumn {
        key: "relaxation_times",
        value: Extract::Run(|_, rel| rel.relaxation_times),
    },
    RunColumn {
        key: "fit_start",
        value: Extract::Run(|_, rel| rel.fit_start as f64),
    },
    RunColumn {
        key: "steady_start",
        value: Extract::Run(|_, rel| rel.steady_start as f64),
    },
];

/// The keys of a model's per-run table: [`RELAXATION_COLUMNS`], then the model's own.
pub(super) fn column_keys<D>(own: &[RunColumn<D>]) -> Vec<&'static str> {
    RELAXATION_COLUMNS
        .iter()
        .map(|c| c.key)
        .chain(own.iter().map(|c| c.key))
        .collect()
}

/// The row of run `r`: [`RELAXATION_COLUMNS`] of `rel`, then the model's own columns of
/// `d` (those extracted across runs left out, for the model to set).
pub(super) fn run_row<D>(
    r: &Run,
    rel: &Relaxed,
    d: &D,
    own: &[RunColumn<D>],
) -> BTreeMap<&'static str, f64> {
    let mut row = BTreeMap::new();
    for c in RELAXATION_COLUMNS {
        if let Extract::Run(f) = c.value {
            row.insert(c.key, f(r, rel));
        }
    }
    for c in own {
        if let Extract::Run(f) = c.value {
            row.insert(c.key, f(r, d));
        }
    }
    row
}

/// One quantity of the report, fitted over a model's per-run table.
pub(super) struct FittedQuantity {
    pub key: &'static str,
    pub what: &'static str,
    pub fit: Fit,
    /// The paper's value ([`crate::core::paper`]) and where it comes from.
    pub paper: PaperValue,
    pub paper_note: &'static str,
    /// The stem of the figure (`plots/<stem>.*`) that draws it, if one does.
    pub plot: Option<&'static str>,
}

/// How a quantity is fitted over the per-run table (every per-seed fit over the meshes is
/// a least-squares power law, [`fit::power_law`]).
pub(super) enum Fit {
    /// The exponent of a column over the meshes, per seed, mean ± se; the three largest
    /// meshes as the other range ([`Table::exponent`]); its prefactor kept for the plots.
    Exponent(&'static str),
    /// 2 − the exponent of a column, per seed (d_f = 2 − α).
    TwoMinusExponent(&'static str),
    /// The prefactor of a column's power law over the meshes; `range_note` is added to
    /// the fit range.
    Prefactor {
        column: &'static str,
        range_note: &'static str,
    },
    /// A column at the largest mesh over the seeds, the second-largest as the other
    /// range; the ranges labelled by `range(l_max)` and `alt_range(l_2)`.
    AtLargestMesh {
        column: &'static str,
        range: fn(f64) -> String,
        alt_range: fn(f64) -> String,
    },
    /// The scaling relation d_f (2 − τ) per seed (Eq. (6)), d_f the exponent of the chunk
    /// mass column `mass`, τ the column `tau` of the same seed at the largest mesh.
    ChunkScaling {
        mass: &'static str,
        tau: &'static str,
    },
}

/// The paper's z = 1 fitted by the `i`-th relaxation-time estimator of [`Z_ESTIMATORS`],
/// drawn in the figure `plot`.
pub(super) const fn z_quantity(i: usize, plot: &'static str) -> FittedQuantity {
    let (column, key, what) = Z_ESTIMATORS[i];
    FittedQuantity {
        key,
        what,
        fit: Fit::Exponent(column),
        paper: paper::Z,
        paper_note: "z = 1",
        plot: Some(plot),
    }
}

/// A model's quantities, fitted: in the order of their declarations, each with the
/// prefactor of its power law where it has one.
pub(super) struct Fitted {
    pub quantities: Vec<Quantity>,
    prefactors: Vec<Option<Estimate>>,
}

impl Fitted {
    fn index(&self, key: &str) -> usize {
        self.quantities
            .iter()
            .position(|q| q.key == key)
            .unwrap_or_else(|| panic!("no fitted quantity `{key}` in this model's list"))
    }

    /// The quantity `key` (one of the model's declarations).
    pub fn get(&self, key: &str) -> &Quantity {
        &self.quantities[self.index(key)]
    }

    /// The prefactor of the power law of the quantity `key` (an [`Fit::Exponent`]).
    pub fn prefactor(&self, key: &str) -> Estimate {
        self.prefactors[self.index(key)]
            .unwrap_or_else(|| panic!("fitted quantity `{key}` has no prefactor"))
    }
}

/// Every quantity of `specs` fitted over the table `t`. `figures`: the model's figures
/// (stem, caption), which every quantity's `plot` must name.
pub(super) fn fit_all(specs: &[FittedQuantity], figures: &[(&str, &str)], t: &Table) -> Fitted {
    for s in specs {
        debug_assert!(
            s.plot.is_none_or(|p| figures.iter().any(|f| f.0 == p)),
            "quantity `{}` names a figure its model does not draw",
            s.key
        );
    }
    let (quantities, prefactors) = specs.iter().map(|s| fit_one(s, t)).unzip();
    Fitted {
        quantities,
        prefactors,
    }
}

fn fit_one(s: &FittedQuantity, t: &Table) -> (Quantity, Option<Estimate>) {
    let paper = (s.paper.value, s.paper.se, s.paper_note);
    let q = |value, fit_range, alt| Quantity::new(s.key, s.what, value, paper, fit_range, alt);
    match s.fit {
        Fit::Exponent(column) => {
            let (q, p) = t.exponent(s.key, s.what, column, paper);
            (q, Some(p))
        }
        Fit::TwoMinusExponent(column) => {
            let per_seed = t.per_seed(column);
            let seeds: Vec<f64> = per_seed
                .iter()
                .map(|y| fit::power_law(&t.meshes, y).map_or(f64::NAN, |p| 2.0 - p.exponent))
                .collect();
            let alt = upper(&t.meshes, &per_seed).map(|(m, y)| {
                let e = fit::power_law_over_seeds(&m, &y).0;
                (
                    Estimate {
                        value: 2.0 - e.value,
                        ..e
                    },
                    mesh_range(&m),
                )
            });
            (q(fit::mean_se(&seeds), t.mesh_range(), alt), None)
        }
        Fit::Prefactor { column, range_note } => {
            let per_seed = t.per_seed(column);
            let p = fit::power_law_over_seeds(&t.meshes, &per_seed).1;
            let alt = upper(&t.meshes, &per_seed)
                .map(|(m, y)| (fit::power_law_over_seeds(&m, &y).1, mesh_range(&m)));
            let range = format!("{}, {range_note}", t.mesh_range());
            (q(p, range, alt), None)
        }
        Fit::AtLargestMesh {
            column,
            range,
            alt_range,
        } => {
            let range = range(t.largest_mesh());
            let q = t.at_largest_mesh(s.key, s.what, column, paper, range, alt_range);
            (q, None)
        }
        Fit::ChunkScaling { mass, tau } => {
            let lmax = t.largest_mesh();
            // d_f (2 − τ) of each seed, d_f its chunk-mass exponent over `meshes`.
            let scaling = |meshes: &[f64], per_seed: &[Vec<f64>]| -> Estimate {
                let v: Vec<f64> = t
                    .seeds
                    .iter()
                    .zip(per_seed)
                    .map(|(&sd, y)| {
                        fit::power_law(meshes, y)
                            .map_or(f64::NAN, |p| p.exponent * (2.0 - t.get(lmax, sd, tau)))
                    })
                    .collect();
                fit::mean_se(&v)
            };
            let per_seed = t.per_seed(mass);
            let alt = upper(&t.meshes, &per_seed).map(|(m, y)| {
                (
                    scaling(&m, &y),
                    format!("m_c exponent over {}", mesh_range(&m)),
                )
            });
            let value = scaling(&t.meshes, &per_seed);
            (q(value, "as m_c_exponent and tau".into(), alt), None)
        }
    }
}
