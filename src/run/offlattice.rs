//! `crumble run` for the off-lattice model: the run directory, generations.csv, snapshots,
//! checkpoints and summary.json around [`Simulation`]'s cycles.

use crate::io::output::{num, Progress};
use crate::offlattice::cycles::packing::RestKind;
use crate::offlattice::cycles::{GenerationStats, Simulation, GENERATION_COLUMNS};
use crate::offlattice::model::deposit::Disc;
use crate::run::checkpoint::{self, Checkpoints, ModelState, RunOptions, Start};
use crate::run::dir::RunDir;
use crate::scene::Scene;
use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

/// Columns of `packing_NNNN.csv` (see the README): x, y, r in mean radii (x in [0, W)),
/// `fragment`, the index of the fragment of the cut that built this generation (its
/// settling order; generation 0 of a sedimented packing: the disc's own index; a given
/// packing: -1), and `rest`, how that fragment came to rest ([`RestKind::word`]).
pub const PACKING_COLUMNS: &[&str] = &["x", "y", "r", "fragment", "rest"];

/// Write `packing_NNNN.csv` for generation g: disc j with `body[j]` and `rest[j]`.
pub fn write_packing(
    dir: &RunDir,
    g: u32,
    discs: &[Disc],
    body: &[u32],
    rest: &[RestKind],
) -> std::io::Result<()> {
    let mut s = String::with_capacity(discs.len() * 56 + 24);
    s.push_str(&PACKING_COLUMNS.join(","));
    s.push('\n');
    for (j, d) in discs.iter().enumerate() {
        s.push_str(&num(d.x));
        s.push(',');
        s.push_str(&num(d.y));
        s.push(',');
        s.push_str(&num(d.r));
        s.push(',');
        match rest[j] {
            RestKind::Given => s.push_str("-1"),
            _ => s.push_str(&body[j].to_string()),
        }
        s.push(',');
        s.push_str(rest[j].word());
        s.push('\n');
    }
    crate::io::output::write_atomic(&dir.file(&format!("packing_{g:04}.csv")), s.as_bytes())
}

/// `crumble run` for an off-lattice scene.
pub fn run(
    scene: &Scene,
    overrides: &[String],
    out: &Path,
    quiet: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    run_with(scene, overrides, out, RunOptions::plain(quiet))
}

