//! The speculative parallel settling: the fragments of a generation (or the discs of the
//! sedimentation) settled at once on several lanes (threads), each speculative result kept
//! only when nothing committed before it could have changed a bit of it, so that the
//! output is the sequential loop's for any number of threads. Two ways: rounds of a few
//! fragments per lane on the deposit as it is ([`settle_speculatively`], the dynamics'
//! `parallel: true`), and for the kinematic methods a pipeline of lanes with replicas of
//! the deposit ([`settle_pipelined`], `crumble run`'s default); and the dynamics' batches,
//! several fragments in one world ([`settle_batched`]).

use crate::io::output::thread_cpu_seconds;
use crate::offlattice::model::deposit::Deposit;
use crate::offlattice::settle::{
    settle_into, Cancel, Contact, Footprint, Fragment, Outcome, Release, SettlingMethod,
};

/// Settle the methods whose footprint is their searches (the kinematic methods) in
/// speculative lanes when the run has more than one thread. `crumble run` sets it (unless
/// `--no-lanes`): on the 2-core machine of `results/parallel_scaling.md` the lanes beat
/// the plain loop at l = 20 and 160 and stay under 300 bytes per disc. Off for the library
/// and for sweeps, which already run a run per core. The output is the same either way.
pub static SPECULATIVE_LANES: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

/// The number of lanes a settling method runs on: the run's threads (rayon's pool), if the
/// method settles in lanes ([`SettlingMethod::settles_in_lanes`]) and there is more than
/// one; None: the plain loop.
pub fn lanes_for(method: &dyn SettlingMethod) -> Option<usize> {
    let threads = rayon::current_num_threads();
    let asked = if method.footprint_is_its_searches() {
        SPECULATIVE_LANES.load(std::sync::atomic::Ordering::Relaxed)
    } else {
        method.settles_in_lanes()
    };
    (asked && threads > 1).then_some(threads)
}

/// How the fragments of a generation (or the discs of the sedimentation) are settled,
/// when not simply one after the other.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InOrder {
    /// Speculatively on this many lanes ([`settle_speculatively`]).
    Lanes(usize),
    /// In batches of at most this many fragments at once ([`settle_batched`]).
    Batches(usize),
}

/// The method's way of settling in order: its batches (whatever the threads: the batch's
/// composition is part of the result), else its lanes; None: one after the other.
pub fn in_order_for(method: &dyn SettlingMethod) -> Option<InOrder> {
    match method.batch_size() {
        Some(k) => Some(InOrder::Batches(k)),
        None => lanes_for(method).map(InOrder::Lanes),
    }
}

/// Above this share of a generation's discs in large fragments (at least
/// [`SPLIT_DISCS`](crate::offlattice::model::deposit::SPLIT_DISCS)), the kinematic methods
/// settle it one after the other, each large fragment's searches split over the pool,
/// rather than in lanes: a lane leaves a large fragment to the committing thread, which
/// then settles most of the generation itself while the lanes wait, their few results
/// often stale. Measured (1e6 discs, W = 1280, 4 generations from generation 60, 2 threads:
/// `results/parallel_scaling.md`): l = 160 holds about 80 % of its discs in large
/// fragments, and its lanes took 1.3× the splits' time; l = 20 holds none, and its lanes
/// took 0.8×. The choice sets the cost only: both give the sequential output.
pub const LANES_MAX_LARGE_SHARE: f64 = 0.5;

/// Do lanes pay for a generation of fragments of these sizes ([`LANES_MAX_LARGE_SHARE`])?
/// Always for a method whose footprint is not its searches (the dynamics' rounds: its
/// searches are not split).
pub fn lanes_pay(method: &dyn SettlingMethod, sizes: impl Iterator<Item = usize>) -> bool {
    if !method.footprint_is_its_searches() {
        return true;
    }
    let (mut all, mut large) = (0usize, 0usize);
    for n in sizes {
        all += n;
        if n >= crate::offlattice::model::deposit::SPLIT_DISCS {
            large += n;
        }
    }
    (large as f64) <= LANES_MAX_LARGE_SHARE * all as f64
}

