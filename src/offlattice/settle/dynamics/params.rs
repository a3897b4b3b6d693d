//! The parameters of the rigid-body dynamics settling (`settling: Dynamics(...)` in a
//! scene), their defaults and their validation: the tunables of the solver, named and
//! bounded here so a scene file can set them and `crumble check` can refuse a value before
//! a run starts.

use crate::scene::{MethodSettings, OffLatticeScene, SceneError};
use serde::{Deserialize, Serialize};

/// Parameters of `settling: Dynamics(...)`. Lengths in mean radii, time in seconds under a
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

/// The most substeps per step: rapier's cost grows with them, and past a few hundred a
/// step of the default dt is shorter than anything a resting fragment resolves.
pub const MAX_SOLVER_ITERATIONS: u32 = 1000;

/// The most PGS iterations per substep: substeps, not inner iterations, are what
/// converges the whole-run statistics (results/dynamics_convergence.md).
pub const MAX_PGS_ITERATIONS: u32 = 100;

/// The largest `batch` of [`DynamicsParams`]: a batch's bodies and corridors are held at
/// once, and past a few thousand fragments nothing more is gained per step.
pub const MAX_BATCH: u32 = 4096;

/// The ballistic start stops this far (radii) above the closed-form first contact, and
/// rapier steps the rest of the fall: the impact itself (contact detection, CCD, the
/// solver's first contact impulse) is then rapier's as in a stepped fall. 0.1 radii is one
/// or two steps of the landing speed at the default dt, and far above rapier's contact
/// prediction distance (0.02 radii at length_unit 1 by default; `prediction_distance` is kept below this gap).
pub const BALLISTIC_GAP: f64 = 0.1;

/// Gravity of the dynamics settling, radii/s².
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

    fn check_ranges(&self) -> Result<(), SceneError> {
        let f = |name: &str| format!("settling.Dynamics.{name}");
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 1.0) {
            return Err(SceneError::field(
                &f("dt"),
                self.dt,
                "0 < dt <= 1 (seconds)",
            ));
        }
        if !(1..=MAX_SOLVER_ITERATIONS).contains(&self.solver_iterations) {
            return Err(SceneError::field(
                &f("solver_iterations"),
                self.solver_iterations,
                format!("1 ..= {MAX_SOLVER_ITERATIONS}"),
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
        if !(1..=MAX_PGS_ITERATIONS).contains(&self.pgs_iterations) {
            return Err(SceneError::field(
                &f("pgs_iterations"),
                self.pgs_iterations,
                format!("1 ..= {MAX_PGS_ITERATIONS}"),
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

impl MethodSettings for DynamicsParams {
    fn name(&self) -> &'static str {
        "Dynamics"
    }

    fn params(&self) -> Option<&dyn erased_serde::Serialize> {
        Some(self)
    }

    fn validate(&self) -> Result<(), SceneError> {
        self.check_ranges()?;
        if !cfg!(feature = "dynamics") {
            return Err(SceneError::field(
                "settling",
                "Dynamics(..)",
                "Kinematic: this crumble was built without rigid-body dynamics; build with `--features dynamics` (e.g. `cargo run --release --features dynamics -- run SCENE`)",
            ));
        }
        Ok(())
    }

    fn warnings(&self, _scene: &OffLatticeScene) -> Vec<String> {
        // A body sleeps (settles) only after `time_until_sleep` below the sleep speeds:
        // with no more steps than that, none can settle before the cap.
        let sleep_steps = (self.time_until_sleep / self.dt).ceil();
        if self.max_steps as f64 <= sleep_steps {
            vec![format!(
                "settling.Dynamics.max_steps = {} is at most time_until_sleep / dt ({sleep_steps} steps): no fragment can fall asleep before the cap, so every one is left where the cap stops it (counted as step_cap in generations.csv and summary.json)",
                self.max_steps
            )]
        } else {
            Vec::new()
        }
    }

    fn integer_allowed(&self, field: &str) -> Option<String> {
        // The ranges of `check_ranges`, so that both errors agree.
        Some(match field {
            "max_steps" => format!("1 ..= {}", u32::MAX),
            "solver_iterations" => format!("1 ..= {MAX_SOLVER_ITERATIONS}"),
            "pgs_iterations" => format!("1 ..= {MAX_PGS_ITERATIONS}"),
            "batch" => format!("0 ..= {MAX_BATCH}"),
            _ => return None,
        })
    }

    fn uses_pivot_steps(&self) -> bool {
        false
    }
}
