//! `crumble sweep`: a base scene run over mesh sizes and seeds, one ordinary run directory
//! per (model, mesh, seed) at `DIR/<model>/mesh_<l>/seed_<s>/`.
//!
//! A sweep file (RON):
//!
//! ```ron
//! Sweep(
//!     base: OffLattice(discs: 100000, width: 960.0, mesh: 5.0, generations: 1),
//!     meshes: [5.0, 10.0, 20.0, 40.0, 80.0],
//!     seeds: Count(3),                  // seeds 1, 2, 3; or List([7, 11, 13])
//!     generations: Rule(n0_per_mesh: 0.12, relaxation_times: 20.0, min: 40, cap: 200),
//!     // or List([40, 40, 48, 96, 192]) (one per mesh), or Fixed(100)
//!     pictures: false,                  // the default: no PNG snapshots
//! )
//! ```
//!
//! The base scene's `mesh`, `seed` and `generations` are replaced by each run's; the
//! rest (disc count, width, radii, output options) is shared. `Rule` gives a mesh l
//! `clamp(ceil(relaxation_times · n0_per_mesh · l), min, cap)` generations: a fixed
//! number of relaxation times n0 estimated as n0 ≈ n0_per_mesh · l (the paper's z = 1),
//! with a floor so that small meshes still sample the steady state and a cap on cost. The
//! analysis measures n0 for each run and reports how many relaxation times it ran.
//!
//! Resuming: a run is finished when its directory holds every file it must have
//! ([`crate::run::checkpoint::verify_finished`]: `scene.ron`, every row of `generations.csv`,
//! `fragment_masses.csv`, `summary.json` saying finished, the last snapshot), and is then
//! skipped; `summary.json` alone proves nothing. An unfinished run runs in
//! `mesh_<l>/.seed_<s>.partial/` and is renamed to `seed_<s>` only once it has finished;
//! restarted, it continues from the checkpoint it left there (`checkpoint.bin`, as
//! `crumble run --resume`, whether it was stopped by SIGINT or SIGKILLed, with its tables
//! put back to the checkpoint's generation), is renamed into place when it had finished
//! there already, or is redone from scratch (the folder cleared first) when it left no
//! checkpoint, so a sweep killed at any moment and restarted ends with the same files as
//! one never interrupted (timing fields aside). The sweep's progress line of a resumed
//! run names the generation it resumed after.
//! A `seed_<s>` directory that is not a finished run (made by hand, or by an older crumble)
//! has the files a run writes removed before the run is redone; any other file in it
//! stops the sweep with an error, as crumble never deletes files it did not write.

use crate::scene::{Scene, SceneError};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};

mod run;
pub use run::*;

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Sweep")]
pub struct SweepFile {
    /// The scene every run starts from.
    pub base: Scene,
    /// Mesh sizes l (mean radii off-lattice, sites on the lattice).
    pub meshes: Vec<f64>,
    pub seeds: Seeds,
    pub generations: Generations,
    /// Write the PNG pictures of the snapshots (off by default in sweeps: the analysis
    /// does not need them). Replaces the base scene's `output.pictures`.
    #[serde(default)]
    pub pictures: bool,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub enum Seeds {
    /// Seeds 1, 2, …, n.
    Count(u32),
    /// These seeds.
    List(Vec<u64>),
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub enum Generations {
    /// The same number for every mesh.
    Fixed(u32),
    /// One number per mesh, in the order of `meshes`.
    List(Vec<u32>),
    /// `clamp(ceil(relaxation_times · n0_per_mesh · l), min, cap)`.
    Rule {
        n0_per_mesh: f64,
        relaxation_times: f64,
        min: u32,
        cap: u32,
    },
}

/// Two meshes of a sweep closer than this (relative) are the same mesh twice: their runs
/// sample one size, and a fit over ln l between them is all noise (`[5.0, 5.0000000001]`
/// was analysed to α = 0.0). Mesh sizes of a sweep are spread over decades; 1e-6 is far
/// below any spacing that measures anything and far above the rounding of a printed f64.
pub const MESH_REL_SEPARATION: f64 = 1e-6;

/// Largest number of runs a sweep may have (a guard against a typo such as Count(10000)).
pub const MAX_RUNS: usize = 10_000;
/// Largest number of generations a run of a sweep may have.
pub const MAX_GENERATIONS: u32 = 1_000_000;

/// A sweep file that cannot be run, and why.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepError {
    Parse(String),
    Field {
        field: String,
        value: String,
        allowed: String,
    },
    /// The base scene with one run's mesh, seed and generations is not a valid scene.
    Scene {
        mesh: f64,
        error: SceneError,
    },
    File(String),
}

impl SweepError {
    fn field(field: &str, value: impl fmt::Display, allowed: impl Into<String>) -> Self {
        SweepError::Field {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SweepError::Parse(m) => write!(f, "sweep file does not parse: {m}"),
            SweepError::Field {
                field,
                value,
                allowed,
            } => write!(
                f,
                "sweep field `{field}` = {value} is out of range: allowed {allowed}"
            ),
            SweepError::Scene { mesh, error } => {
                write!(f, "sweep field `base` with mesh {mesh}: {error}")
            }
            SweepError::File(m) => write!(f, "sweep: {m}"),
        }
    }
}

impl std::error::Error for SweepError {}

/// The model's folder name under the sweep directory.
pub fn model_name(scene: &Scene) -> &'static str {
    match scene {
        Scene::OffLattice(_) => "offlattice",
        Scene::Lattice(_) => "lattice",
    }
}

