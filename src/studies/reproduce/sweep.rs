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
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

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
                        other => crate::scene::integer_allowed(other),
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
        let seeds = self.seeds();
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
}

/// `K/M`: run only the runs whose index i (in [`SweepFile::runs`] order) has i mod M = K.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub k: usize,
    pub m: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("--shard `{s}`: expected K/M with 0 <= K < M, e.g. 0/4");
        let (k, m) = s.split_once('/').ok_or_else(bad)?;
        let (k, m): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            m.trim().parse().map_err(|_| bad())?,
        );
        if m == 0 || k >= m {
            return Err(bad());
        }
        Ok(Shard { k, m })
    }
}

impl Shard {
    pub const ALL: Shard = Shard { k: 0, m: 1 };
    pub fn contains(&self, i: usize) -> bool {
        i % self.m == self.k
    }
}

/// What a sweep did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SweepReport {
    /// Runs of this shard (relative directories), in order.
    pub ran: Vec<PathBuf>,
    pub skipped: Vec<PathBuf>,
}

/// Remove the files crumble wrote in `dir` (its manifest's, and its own lock and
/// temporary files), then `dir` itself. Anything else is left and reported as an error.
fn clear_run_dir(dir: &Path) -> Result<(), String> {
    let s = |e: std::io::Error| e.to_string();
    if std::fs::symlink_metadata(dir).is_err() {
        return Ok(());
    }
    let foreign = crate::io::ownership::foreign_entries(dir, None).map_err(s)?;
    if !foreign.is_empty() {
        let names: Vec<String> = foreign
            .iter()
            .map(|p| p.strip_prefix(dir).unwrap_or(p).display().to_string())
            .collect();
        return Err(format!(
            "{} is an unfinished run holding files crumble did not write ({}); move them away and rerun",
            dir.display(),
            names.join(", ")
        ));
    }
    for f in crate::io::ownership::own_files(dir).map_err(s)? {
        crate::io::ownership::remove_own_file(&dir.join(f)).map_err(s)?;
    }
    for e in std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))? {
        let e = e.map_err(|e| format!("{}: {e}", dir.display()))?;
        let name = e.file_name().to_string_lossy().into_owned();
        if crate::io::ownership::is_own_name(&name) && e.file_type().is_ok_and(|t| t.is_file()) {
            std::fs::remove_file(e.path())
                .map_err(|err| format!("{}: {err}", e.path().display()))?;
        }
    }
    std::fs::remove_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))
}

/// How a run of a sweep started.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Began {
    /// From generation 0.
    Fresh,
    /// From the checkpoint its `.partial` folder held, after this generation.
    Resumed(u32),
    /// Its `.partial` folder held the finished run (killed before the rename): renamed.
    Renamed,
}

fn run_one(spec: &RunSpec, out: &Path) -> Result<Began, String> {
    let final_dir = out.join(&spec.rel_dir);
    let parent = final_dir.parent().expect("run dir has a parent");
    crate::io::ownership::create_dir_all(parent).map_err(|e| e.to_string())?;
    let partial = parent.join(format!(
        ".{}.partial",
        final_dir.file_name().unwrap().to_string_lossy()
    ));
    // A run that finished in its `.partial` folder but was killed before the rename
    // (every file there, checked) is put in place as it is.
    clear_run_dir(&final_dir)?;
    if crate::run::checkpoint::verify_finished(&partial, &spec.scene).is_ok() {
        crate::io::ownership::before_folder(&final_dir).map_err(|e| e.to_string())?;
        std::fs::rename(&partial, &final_dir)
            .map_err(|e| format!("{}: {e}", final_dir.display()))?;
        return Ok(Began::Renamed);
    }
    // An unfinished run that left a checkpoint continues from it (the same mechanism as
    // `crumble run --resume`, byte-identical to an uninterrupted run: its tables are put
    // back to the checkpoint's generation, whatever a SIGKILL left after it); one
    // without a checkpoint starts again.
    let checkpoint = crate::run::checkpoint::Checkpoint::read_for(&partial, &spec.scene)
        .map_err(|e| format!("{}: {e}", spec.rel_dir.display()))?;
    let began = match &checkpoint {
        Some(c) => Began::Resumed(c.generation),
        None => {
            clear_run_dir(&partial)?;
            Began::Fresh
        }
    };
    let opts = crate::run::checkpoint::RunOptions {
        quiet: true,
        resume: checkpoint.is_some(),
        ..Default::default()
    };
    drop(checkpoint);
    crate::run::run_with(&spec.scene, &[], &partial, opts)
        .map_err(|e| format!("{}: {e}", spec.rel_dir.display()))?;
    crate::io::ownership::before_folder(&final_dir).map_err(|e| e.to_string())?;
    std::fs::rename(&partial, &final_dir).map_err(|e| format!("{}: {e}", final_dir.display()))?;
    Ok(began)
}

