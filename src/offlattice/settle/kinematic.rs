//! The settling rule of the off-lattice model: a rigid fragment falls to its first
//! contact, then rolls until the vertical projection of its centre of mass lies between two
//! contacts (the paper, section "The off-lattice model"). As implemented:
//!
//! 1. The fragment is turned by a uniformly random angle about its centre of mass (COM),
//!    the COM put at a uniformly random x in [0, W), and the fragment lifted so that its
//!    lowest point is [`LIFT_CLEARANCE`](super::LIFT_CLEARANCE) above the highest point of the deposit.
//! 2. **Fall**: it translates straight down to the first contact with a deposited disc or
//!    the floor ([`Deposit::fall_distance`], closed form per disc pair; the same answers
//!    as parry's shape cast of the fragment's compound, see
//!    `tests/oracles/offlattice_fall_matches_parry.rs`).
//! 3. **Stable** when the COM's x lies between the leftmost and rightmost contact point,
//!    floor contacts included (within [`STABILITY_TOL`](crate::core::tolerances::STABILITY_TOL); a COM exactly above a single
//!    contact is stable).
//! 4. **Pivot** otherwise: the fragment turns rigidly, in the sense that lowers its COM,
//!    about the centre of the deposited disc of the outermost *supporting* contact on the
//!    COM's side (about the centre of its own disc when that contact is the floor), until
//!    the first of (a) a new contact (closed form for every disc pair the sweep can reach,
//!    [`crate::offlattice::contact`]) → back to 3; (b) the pivot contact's normal turning horizontal →
//!    it leaves its support and falls again (2); (c) the COM reaching the bottom of its
//!    circle about the pivot → it hangs there, at rest.
//!    A supporting contact is the floor or a deposited disc whose centre is below that of
//!    the fragment's disc touching it; a fragment with no supporting contact falls (2).
//!    If the turn is blocked at once by another contact it presses, and the fragment's
//!    disc of that contact is wedged (two or more contacts, e.g. in a pocket between two
//!    deposited discs), the fragment turns instead about the centre of that disc (as for a
//!    floor contact: the disc keeps all its contacts; scene option `own_disc_pivot`, on by
//!    default), in the sense that lowers the COM, until (a), (c) or the COM's x reaching
//!    the nearest contact point of that disc (rule 3 then holds); if that is blocked too,
//!    the next supporting contact inward is tried. A fragment that no contact lets turn is
//!    *jammed* and stays where it is (counted): it is held, e.g. resting on one disc and
//!    hooked under another.
//! 5. Periodic sides: the deposit hands back periodic images, positions are wrapped into
//!    [0, W) when the fragment joins the deposit.
//! 6. A fragment that has made `max_pivot_steps` pivot steps (passes through 4) is frozen
//!    where it is (counted).
//!
//! The rule is written here once ([`Rule::settle_with`]), generic over the geometry that
//! answers its questions ([`RuleGeometry`]: crumble's closed forms, [`ClosedForm`], or
//! parry's casts in `kinematic_parry.rs`) and over the motion of step 4 on a support
//! ([`SupportMotion`]: the pivot turn about the support disc's centre described above,
//! [`Pivot`], or rolling without slipping, `rolling.rs`).

use super::sweep_cells::{Groups, CELL_DISCS, CELL_SIDE};
use super::{
    contact_span, fall_distance, find_contacts, find_contacts_skipping, is_stable, place, supports,
    Contact, Fragment, FromPose, Pose, Rest, Steps,
};
use crate::core::tolerances::CONTACT_TOL;
use crate::offlattice::contact::{angle_to, pivot_disc_disc, pivot_disc_floor};
use crate::offlattice::model::deposit::Deposit;
use std::f64::consts::{FRAC_PI_2, PI};

/// The kinematic rule (steps 2–6 above) with its scratch buffers (reused from fragment to
/// fragment); `M` is the motion on a support in step 4.
pub struct Rule<M> {
    /// Cap on the passes through step 4 (step 6), counted in [`Steps::pivots`].
    pub max_pivot_steps: u32,
    /// How the fragment moves on a support (step 4).
    pub motion: M,
    /// World positions of the current fragment's discs (x unwrapped).
    pub world: Vec<(f64, f64, f64)>,
    pub contacts: Vec<Contact>,
    /// The supporting contacts, outermost on the COM's side first.
    supports: Vec<usize>,
}

