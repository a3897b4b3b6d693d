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
//! `tests/regressions/dynamics_corridor_is_large_enough.rs` shows that a corridor three times
//! as large gives the same final poses.

use super::params::{DynamicsParams, DYNAMICS_GRAVITY};
use crate::offlattice::model::deposit::Deposit;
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

impl Corridor {
    /// Nothing modelled yet.
    pub const EMPTY: Corridor = Corridor {
        xlo: f64::INFINITY,
        xhi: f64::NEG_INFINITY,
        ylo: f64::INFINITY,
    };
}

/// `b` as it is, or (`alone`) meeting fixed colliders only.
fn with_types(b: ColliderBuilder, alone: bool) -> ColliderBuilder {
    if alone {
        b.active_collision_types(ActiveCollisionTypes::DYNAMIC_FIXED)
    } else {
        b
    }
}

/// The rapier world of a deposit: its floor, the deposited discs modelled so far (fixed
/// colliders), and the fragment being settled (one dynamic body). It is kept between the
/// fragments settled onto one growing deposit (so that the world, broad phase and narrow
/// phase are not rebuilt per fragment: `crumble-bench dynamics` measures what it saves);
/// [`World::fits`] says whether a deposit is the one it models (every modelled disc still
/// there, unchanged), else a new one is built.
pub struct World {
    pub physics: PhysicsWorld,
    /// The fragment's body (None between fragments).
    pub body: Option<RigidBodyHandle>,
    /// The region modelled completely for the current fragment.
    pub corridor: Corridor,
    /// Deposited discs (index, periodic image) already modelled.
    included: HashSet<(u32, i64)>,
    /// The deposited discs modelled, as they were (index, x, y, r): the check of a reuse.
    seen: Vec<(u32, f64, f64, f64)>,
    /// Multiplies the corridor's margin and depth (1 in runs; larger in the test that
    /// shows a larger region changes nothing).
    pub scale: f64,
    friction: f64,
    restitution: f64,
    ccd: bool,
    sleep: (f64, f64, f64),
}

impl World {
    /// An empty world for `deposit` (the floor only) with the parameters `p`.
    pub fn new(deposit: &Deposit, p: &DynamicsParams, scale: f64) -> World {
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
        ip.static_contact_softness.damping_ratio = p.contact_damping;
        ip.num_internal_pgs_iterations = p.pgs_iterations as usize;
        ip.normalized_prediction_distance = p.prediction_distance;
        ip.contact_recycling = p.contact_recycling;
        // The floor: a fixed slab below y = 0, far wider than any corridor (every release
        // x lies in [0, width], and a fragment never travels further than a few widths).
        let half = deposit.width() * 4.0 + 1e3;
        physics.insert_collider(
            ColliderBuilder::cuboid(half, 1.0)
                .translation(Vector::new(0.5 * deposit.width(), -1.0))
                .friction(p.friction)
                .restitution(p.restitution),
            None,
        );
        World {
            physics,
            body: None,
            corridor: Corridor::EMPTY,
            included: HashSet::new(),
            seen: Vec::new(),
            scale,
            friction: p.friction,
            restitution: p.restitution,
            ccd: p.ccd,
            sleep: (p.sleep_linear, p.sleep_angular, p.time_until_sleep),
        }
    }

    /// Is this the world of `deposit`: every disc modelled is still in it, at the same
    /// index, unchanged (the deposit only grew since)? A new generation's container, or a
    /// deposit grown by other discs than were settled here, is not.
    pub fn fits(&self, deposit: &Deposit) -> bool {
        let discs = deposit.discs();
        self.seen.iter().all(|&(j, x, y, r)| {
            discs
                .get(j as usize)
                .is_some_and(|d| d.x == x && d.y == y && d.r == r)
        })
    }

    /// Put the fragment (body-frame discs `discs`) in the world at `pose` (COM x, y, angle)
    /// moving down at `vy` (≤ 0), and model the corridor of its fall. With `rapier_sleep`
    /// rapier may put the body to sleep at the scene's thresholds; else it never sleeps
    /// (the method counts down itself). With `compound` the body's discs are one collider,
    /// a compound of balls (one broad-phase leaf and one contact pair per deposited disc it
    /// nears, instead of one per disc of the fragment); else one ball collider per disc
    /// (the measurement's baseline). Both give the body the same shape, mass, COM and
    /// moment of inertia: density 1 on every disc, the body's mass properties the sum of
    /// the balls' either way (parry's compound sums its parts as rapier sums a body's
    /// colliders; overlaps, up to rapier's resting penetrations in a dynamics packing, are
    /// counted twice by both).
    pub fn begin(
        &mut self,
        discs: &[(f64, f64, f64)],
        pose: (f64, f64, f64),
        vy: f64,
        rapier_sleep: bool,
        compound: bool,
        deposit: &Deposit,
    ) {
        if let Some(b) = self.body.take() {
            self.physics.remove_body(b);
        }
        let (body, corridor) =
            self.add_body(discs, pose, vy, rapier_sleep, compound, false, deposit);
        self.body = Some(body);
        self.corridor = corridor;
    }