/// What is committed of a fragment settled in order: its index, outcome, world positions
/// and contacts, and the deposit it has just joined.
pub type Commit<'a> = dyn FnMut(usize, &Outcome, &[(f64, f64, f64)], &[Contact], &Deposit) + 'a;

/// Settle `frags` (released at `releases`) in order into `deposit` in batches of at most
/// `size` by `method` ([`SettlingMethod::settle_batch`]): each batch settles the next
/// fragments at once on the deposit as it is, none meeting another; then they are
/// committed in order, each kept only if nothing committed before it since the batch
/// began could have changed what its settling read ([`still_valid`]: the deposit's top is
/// the same and no new disc lies in a column its searches visited), so that the deposit
/// it settled on was, inside its footprint, the one the one-by-one order gives it. The
/// first that is not ends the batch; the next batch starts with it. Which fragments share
/// a batch depends on the order and `size` only, so the output is the same on any number
/// of threads. A method that cannot batch settles one at a time (`settle_into`).
pub fn settle_batched(
    method: &mut dyn SettlingMethod,
    size: usize,
    frags: &[Fragment],
    releases: &[Release],
    deposit: &mut Deposit,
    commit: &mut Commit,
) -> Speculation {
    assert!(size > 0, "a batch holds at least one fragment");
    assert_eq!(frags.len(), releases.len());
    let mut spec = Speculation::default();
    let mut n = 0;
    while n < frags.len() {
        let m = size.min(frags.len() - n);
        let (snap_len, snap_top) = (deposit.len(), deposit.top());
        let t = thread_cpu_seconds();
        let Some(outs) = method.settle_batch(&frags[n..n + m], &releases[n..n + m], deposit) else {
            for k in n..frags.len() {
                let out = settle_into(method, &frags[k], releases[k], deposit);
                commit(k, &out, method.world(), method.contacts(), deposit);
            }
            return spec;
        };
        let secs = thread_cpu_seconds() - t;
        spec.batches += 1;
        spec.speculated += (m - 1) as u64;
        spec.lane_seconds += secs;
        spec.critical_seconds += secs;
        for (i, b) in outs.iter().enumerate() {
            if i > 0 && !spec.keeps(b.footprint, deposit, snap_len, snap_top) {
                break;
            }
            for &(x, y, r) in &b.world {
                deposit.insert(x, y, r);
            }
            commit(n, &b.outcome, &b.world, &b.contacts, deposit);
            n += 1;
        }
    }
    spec
}

/// How the speculative parallel settling went ([`settle_speculatively`]): figures that
/// depend on the number of lanes (never the output), for the tests and the benchmark.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Speculation {
    /// Rounds of settling at once (each on the deposit as it was when the round began;
    /// the first fragment of each exact).
    pub batches: u64,
    /// Fragments settled speculatively: every settling of a round but its first (a
    /// fragment settled again after a rejection counts again).
    pub speculated: u64,
    /// Speculative results kept: nothing committed since their snapshot could change them.
    pub accepted: u64,
    /// Rejected (settled again): a fragment committed before raised the deposit's top,
    /// which the result depends on.
    pub rejected_top: u64,
    /// Rejected (settled again): a disc committed before lies in a column they searched.
    pub rejected_columns: u64,
    /// Rejected (settled again): the method did not report what it read.
    pub rejected_unknown: u64,
    /// CPU seconds of every settling of every lane (the threads' own clocks: time spent
    /// waiting for a core on a loaded machine is not counted).
    pub lane_seconds: f64,
    /// Sum over the rounds of the CPU seconds of the round's busiest lane (a speculation
    /// stopped under way counted until it stopped): an estimate of the elapsed time of
    /// the settling on a machine with a free core per lane (a timing, like the one above,
    /// for the benchmark).
    pub critical_seconds: f64,
    /// Pipelined lanes: elapsed seconds the committing thread spent judging and committing
    /// (validation, inserts, the caller's commit), none settling or waiting: the part of
    /// the work no number of lanes takes off it.
    pub serial_seconds: f64,
}

