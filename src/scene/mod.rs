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

/// The settling method of an off-lattice scene.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub enum Settling {
    /// The paper's rule (fall, then pivot until the COM is between two contacts), with
    /// crumble's closed-form contact solvers (`src/offlattice/settle/kinematic.rs`).
    #[default]
    Kinematic,
    /// The same rule with parry2d-f64 doing the geometry: the fragment a `Compound` of
    /// balls, the fall by parry's linear shape cast against the deposit (a composite shape
    /// over a `Bvh` of the deposit), contacts by parry's contact queries; the pivot turn in
    /// closed form (`src/offlattice/settle/kinematic_parry.rs`).
    KinematicParry,
    /// As `KinematicParry`, but the pivot turn's first contact found by parry's rotational
    /// cast (`cast_shapes_nonlinear` about the pivot) instead of the closed form: it misses
    /// contacts (measured in `results/kinematic_parry.md`); kept to show where it fails.
    KinematicParryNonlinearPivot,
    /// Rule variant: the fragment rolls without slipping on its support instead of pivoting
    /// about the support's centre (`src/offlattice/settle/rolling.rs`; the README, "Rule variants").
    Rolling,
    /// Rule variant: quasi-static descent without friction: from its first contact the
    /// fragment moves along the rigid velocity that lowers its COM fastest with no contact
    /// penetrating, to the next event, until no such motion exists (the frictionless
    /// equilibrium) (`src/offlattice/settle/quasi_static.rs`; the README, "Rule variants").
    QuasiStatic,
    /// Rigid-body dynamics (rapier2d-f64; crumble built with `--features dynamics`): the
    /// fragment a dynamic body (one compound collider of its balls), released from the same pose as the
    /// kinematic rule, falls under gravity onto the deposit's discs near its path (fixed)
    /// until it sleeps (`src/offlattice/settle/dynamics/`).
    Dynamics(DynamicsParams),
}

/// Parameters of [`Settling::Dynamics`]. Lengths in mean radii, time in seconds under a
/// gravity of [`DYNAMICS_GRAVITY`] radii/s² (so a disc falls its own radius in 0.45 s).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct DynamicsParams {
    /// Time step (s).
    pub dt: f64,
    /// rapier's solver substeps per step (`num_solver_iterations`: each a step of dt/n).
    pub solver_iterations: u32,
    /// Coulomb friction coefficient of every contact (fragment and deposit alike).
    pub friction: f64,
    /// Restitution (0: perfectly inelastic).
    pub restitution: f64,
    /// Continuous collision detection of the falling fragment.
    pub ccd: bool,
    /// The body may sleep when its speed stays below this (radii/s) ...
    pub sleep_linear: f64,
    /// ... and its angular speed below this (rad/s) ...
    pub sleep_angular: f64,
    /// ... for this long (s). Asleep = settled.
    pub time_until_sleep: f64,
    /// Cap on time steps of one fragment; a fragment reaching it is frozen where it is and
    /// counted (`step_cap` in generations.csv).
    pub max_steps: u32,
    /// Rest/contact tolerance (radii): at the final pose two discs whose gap is below this
    /// (penetrations included) are in contact; it is also the bond gap of the cut of a
    /// dynamics run, and an overlap deeper than it is counted as a violation. Default from
    /// the measured resting penetrations (results/speed_accuracy.md).
    pub contact_tol: f64,
    /// Natural frequency (Hz) of rapier's soft contacts with the fixed deposit and floor.
    /// rapier's default is 60; a fragment wedged by friction between two discs pushed
    /// almost horizontally then sinks 0.02 radii into them (a monodisperse packing,
    /// `tests/regressions/dynamics_exact_ties_with_equal_discs_never_overlap.rs`); 240 cuts
    /// the largest penetration about tenfold.
    pub contact_frequency: f64,
    /// Settle the fragments of a generation speculatively in parallel, on as many lanes as
    /// the run has threads (`--threads`), each fragment in a rapier world of its own; a
    /// fragment's speculative result is kept only if no fragment committed before it since
    /// could have changed a single bit of it (the deposit's top unchanged, no new disc in a
    /// column it searched), else it is settled again on the deposit as it is. The output is
    /// byte-identical for every thread count and equal to the sequential settling with a
    /// world per fragment; it differs in its bits from `parallel: false`, which keeps one
    /// world between the fragments (`offlattice::cycles::settle_speculatively`).
    pub parallel: bool,
    /// rapier's contact recycling: a contact pair whose relative pose drifted less than
    /// 0.05 radii since its last full update keeps its old contact points instead of being
    /// recomputed (rapier's default, for speed in quasi-static scenes). Off by default:
    /// every pair recomputed every step is the unapproximated collision detection; whole
    /// runs with it on agree with it off within their seed errors
    /// (results/dynamics_convergence.md, rows "contact recycling").
    pub contact_recycling: bool,
    /// rapier's projected Gauss–Seidel iterations per substep
    /// (`num_internal_pgs_iterations`; rapier's default 1). Left out of a written scene at
    /// its default, as are the fields below.
    #[serde(skip_serializing_if = "DynamicsParams::pgs_is_default")]
    pub pgs_iterations: u32,
    /// Damping ratio of rapier's soft contacts with the fixed deposit and floor
    /// (`static_contact_softness.damping_ratio`; rapier's default 10).
    #[serde(skip_serializing_if = "DynamicsParams::damping_is_default")]
    pub contact_damping: f64,
    /// rapier's contact prediction distance (radii; `normalized_prediction_distance` at
    /// length_unit 1, rapier's default 0.02): contacts closer than this enter the solver.
    #[serde(skip_serializing_if = "DynamicsParams::prediction_is_default")]
    pub prediction_distance: f64,
    /// Where the sleep test judges the body's speed against `sleep_linear`.
    #[serde(skip_serializing_if = "SleepSpeed::is_default")]
    pub sleep_speed: SleepSpeed,
    /// Settle up to this many fragments at once in one rapier world, each meeting only the
    /// deposit, each kept only if nothing committed before it in its batch lies where its
    /// settling read the deposit (else settled again in the next batch); the fixed cost of
    /// a rapier step is then paid once per batch. 0 (the default): one fragment per world.
    /// The output depends on the batch size (which fragments share a world), never on the
    /// threads (`offlattice::cycles::parallel::settle_batched`).
    #[serde(skip_serializing_if = "DynamicsParams::batch_is_default")]
    pub batch: u32,
}

