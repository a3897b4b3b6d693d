//! The lattice model in the run loop ([`crate::run::driver`]): generation 0, each
//! generation's row, fragment masses and snapshots, the checkpoint state and the fields of
//! `summary.json`.

use crate::io::output::{peak_rss_bytes, Picture, Progress};
use crate::lattice::analysis::state_stats;
use crate::lattice::analysis::{box_counts_pow2, StateStats};
use crate::lattice::bits::Lattice;
use crate::lattice::deposit::{Container, CutStats};
use crate::lattice::io;
use crate::lattice::{initial_cut, initial_state, next_generation, next_generation_placed};
use crate::run::checkpoint::ModelState;
use crate::run::dir::RunDir;
use crate::run::driver::Model;
use crate::run::observables::lattice::{Row, COLUMNS, TABLE};
use crate::scene::{LatticeScene, Scene};
use std::error::Error;
use std::fmt::Write as _;
use std::time::Instant;

/// A lattice run as the run loop drives it: the container, the cut that built it, and
/// what the summary needs of every generation so far (also the checkpoint's).
pub struct LatticeRun {
    s: LatticeScene,
    state: Container,
    cut: CutStats,
    st: StateStats,
    densities: Vec<f64>,
    gen_seconds: f64,
}

impl LatticeRun {
    /// Whether generation `g` writes a picture.
    fn pictured(&self, g: u32) -> bool {
        let o = &self.s.output;
        o.pictures && o.is_snapshot(g, self.s.generations)
    }

    /// Record generation `g` (built in `seconds`) in `dir`, with its `picture` if it is
    /// a snapshot with pictures.
    fn record(
        &mut self,
        g: u32,
        seconds: f64,
        dir: &mut RunDir,
        picture: Option<Picture>,
    ) -> Result<(), Box<dyn Error>> {
        let (s, st, cut) = (&self.s, &self.st, &self.cut);
        self.densities.push(st.density_bulk);
        dir.generations
            .push(&TABLE.cells(&Row::new(g, st, cut, seconds)))?;
        dir.push_masses(g, &cut.histogram())?;
        if s.output.is_snapshot(g, s.generations) {
            snapshot(dir, g, &self.state.lattice, st, picture.as_ref())?;
            if s.output.vtk {
                let bytes = crate::run::vtk::lattice_bytes(&self.state.lattice)?;
                crate::io::output::write_atomic(&dir.file(&format!("lattice_{g:04}.vtp")), &bytes)?;
            }
        }
        dir.report(&format!(
            "generation {g}: h_surface {:.1}, h_2com {:.1}, density_bulk {:.4}, fragments {}, {:.2} s",
            st.height_mean_surface, st.height_2com, st.density_bulk, cut.fragments, seconds
        ));
        Ok(())
    }
}

fn lat(scene: &Scene) -> Result<&LatticeScene, Box<dyn Error>> {
    match scene {
        Scene::Lattice(s) => Ok(s),
        Scene::OffLattice(_) => Err("the lattice run loop takes a lattice scene".into()),
    }
}