/// The closed-form kinematic rule of the paper: step 4 is the pivot turn.
pub type Settler = Rule<Pivot>;

impl Settler {
    /// A settler with the own-disc pivot on (the scene default).
    pub fn new(max_pivot_steps: u32) -> Self {
        Rule::with_motion(
            max_pivot_steps,
            Pivot {
                own_disc_pivot: true,
            },
        )
    }

    pub fn with_own_disc_pivot(mut self, on: bool) -> Self {
        self.motion.own_disc_pivot = on;
        self
    }
}

impl<M> Rule<M> {
    /// The rule with `motion` on a support, capped at `max_pivot_steps` passes through 4.
    pub fn with_motion(max_pivot_steps: u32, motion: M) -> Self {
        Rule {
            max_pivot_steps,
            motion,
            world: Vec::new(),
            contacts: Vec::new(),
            supports: Vec::new(),
        }
    }

    fn place(&mut self, frag: &Fragment, pose: &Pose) {
        place(frag, pose, &mut self.world);
    }

    /// Steps 2–4 from `pose`, the fall, the contacts and the first contact of a move on a
    /// support answered by `geo`, the move itself by the motion `M` (the rule itself, and
    /// the pivot turn's limits, are the same for every geometry).
    pub fn settle_with<G: RuleGeometry>(
        &mut self,
        geo: &mut G,
        frag: &Fragment,
        pose: &mut Pose,
        deposit: &Deposit,
    ) -> (Rest, Steps)
    where
        M: SupportMotion<G>,
    {
        let mut steps = Steps::default();
        geo.begin(frag, deposit);
        'fall: loop {
            // Step 2: fall.
            self.place(frag, pose);
            let t = geo.fall(pose, &self.world, deposit);
            pose.y -= t;
            loop {
                self.place(frag, pose);
                geo.contacts(pose, &self.world, deposit, &mut self.contacts);
                if self.contacts.is_empty() {
                    // Only after a roll-off whose fall found nothing below within rounding;
                    // the fall distance is then positive, fall again.
                    continue 'fall;
                }
                // Step 3: stable?
                if is_stable(&self.contacts, pose.x) {
                    return (Rest::Stable, steps);
                }
                // Step 6: the cap.
                if steps.pivots >= self.max_pivot_steps {
                    return (Rest::Frozen, steps);
                }
                steps.pivots += 1;
                // Step 4: move on the outermost support on the COM's side; if that move is
                // blocked at once, the next support inward.
                let side = if pose.x > contact_span(&self.contacts).1 {
                    1.0
                } else {
                    -1.0
                };
                // Only supporting contacts can be pivots: the floor, or a deposited disc
                // whose centre lies below the centre of the fragment's disc touching it. A
                // fragment held only from the side or from above falls.
                let world = &self.world;
                self.supports.clear();
                self.supports.extend(
                    (0..self.contacts.len()).filter(|&k| supports(&self.contacts[k], world)),
                );
                if self.supports.is_empty() {
                    continue 'fall;
                }
                let contacts = &self.contacts;
                self.supports
                    .sort_by(|&a, &b| (side * contacts[b].x).total_cmp(&(side * contacts[a].x)));
                let at = Touching {
                    world: &self.world,
                    contacts: &self.contacts,
                    deposit,
                };
                let mut moved = None;
                for &k in &self.supports {
                    let c = at.contacts[k];
                    // About (on) the deposited disc, or on the floor.
                    match self.motion.on_support(geo, &at, pose, &c, side) {
                        Move::Blocked => {}
                        other => {
                            moved = Some(other);
                            break;
                        }
                    }
                    // Blocked at once on a deposited disc: the own-disc pivot, if the motion
                    // has it. Its own disc is a pivot only if it cannot move: wedged by two
                    // or more contacts (a pocket).
                    let wedged = || at.contacts.iter().filter(|d| d.disc == c.disc).count() >= 2;
                    if c.with.is_some() && self.motion.own_disc_pivot() && wedged() {
                        match turn(geo, &at, pose, &c, true, side) {
                            Move::Blocked => {}
                            other => {
                                steps.own_disc_pivots += 1;
                                moved = Some(other);
                                break;
                            }
                        }
                    }
                }
                match moved {
                    None => {
                        steps.hooked = self.contacts.iter().any(|c| !supports(c, &self.world));
                        return (Rest::Jammed, steps);
                    }
                    Some(Move::Bottom) => {
                        self.place(frag, pose);
                        geo.contacts(pose, &self.world, deposit, &mut self.contacts);
                        let rest = if is_stable(&self.contacts, pose.x) {
                            Rest::Stable
                        } else {
                            Rest::Hanging
                        };
                        return (rest, steps);
                    }
                    Some(Move::RollOff) => continue 'fall,
                    Some(Move::Contact) => continue,
                    Some(Move::Blocked) => unreachable!(),
                }
            }
        }
    }
}