impl Speculation {
    /// Is a speculative result with `footprint`, settled on the deposit when it held
    /// `snap_len` discs under the top `snap_top`, still valid ([`still_valid`])? Counted
    /// as kept, or as rejected for its reason.
    fn keeps(
        &mut self,
        footprint: Option<Footprint>,
        deposit: &Deposit,
        snap_len: usize,
        snap_top: f64,
    ) -> bool {
        match still_valid(footprint, deposit, snap_len, snap_top) {
            Ok(()) => {
                self.accepted += 1;
                true
            }
            Err(why) => {
                match why {
                    Stale::Top => self.rejected_top += 1,
                    Stale::Columns => self.rejected_columns += 1,
                    Stale::Unknown => self.rejected_unknown += 1,
                }
                false
            }
        }
    }

    /// [`Self::keeps`] for a result not yet at its turn: a rejection is counted, a result
    /// still valid is not (it is judged again at its turn).
    fn keeps_for_now(
        &mut self,
        footprint: Option<Footprint>,
        deposit: &Deposit,
        snap_len: usize,
        snap_top: f64,
    ) -> bool {
        still_valid(footprint, deposit, snap_len, snap_top).is_ok()
            || self.keeps(footprint, deposit, snap_len, snap_top)
    }

    pub fn add(&mut self, o: &Speculation) {
        self.batches += o.batches;
        self.speculated += o.speculated;
        self.accepted += o.accepted;
        self.rejected_top += o.rejected_top;
        self.rejected_columns += o.rejected_columns;
        self.rejected_unknown += o.rejected_unknown;
        self.lane_seconds += o.lane_seconds;
        self.critical_seconds += o.critical_seconds;
        self.serial_seconds += o.serial_seconds;
    }

    /// What was done since `earlier` (a reading of the same running sum): e.g. the
    /// cycles' own counts, the simulation's sum less the sedimentation's.
    pub fn since(&self, earlier: &Speculation) -> Speculation {
        Speculation {
            batches: self.batches - earlier.batches,
            speculated: self.speculated - earlier.speculated,
            accepted: self.accepted - earlier.accepted,
            rejected_top: self.rejected_top - earlier.rejected_top,
            rejected_columns: self.rejected_columns - earlier.rejected_columns,
            rejected_unknown: self.rejected_unknown - earlier.rejected_unknown,
            lane_seconds: self.lane_seconds - earlier.lane_seconds,
            critical_seconds: self.critical_seconds - earlier.critical_seconds,
            serial_seconds: self.serial_seconds - earlier.serial_seconds,
        }
    }

    /// The share of the speculative results kept (None: nothing speculated).
    pub fn kept_share(&self) -> Option<f64> {
        (self.speculated > 0).then(|| self.accepted as f64 / self.speculated as f64)
    }
}

/// Why a speculative result is not kept.
enum Stale {
    Top,
    Columns,
    Unknown,
}

/// Is a result computed on the deposit as it was when it held `snap_len` discs and had the
/// top `snap_top` still the one the deposit gives now? Yes when no disc added since lies in
/// a column that a search over the result's footprint visits ([`Deposit::changed_since`])
/// and, if the result depends on the top, the top is the same: every read of the settling
/// then returns what it returned (in the same order), so the settling repeats bit for bit.
fn still_valid(
    footprint: Option<Footprint>,
    deposit: &Deposit,
    snap_len: usize,
    snap_top: f64,
) -> Result<(), Stale> {
    let top_moved = deposit.top() != snap_top;
    // A settling stopped because the top rose reports no footprint: counted for the top.
    let Some(fp) = footprint else {
        return Err(if top_moved {
            Stale::Top
        } else {
            Stale::Unknown
        });
    };
    if fp.reads_top && top_moved {
        return Err(Stale::Top);
    }
    if deposit.changed_since(fp.xlo, fp.xhi, snap_len) {
        return Err(Stale::Columns);
    }
    Ok(())
}