/// Is the run finished: every file it must have in its directory
/// ([`crate::run::checkpoint::verify_finished`]), not only a `summary.json`?
pub fn is_finished(out: &Path, spec: &RunSpec) -> bool {
    crate::run::checkpoint::verify_finished(&out.join(&spec.rel_dir), &spec.scene).is_ok()
}

/// Does the run's directory hold a finished run, of whatever scene its `scene.ron`
/// records (every file of that run there)?
pub fn holds_finished_run(out: &Path, spec: &RunSpec) -> bool {
    let dir = out.join(&spec.rel_dir);
    crate::run::checkpoint::recorded_scene(&dir)
        .is_some_and(|s| crate::run::checkpoint::verify_finished(&dir, &s).is_ok())
}

/// How many times a shard writes `sweep.ron` again when another shard removed its
/// temporary file before the rename: each shard removes temporaries once, at its start, so
/// this bounds the shards starting within the same few milliseconds, not the array's size.
const SWEEP_RON_ATTEMPTS: usize = 1000;

/// Remove what a sweep killed while it wrote `MODEL/sweep.ron` left in `model_dir`, then
/// write it. The shards of a job array start together and share `model_dir` without a lock
/// that would make one wait for another (a shard frozen by SIGSTOP or `scontrol suspend`
/// would hold the others): one shard's removal may take another's temporary file, live, so
/// a file already gone is no error, and a write whose temporary file was taken before its
/// rename is made again (else the tasks of an array started at once fail with
/// `sweep.ron: No such file or directory`).
fn write_sweep_ron(model_dir: &Path, text: &str) -> Result<(), String> {
    crate::run::checkpoint::remove_temporaries_left(model_dir).map_err(|e| e.to_string())?;
    let path = model_dir.join("sweep.ron");
    // Already there as it would be written (a rerun, or the sweep file given is this very
    // copy, an input never replaced): left as it is.
    if std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_file())
        && crate::io::input::read(&path).is_ok_and(|b| b == text.as_bytes())
    {
        return Ok(());
    }
    let mut attempt = 0;
    loop {
        attempt += 1;
        match crate::io::output::write_atomic(&path, text.as_bytes()) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound && attempt < SWEEP_RON_ATTEMPTS => {
                continue
            }
            r => return r.map_err(|e| e.to_string()),
        }
    }
}