/// The rule with crumble's closed-form geometry, from a pose (steps 2–6).
impl<M: SupportMotion<ClosedForm>> FromPose for Rule<M> {
    fn settle_from(
        &mut self,
        frag: &Fragment,
        pose: &mut Pose,
        deposit: &Deposit,
    ) -> (Rest, Steps) {
        self.settle_with(&mut ClosedForm::default(), frag, pose, deposit)
    }

    fn world(&self) -> &[(f64, f64, f64)] {
        &self.world
    }

    fn contacts(&self) -> &[Contact] {
        &self.contacts
    }
}

/// The fragment as a move on a support (step 4) starts from: its discs and contacts at the
/// current pose, and the deposit it touches.
pub struct Touching<'a> {
    /// World positions of the fragment's discs (x unwrapped).
    pub world: &'a [(f64, f64, f64)],
    pub contacts: &'a [Contact],
    pub deposit: &'a Deposit,
}

/// How one move on a support (step 4) ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Move {
    /// Pressed at once by another contact: no move on this support.
    Blocked,
    /// (a) A new contact (or, for the own-disc pivot, the COM over the kept contacts):
    /// back to rule 3.
    Contact,
    /// (b) The support contact's normal turned horizontal: the fragment leaves its support
    /// and falls again.
    RollOff,
    /// (c) The COM at the lowest point of its path on this support (pivot: the bottom of
    /// its circle about the pivot; roll: straight over or under the contact point): at rest,
    /// stable if rule 3 holds there, else hanging.
    Bottom,
}

/// The motion of step 4 on one support: how the fragment moves on the contact chosen by the
/// rule, up to the first of (a), (b), (c) ([`Move`]). The choice of the support, the cap,
/// jamming and what follows each outcome are the rule's ([`Rule::settle_with`]).
pub trait SupportMotion<G: RuleGeometry> {
    /// One move on the support of contact `c` (a deposited disc, or the floor), in the
    /// sense that lowers the COM (`side`, +1 when the COM is right of every contact,
    /// decides when it is straight above the pivot); `pose` is updated.
    fn on_support(
        &mut self,
        geo: &mut G,
        at: &Touching,
        pose: &mut Pose,
        c: &Contact,
        side: f64,
    ) -> Move;

    /// Whether a move on a deposited disc that is blocked at once may give way to the pivot
    /// turn about the centre of the fragment's own disc of that contact when that disc is
    /// wedged (step 4, the own-disc pivot; counted in [`Steps::own_disc_pivots`]).
    fn own_disc_pivot(&self) -> bool;
}

/// Step 4's motion in the paper's rule: the pivot turn about the centre of the deposited disc
/// of the support contact (about the centre of the fragment's own disc on the floor).
#[derive(Clone, Copy, Debug)]
pub struct Pivot {
    /// When a turn about a deposited disc is blocked at once, try the turn about the
    /// centre of the fragment's own disc of that contact when that disc is wedged (scene
    /// option `own_disc_pivot`).
    pub own_disc_pivot: bool,
}

impl<G: RuleGeometry> SupportMotion<G> for Pivot {
    fn on_support(
        &mut self,
        geo: &mut G,
        at: &Touching,
        pose: &mut Pose,
        c: &Contact,
        side: f64,
    ) -> Move {
        // About the deposited disc's centre; for the floor, about the centre of the
        // fragment's own disc.
        turn(geo, at, pose, c, c.with.is_none(), side)
    }

    fn own_disc_pivot(&self) -> bool {
        self.own_disc_pivot
    }
}