/// Where [`DynamicsParams`]' sleep test judges the speed of the body.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
pub enum SleepSpeed {
    /// The speed of the centre of mass, |v| (and |ω| against `sleep_angular`).
    #[default]
    CentreOfMass,
    /// An upper bound of the speed of the body's farthest point, |v| + |ω| r_max, with
    /// r_max the largest distance of a disc's edge from the COM (and |ω| against
    /// `sleep_angular`): a long fragment turning slowly about its COM is not slow.
    FarthestPoint,
}

impl SleepSpeed {
    fn is_default(&self) -> bool {
        *self == SleepSpeed::default()
    }
}

/// The largest `batch` of [`DynamicsParams`]: a batch's bodies and corridors are held at
/// once, and past a few thousand fragments nothing more is gained per step.
pub const MAX_BATCH: u32 = 4096;

/// The ballistic start stops this far (radii) above the closed-form first contact, and
/// rapier steps the rest of the fall: the impact itself (contact detection, CCD, the
/// solver's first contact impulse) is then rapier's as in a stepped fall. 0.1 radii is one
/// or two steps of the landing speed at the default dt, and far above rapier's contact
/// prediction distance (0.02 radii at length_unit 1 by default; `prediction_distance` is kept below this gap).
pub const BALLISTIC_GAP: f64 = 0.1;

/// Gravity of [`Settling::Dynamics`], radii/s².
pub const DYNAMICS_GRAVITY: f64 = 9.81;

impl DynamicsParams {
    /// The defaults, as a constant (for method lists).
    pub const DEFAULT: DynamicsParams = DynamicsParams {
        // rapier's default is 1/60; at 1/60 about 1 % of fragments end with a penetration
        // deeper than contact_tol (results/speed_accuracy.md), at 1/120 none measured.
        dt: 1.0 / 120.0,
        // Substeps: the cheapest count whose whole-run statistics (solid fraction,
        // fragment mass, height, capped and overlapping shares, 10 seeds) are within one
        // standard error of the finest measured at μ = 0.5 and μ = 0
        // (results/dynamics_convergence.md): frictionless, fewer substeps leave two to
        // five times as many fragments moving at the step cap. rapier's default is 4.
        solver_iterations: 8,
        friction: 0.5,
        restitution: 0.0,
        ccd: true,
        // Sleep: 0.1 s below 0.05 radii/s and 0.5 rad/s (not the strict 0.5 s: the equilibrium
        // gate keeps the shorter countdown from freezing a body not at rest). A body
        // is frozen only if it is then also in static equilibrium at its friction (the
        // equilibrium gate of the dynamics method). Chosen from the speed–accuracy chart
        // (results/speed_accuracy.md, rows `sleep`): its pose errors are those of the 0.5 s
        // sleep; ten times looser thresholds are cheaper, above all frictionless, but
        // freeze bodies up to the gate's tolerance (0.02 radii) from the bottom of a
        // pocket and raise the frictionless pose error; dt = 1/60 and 1/30 are cheaper still
        // and have twice to three times the reference's error.
        sleep_linear: 0.05,
        sleep_angular: 0.5,
        time_until_sleep: 0.1,
        max_steps: 20_000,
        contact_tol: 0.02,
        contact_frequency: 240.0,
        parallel: false,
        contact_recycling: false,
        pgs_iterations: 1,
        contact_damping: 10.0,
        prediction_distance: 0.02,
        sleep_speed: SleepSpeed::CentreOfMass,
        batch: 0,
    };

    fn batch_is_default(v: &u32) -> bool {
        *v == Self::DEFAULT.batch
    }

    fn pgs_is_default(v: &u32) -> bool {
        *v == Self::DEFAULT.pgs_iterations
    }

    fn damping_is_default(v: &f64) -> bool {
        *v == Self::DEFAULT.contact_damping
    }

    fn prediction_is_default(v: &f64) -> bool {
        *v == Self::DEFAULT.prediction_distance
    }

