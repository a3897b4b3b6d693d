//! The rapier world of one dynamics settling: the deposit's discs that the fragment can
//! reach, as fixed ball colliders, and the floor.
//!
//! Only a *corridor* is modelled: the x range of the fall column (the fragment's bounding
//! circle at its release, plus [`CORRIDOR_MARGIN`] each side) and, in y, from
//! [`CORRIDOR_DEPTH`] below the lowest point of the surface in that range up to the top.
//! Discs deeper than that are buried under the surface: the fragment cannot reach them.
//! While the body moves, the corridor is grown whenever its bounding box comes within
//! [`CORRIDOR_MARGIN`] / 2 of an edge (rolling sideways, or sinking into a hole), so the
//! body never meets a part of the deposit that is not modelled. The periodic sides: the
//! deposit hands back periodic images (x unwrapped), each one a collider of its own.
//! `tests/issue_7_dynamics_corridor_is_large_enough.rs` shows that a corridor three times
//! as large gives the same final poses.

use crate::offlattice::model::deposit::Deposit;
use crate::scene::{DynamicsParams, DYNAMICS_GRAVITY};
use rapier2d_f64::prelude::*;
use std::collections::HashSet;

/// Extra width (radii) each side of the fall column, and the distance below the surface,
/// that the corridor covers. Two largest diameters: a disc of the fragment reaches at most
/// one deposited disc beyond its own bounding circle before the corridor grows.
pub const CORRIDOR_MARGIN: f64 = 4.0;

/// How far below the lowest surface point of the corridor (radii) its discs are modelled:
/// one fragment diameter more is added (a fragment can sink into a hole of its own size).
pub const CORRIDOR_DEPTH: f64 = 4.0;

/// Steps between two checks of the body against the corridor's edges. At dt = 1/60 and
/// the fall speeds of a drop of a few radii (< 10 radii/s) the body moves under 2 radii
/// in 10 steps, less than the half margin.
pub const CORRIDOR_CHECK_STEPS: u32 = 10;

/// The corridor: an axis-aligned box in unwrapped coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corridor {
    pub xlo: f64,
    pub xhi: f64,
    pub ylo: f64,
}

/// One dynamics settling's world.
pub struct World {
    pub physics: PhysicsWorld,
    pub body: RigidBodyHandle,
    pub corridor: Corridor,
    /// Deposited discs (index, periodic image) already modelled.
    included: HashSet<(u32, i64)>,
    /// Multiplies the corridor's margin and depth (1 in runs; larger in the test that
    /// shows a larger region changes nothing).
    pub scale: f64,
    friction: f64,
}

