//! `analysis.json` read back, typed: what the studies built on an analysis (`rule-variants`,
//! `side-by-side`) read of it. Every number the analysis could not estimate is written as
//! null and read as NaN; a field an older analysis did not write reads as NaN (or empty)
//! too, so the readers' tables show "n/a" rather than refuse the file.

use crate::studies::reproduce::fit;
use serde::{Deserialize, Deserializer};
use std::collections::BTreeMap;
use std::path::Path;

/// A number of analysis.json: null or absent is NaN (and an estimate, `{"value": …}`, its
/// value).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl Default for Num {
    fn default() -> Num {
        Num(f64::NAN)
    }
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Num, D::Error> {
        let v = serde_json::Value::deserialize(d)?;
        let x = match &v {
            serde_json::Value::Object(o) => o.get("value").and_then(|x| x.as_f64()),
            _ => v.as_f64(),
        };
        Ok(Num(x.unwrap_or(f64::NAN)))
    }
}

impl Num {
    pub fn get(self) -> f64 {
        self.0
    }
}

/// The whole file.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(default)]
pub struct AnalysisFile {
    pub offlattice: Option<ModelFile>,
    pub lattice: Option<ModelFile>,
    /// The command that made it.
    pub command: Option<String>,
    pub sweep_seconds: Option<f64>,
}

impl AnalysisFile {
    /// The `analysis.json` of an analysis folder (or the file itself).
    pub fn read(path: &Path) -> Result<AnalysisFile, String> {
        let file = if path.is_dir() {
            path.join("analysis.json")
        } else {
            path.to_path_buf()
        };
        let text = crate::io::input::read_to_string(&file)
            .map_err(|e| format!("{}: {e}", file.display()))?;
        serde_json::from_str(&text)
            .map_err(|e| format!("{}: not an analysis.json: {e}", file.display()))
    }

    /// The analysis of `model` (`offlattice` or `lattice`), if the file holds one.
    pub fn model(&self, model: &str) -> Option<&ModelFile> {
        match model {
            "offlattice" => self.offlattice.as_ref(),
            "lattice" => self.lattice.as_ref(),
            _ => None,
        }
    }
}

/// One model's analysis.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(default)]
pub struct ModelFile {
    pub system: Option<String>,
    pub meshes: Vec<Num>,
    pub seeds: Vec<u64>,
    /// By key, in key order (as the file writes them).
    pub quantities: BTreeMap<String, QuantityFile>,
    pub runs: Vec<RunRow>,
    pub per_mesh: Vec<MeshRow>,
}

/// A quantity of the report.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(default)]
pub struct QuantityFile {
    pub value: Num,
    pub se: Num,
    pub paper: Num,
    pub paper_se: Num,
    pub paper_note: String,
    pub sys: Num,
    pub difference_in_sigmas: Num,
    pub fit_range: String,
    pub what: String,
    /// The same quantity over another range (the analysis's check of its range).
    pub other_range: Option<OtherRange>,
}

/// [`QuantityFile::other_range`].
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(default)]
pub struct OtherRange {
    pub value: Num,
    pub se: Num,
    pub range: String,
}

/// A mean ± standard error over seeds.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(default)]
pub struct EstimateFile {
    pub value: Num,
    pub se: Num,
}

/// The per-run columns the readers name (the relaxation times of both models, the
/// off-lattice values `rule-variants` tabulates); a column the model does not write is
/// NaN. The analysis writes every column of its model's declarations
/// (`offlattice::COLUMNS`, `lattice::COLUMNS`): a reader that needs one more names it here.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(default)]
pub struct Columns<T: Default> {
    pub n0: T,
    pub n_int: T,
    pub n_frac: T,
    pub n_slow: T,
    pub n_late50: T,
    pub n_late75: T,
    pub h_inf: T,
    pub solid_fraction: T,
    pub jammed_share: T,
    pub jammed_hooked_share: T,
    pub hanging_share: T,
    pub frozen_cap_count: T,
    pub step_cap_count: T,
    pub violations: T,
    pub seconds: T,
    pub seconds_per_disc_generation: T,
}

/// One run's values.
#[derive(Clone, Debug, Default, Deserialize)]
pub struct RunRow {
    #[serde(default)]
    pub mesh: Num,
    #[serde(default)]
    pub seed: Option<u64>,
    #[serde(flatten)]
    pub columns: Columns<Num>,
}

/// One mesh's values, each a mean ± se over its seeds.
#[derive(Clone, Debug, Default, Deserialize)]
pub struct MeshRow {
    #[serde(default)]
    pub mesh: Num,
    #[serde(flatten)]
    pub columns: Columns<EstimateFile>,
}

impl ModelFile {
    /// The meshes, as numbers.
    pub fn mesh_values(&self) -> Vec<f64> {
        self.meshes.iter().map(|m| m.0).collect()
    }

    /// The quantity `key`; every field NaN or empty when the analysis has none.
    pub fn quantity(&self, key: &str) -> QuantityFile {
        self.quantities.get(key).cloned().unwrap_or_default()
    }

    /// The row of mesh `l` in `per_mesh`.
    pub fn at_mesh(&self, l: f64) -> Option<&Columns<EstimateFile>> {
        self.per_mesh
            .iter()
            .find(|m| m.mesh.0 == l)
            .map(|m| &m.columns)
    }

    /// The run of mesh `l` and seed `s`.
    pub fn run(&self, l: f64, s: u64) -> Option<&Columns<Num>> {
        self.runs
            .iter()
            .find(|r| r.mesh.0 == l && r.seed == Some(s))
            .map(|r| &r.columns)
    }

    /// (value, se) of a per-mesh column at mesh `l` (NaN where there is none).
    pub fn at_mesh_value(
        &self,
        l: f64,
        col: impl Fn(&Columns<EstimateFile>) -> EstimateFile,
    ) -> (f64, f64) {
        self.at_mesh(l)
            .map_or((f64::NAN, f64::NAN), |c| (col(c).value.0, col(c).se.0))
    }

    /// Sum of a per-run column over every run.
    pub fn run_sum(&self, col: impl Fn(&Columns<Num>) -> Num) -> f64 {
        crate::core::sum::sum(self.runs.iter().map(|r| col(&r.columns).0))
    }

    /// The reference mesh of the per-mesh columns: the middle one of the sweep.
    pub fn reference_mesh(&self) -> f64 {
        let m = self.mesh_values();
        m.get(m.len() / 2).copied().unwrap_or(f64::NAN)
    }

    /// The local slope of ln `col` between neighbouring meshes, per seed, mean ± se.
    pub fn local_slopes(
        &self,
        col: impl Fn(&Columns<Num>) -> Num,
    ) -> Vec<((f64, f64), fit::Estimate)> {
        let m = self.mesh_values();
        m.windows(2)
            .map(|w| {
                let y: Vec<Vec<f64>> = self
                    .seeds
                    .iter()
                    .map(|&sd| {
                        w.iter()
                            .map(|&l| self.run(l, sd).map_or(f64::NAN, |c| col(c).0))
                            .collect()
                    })
                    .collect();
                ((w[0], w[1]), fit::power_law_over_seeds(w, &y).0)
            })
            .collect()
    }
}
