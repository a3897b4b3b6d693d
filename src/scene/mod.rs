//! Scenes: what a run simulates, read from RON and checked before anything runs.
//!
//! A scene file names its model first:
//!
//! ```ron
//! OffLattice(discs: 20000, width: 200.0, mesh: 20.0, generations: 30, seed: 1)
//! Lattice(particles: 4194304, width: 4096, mesh: 32, generations: 100, seed: 1)
//! ```
//!
//! Unknown fields are rejected by the parser (with RON's line and column); every value is
//! then checked by [`Scene::validate`], whose errors name the field, the value and the
//! allowed range. `--set key=value` overrides go through [`Scene::apply_overrides`], which
//! applies each with [`Scene::set`] (the value parsed as RON of the field's own type), then
//! validates the result once, so that coupled fields change together.

use crate::core::tolerances::MESH_MULTIPLE_TOL;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

mod mesh_offset;
mod output;
mod parse;
mod radius;
mod settling;
mod validate;

pub use mesh_offset::*;
pub use output::*;
pub use parse::*;
pub use radius::*;
pub use settling::*;
pub use validate::*;

/// The scene compiled into the binary: what `cargo run --release` runs.
pub const DEFAULT_SCENE: &str = include_str!("../../scenes/default.ron");

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub enum Scene {
    OffLattice(OffLatticeScene),
    Lattice(LatticeScene),
}

/// The off-lattice model of the paper: polydisperse discs, mean radius 1.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OffLatticeScene {
    /// Number of discs. Required for `Sedimentation`; for `File` and `Discs` it may be left
    /// out, and must equal the number of discs given if it is not.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub discs: Option<usize>,
    /// Radius distribution; default: Gaussian, mean 1, 10 % relative standard deviation.
    #[serde(default)]
    pub radius: RadiusDistribution,
    /// Container width in mean radii; a whole multiple of `mesh`. May be left out for an
    /// `Import` with `width: FromBox` (then taken from the file's box).
    #[serde(default)]
    pub width: f64,
    #[serde(default)]
    pub boundary: Boundary,
    #[serde(default)]
    pub initial: InitialPacking,
    /// Mesh size l of the fragmentation, in mean radii.
    pub mesh: f64,
    /// Where the mesh is anchored in each cycle (default: at the origin, every cycle).
    #[serde(default, skip_serializing_if = "MeshOffset::is_origin")]
    pub mesh_offset: MeshOffset<f64>,
    /// Fragmentation–reagglomeration cycles; 0 runs the initial packing only.
    pub generations: u32,
    #[serde(default)]
    pub seed: u64,
    #[serde(default)]
    pub output: OutputOptions,
    /// Cap on pivot steps of one fragment; a fragment reaching it is frozen and counted.
    #[serde(default = "default_max_pivot_steps")]
    pub max_pivot_steps: u32,
    /// When the turn about a deposited disc is blocked at once, turn about the centre of
    /// the fragment's own disc of that contact instead (an extension of the rule, see the
    /// README).
    #[serde(default = "yes")]
    pub own_disc_pivot: bool,
    /// How a fragment settles: every method plugs into the seam
    /// [`crate::offlattice::settle::SettlingMethod`]. Default: the closed-form kinematic rule.
    #[serde(default)]
    pub settling: Settling,
}

/// Below this `max_pivot_steps`, the cap freezes fragments that are still turning: in
/// `scenes/dynamics_small.ron` with the kinematic rule (1200 discs, width 60, mesh 10,
/// 3 generations) a cap of 1 froze 724 fragments, 3 froze 58, 10 froze 1, 30 and above
/// none. A smaller cap is allowed (to study the cap), and `crumble check` warns.
pub const FEW_PIVOT_STEPS: u32 = 30;

impl OffLatticeScene {
    /// Settings that leave fragments unsettled (frozen or still moving at a cap), in
    /// words, for `crumble check`: each certain or measured, never a guess at the physics.
    pub fn settling_warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.settling.settings().uses_pivot_steps() && self.max_pivot_steps < FEW_PIVOT_STEPS {
            out.push(format!(
                "max_pivot_steps = {} is below {FEW_PIVOT_STEPS}: fragments still turning at the cap are frozen where they are, not at rest (counted as frozen_cap in generations.csv and summary.json; a 1200-disc run froze 724 fragments at 1, none at {FEW_PIVOT_STEPS})",
                self.max_pivot_steps
            ));
        }
        out.extend(self.settling.settings().warnings(self));
        out
    }
}

fn default_max_pivot_steps() -> u32 {
    10_000
}

/// The lattice model of the paper: unit sites on a periodic square lattice.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LatticeScene {
    /// Number of occupied sites (particles).
    pub particles: u64,
    /// Lattice width in sites; a whole multiple of `mesh`.
    pub width: u32,
    /// Cell size l of the fragmentation, in sites.
    pub mesh: u32,
    /// Where the cells are anchored in each cycle (default: a random offset drawn in each cycle,
    /// the reading whose relaxation time grows as the paper says; see [`MeshOffset`]).
    /// Always written: a lattice scene crumble wrote without it ran the fixed mesh, the
    /// default then ([`Scene::from_recorded_ron`]).
    #[serde(default)]
    pub mesh_offset: MeshOffset<u32>,
    pub generations: u32,
    #[serde(default)]
    pub seed: u64,
    #[serde(default)]
    pub output: OutputOptions,
}

/// Lateral boundary of the container. Only periodic sides are modelled (as in the paper).
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub enum Boundary {
    #[default]
    Periodic,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub enum InitialPacking {
    /// Random sequential sedimentation of single discs by the settling rule.
    #[default]
    Sedimentation,
    /// A file of `x,y,r` rows (a header line is allowed), path relative to the scene file.
    File(PathBuf),
    /// Discs listed in the scene, as `(x, y, r)`.
    Discs(Vec<(f64, f64, f64)>),
    /// A packing written by another program (CSV, LAMMPS/LIGGGHTS dump, columns), brought
    /// into the scene's frame: see [`crate::io::import::Import`].
    Import(crate::io::import::Import),
}

pub use crate::core::error::SceneError;

fn check_positive_finite(field: &str, v: f64) -> Result<(), SceneError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SceneError::field(field, v, "a finite number > 0"))
    }
}

/// Allowed mean disc radius. Lengths are in mean radii, so the mean radius is 1 up to this
/// factor of 2 either way; the analysis samples the surface on columns
/// [`crate::offlattice::model::analysis::SURFACE_COLUMN_WIDTH`] = 1 wide, which discs much smaller
/// than that slip between (a scene of radius 0.001 would report height 0).
pub const MEAN_RADIUS_RANGE: (f64, f64) = (0.5, 2.0);

pub(crate) fn check_mean_radius(field: &str, mean: f64) -> Result<(), SceneError> {
    let (lo, hi) = MEAN_RADIUS_RANGE;
    if mean.is_finite() && (lo..=hi).contains(&mean) {
        Ok(())
    } else {
        // Exponent form for extreme values (Display writes 1e-300 with 300 zeros).
        let shown = if mean != 0.0 && !(1e-4..1e15).contains(&mean.abs()) {
            format!("{mean:e}")
        } else {
            mean.to_string()
        };
        Err(SceneError::field(
            field,
            shown,
            format!(
                "a mean radius in {lo} ..= {hi} (lengths are in mean radii: the mean radius is 1)"
            ),
        ))
    }
}

/// Largest number of discs or sites a scene may ask for (memory, not physics, sets it).
pub const MAX_DISCS: usize = 50_000_000;
pub const MAX_PARTICLES: u64 = 1 << 30;
