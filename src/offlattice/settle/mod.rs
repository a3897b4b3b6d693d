//! The seam through which a fragment settles: its types (fragment, pose, release, contact,
//! rest kind, cost), the trait every settling method implements (directly, or through
//! [`FromPose`] for a method that settles from the released pose), and the geometric helpers
//! that every method shares (placing a fragment, finding its contacts, rule 3, the
//! closed-form fall, counting violations). The methods, one file or folder each, and the
//! registry that picks one for a scene are beside this file; nothing here imports them.

pub mod balance;
pub mod dynamics;
pub mod kinematic;
pub mod kinematic_parry;
pub mod quasi_static;
pub mod registry;
pub mod rolling;
pub mod sweep_cells;

use crate::core::tolerances::{CONTACT_TOL, STABILITY_TOL};
use crate::offlattice::model::deposit::Deposit;

/// Gap between the lowest point of a fragment and the highest point of the deposit when
/// the fragment is released. Any positive value gives the same result (the fall is a
/// closed-form translation); one radius keeps the start clear of rounding.
pub const LIFT_CLEARANCE: f64 = 1.0;

/// A rigid fragment: its discs in the body frame, relative to the centre of mass.
#[derive(Clone, Debug, PartialEq)]
pub struct Fragment {
    /// (x, y, r) of each disc relative to the COM (area-weighted: mass ∝ r² in 2D).
    pub discs: Vec<(f64, f64, f64)>,
}

impl Fragment {
    /// A fragment from discs in world coordinates (unwrapped: no periodic jumps inside).
    pub fn from_world(discs: impl IntoIterator<Item = (f64, f64, f64)>) -> Fragment {
        let discs: Vec<_> = discs.into_iter().collect();
        let (cx, cy) = centre_of_mass(&discs);
        Fragment {
            discs: discs.iter().map(|&(x, y, r)| (x - cx, y - cy, r)).collect(),
        }
    }

    /// [`Self::from_world`] in the world positions' own storage, moved to the body frame in
    /// place (the same discs, bit for bit): the fragment costs no second copy of its discs.
    pub fn take_world(&mut self, mut discs: Vec<(f64, f64, f64)>) {
        let (cx, cy) = centre_of_mass(&discs);
        for d in &mut discs {
            d.0 -= cx;
            d.1 -= cy;
        }
        self.discs = discs;
    }

    pub fn len(&self) -> usize {
        self.discs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.discs.is_empty()
    }
}

/// Area-weighted centre of mass of discs (x, y, r).
pub fn centre_of_mass(discs: &[(f64, f64, f64)]) -> (f64, f64) {
    let (mut m, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for &(x, y, r) in discs {
        let w = r * r;
        m += w;
        sx += w * x;
        sy += w * y;
    }
    (sx / m, sy / m)
}

/// How a fragment came to rest.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rest {
    /// COM between two contacts (or above a single one).
    Stable,
    /// COM at the bottom of its circle about the pivot (case 4c).
    Hanging,
    /// Every possible pivot turn is blocked at once by another contact.
    Jammed,
    /// Reached the cap on pivot steps.
    Frozen,
    /// Dynamics: still awake at the cap on time steps; frozen where it is and counted.
    StepCap,
}

/// A contact of a fragment disc with the deposit or the floor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Index of the fragment's disc.
    pub disc: usize,
    /// The deposited disc (index, and the centre of the image touched), or None: the floor.
    pub with: Option<(u32, f64, f64)>,
    /// x of the contact point.
    pub x: f64,
}