    /// Put a fragment's body in the world as [`Self::begin`] does, beside any others, and
    /// model its corridor; returns the body and its corridor. With `alone` the body's
    /// colliders meet fixed colliders only (the deposit and the floor), never another
    /// fragment's body: the fragments of a batch settle on one deposit at once, each as it
    /// would settle there by itself.
    #[allow(clippy::too_many_arguments)]
    pub fn add_body(
        &mut self,
        discs: &[(f64, f64, f64)],
        pose: (f64, f64, f64),
        vy: f64,
        rapier_sleep: bool,
        compound: bool,
        alone: bool,
        deposit: &Deposit,
    ) -> (RigidBodyHandle, Corridor) {
        let body = self.physics.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(pose.0, pose.1))
                .rotation(pose.2)
                .linvel(Vector::new(0.0, vy))
                .can_sleep(rapier_sleep)
                .ccd_enabled(self.ccd),
        );
        // With `contact_recycling: true` (off by default) rapier reuses a pair's contacts
        // while its relative pose drifts less than the recycle distance (0.05 radii by
        // default), and caps that window at the prediction distance (0.02) only for a pair
        // without contacts. The window is a world parameter, set here for the kind of body
        // put in (the bodies of a batch are all compounds or all balls). A compound is
        // one pair per deposited disc it nears: while one of its balls touches the disc,
        // another ball could approach that disc unseen over the whole window and sink into
        // it. Capped at the prediction distance, the compound's pairs are as safe as
        // separate balls' (`dynamics_compound_sees_a_second_contact_on_a_touched_disc.rs`).
        let ip = &mut self.physics.integration_parameters;
        let window = IntegrationParameters::default().normalized_contact_recycle_distance;
        ip.normalized_contact_recycle_distance = if compound {
            window.min(ip.normalized_prediction_distance)
        } else {
            window
        };
        if compound {
            let balls: Vec<(Pose, SharedShape)> = discs
                .iter()
                .map(|&(x, y, r)| {
                    (
                        Pose::from_translation(Vector::new(x, y)),
                        SharedShape::ball(r),
                    )
                })
                .collect();
            self.physics.insert_collider(
                with_types(
                    ColliderBuilder::new(SharedShape::compound(balls))
                        .density(1.0) // mass ∝ area ∝ r²: equal density
                        .friction(self.friction)
                        .restitution(self.restitution),
                    alone,
                ),
                Some(body),
            );
        } else {
            for &(x, y, r) in discs {
                self.physics.insert_collider(
                    with_types(
                        ColliderBuilder::ball(r)
                            .translation(Vector::new(x, y))
                            .density(1.0) // mass ∝ area ∝ r²: equal density
                            .friction(self.friction)
                            .restitution(self.restitution),
                        alone,
                    ),
                    Some(body),
                );
            }
        }
        if rapier_sleep {
            let a = self.physics.bodies[body].activation_mut();
            a.normalized_linear_threshold = self.sleep.0;
            a.angular_threshold = self.sleep.1;
            a.time_until_sleep = self.sleep.2;
        }
        let reach = discs
            .iter()
            .map(|&(x, y, r)| (x * x + y * y).sqrt() + r)
            .fold(0.0f64, f64::max);
        let m = CORRIDOR_MARGIN * self.scale;
        let (xlo, xhi) = (pose.0 - reach - m, pose.0 + reach + m);
        let surface = lowest_surface(deposit, xlo, xhi);
        let ylo = surface - (CORRIDOR_DEPTH * self.scale + 2.0 * reach);
        // The corridor of this fragment, modelled whole: discs modelled for earlier
        // fragments stay (outside it they are never met before it grows to them).
        let corridor = self.grow(deposit, Corridor::EMPTY, Corridor { xlo, xhi, ylo });
        (body, corridor)
    }

    /// The fragment's body (between [`Self::begin`] and the next).
    pub fn body(&self) -> &RigidBody {
        &self.physics.bodies[self.body.expect("a fragment is in the world")]
    }

    /// The fragment's body, mutable.
    pub fn body_mut(&mut self) -> &mut RigidBody {
        &mut self.physics.bodies[self.body.expect("a fragment is in the world")]
    }

    /// Model every deposited disc (and periodic image) inside `to` not modelled yet;
    /// returns the corridor `from` grown to `to`.
    fn grow(&mut self, deposit: &Deposit, from: Corridor, to: Corridor) -> Corridor {
        let rmax = deposit.rmax();
        let c = Corridor {
            xlo: to.xlo.min(from.xlo),
            xhi: to.xhi.max(from.xhi),
            ylo: to.ylo.min(from.ylo),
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
                    new.push((j, xj, d.x, d.y, d.r));
                }
            },
        );
        for (j, x, x0, y, r) in new {
            self.seen.push((j, x0, y, r));
            self.physics.insert_collider(
                ColliderBuilder::ball(r)
                    .translation(Vector::new(x, y))
                    .friction(self.friction),
                None,
            );
        }
        c
    }

    /// Grow the corridor if the body's bounding box (COM `com`, bounding radius `reach`)
    /// comes within half a margin of its edges. Returns whether it grew.
    pub fn keep_inside(&mut self, deposit: &Deposit, com: (f64, f64), reach: f64) -> bool {
        let mut c = self.corridor;
        let grew = self.keep_inside_of(deposit, &mut c, com, reach);
        self.corridor = c;
        grew
    }

    /// [`Self::keep_inside`] for the body whose corridor is `corridor`.
    pub fn keep_inside_of(
        &mut self,
        deposit: &Deposit,
        corridor: &mut Corridor,
        com: (f64, f64),
        reach: f64,
    ) -> bool {
        let m = CORRIDOR_MARGIN * self.scale;
        let c = *corridor;
        let (xlo, xhi, ylo) = (com.0 - reach, com.0 + reach, com.1 - reach);
        if xlo < c.xlo + m / 2.0 || xhi > c.xhi - m / 2.0 || ylo < c.ylo + m / 2.0 {
            *corridor = self.grow(
                deposit,
                c,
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

    /// The deposit indices of the discs modelled (each once, whatever its images).
    pub fn modelled_discs(&self) -> Vec<u32> {
        let mut v: Vec<u32> = self.seen.iter().map(|s| s.0).collect();
        v.sort_unstable();
        v.dedup();
        v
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
