//! The `crumble` command line: `crumble run [SCENE]`, `crumble check SCENE`, `crumble bench`.

use clap::{Parser, Subcommand, ValueEnum};
use crumble::scene::Scene;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "crumble",
    version,
    about = "Cohesive powders under repeated fragmentation and reagglomeration"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene (the embedded default scene when SCENE is left out) into a run directory.
    Run {
        /// A RON scene file.
        scene: Option<PathBuf>,
        /// The run directory (default: runs/<scene name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a scene field, as key=value (value in RON), e.g. --set discs=100000.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        /// Worker threads (default: all cores). Results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// No progress output.
        #[arg(long)]
        quiet: bool,
    },
    /// Check a scene file and print it resolved, with every default filled in.
    Check {
        scene: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
    },
    /// Speed and memory benchmark of a model; prints a Markdown report.
    Bench {
        #[arg(value_enum)]
        model: BenchModel,
        /// Small sizes only (a minute), for a smoke test of the benchmark itself.
        #[arg(long)]
        quick: bool,
        /// Also write the report to this file (atomically).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Settle each fragment of one generation of a kinematic run by every settling method
    /// (the kinematic rule, rigid-body dynamics) from the same release onto the same
    /// deposit; writes compare.csv, compare.md and equilibrium.md (needs `--features dynamics`).
    Compare {
        /// An off-lattice RON scene file (its settling field is ignored: the kinematic run).
        scene: PathBuf,
        /// The generation whose fragments are compared (>= 1).
        #[arg(long)]
        generation: u32,
        #[arg(long)]
        out: PathBuf,
        /// Also write the equilibrium table here (e.g. results/equilibrium.md).
        #[arg(long)]
        equilibrium_out: Option<PathBuf>,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        #[arg(long)]
        quiet: bool,
    },
    /// The speed-accuracy chart of the settling methods and the emergent comparison of
    /// kinematic and dynamics runs: writes speed_accuracy.{csv,svg,png,md} and
    /// emergent_dynamics.md into OUT (needs `--features dynamics`).
    SpeedAccuracy {
        #[arg(long, default_value = "results")]
        out: PathBuf,
        /// Smaller scenes (a smoke test of the command itself).
        #[arg(long)]
        quick: bool,
        #[arg(long)]
        quiet: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum BenchModel {
    OffLattice,
    Lattice,
}

fn load(scene: Option<&PathBuf>, overrides: &[String]) -> Result<Scene, String> {
    let mut s = match scene {
        Some(p) => Scene::load(p).map_err(|e| e.to_string())?,
        None => Scene::default_scene(),
    };
    for o in overrides {
        s.set(o).map_err(|e| e.to_string())?;
    }
    if let Scene::OffLattice(o) = &s {
        if overrides
            .iter()
            .any(|o| o.trim_start().starts_with("initial"))
        {
            // A packing file named by an override (relative to the working directory) is
            // read and checked here, as Scene::load does for one named in the file.
            o.given_discs().map_err(|e| e.to_string())?;
        }
    }
    Ok(s)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let command = cli.command.unwrap_or(Command::Run {
        scene: None,
        out: None,
        overrides: Vec::new(),
        threads: None,
        quiet: false,
    });
    let result: Result<(), String> = match command {
        Command::Run {
            scene,
            out,
            overrides,
            threads,
            quiet,
        } => (|| {
            if let Some(n) = threads {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n.max(1))
                    .build_global()
                    .map_err(|e| e.to_string())?;
            }
            let s = load(scene.as_ref(), &overrides)?;
            let name = scene
                .as_ref()
                .and_then(|p| p.file_stem())
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "default".into());
            let out = out.unwrap_or_else(|| PathBuf::from("runs").join(name));
            match &s {
                Scene::OffLattice(_) => {
                    crumble::offlattice::cycles::run(&s, &overrides, &out, quiet)
                }
                Scene::Lattice(_) => crumble::lattice::run(&s, &overrides, &out, quiet),
            }
            .map_err(|e| e.to_string())?;
            if !quiet {
                eprintln!("run directory: {}", out.display());
            }
            Ok(())
        })(),
        Command::Check { scene, overrides } => {
            load(Some(&scene), &overrides).map(|s| println!("{}", s.to_ron()))
        }
        Command::Bench { model, quick, out } => {
            let report = match model {
                BenchModel::OffLattice => crumble::offlattice::bench::offlattice(quick),
                BenchModel::Lattice => crumble::lattice::bench(quick),
            };
            print!("{report}");
            match out {
                Some(p) => {
                    crumble::output::write_atomic(&p, report.as_bytes()).map_err(|e| e.to_string())
                }
                None => Ok(()),
            }
        }
        Command::Compare {
            scene,
            generation,
            out,
            equilibrium_out,
            overrides,
            quiet,
        } => (|| {
            let s = load(Some(&scene), &overrides)?;
            let Scene::OffLattice(o) = &s else {
                return Err("compare takes an off-lattice scene".to_string());
            };
            let mut command = format!(
                "crumble compare {} --generation {generation} --out {}",
                scene.display(),
                out.display()
            );
            if let Some(p) = &equilibrium_out {
                command += &format!(" --equilibrium-out {}", p.display());
            }
            for o in &overrides {
                command += &format!(" --set {o}");
            }
            crumble::offlattice::compare::run(
                o,
                generation,
                &out,
                equilibrium_out.as_deref(),
                &command,
                quiet,
            )
        })(),
        Command::SpeedAccuracy { out, quick, quiet } => {
            crumble::offlattice::speed_accuracy::run(&out, quick, quiet)
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("crumble: {e}");
            ExitCode::FAILURE
        }
    }
}
