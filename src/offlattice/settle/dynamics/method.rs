//! The dynamics settling method itself (feature `dynamics`): see the module's description.

use super::params::{DynamicsParams, SleepSpeed, BALLISTIC_GAP, DYNAMICS_GRAVITY};
use super::world::{World, CORRIDOR_CHECK_STEPS};
use crate::offlattice::model::deposit::Deposit;
use crate::offlattice::settle::balance::{
    equilibrium_tol_for, in_equilibrium, supports_from_contacts,
};
use crate::offlattice::settle::{
    centre_of_mass, fall_distance, find_contacts_tol, place, release_pose_above_top, Batched,
    Cancel, Contact, Footprint, Fragment, Outcome, Pose, Release, Rest, SettlingMethod, Steps,
};
use std::time::Instant;

/// Far below the floor: a body there has tunnelled through it; the run stops it and the
/// outcome check counts the violation.
const BELOW_FLOOR: f64 = -10.0;

/// A velocity change below this (radii/s) from one step to the next, beyond gravity's
/// g·dt, is no contact: the body is still in free fall (a measured phase, `LastRun`).
const FREE_FALL_TOL: f64 = 1e-9;

/// Steps slower than this multiple of both sleep thresholds count as creeping (a measured
/// phase, `LastRun::creep_steps`).
pub const CREEP: f64 = 10.0;

/// Slack (radii) added each side of a settling's [`Footprint`] beyond the searches'
/// own bounds: it covers the rounding of the bounds the searches compute (the samples of
/// the corridor's surface probe, the sums `x ± (r + rmax + tol)`), of order 1e-13 radii.
/// Any positive value is exact; a larger footprint only makes the parallel settling
/// resettle more fragments.
pub const FOOTPRINT_SLACK: f64 = 1.0;

/// The dynamics settling method, with the rapier world of the deposit it settled onto last.
pub struct Dynamics {
    pub params: DynamicsParams,
    /// Corridor scale (1 in runs; tests use larger to show it changes nothing).
    pub corridor_scale: f64,
    /// The method's speed-ups, each of which a measurement or a test may turn off
    /// ([`Speedups`]; all on in runs).
    pub speedups: Speedups,
    cache: Option<World>,
    /// The fragment's discs, contacts and searches of the settling under way (or last).
    probe: Probe,
    /// The footprint of the last settling (None when the world was kept from the
    /// fragment before: its result then depends on that fragment too; or when it was
    /// cancelled).
    footprint: Option<Footprint>,
    /// What stops the settling under way ([`SettlingMethod::set_cancel`]).
    cancel: Option<std::sync::Arc<Cancel>>,
    /// Figures of the last settling.
    pub last: LastRun,
}

/// The speed-ups of [`Dynamics`] over the plain method (a stepped fall, a world per
/// fragment, a ball collider per disc, rapier's sleep, whatever sleeps frozen). All are on
/// in runs ([`Speedups::ALL`]); `crumble-bench dynamics` turns them off one by one to
/// measure what each saves, and the tests that each leaves the landing as it was turn
/// them off to compare. No scene sets them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Speedups {
    /// Start the body at the closed-form first contact of its vertical fall with the
    /// velocity √(2 g d) of that fall (off: rapier steps the fall, for the measurement and
    /// the test that both land alike).
    pub ballistic: bool,
    /// Keep the rapier world between fragments settled onto one growing deposit (off:
    /// one world per fragment, the baseline of the measurement). Ignored with `parallel:
    /// true`: a speculative settling's result must depend on its own reads of the deposit
    /// only, so it always gets a world of its own.
    pub reuse: bool,
    /// Before freezing a sleeping body, check its static equilibrium at the scene's
    /// friction and wake it if it fails (off: whatever sleeps is frozen).
    pub equilibrium_gate: bool,
    /// crumble's own sleep countdown (`time_until_sleep` of consecutive steps with the COM
    /// speed below `sleep_linear` and the angular speed below `sleep_angular`, the body
    /// never put to sleep by rapier). Off: rapier's island manager decides when the body
    /// sleeps (sleep zeroes the velocity) and freezes bodies that are not at rest; only
    /// for the measurement.
    pub own_sleep: bool,
    /// The fragment is one compound collider of balls (cheaper per step,
    /// `crumble-bench dynamics`); off: a ball collider per disc, the baseline of the
    /// measurement.
    pub compound: bool,
}

