//! The lattice model of the paper (section "The lattice model"; issue 3).
//!
//! Particles occupy sites of a square lattice of width `W` with periodic sides; bonds are
//! 4-connected adjacencies. The initial state is `particles` single particles, each
//! dropped into a uniformly random column and stopping on top of it ([`deposit::initial`],
//! stream 0 of the seed). Each generation g (stream g) cuts the lattice into
//! `mesh × mesh` cells anchored at (x = 0, y = 0), traverses the cells from the bottom
//! row up, each row left to right, finds each cell's 4-connected fragments (connectivity
//! inside the cell only; [`fragments`]) in the order of their lowest, then leftmost site,
//! and deposits each, unrotated, into an empty container of width `W`: its leftmost column
//! goes to a uniformly random column `below(W)` (columns to its right wrap around), and it
//! sinks straight down until one of its sites is directly above an occupied site or on the
//! floor ([`deposit::Container::deposit`]). Horizontal contacts do not stop it.
//!
//! # Run directory
//! - `scene.ron`, `summary.json`, `fragment_masses.csv` (`generation, mass, count`: the
//!   fragments that built generation g; generation 0 lists the `particles` single
//!   particles of the initial deposition).
//! - `generations.csv`, one row per generation, generation 0 the initial state; columns:
//!   - `generation`;
//!   - `particles`: occupied sites;
//!   - `height_mean_surface`: mean over the W columns of the column height, the top
//!     occupied row + 1 (0 for an empty column);
//!   - `height_2com`: twice the mean of (row + 0.5) over the particles (row 0 is the
//!     floor), the height of a uniform slab with the same centre of mass;
//!   - `height_max`: highest column height (rows of the lattice);
//!   - `density_bulk`: occupied fraction of the sites of the **bulk slab**, the rows
//!     `floor(h/4) <= y < floor(3h/4)` over the full width, where h = `height_mean_surface`;
//!   - `portions`: non-empty cells of the cut that built this generation (0 for
//!     generation 0);
//!   - `fragments`: fragments deposited to build this generation (generation 0: the
//!     `particles` single particles); `mean_fragment_mass` = particles / fragments;
//!   - `seconds`: wall time of the generation (cut and deposition, not the output).
//! - Snapshots (generations of `output`, 0 and the last always):
//!   - `lattice_NNNN.bin`: the lattice, format in [`io`], read back by [`io::read_lattice`];
//!   - `lattice_NNNN.png` (if `output.pictures`): one pixel per site, or per `s × s` block
//!     of sites in grey levels (block occupied fraction) so that no side exceeds 4096 px;
//!   - `boxcount_NNNN.csv`: `epsilon,boxes` for ε = 1, 2, 4, … ≤ W, the number of ε × ε
//!     boxes holding at least one particle over the bulk slab (same rows as
//!     `density_bulk`), boxes aligned at (x = 0, y = floor(h/4)); boxes cut by the top
//!     of the slab count their part inside ([`analysis::box_count`]).
//! - Timing-dependent values are only the `seconds` column of `generations.csv` and the
//!   `timing` object of `summary.json`; every other file, and every other value, is the
//!   same for the same scene and seed whatever the number of threads.
//!
//! # Speed and memory
//! Fragment finding works on runs of set bits (union–find of runs, cell rows in parallel
//! with rayon, pipelined with the deposition of the previous batch); deposition is
//! sequential and per fragment a column-profile update. Memory: two lattices of 1 bit per
//! site (old and new) plus the runs of the cell rows in flight.

pub mod analysis;
pub mod bits;
pub mod deposit;
pub mod fragments;
pub mod io;

use crate::checkpoint::{self, Checkpoints, ModelState, RunOptions, Start};
use crate::output::{num, peak_rss_bytes, Progress, RunDir};
use crate::rng::Rng;
use crate::scene::{LatticeScene, Scene};
use analysis::{box_counts_pow2, state_stats, StateStats};
use bits::Lattice;
use deposit::{generation, initial, Container, CutStats};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// Columns of `generations.csv`.
pub const COLUMNS: &[&str] = &[
    "generation",
    "particles",
    "height_mean_surface",
    "height_2com",
    "height_max",
    "density_bulk",
    "portions",
    "fragments",
    "mean_fragment_mass",
    "seconds",
];

fn row(g: u32, s: &StateStats, cut: &CutStats, seconds: f64) -> Vec<String> {
    vec![
        g.to_string(),
        s.particles.to_string(),
        num(s.height_mean_surface),
        num(s.height_2com),
        s.height_max.to_string(),
        num(s.density_bulk),
        cut.portions.to_string(),
        cut.fragments.to_string(),
        num(if cut.fragments > 0 {
            cut.particles() as f64 / cut.fragments as f64
        } else {
            f64::NAN
        }),
        num(seconds),
    ]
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
    crate::output::write_atomic(&dir.file(&format!("boxcount_{g:04}.csv")), csv.as_bytes())
}

