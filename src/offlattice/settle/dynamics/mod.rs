//! Settling by rigid-body dynamics (feature `dynamics`, rapier2d-f64): the cross-check of
//! the kinematic rule.
//!
//! The fragment is one dynamic rigid body with a ball collider per disc, all of density 1
//! (mass ∝ r², the kinematic rule's COM), released from the kinematic rule's release pose
//! ([`release_pose`]: the same random numbers give the same start), with zero velocity,
//! under gravity [`crate::scene::DYNAMICS_GRAVITY`]. The deposit's discs near its path are fixed
//! colliders ([`world`]: a corridor around the fall column, grown when the body nears its
//! edges). It is settled when rapier puts it to sleep (speed below the scene's thresholds
//! for `time_until_sleep`); it is then frozen into the deposit at its final pose. A body
//! still awake after `max_steps` steps is frozen where it is and reported as
//! [`Rest::StepCap`] (counted in generations.csv's `step_cap`), never silently kept.
//!
//! Resting contacts are worked out from the final pose geometrically, with the scene's
//! `contact_tol` (rapier's contact manifolds can be stale after sleep: contact recycling
//! keeps points up to 0.05 radii away, or an empty list;
//! `tests/issue_7_dynamics_stale_contacts_after_sleep.rs`).

pub mod world;

use crate::offlattice::model::deposit::Deposit;
use crate::offlattice::settle::{
    find_contacts_tol, place, release_pose, Contact, Fragment, Outcome, Pose, Release, Rest,
    SettlingMethod, Steps,
};
use crate::scene::DynamicsParams;
use world::{World, CORRIDOR_CHECK_STEPS};

/// Far below the floor: a body there has tunnelled through it; the run stops it and the
/// outcome check counts the violation.
const BELOW_FLOOR: f64 = -10.0;

/// The dynamics settling method, with the buffers of the fragment settled last.
pub struct Dynamics {
    pub params: DynamicsParams,
    /// Corridor scale (1 in runs; tests use larger to show it changes nothing).
    pub corridor_scale: f64,
    world: Vec<(f64, f64, f64)>,
    contacts: Vec<Contact>,
    /// Figures of the last settling.
    pub last: LastRun,
}

/// What the last settling did, for measurements and tests.
#[derive(Clone, Debug, Default)]
pub struct LastRun {
    /// Fixed deposit colliders modelled (after any growth).
    pub modelled: usize,
    /// Times the corridor grew.
    pub grew: u32,
    /// Contacts rapier's narrow phase reports at the end (manifold points with distance
    /// below `contact_tol`), for comparison with the geometric ones.
    pub manifold_contacts: usize,
}

impl Dynamics {
    pub fn new(params: DynamicsParams) -> Self {
        Dynamics {
            params,
            corridor_scale: 1.0,
            world: Vec::new(),
            contacts: Vec::new(),
            last: LastRun::default(),
        }
    }
}

impl SettlingMethod for Dynamics {
    fn settle(&mut self, frag: &Fragment, release: Release, deposit: &Deposit) -> Outcome {
        let p = &self.params;
        let start = release_pose(frag, release, deposit);
        let mut w = World::new(
            &frag.discs,
            (start.x, start.y, start.angle),
            deposit,
            p,
            self.corridor_scale,
        );
        let reach = frag
            .discs
            .iter()
            .map(|&(x, y, r)| (x * x + y * y).sqrt() + r)
            .fold(0.0f64, f64::max);
        let mut steps = Steps::default();
        let mut rest = Rest::StepCap;
        let mut grew = 0;
        while steps.sim_steps < p.max_steps {
            w.physics.step();
            steps.sim_steps += 1;
            let b = &w.physics.bodies[w.body];
            if b.is_sleeping() {
                rest = Rest::Stable;
                break;
            }
            let t = b.translation();
            if t.y < BELOW_FLOOR {
                rest = Rest::Stable; // tunnelled: the outcome check counts it
                break;
            }
            if steps.sim_steps % CORRIDOR_CHECK_STEPS == 0 {
                let com = (t.x, t.y);
                grew += w.keep_inside(deposit, com, reach) as u32;
            }
        }
        let b = &w.physics.bodies[w.body];
        let t = b.translation();
        let pose = Pose {
            x: t.x,
            y: t.y,
            angle: b.rotation().angle(),
        };
        place(frag, &pose, &mut self.world);
        find_contacts_tol(&self.world, deposit, p.contact_tol, &mut self.contacts);
        let tol = p.contact_tol;
        let manifold_contacts = w
            .physics
            .narrow_phase
            .contact_pairs()
            .flat_map(|pair| pair.manifolds().iter())
            .flat_map(|m| m.points.iter())
            .filter(|pt| pt.dist < tol)
            .count();
        self.last = LastRun {
            modelled: w.modelled(),
            grew,
            manifold_contacts,
        };
        // The outcome check (a disc below the floor, an overlap with the deposit, beyond
        // this method's tolerance): counted, never hidden.
        steps.violations = crate::offlattice::settle::count_violations(&self.world, deposit, tol);
        Outcome { pose, rest, steps }
    }

    fn world(&self) -> &[(f64, f64, f64)] {
        &self.world
    }

    fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    fn tolerance(&self) -> f64 {
        self.params.contact_tol
    }
}
