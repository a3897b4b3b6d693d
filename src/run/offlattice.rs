//! The off-lattice model in the run loop ([`crate::run::driver`]): generation 0, each
//! generation's row, fragment masses and snapshots, the checkpoint state and the fields of
//! `summary.json`, around [`Simulation`]'s cycles.

use crate::io::output::{num, Progress};
use crate::offlattice::cycles::packing::{RestCounts, RestKind};
use crate::offlattice::cycles::{GenerationStats, Simulation};
use crate::offlattice::model::deposit::Disc;
use crate::run::checkpoint::ModelState;
use crate::run::dir::RunDir;
use crate::run::driver::Model;
use crate::run::observables::offlattice::{COLUMNS, TABLE};
use crate::scene::{OffLatticeScene, Scene};
use std::collections::BTreeMap;
use std::error::Error;

/// Columns of `packing_NNNN.csv` (see the README): x, y, r in mean radii (x in [0, W)),
/// `fragment`, the index of the fragment of the cut that built this generation (its
/// settling order; generation 0 of a sedimented packing: the disc's own index; a given
/// packing: -1), and `rest`, how that fragment came to rest ([`RestKind::word`]).
pub const PACKING_COLUMNS: &[&str] = &["x", "y", "r", "fragment", "rest"];

/// Write `packing_NNNN.csv` for generation g: disc j with `body[j]` and `rest[j]`.
/// Rows of a packing snapshot formatted as one task: large enough that a task's cost
/// dwarfs its scheduling, small enough that 10^6 discs make tens of tasks.
const PACKING_ROWS_PER_BLOCK: usize = 1 << 15;