/// The initial state of a scene (stream 0 of its seed).
pub fn initial_state(s: &LatticeScene) -> Container {
    let mut rng = Rng::new(s.seed, 0);
    initial(s.particles, s.width, &mut |w| rng.below(w as u64) as u32)
}

/// Generation `g` (>= 1) built from `old` (stream g of the seed).
pub fn next_generation(s: &LatticeScene, g: u32, old: &Lattice) -> (Container, CutStats) {
    let mut rng = Rng::new(s.seed, g as u64);
    generation(old, s.mesh, &mut |w| rng.below(w as u64) as u32)
}

pub fn run(
    scene: &Scene,
    overrides: &[String],
    out: &Path,
    quiet: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    run_with(scene, overrides, out, RunOptions::plain(quiet))
}

/// `crumble run` with the run directory options (`--force`, `--resume`); the checkpoint
/// holds the bitset, which is the whole state ([`crate::checkpoint`]).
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
    crate::resources::check_runnable(scene, rayon::current_num_threads())?;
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
                let bytes = crate::vtk::lattice_bytes(&state.lattice)?;
                crate::output::write_atomic(&dir.file(&format!("lattice_{g:04}.vtp")), &bytes)?;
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

/// One benchmark size: ns per particle per generation over `measured` generations after
/// `warmup` ones, and the memory.
struct BenchRow {
    particles: u64,
    ns: f64,
    ns_min: f64,
    rows: u32,
    model_bytes: u64,
    peak: Option<u64>,
}

fn bench_size(particles: u64, width: u32, mesh: u32, warmup: u32, measured: u32) -> BenchRow {
    let s = LatticeScene {
        particles,
        width,
        mesh,
        generations: warmup + measured,
        seed: 1,
        output: Default::default(),
    };
    let mut state = initial_state(&s);
    let mut times = Vec::new();
    let mut model_bytes = 0u64;
    for g in 1..=warmup + measured {
        let t = Instant::now();
        let (next, _) = next_generation(&s, g, &state.lattice);
        let dt = t.elapsed().as_secs_f64();
        // Both lattices are alive at the end of a generation.
        model_bytes = model_bytes.max(
            8 * (state.lattice.bits.capacity() + next.lattice.bits.capacity()) as u64
                + 4 * width as u64,
        );
        state = next;
        if g > warmup {
            times.push(dt);
        }
    }
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    let min = times.iter().copied().fold(f64::INFINITY, f64::min);
    BenchRow {
        particles,
        ns: mean * 1e9 / particles as f64,
        ns_min: min * 1e9 / particles as f64,
        rows: state.lattice.rows,
        model_bytes,
        peak: peak_rss_bytes(),
    }
}

pub fn bench(quick: bool) -> String {
    let (width, mesh) = (4096u32, 32u32);
    let (sizes, warmup, measured): (&[u64], u32, u32) = if quick {
        (&[1 << 16, 1 << 18], 2, 3)
    } else {
        // The steady state is reached after n0 ~ mesh generations.
        (&[1 << 22, 1 << 26], 40, 10)
    };
    let mut md = String::new();
    let cmd = if quick {
        "cargo run --release -- bench lattice --quick"
    } else {
        "cargo run --release -- bench lattice --out results/lattice_bench.md"
    };
    writeln!(md, "Command: `{cmd}`\n").unwrap();
    writeln!(md, "# Lattice model benchmark\n").unwrap();
    writeln!(
        md,
        "W = {width}, mesh = {mesh}, seed 1, {} rayon threads; per size: {warmup} warm-up generations, then the mean (and best) of {measured} generations. Peak RSS is the process high-water mark (cumulative over the sizes, in order). Model memory: the two lattices (old and new, 1 bit per site each, capacity) and the height profile. Target: 8 B/particle + 1 bit/site.\n",
        rayon::current_num_threads()
    )
    .unwrap();
    writeln!(md, "| N | ns / particle / generation (mean) | best | lattice rows at end | model memory (B) | peak RSS (B) | peak RSS / particle (B) | target 8 N + W H / 8 (B) |").unwrap();
    writeln!(md, "|---|---|---|---|---|---|---|---|").unwrap();
    for &n in sizes {
        let r = bench_size(n, width, mesh, warmup, measured);
        let target = 8.0 * r.particles as f64 + width as f64 * r.rows as f64 / 8.0;
        writeln!(
            md,
            "| 2^{} | {:.2} | {:.2} | {} | {} | {} | {} | {:.0} |",
            r.particles.trailing_zeros(),
            r.ns,
            r.ns_min,
            r.rows,
            r.model_bytes,
            r.peak.map_or("n/a".into(), |p| p.to_string()),
            r.peak.map_or("n/a".into(), |p| format!(
                "{:.2}",
                p as f64 / r.particles as f64
            )),
            target
        )
        .unwrap();
    }
    md
}
