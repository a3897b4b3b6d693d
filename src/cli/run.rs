//! `crumble run`: run a scene (the embedded default scene when none is given) into a run
//! directory, or resume an interrupted run from its checkpoint.

use super::{install_signals, load};
use crumble::io::output::say;
use crumble::run::checkpoint::RunDirError;
use std::path::PathBuf;

/// Run a scene (the embedded default scene when SCENE is left out) into a run directory.
#[derive(clap::Args, Default)]
pub struct Args {
    /// A RON scene file.
    scene: Option<PathBuf>,
    /// The run directory (default: runs/<scene name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override a scene field, as key=value (value in RON), e.g. --set discs=100000.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    overrides: Vec<String>,
    /// Worker threads, >= 1 (default: all cores). Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    threads: Option<u16>,
    /// Settle the cycles' fragments of the kinematic methods (Kinematic, Rolling,
    /// QuasiStatic) speculatively on every thread: the default (kept so scripts may ask
    /// for it). The output is the same byte for byte either way.
    #[arg(long, conflicts_with = "no_lanes")]
    lanes: bool,
    /// Settle the cycles' fragments one after the other (large fragments' searches still
    /// split over the threads), without the lanes' replica of the deposit per extra
    /// thread: the same output, less memory, and on the machine of
    /// results/parallel_scaling.md slower.
    #[arg(long)]
    no_lanes: bool,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
    /// Replace a different run found in --out (removes the files crumble wrote there, as its
    /// manifest lists them, nothing else), and write into an --out holding files crumble
    /// did not write (they are kept, never replaced or removed).
    #[arg(long, conflicts_with = "resume")]
    force: bool,
    /// Continue the interrupted run in DIR from its checkpoint (its scene.ron, unless
    /// a SCENE or --set is given, which must then resolve to the same scene).
    #[arg(long, value_name = "DIR")]
    resume: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<(), String> {
    let Args {
        scene,
        out,
        overrides,
        threads,
        lanes: _,
        no_lanes,
        quiet,
        force,
        resume,
    } = args;
    crumble::io::ownership::set_force(force);
    // Lanes by default here, where the run has the machine to itself; a sweep, which runs
    // a run per core, and the library leave them off (`SPECULATIVE_LANES`).
    crumble::offlattice::cycles::SPECULATIVE_LANES
        .store(!no_lanes, std::sync::atomic::Ordering::Relaxed);

    if let Some(n) = threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n as usize)
            .build_global()
            .map_err(|e| e.to_string())?;
    }
    let out = match (&resume, out) {
        (Some(r), Some(o)) if r != &o => {
            return Err(format!(
                "--resume {} and --out {} name different directories",
                r.display(),
                o.display()
            ))
        }
        (Some(r), _) => r.clone(),
        (None, Some(o)) => o,
        (None, None) => super::default_run_dir(scene.as_ref()),
    };
    let s = match (&resume, &scene) {
        // A resume without a scene continues the scene the directory records.
        (Some(dir), None) => {
            let recorded = dir.join("scene.ron");
            if !recorded.exists() {
                return Err(format!(
                    "nothing to resume: {} does not exist",
                    recorded.display()
                ));
            }
            load(Some(&recorded), &overrides)?
        }
        _ => load(scene.as_ref(), &overrides)?,
    };
    install_signals()?;
    let opts = crumble::run::checkpoint::RunOptions {
        quiet,
        force,
        resume: resume.is_some(),
    };
    // The run on a thread of the pool, so that a large fragment's searches split over the
    // pool (`Deposit::min_over` splits only there); its errors come back as their text and,
    // for a run directory's, their kind.
    let done = rayon::scope(|_| {
        crumble::run::run_with(&s, &overrides, &out, opts)
            .map_err(|e| (e.to_string(), e.downcast_ref::<RunDirError>().cloned()))
    });
    // A run stopped by a signal exits 128 + its number (in `main`, as every command).
    done.map_err(|(e, kind)| match kind {
        // Nothing was given but the directory: its own scene.ron was edited.
        Some(RunDirError::SceneChanged { dir }) if scene.is_none() && overrides.is_empty() => {
            format!(
                "cannot resume {}: {} no longer matches its checkpoint {} (edited since the run stopped?); restore it, or start a new run",
                dir.display(),
                dir.join("scene.ron").display(),
                dir.join(crumble::run::checkpoint::FILE).display()
            )
        }
        _ => e,
    })?;
    if !quiet {
        say(&format!("run directory: {}", out.display()));
    }
    Ok(())
}