impl Speedups {
    /// Every speed-up on: the method as it runs.
    pub const ALL: Speedups = Speedups {
        ballistic: true,
        reuse: true,
        equilibrium_gate: true,
        own_sleep: true,
        compound: true,
    };
}

/// What the last settling did, for measurements and tests.
#[derive(Clone, Debug, Default)]
pub struct LastRun {
    /// Fixed deposit colliders modelled (after any growth).
    pub modelled: usize,
    /// The deposit indices of the discs modelled in this settling's world (for the test
    /// that every one lies in a column its footprint visits).
    pub modelled_discs: Vec<u32>,
    /// Times the corridor grew.
    pub grew: u32,
    /// Contacts rapier's narrow phase reports at the end (manifold points with distance
    /// below `contact_tol`), for comparison with the geometric ones.
    pub manifold_contacts: usize,
    /// The world was built for this fragment (not reused).
    pub built: bool,
    /// Fall distance (radii) skipped by the ballistic start.
    pub ballistic_drop: f64,
    /// Steps in free fall (before the first contact changes the velocity).
    pub fall_steps: u32,
    /// Steps of the last stretch below the sleep thresholds (the sleep tail).
    pub tail_steps: u32,
    /// Steps after the first contact, outside the tail, slower than [`CREEP`] times the
    /// sleep thresholds (creeping).
    pub creep_steps: u32,
    /// Times the body fell asleep out of equilibrium and was woken.
    pub wakeups: u32,
    /// Seconds building or checking the world and putting the body in.
    pub build_secs: f64,
    /// Seconds in rapier's steps.
    pub step_secs: f64,
    /// Seconds growing the corridor.
    pub grow_secs: f64,
    /// Seconds of the equilibrium checks of sleeping bodies.
    pub gate_secs: f64,
    /// Seconds of the rest (final contacts, violations).
    pub finish_secs: f64,
}

impl Dynamics {
    pub fn new(params: DynamicsParams) -> Self {
        // A parallel settling needs each fragment's result to depend on its own reads of
        // the deposit only: a world per fragment.
        let parallel = params.parallel;
        Dynamics {
            params,
            corridor_scale: 1.0,
            speedups: Speedups {
                reuse: !parallel,
                ..Speedups::ALL
            },
            cache: None,
            probe: Probe::default(),
            footprint: None,
            cancel: None,
            last: LastRun::default(),
        }
    }
}

/// What one settling reads and reports beside its world: the fragment's discs at the pose
/// last placed, their contacts with the deposit, and the x range (unwrapped) of every
/// search of the deposit so far (its [`Footprint`]).
#[derive(Debug)]
struct Probe {
    world: Vec<(f64, f64, f64)>,
    contacts: Vec<Contact>,
    searched: (f64, f64),
}

impl Default for Probe {
    fn default() -> Self {
        Probe {
            world: Vec::new(),
            contacts: Vec::new(),
            searched: (f64::INFINITY, f64::NEG_INFINITY),
        }
    }
}

impl Probe {
    /// Is the fragment (discs `world`) in static equilibrium on `deposit` at the scene's
    /// friction (the gate before freezing)?
    fn balanced(&mut self, deposit: &Deposit, p: &DynamicsParams) -> bool {
        let tol = p.contact_tol;
        self.searched_around(deposit.rmax() + tol.max(0.0));
        find_contacts_tol(&self.world, deposit, tol, &mut self.contacts);
        let sup = supports_from_contacts(&self.world, &self.contacts);
        in_equilibrium(
            centre_of_mass(&self.world),
            &sup,
            p.friction,
            equilibrium_tol_for(tol),
        )
    }