/// One pivot turn about the contact `c` (step 4); `pose` is updated. The pivot is the
/// centre of the deposited disc of the contact or, with `own` (and always for a floor
/// contact), the centre of the fragment's own disc; the sense is the one that lowers
/// the COM about the pivot (clockwise when the COM is right of it; `side`, +1 when the
/// COM is right of every contact, decides when it is straight above).
fn turn<G: RuleGeometry>(
    geo: &mut G,
    at: &Touching,
    pose: &mut Pose,
    c: &Contact,
    own: bool,
    side: f64,
) -> Move {
    let me = at.world[c.disc];
    let (px, py) = match c.with {
        Some((_, x, y)) if !own => (x, y),
        _ => (me.0, me.1),
    };
    let gx = pose.x - px;
    let gy = pose.y - py;
    if gx == 0.0 && gy == 0.0 {
        return Move::Blocked; // the COM on the pivot: no turn about it lowers the COM
    }
    let lowering = if gx > 0.0 {
        -1.0
    } else if gx < 0.0 {
        1.0
    } else if gy > 0.0 {
        -side
    } else {
        return Move::Bottom; // COM straight below the pivot: at the bottom already
    };
    let sense = lowering;
    // (c) COM at the bottom of its circle.
    let g = gy.atan2(gx);
    let phi_bottom = angle_to(g, -FRAC_PI_2, sense);
    // (b) roll-off: the pivot contact's normal turns horizontal (disc pivots only, and
    // only when the fragment's disc sits on the upper half of the pivot disc).
    let mut phi_roll = f64::INFINITY;
    if c.with.is_some() && !own {
        let a = (me.1 - py).atan2(me.0 - px);
        if a > 0.0 && a < PI {
            phi_roll = if sense < 0.0 { a } else { PI - a };
        }
    }
    // (a) first new contact. The sweep is searched in windows of turning angle
    // [a, b], each moving the farthest disc by about [PIVOT_WINDOW_ARC]: for each
    // fragment disc, only deposited discs near the arc it sweeps in the window are
    // solved, and the first window with a contact holds the first contact.
    // With its own disc as the pivot, that disc keeps all its contacts: rule 3 holds as
    // soon as the COM's x reaches the nearest of their contact points.
    let mut phi_stable = f64::INFINITY;
    if own {
        let (lo, hi) = at
            .contacts
            .iter()
            .filter(|k| k.disc == c.disc)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), k| {
                (l.min(k.x), h.max(k.x))
            });
        let edge = if pose.x > hi { hi } else { lo };
        let rho = (gx * gx + gy * gy).sqrt();
        let kappa = (edge - px) / rho;
        if (-1.0..=1.0).contains(&kappa) {
            let t = kappa.acos();
            phi_stable = angle_to(g, t, sense).min(angle_to(g, -t, sense));
        }
    }
    let limit = phi_bottom.min(phi_roll).min(phi_stable);
    let phi_hit = geo.pivot_contact(at.world, (px, py), sense, limit, at.deposit);
    if phi_hit == 0.0 {
        return Move::Blocked;
    }
    let phi = phi_hit.min(limit);
    // Rotate the pose rigidly about the pivot.
    let (s, co) = (sense * phi).sin_cos();
    pose.x = px + co * gx - s * gy;
    pose.y = py + s * gx + co * gy;
    pose.angle += sense * phi;
    if phi_hit <= limit || phi_stable <= phi_bottom.min(phi_roll) {
        Move::Contact // a new contact, or the COM over the kept contacts: back to rule 3
    } else if phi_roll < phi_bottom {
        Move::RollOff
    } else {
        Move::Bottom
    }
}

/// The geometric questions of the rule that a settling method may answer its own way: the
/// fall, the contacts, and the first contact of a pivot turn. The rule itself (rule 3, the
/// choice of pivot, the turn's sense and limits, roll-off, hanging, the own-disc pivot,
/// jamming, the cap) is [`Rule::settle_with`], the same for every geometry.
pub trait RuleGeometry {
    /// The settling of `frag` on `deposit` begins ([`Rule::settle_with`]): make what the
    /// geometry keeps for one fragment, in place of the last one's.
    #[inline]
    fn begin(&mut self, _frag: &Fragment, _deposit: &Deposit) {}
    /// How far the fragment (pose `pose`, discs at `world`) falls straight down before it
    /// touches the deposit or the floor.
    fn fall(&mut self, pose: &Pose, world: &[(f64, f64, f64)], deposit: &Deposit) -> f64;
    /// Every contact (gap below [`CONTACT_TOL`]) of the discs `world` with the deposit and
    /// the floor, into `out`.
    fn contacts(
        &mut self,
        pose: &Pose,
        world: &[(f64, f64, f64)],
        deposit: &Deposit,
        out: &mut Vec<Contact>,
    );
    /// First turning angle in [0, `limit`] at which the discs `world`, turning rigidly about
    /// `pivot` in `sense`, touch the deposit or the floor (0: blocked at once; above `limit`
    /// or infinite: nothing within the turn). Default: the closed-form [`pivot_sweep`].
    #[inline]
    fn pivot_contact(
        &mut self,
        world: &[(f64, f64, f64)],
        pivot: (f64, f64),
        sense: f64,
        limit: f64,
        deposit: &Deposit,
    ) -> f64 {
        pivot_sweep(world, pivot, sense, limit, deposit)
    }
}

