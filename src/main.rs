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
    /// Run a sweep file (a base scene over mesh sizes and seeds) into DIR/<model>/mesh_<l>/seed_<s>/;
    /// finished runs (summary.json written) are skipped, unfinished ones redone.
    Sweep {
        sweep: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Runs at once (default: the number of cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Run only the K-th of M disjoint slices of the runs (0 <= K < M), e.g. for a job array.
        #[arg(long, value_name = "K/M")]
        shard: Option<crumble::reproduce::sweep::Shard>,
        #[arg(long)]
        quiet: bool,
    },
    /// Analyse a sweep directory: analysis.json, REPORT.md, tables/ and plots/.
    Analyse {
        dir: PathBuf,
        /// Write the outputs here instead of into DIR.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also write REPORT.md at this path, its links pointing into the output folder.
        #[arg(long)]
        report: Option<PathBuf>,
    },
    /// Write a Markdown summary of one run directory (scene, summary.json, generations, box counts).
    ReportRun {
        run: PathBuf,
        /// Also write the report to this file (atomically).
        #[arg(long)]
        out: Option<PathBuf>,
        /// A line printed under the title (e.g. the machine's load during the run).
        #[arg(long)]
        note: Option<String>,
    },
    /// Both sweeps of a profile (quick: minutes; paper: the paper's sizes), then the analysis.
    Reproduce {
        #[arg(value_enum, default_value = "quick")]
        profile: Profile,
        #[arg(long)]
        out: PathBuf,
        #[arg(long)]
        jobs: Option<usize>,
        #[arg(long, value_name = "K/M")]
        shard: Option<crumble::reproduce::sweep::Shard>,
        #[arg(long)]
        quiet: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum Profile {
    Quick,
    Paper,
}

fn default_jobs(jobs: Option<usize>) -> usize {
    jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1)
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
        Command::Sweep {
            sweep,
            out,
            jobs,
            shard,
            quiet,
        } => (|| {
            let text = std::fs::read_to_string(&sweep)
                .map_err(|e| format!("cannot read {}: {e}", sweep.display()))?;
            let s = crumble::reproduce::sweep::SweepFile::from_ron(&text)
                .map_err(|e| format!("{}: {e}", sweep.display()))?;
            let shard = shard.unwrap_or(crumble::reproduce::sweep::Shard::ALL);
            let r = crumble::reproduce::sweep::run_sweep(
                &s,
                &text,
                &out,
                default_jobs(jobs),
                shard,
                quiet,
            )?;
            if !quiet {
                eprintln!(
                    "sweep: {} runs done, {} skipped as finished; directory {}",
                    r.ran.len(),
                    r.skipped.len(),
                    out.display()
                );
            }
            Ok(())
        })(),
        Command::Analyse { dir, out, report } => {
            let target = out.clone().unwrap_or_else(|| dir.clone());
            let mut cmd = format!("crumble analyse {}", dir.display());
            if let Some(o) = &out {
                cmd.push_str(&format!(" --out {}", o.display()));
            }
            if let Some(r) = &report {
                cmd.push_str(&format!(" --report {}", r.display()));
            }
            crumble::reproduce::analyse::analyse_into(
                &dir,
                &target,
                &crumble::reproduce::analyse::Provenance {
                    command: cmd,
                    ..Default::default()
                },
                report.as_deref(),
            )
            .map(|()| eprintln!("report: {}", target.join("REPORT.md").display()))
        }
        Command::ReportRun { run, out, note } => (|| {
            let mut cmd = format!("crumble report-run {}", run.display());
            if let Some(o) = &out {
                cmd.push_str(&format!(" --out {}", o.display()));
            }
            if let Some(n) = &note {
                cmd.push_str(&format!(" --note {n:?}"));
            }
            let md = crumble::reproduce::report_run::report_run(&run, &cmd, note.as_deref())?;
            print!("{md}");
            match out {
                Some(p) => {
                    crumble::output::write_atomic(&p, md.as_bytes()).map_err(|e| e.to_string())
                }
                None => Ok(()),
            }
        })(),
        Command::Reproduce {
            profile,
            out,
            jobs,
            shard,
            quiet,
        } => crumble::reproduce::reproduce(
            match profile {
                Profile::Quick => "quick",
                Profile::Paper => "paper",
            },
            &out,
            default_jobs(jobs),
            shard.unwrap_or(crumble::reproduce::sweep::Shard::ALL),
            quiet,
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("crumble: {e}");
            ExitCode::FAILURE
        }
    }
}
