//! Checkpoints, resume, and who owns a run directory.
//!
//! # Checkpoint (`checkpoint.bin` in the run directory)
//! The state after a finished generation g, lossless: every f64 as its bits. The random
//! streams need no state: generation g draws from stream g of the seed
//! ([`crate::core::rng::Rng::new`]), so the generation number determines them. Written
//! atomically (temporary file, then rename) every `output.checkpoint_every` generations,
//! or, when that is left out, after the first generation that ends at least
//! [`DEFAULT_CHECKPOINT_SECONDS`] after the last checkpoint; and always on SIGINT/SIGTERM;
//! never after the generation a run started from (it holds nothing new) nor after the
//! last. Both models' run loops share that rule and the stop on a signal ([`Checkpoints`]),
//! each supplying only its state ([`ModelState`]).
//! A finished run removes it (its `summary.json` says `"status": "finished"`).
//!
//! Layout, integers and f64 bits little-endian, strings as u64 length + UTF-8:
//! `CRUMBCKP`, format u32, crumble version (string), scene hash u64 (FNV-1a of the
//! resolved scene's RON), resolved scene (string), generation u32, `generations.csv` and
//! `fragment_masses.csv` as written so far (strings), the model's state
//! ([`crate::run::state`]; off-lattice: rmax, bond gap, the discs `x, y, r` in deposit
//! order and the fragment id of each, the rows of `generations.csv` as their observable
//! table keeps them, [`crate::run::observables`]; lattice: the bitset, the column heights,
//! the last cut's figures, the bulk densities so far, the generation seconds), and an
//! FNV-1a checksum of all that precedes it. This file holds the container only (the
//! fields up to the state, the checksum, the atomic write, the refusals); the encoding is
//! [`crate::run::codec`]'s.
//!
//! `crumble run --resume DIR` reads it, refuses it when the scene or the crumble version
//! differ, and continues to the scene's last generation; every file then is byte-identical
//! to an uninterrupted run's (the timing fields aside: the `seconds` column, and the
//! timing values of `summary.json`).
//!
//! # The run directory
//! The run directory is crumble's by its manifest ([`crate::io::ownership`]): a run takes it
//! with the names it will write ([`run_writes`]), so that a directory holding a file
//! crumble did not write is refused unless `--force` (the file is then kept, and a file
//! in the way of one the run writes, such as a `scene.ron` crumble did not write, is
//! refused even so), and an input of the run (its packing file) is never among what it
//! overwrites. A directory holding another run (a `scene.ron` written by crumble for a
//! different scene, or crumble's result files without it) is refused unless `--force`,
//! which removes the files the manifest lists and nothing else, or `--resume`.

use crate::io::output::{say, with_path, write_atomic};
use crate::run::codec::{Reader, Writer};
use crate::run::dir::RunDir;
use crate::run::signals;
use crate::scene::Scene;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

pub use crate::run::state::ModelState;

pub const FILE: &str = "checkpoint.bin";
const MAGIC: &[u8; 8] = b"CRUMBCKP";
/// Raised whenever a checkpoint of an earlier build would resume into outputs that an
/// uninterrupted run of this build does not give (a changed cut or default of a model),
/// or would not read back (a changed layout, such as a new stored column of an observable
/// table): such a checkpoint is refused by name rather than resumed into a run of two
/// rules or misread.
const FORMAT: u32 = 2;

/// Wall time between checkpoints when the scene does not set `output.checkpoint_every`.
pub const DEFAULT_CHECKPOINT_SECONDS: u64 = 60;

/// The first line of a `scene.ron` crumble writes.
pub const SCENE_HEADER: &str = "// Resolved scene written by crumble";

/// Files every run writes, whatever its scene.
pub const RUN_FILES: &[&str] = &[
    "scene.ron",
    "generations.csv",
    "fragment_masses.csv",
    "summary.json",
    FILE,
];

/// How `crumble run` treats the run directory.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunOptions {
    pub quiet: bool,
    /// Replace a different run found in the directory (its files only).
    pub force: bool,
    /// Continue the run the directory holds from its checkpoint.
    pub resume: bool,
}

