//! Running a sweep: its shard, its locks and the outputs it claims, the runs still to do
//! (longest first) and the threads that run them, each run resumed from its checkpoint or
//! begun afresh in its `.partial` folder and renamed into place when finished.

use super::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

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
    let _owner = lock_sweep(sweep, out, shard)?;
    claim_outputs(sweep, text, out, &runs)?;
    let mut report = SweepReport::default();
    let todo = plan(&runs, out, shard, &mut report)?;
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
    report.ran = run_all(&todo, out, jobs, quiet)?;
    Ok(report)
}

/// The sweep directory is this sweep's for its whole duration (two sweeps on it would
/// clear and rename each other's run folders); each run also locks its own run directory.
/// The shards of a sweep (a job array) share it, each shard locking its own slice; an
/// unsharded sweep has it alone.
fn lock_sweep(
    sweep: &SweepFile,
    out: &Path,
    shard: Shard,
) -> Result<Vec<crate::io::lock::DirLock>, String> {
    Ok(if shard.m > 1 {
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
    })
}

/// Claims what the sweep writes and writes its `sweep.ron` (`text`).
fn claim_outputs(
    sweep: &SweepFile,
    text: &str,
    out: &Path,
    runs: &[RunSpec],
) -> Result<(), String> {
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
    for r in runs {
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
    Ok(())
}

/// This shard's runs: the finished ones skipped (in `report`), the others returned
/// longest first; a finished run of another scene in a run's place is an error.
fn plan<'a>(
    runs: &'a [RunSpec],
    out: &Path,
    shard: Shard,
    report: &mut SweepReport,
) -> Result<Vec<&'a RunSpec>, String> {
    let mine: Vec<&RunSpec> = runs
        .iter()
        .enumerate()
        .filter(|(i, _)| shard.contains(*i))
        .map(|(_, r)| r)
        .collect();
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
    Ok(todo)
}

/// Runs `todo` on `jobs` threads, each taking the next run; the first error stops every
/// thread at its next run. The run folders done, sorted.
fn run_all(
    todo: &[&RunSpec],
    out: &Path,
    jobs: usize,
    quiet: bool,
) -> Result<Vec<PathBuf>, String> {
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
                let Some(&r) = todo.get(i) else { return };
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
    Ok(ran)
}