/// Run the runs of `shard` that are not finished, `jobs` at a time. `text` is the sweep
/// file's text, copied to `DIR/<model>/sweep.ron` for the analysis.
pub fn run_sweep(
    sweep: &SweepFile,
    text: &str,
    out: &Path,
    jobs: usize,
    shard: Shard,
    quiet: bool,
) -> Result<SweepReport, String> {
    let runs = sweep.runs().map_err(|e| e.to_string())?;
    // The sweep directory is this sweep's for its whole duration (two sweeps on it would
    // clear and rename each other's run folders); each run
    // also locks its own run directory. The shards of a sweep (a job array) share it,
    // each shard locking its own slice; an unsharded sweep has it alone.
    let _owner = if shard.m > 1 {
        let slice = format!(
            ".crumble-sweep-{}-shard-{}-of-{}.lock",
            model_name(&sweep.base),
            shard.k,
            shard.m
        );
        vec![
            crate::io::lock::lock_dir_shared(out)?,
            crate::io::lock::lock_file(out, &slice, false)?,
        ]
    } else {
        vec![crate::io::lock::lock_dir(out)?]
    };
    let model_dir = out.join(model_name(&sweep.base));
    // What the sweep writes, `MODEL/`, is crumble's by its manifests: refused when it holds
    // files crumble did not write (unless --force, which keeps them). The rest of the
    // directory (the analysis, the user's notes) is not the sweep's to look at.
    let model = model_name(&sweep.base).to_string();
    let force = crate::io::ownership::force();
    crate::io::ownership::claim(out, &[format!("{model}/")], Some(&[model]), force)?;
    // Every name the sweep makes in the folders its shards share (`MODEL/`, each
    // `mesh_<l>/`) is recorded at once, the whole sweep's, by every shard: a manifest one
    // shard rewrites from a stale reading still holds the others' names.
    let mut shared: std::collections::BTreeMap<PathBuf, Vec<String>> = Default::default();
    // (Its `sweep.ron` given as the sweep file is an input: left as it is, not claimed.)
    let ron = (!crate::io::ownership::is_input(&model_dir.join("sweep.ron")))
        .then(|| "sweep.ron".to_string());
    shared.insert(model_dir.clone(), ron.into_iter().collect());
    for r in &runs {
        let run_dir = out.join(&r.rel_dir);
        let (Some(parent), Some(name)) = (run_dir.parent(), run_dir.file_name()) else {
            continue;
        };
        let name = name.to_string_lossy();
        let names = shared.entry(parent.to_path_buf()).or_default();
        names.push(format!("{name}/"));
        names.push(format!(".{name}.partial/"));
        if let (Some(grand), Some(mesh)) = (parent.parent(), parent.file_name()) {
            shared
                .entry(grand.to_path_buf())
                .or_default()
                .push(format!("{}/", mesh.to_string_lossy()));
        }
    }
    for (dir, mut names) in shared {
        names.sort();
        names.dedup();
        let scope: Vec<String> = names
            .iter()
            .map(|n| n.trim_end_matches('/').to_string())
            .collect();
        crate::io::ownership::claim(&dir, &names, Some(&scope), force)?;
    }
    write_sweep_ron(&model_dir, text)?;
    let mine: Vec<&RunSpec> = runs
        .iter()
        .enumerate()
        .filter(|(i, _)| shard.contains(*i))
        .map(|(_, r)| r)
        .collect();
    let mut report = SweepReport::default();
    let mut todo = Vec::new();
    for r in mine {
        if is_finished(out, r) {
            report.skipped.push(r.rel_dir.clone());
        } else if holds_finished_run(out, r) {
            // Never removed to be redone, never mixed in.
            return Err(format!(
                "{} is a finished run of another scene than this sweep's; move it away (or give another --out) and rerun",
                out.join(&r.rel_dir).display()
            ));
        } else {
            todo.push(r);
        }
    }
    // Longest runs first, so that the last job to finish is a short one.
    let cost = |r: &RunSpec| -> f64 {
        let n = match &r.scene {
            Scene::OffLattice(s) => s.discs.unwrap_or(0) as f64,
            Scene::Lattice(s) => s.particles as f64 / 100.0,
        };
        n * r.generations as f64
    };
    todo.sort_by(|a, b| cost(b).total_cmp(&cost(a)));
    if !quiet {
        eprintln!(
            "sweep {}: {} runs in shard {}/{}, {} finished already, {} to run, {} at a time",
            model_name(&sweep.base),
            report.skipped.len() + todo.len(),
            shard.k,
            shard.m,
            report.skipped.len(),
            todo.len(),
            jobs.max(1)
        );
    }
    let next = AtomicUsize::new(0);
    let errors = Mutex::new(Vec::<String>::new());
    let done = Mutex::new(Vec::<PathBuf>::new());
    let t0 = Instant::now();
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1).min(todo.len().max(1)) {
            scope.spawn(|| loop {
                if !errors.lock().unwrap().is_empty() {
                    return;
                }
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(r) = todo.get(i) else { return };
                let t = Instant::now();
                match run_one(r, out) {
                    Ok(began) => {
                        let mut d = done.lock().unwrap();
                        d.push(r.rel_dir.clone());
                        if !quiet {
                            let how = match began {
                                Began::Fresh => String::new(),
                                Began::Resumed(g) => {
                                    format!(", resumed from its checkpoint after generation {g}")
                                }
                                Began::Renamed => ", found finished in its .partial folder".into(),
                            };
                            eprintln!(
                                "[{}/{}] {} ({} generations{how}) in {:.1} s ({:.0} s since start)",
                                d.len(),
                                todo.len(),
                                r.rel_dir.display(),
                                r.generations,
                                t.elapsed().as_secs_f64(),
                                t0.elapsed().as_secs_f64()
                            );
                        }
                    }
                    Err(e) => errors.lock().unwrap().push(e),
                }
            });
        }
    });
    let errors = errors.into_inner().unwrap();
    if !errors.is_empty() {
        return Err(errors.join("\n"));
    }
    let mut ran = done.into_inner().unwrap();
    ran.sort();
    report.ran = ran;
    Ok(report)
}
