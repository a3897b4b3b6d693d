//! The initial packing of the off-lattice model: random sequential sedimentation of single
//! discs by the settling rule (Visscher & Bolsterli 1972), or discs given by the user (a
//! file of `x,y,r` rows, or a list in the scene), checked for overlaps.

use super::in_order::{settle_in_order, LaneBlock, SEDIMENT_BLOCK_DISCS};
use super::parallel::InOrder;
use crate::core::rng::Rng;
use crate::io::output::Progress;
use crate::offlattice::model::deposit::Deposit;
use crate::offlattice::settle::registry::method_for;
use crate::offlattice::settle::{Fragment, Outcome, Release, Rest};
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
    /// Outcome violations the method found in its own results ([`Steps::violations`]).
    ///
    /// [`Steps::violations`]: crate::offlattice::settle::Steps::violations
    pub violations: u64,
    /// Dynamics: bodies woken because they fell asleep out of static equilibrium.
    pub wakeups: u64,
}

impl RestCounts {
    /// Every counter in a fixed order (a checkpoint stores them so): a new counter is
    /// added at the end, here and in [`Self::from_slice`], and shown as a column of the
    /// observable table (`run/observables/offlattice.rs`).
    pub fn to_vec(&self) -> Vec<u64> {
        vec![
            self.stable,
            self.hanging,
            self.jammed,
            self.frozen,
            self.pivots,
            self.own_disc_pivots,
            self.jammed_hooked,
            self.step_cap,
            self.violations,
            self.wakeups,
        ]
    }

    /// The counters from [`Self::to_vec`]'s order; None for another number of them (a
    /// checkpoint written before `wakeups` was counted has one fewer: it reads as 0).
    pub fn from_slice(v: &[u64]) -> Option<RestCounts> {
        let (v, wakeups) = match v.len() {
            9 => (v, 0),
            10 => (&v[..9], v[9]),
            _ => return None,
        };
        let &[stable, hanging, jammed, frozen, pivots, own_disc_pivots, jammed_hooked, step_cap, violations] =
            v
        else {
            return None;
        };
        Some(RestCounts {
            stable,
            hanging,
            jammed,
            frozen,
            pivots,
            own_disc_pivots,
            jammed_hooked,
            step_cap,
            violations,
            wakeups,
        })
    }

    pub fn add(&mut self, rest: Rest, steps: crate::offlattice::settle::Steps) {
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
        self.violations += steps.violations as u64;
        self.wakeups += steps.wakeups as u64;
    }
}

/// How one disc came to rest, as written in the `rest` column of `packing_NNNN.csv`: the
/// rest of the fragment it settled in ([`Rest`], `jammed` split into `jammed` and `hooked`
/// as [`RestCounts`] counts them), or `given` for a disc of a given initial packing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RestKind {
    Stable,
    Hanging,
    /// Jammed with only supporting contacts.
    Jammed,
    /// Jammed with at least one non-supporting contact (`jammed_hooked`).
    Hooked,
    Frozen,
    /// A disc of a given packing (file or list): it was never settled.
    Given,
    /// A dynamics fragment still awake at the step cap ([`Rest::StepCap`]).
    StepCap,
}

impl RestKind {
    pub const ALL: [RestKind; 7] = [
        RestKind::Stable,
        RestKind::Hanging,
        RestKind::Jammed,
        RestKind::Hooked,
        RestKind::Frozen,
        RestKind::Given,
        RestKind::StepCap,
    ];

    /// Position in [`Self::ALL`] (a checkpoint stores it).
    pub fn index(self) -> u8 {
        Self::ALL.iter().position(|&k| k == self).unwrap() as u8
    }

    pub fn from_index(i: u8) -> Option<RestKind> {
        Self::ALL.get(i as usize).copied()
    }

    pub fn of(rest: Rest, steps: crate::offlattice::settle::Steps) -> RestKind {
        match rest {
            Rest::Stable => RestKind::Stable,
            Rest::Hanging => RestKind::Hanging,
            Rest::Jammed if steps.hooked => RestKind::Hooked,
            Rest::Jammed => RestKind::Jammed,
            Rest::Frozen => RestKind::Frozen,
            Rest::StepCap => RestKind::StepCap,
        }
    }

    /// The word of the `rest` column.
    pub fn word(self) -> &'static str {
        match self {
            RestKind::Stable => "stable",
            RestKind::Hanging => "hanging",
            RestKind::Jammed => "jammed",
            RestKind::Hooked => "hooked",
            RestKind::Frozen => "frozen",
            RestKind::Given => "given",
            RestKind::StepCap => "step_cap",
        }
    }

    /// The kind a word of the `rest` column names.
    pub fn from_word(w: &str) -> Option<RestKind> {
        RestKind::ALL.into_iter().find(|k| k.word() == w)
    }
}

/// Build the initial packing into an empty container; returns it with the rest counts of
/// the sedimentation (all zero for given discs), the rest of each disc, and what the
/// speculative parallel settling did (nothing unless the scene asks for it).
pub fn initial_packing(
    scene: &OffLatticeScene,
    given: Option<&[(f64, f64, f64)]>,
    rmax: f64,
    progress: &mut Progress,
) -> Result<(Deposit, RestCounts, Vec<RestKind>, super::Speculation), SceneError> {
    let mut counts = RestCounts::default();
    match given {
        Some(discs) => {
            let mut dep = Deposit::with_capacity(scene.width, rmax, discs.len());
            for &(x, y, r) in discs {
                dep.insert(x, y, r);
            }
            progress.inc(discs.len() as u64);
            Ok((
                dep,
                counts,
                vec![RestKind::Given; discs.len()],
                Default::default(),
            ))
        }
        None => {
            let n = scene
                .discs
                .expect("validated: discs given for sedimentation");
            let mut rng = Rng::new(scene.seed, 0);
            let mut dep = Deposit::with_capacity(scene.width, rmax, n);
            let mut kinds = Vec::with_capacity(n);
            let mut settler = method_for(scene);
            // Lanes pay for a kinematic method's fragments, not for its single discs
            // (about 1 µs each: the committing thread's share of the work is then as
            // large as the lanes', results/parallel_scaling.md); the dynamics' pay.
            let order = super::parallel::in_order_for(&*settler).filter(|o| {
                !matches!(o, InOrder::Lanes(_)) || !settler.footprint_is_its_searches()
            });
            let mut lanes: Vec<_> = match order {
                Some(InOrder::Lanes(threads)) => (0..threads).map(|_| method_for(scene)).collect(),
                _ => Vec::new(),
            };
            // Each disc's radius, then its release x: the sedimentation's draws.
            let mut next = |_: usize, frag: &mut Fragment| {
                let r = scene.radius.sample(&mut rng);
                let x = rng.uniform() * scene.width;
                frag.discs.clear();
                frag.discs.push((0.0, 0.0, r));
                Release { x, angle: 0.0 }
            };
            let mut commit =
                |k: usize, _: &Fragment, out: &Outcome, _: &[_], _: &[_], _: &Deposit| {
                    counts.add(out.rest, out.steps);
                    kinds.push(RestKind::of(out.rest, out.steps));
                    if k % 4096 == 4095 {
                        progress.inc(4096);
                    }
                };
            let spec = settle_in_order(
                &mut *settler,
                &mut lanes,
                order,
                LaneBlock::Discs(SEDIMENT_BLOCK_DISCS),
                n,
                &mut next,
                &mut dep,
                &mut commit,
            );
            progress.inc((n % 4096) as u64);
            Ok((dep, counts, kinds, spec))
        }
    }
}
