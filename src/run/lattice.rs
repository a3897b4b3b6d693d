//! `crumble run` for the lattice model: the run directory, generations.csv, snapshots,
//! checkpoints and summary.json around the lattice's generations.

use crate::io::output::{peak_rss_bytes, Progress};
use crate::lattice::analysis::state_stats;
use crate::lattice::analysis::{box_counts_pow2, StateStats};
use crate::lattice::bits::Lattice;
use crate::lattice::deposit::{Container, CutStats};
use crate::lattice::io;
use crate::lattice::{initial_state, next_generation, row, COLUMNS};
use crate::run::checkpoint::{self, Checkpoints, ModelState, RunOptions, Start};
use crate::run::dir::RunDir;
use crate::scene::Scene;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// `crumble run` for a lattice scene.
pub fn run(
    scene: &Scene,
    overrides: &[String],
    out: &Path,
    quiet: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    run_with(scene, overrides, out, RunOptions::plain(quiet))
}

/// `crumble run` with the run directory options (`--force`, `--resume`); the checkpoint
/// holds the bitset, which is the whole state ([`crate::run::checkpoint`]).
pub fn run_with(
    scene: &Scene,
    overrides: &[String],
    out: &Path,
    opts: RunOptions,
) -> Result<(), Box<dyn std::error::Error>> {
    let Scene::Lattice(s) = scene else {
        return Err("lattice::run needs a Lattice scene".into());
    };
    s.validate()?;
    let quiet = opts.quiet;
    let start = Instant::now();
    let last = s.generations;
    // Whatever the caller checked: nothing is allocated or written for a scene that
    // does not fit (issue 8).
    crate::run::prepare::check_runnable(scene, rayon::current_num_threads())?;
    let Some(begin) = checkpoint::start(out, scene, opts)? else {
        return Ok(());
    };
    let mut seconds = 0.0;
    let mut gen_seconds = 0.0;
    let mut densities = Vec::new();
    let (mut dir, mut state, mut cut, first) = match begin {
        Start::Resume(c) => {
            let (dir, generation, state) = c.resume(out, quiet)?;
            let ModelState::Lattice {
                lattice,
                heights,
                portions,
                fragments,
                mass_counts,
                densities: d,
                gen_seconds: gs,
            } = state
            else {
                return Err("the checkpoint is of an off-lattice run".into());
            };
            densities = d;
            gen_seconds = gs;
            let state = Container::from_state(lattice, heights);
            let cut = CutStats {
                portions,
                fragments,
                mass_counts,
            };
            (dir, state, cut, generation + 1)
        }
        Start::Fresh => {
            let dir = RunDir::create(out, scene, overrides, COLUMNS, quiet)?;
            let t = Instant::now();
            let state = initial_state(s);
            let cut = CutStats {
                portions: 0,
                fragments: s.particles,
                mass_counts: vec![0, s.particles],
            };
            seconds = t.elapsed().as_secs_f64();
            (dir, state, cut, 0)
        }
    };
    let mut st = state_stats(&state.lattice, &state.heights);
    // The generation the run starts from: 0, or the checkpoint's.
    let mut checkpoints = Checkpoints::new(scene, out, "lattice", first.saturating_sub(1));
    let mut progress = Progress::new(
        "lattice",
        (last + 1).saturating_sub(first.max(1)) as u64,
        "generations",
        quiet,
    );
    for g in first..=last {
        if g > 0 {
            let t = Instant::now();
            let (next, c) = next_generation(s, g, &state.lattice);
            if next.overlaps != 0 {
                return Err(
                    format!("generation {g}: {} sites occupied twice", next.overlaps).into(),
                );
            }
            state = next;
            cut = c;
            seconds = t.elapsed().as_secs_f64();
            gen_seconds += seconds;
            st = state_stats(&state.lattice, &state.heights);
            if st.particles != s.particles {
                return Err(format!(
                    "generation {g}: {} particles, expected {}",
                    st.particles, s.particles
                )
                .into());
            }
        }
        densities.push(st.density_bulk);
        dir.generations.push(&row(g, &st, &cut, seconds))?;
        dir.push_masses(g, &cut.histogram())?;
        if s.output.is_snapshot(g, last) {
            snapshot(&dir, g, &state.lattice, &st, s.output.pictures)?;
            if s.output.vtk {
                let bytes = crate::run::vtk::lattice_bytes(&state.lattice)?;
                crate::io::output::write_atomic(&dir.file(&format!("lattice_{g:04}.vtp")), &bytes)?;
            }
        }
        if g > 0 {
            progress.inc(1);
        }
        dir.report(&format!(
            "generation {g}: h_surface {:.1}, h_2com {:.1}, density_bulk {:.4}, fragments {}, {:.2} s",
            st.height_mean_surface, st.height_2com, st.density_bulk, cut.fragments, seconds
        ));
        checkpoints.after_generation(g, &dir, || ModelState::Lattice {
            lattice: state.lattice.clone(),
            heights: state.heights.clone(),
            portions: cut.portions,
            fragments: cut.fragments,
            mass_counts: cut.mass_counts.clone(),
            densities: densities.clone(),
            gen_seconds,
        })?;
    }
    progress.finish();
    let wall = start.elapsed().as_secs_f64();
    let peak = peak_rss_bytes();
    let pg = s.particles as f64 * last as f64;
    // Mean bulk density over the second half of the run (a steady-state estimate).
    let half: Vec<f64> = densities[densities.len() / 2..]
        .iter()
        .copied()
        .filter(|d| d.is_finite())
        .collect();
    let late = half.iter().sum::<f64>() / half.len().max(1) as f64;
    let summary = serde_json::json!({
        "status": "finished",
        "model": "lattice",
        "particles": s.particles,
        "width": s.width,
        "mesh": s.mesh,
        "generations": last,
        "seed": s.seed,
        "final": {
            "height_mean_surface": st.height_mean_surface,
            "height_2com": st.height_2com,
            "height_max": st.height_max,
            "density_bulk": st.density_bulk,
            "bulk_slab_rows": [st.slab.0, st.slab.1],
            "fragments": cut.fragments,
            "portions": cut.portions,
        },
        "density_bulk_mean_second_half": late,
        "timing": {
            "wall_seconds": wall,
            "generation_seconds": gen_seconds,
            "ns_per_particle_generation": if pg > 0.0 { gen_seconds * 1e9 / pg } else { f64::NAN },
            "threads": rayon::current_num_threads(),
            "peak_rss_bytes": peak,
            "peak_rss_bytes_per_particle": peak.map(|p| p as f64 / s.particles as f64),
            "target_bytes": 8.0 * s.particles as f64 + (s.width as f64 * st.height_max as f64) / 8.0,
        },
    });
    dir.write_summary(&summary)?;
    checkpoint::remove(out)?;
    Ok(())
}

/// Write the snapshot files of generation `g`.
pub fn snapshot(
    dir: &RunDir,
    g: u32,
    lattice: &Lattice,
    stats: &StateStats,
    pictures: bool,
) -> std::io::Result<()> {
    io::write_lattice(&dir.file(&format!("lattice_{g:04}.bin")), lattice)?;
    if pictures {
        io::picture(lattice).write_png(&dir.file(&format!("lattice_{g:04}.png")))?;
    }
    let mut csv = String::from("epsilon,boxes\n");
    for (e, n) in box_counts_pow2(lattice, stats.slab.0, stats.slab.1) {
        writeln!(csv, "{e},{n}").unwrap();
    }
    crate::io::output::write_atomic(&dir.file(&format!("boxcount_{g:04}.csv")), csv.as_bytes())
}