    pub fn validate(&self) -> Result<(), SceneError> {
        let f = |name: &str| format!("settling.Dynamics.{name}");
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 1.0) {
            return Err(SceneError::field(
                &f("dt"),
                self.dt,
                "0 < dt <= 1 (seconds)",
            ));
        }
        if !(1..=1000).contains(&self.solver_iterations) {
            return Err(SceneError::field(
                &f("solver_iterations"),
                self.solver_iterations,
                "1 ..= 1000",
            ));
        }
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(SceneError::field(
                &f("friction"),
                self.friction,
                "a finite number >= 0",
            ));
        }
        if !(0.0..=1.0).contains(&self.restitution) {
            return Err(SceneError::field(
                &f("restitution"),
                self.restitution,
                "0 ..= 1",
            ));
        }
        for (name, v) in [
            ("sleep_linear", self.sleep_linear),
            ("sleep_angular", self.sleep_angular),
            ("time_until_sleep", self.time_until_sleep),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SceneError::field(&f(name), v, "a finite number >= 0"));
            }
        }
        if self.max_steps == 0 {
            return Err(SceneError::field(&f("max_steps"), 0, ">= 1"));
        }
        if !(self.contact_frequency.is_finite() && self.contact_frequency > 0.0) {
            return Err(SceneError::field(
                &f("contact_frequency"),
                self.contact_frequency,
                "a finite frequency > 0 (Hz)",
            ));
        }
        if self.batch > MAX_BATCH {
            return Err(SceneError::field(
                &f("batch"),
                self.batch,
                &format!("0 ..= {MAX_BATCH} (fragments at once; 0: one at a time)"),
            ));
        }
        if self.batch > 0 && self.parallel {
            return Err(SceneError::field(
                &f("batch"),
                self.batch,
                "0 with `parallel: true` (batches and parallel lanes are two ways of settling in order: choose one)",
            ));
        }
        if !(1..=100).contains(&self.pgs_iterations) {
            return Err(SceneError::field(
                &f("pgs_iterations"),
                self.pgs_iterations,
                "1 ..= 100",
            ));
        }
        if !(self.contact_damping.is_finite() && self.contact_damping > 0.0) {
            return Err(SceneError::field(
                &f("contact_damping"),
                self.contact_damping,
                "a finite damping ratio > 0",
            ));
        }
        // Below the ballistic start's gap, so that the body starts outside the band where
        // rapier already makes speculative contacts.
        let most = BALLISTIC_GAP;
        if !(self.prediction_distance.is_finite()
            && self.prediction_distance > 0.0
            && self.prediction_distance < most)
        {
            return Err(SceneError::field(
                &f("prediction_distance"),
                self.prediction_distance,
                format!("0 < prediction_distance < {most} (radii: the ballistic start's gap)"),
            ));
        }
        if !(self.contact_tol.is_finite() && self.contact_tol > 0.0 && self.contact_tol < 0.5) {
            return Err(SceneError::field(
                &f("contact_tol"),
                self.contact_tol,
                "0 < contact_tol < 0.5 (radii)",
            ));
        }
        Ok(())
    }
}

impl Default for DynamicsParams {
    fn default() -> Self {
        DynamicsParams::DEFAULT
    }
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
        let kinematic = !matches!(self.settling, Settling::Dynamics(_));
        if kinematic && self.max_pivot_steps < FEW_PIVOT_STEPS {
            out.push(format!(
                "max_pivot_steps = {} is below {FEW_PIVOT_STEPS}: fragments still turning at the cap are frozen where they are, not at rest (counted as frozen_cap in generations.csv and summary.json; a 1200-disc run froze 724 fragments at 1, none at {FEW_PIVOT_STEPS})",
                self.max_pivot_steps
            ));
        }
        if let Settling::Dynamics(p) = &self.settling {
            // A body sleeps (settles) only after `time_until_sleep` below the sleep
            // speeds: with no more steps than that, none can settle before the cap.
            let sleep_steps = (p.time_until_sleep / p.dt).ceil();
            if p.max_steps as f64 <= sleep_steps {
                out.push(format!(
                    "settling.Dynamics.max_steps = {} is at most time_until_sleep / dt ({sleep_steps} steps): no fragment can fall asleep before the cap, so every one is left where the cap stops it (counted as step_cap in generations.csv and summary.json)",
                    p.max_steps
                ));
            }
        }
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
    /// Where the cells are anchored in each cycle (default: at the origin, every cycle).
    #[serde(default, skip_serializing_if = "MeshOffset::is_origin")]
    pub mesh_offset: MeshOffset<u32>,
    pub generations: u32,
    #[serde(default)]
    pub seed: u64,
    #[serde(default)]
    pub output: OutputOptions,
}

/// Where the fragmentation mesh is anchored: the cells of a cycle are
/// `[x + i·l, x + (i + 1)·l) × [y + (j − 1)·l, y + j·l)`, x wrapping round the periodic
/// side and the bottom row of cells starting at `y − l` (partial when y > 0, since
/// nothing lies below the floor). `T` is `f64` for the off-lattice model (mean radii),
/// `u32` for the lattice (sites).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub enum MeshOffset<T> {
    /// The same offset `(x, y)` in every cycle, each in `[0, l)`.
    Fixed(T, T),
    /// A new offset in each cycle, x and y independent and uniform in `[0, l)`, drawn from
    /// a stream of the seed of its own ([`crate::core::rng::Rng::mesh_offset`]), so that
    /// the release positions and angles are those of a run without it.
    Random,
}

impl Default for MeshOffset<f64> {
    fn default() -> Self {
        MeshOffset::Fixed(0.0, 0.0)
    }
}

impl Default for MeshOffset<u32> {
    fn default() -> Self {
        MeshOffset::Fixed(0, 0)
    }
}

impl<T: Default + PartialEq> MeshOffset<T> {
    /// The mesh anchored at the origin in every cycle, the default: left out of a written
    /// scene, so that a scene without the field and one with it have the same text and
    /// checkpoint hash.
    pub fn is_origin(&self) -> bool {
        matches!(self, MeshOffset::Fixed(x, y) if *x == T::default() && *y == T::default())
    }
}