/// A fragment settled in a round of [`settle_speculatively`], waiting for its turn.
struct Pending {
    outcome: Outcome,
    world: Vec<(f64, f64, f64)>,
    contacts: Vec<Contact>,
    footprint: Option<Footprint>,
    /// The deposit's length and top when it was settled.
    snap_len: usize,
    snap_top: f64,
    /// Settled first in its round, on the deposit as it is when its turn comes: exact.
    exact: bool,
}

/// Settle `frags` (released at `releases`) in order into `deposit`, speculatively in
/// parallel on the lanes `lanes` (one settling method each). Methods whose footprint is
/// their searches go through [`settle_pipelined`]; the others (the dynamics'
/// `parallel: true`, a rapier world per fragment: ample work per fragment) in rounds: each
/// settles the next fragments without a result at once, one per lane, on the deposit as it
/// is, the first of them exactly; then results are committed in order. A result is kept
/// only if nothing committed since its snapshot could have changed it ([`Footprint`]: no
/// new disc in a column its searches visited, and the same top if it read it); the first
/// that is not is settled again in the next round (exactly, as its first), and the
/// results after it wait there with their own snapshots. Every result kept is therefore
/// bit for bit what the method gives settling the fragments one after the other in a
/// fresh state each (`settle_into` in order), for any number of lanes, provided the method
/// reports a footprint only for a settling that depends on nothing else. `commit` is
/// called for each fragment in order, after its discs joined the deposit, with its index,
/// its outcome and its world positions and contacts.
pub fn settle_speculatively(
    lanes: &mut [Box<dyn SettlingMethod>],
    frags: &[Fragment],
    releases: &[Release],
    deposit: &mut Deposit,
    commit: &mut Commit,
) -> Speculation {
    use rayon::prelude::*;
    use std::collections::VecDeque;
    assert!(!lanes.is_empty(), "at least one lane");
    assert_eq!(frags.len(), releases.len());
    if lanes.len() > 1 && lanes.iter().all(|l| l.footprint_is_its_searches()) {
        return settle_pipelined(lanes, frags, releases, deposit, commit);
    }
    let mut spec = Speculation::default();
    // waiting[i]: the result of fragment n + i, if settled and not yet judged.
    let mut waiting: VecDeque<Option<Pending>> = VecDeque::new();
    let mut n = 0;
    while n < frags.len() {
        // This round: the next fragments without a result, one for each lane.
        let todo: Vec<usize> = (n..frags.len())
            .filter(|&k| waiting.get(k - n).is_none_or(|p| p.is_none()))
            .take(lanes.len())
            .collect();
        let used = todo.len();
        let (snap_len, snap_top) = (deposit.len(), deposit.top());
        // The first lane, when done, stops the round's other settlings as soon as they
        // are sure to be rejected (the top rose; a search visited the column of one of
        // its discs). The time they would still take is saved; the result of a stopped
        // settling is rejected in any case (`Cancel`).
        let cancel = std::sync::Arc::new(Cancel::default());
        for lane in &mut lanes[1..used] {
            lane.set_cancel(Some(cancel.clone()));
        }
        let snapshot: &Deposit = deposit;
        let settled: Vec<(usize, Pending, f64)> = lanes[..used]
            .par_iter_mut()
            .zip(todo.par_iter())
            .enumerate()
            .map(|(i, (lane, &k))| {
                let t = thread_cpu_seconds();
                let exact = i == 0;
                // Each lane holds a thread of the pool already, and its CPU time is its own.
                let (outcome, searched) = Deposit::without_splitting(|| {
                    Deposit::searches_of(|| lane.settle(&frags[k], releases[k], snapshot))
                });
                let footprint = if lane.footprint_is_its_searches() {
                    Some(Footprint {
                        xlo: searched.0,
                        xhi: searched.1,
                        reads_top: false,
                    })
                } else {
                    lane.footprint()
                };
                if exact && used > 1 {
                    // The top as `Deposit::insert` will make it.
                    let world = lane.world();
                    let top = world
                        .iter()
                        .fold(snap_top, |top, &(_, y, r)| top.max(y + r));
                    let _ = cancel.ahead.set(world.iter().map(|d| d.0).collect());
                    if top != snap_top {
                        cancel.now.store(true, std::sync::atomic::Ordering::Relaxed);
                    }
                }
                let p = Pending {
                    outcome,
                    world: lane.world().to_vec(),
                    contacts: lane.contacts().to_vec(),
                    footprint,
                    snap_len,
                    snap_top,
                    exact,
                };
                (k, p, thread_cpu_seconds() - t)
            })
            .collect();
        for lane in &mut lanes[1..used] {
            lane.set_cancel(None);
        }
        spec.batches += 1;
        spec.speculated += (used - 1) as u64;
        spec.lane_seconds += settled.iter().map(|o| o.2).sum::<f64>();
        // On a free core per lane, the round lasts as long as its slowest lane.
        spec.critical_seconds += settled.iter().map(|o| o.2).fold(0.0, f64::max);
        for (k, p, _) in settled {
            let i = k - n;
            if waiting.len() <= i {
                waiting.resize_with(i + 1, || None);
            }
            waiting[i] = Some(p);
        }
        // Commit in order while the results hold; the first that does not is settled
        // again, first in the next round.
        while let Some(Some(p)) = waiting.front() {
            if !p.exact && !spec.keeps(p.footprint, deposit, p.snap_len, p.snap_top) {
                waiting[0] = None;
                break;
            }
            let p = waiting.pop_front().flatten().expect("judged above");
            for &(x, y, r) in &p.world {
                deposit.insert(x, y, r);
            }
            commit(n, &p.outcome, &p.world, &p.contacts, deposit);
            n += 1;
        }
        // A waiting result that what is committed already invalidates can only be
        // rejected at its turn (the deposit only grows): settled again in the next round.
        for w in waiting.iter_mut().skip(1) {
            if let Some(p) = w {
                if !spec.keeps_for_now(p.footprint, deposit, p.snap_len, p.snap_top) {
                    *w = None;
                }
            }
        }
    }
    spec
}

