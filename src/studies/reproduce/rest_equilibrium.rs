//! Every rest state of one run checked against the static equilibrium of a model: the
//! equilibrium pass of `crumble rule-variants` (`RUNS/<slug>/equilibrium.json`), apart
//! from the comparison that tabulates it.

use crate::io::output::Progress;
use crate::offlattice::checks::rest_check::{EquilibriumModel, Tally};
use crate::offlattice::cycles::{bond_gap_for, Simulation};
use crate::scene::Scene;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// The equilibrium check of one variant (`RUNS/<slug>/equilibrium.json`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct EquilibriumResult {
    /// The scene run (RON).
    pub scene: String,
    pub model: EquilibriumModel,
    /// Gap below which a pair is a contact (the method's contact tolerance).
    pub contact_tol: f64,
    pub tally: Tally,
    pub seconds: f64,
}

/// Run `scene` and check every fragment settled in generations 1..=G against `model`.
pub fn equilibrium_pass(
    scene: &Scene,
    model: EquilibriumModel,
) -> Result<EquilibriumResult, String> {
    let Scene::OffLattice(s) = scene else {
        return Err("rule-variants: the equilibrium run needs an off-lattice scene".into());
    };
    let t0 = Instant::now();
    let mut progress = Progress::new("rule-variants equilibrium", 0, "discs", true);
    let (mut sim, _) = Simulation::new(s, &mut progress).map_err(|e| e.to_string())?;
    let tol = bond_gap_for(s);
    let mut tally = Tally::default();
    for g in 1..=s.generations {
        sim.generation_observed(g, &mut |st| tally.observe(st, model, tol));
    }
    Ok(EquilibriumResult {
        scene: scene.to_ron(),
        model,
        contact_tol: tol,
        tally,
        seconds: t0.elapsed().as_secs_f64(),
    })
}