impl MeshOffset<f64> {
    /// The offset of the cut that builds generation `g` of a run of `seed`, mesh `l`.
    pub fn at(&self, seed: u64, g: u32, l: f64) -> (f64, f64) {
        match *self {
            MeshOffset::Fixed(x, y) => (x, y),
            MeshOffset::Random => {
                let mut rng = crate::core::rng::Rng::mesh_offset(seed, g);
                // u < 1, but u * l may round up to l: that is the offset 0 of the next cell.
                let mut draw = || {
                    let v = rng.uniform() * l;
                    if v < l {
                        v
                    } else {
                        0.0
                    }
                };
                let x = draw();
                (x, draw())
            }
        }
    }

    fn validate(&self, l: f64) -> Result<(), SceneError> {
        if let MeshOffset::Fixed(x, y) = *self {
            for (name, v) in [("mesh_offset.x", x), ("mesh_offset.y", y)] {
                if !(v.is_finite() && v >= 0.0 && v < l) {
                    return Err(SceneError::field(
                        name,
                        v,
                        format!("0 <= offset < mesh ({l}), or mesh_offset: Random"),
                    ));
                }
            }
        }
        Ok(())
    }
}

impl MeshOffset<u32> {
    /// The offset of the cut that builds generation `g` of a run of `seed`, mesh `l`.
    pub fn at(&self, seed: u64, g: u32, l: u32) -> (u32, u32) {
        match *self {
            MeshOffset::Fixed(x, y) => (x, y),
            MeshOffset::Random => {
                let mut rng = crate::core::rng::Rng::mesh_offset(seed, g);
                let x = rng.below(l as u64) as u32;
                (x, rng.below(l as u64) as u32)
            }
        }
    }

    fn validate(&self, l: u32) -> Result<(), SceneError> {
        if let MeshOffset::Fixed(x, y) = *self {
            for (name, v) in [("mesh_offset.x", x), ("mesh_offset.y", y)] {
                if v >= l {
                    return Err(SceneError::field(
                        name,
                        v,
                        format!("0 ..= mesh - 1 ({}), or mesh_offset: Random", l - 1),
                    ));
                }
            }
        }
        Ok(())
    }
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub enum RadiusDistribution {
    /// Every disc has this radius (monodisperse).
    Fixed(f64),
    /// Uniform in [min, max].
    Uniform { min: f64, max: f64 },
    /// Gaussian of mean `mean` and standard deviation `relative_sd * mean`, truncated to
    /// `mean * (1 ± truncate_sd * relative_sd)` by redrawing.
    Gaussian {
        mean: f64,
        relative_sd: f64,
        #[serde(default = "default_truncate_sd")]
        truncate_sd: f64,
    },
}

fn default_truncate_sd() -> f64 {
    2.0
}

impl Default for RadiusDistribution {
    fn default() -> Self {
        RadiusDistribution::Gaussian {
            mean: 1.0,
            relative_sd: 0.1,
            truncate_sd: default_truncate_sd(),
        }
    }
}

impl RadiusDistribution {
    /// Smallest and largest radius the distribution can produce.
    pub fn range(&self) -> (f64, f64) {
        match *self {
            RadiusDistribution::Fixed(r) => (r, r),
            RadiusDistribution::Uniform { min, max } => (min, max),
            RadiusDistribution::Gaussian {
                mean,
                relative_sd,
                truncate_sd,
            } => (
                mean * (1.0 - truncate_sd * relative_sd),
                mean * (1.0 + truncate_sd * relative_sd),
            ),
        }
    }

    /// Mean radius of the distribution (for the Gaussian, of its untruncated form: the
    /// truncation is symmetric).
    pub fn mean(&self) -> f64 {
        match *self {
            RadiusDistribution::Fixed(r) => r,
            RadiusDistribution::Uniform { min, max } => 0.5 * (min + max),
            RadiusDistribution::Gaussian { mean, .. } => mean,
        }
    }

    pub fn sample(&self, rng: &mut crate::core::rng::Rng) -> f64 {
        match *self {
            RadiusDistribution::Fixed(r) => r,
            RadiusDistribution::Uniform { min, max } => min + (max - min) * rng.uniform(),
            RadiusDistribution::Gaussian {
                mean,
                relative_sd,
                truncate_sd,
            } => loop {
                let z = rng.normal();
                if z.abs() <= truncate_sd {
                    return mean * (1.0 + relative_sd * z);
                }
            },
        }
    }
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

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputOptions {
    /// Generations to snapshot, besides generation 0 and the last, which always are.
    #[serde(default)]
    pub snapshots: Vec<u32>,
    /// Also snapshot every this many generations (0: none).
    #[serde(default)]
    pub snapshot_every: u32,
    /// Write a PNG picture of each snapshot.
    #[serde(default = "yes")]
    pub pictures: bool,
    /// Write a checkpoint (`checkpoint.bin`, for `crumble run --resume`) every this many
    /// generations; left out: after the first generation that ends at least 60 s after the
    /// last checkpoint. A checkpoint is also written on SIGINT/SIGTERM.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint_every: Option<u32>,
    /// Also write each snapshot as VTK PolyData for ParaView (`packing_NNNN.vtp`,
    /// `lattice_NNNN.vtp`; `run/vtk.rs`).
    #[serde(default, skip_serializing_if = "is_false")]
    pub vtk: bool,
}

fn is_false(b: &bool) -> bool {
    !*b
}

fn yes() -> bool {
    true
}

impl Default for OutputOptions {
    fn default() -> Self {
        OutputOptions {
            snapshots: Vec::new(),
            snapshot_every: 0,
            pictures: true,
            checkpoint_every: None,
            vtk: false,
        }
    }
}

impl OutputOptions {
    /// Is generation `g` of a run of `last` generations snapshotted?
    pub fn is_snapshot(&self, g: u32, last: u32) -> bool {
        g == 0
            || g == last
            || self.snapshots.contains(&g)
            || (self.snapshot_every > 0 && g.is_multiple_of(self.snapshot_every))
    }