impl RunOptions {
    /// A run that neither replaces another run nor resumes one.
    pub fn plain(quiet: bool) -> RunOptions {
        RunOptions {
            quiet,
            ..Default::default()
        }
    }
}

/// Why a checkpoint or a run directory cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub enum RunDirError {
    /// `--out` holds a different run.
    OtherRun(String),
    /// The checkpoint is of another scene.
    SceneChanged { dir: PathBuf },
    /// The checkpoint was written by another crumble version.
    Version { dir: PathBuf, found: String },
    /// The checkpoint file is damaged or not a checkpoint.
    Corrupt { path: PathBuf, why: String },
    /// Nothing to resume.
    NothingToResume(String),
}

impl std::fmt::Display for RunDirError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunDirError::OtherRun(m) => write!(f, "run directory: {m}"),
            RunDirError::SceneChanged { dir } => write!(
                f,
                "cannot resume {}: its checkpoint is of another scene (the scene and overrides given differ from {}/scene.ron); resume without a scene or --set, or start a new run",
                dir.display(),
                dir.display()
            ),
            RunDirError::Version { dir, found } => write!(
                f,
                "cannot resume {}: its checkpoint was written by crumble {found}, this is crumble {}; rerun with --force to start over",
                dir.display(),
                env!("CARGO_PKG_VERSION")
            ),
            RunDirError::Corrupt { path, why } => {
                write!(f, "checkpoint {}: {why}", path.display())
            }
            RunDirError::NothingToResume(m) => write!(f, "nothing to resume: {m}"),
        }
    }
}

impl std::error::Error for RunDirError {}

/// FNV-1a, 64 bits: a stable hash (no dependence on the std hasher's seed or release).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

pub fn scene_hash(scene: &Scene) -> u64 {
    fnv1a(scene.to_ron().as_bytes())
}

/// When to write a checkpoint.
pub struct Checkpointer {
    every: Option<u32>,
    last: Instant,
}

impl Checkpointer {
    pub fn new(every: Option<u32>) -> Self {
        Checkpointer {
            every: every.filter(|&k| k > 0),
            last: Instant::now(),
        }
    }

    /// Is a checkpoint due after generation `g`? (Resets the clock when it is.)
    pub fn due(&mut self, g: u32) -> bool {
        let due = match self.every {
            Some(k) => g.is_multiple_of(k),
            None => self.last.elapsed() >= Duration::from_secs(DEFAULT_CHECKPOINT_SECONDS),
        };
        if due {
            self.last = Instant::now();
        }
        due
    }
}

/// The checkpoints of a run, generation by generation: when one is written, and what a
/// SIGINT/SIGTERM does (a checkpoint, `summary.json` saying `"interrupted"`, the stop).
/// Each model supplies only its state ([`ModelState`]).
pub struct Checkpoints<'a> {
    scene: &'a Scene,
    out: &'a Path,
    /// The `model` of an interrupted run's `summary.json`.
    model: &'static str,
    /// The generation the run started from (0, or the checkpoint's): nothing new to save.
    start: u32,
    due: Checkpointer,
}

impl<'a> Checkpoints<'a> {
    /// For a run of `scene` into `out` from generation `start`.
    pub fn new(scene: &'a Scene, out: &'a Path, model: &'static str, start: u32) -> Self {
        Checkpoints {
            scene,
            out,
            model,
            start,
            due: Checkpointer::new(scene.output().checkpoint_every),
        }
    }