/// `crumble run` with the run directory options (`--force`, `--resume`): checkpoints every
/// `output.checkpoint_every` generations (or by wall time) and on SIGINT/SIGTERM
/// ([`crate::run::checkpoint`]).
pub fn run_with(
    scene: &Scene,
    overrides: &[String],
    out: &Path,
    opts: RunOptions,
) -> Result<(), Box<dyn std::error::Error>> {
    let Scene::OffLattice(s) = scene else {
        return Err("cycles::run takes an off-lattice scene".into());
    };
    let quiet = opts.quiet;
    let t_run = Instant::now();
    // Whatever the caller checked: nothing is allocated or written for a scene that
    // does not fit (issue 8).
    crate::run::prepare::check_runnable(scene, rayon::current_num_threads())?;
    let Some(begin) = checkpoint::start(out, scene, opts)? else {
        return Ok(());
    };
    let (mut dir, mut sim, mut all) = match begin {
        Start::Resume(c) => {
            let (dir, generation, state) = c.resume(out, quiet)?;
            let ModelState::OffLattice {
                rmax,
                bond_gap,
                discs,
                body,
                rest,
                stats,
            } = state
            else {
                return Err("the checkpoint is of a lattice run".into());
            };
            let mut sim = Simulation::from_state(s, &discs, body, rest, rmax, bond_gap);
            // An imported packing's report (for summary.json), read again from its file;
            // its first cut is still to come only when the checkpoint is of generation 0.
            if let Some(l) = s.imported_packing()? {
                sim.load_report = Some(crate::offlattice::model::import_report::LoadReport::of(&l));
                sim.imported_uncut = generation == 0;
            }
            (dir, sim, stats)
        }
        Start::Fresh => {
            let mut dir = RunDir::create(out, scene, overrides, GENERATION_COLUMNS, quiet)?;
            let n_hint = match &s.initial {
                crate::scene::InitialPacking::Discs(list) => list.len(),
                _ => s.discs.unwrap_or(0),
            };
            let mut progress = Progress::new("initial packing", n_hint as u64, "discs", quiet);
            let (sim, stats0) = Simulation::new(s, &mut progress)?;
            progress.finish();
            if !sim.import_notes.is_empty() {
                // What the import applied, as comments after the header of `scene.ron`.
                let path = dir.file("scene.ron");
                let text = std::fs::read_to_string(&path)?;
                let split = text
                    .lines()
                    .take_while(|l| l.starts_with("//"))
                    .map(|l| l.len() + 1)
                    .sum::<usize>();
                let mut out = text[..split].to_string();
                out.push_str("// Packing import applied:\n");
                for n in &sim.import_notes {
                    out.push_str(&format!("//   {n}\n"));
                }
                out.push_str(&text[split..]);
                crate::io::output::write_atomic(&path, out.as_bytes())?;
            }
            record(&mut dir, &sim, &stats0, None)?;
            (dir, sim, vec![stats0])
        }
    };
    let start = all.last().map_or(0, |a| a.generation);
    let sediment_rate = all[0].fragments as f64 / all[0].seconds.max(1e-12);
    let mut checkpoints = Checkpoints::new(scene, out, "OffLattice", start);
    let n = sim.deposit.len() as u64;
    let mut progress = Progress::new("cycles", n * (s.generations - start) as u64, "discs", quiet);
    for g in start..=s.generations {
        if g > start {
            let (stats, masses) = sim.generation(g);
            record(&mut dir, &sim, &stats, Some(&masses))?;
            progress.inc(n);
            all.push(stats);
        }
        checkpoints.after_generation(g, &dir, || ModelState::OffLattice {
            rmax: sim.rmax,
            bond_gap: sim.bond_gap,
            discs: sim
                .deposit
                .discs()
                .iter()
                .map(|d| (d.x, d.y, d.r))
                .collect(),
            body: sim.body.clone(),
            rest: sim.rest.clone(),
            stats: all.clone(),
        })?;
    }
    progress.finish();
    let last = all.last().unwrap();
    let frozen: u64 = all.iter().map(|a| a.rests.frozen + a.rests.jammed).sum();
    let summary = serde_json::json!({
        "status": "finished",
        "model": "OffLattice",
        "discs": last.discs,
        "width": s.width,
        "mesh": s.mesh,
        "generations": s.generations,
        "seed": s.seed,
        "initial": {
            "height_mean_surface": all[0].height_mean_surface,
            "solid_fraction_bulk": all[0].solid_fraction_bulk,
            "seconds": all[0].seconds,
            "discs_per_second": if all[0].fragments > 0 { Some(sediment_rate) } else { None },
        },
        "final": {
            "height_mean_surface": last.height_mean_surface,
            "height_2com": last.height_2com,
            "solid_fraction_bulk": last.solid_fraction_bulk,
            "fragments": last.fragments,
            "mean_fragment_mass": last.mean_fragment_mass,
        },
        "frozen_unresolved_total": frozen,
        "frozen_cap_total": all.iter().map(|a| a.rests.frozen).sum::<u64>(),
        "jammed_total": all.iter().map(|a| a.rests.jammed).sum::<u64>(),
        "jammed_hooked_total": all.iter().map(|a| a.rests.jammed_hooked).sum::<u64>(),
        "hanging_total": all.iter().map(|a| a.rests.hanging).sum::<u64>(),
        "step_cap_total": all.iter().map(|a| a.rests.step_cap).sum::<u64>(),
        "violations_total": all.iter().map(|a| a.rests.violations).sum::<u64>(),
        "seconds_total": t_run.elapsed().as_secs_f64(),
        "microseconds_per_disc_per_generation": if s.generations > 0 {
            Some(all[1..].iter().map(|a| a.seconds).sum::<f64>() * 1e6 / (last.discs as f64 * s.generations as f64))
        } else { None },
        "peak_memory_bytes": crate::io::output::peak_rss_bytes(),
    });
    let mut summary = summary;
    if let Some(report) = &sim.load_report {
        summary["load_report"] = serde_json::to_value(report)?;
    }
    dir.write_summary(&summary)?;
    checkpoint::remove(out)?;
    Ok(())
}

fn record(
    dir: &mut RunDir,
    sim: &Simulation,
    st: &GenerationStats,
    masses: Option<&BTreeMap<u64, u64>>,
) -> std::io::Result<()> {
    let g = st.generation;
    dir.generations.push(&st.cells())?;
    match masses {
        Some(m) => dir.push_masses(g, m)?,
        None if st.fragments > 0 => {
            dir.push_masses(g, &BTreeMap::from([(1, st.fragments as u64)]))?
        }
        None => {}
    }
    let out = &sim.scene.output;
    if out.is_snapshot(g, sim.scene.generations) {
        write_packing(dir, g, sim.deposit.discs(), &sim.body, &sim.rest)?;
        if out.pictures {
            sim.picture()
                .write_png(&dir.file(&format!("packing_{g:04}.png")))?;
        }
        if out.vtk {
            let bytes = crate::run::vtk::packing_bytes(sim.deposit.discs(), &sim.body)?;
            crate::io::output::write_atomic(&dir.file(&format!("packing_{g:04}.vtp")), &bytes)?;
        }
    }
    dir.report(&format!(
        "generation {g}: height {:.2}, solid fraction {:.4}, {} fragments, {} frozen/jammed, {:.2} s",
        st.height_mean_surface,
        st.solid_fraction_bulk,
        st.fragments,
        st.rests.frozen + st.rests.jammed,
        st.seconds
    ));
    Ok(())
}