/// Statistics of one settling.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Steps {
    pub pivots: u32,
    /// Pivot turns about the fragment's own disc at a blocked disc contact.
    pub own_disc_pivots: u32,
    /// Jammed with at least one contact that does not support it (a deposited disc
    /// touched from the side or from above: the fragment is hooked in place).
    pub hooked: bool,
    /// The method's own check of its outcome: contacts of the settled fragment that overlap
    /// a deposited disc, or reach below the floor, by more than the method's tolerance
    /// ([`count_violations`]). Counted, never hidden.
    pub violations: u32,
    /// Time steps of a dynamics settling (0 for the kinematic rule).
    pub sim_steps: u32,
    /// Dynamics: times the body fell asleep out of static equilibrium and was woken
    /// (0 for every other method).
    pub wakeups: u32,
}

/// Where a fragment is released (step 1): its COM at x, its body turned by `angle`; it is
/// lifted so that its lowest point is [`LIFT_CLEARANCE`] above the deposit's highest point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Release {
    pub x: f64,
    pub angle: f64,
}

/// What a settling method reports for one fragment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// Final pose (COM x unwrapped).
    pub pose: Pose,
    pub rest: Rest,
    /// What the settling cost (pivot steps, and the method's own counters).
    pub steps: Steps,
}

/// The seam through which the cycles and the initial packing settle a fragment: given the
/// deposit (frozen, not modified), the fragment and its release, a method returns the final
/// pose, rest kind and cost; the fragment's final world positions and contacts stay in the
/// method's buffers until the next call. Every settling method plugs in here.
pub trait SettlingMethod: Send {
    fn settle(&mut self, frag: &Fragment, release: Release, deposit: &Deposit) -> Outcome;
    /// World positions (x unwrapped) of the discs of the fragment settled last.
    fn world(&self) -> &[(f64, f64, f64)];
    /// Contacts of the fragment settled last, at its final pose.
    fn contacts(&self) -> &[Contact];
    /// The method's contact tolerance: gaps below it are contacts (and bonds in the cut of
    /// a packing it built); an overlap deeper than it is a violation.
    fn tolerance(&self) -> f64 {
        CONTACT_TOL
    }
    /// What the last settling read of the deposit, if the method knows it: see
    /// [`Footprint`]. None (the default): unknown, and the fragment is never settled
    /// speculatively.
    fn footprint(&self) -> Option<Footprint> {
        None
    }
    /// Does every read of the deposit by [`Self::settle`] go through the deposit's own
    /// searches on the calling thread (besides its top, width and largest radius), and
    /// does its result depend on nothing kept from an earlier fragment? Then the x range
    /// of those searches ([`Deposit::searches_of`]) is its [`Footprint`], and it can be
    /// settled speculatively. The methods that work from a pose say yes (the blanket impl
    /// of [`FromPose`]), unless they index the deposit themselves.
    fn footprint_is_its_searches(&self) -> bool {
        false
    }
    /// Does the method settle the fragments of a generation on the run's threads, in
    /// speculative lanes (`offlattice::cycles::parallel`)? By default whenever its
    /// footprint is known ([`Self::footprint_is_its_searches`]); a method that reports its
    /// own [`Self::footprint`] says so itself.
    fn settles_in_lanes(&self) -> bool {
        self.footprint_is_its_searches()
    }
    /// The number of fragments the method settles at once in one batch
    /// ([`Self::settle_batch`]), if it settles in batches; None (the default): one at a
    /// time, or in lanes. A batch's composition is part of its result.
    fn batch_size(&self) -> Option<usize> {
        None
    }
    /// Two discs of a packing this method settled are bonded in the next cut when their
    /// gap is below this. The kinematic rules place a resting disc exactly at contact, so
    /// the default is [`CONTACT_TOL`](crate::core::tolerances::CONTACT_TOL); a method whose
    /// rests leave gaps (rigid-body dynamics) answers its own contact tolerance.
    fn bond_gap(&self) -> f64 {
        crate::core::tolerances::CONTACT_TOL
    }
    /// What may stop the next settlings under way ([`Cancel`]; None: nothing). The default
    /// ignores it (the settling runs to its end, which is also correct).
    fn set_cancel(&mut self, _cancel: Option<std::sync::Arc<Cancel>>) {}
    /// Settle `frags` (released at `releases`) all at once, each on `deposit` as it is and
    /// none meeting another, if the method can ([`Batched`]); None (the default): it
    /// settles one fragment at a time.
    fn settle_batch(
        &mut self,
        _frags: &[Fragment],
        _releases: &[Release],
        _deposit: &Deposit,
    ) -> Option<Vec<Batched>> {
        None
    }
}