    /// After generation `g`, recorded in `dir`: write a checkpoint of `state()` when one
    /// is due ([`Checkpointer`]; never at the generation the run started from) or a
    /// SIGINT/SIGTERM came, and on the signal write the interrupted `summary.json` and
    /// return the stop ([`signals::Interrupted`]) as the error. Nothing after the last
    /// generation: the run finishes there.
    pub fn after_generation(
        &mut self,
        g: u32,
        dir: &RunDir,
        state: impl FnOnce() -> ModelState,
    ) -> Result<(), Box<dyn std::error::Error>> {
        let last = self.scene.generations();
        if g >= last {
            return Ok(());
        }
        let signal = signals::interrupted();
        if signal.is_some() || (g > self.start && self.due.due(g)) {
            Checkpoint::new(self.scene, g, dir, state()).write(self.out)?;
        }
        let Some(signal) = signal else {
            return Ok(());
        };
        let stop = signals::Interrupted {
            signal,
            generation: g,
            dir: self.out.to_path_buf(),
        };
        dir.write_summary(&serde_json::json!({
            "status": "interrupted",
            "model": self.model,
            "signal": stop.signal_name(),
            "generation": g,
            "generations": last,
            "resume": format!("crumble run --resume {}", self.out.display()),
        }))?;
        Err(Box::new(stop))
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    pub version: String,
    pub scene_hash: u64,
    pub scene: String,
    pub generation: u32,
    pub generations_csv: String,
    pub masses_csv: String,
    pub state: ModelState,
}

impl Checkpoint {
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer(Vec::new());
        w.0.extend_from_slice(MAGIC);
        w.u32(FORMAT);
        w.str(&self.version);
        w.u64(self.scene_hash);
        w.str(&self.scene);
        w.u32(self.generation);
        w.str(&self.generations_csv);
        w.str(&self.masses_csv);
        self.state.write(&mut w);
        let sum = fnv1a(&w.0);
        w.u64(sum);
        w.0
    }

    pub fn from_bytes(b: &[u8]) -> Result<Checkpoint, String> {
        if b.len() < 8 + 4 + 8 || &b[..8] != MAGIC {
            return Err("not a crumble checkpoint (magic CRUMBCKP)".into());
        }
        let (body, sum) = b.split_at(b.len() - 8);
        if fnv1a(body) != u64::from_le_bytes(sum.try_into().unwrap()) {
            return Err("checksum mismatch: the file is damaged".into());
        }
        let mut r = Reader::new(body, 8);
        let format = r.u32()?;
        if format != FORMAT {
            return Err(format!("checkpoint format {format}, expected {FORMAT}"));
        }
        let version = r.str()?;
        let scene_hash = r.u64()?;
        let scene = r.str()?;
        let generation = r.u32()?;
        let generations_csv = r.str()?;
        let masses_csv = r.str()?;
        let state = ModelState::read(&mut r)?;
        if r.at != body.len() {
            return Err("trailing bytes after the state".into());
        }
        Ok(Checkpoint {
            version,
            scene_hash,
            scene,
            generation,
            generations_csv,
            masses_csv,
            state,
        })
    }

    /// A checkpoint of `scene` after generation `generation`.
    pub fn new(scene: &Scene, generation: u32, dir: &RunDir, state: ModelState) -> Checkpoint {
        let text = scene.to_ron();
        Checkpoint {
            version: env!("CARGO_PKG_VERSION").to_string(),
            scene_hash: fnv1a(text.as_bytes()),
            scene: text,
            generation,
            generations_csv: dir.generations.text().to_string(),
            masses_csv: dir.masses.text().to_string(),
            state,
        }
    }

