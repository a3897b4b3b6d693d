//! The kinematic settling rule with parry2d-f64 doing the geometry (scene
//! `settling: KinematicParry`), as the project's design names it: the fragment is a parry
//! `Compound` of balls; the deposit is one ball per deposited disc under a
//! `partitioning::Bvh` that grows with the deposit (never rebuilt per fragment), seen by
//! parry as a composite shape ([`DepositShape`]); the fall is the `Bvh` traversed for the
//! best time of impact with parry's linear casts (`query::cast_shapes`) of the fragment's
//! balls against the deposited balls at its leaves (`cast_down`; a touching pair side
//! by side is dropped, [`TANGENT_TOL`]) and against the floor (a `HalfSpace`); the
//! contacts are parry's contact queries with the same [`CONTACT_TOL`]. The rule itself
//! (rule 3, the choice of pivot, the turn's sense and limits, roll-off, hanging, the
//! own-disc pivot, jamming, the cap) is the closed-form rule's own code,
//! [`Rule::settle_with`](crate::offlattice::settle::kinematic::Rule::settle_with); so is the pivot turn's first contact (law of cosines,
//! [`pivot_sweep`](crate::offlattice::settle::kinematic::pivot_sweep)), because parry's rotational cast misses contacts.
//!
//! `settling: KinematicParryNonlinearPivot` finds the pivot turn's first contact by
//! parry's rotational casts instead (each fragment ball turning about the pivot, a
//! `NonlinearRigidMotion`, cast against the deposit's composite shape and the floor): a
//! method a scene can select and `crumble compare` sets beside the others, to show where
//! that cast fails. A [`PivotObserver`] sees every turn (`crumble-bench kinematic-parry`
//! solves each by the other solver too and counts where the two part).
//!
//! Periodic sides: the `Bvh` holds each disc once, at its wrapped x in [0, W); every query
//! is made once per periodic image of the fragment that can reach [0, W).

use crate::core::tolerances::CONTACT_TOL;
use crate::offlattice::model::deposit::{Deposit, Disc};
use crate::offlattice::settle::kinematic::{pivot_sweep_grouped, RuleGeometry, Settler};
use crate::offlattice::settle::sweep_cells::Groups;
use crate::offlattice::settle::{Contact, Fragment, FromPose, Pose, Rest, Steps};
use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::{Pose as PPose, Vector};
use parry2d_f64::partitioning::{Bvh, BvhNode};
use parry2d_f64::query::details::NormalConstraints;
use parry2d_f64::query::{
    self, cast_shapes_nonlinear, DefaultQueryDispatcher, NonlinearRigidMotion, Ray, RayCast,
    ShapeCastOptions,
};
use parry2d_f64::shape::{
    Ball, CompositeShape, CompositeShapeRef, Compound, Cuboid, HalfSpace, Shape, SharedShape,
    TypedCompositeShape,
};

/// Options of the linear casts of the fall: a pair touching now (t = 0) and separating is
/// dropped, one touching and pressed together stops the fall at once, as the closed form.
const FALL_OPTIONS: ShapeCastOptions = ShapeCastOptions {
    max_time_of_impact: f64::MAX,
    target_distance: 0.0,
    stop_at_penetration: false,
    compute_impact_geometry_on_penetration: false,
};

/// Two turning angles of the nonlinear cast and of the closed form count as the same
/// contact when they differ by less than this (radians): parry's rotational cast converges
/// to 1e-10 when it hits; 1e-9 rad moves a disc 1e-8 radii at the distances of a fragment.
pub const NONLINEAR_ANGLE_TOL: f64 = 1e-9;

/// The deposit's discs as one parry composite shape: part i is a ball of radius r_i at
/// (x_i, y_i) (x wrapped), indexed by a `Bvh` of their bounding boxes.
pub struct DepositShape<'a> {
    bvh: &'a Bvh,
    discs: &'a [Disc],
}