/// One fragment of a batch settled at once ([`SettlingMethod::settle_batch`]): what
/// [`SettlingMethod::settle`] returns and reports for a fragment settled alone.
#[derive(Clone, Debug)]
pub struct Batched {
    pub outcome: Outcome,
    /// World positions (x unwrapped) of its discs.
    pub world: Vec<(f64, f64, f64)>,
    /// Its contacts at its final pose.
    pub contacts: Vec<Contact>,
    /// What its settling read of the deposit (None: unknown).
    pub footprint: Option<Footprint>,
}

/// What stops a speculative settling under way whose result the speculative parallel
/// settling already knows it will reject (`offlattice::cycles::parallel`). A method that
/// stops for [`Self::now`] reports no footprint; one that stops for [`Self::ahead`]
/// reports the footprint of its searches so far, which visits the column of one of those
/// discs (so its result is rejected on the method's own footprint).
#[derive(Debug, Default)]
pub struct Cancel {
    /// Stop now (the deposit's top rose: the release height moved).
    pub now: std::sync::atomic::AtomicBool,
    /// x (unwrapped) of discs that join the deposit before the result is judged: stop as
    /// soon as a search of the settling visits the column of one of them.
    pub ahead: std::sync::OnceLock<Vec<f64>>,
}

/// Everything a settling read of the deposit, for the speculative parallel settling
/// (`offlattice::cycles::settle_speculatively`): its result was a function of the fragment,
/// its release, the deposit's width, largest radius and [`Deposit::top`], and the contents
/// of the deposit's columns that a search over the x range [`Self::xlo`, `Self::xhi`]
/// (unwrapped) visits ([`Deposit::search_visits`]), nothing else. A method that reports one
/// also keeps no state between fragments that its result depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint {
    pub xlo: f64,
    pub xhi: f64,
    /// The result also depends on [`Deposit::top`] (a release height above the whole
    /// deposit): it holds only while the top is the same.
    pub reads_top: bool,
}

/// The release pose of step 1 for a method whose fall is a closed-form translation (the
/// kinematic methods): COM at `release.x`, turned by `release.angle`, lowest point
/// [`LIFT_CLEARANCE`] above the highest disc of the columns the fragment falls through
/// ([`Deposit::top_over`] of its discs' x ± (r + rmax), the range of the fall's own
/// search). Every disc the straight fall can meet lies below that, so the landing is the
/// one from any greater height; measured over the fall's columns rather than the whole
/// deposit, the settling depends on nothing outside its footprint (the speculative lanes
/// keep its result unless a disc lands in those columns).
pub fn release_pose(frag: &Fragment, release: Release, deposit: &Deposit) -> Pose {
    let (s, c) = release.angle.sin_cos();
    let rmax = deposit.rmax();
    let (mut lo, mut hi, mut lowest) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY);
    for &(x, y, r) in &frag.discs {
        let wx = release.x + c * x - s * y;
        lo = lo.min(wx - (r + rmax));
        hi = hi.max(wx + (r + rmax));
        lowest = lowest.min(s * x + c * y - r);
    }
    Pose {
        x: release.x,
        y: deposit.top_over(lo, hi) + LIFT_CLEARANCE - lowest,
        angle: release.angle,
    }
}