    /// Continue from this checkpoint in `out`: the run directory with its tables put back
    /// to the checkpoint's copies (rows a killed run appended after it go), the
    /// generation, and the model's state.
    pub fn resume(self, out: &Path, quiet: bool) -> std::io::Result<(RunDir, u32, ModelState)> {
        let dir = RunDir::resume(out, self.generations_csv, self.masses_csv, quiet)?;
        dir.report(&format!("resumed after generation {}", self.generation));
        Ok((dir, self.generation, self.state))
    }

    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        write_atomic(&dir.join(FILE), &self.to_bytes())
    }

    /// Read the checkpoint of `dir` for `scene`: None when there is none; refused when it
    /// is of another scene or crumble version.
    pub fn read_for(dir: &Path, scene: &Scene) -> Result<Option<Checkpoint>, RunDirError> {
        let path = dir.join(FILE);
        let bytes = match crate::io::input::read(&path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => {
                return Err(RunDirError::Corrupt {
                    path,
                    why: e.to_string(),
                })
            }
        };
        let c = Checkpoint::from_bytes(&bytes).map_err(|why| RunDirError::Corrupt {
            path: path.clone(),
            why,
        })?;
        if c.version != env!("CARGO_PKG_VERSION") {
            return Err(RunDirError::Version {
                dir: dir.to_path_buf(),
                found: c.version,
            });
        }
        if c.scene_hash != scene_hash(scene) || c.scene != scene.to_ron() {
            return Err(RunDirError::SceneChanged {
                dir: dir.to_path_buf(),
            });
        }
        if c.generation > scene.generations() {
            return Err(RunDirError::Corrupt {
                path,
                why: format!(
                    "generation {} beyond the scene's last ({})",
                    c.generation,
                    scene.generations()
                ),
            });
        }
        Ok(Some(c))
    }
}

/// The scene a run directory records (its `scene.ron`), if crumble wrote one that loads.
pub fn recorded_scene(dir: &Path) -> Option<Scene> {
    let text = crate::io::input::read_text(&dir.join("scene.ron"), "run scene").ok()?;
    if !text.starts_with(SCENE_HEADER) {
        return None;
    }
    Scene::from_recorded_ron(&text).ok()
}