impl CompositeShape for DepositShape<'_> {
    fn map_part_at(
        &self,
        shape_id: u32,
        f: &mut dyn FnMut(Option<&PPose>, &dyn Shape, Option<&dyn NormalConstraints>),
    ) {
        self.map_untyped_part_at(shape_id, f);
    }

    fn bvh(&self) -> &Bvh {
        self.bvh
    }
}

impl TypedCompositeShape for DepositShape<'_> {
    type PartShape = Ball;
    type PartNormalConstraints = dyn NormalConstraints;

    fn map_typed_part_at<T>(
        &self,
        shape_id: u32,
        mut f: impl FnMut(Option<&PPose>, &Ball, Option<&dyn NormalConstraints>) -> T,
    ) -> Option<T> {
        let d = self.discs.get(shape_id as usize)?;
        Some(f(
            Some(&PPose::translation(d.x, d.y)),
            &Ball::new(d.r),
            None,
        ))
    }

    fn map_untyped_part_at<T>(
        &self,
        shape_id: u32,
        mut f: impl FnMut(Option<&PPose>, &dyn Shape, Option<&dyn NormalConstraints>) -> T,
    ) -> Option<T> {
        let d = self.discs.get(shape_id as usize)?;
        Some(f(
            Some(&PPose::translation(d.x, d.y)),
            &Ball::new(d.r),
            None,
        ))
    }
}

/// A `Bvh` over a deposit, kept in step with it: discs added since the last call are
/// inserted (the deposit only grows between two settlings); a deposit that is shorter, or
/// whose first or last synced disc differs (a new generation's container, another
/// deposit), is indexed afresh.
#[derive(Default)]
pub struct DepositBvh {
    bvh: Bvh,
    synced: usize,
    first: Option<Disc>,
    last: Option<Disc>,
}

impl DepositBvh {
    pub fn sync(&mut self, deposit: &Deposit) {
        let discs = deposit.discs();
        let same = self.synced <= discs.len()
            && (self.synced == 0
                || (Some(discs[0]) == self.first && Some(discs[self.synced - 1]) == self.last));
        if !same {
            *self = DepositBvh::default();
        }
        for (i, d) in discs.iter().enumerate().skip(self.synced) {
            let aabb = Aabb::new(
                Vector::new(d.x - d.r, d.y - d.r),
                Vector::new(d.x + d.r, d.y + d.r),
            );
            self.bvh.insert(aabb, i as u32);
        }
        self.synced = discs.len();
        self.first = discs.first().copied();
        self.last = discs.last().copied();
    }

    /// The deposit as a parry composite shape (`deposit` must be the one last synced).
    pub fn shape<'a>(&'a self, deposit: &'a Deposit) -> DepositShape<'a> {
        debug_assert_eq!(self.synced, deposit.len());
        DepositShape {
            bvh: &self.bvh,
            discs: deposit.discs(),
        }
    }
}

/// The shifts k·W of the periodic images of an x range [xlo, xhi] (unwrapped) that can
/// meet a disc of the deposit (x in [0, W), radius at most `rmax`): the image of a
/// deposited disc met through shift s lies at x + s.
fn image_shifts(xlo: f64, xhi: f64, rmax: f64, w: f64) -> impl Iterator<Item = f64> {
    let k0 = ((xlo - rmax) / w).floor() as i64;
    let k1 = ((xhi + rmax) / w).floor() as i64;
    (k0..=k1).map(move |k| k as f64 * w)
}

/// A touching pair (hit at t ≤ [`CONTACT_TOL`]) whose normal is horizontal within this
/// (|n_y| of a unit normal) does not stop the fall: the fragment's disc is beside the
/// deposited disc, as after a roll-off, which leaves the normal horizontal up to rounding
/// (~1e-15). parry's cast keeps such a hit when rounding tips the normal up by 1e-16 (it
/// drops only hits with n·v ≥ 0), and the fragment would then be stopped at its roll-off
/// point and pivot back and forth there until the cap; the closed form
/// ([`crate::offlattice::contact::fall_disc_disc`]) ignores it (its square root turns the
/// rounding into a fall distance of −1e-8, below −CONTACT_TOL). A contact made by a real
/// fall has a random normal; one this close to horizontal has probability ~1e-12.
pub const TANGENT_TOL: f64 = 1e-12;