/// crumble's closed-form geometry: [`Deposit::fall_distance_within`], [`find_contacts`],
/// [`pivot_sweep`]. It keeps the settling fragment's [`Groups`] ([`Groups::of_fragment`],
/// made when its settling begins) for every search of the settling, and a scratch mask of
/// the discs the contact search can pass over.
#[derive(Default)]
pub struct ClosedForm {
    groups: Option<Groups>,
    clear: Vec<bool>,
}

impl RuleGeometry for ClosedForm {
    #[inline]
    fn begin(&mut self, frag: &Fragment, _deposit: &Deposit) {
        self.groups = Groups::of_fragment(frag);
    }

    #[inline]
    fn fall(&mut self, _pose: &Pose, world: &[(f64, f64, f64)], deposit: &Deposit) -> f64 {
        fall_distance(world, deposit)
    }

    #[inline]
    fn contacts(
        &mut self,
        _pose: &Pose,
        world: &[(f64, f64, f64)],
        deposit: &Deposit,
        out: &mut Vec<Contact>,
    ) {
        match &self.groups {
            None => find_contacts(world, deposit, out),
            Some(g) => {
                clear_near(g, world, deposit, CONTACT_TOL, &mut self.clear);
                find_contacts_skipping(world, deposit, CONTACT_TOL, &self.clear, out);
            }
        }
    }

    #[inline]
    fn pivot_contact(
        &mut self,
        world: &[(f64, f64, f64)],
        pivot: (f64, f64),
        sense: f64,
        limit: f64,
        deposit: &Deposit,
    ) -> f64 {
        pivot_sweep_grouped(world, self.groups.as_ref(), pivot, sense, limit, deposit)
    }
}

/// `clear[k]`: no deposited disc lies within `tol` of disc k's edge, because every column
/// under the box about its group's circle (widened by the largest radius and `tol`) tops
/// out below that box ([`Deposit::is_clear_from`]); false where that is not known.
fn clear_near(
    g: &Groups,
    world: &[(f64, f64, f64)],
    deposit: &Deposit,
    tol: f64,
    clear: &mut Vec<bool>,
) {
    debug_assert_eq!(g.members.len(), world.len(), "groups of another fragment");
    clear.clear();
    clear.resize(world.len(), false);
    for grp in &g.groups {
        let (cx, cy) = Groups::centre(grp, world);
        let m = grp.reach + deposit.rmax() + tol;
        if deposit.is_clear_from(cx - m, cx + m, cy - m) {
            for &k in &g.members[grp.start..grp.end] {
                clear[k] = true;
            }
        }
    }
}

/// The first contact of a pivot turn (case 4a), in closed form: the discs `world` turn
/// rigidly about `pivot` in `sense` (+1 counter-clockwise); returns the first turning angle
/// at which one of them touches the floor or a deposited disc, 0 if a contact is pressed at
/// once, or a value above `limit` (possibly infinite) if nothing is met within `limit`.
///
/// The sweep is searched in windows of turning angle [a, b], each moving the farthest disc
/// by about [`PIVOT_WINDOW_ARC`]: for each fragment disc, only deposited discs near the arc
/// it sweeps in the window are solved ([`pivot_disc_disc`], with an exact bound deciding
/// which pairs can meet), and the first window with a contact holds the first contact.
/// Public so that tests can compare it with a brute-force march.
pub fn pivot_sweep(
    world: &[(f64, f64, f64)],
    pivot: (f64, f64),
    sense: f64,
    limit: f64,
    deposit: &Deposit,
) -> f64 {
    let groups = (world.len() >= CELL_DISCS).then(|| Groups::of(world, CELL_SIDE));
    pivot_sweep_grouped(world, groups.as_ref(), pivot, sense, limit, deposit)
}