/// Is the run of `scene` in `dir` finished, every file it must have there? `scene.ron`
/// recording `scene`, `generations.csv` with one whole row per generation up to the
/// last, `fragment_masses.csv`, `summary.json` saying `"status": "finished"`, the last
/// generation's snapshot, and no checkpoint left (a finished run removes it). `Err` says
/// what is missing. A sweep counts a run finished by this, never by `summary.json` alone
/// (a run killed after writing it may miss rows or its last snapshot).
pub fn verify_finished(dir: &Path, scene: &crate::scene::Scene) -> Result<(), String> {
    let file = |n: &str| dir.join(n);
    match recorded_scene(dir) {
        Some(r) if &r == scene => {}
        Some(_) => return Err("its scene.ron records another scene".into()),
        None => return Err("no scene.ron written by crumble".into()),
    }
    let summary = crate::io::input::read_to_string(file("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
    if !summary.is_some_and(|v| v["status"] == "finished") {
        return Err("no summary.json saying \"status\": \"finished\"".into());
    }
    if file(FILE).exists() {
        return Err("its checkpoint is still there".into());
    }
    let last = scene.generations();
    let table = crate::io::input::read_to_string(file("generations.csv"))
        .map_err(|_| "no generations.csv".to_string())?;
    let rows: Vec<&str> = table.lines().skip(1).collect();
    let whole = table.ends_with('\n')
        && rows.len() == last as usize + 1
        && rows
            .iter()
            .enumerate()
            .all(|(g, r)| r.split(',').next() == Some(g.to_string().as_str()));
    if !whole {
        return Err(format!(
            "generations.csv does not hold one whole row for each generation 0..={last}"
        ));
    }
    if !file("fragment_masses.csv").is_file() {
        return Err("no fragment_masses.csv".into());
    }
    let out = scene.output();
    let mut snapshot = vec![match scene {
        crate::scene::Scene::OffLattice(_) => format!("packing_{last:04}.csv"),
        crate::scene::Scene::Lattice(_) => format!("lattice_{last:04}.bin"),
    }];
    if matches!(scene, crate::scene::Scene::Lattice(_)) {
        snapshot.push(format!("boxcount_{last:04}.csv"));
    }
    if out.pictures {
        snapshot.push(match scene {
            crate::scene::Scene::OffLattice(_) => format!("packing_{last:04}.png"),
            crate::scene::Scene::Lattice(_) => format!("lattice_{last:04}.png"),
        });
    }
    if out.vtk {
        snapshot.push(match scene {
            crate::scene::Scene::OffLattice(_) => format!("packing_{last:04}.vtp"),
            crate::scene::Scene::Lattice(_) => format!("lattice_{last:04}.vtp"),
        });
    }
    match snapshot.iter().find(|n| !file(n).is_file()) {
        Some(n) => Err(format!("no {n} (the last generation's snapshot)")),
        None => Ok(()),
    }
}

/// The snapshot files a run of `scene` writes (pictures and ParaView files only when the
/// scene asks for them: a name listed is taken for crumble's).
fn snapshot_files(scene: &Scene) -> Vec<String> {
    let out = scene.output();
    let last = scene.generations();
    let (stem, data) = match scene {
        Scene::OffLattice(_) => ("packing", "csv"),
        Scene::Lattice(_) => ("lattice", "bin"),
    };
    let mut v = Vec::new();
    for g in 0..=last {
        if !out.is_snapshot(g, last) {
            continue;
        }
        v.push(format!("{stem}_{g:04}.{data}"));
        if matches!(scene, Scene::Lattice(_)) {
            v.push(format!("boxcount_{g:04}.csv"));
        }
        if out.pictures {
            v.push(format!("{stem}_{g:04}.png"));
        }
        if out.vtk {
            v.push(format!("{stem}_{g:04}.vtp"));
        }
    }
    v
}

/// Every file a run of `scene` may write in its run directory: what it takes the
/// directory with ([`crate::io::ownership::claim`]).
pub fn run_writes(scene: &Scene) -> Vec<String> {
    let mut v: Vec<String> = RUN_FILES.iter().map(|s| s.to_string()).collect();
    v.extend(snapshot_files(scene));
    v
}

/// Remove the checkpoint of a finished run.
pub fn remove(dir: &Path) -> std::io::Result<()> {
    crate::io::ownership::remove_own_file(&dir.join(FILE)).map(|_| ())
}

/// Remove crumble's temporary files left in `dir` by a killed run.
pub fn remove_temporaries(dir: &Path) -> std::io::Result<()> {
    remove_temporaries_in(dir, false)
}

/// [`remove_temporaries`] in a directory that other processes may be writing into at the
/// same time (the shards of a sweep in `MODEL/`): a temporary file gone before its removal
/// (renamed in place or removed by another) is no error.
pub fn remove_temporaries_left(dir: &Path) -> std::io::Result<()> {
    remove_temporaries_in(dir, true)
}

fn remove_temporaries_in(dir: &Path, gone_is_fine: bool) -> std::io::Result<()> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(with_path(dir, e)),
    };
    for e in entries.flatten() {
        let file = e.file_type().is_ok_and(|t| t.is_file());
        if file && crate::io::output::is_tmp_name(&e.file_name().to_string_lossy()) {
            let p = e.path();
            match std::fs::remove_file(&p) {
                Err(err) if gone_is_fine && err.kind() == std::io::ErrorKind::NotFound => {}
                r => r.map_err(|e| with_path(&p, e))?,
            }
        }
    }
    Ok(())
}

/// How a run starts in its directory.
#[derive(Debug)]
pub enum Begin {
    /// From generation 0 (the directory is ready).
    Fresh,
    /// From a checkpoint.
    Resume(Box<Checkpoint>),
    /// `--resume` of a run that has finished: nothing to do.
    Finished,
}

/// How `crumble run` starts, once a finished run is answered ([`start`]).
pub enum Start {
    /// From generation 0 (the directory is ready).
    Fresh,
    /// From a checkpoint.
    Resume(Box<Checkpoint>),
}

/// [`begin`] for `crumble run`: `None` when `--resume` finds the run finished (said on
/// stderr unless quiet), so that there is nothing to do.
pub fn start(dir: &Path, scene: &Scene, opts: RunOptions) -> Result<Option<Start>, RunDirError> {
    Ok(match begin(dir, scene, opts)? {
        Begin::Fresh => Some(Start::Fresh),
        Begin::Resume(c) => Some(Start::Resume(c)),
        Begin::Finished => {
            if !opts.quiet {
                say(&format!(
                    "{}: the run has finished; nothing to resume",
                    dir.display()
                ));
            }
            None
        }
    })
}