/// The release pose of step 1 above the whole deposit: lowest point [`LIFT_CLEARANCE`]
/// above [`Deposit::top`] (the dynamics, whose fall is stepped and whose impact speed
/// depends on the drop height).
pub fn release_pose_above_top(frag: &Fragment, release: Release, deposit: &Deposit) -> Pose {
    let (s, c) = release.angle.sin_cos();
    let lowest = frag
        .discs
        .iter()
        .map(|&(x, y, r)| s * x + c * y - r)
        .fold(f64::INFINITY, f64::min);
    Pose {
        x: release.x,
        y: deposit.top() + LIFT_CLEARANCE - lowest,
        angle: release.angle,
    }
}

/// Settle `frag` by `method` and add it to `deposit`, which it joins.
pub fn settle_into(
    method: &mut dyn SettlingMethod,
    frag: &Fragment,
    release: Release,
    deposit: &mut Deposit,
) -> Outcome {
    let outcome = method.settle(frag, release, deposit);
    for &(x, y, r) in method.world() {
        deposit.insert(x, y, r);
    }
    outcome
}

/// A settling method that works from a pose (the kinematic rule with either geometry,
/// `Rolling`, `QuasiStatic`): it takes the fragment released by step 1 and settles it,
/// keeping the settled fragment's world positions and contacts. Implementing it is all
/// a new method of this kind needs: the blanket [`SettlingMethod`] impl below releases the
/// fragment, runs [`FromPose::settle_from`] and counts its violations.
pub trait FromPose {
    /// Settle `frag` from `pose` (released above the deposit, or resting on it); `pose` is
    /// updated to the final pose.
    fn settle_from(&mut self, frag: &Fragment, pose: &mut Pose, deposit: &Deposit)
        -> (Rest, Steps);
    /// World positions (x unwrapped) of the discs of the fragment settled last.
    fn world(&self) -> &[(f64, f64, f64)];
    /// Contacts of the fragment settled last, at its final pose.
    fn contacts(&self) -> &[Contact];
    /// The method's contact tolerance (its [`SettlingMethod::tolerance`]): overlaps deeper
    /// than it are counted as violations.
    fn violation_tol(&self) -> f64 {
        CONTACT_TOL
    }
    /// Every read of the deposit goes through its searches, and nothing but buffers is
    /// kept between fragments ([`SettlingMethod::footprint_is_its_searches`]): true unless
    /// the method indexes the deposit itself.
    fn searches_only(&self) -> bool {
        true
    }
}

/// Every method that works from a pose is a settling method: release (step 1),
/// [`FromPose::settle_from`], then its own violations counted at its tolerance.
impl<T: FromPose + Send> SettlingMethod for T {
    fn settle(&mut self, frag: &Fragment, release: Release, deposit: &Deposit) -> Outcome {
        let mut pose = release_pose(frag, release, deposit);
        let (rest, mut steps) = self.settle_from(frag, &mut pose, deposit);
        steps.violations = count_violations(FromPose::world(self), deposit, self.violation_tol());
        Outcome { pose, rest, steps }
    }

    fn world(&self) -> &[(f64, f64, f64)] {
        FromPose::world(self)
    }

    fn contacts(&self) -> &[Contact] {
        FromPose::contacts(self)
    }

    fn tolerance(&self) -> f64 {
        self.violation_tol()
    }

    fn footprint_is_its_searches(&self) -> bool {
        self.searches_only()
    }
}

/// The pose of a fragment: COM position and body angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub angle: f64,
}

/// How far the discs `world` of a rigid fragment fall straight down before the first
/// touches a deposited disc or the floor: the smallest closed-form fall over its discs
/// ([`Deposit::fall_distance_within`]); a large fragment's discs are searched on every
/// thread of the pool ([`Deposit::min_over`]: the same value on any number of threads).
#[inline]
pub fn fall_distance(world: &[(f64, f64, f64)], deposit: &Deposit) -> f64 {
    Deposit::min_over(world, |discs| {
        discs.iter().fold(f64::INFINITY, |best, &(x, y, r)| {
            deposit.fall_distance_within(x, y, r, best)
        })
    })
}