/// [`pivot_sweep`] with the fragment's [`Groups`] made already (none: disc by disc). The
/// same bits either way: a group is passed over only where none of its discs' searches
/// could find anything.
pub fn pivot_sweep_grouped(
    world: &[(f64, f64, f64)],
    groups: Option<&Groups>,
    (px, py): (f64, f64),
    sense: f64,
    limit: f64,
    deposit: &Deposit,
) -> f64 {
    let mut dmax = 0.0f64;
    let mut phi_hit = f64::INFINITY;
    for &(x, y, r) in world {
        let u = (x - px, y - py);
        dmax = dmax.max((u.0 * u.0 + u.1 * u.1).sqrt());
        if let Some(phi) = pivot_disc_floor(u, py, r, sense) {
            phi_hit = phi_hit.min(phi);
        }
    }
    if phi_hit == 0.0 {
        return 0.0;
    }
    let window = (PIVOT_WINDOW_ARC / dmax.max(1e-300)).min(1.0);
    let mut a = 0.0f64;
    let mut rot_a = (0.0, 1.0);
    loop {
        let b = (a + window).min(limit);
        let rot_b = (sense * b).sin_cos();
        let turn = Turn {
            pivot: (px, py),
            sense,
            rot_a,
            rot_b,
        };
        // The first contact in this window over every disc: a minimum, so a large
        // fragment's discs may be searched on several threads ([`Deposit::min_over`]).
        // A large fragment is searched group by group: a group whose swept box lies above
        // every column top under it is passed over with one test (`sweep_cells`).
        let window_hit = match groups {
            None => Deposit::min_over(world, |discs| {
                turn.first_hit(discs.iter().copied(), deposit)
            }),
            Some(gs) => Deposit::min_over_sized(&gs.groups, world.len(), |part| {
                debug_assert_eq!(gs.members.len(), world.len(), "groups of another fragment");
                let mut hit = f64::INFINITY;
                for g in part {
                    if turn.passes_clear(Groups::centre(g, world), g.reach, deposit) {
                        continue;
                    }
                    let members = gs.members[g.start..g.end].iter().map(|&k| world[k]);
                    let h = turn.first_hit(members, deposit);
                    if h < hit {
                        hit = h;
                    }
                    if hit == 0.0 {
                        return 0.0;
                    }
                }
                hit
            }),
        };
        phi_hit = phi_hit.min(window_hit);
        if phi_hit == 0.0 {
            return 0.0;
        }
        if phi_hit <= b || b >= limit {
            break;
        }
        a = b;
        rot_a = rot_b;
    }
    phi_hit
}

/// One window [a, b] of a pivot turn: the pivot, the sense and the rotations (sin, cos) of
/// the window's ends.
struct Turn {
    pivot: (f64, f64),
    sense: f64,
    rot_a: (f64, f64),
    rot_b: (f64, f64),
}

impl Turn {
    /// The first contact within the window of any of `discs` with a deposited disc (the
    /// floor is the caller's): infinite if none, 0 if a contact is pressed at once.
    #[inline]
    fn first_hit(&self, discs: impl Iterator<Item = (f64, f64, f64)>, deposit: &Deposit) -> f64 {
        let ((px, py), sense) = (self.pivot, self.sense);
        let rmax = deposit.rmax();
        let mut hit = f64::INFINITY;
        for (x, y, r) in discs {
            let u = (x - px, y - py);
            let du = (u.0 * u.0 + u.1 * u.1).sqrt();
            if du == 0.0 {
                continue; // the disc on the pivot does not move
            }
            let ua = rotate(u, self.rot_a);
            let ub = rotate(u, self.rot_b);
            let (lo, hi) = arc_bounds(ua, ub, du, sense);
            let m = r + rmax + CONTACT_TOL;
            deposit.for_each_in_box(
                px + lo.0 - m,
                px + hi.0 + m,
                py + lo.1 - m,
                py + hi.1 + m,
                |_, xj, d| {
                    let v = (xj - px, d.y - py);
                    let dd = (v.0 * v.0 + v.1 * v.1).sqrt();
                    let rr = r + d.r;
                    if dd == 0.0 || !can_meet_within(ua, ub, v, du, dd, rr, sense) {
                        return; // the pivot disc itself, or out of reach in this window
                    }
                    if let Some(phi) = pivot_disc_disc(u, v, rr, sense) {
                        if phi < hit {
                            hit = phi;
                        }
                    }
                },
            );
            if hit == 0.0 {
                return 0.0; // nothing can come before a contact pressed at once
            }
        }
        hit
    }