impl Model for LatticeRun {
    const NAME: &'static str = "Lattice";
    const COLUMNS: &'static [&'static str] = COLUMNS;

    fn fresh(scene: &Scene, dir: &mut RunDir, _quiet: bool) -> Result<Self, Box<dyn Error>> {
        let s = lat(scene)?;
        let t = Instant::now();
        let state = initial_state(s);
        let cut = initial_cut(s.particles);
        let seconds = t.elapsed().as_secs_f64();
        let st = state_stats(&state.lattice, &state.heights);
        let mut run = LatticeRun {
            s: s.clone(),
            state,
            cut,
            st,
            densities: Vec::new(),
            gen_seconds: 0.0,
        };
        let picture = run
            .pictured(0)
            .then(|| io::picture_cut(&run.state.lattice, crate::lattice::cut_mesh(s, 1)));
        run.record(0, seconds, dir, picture)?;
        Ok(run)
    }

    fn resume(scene: &Scene, _generation: u32, state: ModelState) -> Result<Self, Box<dyn Error>> {
        let s = lat(scene)?;
        let ModelState::Lattice {
            lattice,
            heights,
            portions,
            fragments,
            mass_counts,
            densities,
            gen_seconds,
        } = state
        else {
            return Err("the checkpoint is of an off-lattice run".into());
        };
        let state = Container::from_state(lattice, heights);
        let st = state_stats(&state.lattice, &state.heights);
        Ok(LatticeRun {
            s: s.clone(),
            state,
            cut: CutStats {
                portions,
                fragments,
                mass_counts,
            },
            st,
            densities,
            gen_seconds,
        })
    }

    fn progress(&self, scene: &Scene, from: u32, quiet: bool) -> Progress {
        Progress::new(
            "lattice",
            scene.generations().saturating_sub(from) as u64,
            "generations",
            quiet,
        )
    }

    fn advance(
        &mut self,
        g: u32,
        dir: &mut RunDir,
        progress: &mut Progress,
    ) -> Result<(), Box<dyn Error>> {
        let t = Instant::now();
        let pictured = self.pictured(g);
        let (next, c) = if pictured {
            next_generation_placed(&self.s, g, &self.state.lattice)
        } else {
            next_generation(&self.s, g, &self.state.lattice)
        };
        if next.overlaps != 0 {
            return Err(format!("generation {g}: {} sites occupied twice", next.overlaps).into());
        }
        // The generation's time is the cut and the deposition, not the output.
        let seconds = t.elapsed().as_secs_f64();
        // The picture before the old lattice goes: its fragments are the cut of the old.
        let mut next = next;
        let picture = match next.placements.take() {
            Some(p) if pictured => Some(io::picture_deposited(
                &next.lattice,
                &self.state.lattice,
                crate::lattice::cut_mesh(&self.s, g),
                crate::lattice::cut_mesh(&self.s, g.saturating_add(1)),
                &p,
            )),
            _ => None,
        };
        self.state = next;
        self.cut = c;
        self.gen_seconds += seconds;
        self.st = state_stats(&self.state.lattice, &self.state.heights);
        if self.st.particles != self.s.particles {
            return Err(format!(
                "generation {g}: {} particles, expected {}",
                self.st.particles, self.s.particles
            )
            .into());
        }
        self.record(g, seconds, dir, picture)?;
        progress.inc(1);
        Ok(())
    }

    fn state(&self) -> ModelState {
        ModelState::Lattice {
            lattice: self.state.lattice.clone(),
            heights: self.state.heights.clone(),
            portions: self.cut.portions,
            fragments: self.cut.fragments,
            mass_counts: self.cut.mass_counts.clone(),
            densities: self.densities.clone(),
            gen_seconds: self.gen_seconds,
        }
    }

    fn summary(
        &self,
    ) -> (
        serde_json::Value,
        serde_json::Map<String, serde_json::Value>,
    ) {
        let (s, st, cut) = (&self.s, &self.st, &self.cut);
        let last = s.generations;
        let pg = s.particles as f64 * last as f64;
        // Mean bulk density over the second half of the run (a steady-state estimate).
        let half: Vec<f64> = self.densities[self.densities.len() / 2..]
            .iter()
            .copied()
            .filter(|d| d.is_finite())
            .collect();
        // A mean over no finite density is absent (null), never 0.
        let late = (!half.is_empty())
            .then(|| crate::core::sum::sum(half.iter().copied()) / half.len() as f64);
        // The last generation's row, its seconds aside (not in `final`, and not kept by a
        // checkpoint).
        let mut final_ = TABLE.last(&Row::new(last, st, cut, f64::NAN));
        final_.insert(
            "bulk_slab_rows".into(),
            serde_json::json!([st.slab.0, st.slab.1]),
        );
        let fields = serde_json::json!({
            "particles": s.particles,
            "width": s.width,
            "mesh": s.mesh,
            "generations": last,
            "seed": s.seed,
            "final": final_,
            "density_bulk_mean_second_half": late,
        });
        let peak = peak_rss_bytes();
        let gen_seconds = self.gen_seconds;
        let timing = serde_json::json!({
            "generation_seconds": gen_seconds,
            "ns_per_particle_generation": if pg > 0.0 { gen_seconds * 1e9 / pg } else { f64::NAN },
            "peak_rss_bytes_per_particle": peak.map(|p| p as f64 / s.particles as f64),
            "target_bytes": 8.0 * s.particles as f64 + (s.width as f64 * st.height_max as f64) / 8.0,
        });
        let serde_json::Value::Object(timing) = timing else {
            unreachable!()
        };
        (fields, timing)
    }
}

/// Write the snapshot files of generation `g` (its `picture` drawn by the caller: the
/// fragments it colours are those of the cut that built `g`, see [`io::picture_deposited`]).
pub fn snapshot(
    dir: &RunDir,
    g: u32,
    lattice: &Lattice,
    stats: &StateStats,
    picture: Option<&Picture>,
) -> std::io::Result<()> {
    io::write_lattice(&dir.file(&format!("lattice_{g:04}.bin")), lattice)?;
    if let Some(p) = picture {
        p.write_png(&dir.file(&format!("lattice_{g:04}.png")))?;
    }
    let mut csv = String::from("epsilon,boxes\n");
    for (e, n) in box_counts_pow2(lattice, stats.slab.0, stats.slab.1) {
        writeln!(csv, "{e},{n}").unwrap();
    }
    crate::io::output::write_atomic(&dir.file(&format!("boxcount_{g:04}.csv")), csv.as_bytes())
}