/// How far ahead of the last committed fragment a lane of [`settle_pipelined`] may settle,
/// in discs per lane (at least one fragment, at most [`AHEAD_MAX`]): far enough that a
/// lane seldom waits for the committer, near enough that few fragments land in its
/// columns between its replica's state and its turn (large fragments, whose footprints
/// are wide, are overtaken most).
const AHEAD_DISCS_PER_LANE: usize = 256;
const AHEAD_MAX: usize = 64;

/// Spins of a waiting thread of [`settle_pipelined`] before it yields its core (a loaded
/// machine: the thread it waits for may need that core).
const SPINS_BEFORE_YIELD: u32 = 256;

/// When set, the calling thread of [`settle_pipelined`] settles a fragment only when a
/// lane's result for it is rejected, never one that no lane has taken yet: every
/// fragment then goes through the lanes and their validation, whatever the timing of the
/// threads (for the tests of the validation; slower). Who settles a fragment never
/// changes the output.
pub static LANES_TAKE_EVERY_FRAGMENT: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

/// One waiting step of [`settle_pipelined`]: spin, then yield once in a while.
fn wait(spins: &mut u32) {
    *spins += 1;
    if *spins % SPINS_BEFORE_YIELD == 0 {
        std::thread::yield_now();
    } else {
        std::hint::spin_loop();
    }
}