/// parry's fall distance of the fragment `compound` at `at` (deposit frame) onto the
/// deposit `shape`: the deposit's `Bvh` traversed for the best time of impact (the
/// Minkowski-sum bound of parry's own composite cast), each reachable deposited ball cast
/// against each ball of the fragment by `query::cast_shapes`, touching pairs beside each
/// other ([`TANGENT_TOL`]) dropped. (parry's `CompositeShapeRef::cast_shape` does the same
/// traversal but cannot drop them: it keeps one hit per deposited ball.)
fn cast_down(shape: &DepositShape, at: &PPose, compound: &Compound) -> f64 {
    let down = Vector::new(0.0, -1.0);
    let aabb2 = compound.compute_aabb(at);
    let ray = Ray::new(Vector::ZERO, down);
    let shift = -aabb2.center();
    let margin = aabb2.half_extents();
    shape
        .bvh
        .find_best(
            f64::MAX,
            |node: &BvhNode, best: f64| {
                let msum = Aabb::new(node.mins() + shift - margin, node.maxs() + shift + margin);
                msum.cast_local_ray(&ray, best, true).unwrap_or(f64::MAX)
            },
            |j, _| {
                let d = shape.discs[j as usize];
                let pj = PPose::translation(d.x, d.y);
                let bj = Ball::new(d.r);
                let mut best: Option<f64> = None;
                for (pi, part) in compound.shapes() {
                    let ball = part.as_ball().expect("a fragment is a compound of balls");
                    let hit = query::cast_shapes(
                        &pj,
                        Vector::ZERO,
                        &bj,
                        &(*at * *pi),
                        down,
                        ball,
                        FALL_OPTIONS,
                    )
                    .expect("ball-ball cast is supported");
                    if let Some(h) = hit {
                        if h.time_of_impact <= CONTACT_TOL && h.normal1.y < TANGENT_TOL {
                            continue; // beside each other: the fall does not press them
                        }
                        best = Some(best.map_or(h.time_of_impact, |b| b.min(h.time_of_impact)));
                    }
                }
                best
            },
        )
        .map_or(f64::INFINITY, |(_, t)| t)
}

/// One pivot turn of [`ParryGeometry`], as a [`PivotObserver`] sees it: the fragment's
/// discs (world frame), the pivot, the sense of the turn (+1 counter-clockwise), the
/// largest angle it may turn, and the deposit.
pub struct PivotTurn<'a> {
    pub world: &'a [(f64, f64, f64)],
    pub pivot: (f64, f64),
    pub sense: f64,
    pub limit: f64,
    pub deposit: &'a Deposit,
}

/// Watches the pivot turns of [`ParryGeometry`]; every method is a no-op by default (as
/// rapier's `PhysicsHooks`). A measurement sees each turn with the method's answer (the
/// angle to the first contact) and the seconds it took, and may ask the geometry for the
/// same turn by the other solver ([`pivot_sweep`](crate::offlattice::settle::kinematic::pivot_sweep), [`ParryGeometry::nonlinear_pivot_contact`]),
/// so the method carries no timers or statistics that only a benchmark reads, and costs
/// nothing extra when nothing watches.
pub trait PivotObserver: Send {
    fn pivot_turn(
        &mut self,
        _geometry: &ParryGeometry,
        _turn: &PivotTurn<'_>,
        _answer: f64,
        _secs: f64,
    ) {
    }
}

/// parry's answers to the rule's geometric questions.
pub struct ParryGeometry {
    bvh: DepositBvh,
    /// The current fragment as a `Compound` of balls in its body frame (COM at the origin).
    compound: Option<Compound>,
    /// Use parry's `cast_shapes_nonlinear` for the pivot turn's first contact.
    pub nonlinear_pivot: bool,
    /// What watches the pivot turns (none in runs).
    observer: Option<Box<dyn PivotObserver>>,
    /// The current fragment's groups, for the closed-form pivot turn ([`pivot_sweep_grouped`]).
    groups: Option<Groups>,
}