    /// Widen [`Self::searched`] over the searches of the deposit around the discs of
    /// [`Self::world`] that reach `extra` beyond each disc's radius.
    fn searched_around(&mut self, extra: f64) {
        for &(x, _, r) in &self.world {
            self.searched.0 = self.searched.0.min(x - (r + extra));
            self.searched.1 = self.searched.1.max(x + (r + extra));
        }
    }

    /// The start of a settling: the release pose and, with the ballistic start, moved
    /// down the closed-form vertical fall to [`BALLISTIC_GAP`] above its first contact
    /// (the fall is vertical and without rotation: released at rest, gravity only).
    /// Returns the pose, the vertical velocity and the distance skipped.
    fn start(
        &mut self,
        frag: &Fragment,
        release: Release,
        deposit: &Deposit,
        ballistic: bool,
    ) -> (Pose, f64, f64) {
        self.searched = (f64::INFINITY, f64::NEG_INFINITY);
        let mut start = release_pose_above_top(frag, release, deposit);
        let (mut vy, mut drop) = (0.0, 0.0);
        if ballistic {
            place(frag, &start, &mut self.world);
            self.searched_around(deposit.rmax());
            let d = fall_distance(&self.world, deposit);
            if d.is_finite() && d > BALLISTIC_GAP {
                drop = d - BALLISTIC_GAP;
                start.y -= drop;
                vy = -(2.0 * DYNAMICS_GRAVITY * drop).sqrt();
            }
        }
        (start, vy, drop)
    }

    /// The fragment frozen at `pose`: its discs, its contacts (reach r + rmax + tol) and
    /// the violations of the outcome check (r + rmax): a disc below the floor, an overlap
    /// with the deposit beyond the tolerance, counted, never hidden.
    fn finish(&mut self, frag: &Fragment, pose: &Pose, deposit: &Deposit, tol: f64) -> u32 {
        place(frag, pose, &mut self.world);
        self.searched_around(deposit.rmax() + tol.max(0.0));
        find_contacts_tol(&self.world, deposit, tol, &mut self.contacts);
        crate::offlattice::settle::count_violations(&self.world, deposit, tol)
    }
}

/// One body's countdown to rest, step by step: the sleep test and the measured phases.
struct Countdown {
    /// The sleep countdown: this many consecutive steps below both thresholds.
    sleep_steps: u32,
    g_dt: f64,
    /// Largest distance of a disc's edge from the COM.
    reach: f64,
    fall_steps: u32,
    in_fall: bool,
    prev_vy: f64,
    tail: u32,
    creep: u32,
    wakeups: u32,
}

impl Countdown {
    fn new(p: &DynamicsParams, vy: f64, frag: &Fragment) -> Countdown {
        Countdown {
            sleep_steps: ((p.time_until_sleep / p.dt).round() as u32).max(1),
            g_dt: DYNAMICS_GRAVITY * p.dt,
            reach: frag
                .discs
                .iter()
                .map(|&(x, y, r)| (x * x + y * y).sqrt() + r)
                .fold(0.0f64, f64::max),
            fall_steps: 0,
            in_fall: true,
            prev_vy: vy,
            tail: 0,
            creep: 0,
            wakeups: 0,
        }
    }

    /// After a step that left the body with velocity `v` and angular velocity `om`: has it
    /// been slow for `time_until_sleep`?
    fn slow_for_long(&mut self, p: &DynamicsParams, v: (f64, f64), om: f64) -> bool {
        if self.in_fall {
            if (v.1 - (self.prev_vy - self.g_dt)).abs() < FREE_FALL_TOL && v.0 == 0.0 && om == 0.0 {
                self.fall_steps += 1;
                self.prev_vy = v.1;
            } else {
                self.in_fall = false;
            }
        }
        // As glam's `length` (the same bits as the speed rapier's velocity reports).
        let linear = (v.0 * v.0 + v.1 * v.1).sqrt();
        let speed = match p.sleep_speed {
            SleepSpeed::CentreOfMass => linear,
            SleepSpeed::FarthestPoint => linear + om.abs() * self.reach,
        };
        if speed < p.sleep_linear && om.abs() < p.sleep_angular {
            self.tail += 1;
        } else {
            self.tail = 0;
            if !self.in_fall && speed < CREEP * p.sleep_linear && om.abs() < CREEP * p.sleep_angular
            {
                self.creep += 1;
            }
        }
        self.tail >= self.sleep_steps
    }