/// `frag` settled by `method` on `deposit`, with the footprint of its searches; `exact`:
/// the deposit is the one its turn will see.
fn settle_on(
    method: &mut dyn SettlingMethod,
    frag: &Fragment,
    release: Release,
    deposit: &Deposit,
    exact: bool,
) -> Pending {
    let (outcome, searched) = Deposit::searches_of(|| method.settle(frag, release, deposit));
    Pending {
        outcome,
        world: method.world().to_vec(),
        contacts: method.contacts().to_vec(),
        footprint: Some(Footprint {
            xlo: searched.0,
            xhi: searched.1,
            reads_top: false,
        }),
        snap_len: deposit.len(),
        snap_top: deposit.top(),
        exact,
    }
}

/// [`settle_speculatively`] for methods whose footprint is their searches
/// ([`SettlingMethod::footprint_is_its_searches`]: the kinematic methods, a few µs per
/// disc), without rounds: the lanes other than the first run on threads of their own for
/// the whole call, each with a replica of the deposit that it brings up to date with the
/// fragments committed so far (inserted in the same order, so the replica is, bit for
/// bit, the deposit as it was at that length) before it takes the next fragment nobody
/// has taken, at most [`AHEAD_DISCS_PER_LANE`] discs per lane ahead of the last committed one. The
/// calling thread commits in order: a lane's result is kept if no disc committed since
/// its replica's length lies in a column its searches visited, else the calling thread
/// settles the fragment again on the deposit itself (exactly); when the next fragment to
/// commit is one nobody has taken, it settles that one itself. The output is therefore
/// the sequential loop's for any number of lanes and any timing of the threads; only the
/// kept share depends on them.
fn settle_pipelined(
    lanes: &mut [Box<dyn SettlingMethod>],
    frags: &[Fragment],
    releases: &[Release],
    deposit: &mut Deposit,
    commit: &mut Commit,
) -> Speculation {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use std::sync::Mutex;
    let len = frags.len();
    let (own, others) = lanes.split_first_mut().expect("at least one lane");
    let discs: usize = frags.iter().map(Fragment::len).sum();
    let mean = discs as f64 / len.max(1) as f64;
    let ahead =
        others.len() * ((AHEAD_DISCS_PER_LANE as f64 / mean.max(1.0)) as usize).clamp(1, AHEAD_MAX);
    let shared = Pipeline {
        frags,
        releases,
        ahead,
        taken: AtomicUsize::new(0),
        committed: AtomicUsize::new(0),
        done: (0..len).map(|_| Mutex::new(None)).collect(),
        unapplied: (0..len).map(|_| AtomicUsize::new(others.len())).collect(),
        slots: (0..len).map(|_| Mutex::new(None)).collect(),
        ready: (0..len).map(|_| AtomicBool::new(false)).collect(),
        left: (0..len).map(|_| AtomicBool::new(false)).collect(),
        lane_seconds: Mutex::new(0.0),
        failed: AtomicBool::new(false),
        gone: AtomicBool::new(false),
    };
    let Pipeline {
        taken,
        committed,
        done,
        slots,
        ready,
        left,
        failed,
        gone,
        ..
    } = &shared;
    let lanes_take_all = LANES_TAKE_EVERY_FRAGMENT.load(Ordering::Relaxed);
    let has_lanes = !others.is_empty();
    let mut spec = Speculation::default();
    std::thread::scope(|scope| {
        for lane in others.iter_mut() {
            let replica = deposit.clone();
            let shared = &shared;
            scope.spawn(move || shared.lane(&mut **lane, replica));
        }
        struct Gone<'a>(&'a AtomicBool);
        impl Drop for Gone<'_> {
            fn drop(&mut self) {
                self.0.store(true, Ordering::Release);
            }
        }
        let _gone = Gone(gone);
        // The calling thread: commit in order; while the next result is not ready, settle
        // the next fragment nobody has taken, on the deposit as it is (exactly if it is
        // the next to commit, else speculatively like a lane).
        let mut mine: Vec<Option<Box<Pending>>> = (0..len).map(|_| None).collect();
        let mut n = 0;
        let mut spins = 0;
        while n < len {
            let lane_result = if mine[n].is_none() && ready[n].load(Ordering::Acquire) {
                slots[n].lock().unwrap_or_else(|p| p.into_inner()).take()
            } else {
                None
            };
            let judged_at = std::time::Instant::now();
            let found = mine[n].take().or(lane_result);
            let p = match found {
                Some(p) if p.exact => Some(p),
                Some(p) => {
                    spec.speculated += 1;
                    spec.keeps(p.footprint, deposit, p.snap_len, p.snap_top)
                        .then_some(p)
                }
                None if left[n].load(Ordering::Acquire) => {
                    mine[n] = Some(shared.settle_here(&mut **own, n, deposit, true));
                    continue;
                }
                None => {
                    let k = taken.load(Ordering::Acquire);
                    let may = failed.load(Ordering::Acquire) || !lanes_take_all;
                    if may
                        && k < len
                        && k <= n + ahead
                        && taken
                            .compare_exchange(k, k + 1, Ordering::AcqRel, Ordering::Acquire)
                            .is_ok()
                    {
                        if k != n && shared.large(k) {
                            left[k].store(true, Ordering::Release);
                            continue;
                        }
                        mine[k] = Some(shared.settle_here(&mut **own, k, deposit, k == n));
                    } else if failed.load(Ordering::Acquire)
                        && k > n
                        && !ready[n].load(Ordering::Acquire)
                    {
                        // A lane died holding it: settle it here.
                        mine[n] = Some(shared.settle_here(&mut **own, n, deposit, true));
                    } else {
                        wait(&mut spins);
                    }
                    continue;
                }
            };
            let serial = judged_at.elapsed().as_secs_f64();
            // A stale result: settled here, exactly.
            let p = p.unwrap_or_else(|| shared.settle_here(&mut **own, n, deposit, true));
            let committed_at = std::time::Instant::now();
            for &(x, y, r) in &p.world {
                deposit.insert(x, y, r);
            }
            commit(n, &p.outcome, &p.world, &p.contacts, deposit);
            if has_lanes {
                *done[n].lock().unwrap_or_else(|p| p.into_inner()) = Some(p.world);
            }
            committed.store(n + 1, Ordering::Release);
            spec.serial_seconds += serial + committed_at.elapsed().as_secs_f64();
            n += 1;
        }
    });
    spec.batches = 1;
    spec.lane_seconds = shared
        .lane_seconds
        .into_inner()
        .unwrap_or_else(|p| p.into_inner());
    spec
}