/// Decide how a run of `scene` in `dir` starts: a resume continues the checkpoint (refused
/// when it is of another scene or version), or starts from generation 0 when the run was
/// stopped before its first checkpoint; a fresh run gets the directory ready
/// ([`prepare_fresh`]).
pub fn begin(dir: &Path, scene: &Scene, opts: RunOptions) -> Result<Begin, RunDirError> {
    if !opts.resume {
        prepare_fresh(dir, scene, opts.force)?;
        return Ok(Begin::Fresh);
    }
    remove_temporaries(dir).map_err(|e| RunDirError::OtherRun(e.to_string()))?;
    if let Some(c) = Checkpoint::read_for(dir, scene)? {
        return Ok(Begin::Resume(Box::new(c)));
    }
    match recorded_scene(dir) {
        None => Err(RunDirError::NothingToResume(format!(
            "{} holds no run of crumble (no scene.ron written by crumble)",
            dir.display()
        ))),
        Some(r) if &r != scene => Err(RunDirError::SceneChanged {
            dir: dir.to_path_buf(),
        }),
        Some(_) => {
            let finished = crate::io::input::read_to_string(dir.join("summary.json"))
                .ok()
                .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
                .is_some_and(|v| v["status"] == "finished");
            if finished {
                Ok(Begin::Finished)
            } else {
                // Stopped before its first checkpoint: start again (same files).
                prepare_fresh(dir, scene, false)?;
                Ok(Begin::Fresh)
            }
        }
    }
}