    /// Slow for long enough but not in equilibrium: stepped on, counted.
    fn woken(&mut self) {
        self.wakeups += 1;
        self.tail = 0;
    }
}

/// The footprint of a settling whose searches of the deposit so far span `searched` and
/// whose corridor is `corridor`: the corridor's searches are its growths (x ± rmax of the
/// grown corridor) and the probe of its surface (discs of radius rmax over its first x
/// range: ± 2 rmax); [`FOOTPRINT_SLACK`] more each side.
fn footprint_of(searched: (f64, f64), corridor: super::world::Corridor, rmax: f64) -> Footprint {
    Footprint {
        xlo: searched.0.min(corridor.xlo - 2.0 * rmax) - FOOTPRINT_SLACK,
        xhi: searched.1.max(corridor.xhi + 2.0 * rmax) + FOOTPRINT_SLACK,
        reads_top: true,
    }
}

fn pose_of(b: &rapier2d_f64::prelude::RigidBody) -> Pose {
    let t = b.translation();
    Pose {
        x: t.x,
        y: t.y,
        angle: b.rotation().angle(),
    }
}

impl SettlingMethod for Dynamics {
    fn settle(&mut self, frag: &Fragment, release: Release, deposit: &Deposit) -> Outcome {
        let t_build = Instant::now();
        let p = self.params.clone();
        let rmax = deposit.rmax();
        let (start, vy, drop) = self
            .probe
            .start(frag, release, deposit, self.speedups.ballistic);
        let keep = self.speedups.reuse && !p.parallel;
        let reuse = keep && self.cache.as_ref().is_some_and(|w| w.fits(deposit));
        let built = !reuse;
        if !reuse {
            self.cache = Some(World::new(deposit, &p, self.corridor_scale));
        }
        let mut w = self.cache.take().expect("the world was just made");
        w.begin(
            &frag.discs,
            (start.x, start.y, start.angle),
            vy,
            !self.speedups.own_sleep,
            self.speedups.compound,
            deposit,
        );
        let mut count = Countdown::new(&p, vy, frag);
        let build_secs = t_build.elapsed().as_secs_f64();
        let (mut step_secs, mut grow_secs, mut gate_secs) = (0.0, 0.0, 0.0);
        let mut steps = Steps::default();
        let mut rest = Rest::StepCap;
        let mut grew = 0;
        // Stopped under way: None, or Some(the footprint to report).
        let mut cancelled: Option<Option<Footprint>> = None;
        while steps.sim_steps < p.max_steps {
            if let Some(c) = &self.cancel {
                if c.now.load(std::sync::atomic::Ordering::Relaxed) {
                    cancelled = Some(None);
                    break;
                }
                if steps.sim_steps % CORRIDOR_CHECK_STEPS == 0 {
                    if let Some(xs) = c.ahead.get() {
                        let fp = footprint_of(self.probe.searched, w.corridor, rmax);
                        if xs
                            .iter()
                            .any(|&x| deposit.search_visits_x(fp.xlo, fp.xhi, x))
                        {
                            cancelled = Some(Some(fp));
                            break;
                        }
                    }
                }
            }
            let t = Instant::now();
            w.physics.step();
            step_secs += t.elapsed().as_secs_f64();
            steps.sim_steps += 1;
            let b = w.body();
            let (v, om) = (b.linvel(), b.angvel());
            let slow = count.slow_for_long(&p, (v.x, v.y), om);
            let asleep = if !self.speedups.own_sleep {
                b.is_sleeping()
            } else {
                slow
            };
            if asleep {
                if !self.speedups.equilibrium_gate {
                    rest = Rest::Stable;
                    break;
                }
                let t = Instant::now();
                let pose = pose_of(b);
                place(frag, &pose, &mut self.probe.world);
                let ok = self.probe.balanced(deposit, &p);
                gate_secs += t.elapsed().as_secs_f64();
                if ok {
                    rest = Rest::Stable;
                    break;
                }
                // Slow for long enough but not in equilibrium (a balance on one contact
                // beside the COM, within the sleep thresholds): not frozen, stepped on with
                // its velocity as it is (no nudge: its unbalanced weight or torque moves it
                // on by itself). Under rapier's own sleep (`own_sleep` off) sleep has zeroed
                // the velocity; it is woken from rest.
                count.woken();
                if !self.speedups.own_sleep {
                    w.body_mut().wake_up(true);
                }
                continue;
            }
            let t = b.translation();
            if t.y < BELOW_FLOOR {
                rest = Rest::Stable; // tunnelled: the outcome check counts it
                break;
            }
            if steps.sim_steps % CORRIDOR_CHECK_STEPS == 0 {
                let com = (t.x, t.y);
                let t = Instant::now();
                grew += w.keep_inside(deposit, com, count.reach) as u32;
                grow_secs += t.elapsed().as_secs_f64();
            }
        }
        let t_finish = Instant::now();
        let pose = pose_of(w.body());
        steps.violations = self.probe.finish(frag, &pose, deposit, p.contact_tol);
        self.footprint = match cancelled {
            Some(fp) => fp,
            None => built.then(|| footprint_of(self.probe.searched, w.corridor, rmax)),
        };
        let manifold_contacts = w
            .physics
            .narrow_phase
            .contact_pairs()
            .flat_map(|pair| pair.manifolds().iter())
            .flat_map(|m| m.points.iter())
            .filter(|pt| pt.dist < p.contact_tol)
            .count();
        let modelled = w.modelled();
        let modelled_discs = w.modelled_discs();
        if keep {
            self.cache = Some(w);
        }
        steps.wakeups = count.wakeups;
        self.last = LastRun {
            modelled,
            modelled_discs,
            grew,
            manifold_contacts,
            built,
            ballistic_drop: drop,
            fall_steps: count.fall_steps,
            tail_steps: count.tail,
            creep_steps: count.creep,
            wakeups: count.wakeups,
            build_secs,
            step_secs,
            grow_secs,
            gate_secs,
            finish_secs: t_finish.elapsed().as_secs_f64(),
        };
        Outcome { pose, rest, steps }
    }

