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
    /// Quick off-lattice reproduction for each settling rule variant (Kinematic, Rolling):
    /// α, d_f, M/N_f, solid fraction, jammed/hanging shares, cost; writes OUT (Markdown)
    /// and OUT's .csv and .svg.
    RuleVariants {
        #[arg(long, default_value = "results/rule_variants.md")]
        out: PathBuf,
        /// Small sizes only (seconds), for a smoke test of the command.
        #[arg(long)]
        quick: bool,
        /// Meshes 20, 40, 80 in a system twice as wide (80,000 discs, width 800).
        #[arg(long, conflicts_with = "quick")]
        large: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum BenchModel {
    OffLattice,
    Lattice,
    /// The kinematic rule by closed forms and by parry2d-f64, on the same fragments.
    KinematicParry,
}

fn load(scene: Option<&PathBuf>, overrides: &[String]) -> Result<Scene, String> {
    let mut s = match scene {
        Some(p) => Scene::load(p).map_err(|e| e.to_string())?,
        None => Scene::default_scene(),
    };
    for o in overrides {
        s.set(o).map_err(|e| e.to_string())?;
    }
    if let Scene::OffLattice(o) = &mut s {
        if o.import_spec().is_some() && !overrides.is_empty() {
            // An imported packing is checked again against the overridden scene (mesh,
            // width, the import itself), and a width from its box filled in.
            o.resolve_packing().map_err(|e| e.to_string())?;
        } else if overrides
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
            load(Some(&scene), &overrides).and_then(|s| {
                println!("{}", s.to_ron());
                // The load report of an imported (File or Import) packing.
                if let Scene::OffLattice(o) = &s {
                    if let Some(l) = o.imported_packing().map_err(|e| e.to_string())? {
                        println!("\n{}", crumble::import::LoadReport::of(&l));
                    }
                }
                Ok(())
            })
        }
        Command::Bench { model, quick, out } => {
            let report = match model {
                BenchModel::OffLattice => crumble::offlattice::bench::offlattice(quick),
                BenchModel::Lattice => crumble::lattice::bench(quick),
                BenchModel::KinematicParry => {
                    crumble::offlattice::bench_kinematic_parry::kinematic_parry(quick)
                }
            };
            print!("{report}");
            match out {
                Some(p) => {
                    crumble::output::write_atomic(&p, report.as_bytes()).map_err(|e| e.to_string())
                }
                None => Ok(()),
            }
        }
        Command::RuleVariants { out, quick, large } => {
            let plan = if quick {
                crumble::offlattice::rule_variants::Plan::quick()
            } else if large {
                crumble::offlattice::rule_variants::Plan::large()
            } else {
                crumble::offlattice::rule_variants::Plan::full()
            };
            let command = format!(
                "crumble rule-variants --out {}{}",
                out.display(),
                if quick {
                    " --quick"
                } else if large {
                    " --large"
                } else {
                    ""
                }
            );
            crumble::offlattice::rule_variants::run(&plan, &out, &command)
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
