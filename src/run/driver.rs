//! The one run loop of `crumble run`, for both models: admit the scene, own or resume the
//! run directory, build generation 0 (or take the checkpoint's state), then for every
//! generation build it, record it and checkpoint when due or on SIGINT/SIGTERM, and finish
//! with `summary.json` (one schema: the model's own fields, and a `timing` object that
//! holds every reading of the clock and the machine). A model plugs in through [`Model`].

use crate::io::output::Progress;
use crate::run::checkpoint::{self, Checkpoints, ModelState, RunOptions, Start};
use crate::run::dir::RunDir;
use crate::scene::Scene;
use std::error::Error;
use std::path::Path;
use std::time::Instant;

/// A model as the run loop drives it. Generation `g` of a run is built from generation
/// `g − 1` by [`Model::advance`]; everything a model writes for a generation (a row of
/// `generations.csv`, its fragment masses, snapshots) it writes there, or for generation
/// 0 in [`Model::fresh`].
pub trait Model: Sized {
    /// The scene's name of the model (`summary.json` `model`, the checkpoint's label).
    const NAME: &'static str;
    /// The columns of `generations.csv`.
    const COLUMNS: &'static [&'static str];

    /// Generation 0 of a fresh run, recorded in `dir`.
    fn fresh(scene: &Scene, dir: &mut RunDir, quiet: bool) -> Result<Self, Box<dyn Error>>;
    /// The state a checkpoint of `generation` holds.
    fn resume(scene: &Scene, generation: u32, state: ModelState) -> Result<Self, Box<dyn Error>>;
    /// The progress bar of generations `from + 1 ..= last`.
    fn progress(&self, scene: &Scene, from: u32, quiet: bool) -> Progress;
    /// Build generation `g` from the current one and record it in `dir`.
    fn advance(
        &mut self,
        g: u32,
        dir: &mut RunDir,
        progress: &mut Progress,
    ) -> Result<(), Box<dyn Error>>;
    /// The whole state, for a checkpoint.
    fn state(&self) -> ModelState;
    /// The model's fields of `summary.json` (without `status`, `model` and `timing`) and
    /// its own entries of the `timing` object, after the last generation.
    fn summary(
        &self,
    ) -> (
        serde_json::Value,
        serde_json::Map<String, serde_json::Value>,
    );
}

/// `crumble run` of `scene` into `out` by model `M`, with the run directory options
/// (`--force`, `--resume`).
pub fn run_model<M: Model>(
    scene: &Scene,
    overrides: &[String],
    out: &Path,
    opts: RunOptions,
) -> Result<(), Box<dyn Error>> {
    let quiet = opts.quiet;
    let t_run = Instant::now();
    // The CPU clocks at the start: the run's CPU time is what they advance by (this
    // process's part of it, like the wall time, when the run was resumed).
    let cpu_process0 = crate::io::output::process_cpu_seconds();
    let cpu_thread0 = crate::io::output::thread_cpu_seconds();
    // Whatever the caller checked: nothing is allocated or written for a scene that
    // does not fit the memory or whose output does not fit the disk (either would abort
    // or fill the filesystem part-way through, with files written).
    crate::run::prepare::check_runnable_into(scene, rayon::current_num_threads(), out)?;
    // The directory is this process's until it ends (two runs into one directory would mix
    // or delete each other's files): a second run into it is
    // refused before it looks at, removes or writes anything. A path that is not a
    // directory, or a resume of nothing, is left to `start` to refuse.
    let _owner = if out.is_dir() || (!out.exists() && !opts.resume) {
        Some(crate::io::lock::lock_dir(out)?)
    } else {
        None
    };
    // Then it is taken with every name the run writes: refused when it holds files crumble
    // did not write (unless --force, which keeps them), or when one of those names is
    // taken by such a file or by an input of the run.
    if _owner.is_some() {
        let force = opts.force || crate::io::ownership::force();
        crate::io::ownership::claim(out, &checkpoint::run_writes(scene), None, force)?;
    }
    let Some(begin) = checkpoint::start(out, scene, opts)? else {
        return Ok(());
    };
    let (mut dir, mut model, start) = match begin {
        Start::Resume(c) => {
            let (dir, generation, state) = c.resume(out, quiet)?;
            (dir, M::resume(scene, generation, state)?, generation)
        }
        Start::Fresh => {
            let mut dir = RunDir::create(out, scene, overrides, M::COLUMNS, quiet)?;
            let model = M::fresh(scene, &mut dir, quiet)?;
            (dir, model, 0)
        }
    };
    let mut checkpoints = Checkpoints::new(scene, out, M::NAME, start);
    let mut progress = model.progress(scene, start, quiet);
    for g in start..=scene.generations() {
        if g > start {
            model.advance(g, &mut dir, &mut progress)?;
        }
        checkpoints.after_generation(g, &dir, || model.state())?;
    }
    progress.finish();
    let (fields, own_timing) = model.summary();
    let mut summary = serde_json::json!({ "status": "finished", "model": M::NAME });
    if let (Some(s), serde_json::Value::Object(f)) = (summary.as_object_mut(), fields) {
        s.extend(f);
    }
    let mut timing = serde_json::Map::new();
    timing.insert("wall_seconds".into(), t_run.elapsed().as_secs_f64().into());
    // CPU time: every thread of the process (a `crumble run`'s own cost; in a sweep its
    // runs share the process, and this counts the others running at the same time), and
    // the thread that drove the run (its own cost without its parallel parts, which run on
    // rayon's worker threads: the cut into fragments, the lattice's searches, the
    // speculative settling's lanes).
    timing.insert(
        "cpu_seconds_process".into(),
        (crate::io::output::process_cpu_seconds() - cpu_process0).into(),
    );
    timing.insert(
        "cpu_seconds_thread".into(),
        (crate::io::output::thread_cpu_seconds() - cpu_thread0).into(),
    );
    timing.insert("threads".into(), rayon::current_num_threads().into());
    timing.insert(
        "peak_rss_bytes".into(),
        crate::io::output::peak_rss_bytes().into(),
    );
    timing.extend(own_timing);
    summary["timing"] = serde_json::Value::Object(timing);
    dir.write_summary(&summary)?;
    checkpoint::remove(out)?;
    // Fragments a cap left unsettled make every number of the run suspect: said even
    // under --quiet, with the counts of summary.json.
    if let Some(u) = summary["unsettled"].as_array().filter(|u| !u.is_empty()) {
        let words: Vec<&str> = u.iter().filter_map(|w| w.as_str()).collect();
        crate::io::output::say(&format!(
            "warning: {}: fragments left unsettled over the run: {}; raise the cap or see summary.json",
            out.display(),
            words.join(", ")
        ));
    }
    Ok(())
}