/// Make `dir` ready for a new run of `scene` (not a resume): refuse a directory holding a
/// different run unless `force`, in which case that run's files are removed (and nothing
/// else). A rerun of the same scene is allowed (it rewrites the same files).
pub fn prepare_fresh(dir: &Path, scene: &Scene, force: bool) -> Result<(), RunDirError> {
    let io = |e: std::io::Error| RunDirError::OtherRun(e.to_string());
    if dir.exists() && !dir.is_dir() {
        return Err(RunDirError::OtherRun(format!(
            "{} exists and is not a directory",
            dir.display()
        )));
    }
    remove_temporaries(dir).map_err(io)?;
    let scene_file = dir.join("scene.ron");
    let own = crate::io::ownership::own_files(dir).map_err(io)?;
    if scene_file.exists() && !own.iter().any(|n| n == "scene.ron") {
        return Err(RunDirError::OtherRun(format!(
            "{} was not written by crumble; crumble does not overwrite it: choose another --out",
            scene_file.display()
        )));
    }
    let recorded = recorded_scene(dir);
    let found: Vec<&str> = RUN_FILES
        .iter()
        .copied()
        .filter(|f| own.iter().any(|n| n == f))
        .collect();
    if found.is_empty() {
        return Ok(());
    }
    if recorded.as_ref() == Some(scene) {
        return Ok(());
    }
    if !force {
        let what = if scene_file.exists() {
            "a run of another scene (its scene.ron differs)".to_string()
        } else {
            format!("files of an earlier run ({})", found.join(", "))
        };
        return Err(RunDirError::OtherRun(format!(
            "{} holds {what}; use --force to replace that run (removes its files only), --resume to continue it, or another --out",
            dir.display()
        )));
    }
    // --force: the files crumble wrote here (its manifest), nothing else; none of them if
    // one is the packing this run reads.
    let reads = match scene {
        Scene::OffLattice(s) => match &s.initial {
            crate::scene::InitialPacking::File(p) => std::fs::canonicalize(p).ok(),
            _ => None,
        },
        Scene::Lattice(_) => None,
    };
    for name in &own {
        let p = dir.join(name);
        if reads.is_some() && std::fs::canonicalize(&p).ok() == reads {
            return Err(RunDirError::OtherRun(format!(
                "--force would remove {}, the packing this run reads; copy it elsewhere first",
                p.display()
            )));
        }
    }
    for name in &own {
        crate::io::ownership::remove_own_file(&dir.join(name)).map_err(io)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checkpoints_round_trip_and_detect_damage() {
        let c = Checkpoint {
            version: "0.1.0".into(),
            scene_hash: 7,
            scene: "OffLattice()".into(),
            generation: 3,
            generations_csv: "a\n1\n".into(),
            masses_csv: "m\n".into(),
            state: ModelState::OffLattice {
                rmax: 1.1,
                bond_gap: 1e-9,
                discs: vec![(0.1, 1.0 / 3.0, 1e-300), (f64::MIN_POSITIVE, 2.0, 1.0)],
                body: vec![0, 1],
                rest: vec![
                    crate::offlattice::cycles::packing::RestKind::Given,
                    crate::offlattice::cycles::packing::RestKind::Hooked,
                ],
                stats: vec![],
            },
        };
        let b = c.to_bytes();
        assert_eq!(Checkpoint::from_bytes(&b).unwrap(), c);
        for i in [0, 9, 20, b.len() - 1] {
            let mut d = b.clone();
            d[i] ^= 1;
            assert!(Checkpoint::from_bytes(&d).is_err());
        }
        assert!(Checkpoint::from_bytes(&b[..b.len() - 3]).is_err());
    }

    #[test]
    fn lattice_checkpoint_round_trips_in_the_documented_layout() {
        let (width, rows) = (70u32, 3u32);
        let words_per_row = (width as usize).div_ceil(64);
        let c = Checkpoint {
            version: "0.1.0".into(),
            scene_hash: 9,
            scene: "Lattice()".into(),
            generation: 5,
            generations_csv: "g\n".into(),
            masses_csv: "m\n".into(),
            state: ModelState::Lattice {
                lattice: crate::lattice::bits::Lattice {
                    width,
                    rows,
                    words_per_row,
                    bits: vec![1, u64::MAX, 0, 1 << 63, 7, 3],
                },
                heights: (0..width).collect(),
                portions: 11,
                fragments: 13,
                mass_counts: vec![0, 4, 2],
                densities: vec![0.5, f64::MIN_POSITIVE, -0.0],
                gen_seconds: 1.25,
            },
        };
        let b = c.to_bytes();
        let back = Checkpoint::from_bytes(&b).unwrap();
        assert_eq!(back.to_bytes(), b);
        let ModelState::Lattice { densities, .. } = &back.state else {
            panic!("a lattice state");
        };
        assert!(densities[2].is_sign_negative(), "f64 bits kept: -0.0");
        // The state's bytes, laid out by hand as the format (module documentation) says:
        // tag 1, width, rows, then each sequence as its length and its items.
        let mut want = vec![1u8];
        want.extend(width.to_le_bytes());
        want.extend(rows.to_le_bytes());
        want.extend(6u64.to_le_bytes());
        for w in [1, u64::MAX, 0, 1 << 63, 7, 3u64] {
            want.extend(w.to_le_bytes());
        }
        want.extend((width as u64).to_le_bytes());
        for h in 0..width {
            want.extend(h.to_le_bytes());
        }
        want.extend(11u64.to_le_bytes());
        want.extend(13u64.to_le_bytes());
        want.extend(3u64.to_le_bytes());
        for m in [0, 4, 2u64] {
            want.extend(m.to_le_bytes());
        }
        want.extend(3u64.to_le_bytes());
        for d in [0.5, f64::MIN_POSITIVE, -0.0, 1.25f64] {
            want.extend(d.to_bits().to_le_bytes());
        }
        let body = &b[..b.len() - 8];
        assert_eq!(&body[body.len() - want.len()..], &want[..]);
    }

    #[test]
    fn checkpoint_due_every_k_generations() {
        let mut c = Checkpointer::new(Some(3));
        let due: Vec<u32> = (1..=7).filter(|&g| c.due(g)).collect();
        assert_eq!(due, vec![3, 6]);
        let mut c = Checkpointer::new(None);
        assert!(!c.due(1), "the wall-time default is not due at once");
    }
}