impl ParryGeometry {
    pub fn new(nonlinear_pivot: bool) -> Self {
        ParryGeometry {
            bvh: DepositBvh::default(),
            compound: None,
            nonlinear_pivot,
            observer: None,
            groups: None,
        }
    }

    /// Let `observer` watch every pivot turn from now on ([`PivotObserver`]).
    pub fn observe(&mut self, observer: Box<dyn PivotObserver>) {
        self.observer = Some(observer);
    }

    /// First turning angle by parry's rotational cast: each fragment ball turning about the
    /// pivot at unit angular velocity (time = angle), cast by parry's composite-shape
    /// `cast_shape_nonlinear` against the deposit ([`DepositShape`], each periodic image
    /// its circle can reach) and by `cast_shapes_nonlinear` against the floor (a slab), up to
    /// `limit`. Infinite if none.
    pub fn nonlinear_pivot_contact(
        &self,
        world: &[(f64, f64, f64)],
        (px, py): (f64, f64),
        sense: f64,
        limit: f64,
        deposit: &Deposit,
    ) -> f64 {
        let still = NonlinearRigidMotion::constant_position(PPose::IDENTITY);
        let shape = self.bvh.shape(deposit);
        let mut best = f64::INFINITY;
        let end = limit.min(std::f64::consts::TAU);
        for &(x, y, r) in world {
            let (ux, uy) = (x - px, y - py);
            let du = (ux * ux + uy * uy).sqrt();
            if du == 0.0 {
                continue; // the ball on the pivot does not move
            }
            let ball = Ball::new(r);
            let motion = |s: f64| {
                NonlinearRigidMotion::new(
                    PPose::translation(x - s, y),
                    Vector::new(px - x, py - y),
                    Vector::ZERO,
                    sense,
                )
            };
            // The floor as a slab under the disc's circle: parry 0.31's nonlinear cast has no
            // half-space case (`Unsupported`).
            let slab = Cuboid::new(Vector::new(du + r + 2.0, 1.0));
            let slab_at = NonlinearRigidMotion::constant_position(PPose::translation(px, -1.0));
            if let Some(h) =
                cast_shapes_nonlinear(&motion(0.0), &ball, &slab_at, &slab, 0.0, end, false)
                    .expect("ball-cuboid nonlinear cast is supported")
            {
                best = best.min(h.time_of_impact);
            }
            if deposit.is_empty() {
                continue;
            }
            let reach = du + r;
            for s in image_shifts(px - reach, px + reach, deposit.rmax(), deposit.width()) {
                if let Some((_, h)) = CompositeShapeRef(&shape).cast_shape_nonlinear(
                    &DefaultQueryDispatcher,
                    &still,
                    &motion(s),
                    &ball,
                    0.0,
                    end,
                    false,
                ) {
                    best = best.min(h.time_of_impact);
                }
            }
        }
        best
    }
}

impl RuleGeometry for ParryGeometry {
    /// The deposit's `Bvh` brought up to date, the fragment's compound built, and its
    /// groups for the closed-form pivot turn.
    fn begin(&mut self, frag: &Fragment, deposit: &Deposit) {
        self.bvh.sync(deposit);
        self.compound = Some(Compound::new(
            frag.discs
                .iter()
                .map(|&(x, y, r)| (PPose::translation(x, y), SharedShape::ball(r)))
                .collect(),
        ));
        self.groups = Groups::of_fragment(frag);
    }