/// `mesh_20` for an integer mesh, `mesh_2.5` otherwise.
pub fn mesh_dir_name(l: f64) -> String {
    format!("mesh_{}", crate::io::output::num(l))
}

/// One run of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    pub mesh: f64,
    pub seed: u64,
    pub generations: u32,
    pub scene: Scene,
    /// Relative to the sweep directory: `<model>/mesh_<l>/seed_<s>`.
    pub rel_dir: PathBuf,
}

fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(
        ron::extensions::Extensions::IMPLICIT_SOME
            | ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES,
    )
}

impl SweepFile {
    /// Parse and validate a sweep from RON text.
    pub fn from_ron(text: &str) -> Result<SweepFile, SweepError> {
        let s: SweepFile = ron_options()
            .from_str(text)
            .map_err(|e| {
                let mut m = e.to_string();
                if let Some(field) = crate::scene::integer_out_of_bounds_field(text, &e) {
                    let allowed = match field.as_str() {
                        "seeds" => format!("Count(n) with 1 <= n <= {} (at most {MAX_RUNS} runs in all), or List([..]) of seeds in 0 ..= {}", u32::MAX, u64::MAX),
                        "min" | "cap" => format!("generations 0 ..= {MAX_GENERATIONS}"),
                        other => crate::scene::integer_allowed(other, &e),
                    };
                    m = format!("{m}: field `{field}` (allowed {allowed})");
                }
                SweepError::Parse(m)
            })?;
        s.runs()?;
        Ok(s)
    }