pub fn write_packing(
    dir: &RunDir,
    g: u32,
    discs: &[Disc],
    body: &[u32],
    rest: &[RestKind],
) -> std::io::Result<()> {
    use rayon::prelude::*;
    // Shortest-round-trip formatting of three f64 per disc is a tenth of a generation 0's
    // time at 10^6 discs: the rows are formatted in blocks on the pool's threads and joined
    // in order, the same bytes for any number of threads.
    let rows = |range: std::ops::Range<usize>| {
        let mut s = String::with_capacity(range.len() * 56);
        for j in range {
            let d = &discs[j];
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
        s
    };
    let blocks = discs.len().div_ceil(PACKING_ROWS_PER_BLOCK);
    // A few blocks per thread at a time, written as soon as formatted: the text in memory
    // stays a few MB, not the whole file's size beside the run's peak.
    let wave = 2 * rayon::current_num_threads();
    crate::io::output::write_atomic_streamed(&dir.file(&format!("packing_{g:04}.csv")), &mut |f| {
        f.write_all(PACKING_COLUMNS.join(",").as_bytes())?;
        f.write_all(b"\n")?;
        for first in (0..blocks).step_by(wave) {
            let texts: Vec<String> = (first..(first + wave).min(blocks))
                .into_par_iter()
                .map(|b| {
                    let end = ((b + 1) * PACKING_ROWS_PER_BLOCK).min(discs.len());
                    rows(b * PACKING_ROWS_PER_BLOCK..end)
                })
                .collect();
            for t in &texts {
                f.write_all(t.as_bytes())?;
            }
        }
        Ok(())
    })
}

/// An off-lattice run as the run loop drives it: the simulation and the statistics of
/// every generation so far (they are the checkpoint's too).
pub struct OffLatticeRun {
    s: OffLatticeScene,
    sim: Simulation,
    all: Vec<GenerationStats>,
}

impl Model for OffLatticeRun {
    const NAME: &'static str = "OffLattice";
    const COLUMNS: &'static [&'static str] = COLUMNS;

    fn fresh(scene: &Scene, dir: &mut RunDir, quiet: bool) -> Result<Self, Box<dyn Error>> {
        let s = off(scene)?;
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
            let text = crate::io::input::read_to_string(&path)?;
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
        record(dir, &sim, &stats0, None)?;
        Ok(OffLatticeRun {
            s: s.clone(),
            sim,
            all: vec![stats0],
        })
    }

    fn resume(scene: &Scene, generation: u32, state: ModelState) -> Result<Self, Box<dyn Error>> {
        let s = off(scene)?;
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
        sim.generation = generation;
        // An imported packing's report (for summary.json), read again from its file;
        // its first cut is still to come only when the checkpoint is of generation 0.
        if let Some(l) = s.imported_packing()? {
            sim.load_report = Some(crate::offlattice::model::import_report::LoadReport::of(&l));
            sim.imported_uncut = generation == 0;
        }
        Ok(OffLatticeRun {
            s: s.clone(),
            sim,
            all: stats,
        })
    }

    fn progress(&self, scene: &Scene, from: u32, quiet: bool) -> Progress {
        let n = self.sim.deposit.len() as u64;
        Progress::new(
            "cycles",
            n * (scene.generations() - from) as u64,
            "discs",
            quiet,
        )
    }

    fn advance(
        &mut self,
        g: u32,
        dir: &mut RunDir,
        progress: &mut Progress,
    ) -> Result<(), Box<dyn Error>> {
        let (stats, masses) = self.sim.generation(g);
        record(dir, &self.sim, &stats, Some(&masses))?;
        progress.inc(self.sim.deposit.len() as u64);
        self.all.push(stats);
        Ok(())
    }

    fn state(&self) -> ModelState {
        ModelState::OffLattice {
            rmax: self.sim.rmax,
            bond_gap: self.sim.bond_gap,
            discs: self
                .sim
                .deposit
                .discs()
                .iter()
                .map(|d| (d.x, d.y, d.r))
                .collect(),
            body: self.sim.body.clone(),
            rest: self.sim.rest.clone(),
            stats: self.all.clone(),
        }
    }

    fn summary(
        &self,
    ) -> (
        serde_json::Value,
        serde_json::Map<String, serde_json::Value>,
    ) {
        let (s, all) = (&self.s, &self.all);
        let last = all.last().unwrap();
        let mut fields = serde_json::json!({
            "discs": last.discs,
            "width": s.width,
            "mesh": s.mesh,
            "generations": s.generations,
            "seed": s.seed,
            "initial": TABLE.initial(&all[0]),
            "final": TABLE.last(last),
        });
        if let Some(f) = fields.as_object_mut() {
            f.extend(TABLE.totals(all));
        }
        // Totals over every generation of the fragments left unsettled, in words: present
        // only when there are some.
        let mut total = RestCounts::default();
        for a in all {
            total.frozen += a.rests.frozen;
            total.step_cap += a.rests.step_cap;
            total.violations += a.rests.violations;
        }
        let unsettled = unsettled(&total);
        if !unsettled.is_empty() {
            fields["unsettled"] = unsettled.into();
        }
        if last.fragments == 0 {
            // A given packing before its first cut has no fragments: their mean mass is a
            // mean over nothing, absent (null) with the reason beside it, never 0.
            fields["final"]["mean_fragment_mass"] = serde_json::Value::Null;
            fields["final"]["mean_fragment_mass_absent"] =
                "no fragments: the packing was given and no cycle has cut it yet".into();
        }
        if let Some(report) = &self.sim.load_report {
            fields["load_report"] = serde_json::to_value(report).unwrap_or_default();
        }
        let generation_seconds = crate::core::sum::sum(all[1..].iter().map(|a| a.seconds));
        let sediment_rate = all[0].fragments as f64 / all[0].seconds.max(1e-12);
        let timing = serde_json::json!({
            "initial_seconds": all[0].seconds,
            "initial_discs_per_second": if all[0].fragments > 0 { Some(sediment_rate) } else { None },
            "generation_seconds": generation_seconds,
            "microseconds_per_disc_per_generation": if s.generations > 0 {
                Some(generation_seconds * 1e6 / (last.discs as f64 * s.generations as f64))
            } else { None },
        });
        let serde_json::Value::Object(mut timing) = timing else {
            unreachable!()
        };
        // The speculative parallel settling (`Dynamics(parallel: true)`, or the lanes of
        // `crumble run`, on more than one thread): its figures depend on the thread count,
        // like the timings.
        let sp = &self.sim.speculation;
        if sp.batches > 0 {
            timing.insert(
                "speculation".into(),
                serde_json::json!({
                    "batches": sp.batches,
                    "speculated": sp.speculated,
                    "accepted": sp.accepted,
                    "rejected_top": sp.rejected_top,
                    "rejected_columns": sp.rejected_columns,
                    "rejected_unknown": sp.rejected_unknown,
                    "lane_cpu_seconds": sp.lane_seconds,
                    "critical_cpu_seconds": sp.critical_seconds,
                    "serial_seconds": sp.serial_seconds,
                }),
            );
        }
        (fields, timing)
    }
}