    /// Does every disc within `reach` of `centre` meet no deposited disc in this window,
    /// because the box that circle sweeps (which holds every such disc's search box) lies
    /// above the top of every column under it? ([`Deposit::is_clear_from`].)
    #[inline]
    fn passes_clear(&self, centre: (f64, f64), reach: f64, deposit: &Deposit) -> bool {
        let ((px, py), sense) = (self.pivot, self.sense);
        let u = (centre.0 - px, centre.1 - py);
        let du = (u.0 * u.0 + u.1 * u.1).sqrt();
        let (lo, hi) = arc_bounds(rotate(u, self.rot_a), rotate(u, self.rot_b), du, sense);
        let m = reach + deposit.rmax() + CONTACT_TOL;
        deposit.is_clear_from(px + lo.0 - m, px + hi.0 + m, py + lo.1 - m)
    }
}

/// Arc length (in mean radii) that the farthest disc of a pivoting fragment sweeps per
/// search window. Measured (bench scene, N = 10^5): 0.5 → 3.6, 1 → 2.2, 2 → 1.9, 6 → 1.25,
/// 20 → 1.4 µs per disc per generation; fewer, larger windows win until the boxes hold
/// many discs that the exact bound then rejects.
/// Any positive value gives the same contacts; it only sets the cost.
pub const PIVOT_WINDOW_ARC: f64 = 6.0;

#[inline]
fn rotate(u: (f64, f64), (s, c): (f64, f64)) -> (f64, f64) {
    (c * u.0 - s * u.1, s * u.0 + c * u.1)
}

/// Bounding box (relative to the pivot) of the arc of radius `du` from `ua` to `ub`
/// (less than a half turn, in `sense`): its ends and the axis extremes it passes.
#[inline]
fn arc_bounds(ua: (f64, f64), ub: (f64, f64), du: f64, sense: f64) -> ((f64, f64), (f64, f64)) {
    let mut lo = (ua.0.min(ub.0), ua.1.min(ub.1));
    let mut hi = (ua.0.max(ub.0), ua.1.max(ub.1));
    for e in [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)] {
        let inside =
            sense * (ua.0 * e.1 - ua.1 * e.0) >= 0.0 && sense * (e.0 * ub.1 - e.1 * ub.0) >= 0.0;
        if inside {
            let p = (e.0 * du, e.1 * du);
            lo = (lo.0.min(p.0), lo.1.min(p.1));
            hi = (hi.0.max(p.0), hi.1.max(p.1));
        }
    }
    (lo, hi)
}

/// Can disc i (centre P + u, turning to P + u1 through an arc of less than a half turn in
/// `sense`) come within `rr` of disc j (centre P + v)? Exact and free of trigonometry: the
/// centre distance is smallest where the direction of u is closest to that of v, which
/// is at an end of the arc or, if v's direction lies inside the arc, at v itself; the
/// pair meets iff that smallest distance is at most rr (with the contact tolerance, so
/// that pairs touching now are always handed to the exact solver).
#[inline]
fn can_meet_within(
    u: (f64, f64),
    u1: (f64, f64),
    v: (f64, f64),
    du: f64,
    dd: f64,
    rr: f64,
    sense: f64,
) -> bool {
    // Largest cosine of the angle between u and v along the arc.
    let cos0 = (u.0 * v.0 + u.1 * v.1) / (du * dd);
    let cos1 = (u1.0 * v.0 + u1.1 * v.1) / (du * dd);
    let inside = sense * (u.0 * v.1 - u.1 * v.0) >= 0.0 && sense * (v.0 * u1.1 - v.1 * u1.0) >= 0.0;
    let best_cos = if inside { 1.0 } else { cos0.max(cos1) };
    // dist² = du² + dd² − 2 du dd cos.
    let dist2 = du * du + dd * dd - 2.0 * du * dd * best_cos;
    let reach = rr + CONTACT_TOL;
    dist2 <= reach * reach
}
