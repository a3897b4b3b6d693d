//! The initial packing of the off-lattice model: random sequential sedimentation of single
//! discs by the settling rule (Visscher & Bolsterli 1972), or discs given by the user (a
//! file of `x,y,r` rows, or a list in the scene), checked for overlaps.

use crate::offlattice::deposit::Deposit;
use crate::offlattice::settling::{method_for, settle_into, Fragment, Release, Rest};
use crate::output::Progress;
use crate::rng::Rng;
use crate::scene::{OffLatticeScene, SceneError};

/// How the settlings of a phase ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RestCounts {
    pub stable: u64,
    pub hanging: u64,
    pub jammed: u64,
    pub frozen: u64,
    pub pivots: u64,
    pub own_disc_pivots: u64,
    pub jammed_hooked: u64,
    /// Dynamics fragments still awake at the step cap.
    pub step_cap: u64,
    /// Settled fragments with a disc below the floor or overlapping the deposit by more
    /// than the method's tolerance.
    pub violations: u64,
}

impl RestCounts {
    pub fn add(&mut self, rest: Rest, steps: crate::offlattice::settling::Steps) {
        match rest {
            Rest::Stable => self.stable += 1,
            Rest::Hanging => self.hanging += 1,
            Rest::Jammed => self.jammed += 1,
            Rest::Frozen => self.frozen += 1,
            Rest::StepCap => self.step_cap += 1,
        }
        self.pivots += steps.pivots as u64;
        self.own_disc_pivots += steps.own_disc_pivots as u64;
        self.jammed_hooked += steps.hooked as u64;
    }
}

/// Build the initial packing into an empty container; returns it with the rest counts of
/// the sedimentation (all zero for given discs).
pub fn initial_packing(
    scene: &OffLatticeScene,
    given: Option<&[(f64, f64, f64)]>,
    rmax: f64,
    progress: &mut Progress,
) -> Result<(Deposit, RestCounts), SceneError> {
    let mut counts = RestCounts::default();
    match given {
        Some(discs) => {
            let mut dep = Deposit::with_capacity(scene.width, rmax, discs.len());
            for &(x, y, r) in discs {
                dep.insert(x, y, r);
            }
            progress.inc(discs.len() as u64);
            Ok((dep, counts))
        }
        None => {
            let n = scene
                .discs
                .expect("validated: discs given for sedimentation");
            let mut rng = Rng::new(scene.seed, 0);
            let mut dep = Deposit::with_capacity(scene.width, rmax, n);
            let mut settler = method_for(scene);
            let mut frag = Fragment {
                discs: vec![(0.0, 0.0, 1.0)],
            };
            for k in 0..n {
                frag.discs[0].2 = scene.radius.sample(&mut rng);
                let x = rng.uniform() * scene.width;
                let first = dep.len();
                let out = settle_into(&mut *settler, &frag, Release { x, angle: 0.0 }, &mut dep);
                counts.add(out.rest, out.steps);
                counts.violations += crate::offlattice::overlaps::has_violation(
                    settler.world(),
                    &dep,
                    first,
                    settler.tolerance(),
                ) as u64;
                if k % 4096 == 4095 {
                    progress.inc(4096);
                }
            }
            progress.inc((n % 4096) as u64);
            Ok((dep, counts))
        }
    }
}