    fn validate(&self, generations: u32) -> Result<(), SceneError> {
        if self.checkpoint_every == Some(0) {
            return Err(SceneError::field(
                "output.checkpoint_every",
                0,
                ">= 1 (leave it out for a checkpoint every 60 s)",
            ));
        }
        for &g in &self.snapshots {
            if g > generations {
                return Err(SceneError::field(
                    "output.snapshots",
                    g,
                    format!("0 ..= generations ({generations}); to change both, give them together, e.g. --set generations={generations} --set 'output.snapshots=[..]'"),
                ));
            }
        }
        Ok(())
    }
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

impl Scene {
    /// Parse and validate a scene from RON text.
    pub fn from_ron(text: &str) -> Result<Scene, SceneError> {
        // A UTF-8 byte order mark (as some editors write) is not part of the scene.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let scene: Scene = ron_options()
            .from_str(text)
            .map_err(|e| parse_error(text, &e))?;
        scene.validate()?;
        Ok(scene)
    }

    /// Read a scene file; relative packing file paths are resolved against its folder.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = crate::io::input::read_text(path, "scene file").map_err(SceneError::File)?;
        let mut scene = Scene::from_ron(&text).map_err(|e| match e {
            SceneError::Parse(m) => SceneError::Parse(format!("{}:{m}", path.display())),
            other => other,
        })?;
        if scene.absolute_packing_path(path.parent().unwrap_or(Path::new("."))) {
            if let Scene::OffLattice(s) = &mut scene {
                // Read and check the packing now, so that `crumble check` reports its
                // errors (and a width taken from the file's box is filled in).
                s.resolve_packing()?;
            }
        }
        Ok(scene)
    }

    /// Make the packing file path of an off-lattice scene (`initial: File` or `Import`)
    /// absolute: a relative one is taken from `base`, then canonicalised where it exists,
    /// so that the resolved scene written to a run directory loads from anywhere. Returns
    /// whether the scene names a packing file.
    pub fn absolute_packing_path(&mut self, base: &Path) -> bool {
        let Scene::OffLattice(s) = self else {
            return false;
        };
        let p = match &mut s.initial {
            InitialPacking::File(p) => p,
            InitialPacking::Import(i) => &mut i.path,
            _ => return false,
        };
        if p.is_relative() {
            *p = base.join(&*p);
        }
        if let Ok(abs) = std::fs::canonicalize(&*p) {
            *p = abs;
        }
        true
    }

    pub fn default_scene() -> Scene {
        Scene::from_ron(DEFAULT_SCENE).expect("the embedded default scene is valid")
    }

    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::default().extensions(
            ron::extensions::Extensions::IMPLICIT_SOME
                | ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES,
        );
        ron_options()
            .to_string_pretty(self, config)
            .expect("a scene serialises")
    }

    pub fn generations(&self) -> u32 {
        match self {
            Scene::OffLattice(s) => s.generations,
            Scene::Lattice(s) => s.generations,
        }
    }

    pub fn seed(&self) -> u64 {
        match self {
            Scene::OffLattice(s) => s.seed,
            Scene::Lattice(s) => s.seed,
        }
    }

    pub fn output(&self) -> &OutputOptions {
        match self {
            Scene::OffLattice(s) => &s.output,
            Scene::Lattice(s) => &s.output,
        }
    }

    pub fn validate(&self) -> Result<(), SceneError> {
        match self {
            Scene::OffLattice(s) => s.validate(),
            Scene::Lattice(s) => s.validate(),
        }
    }

    /// Apply every `key=value` override, then validate the result once, so that coupled
    /// fields (width and mesh, generations and snapshots, initial and discs) change
    /// together. On any error `self` is left as it was.
    pub fn apply_overrides(&mut self, overrides: &[String]) -> Result<(), SceneError> {
        let mut s = self.clone();
        for o in overrides {
            s.set(o)?;
        }
        s.validate()?;
        if let Scene::OffLattice(o) = &s {
            // A packing file is read and checked, as `Scene::load` does.
            o.given_discs()?;
        }
        *self = s;
        Ok(())
    }