impl World {
    /// The world of a fragment (body-frame discs `discs`) released at `pose` (COM x, y,
    /// angle) above `deposit`.
    pub fn new(
        discs: &[(f64, f64, f64)],
        pose: (f64, f64, f64),
        deposit: &Deposit,
        p: &DynamicsParams,
        scale: f64,
    ) -> World {
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::new(0.0, -DYNAMICS_GRAVITY);
        let ip = &mut physics.integration_parameters;
        ip.dt = p.dt;
        ip.num_solver_iterations = p.solver_iterations as usize;
        ip.length_unit = 1.0;
        // rapier 0.36 also runs CCD automatically for fast bodies against fixed colliders;
        // `max_ccd_substeps = 0` is its global switch: CCD off means off.
        if !p.ccd {
            ip.max_ccd_substeps = 0;
        }
        ip.static_contact_softness.natural_frequency = p.contact_frequency;
        let body = physics.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(pose.0, pose.1))
                .rotation(pose.2)
                .ccd_enabled(p.ccd),
        );
        for &(x, y, r) in discs {
            physics.insert_collider(
                ColliderBuilder::ball(r)
                    .translation(Vector::new(x, y))
                    .density(1.0) // mass ∝ area ∝ r²: equal density
                    .friction(p.friction)
                    .restitution(p.restitution),
                Some(body),
            );
        }
        {
            let a = physics.bodies[body].activation_mut();
            a.normalized_linear_threshold = p.sleep_linear;
            a.angular_threshold = p.sleep_angular;
            a.time_until_sleep = p.time_until_sleep;
        }
        // The floor: a fixed slab below y = 0, far wider than any corridor.
        let half = deposit.width() * 4.0 + 1e3;
        physics.insert_collider(
            ColliderBuilder::cuboid(half, 1.0)
                .translation(Vector::new(pose.0, -1.0))
                .friction(p.friction)
                .restitution(p.restitution),
            None,
        );
        let reach = discs
            .iter()
            .map(|&(x, y, r)| (x * x + y * y).sqrt() + r)
            .fold(0.0f64, f64::max);
        let mut w = World {
            physics,
            body,
            corridor: Corridor {
                xlo: f64::INFINITY,
                xhi: f64::NEG_INFINITY,
                ylo: f64::INFINITY,
            },
            included: HashSet::new(),
            scale,
            friction: p.friction,
        };
        let m = CORRIDOR_MARGIN * scale;
        let (xlo, xhi) = (pose.0 - reach - m, pose.0 + reach + m);
        let surface = lowest_surface(deposit, xlo, xhi);
        let ylo = surface - (CORRIDOR_DEPTH * scale + 2.0 * reach);
        w.grow(deposit, Corridor { xlo, xhi, ylo });
        w
    }

    /// Model every deposited disc (and periodic image) inside `to` not modelled yet.
    fn grow(&mut self, deposit: &Deposit, to: Corridor) {
        let rmax = deposit.rmax();
        let c = Corridor {
            xlo: to.xlo.min(self.corridor.xlo),
            xhi: to.xhi.max(self.corridor.xhi),
            ylo: to.ylo.min(self.corridor.ylo),
        };
        let w = deposit.width();
        let mut new = Vec::new();
        deposit.for_each_in_box(
            c.xlo - rmax,
            c.xhi + rmax,
            c.ylo,
            f64::INFINITY,
            |j, xj, d| {
                let image = ((xj - d.x) / w).round() as i64;
                if self.included.insert((j, image)) {
                    new.push((xj, d.y, d.r));
                }
            },
        );
        for (x, y, r) in new {
            self.physics.insert_collider(
                ColliderBuilder::ball(r)
                    .translation(Vector::new(x, y))
                    .friction(self.friction),
                None,
            );
        }
        self.corridor = c;
    }

    /// Grow the corridor if the body's bounding box (COM `com`, bounding radius `reach`)
    /// comes within half a margin of its edges. Returns whether it grew.
    pub fn keep_inside(&mut self, deposit: &Deposit, com: (f64, f64), reach: f64) -> bool {
        let m = CORRIDOR_MARGIN * self.scale;
        let c = self.corridor;
        let (xlo, xhi, ylo) = (com.0 - reach, com.0 + reach, com.1 - reach);
        if xlo < c.xlo + m / 2.0 || xhi > c.xhi - m / 2.0 || ylo < c.ylo + m / 2.0 {
            self.grow(
                deposit,
                Corridor {
                    xlo: xlo - m,
                    xhi: xhi + m,
                    ylo: ylo - m,
                },
            );
            true
        } else {
            false
        }
    }

    /// Number of fixed deposit colliders modelled.
    pub fn modelled(&self) -> usize {
        self.included.len()
    }
}

/// The lowest point of the deposit's surface over [xlo, xhi]: where a probe disc of the
/// largest radius dropped from above stops, sampled every half radius, minus its diameter
/// (0 over bare floor).
fn lowest_surface(deposit: &Deposit, xlo: f64, xhi: f64) -> f64 {
    let r = deposit.rmax();
    let start = deposit.top() + 2.0 * r;
    let n = (((xhi - xlo) / (0.5 * r)).ceil() as usize).max(1);
    (0..=n)
        .map(|k| {
            let x = xlo + (xhi - xlo) * k as f64 / n as f64;
            start - deposit.fall_distance(x, start, r) - 2.0 * r
        })
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
}