    fn world(&self) -> &[(f64, f64, f64)] {
        &self.probe.world
    }

    fn contacts(&self) -> &[Contact] {
        &self.probe.contacts
    }

    fn tolerance(&self) -> f64 {
        self.params.contact_tol
    }

    fn footprint(&self) -> Option<Footprint> {
        self.footprint
    }

    fn settles_in_lanes(&self) -> bool {
        self.params.parallel
    }

    fn batch_size(&self) -> Option<usize> {
        (self.params.batch > 0).then_some(self.params.batch as usize)
    }

    /// rapier's resting gaps run from 1e-9 to about 1e-3 radii and its resting
    /// penetrations to a few 1e-3 (the "Resting gaps" histogram of
    /// `results/speed_accuracy.md`): the cut bonds every pair within `contact_tol`.
    fn bond_gap(&self) -> f64 {
        self.params.contact_tol
    }

    fn set_cancel(&mut self, cancel: Option<std::sync::Arc<Cancel>>) {
        self.cancel = cancel;
    }

    fn settle_batch(
        &mut self,
        frags: &[Fragment],
        releases: &[Release],
        deposit: &Deposit,
    ) -> Option<Vec<Batched>> {
        Some(self.batch(frags, releases, deposit))
    }
}

/// One body of a batch ([`Dynamics::batch`]).
struct Slot {
    body: rapier2d_f64::prelude::RigidBodyHandle,
    corridor: super::world::Corridor,
    probe: Probe,
    count: Countdown,
    steps: Steps,
    /// Its rest and final pose, once settled.
    done: Option<(Rest, Pose)>,
}

