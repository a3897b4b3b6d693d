//! What both models' analyses share: the table of per-run results (one row per run, one
//! column per value), the quantities of the report built from it (an exponent over the
//! meshes per seed, a value at the largest mesh), its CSV tables and its JSON.

use super::runs::Run;
use super::uncertainty::Systematic;
use crate::studies::reproduce::fit::{self, Estimate};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// A quantity of the report: crumble's estimate beside the paper's value.
#[derive(Clone, Debug)]
pub struct Quantity {
    pub key: &'static str,
    pub what: &'static str,
    pub value: Estimate,
    pub paper: f64,
    /// The paper's uncertainty (0 when it gives none).
    pub paper_se: f64,
    pub paper_note: &'static str,
    pub fit_range: String,
    /// The same quantity over another range (the three largest meshes for an exponent,
    /// the second-largest mesh for τ and the box-counting dimension): a check of how much
    /// the choice of range moves it, beyond the statistical ±.
    pub alt: Option<(Estimate, String)>,
    /// The spread over the analysis choices ([`super::uncertainty`]); zero until the
    /// variants are run.
    pub sys: Systematic,
}

/// The paper's value of a quantity: (value, uncertainty or 0, where it comes from).
pub type Paper = (f64, f64, &'static str);

impl Quantity {
    pub(super) fn new(
        key: &'static str,
        what: &'static str,
        value: Estimate,
        paper: Paper,
        fit_range: String,
        alt: Option<(Estimate, String)>,
    ) -> Quantity {
        Quantity {
            key,
            what,
            value,
            paper: paper.0,
            paper_se: paper.1,
            paper_note: paper.2,
            fit_range,
            alt,
            sys: Systematic::default(),
        }
    }

    /// crumble's σ: √(stat² + sys²).
    pub fn sigma(&self) -> f64 {
        super::uncertainty::combined(self.value.se, self.sys.total)
    }

    /// (crumble − paper) / √(stat² + sys² + paper_se²).
    pub fn sigmas(&self) -> f64 {
        let s = (self.sigma().powi(2) + self.paper_se.powi(2)).sqrt();
        (self.value.value - self.paper) / s
    }

    /// (crumble − paper) / √(stat² + paper_se²): the difference counting the statistical
    /// error alone, beside the one with the systematic (how much of the difference the
    /// systematic explains).
    pub fn sigmas_stat(&self) -> f64 {
        let s = (self.value.se.powi(2) + self.paper_se.powi(2)).sqrt();
        (self.value.value - self.paper) / s
    }

    pub(super) fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "value": finite(self.value.value),
            "se": finite(self.value.se),
            "seeds": self.value.n,
            "paper": self.paper,
            "paper_se": self.paper_se,
            "paper_note": self.paper_note,
            "sys": finite(self.sys.total),
            "sys_sources": self.sys.sources.iter().map(|(s, v)| serde_json::json!({"source": s, "half_range": finite(*v)})).collect::<Vec<_>>(),
            "sigma": finite(self.sigma()),
            "difference_in_sigmas": finite(self.sigmas()),
            "difference_in_stat_sigmas": finite(self.sigmas_stat()),
            "fit_range": self.fit_range,
            "what": self.what,
            "other_range": self.alt.as_ref().map(|(e, r)| serde_json::json!({
                "value": finite(e.value), "se": finite(e.se), "range": r,
            })),
        })
    }
}

fn finite(x: f64) -> serde_json::Value {
    if x.is_finite() {
        serde_json::json!(x)
    } else {
        serde_json::Value::Null
    }
}

pub(super) fn uniq_sorted<T: PartialOrd + Copy>(v: impl Iterator<Item = T>) -> Vec<T> {
    let mut out: Vec<T> = Vec::new();
    for x in v {
        if !out.contains(&x) {
            out.push(x);
        }
    }
    out.sort_by(|a, b| a.partial_cmp(b).unwrap());
    out
}

/// Per-run results, keyed by (mesh bits, seed).
pub type PerRun = BTreeMap<(u64, u64), BTreeMap<&'static str, f64>>;

