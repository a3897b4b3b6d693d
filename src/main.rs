//! The `crumble` command line: `crumble run [SCENE]`, `crumble check SCENE`, `crumble bench`,
//! `crumble structure RUNDIR...`.

use clap::{Parser, Subcommand, ValueEnum};
use crumble::io::output::{print_out, say};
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
        /// Worker threads, >= 1 (default: all cores). Results do not depend on it.
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
        threads: Option<u16>,
        /// No progress output.
        #[arg(long)]
        quiet: bool,
        /// Replace a different run found in --out (removes that run's files, nothing else).
        #[arg(long, conflicts_with = "resume")]
        force: bool,
        /// Continue the interrupted run in DIR from its checkpoint (its scene.ron, unless
        /// a SCENE or --set is given, which must then resolve to the same scene).
        #[arg(long, value_name = "DIR")]
        resume: Option<PathBuf>,
    },
    /// Check a scene file (the embedded default scene when SCENE is left out) as `run`
    /// would, packing file and memory included, and print it resolved.
    Check {
        scene: Option<PathBuf>,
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
    /// The quick off-lattice reproduction for each settling-rule variant of the plan
    /// `scenes/rule_variants.ron` (embedded), through the sweep and analysis pipeline, side
    /// by side with the paper, and every rest state of each variant checked against its own
    /// equilibrium model; writes OUT (Markdown) and the h_∞(l) figure beside it (.svg,
    /// .png, .csv). Finished runs under RUNS are skipped.
    RuleVariants {
        /// Runs directory: one sweep per variant in RUNS/<slug>/ (default
        /// runs/rule_variants; with --quick, runs/rule_variants_quick).
        #[arg(long)]
        runs: Option<PathBuf>,
        /// The table (default results/rule_variants.md; with --quick, RUNS/rule_variants.md).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The plan's tiny profile (seconds), for a test of the command.
        #[arg(long)]
        quick: bool,
        /// Runs of a sweep at once (default: the number of cores).
        #[arg(long)]
        jobs: Option<usize>,
    },
    /// Structure of off-lattice packings measured on the snapshots: box counting,
    /// mass–radius of fragments, sandbox, pair correlation, coordination, porosity profile.
    /// Writes RUNDIR/structure/ (CSV, SVG, structure.json) for each run directory; with
    /// --table, also the d_f table of several run directories side by side.
    Structure {
        /// Run directories written by `crumble run`.
        #[arg(required = true)]
        rundirs: Vec<PathBuf>,
        /// One generation (default: the last snapshot).
        #[arg(long, conflicts_with = "generations")]
        generation: Option<u32>,
        /// Pool the snapshots of generations a..b (inclusive), e.g. 60..120.
        #[arg(long)]
        generations: Option<String>,
        /// Contact tolerance of the coordination numbers (default: CONTACT_TOL, 1e-9).
        #[arg(long)]
        contact_tol: Option<f64>,
        /// Build the d_f table over the run directories (off-lattice and lattice): each
        /// off-lattice run pooled over the snapshots of the second half of its generations.
        #[arg(long)]
        table: bool,
        /// Where to write the table (with --table; default: print it).
        #[arg(long)]
        out: Option<PathBuf>,
        /// A paragraph for the table's header (repeatable), e.g. the commands of the sweep.
        #[arg(long)]
        note: Vec<String>,
        /// With --table: copy the small CSV files and the SVG plots of each run's
        /// structure/ into this directory, one folder per run directory.
        #[arg(long)]
        plots: Option<PathBuf>,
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
        shard: Option<crumble::studies::reproduce::sweep::Shard>,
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
        shard: Option<crumble::studies::reproduce::sweep::Shard>,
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
    /// The kinematic rule by closed forms and by parry2d-f64, on the same fragments.
    KinematicParry,
}

fn load(scene: Option<&PathBuf>, overrides: &[String]) -> Result<Scene, String> {
    load_estimated(scene, overrides).map(|(s, _)| s)
}

/// [`load`], with the scene's memory estimate: the one prepare step of the library.
fn load_estimated(
    scene: Option<&PathBuf>,
    overrides: &[String],
) -> Result<(Scene, crumble::core::memory::Estimate), String> {
    crumble::run::prepare::prepare(
        scene.map(|p| p.as_path()),
        overrides,
        rayon::current_num_threads(),
    )
    .map_err(|e| e.to_string())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let command = cli.command.unwrap_or(Command::Run {
        scene: None,
        out: None,
        overrides: Vec::new(),
        threads: None,
        quiet: false,
        force: false,
        resume: None,
    });
    let result: Result<(), String> = match command {
        Command::Run {
            scene,
            out,
            overrides,
            threads,
            quiet,
            force,
            resume,
        } => (|| {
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
                (None, None) => {
                    let name = scene
                        .as_ref()
                        .and_then(|p| p.file_stem())
                        .map(|n| n.to_string_lossy().into_owned())
                        .unwrap_or_else(|| "default".into());
                    PathBuf::from("runs").join(name)
                }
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
            crumble::run::signals::install().map_err(|e| format!("signal handlers: {e}"))?;
            let opts = crumble::run::checkpoint::RunOptions {
                quiet,
                force,
                resume: resume.is_some(),
            };
            let done = crumble::run::run_with(&s, &overrides, &out, opts);
            // A run stopped by a signal exits 128 + its number (below, as every command).
            done.map_err(|e| e.to_string())?;
            if !quiet {
                say(&format!("run directory: {}", out.display()));
            }
            Ok(())
        })(),
        Command::Check { scene, overrides } => {
            load_estimated(scene.as_ref(), &overrides).and_then(|(s, est)| {
                print_out(&(s.to_ron() + "\n"));
                // The load report of an imported (File or Import) packing.
                if let Scene::OffLattice(o) = &s {
                    if let Some(l) = o.imported_packing().map_err(|e| e.to_string())? {
                        print_out(&format!(
                            "\n{}\n",
                            crumble::offlattice::model::import_report::LoadReport::of(&l)
                        ));
                    }
                }
                let mem = crumble::core::memory::machine_memory();
                say(&format!(
                    "memory estimate (an upper bound): {} of the machine's {}",
                    crumble::core::memory::human(est.bytes()),
                    crumble::core::memory::human(mem.bytes as f64)
                ));
                Ok(())
            })
        }
        Command::Bench { model, quick, out } => {
            let report = match model {
                BenchModel::OffLattice => crumble::studies::bench_offlattice::offlattice(quick),
                BenchModel::Lattice => crumble::studies::bench_lattice::bench(quick),
                BenchModel::KinematicParry => {
                    crumble::studies::bench_kinematic_parry::kinematic_parry(quick)
                }
            };
            print_out(&report);
            write_out(out, &report)
        }
        Command::RuleVariants {
            runs,
            out,
            quick,
            jobs,
        } => (|| {
            use crumble::studies::reproduce::rule_variants as rv;
            let plan = rv::Plan::embedded()?;
            let runs = runs.unwrap_or_else(|| {
                PathBuf::from(if quick {
                    "runs/rule_variants_quick"
                } else {
                    "runs/rule_variants"
                })
            });
            let out = out.unwrap_or_else(|| {
                if quick {
                    runs.join("rule_variants.md")
                } else {
                    PathBuf::from("results/rule_variants.md")
                }
            });
            let command = format!(
                "crumble rule-variants --runs {} --out {}{}",
                runs.display(),
                out.display(),
                if quick { " --quick" } else { "" }
            );
            let opts = rv::Options {
                runs,
                out,
                quick,
                jobs: default_jobs(jobs),
                quiet: false,
                command,
            };
            rv::run(&plan, &opts).map(|_| ())
        })(),
        Command::Structure {
            rundirs,
            generation,
            generations,
            contact_tol,
            table,
            out,
            note,
            plots,
        } => (|| {
            use crumble::offlattice::structure::{report, table as tab};
            let tol = contact_tol.unwrap_or(crumble::core::tolerances::CONTACT_TOL);
            if table {
                // The command line, each --note's text left out (it is printed above).
                let mut args = std::env::args();
                args.next();
                let mut cmd = vec!["crumble".to_string()];
                while let Some(a) = args.next() {
                    if a == "--note" {
                        args.next();
                        cmd.push("--note '…'".into());
                    } else {
                        cmd.push(a);
                    }
                }
                let cmd = cmd.join(" ");
                let mut md = tab::table(&rundirs, tol, &cmd, &note)?;
                if let Some(dest) = plots {
                    let copied = tab::copy_plots(&rundirs, &dest)?;
                    md.push_str("Plots (SVG) and small CSV files of the first run of each mesh (copied from its `structure/`):\n\n");
                    for c in copied {
                        md.push_str(&format!("- `{}/`\n", c.display()));
                    }
                    md.push('\n');
                }
                print_out(&md);
                return write_out(out, &md);
            }
            let sel = match (generation, generations) {
                (Some(g), _) => report::Selection::One(g),
                (None, Some(r)) => report::Selection::parse(&r)?,
                (None, None) => report::Selection::Last,
            };
            for dir in &rundirs {
                let r = report::analyse(dir, sel, tol)?;
                report::write(&dir.join("structure"), &r)?;
                print_out(&format!("{}: {}\n", dir.display(), report::summary(&r)));
            }
            Ok(())
        })(),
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
            crumble::studies::compare::run(
                o,
                generation,
                &out,
                equilibrium_out.as_deref(),
                &command,
                quiet,
            )
        })(),
        Command::SpeedAccuracy { out, quick, quiet } => {
            crumble::studies::speed_accuracy::run(&out, quick, quiet)
        }
        Command::Sweep {
            sweep,
            out,
            jobs,
            shard,
            quiet,
        } => (|| {
            // Runs of a sweep stop at a generation's end on SIGINT/SIGTERM, leaving a
            // checkpoint that the next sweep continues from.
            crumble::run::signals::install().map_err(|e| format!("signal handlers: {e}"))?;
            let text = std::fs::read_to_string(&sweep)
                .map_err(|e| format!("cannot read {}: {e}", sweep.display()))?;
            let s = crumble::studies::reproduce::sweep::SweepFile::from_ron(&text)
                .map_err(|e| format!("{}: {e}", sweep.display()))?;
            let shard = shard.unwrap_or(crumble::studies::reproduce::sweep::Shard::ALL);
            let r = crumble::studies::reproduce::sweep::run_sweep(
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
            crumble::studies::reproduce::analyse::analyse_into(
                &dir,
                &target,
                &crumble::studies::reproduce::analyse::Provenance {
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
            let md =
                crumble::studies::reproduce::report_run::report_run(&run, &cmd, note.as_deref())?;
            print!("{md}");
            write_out(out, &md)
        })(),
        Command::Reproduce {
            profile,
            out,
            jobs,
            shard,
            quiet,
        } => crumble::run::signals::install()
            .map_err(|e| format!("signal handlers: {e}"))
            .and_then(|()| {
                crumble::studies::reproduce::reproduce(
                    match profile {
                        Profile::Quick => "quick",
                        Profile::Paper => "paper",
                    },
                    &out,
                    default_jobs(jobs),
                    shard.unwrap_or(crumble::studies::reproduce::sweep::Shard::ALL),
                    quiet,
                )
            }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            say(&format!("crumble: {e}"));
            // A command stopped by a signal exits as the shell expects (128 + its number),
            // whichever layer turned the stop into an error.
            match crumble::run::signals::interrupted() {
                Some(sig) => ExitCode::from(crumble::run::signals::exit_code(sig)),
                None => ExitCode::FAILURE,
            }
        }
    }
}

/// Write a command's report to its `--out` file, if it has one (atomically).
fn write_out(out: Option<PathBuf>, text: &str) -> Result<(), String> {
    match out {
        Some(p) => crumble::io::output::write_atomic(&p, text.as_bytes())
            .map_err(|e| format!("{}: {e}", p.display())),
        None => Ok(()),
    }
}