impl Dynamics {
    /// Settle `frags` at once in one rapier world of `deposit`: each fragment a body of
    /// its own, started as [`SettlingMethod::settle`] starts it, meeting only the deposit
    /// and the floor (never another body of the batch), with its own corridor, sleep
    /// countdown, equilibrium gate and step cap; a settled body leaves the world. The
    /// world's fixed cost per step is paid once for the whole batch. A body's motion is
    /// that of the fragment alone on the deposit; its bits may depend on the other bodies
    /// of the batch (rapier solves every awake body's contacts together), so the batch's
    /// composition is part of the result: it is a function of the fragments' order and
    /// the batch size only, never of the threads. rapier's own sleep (`own_sleep` off) and
    /// a [`Cancel`] do not apply to a batch (its bodies always count down themselves and
    /// run to their rest), and [`Self::last`] is left as the last single settling set it.
    pub fn batch(
        &mut self,
        frags: &[Fragment],
        releases: &[Release],
        deposit: &Deposit,
    ) -> Vec<Batched> {
        let p = self.params.clone();
        let rmax = deposit.rmax();
        let mut w = World::new(deposit, &p, self.corridor_scale);
        let mut slots: Vec<Slot> = frags
            .iter()
            .zip(releases)
            .map(|(frag, &release)| {
                let mut probe = Probe::default();
                let (start, vy, _) = probe.start(frag, release, deposit, self.speedups.ballistic);
                let (body, corridor) = w.add_body(
                    &frag.discs,
                    (start.x, start.y, start.angle),
                    vy,
                    false,
                    self.speedups.compound,
                    true,
                    deposit,
                );
                Slot {
                    body,
                    corridor,
                    probe,
                    count: Countdown::new(&p, vy, frag),
                    steps: Steps::default(),
                    done: None,
                }
            })
            .collect();
        let mut awake = slots.len();
        let mut step = 0;
        while awake > 0 && step < p.max_steps {
            w.physics.step();
            step += 1;
            for (slot, frag) in slots.iter_mut().zip(frags) {
                if slot.done.is_some() {
                    continue;
                }
                slot.steps.sim_steps += 1;
                let b = &w.physics.bodies[slot.body];
                let (v, om) = (b.linvel(), b.angvel());
                let pose = pose_of(b);
                let mut rest = None;
                if slot.count.slow_for_long(&p, (v.x, v.y), om) {
                    if !self.speedups.equilibrium_gate {
                        rest = Some(Rest::Stable);
                    } else {
                        place(frag, &pose, &mut slot.probe.world);
                        if slot.probe.balanced(deposit, &p) {
                            rest = Some(Rest::Stable);
                        } else {
                            slot.count.woken();
                            continue;
                        }
                    }
                } else if pose.y < BELOW_FLOOR {
                    rest = Some(Rest::Stable); // tunnelled: the outcome check counts it
                } else if slot.steps.sim_steps % CORRIDOR_CHECK_STEPS == 0 {
                    let reach = slot.count.reach;
                    w.keep_inside_of(deposit, &mut slot.corridor, (pose.x, pose.y), reach);
                }
                if let Some(rest) = rest {
                    slot.done = Some((rest, pose));
                    w.physics.remove_body(slot.body);
                    awake -= 1;
                }
            }
        }
        slots
            .into_iter()
            .zip(frags)
            .map(|(mut slot, frag)| {
                let (rest, pose) = slot
                    .done
                    .unwrap_or_else(|| (Rest::StepCap, pose_of(&w.physics.bodies[slot.body])));
                slot.steps.violations = slot.probe.finish(frag, &pose, deposit, p.contact_tol);
                slot.steps.wakeups = slot.count.wakeups;
                Batched {
                    outcome: Outcome {
                        pose,
                        rest,
                        steps: slot.steps,
                    },
                    footprint: Some(footprint_of(slot.probe.searched, slot.corridor, rmax)),
                    world: slot.probe.world,
                    contacts: slot.probe.contacts,
                }
            })
            .collect()
    }
}