/// What the threads of [`settle_pipelined`] share.
struct Pipeline<'a> {
    frags: &'a [Fragment],
    releases: &'a [Release],
    /// How many fragments past the last committed one a lane may take.
    ahead: usize,
    /// The next fragment nobody has taken.
    taken: std::sync::atomic::AtomicUsize,
    /// The number committed.
    committed: std::sync::atomic::AtomicUsize,
    /// The discs of each committed fragment (the replicas' source), until every lane has
    /// brought its replica past it: held for the lanes' lag only, not the whole call.
    done: Vec<std::sync::Mutex<Option<Vec<(f64, f64, f64)>>>>,
    /// How many lanes have still to insert fragment k's committed discs.
    unapplied: Vec<std::sync::atomic::AtomicUsize>,
    /// A lane's result for each fragment (boxed: most slots stay empty), and whether it
    /// is there.
    slots: Vec<std::sync::Mutex<Option<Box<Pending>>>>,
    ready: Vec<std::sync::atomic::AtomicBool>,
    /// Fragments a lane took and left to the calling thread ([`Self::large`]).
    left: Vec<std::sync::atomic::AtomicBool>,
    lane_seconds: std::sync::Mutex<f64>,
    /// A lane that panicked: the calling thread stops waiting for it and settles every
    /// fragment itself; the panic is raised again when the lanes are joined.
    failed: std::sync::atomic::AtomicBool,
    /// Set when the calling thread leaves the commit loop, done or panicking: a lane
    /// waiting to be near enough must not wait for commits that will never come.
    gone: std::sync::atomic::AtomicBool,
}