pub(super) fn key(l: f64, s: u64) -> (u64, u64) {
    (l.to_bits(), s)
}

pub(super) fn get(per: &PerRun, l: f64, s: u64, k: &str) -> f64 {
    per.get(&key(l, s))
        .and_then(|m| m.get(k))
        .copied()
        .unwrap_or(f64::NAN)
}

/// The analysis of one model's runs.
pub struct ModelAnalysis {
    pub model: &'static str,
    pub meshes: Vec<f64>,
    pub seeds: Vec<u64>,
    pub quantities: Vec<Quantity>,
    pub per_run: PerRun,
    pub system: String,
    pub json: serde_json::Value,
    /// The figures its analysis draws (`plots/<stem>.*`) and their captions, for REPORT.md.
    pub figures: &'static [(&'static str, &'static str)],
}

/// The systematic uncertainty of each quantity, by key (for the plots' legends).
pub type SysOf = BTreeMap<&'static str, f64>;

impl ModelAnalysis {
    /// The systematic uncertainty of each quantity, by key (for the plots' legends).
    pub fn sys_of(&self) -> SysOf {
        self.quantities
            .iter()
            .map(|q| (q.key, q.sys.total))
            .collect()
    }
}

pub(super) fn mesh_range(meshes: &[f64]) -> String {
    format!(
        "l = {}..{} ({} meshes)",
        n(meshes[0]),
        n(*meshes.last().unwrap()),
        meshes.len()
    )
}

/// Meshes of the alternative fit range: the three largest (None with fewer than 4 meshes).
const ALT_MESHES: usize = 3;

/// The last [`ALT_MESHES`] meshes and their per-seed values.
pub(super) fn upper(meshes: &[f64], per_seed: &[Vec<f64>]) -> Option<(Vec<f64>, Vec<Vec<f64>>)> {
    if meshes.len() <= ALT_MESHES {
        return None;
    }
    let k = meshes.len() - ALT_MESHES;
    Some((
        meshes[k..].to_vec(),
        per_seed.iter().map(|y| y[k..].to_vec()).collect(),
    ))
}

/// A quantity of the sweep's meshes: one power law per seed of `per_seed[seed][mesh]`
/// over the meshes, its exponent as the quantity (the three largest meshes as the other
/// range); and the prefactor over the seeds.
pub(super) fn exponent_quantity(
    key: &'static str,
    what: &'static str,
    meshes: &[f64],
    per_seed: &[Vec<f64>],
    paper: Paper,
) -> (Quantity, Estimate) {
    let (e, p) = fit::power_law_over_seeds(meshes, per_seed);
    let alt =
        upper(meshes, per_seed).map(|(m, y)| (fit::power_law_over_seeds(&m, &y).0, mesh_range(&m)));
    (
        Quantity::new(key, what, e, paper, mesh_range(meshes), alt),
        p,
    )
}

/// The relaxation-time estimators, each fitted as n ∝ l^z: (run column, quantity key,
/// what). `z`, the first, is the integrated relaxation time; the single exponential from
/// n_s (`z_exp`, kept for comparison) is last and is not one of the estimators
/// whose spread is the "z estimator" systematic (it catches the fast drop of a two-time
/// approach, the lattice's ν_n, and not the slow tail).
pub(super) const Z_ESTIMATORS: [(&str, &str, &str); 6] = [
    ("n_int", "z", "n0 ∝ l^z, n0 the integrated relaxation time"),
    (
        "n_frac",
        "z_fraction",
        "n0 ∝ l^z, n0 the time to within 10 % / ln 10",
    ),
    (
        "n_slow",
        "z_two_exp_slow",
        "n0 ∝ l^z, n0 the slow time of two exponentials",
    ),
    (
        "n_late50",
        "z_late50",
        "n0 ∝ l^z, n0 of one exponential from 50 % of the approach",
    ),
    (
        "n_late75",
        "z_late75",
        "n0 ∝ l^z, n0 of one exponential from 75 % of the approach",
    ),
    ("n0", "z_exp", "n0 ∝ l^z, n0 of one exponential from n_s"),
];