    fn fall(&mut self, pose: &Pose, world: &[(f64, f64, f64)], deposit: &Deposit) -> f64 {
        let compound = self.compound.as_ref().expect("begin() before the fall");
        let down = Vector::new(0.0, -1.0);
        let floor = HalfSpace::new(Vector::new(0.0, 1.0));
        let at = PPose::new(Vector::new(pose.x, pose.y), pose.angle);
        let mut best = query::cast_shapes(
            &at,
            down,
            compound,
            &PPose::IDENTITY,
            Vector::ZERO,
            &floor,
            FALL_OPTIONS,
        )
        .expect("compound-halfspace cast is supported")
        .map_or(f64::INFINITY, |h| h.time_of_impact);
        if deposit.is_empty() {
            return best;
        }
        let (xlo, xhi) = world
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), d| {
                (a.min(d.0 - d.2), b.max(d.0 + d.2))
            });
        let shape = self.bvh.shape(deposit);
        for s in image_shifts(xlo, xhi, deposit.rmax(), deposit.width()) {
            let at = PPose::new(Vector::new(pose.x - s, pose.y), pose.angle);
            best = best.min(cast_down(&shape, &at, compound));
        }
        best
    }

    fn contacts(
        &mut self,
        _pose: &Pose,
        world: &[(f64, f64, f64)],
        deposit: &Deposit,
        out: &mut Vec<Contact>,
    ) {
        out.clear();
        let floor = HalfSpace::new(Vector::new(0.0, 1.0));
        let discs = deposit.discs();
        for (i, &(x, y, r)) in world.iter().enumerate() {
            let at = PPose::translation(x, y);
            let ball = Ball::new(r);
            // The half-space first: parry 0.31's contact of a ball *then* a half-space
            // reports a wrong distance (−(y + r) for a ball at height y; seen on this
            // machine, see the README), the other order is right.
            if let Some(c) = query::contact(&PPose::IDENTITY, &floor, &at, &ball, CONTACT_TOL)
                .expect("halfspace-ball contact is supported")
            {
                if c.dist < CONTACT_TOL {
                    out.push(Contact {
                        disc: i,
                        with: None,
                        x: c.point2.x,
                    });
                }
            }
            let m = r + CONTACT_TOL;
            for s in image_shifts(x - m, x + m, deposit.rmax(), deposit.width()) {
                let query_box =
                    Aabb::new(Vector::new(x - s - m, y - m), Vector::new(x - s + m, y + m));
                for j in self.bvh.bvh.intersect_aabb(&query_box) {
                    let d = discs[j as usize];
                    let (xj, yj) = (d.x + s, d.y);
                    let other = PPose::translation(xj, yj);
                    if let Some(c) =
                        query::contact(&at, &ball, &other, &Ball::new(d.r), CONTACT_TOL)
                            .expect("ball-ball contact is supported")
                    {
                        if c.dist < CONTACT_TOL {
                            out.push(Contact {
                                disc: i,
                                with: Some((j, xj, yj)),
                                x: c.point1.x,
                            });
                        }
                    }
                }
            }
        }
    }

    fn pivot_contact(
        &mut self,
        world: &[(f64, f64, f64)],
        pivot: (f64, f64),
        sense: f64,
        limit: f64,
        deposit: &Deposit,
    ) -> f64 {
        let Some(mut observer) = self.observer.take() else {
            return self.pivot_answer(world, pivot, sense, limit, deposit);
        };
        let t0 = std::time::Instant::now();
        let answer = self.pivot_answer(world, pivot, sense, limit, deposit);
        let secs = t0.elapsed().as_secs_f64();
        let turn = PivotTurn {
            world,
            pivot,
            sense,
            limit,
            deposit,
        };
        observer.pivot_turn(self, &turn, answer, secs);
        self.observer = Some(observer);
        answer
    }
}

impl ParryGeometry {
    /// The pivot turn's first contact by the solver this geometry uses.
    fn pivot_answer(
        &self,
        world: &[(f64, f64, f64)],
        pivot: (f64, f64),
        sense: f64,
        limit: f64,
        deposit: &Deposit,
    ) -> f64 {
        if !self.nonlinear_pivot {
            return pivot_sweep_grouped(world, self.groups.as_ref(), pivot, sense, limit, deposit);
        }
        let cast = self.nonlinear_pivot_contact(world, pivot, sense, limit, deposit);
        // A hit within the angle tolerance of the start is the turn blocked at once (else the
        // rule would creep by turns of that size).
        if cast <= NONLINEAR_ANGLE_TOL {
            0.0
        } else {
            cast
        }
    }
}