impl Pipeline<'_> {
    /// Fragment k settled by the calling thread on the deposit itself ([`settle_on`]),
    /// boxed: the slots hold a result for a few fragments at a time.
    fn settle_here(
        &self,
        method: &mut dyn SettlingMethod,
        k: usize,
        deposit: &Deposit,
        exact: bool,
    ) -> Box<Pending> {
        Box::new(settle_on(
            method,
            &self.frags[k],
            self.releases[k],
            deposit,
            exact,
        ))
    }

    /// Is fragment k left to the calling thread? A large fragment's footprint is wide and
    /// it takes long, so a lane's result for it is often stale by its turn, and the
    /// calling thread would wait for it with nothing to do; settled exactly at its turn,
    /// its searches are split over the pool instead.
    fn large(&self, k: usize) -> bool {
        self.frags[k].len() >= crate::offlattice::model::deposit::SPLIT_DISCS
    }

    /// One lane: take the next fragment nobody has taken once it is near enough, bring
    /// the replica up to the committed fragments, settle it there, and post the result.
    fn lane(&self, method: &mut dyn SettlingMethod, mut replica: Deposit) {
        use std::sync::atomic::{AtomicBool, Ordering};
        struct Failed<'a>(&'a AtomicBool);
        impl Drop for Failed<'_> {
            fn drop(&mut self) {
                if std::thread::panicking() {
                    self.0.store(true, Ordering::Release);
                }
            }
        }
        let _failed = Failed(&self.failed);
        let len = self.frags.len();
        let t = thread_cpu_seconds();
        let mut applied = 0;
        loop {
            let mut spins = 0;
            let k = loop {
                let k = self.taken.load(Ordering::Acquire);
                if k >= len {
                    break None;
                }
                if k > self.committed.load(Ordering::Acquire) + self.ahead {
                    if self.gone.load(Ordering::Acquire) {
                        break None;
                    }
                    wait(&mut spins);
                    continue;
                }
                if self
                    .taken
                    .compare_exchange(k, k + 1, Ordering::AcqRel, Ordering::Acquire)
                    .is_ok()
                {
                    break Some(k);
                }
            };
            let Some(k) = k else { break };
            if self.large(k) {
                self.left[k].store(true, Ordering::Release);
                continue;
            }
            let upto = self.committed.load(Ordering::Acquire);
            for j in applied..upto {
                let mut world = self.done[j].lock().unwrap_or_else(|p| p.into_inner());
                // Set before `committed` passed j, freed only after every lane read it: a
                // replica missing a fragment would not be the deposit at its length.
                let discs = world
                    .as_ref()
                    .expect("a committed fragment not yet replayed");
                for &(x, y, r) in discs {
                    replica.insert(x, y, r);
                }
                if self.unapplied[j].fetch_sub(1, Ordering::AcqRel) == 1 {
                    *world = None;
                }
            }
            applied = upto;
            let p = Deposit::without_splitting(|| {
                settle_on(method, &self.frags[k], self.releases[k], &replica, false)
            });
            *self.slots[k].lock().unwrap_or_else(|p| p.into_inner()) = Some(Box::new(p));
            self.ready[k].store(true, Ordering::Release);
        }
        *self.lane_seconds.lock().unwrap_or_else(|p| p.into_inner()) += thread_cpu_seconds() - t;
    }
}