/// How many of [`Z_ESTIMATORS`], from the first, make the "z estimator" systematic.
pub(super) const Z_ESTIMATOR_SPREAD: usize = 5;

pub(super) fn csv_write(path: &Path, header: &str, rows: &[String]) -> Result<(), String> {
    let mut s = String::from(header);
    s.push('\n');
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    crate::io::output::write_atomic(path, s.as_bytes())
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// A number as the tables write it.
pub(super) fn n(x: f64) -> String {
    crate::io::output::num(x)
}

/// One model's per-run results as they are filled in: a row per run (mesh, seed), a
/// column per value; and the meshes and seeds of the runs.
pub(super) struct Table {
    pub meshes: Vec<f64>,
    pub seeds: Vec<u64>,
    pub per: PerRun,
}

impl Table {
    /// An empty table of the meshes and seeds of `runs`.
    pub fn new(runs: &[Run]) -> Table {
        Table {
            meshes: uniq_sorted(runs.iter().map(|r| r.mesh)),
            seeds: uniq_sorted(runs.iter().map(|r| r.seed)),
            per: BTreeMap::new(),
        }
    }

    /// The row of run `r`.
    pub fn insert(&mut self, r: &Run, row: BTreeMap<&'static str, f64>) {
        self.per.insert(key(r.mesh, r.seed), row);
    }

    /// Set column `k` of the row of (mesh l, seed s), if it has one.
    pub fn set(&mut self, l: f64, s: u64, k: &'static str, v: f64) {
        if let Some(m) = self.per.get_mut(&key(l, s)) {
            m.insert(k, v);
        }
    }

    /// Column `k` of (mesh l, seed s); NaN when there is none.
    pub fn get(&self, l: f64, s: u64, k: &str) -> f64 {
        get(&self.per, l, s, k)
    }

    pub fn largest_mesh(&self) -> f64 {
        *self.meshes.last().unwrap()
    }

    /// The meshes' range, as the report writes it.
    pub fn mesh_range(&self) -> String {
        mesh_range(&self.meshes)
    }

    /// Column `k` as `[seed][mesh index]`.
    pub fn per_seed(&self, k: &str) -> Vec<Vec<f64>> {
        self.seeds
            .iter()
            .map(|&s| self.meshes.iter().map(|&l| self.get(l, s, k)).collect())
            .collect()
    }

    /// Mean ± se over the seeds of column `k` at mesh `l`.
    pub fn over_seeds(&self, l: f64, k: &str) -> Estimate {
        fit::mean_se(
            &self
                .seeds
                .iter()
                .map(|&s| self.get(l, s, k))
                .collect::<Vec<_>>(),
        )
    }

    /// [`Self::over_seeds`] at every mesh.
    pub fn per_mesh(&self, k: &str) -> Vec<Estimate> {
        self.meshes.iter().map(|&l| self.over_seeds(l, k)).collect()
    }

    /// The exponent of column `k` over the meshes (see [`exponent_quantity`]), and its
    /// prefactor.
    pub fn exponent(
        &self,
        key: &'static str,
        what: &'static str,
        k: &str,
        paper: Paper,
    ) -> (Quantity, Estimate) {
        exponent_quantity(key, what, &self.meshes, &self.per_seed(k), paper)
    }

    /// Column `k` at the largest mesh, over the seeds, as the quantity; at the
    /// second-largest mesh (labelled by `alt_range(l)`) as the other range.
    pub fn at_largest_mesh(
        &self,
        key: &'static str,
        what: &'static str,
        k: &str,
        paper: Paper,
        fit_range: String,
        alt_range: impl Fn(f64) -> String,
    ) -> Quantity {
        let alt = (self.meshes.len() > 1).then(|| {
            let l2 = self.meshes[self.meshes.len() - 2];
            (self.over_seeds(l2, k), alt_range(l2))
        });
        Quantity::new(
            key,
            what,
            self.over_seeds(self.largest_mesh(), k),
            paper,
            fit_range,
            alt,
        )
    }

    /// `tables/<model>_runs.csv`: `mesh,seed` and the columns `keys` of every run.
    pub fn write_runs(&self, path: &Path, runs: &[Run], keys: &[&str]) -> Result<(), String> {
        let rows: Vec<String> = runs
            .iter()
            .map(|r| {
                let mut s = format!("{},{}", n(r.mesh), r.seed);
                for k in keys {
                    s.push(',');
                    s.push_str(&n(self.get(r.mesh, r.seed, k)));
                }
                s
            })
            .collect();
        csv_write(path, &format!("mesh,seed,{}", keys.join(",")), &rows)
    }

    /// `tables/<model>_per_mesh.csv`: per mesh, each of the columns `keys` as mean and se
    /// over the seeds.
    pub fn write_per_mesh(&self, path: &Path, keys: &[&str]) -> Result<(), String> {
        let mut rows = Vec::new();
        for &l in &self.meshes {
            let mut s = n(l);
            for k in keys {
                let e = self.over_seeds(l, k);
                write!(s, ",{},{}", n(e.value), n(e.se)).unwrap();
            }
            rows.push(s);
        }
        let header = keys
            .iter()
            .map(|k| format!("{k},{k}_se"))
            .collect::<Vec<_>>()
            .join(",");
        csv_write(path, &format!("mesh,{header}"), &rows)
    }

    /// The system the report names: sizes (`unit`: discs, particles), widths, meshes,
    /// seeds.
    pub fn system(&self, runs: &[Run], unit: &str) -> String {
        let list = |v: Vec<f64>| v.iter().map(|x| n(*x)).collect::<Vec<_>>().join("/");
        format!(
            "N = {} {unit}, W = {}, {}, {} seeds",
            list(uniq_sorted(runs.iter().map(|r| r.size))),
            list(uniq_sorted(runs.iter().map(|r| r.width))),
            self.mesh_range(),
            self.seeds.len()
        )
    }

    /// The model's analysis, its JSON holding the columns `run_keys` of every run;
    /// `figures` as [`ModelAnalysis::figures`].
    pub fn finish(
        self,
        model: &'static str,
        quantities: Vec<Quantity>,
        system: String,
        run_keys: &[&str],
        figures: &'static [(&'static str, &'static str)],
    ) -> ModelAnalysis {
        let json = self.json(model, &quantities, &system, run_keys);
        ModelAnalysis {
            model,
            meshes: self.meshes,
            seeds: self.seeds,
            quantities,
            per_run: self.per,
            system,
            json,
            figures,
        }
    }

    fn json(
        &self,
        model: &str,
        q: &[Quantity],
        system: &str,
        run_keys: &[&str],
    ) -> serde_json::Value {
        let mut quantities = serde_json::Map::new();
        for x in q {
            quantities.insert(x.key.into(), x.json());
        }
        let runs: Vec<serde_json::Value> = self
            .meshes
            .iter()
            .flat_map(|&l| {
                self.seeds.iter().filter_map(move |&s| {
                    let m = self.per.get(&key(l, s))?;
                    let mut o = serde_json::Map::new();
                    o.insert("mesh".into(), serde_json::json!(l));
                    o.insert("seed".into(), serde_json::json!(s));
                    for k in run_keys {
                        o.insert((*k).into(), finite(m.get(k).copied().unwrap_or(f64::NAN)));
                    }
                    Some(serde_json::Value::Object(o))
                })
            })
            .collect();
        // Every per-run value as mean ± standard error over the seeds, per mesh (as
        // tables/<model>_per_mesh.csv).
        let per_mesh: Vec<serde_json::Value> = self
            .meshes
            .iter()
            .map(|&l| {
                let mut o = serde_json::Map::new();
                o.insert("mesh".into(), serde_json::json!(l));
                for k in run_keys {
                    let e = self.over_seeds(l, k);
                    o.insert(
                        (*k).into(),
                        serde_json::json!({"value": finite(e.value), "se": finite(e.se), "seeds": e.n}),
                    );
                }
                serde_json::Value::Object(o)
            })
            .collect();
        serde_json::json!({
            "model": model,
            "system": system,
            "meshes": self.meshes,
            "seeds": self.seeds,
            "quantities": quantities,
            "runs": runs,
            "per_mesh": per_mesh,
        })
    }
}