    /// The sweep as RON that [`SweepFile::from_ron`] reads back to the same sweep (every
    /// default of the base scene filled in).
    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::default().extensions(
            ron::extensions::Extensions::IMPLICIT_SOME
                | ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES,
        );
        ron_options()
            .to_string_pretty(self, config)
            .expect("a sweep serialises")
    }

    pub fn load(path: &Path) -> Result<SweepFile, SweepError> {
        let text = crate::io::input::read_text(path, "sweep file").map_err(SweepError::File)?;
        SweepFile::from_ron(&text).map_err(|e| match e {
            SweepError::Parse(m) => SweepError::Parse(format!("{}:{m}", path.display())),
            other => other,
        })
    }

    pub fn seeds(&self) -> Vec<u64> {
        match &self.seeds {
            Seeds::Count(n) => (1..=*n as u64).collect(),
            Seeds::List(v) => v.clone(),
        }
    }

    /// Generations of the run at mesh index i.
    pub fn generations_for(&self, i: usize) -> u32 {
        match &self.generations {
            Generations::Fixed(g) => *g,
            Generations::List(v) => v[i],
            Generations::Rule {
                n0_per_mesh,
                relaxation_times,
                min,
                cap,
            } => {
                let g = (relaxation_times * n0_per_mesh * self.meshes[i]).ceil();
                (g.min(*cap as f64) as u32).clamp(*min, *cap)
            }
        }
    }

    /// Every run, meshes in the order given, seeds inner; checks every field.
    pub fn runs(&self) -> Result<Vec<RunSpec>, SweepError> {
        self.validate_meshes()?;
        self.validate_seeds()?;
        self.validate_generations()?;
        let seeds = self.seeds();
        let n_runs = self.meshes.len() * seeds.len();
        if n_runs > MAX_RUNS {
            return Err(SweepError::field(
                "seeds",
                format!("{} seeds × {} meshes", seeds.len(), self.meshes.len()),
                format!("at most {MAX_RUNS} runs"),
            ));
        }
        let model = model_name(&self.base);
        let mut runs = Vec::with_capacity(n_runs);
        for (i, &l) in self.meshes.iter().enumerate() {
            let generations = self.generations_for(i);
            for &seed in &seeds {
                let mut scene = self.base.clone();
                match &mut scene {
                    Scene::OffLattice(s) => {
                        s.mesh = l;
                        s.seed = seed;
                        s.generations = generations;
                        // Snapshots the base names beyond this run's end are dropped.
                        s.output.snapshots.retain(|&g| g <= generations);
                        s.output.pictures = self.pictures;
                    }
                    Scene::Lattice(s) => {
                        s.mesh = l as u32;
                        s.seed = seed;
                        s.generations = generations;
                        s.output.snapshots.retain(|&g| g <= generations);
                        s.output.pictures = self.pictures;
                    }
                }
                scene
                    .validate()
                    .map_err(|error| SweepError::Scene { mesh: l, error })?;
                if let Scene::OffLattice(s) = &scene {
                    if !matches!(s.initial, crate::scene::InitialPacking::Sedimentation) {
                        return Err(SweepError::field(
                            "base.initial",
                            "File or Discs",
                            "Sedimentation (each seed needs its own initial packing)",
                        ));
                    }
                }
                runs.push(RunSpec {
                    mesh: l,
                    seed,
                    generations,
                    scene,
                    rel_dir: Path::new(model)
                        .join(mesh_dir_name(l))
                        .join(format!("seed_{seed}")),
                });
            }
        }
        Ok(runs)
    }

    /// Every mesh finite and positive (whole for a lattice sweep), none twice.
    fn validate_meshes(&self) -> Result<(), SweepError> {
        if self.meshes.is_empty() {
            return Err(SweepError::field("meshes", "[]", "at least one mesh size"));
        }
        for (i, &l) in self.meshes.iter().enumerate() {
            let f = format!("meshes[{i}]");
            if !(l.is_finite() && l > 0.0) {
                return Err(SweepError::field(&f, l, "a finite number > 0"));
            }
            if matches!(self.base, Scene::Lattice(_)) && (l.fract() != 0.0 || l > u32::MAX as f64) {
                return Err(SweepError::field(
                    &f,
                    l,
                    "a whole number of sites for a lattice sweep",
                ));
            }
            // Meshes closer than MESH_REL_SEPARATION are one mesh twice: two runs of the
            // same size, which the fit over ln l then reads as a slope of 0.
            if let Some((k, &m)) = self.meshes[..i]
                .iter()
                .enumerate()
                .find(|(_, &m)| (l - m).abs() <= MESH_REL_SEPARATION * l.abs().max(m.abs()))
            {
                return Err(SweepError::field(
                    &f,
                    l,
                    format!("mesh sizes without repeats: meshes[{k}] = {m} and meshes[{i}] = {l} differ by less than a relative {MESH_REL_SEPARATION:e}"),
                ));
            }
        }
        Ok(())
    }

    /// At least one seed, none twice.
    fn validate_seeds(&self) -> Result<(), SweepError> {
        match &self.seeds {
            Seeds::Count(n) if *n == 0 => {
                return Err(SweepError::field(
                    "seeds",
                    "Count(0)",
                    "Count(n) with n >= 1",
                ))
            }
            Seeds::List(v) if v.is_empty() => {
                return Err(SweepError::field("seeds", "List([])", "at least one seed"))
            }
            Seeds::List(v) => {
                for (i, s) in v.iter().enumerate() {
                    if v[..i].contains(s) {
                        return Err(SweepError::field(
                            &format!("seeds[{i}]"),
                            s,
                            "seeds without repeats",
                        ));
                    }
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Generations within 1 ..= MAX_GENERATIONS per run, one number per mesh for a list,
    /// and a rule whose parameters give such numbers.
    fn validate_generations(&self) -> Result<(), SweepError> {
        match &self.generations {
            Generations::Fixed(g) if *g == 0 || *g > MAX_GENERATIONS => {
                return Err(SweepError::field(
                    "generations",
                    format!("Fixed({g})"),
                    format!("1 ..= {MAX_GENERATIONS}"),
                ))
            }
            Generations::List(v) => {
                if v.len() != self.meshes.len() {
                    return Err(SweepError::field(
                        "generations",
                        format!("List of {} numbers", v.len()),
                        format!("one number per mesh ({})", self.meshes.len()),
                    ));
                }
                for (i, &g) in v.iter().enumerate() {
                    if g == 0 || g > MAX_GENERATIONS {
                        return Err(SweepError::field(
                            &format!("generations[{i}]"),
                            g,
                            format!("1 ..= {MAX_GENERATIONS}"),
                        ));
                    }
                }
            }
            Generations::Rule {
                n0_per_mesh,
                relaxation_times,
                min,
                cap,
            } => {
                if !(n0_per_mesh.is_finite() && *n0_per_mesh > 0.0) {
                    return Err(SweepError::field(
                        "generations.n0_per_mesh",
                        n0_per_mesh,
                        "a finite number > 0",
                    ));
                }
                if !(relaxation_times.is_finite() && *relaxation_times > 0.0) {
                    return Err(SweepError::field(
                        "generations.relaxation_times",
                        relaxation_times,
                        "a finite number > 0",
                    ));
                }
                if *min == 0 {
                    return Err(SweepError::field("generations.min", min, ">= 1"));
                }
                if *cap < *min || *cap > MAX_GENERATIONS {
                    return Err(SweepError::field(
                        "generations.cap",
                        cap,
                        format!("min ({min}) ..= {MAX_GENERATIONS}"),
                    ));
                }
            }
            _ => {}
        }
        Ok(())
    }
}