    /// Apply one `key=value` override, without validating (see [`Scene::apply_overrides`],
    /// which validates once after all of them). The value is RON of the field's type. A
    /// relative `File(..)` path is taken from the working directory and recorded absolute.
    pub fn set(&mut self, assignment: &str) -> Result<(), SceneError> {
        let (key, value) = assignment.split_once('=').ok_or_else(|| {
            SceneError::Override(format!(
                "override `{assignment}` is not of the form key=value"
            ))
        })?;
        let (key, value) = (key.trim(), value.trim());
        fn parse<T: serde::de::DeserializeOwned>(key: &str, value: &str) -> Result<T, SceneError> {
            ron_options().from_str(value).map_err(|e| {
                // An integer out of its type's range names the field and its range, as
                // the error of the same value in a scene file does: the key itself, or
                // the field inside the value (`settling=Dynamics(max_steps: -1)`).
                let field = matches!(e.code, ron::Error::IntegerOutOfBounds).then(|| {
                    integer_out_of_bounds_field(value, &e)
                        .unwrap_or_else(|| key.rsplit('.').next().unwrap_or(key).to_string())
                });
                match field {
                    Some(f) => SceneError::Override(format!(
                        "override `{key}={value}`: {e}: field `{f}` (allowed {})",
                        integer_allowed(&f)
                    )),
                    None => SceneError::Override(format!("override `{key}={value}`: {e}")),
                }
            })
        }
        let unknown = |fields: &str| {
            SceneError::Override(format!(
                "override `{key}`: no such field in this scene; fields: {fields}"
            ))
        };
        if let Some(field) = key.strip_prefix("output.") {
            let output = match self {
                Scene::OffLattice(s) => &mut s.output,
                Scene::Lattice(s) => &mut s.output,
            };
            match field {
                "snapshots" => output.snapshots = parse(key, value)?,
                "snapshot_every" => output.snapshot_every = parse(key, value)?,
                "pictures" => output.pictures = parse(key, value)?,
                "checkpoint_every" => output.checkpoint_every = Some(parse(key, value)?),
                "vtk" => output.vtk = parse(key, value)?,
                _ => return Err(unknown(OUTPUT_FIELDS)),
            }
            return Ok(());
        }
        match self {
            Scene::OffLattice(s) => match key {
                "discs" => s.discs = Some(parse(key, value)?),
                "radius" => s.radius = parse(key, value)?,
                // Integers are accepted for the lengths, as written on a command line.
                "width" => s.width = parse_f64(key, value)?,
                "mesh" => s.mesh = parse_f64(key, value)?,
                "mesh_offset" => s.mesh_offset = parse(key, value)?,
                "initial" => s.initial = resolve_from_cwd(parse(key, value)?),
                "generations" => s.generations = parse(key, value)?,
                "seed" => s.seed = parse(key, value)?,
                "max_pivot_steps" => s.max_pivot_steps = parse(key, value)?,
                "own_disc_pivot" => s.own_disc_pivot = parse(key, value)?,
                "settling" => s.settling = parse(key, value)?,
                _ => return Err(unknown(&format!("discs, radius, width, mesh, mesh_offset, initial, generations, seed, max_pivot_steps, own_disc_pivot, settling, {OUTPUT_FIELDS}"))),
            },
            Scene::Lattice(s) => match key {
                "particles" => s.particles = parse(key, value)?,
                "width" => s.width = parse(key, value)?,
                "mesh" => s.mesh = parse(key, value)?,
                "mesh_offset" => s.mesh_offset = parse(key, value)?,
                "generations" => s.generations = parse(key, value)?,
                "seed" => s.seed = parse(key, value)?,
                _ => return Err(unknown(&format!("particles, width, mesh, mesh_offset, generations, seed, {OUTPUT_FIELDS}"))),
            },
        }
        Ok(())
    }
}

/// A packing file named on the command line: relative to the working directory, recorded
/// absolute (as [`Scene::load`] records one named in a scene file).
fn resolve_from_cwd(initial: InitialPacking) -> InitialPacking {
    match initial {
        InitialPacking::File(p) => {
            let p = if p.is_relative() {
                std::env::current_dir().map(|d| d.join(&p)).unwrap_or(p)
            } else {
                p
            };
            InitialPacking::File(std::fs::canonicalize(&p).unwrap_or(p))
        }
        other => other,
    }
}

/// RON's error, with the field named when RON does not say it (an integer out of the
/// range of its type: "Integer is out of bounds").
fn parse_error(text: &str, e: &ron::error::SpannedError) -> SceneError {
    let mut m = e.to_string();
    if let Some(field) = integer_out_of_bounds_field(text, e) {
        m = format!("{m}: field `{field}` (allowed {})", integer_allowed(&field));
    }
    SceneError::Parse(m)
}

/// The field of an "Integer is out of bounds" error of RON (which names none), found in
/// the text before the error's position; None for other errors.
pub fn integer_out_of_bounds_field(text: &str, e: &ron::error::SpannedError) -> Option<String> {
    if !matches!(e.code, ron::Error::IntegerOutOfBounds) {
        return None;
    }
    field_before(text, e.position.line, e.position.col)
}

/// The allowed range of an integer field of a scene, in words.
pub fn integer_allowed(field: &str) -> String {
    match field {
        "discs" => format!("1 ..= {MAX_DISCS}"),
        "particles" => format!("1 ..= {MAX_PARTICLES}"),
        "seed" => format!("0 ..= {}", u64::MAX),
        "width" | "mesh" | "generations" | "snapshot_every" | "snapshots" | "checkpoint_every" => {
            format!("0 ..= {}", u32::MAX)
        }
        // The ranges the scene's checks allow (validate), so that both errors agree.
        "max_pivot_steps" | "max_steps" => format!("1 ..= {}", u32::MAX),
        "solver_iterations" => "1 ..= 1000".into(),
        "pgs_iterations" => "1 ..= 100".into(),
        "batch" => format!("0 ..= {MAX_BATCH}"),
        _ => "the range of the field's integer type".into(),
    }
}

/// The name of the field whose value ends at or before 1-based (line, col): the
/// identifier before the last `:` (the value's digits, sign and spaces skipped).
fn field_before(text: &str, line: usize, col: usize) -> Option<String> {
    let mut offset = 0;
    for (i, l) in text.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            offset += l
                .char_indices()
                .nth(col.saturating_sub(1))
                .map_or(l.len(), |c| c.0);
            break;
        }
        offset += l.len();
    }
    let mut head = text.get(..offset.min(text.len()))?;
    // The value's digits, sign, list brackets and spaces, and the variants it is wrapped
    // in (`seeds: Count(-3)`, `seeds: List([1, -2])`).
    loop {
        head = head
            .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || "+-_.[], \t\r\n".contains(c));
        match head.strip_suffix('(') {
            Some(h) => head = h,
            None => break,
        }
    }
    let head = head.strip_suffix(':')?.trim_end();
    let start = head
        .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .map_or(0, |i| i + 1);
    let name = &head[start..];
    (!name.is_empty()).then(|| name.to_string())
}