/// The settling method `KinematicParry` (or, with `nonlinear_pivot`,
/// `KinematicParryNonlinearPivot`): the closed-form rule's code with [`ParryGeometry`].
pub struct KinematicParry {
    pub settler: Settler,
    pub geometry: ParryGeometry,
}

impl KinematicParry {
    pub fn new(settler: Settler, nonlinear_pivot: bool) -> Self {
        KinematicParry {
            settler,
            geometry: ParryGeometry::new(nonlinear_pivot),
        }
    }
}

/// Released as every method (the blanket [`crate::offlattice::settle::SettlingMethod`]
/// impl); parry's view of the deposit and of the fragment is brought up to date first.
impl FromPose for KinematicParry {
    fn settle_from(
        &mut self,
        frag: &Fragment,
        pose: &mut Pose,
        deposit: &Deposit,
    ) -> (Rest, Steps) {
        self.settler
            .settle_with(&mut self.geometry, frag, pose, deposit)
    }

    fn world(&self) -> &[(f64, f64, f64)] {
        &self.settler.world
    }

    fn contacts(&self) -> &[Contact] {
        &self.settler.contacts
    }

    /// parry's bounding-volume tree over the deposit is read, not the deposit's own
    /// searches, and the tree is kept from one fragment to the next: the footprint is
    /// not known, and the fragments settle one after the other.
    fn searches_only(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn single() -> Fragment {
        Fragment {
            discs: vec![(0.0, 0.0, 1.0)],
        }
    }

    #[test]
    fn fall_onto_a_disc_across_the_periodic_side() {
        let mut dep = Deposit::new(20.0, 1.0);
        dep.insert(19.5, 1.0, 1.0);
        let mut g = ParryGeometry::new(false);
        g.begin(&single(), &dep);
        let pose = Pose {
            x: 0.5,
            y: 10.0,
            angle: 0.0,
        };
        let t = g.fall(&pose, &[(0.5, 10.0, 1.0)], &dep);
        // 1.0 from the image at −0.5: rests at 1 + √3.
        assert!((10.0 - t - (1.0 + 3f64.sqrt())).abs() < 1e-12, "{t}");
        let mut out = Vec::new();
        g.contacts(&pose, &[(0.5, 1.0 + 3f64.sqrt(), 1.0)], &dep, &mut out);
        assert_eq!(out.len(), 1);
        assert_eq!(out[0].with.map(|w| (w.0, w.1)), Some((0, -0.5)));
    }

    #[test]
    fn the_bvh_follows_a_new_deposit_of_the_same_length() {
        let mut a = Deposit::new(40.0, 1.0);
        a.insert(10.0, 1.0, 1.0);
        let mut b = Deposit::new(40.0, 1.0);
        b.insert(30.0, 1.0, 1.0);
        let mut g = ParryGeometry::new(false);
        let pose = Pose {
            x: 30.0,
            y: 10.0,
            angle: 0.0,
        };
        g.begin(&single(), &a);
        assert!((g.fall(&pose, &[(30.0, 10.0, 1.0)], &a) - 9.0).abs() < 1e-12);
        g.begin(&single(), &b);
        assert!((g.fall(&pose, &[(30.0, 10.0, 1.0)], &b) - 7.0).abs() < 1e-12);
    }

    #[test]
    fn parry_contact_of_a_ball_then_a_half_space_has_a_wrong_distance() {
        // Pins the parry 0.31 behaviour that `contacts` works round (half-space first). If
        // this fails, parry has been fixed and the order no longer matters.
        let floor = HalfSpace::new(Vector::new(0.0, 1.0));
        let at = PPose::translation(3.0, 2.5);
        let ball = Ball::new(1.0);
        let right = query::contact(&PPose::IDENTITY, &floor, &at, &ball, 10.0)
            .unwrap()
            .unwrap();
        assert!((right.dist - 1.5).abs() < 1e-12);
        let wrong = query::contact(&at, &ball, &PPose::IDENTITY, &floor, 10.0)
            .unwrap()
            .unwrap();
        assert!((wrong.dist - 1.5).abs() > 1.0, "{}", wrong.dist);
    }
}