/// World positions (x unwrapped) of a fragment's discs at `pose`, into `out`.
pub fn place(frag: &Fragment, pose: &Pose, out: &mut Vec<(f64, f64, f64)>) {
    let (s, c) = pose.angle.sin_cos();
    out.clear();
    out.extend(
        frag.discs
            .iter()
            .map(|&(x, y, r)| (pose.x + c * x - s * y, pose.y + s * x + c * y, r)),
    );
}

/// Every contact of the discs `world` with the deposit and the floor (gap below
/// [`CONTACT_TOL`]).
pub fn find_contacts(world: &[(f64, f64, f64)], deposit: &Deposit, out: &mut Vec<Contact>) {
    find_contacts_tol(world, deposit, CONTACT_TOL, out)
}

/// Every contact of the discs `world` with the deposit and the floor whose gap is below
/// `tol` (penetrations included), from the geometry alone (a method's own tolerance).
pub fn find_contacts_tol(
    world: &[(f64, f64, f64)],
    deposit: &Deposit,
    tol: f64,
    out: &mut Vec<Contact>,
) {
    find_contacts_skipping(world, deposit, tol, &[], out)
}

/// [`find_contacts_tol`] without searching the deposit near the discs k with
/// `clear[k]` (known to have no deposited disc within reach; the floor is still checked),
/// in the same order: the discs' order, and each disc's contacts in the deposit's.
pub(crate) fn find_contacts_skipping(
    world: &[(f64, f64, f64)],
    deposit: &Deposit,
    tol: f64,
    clear: &[bool],
    out: &mut Vec<Contact>,
) {
    out.clear();
    for (i, &(x, y, r)) in world.iter().enumerate() {
        if y - r < tol {
            out.push(Contact {
                disc: i,
                with: None,
                x,
            });
        }
        if clear.get(i) == Some(&true) {
            continue;
        }
        deposit.for_each_near(x, y, r + deposit.rmax() + tol, |j, xj, d| {
            let dx = xj - x;
            let dy = d.y - y;
            let dist = (dx * dx + dy * dy).sqrt();
            if dist - (r + d.r) < tol {
                out.push(Contact {
                    disc: i,
                    with: Some((j, xj, d.y)),
                    x: x + dx * r / dist,
                });
            }
        });
    }
}

/// Leftmost and rightmost contact point x (infinite and empty for no contacts).
pub(crate) fn contact_span(contacts: &[Contact]) -> (f64, f64) {
    contacts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
            (a.min(c.x), b.max(c.x))
        })
}

/// Rule 3: is a fragment at rest, with these contacts and this COM x?
pub fn is_stable(contacts: &[Contact], com_x: f64) -> bool {
    let (xmin, xmax) = contact_span(contacts);
    com_x >= xmin - STABILITY_TOL && com_x <= xmax + STABILITY_TOL
}

/// Does contact `c` support the fragment (discs `world`)? The floor does, and a deposited
/// disc does when its centre is below the centre of the fragment's disc touching it.
pub(crate) fn supports(c: &Contact, world: &[(f64, f64, f64)]) -> bool {
    c.with.is_none_or(|(_, _, py)| world[c.disc].1 > py)
}

/// The method's own check of a settled fragment (discs `world`, x unwrapped) against the
/// deposit it settled on: the number of (fragment disc, deposited disc) pairs that overlap
/// by more than `tol`, plus the fragment discs that reach below the floor by more than
/// `tol`. Zero for a correct outcome.
pub fn count_violations(world: &[(f64, f64, f64)], deposit: &Deposit, tol: f64) -> u32 {
    let mut n = 0;
    for &(x, y, r) in world {
        if y - r < -tol {
            n += 1;
        }
        deposit.for_each_near(x, y, r + deposit.rmax(), |_, xj, d| {
            let (dx, dy) = (xj - x, d.y - y);
            if (dx * dx + dy * dy).sqrt() < r + d.r - tol {
                n += 1;
            }
        });
    }
    n
}