/// The `--set` keys of [`OutputOptions`], shared by both models.
const OUTPUT_FIELDS: &str =
    "output.snapshots, output.snapshot_every, output.pictures, output.checkpoint_every, output.vtk";

/// RON as crumble reads it: `discs: 20000` for an optional field (no `Some(..)` needed),
/// `OffLattice(discs: ..)` for the model variant (no inner parentheses).
fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(
        ron::extensions::Extensions::IMPLICIT_SOME
            | ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES,
    )
}

fn parse_f64(key: &str, value: &str) -> Result<f64, SceneError> {
    value
        .parse::<f64>()
        .map_err(|e| SceneError::Override(format!("override `{key}={value}`: not a number: {e}")))
}

impl OffLatticeScene {
    pub fn validate(&self) -> Result<(), SceneError> {
        match self.radius {
            RadiusDistribution::Fixed(r) => check_positive_finite("radius", r)?,
            RadiusDistribution::Uniform { min, max } => {
                check_positive_finite("radius.min", min)?;
                if !(max.is_finite() && max >= min) {
                    return Err(SceneError::field(
                        "radius.max",
                        max,
                        format!(">= radius.min ({min})"),
                    ));
                }
            }
            RadiusDistribution::Gaussian {
                mean,
                relative_sd,
                truncate_sd,
            } => {
                check_positive_finite("radius.mean", mean)?;
                if !(relative_sd.is_finite() && (0.0..0.5).contains(&relative_sd)) {
                    return Err(SceneError::field(
                        "radius.relative_sd",
                        relative_sd,
                        "0 <= relative_sd < 0.5",
                    ));
                }
                if !(truncate_sd.is_finite()
                    && truncate_sd > 0.0
                    && truncate_sd * relative_sd < 0.9)
                {
                    return Err(SceneError::field(
                        "radius.truncate_sd",
                        truncate_sd,
                        "> 0, with truncate_sd * relative_sd < 0.9 (radii stay positive)",
                    ));
                }
            }
        }
        check_mean_radius("radius", self.radius.mean())?;
        // A width taken from an imported file's box is filled in when the file is read.
        let width_from_file = matches!(&self.initial, InitialPacking::Import(i)
            if i.width == crate::io::import::WidthFrom::FromBox && self.width == 0.0);
        if !width_from_file {
            check_positive_finite("width", self.width)?;
        }
        check_positive_finite("mesh", self.mesh)?;
        // The largest radius: of the listed discs when the scene lists them; a packing
        // file's own radii are checked when it is read ([`OffLatticeScene::given_discs`]),
        // not against the scene's `radius` distribution.
        let rmax = match &self.initial {
            InitialPacking::Discs(list) if !list.is_empty() => {
                Some(list.iter().fold(0.0f64, |m, d| m.max(d.2)))
            }
            InitialPacking::File(_) | InitialPacking::Import(_) => None,
            _ => Some(self.radius.range().1),
        };
        if let Some(rmax) = rmax {
            self.check_sizes(rmax)?;
        }
        match &self.initial {
            InitialPacking::Sedimentation => match self.discs {
                None => {
                    return Err(SceneError::field(
                        "discs",
                        "(missing)",
                        format!("1 ..= {MAX_DISCS}; required for Sedimentation"),
                    ))
                }
                Some(n) if n == 0 || n > MAX_DISCS => {
                    return Err(SceneError::field("discs", n, format!("1 ..= {MAX_DISCS}")))
                }
                _ => {}
            },
            InitialPacking::Discs(list) => {
                check_listed_discs("initial", list, self.width)?;
                let mean = list.iter().map(|d| d.2).sum::<f64>() / list.len() as f64;
                check_mean_radius("initial (mean radius of the given discs)", mean)?;
                if let Some(n) = self.discs {
                    if n != list.len() {
                        return Err(SceneError::field(
                            "discs",
                            n,
                            format!("the number of discs listed in `initial` ({})", list.len()),
                        ));
                    }
                }
            }
            InitialPacking::File(_) => {}
            InitialPacking::Import(i) => i.validate()?,
        }
        self.mesh_offset.validate(self.mesh)?;
        if self.max_pivot_steps == 0 {
            return Err(SceneError::field("max_pivot_steps", 0, ">= 1"));
        }
        if let Settling::Dynamics(p) = &self.settling {
            p.validate()?;
            if !cfg!(feature = "dynamics") {
                return Err(SceneError::field(
                    "settling",
                    "Dynamics(..)",
                    "Kinematic: this crumble was built without rigid-body dynamics; build with `--features dynamics` (e.g. `cargo run --release --features dynamics -- run SCENE`)",
                ));
            }
        }
        self.output.validate(self.generations)
    }