fn off(scene: &Scene) -> Result<&OffLatticeScene, Box<dyn Error>> {
    match scene {
        Scene::OffLattice(s) => Ok(s),
        Scene::Lattice(_) => Err("the off-lattice run loop takes an off-lattice scene".into()),
    }
}

fn record(
    dir: &mut RunDir,
    sim: &Simulation,
    st: &GenerationStats,
    masses: Option<&BTreeMap<u64, u64>>,
) -> std::io::Result<()> {
    let g = st.generation;
    dir.generations.push(&TABLE.cells(st))?;
    match masses {
        Some(m) => dir.push_masses(g, m)?,
        None if st.fragments > 0 => {
            dir.push_masses(g, &BTreeMap::from([(1, st.fragments as u64)]))?
        }
        None => {}
    }
    let out = &sim.scene.output;
    if out.is_snapshot(g, sim.scene.generations) {
        // The table and the picture read the same packing and write different files: made
        // side by side on the pool. Generation 0 has no fragments yet: it is drawn cut by
        // the mesh, coloured by the fragments of its first cut (the paper's Fig. 1 a)).
        let next = sim.generation.saturating_add(1);
        let colours = match (out.pictures, g) {
            (false, _) => None,
            (true, 0) => Some(std::borrow::Cow::Owned(sim.cut(next).fragment_of)),
            (true, _) => Some(std::borrow::Cow::Borrowed(&sim.body[..])),
        };
        let (discs, width, mesh) = (sim.deposit.discs(), sim.scene.width, sim.mesh(next));
        let (body, rest) = (&sim.body[..], &sim.rest[..]);
        let (csv, png) = rayon::join(
            || write_packing(dir, g, discs, body, rest),
            || match &colours {
                Some(c) => crate::offlattice::picture::draw_packing(discs, c, width, mesh)
                    .write_png(&dir.file(&format!("packing_{g:04}.png"))),
                None => Ok(()),
            },
        );
        csv?;
        png?;
        if out.vtk {
            let bytes = crate::run::vtk::packing_bytes(sim.deposit.discs(), &sim.body)?;
            crate::io::output::write_atomic(&dir.file(&format!("packing_{g:04}.vtp")), &bytes)?;
        }
    }
    let unsettled = unsettled(&st.rests);
    dir.report(&format!(
        "generation {g}: height {:.2}, solid fraction {:.4}, {} fragments, {} frozen/jammed{}, {:.2} s",
        st.height_mean_surface,
        st.solid_fraction_bulk,
        st.fragments,
        st.rests.frozen + st.rests.jammed,
        if unsettled.is_empty() {
            String::new()
        } else {
            format!(" (unsettled: {})", unsettled.join(", "))
        },
        st.seconds
    ));
    Ok(())
}

/// The fragments a cap or the method's own check left where they are rather than at
/// rest, in words; empty when there are none. A cap reached is a setting's doing, not the
/// physics': it is said wherever the counts are shown, never folded into the rests.
pub fn unsettled(r: &RestCounts) -> Vec<String> {
    let mut out = Vec::new();
    if r.frozen > 0 {
        out.push(format!(
            "{} frozen at the max_pivot_steps cap (frozen_cap)",
            r.frozen
        ));
    }
    if r.step_cap > 0 {
        out.push(format!(
            "{} still moving at the settling's max_steps cap (step_cap)",
            r.step_cap
        ));
    }
    if r.violations > 0 {
        out.push(format!(
            "{} contacts overlapping a disc or the floor deeper than the settling's tolerance (violations)",
            r.violations
        ));
    }
    out
}