    /// The smallest radius a sedimentation draws, against what f64 coordinates in a
    /// container this wide resolve ([`crate::core::tolerances::min_radius`]). Checked
    /// after the memory estimate: a container too wide for the memory is refused as such.
    pub fn check_radius_floor(&self) -> Result<(), SceneError> {
        if !matches!(self.initial, InitialPacking::Sedimentation) {
            return Ok(());
        }
        let rmin = self.radius.range().0;
        if rmin > crate::core::tolerances::min_radius(self.width) {
            return Ok(());
        }
        let field = match self.radius {
            RadiusDistribution::Fixed(_) => "radius",
            RadiusDistribution::Uniform { .. } => "radius.min",
            RadiusDistribution::Gaussian { .. } => {
                "radius (its smallest, mean * (1 - truncate_sd * relative_sd))"
            }
        };
        Err(SceneError::field(
            field,
            crate::core::tolerances::short(rmin),
            crate::core::tolerances::min_radius_allowed(self.width),
        ))
    }

    /// The import spec of a `File` or `Import` packing (None otherwise).
    pub fn import_spec(&self) -> Option<crate::io::import::Import> {
        match &self.initial {
            InitialPacking::File(p) => Some(crate::io::import::Import::legacy_file(p)),
            InitialPacking::Import(i) => Some(i.clone()),
            _ => None,
        }
    }

    pub(crate) fn check_disc_count(&self, len: usize) -> Result<(), SceneError> {
        if let Some(n) = self.discs {
            if n != len {
                return Err(SceneError::field(
                    "discs",
                    n,
                    format!("the number of discs in the packing ({len})"),
                ));
            }
        }
        Ok(())
    }

    /// The mesh and the width against the largest disc radius `rmax`.
    pub fn check_sizes(&self, rmax: f64) -> Result<(), SceneError> {
        if self.mesh < 2.0 * rmax {
            return Err(SceneError::field(
                "mesh",
                self.mesh,
                format!(">= one largest disc diameter ({})", 2.0 * rmax),
            ));
        }
        let cells = self.width / self.mesh;
        if (cells - cells.round()).abs() > MESH_MULTIPLE_TOL * cells.max(1.0) || cells.round() < 1.0
        {
            return Err(SceneError::field(
                "width",
                self.width,
                format!(
                    "a whole multiple of mesh ({}); width / mesh = {cells}",
                    self.mesh
                ),
            ));
        }
        // A fragment spans at most a mesh cell's diagonal plus a disc diameter; turned any
        // way it must not meet its own periodic image.
        let min_width = self.mesh * std::f64::consts::SQRT_2 + 4.0 * rmax;
        if self.width < min_width {
            return Err(SceneError::field(
                "width",
                self.width,
                format!(">= mesh * sqrt(2) + 2 largest diameters ({min_width:.3}), so that a fragment never meets its own periodic image"),
            ));
        }
        Ok(())
    }

    /// Smallest and largest radius in this scene (listed or file discs included).
    pub fn radius_range(&self, discs: &[(f64, f64, f64)]) -> (f64, f64) {
        if discs.is_empty() {
            return self.radius.range();
        }
        discs.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), d| {
            (lo.min(d.2), hi.max(d.2))
        })
    }
}

/// Check discs given by the user (scene list or packing file): finite, radius > 0,
/// centre at or above its radius (above the floor), x inside [0, width).
pub fn check_listed_discs(
    field: &str,
    discs: &[(f64, f64, f64)],
    width: f64,
) -> Result<(), SceneError> {
    if discs.is_empty() {
        return Err(SceneError::field(
            field,
            "[] (no discs)",
            "at least one disc",
        ));
    }
    for (i, &(x, y, r)) in discs.iter().enumerate() {
        let name = format!("{field}[{i}]");
        if !(r.is_finite() && r > 0.0) {
            return Err(SceneError::field(
                &format!("{name}.r"),
                r,
                "a finite radius > 0",
            ));
        }
        if r <= crate::core::tolerances::min_radius(width) {
            return Err(SceneError::field(
                &format!("{name}.r"),
                crate::core::tolerances::short(r),
                crate::core::tolerances::min_radius_allowed(width),
            ));
        }
        if !(x.is_finite() && (0.0..width).contains(&x)) {
            return Err(SceneError::field(
                &format!("{name}.x"),
                x,
                format!("0 <= x < width ({width})"),
            ));
        }
        // Contact tolerance: a disc resting on the floor has y = r up to rounding.
        if !(y.is_finite() && y >= r - crate::core::tolerances::CONTACT_TOL) {
            return Err(SceneError::field(
                &format!("{name}.y"),
                y,
                format!(">= its radius ({r}): above the floor"),
            ));
        }
    }
    Ok(())
}

impl LatticeScene {
    pub fn validate(&self) -> Result<(), SceneError> {
        if self.particles == 0 || self.particles > MAX_PARTICLES {
            return Err(SceneError::field(
                "particles",
                self.particles,
                format!("1 ..= {MAX_PARTICLES}"),
            ));
        }
        // The lattice model stores fragment sites as 16-bit offsets inside their cell.
        if self.mesh == 0 || self.mesh > u16::MAX as u32 {
            return Err(SceneError::field(
                "mesh",
                self.mesh,
                format!("1 ..= {}", u16::MAX),
            ));
        }
        if self.width == 0 || !self.width.is_multiple_of(self.mesh) {
            return Err(SceneError::field(
                "width",
                self.width,
                format!("a whole multiple of mesh ({}), >= mesh", self.mesh),
            ));
        }
        self.mesh_offset.validate(self.mesh)?;
        self.output.validate(self.generations)
    }
}
