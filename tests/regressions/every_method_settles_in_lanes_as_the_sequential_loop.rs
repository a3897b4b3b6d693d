//! Settling a generation's fragments (and the discs of the sedimentation) speculatively on
//! several lanes gives, bit for bit, what the plain sequential loop gives, for every
//! settling method that settles in lanes and for any number of lanes.
//!
//! The reference is the plain loop (one thread, `speculate: false`): it shares the settling
//! method, not the speculation or its validation. A lane's footprint is the x range of the
//! deposit searches its settling made (`Deposit::searches_of`), so these runs also check
//! the claim that every read of the kinematic methods goes through those searches: a read
//! outside them would let a speculative result through that the sequential order changes.
//! Each run must have kept speculative results and rejected some, else the validation
//! would not be exercised.

use crate::support::{self, assert_same_trace, offlattice, Trace};
use crumble::offlattice::cycles::Speculation;
use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::registry::method_for;
use crumble::offlattice::settle::{settle_into, Fragment, Release};

fn trace(fields: &str, threads: usize, speculate: bool) -> (Trace, Speculation) {
    support::trace(&offlattice(fields), threads, speculate)
}

/// The scene of `settling` with many fragments per generation: polydisperse, a mesh of a
/// few radii, so that fragments of one batch often land side by side.
fn scene(settling: &str, extra: &str) -> String {
    format!(
        "discs: 1500, width: 80.0, mesh: 5.0, generations: 3, seed: 11, settling: {settling}, \
         output: (pictures: false){extra}"
    )
}

fn lanes_equal_the_plain_loop(fields: &str) {
    // Every fragment through the lanes and their validation (the calling thread settles
    // only the rejected ones), whatever the timing: the counts below then hold.
    crumble::offlattice::cycles::LANES_TAKE_EVERY_FRAGMENT
        .store(true, std::sync::atomic::Ordering::Relaxed);
    crumble::offlattice::cycles::SPECULATIVE_LANES
        .store(true, std::sync::atomic::Ordering::Relaxed);
    let (reference, none) = trace(fields, 1, false);
    assert_eq!(
        none,
        Speculation::default(),
        "the plain loop speculates nothing"
    );
    for lanes in [2, 3, 4] {
        let (parallel, spec) = trace(fields, lanes, true);
        assert_same_trace(&parallel, &reference, &format!("{lanes} lanes ({spec:?})"));
        assert!(spec.accepted > 0, "{lanes} lanes kept nothing: {spec:?}");
        assert!(
            spec.rejected_top + spec.rejected_columns > 0,
            "{lanes} lanes rejected nothing: {spec:?}"
        );
        assert_eq!(spec.rejected_unknown, 0, "the footprint is known: {spec:?}");
        assert_eq!(
            spec.speculated,
            spec.accepted + spec.rejected_top + spec.rejected_columns + spec.rejected_unknown,
            "{spec:?}"
        );
    }
}

#[test]
fn kinematic_lanes_settle_every_fragment_as_the_sequential_loop() {
    lanes_equal_the_plain_loop(&scene("Kinematic", ""));
}

#[test]
fn kinematic_lanes_without_the_own_disc_pivot_settle_as_the_sequential_loop() {
    lanes_equal_the_plain_loop(&scene("Kinematic", ", own_disc_pivot: false"));
}

#[test]
fn kinematic_lanes_with_a_random_mesh_offset_settle_as_the_sequential_loop() {
    lanes_equal_the_plain_loop(&scene(
        "Kinematic",
        ", mesh_offset: Random, radius: Fixed(1.0)",
    ));
}

#[test]
fn rolling_lanes_settle_every_fragment_as_the_sequential_loop() {
    lanes_equal_the_plain_loop(&scene("Rolling", ""));
}

#[test]
fn quasi_static_lanes_settle_every_fragment_as_the_sequential_loop() {
    lanes_equal_the_plain_loop(&scene("QuasiStatic", ""));
}

#[test]
fn a_method_with_an_unknown_footprint_settles_one_fragment_after_the_other() {
    // KinematicParry reads its own index of the deposit, which the searches do not see.
    let fields = "discs: 300, width: 40.0, mesh: 5.0, generations: 1, seed: 2, \
                  settling: KinematicParry, output: (pictures: false)";
    let (reference, _) = trace(fields, 1, false);
    let (two, spec) = trace(fields, 2, true);
    assert_eq!(two, reference);
    assert_eq!(spec, Speculation::default(), "nothing speculated");
}

#[test]
fn a_kinematic_settling_depends_only_on_the_columns_its_searches_visited() {
    // The footprint's claim, hand-made: a fragment settled on a deposit, then again with a
    // disc added in a column its searches did not visit (below the top), gives the same
    // bits; a disc added on its path changes them.
    let scene = offlattice(&scene("Kinematic", ""));
    let mut dep = Deposit::new(80.0, 1.1);
    for i in 0..60 {
        let x = 0.7 + 1.3 * i as f64;
        dep.insert(x, 1.0 + 0.05 * (i % 3) as f64, 1.0);
    }
    dep.insert(40.0, 6.0, 1.0); // the top, far from both settlings below
    let frag = Fragment::from_world([(0.0, 0.0, 1.0), (1.9, 0.4, 0.9), (0.8, 1.7, 1.05)]);
    let release = Release {
        x: 12.3,
        angle: 0.4,
    };
    let mut m = method_for(&scene);
    let (first, searched) = Deposit::searches_of(|| m.settle(&frag, release, &dep));
    let world: Vec<_> = m.world().to_vec();
    assert!(searched.0.is_finite() && searched.1 < 40.0, "{searched:?}");
    let far = 60.0;
    assert!(!dep.search_visits_x(searched.0, searched.1, far));
    let mut more = Deposit::new(80.0, 1.1);
    for d in dep.discs() {
        more.insert(d.x, d.y, d.r);
    }
    more.insert(far, 3.0, 1.0);
    let mut m2 = method_for(&scene);
    let again = m2.settle(&frag, release, &more);
    assert_eq!(again, first);
    assert_eq!(m2.world(), &world[..]);
    // On its path: the fragment lands on it instead.
    let mut on_path = Deposit::new(80.0, 1.1);
    for d in dep.discs() {
        on_path.insert(d.x, d.y, d.r);
    }
    on_path.insert(12.3, 4.0, 1.0);
    let mut m3 = method_for(&scene);
    assert_ne!(m3.settle(&frag, release, &on_path), first);
    // The same settling sequentially into the deposit: the bits the footprint vouches for.
    let mut seq = Deposit::new(80.0, 1.1);
    for d in dep.discs() {
        seq.insert(d.x, d.y, d.r);
    }
    let mut m4 = method_for(&scene);
    assert_eq!(settle_into(&mut *m4, &frag, release, &mut seq), first);
}

#[test]
fn lanes_leave_large_fragments_to_the_committer_and_settle_as_the_sequential_loop() {
    // Small fragments with a few blocks of at least `SPLIT_DISCS` discs among them: the
    // lanes leave the blocks to the calling thread (which settles them exactly, their
    // searches split), and the result is still the sequential loop's, bit for bit.
    use crumble::offlattice::model::deposit::SPLIT_DISCS;
    crumble::offlattice::cycles::LANES_TAKE_EVERY_FRAGMENT
        .store(true, std::sync::atomic::Ordering::Relaxed);
    let scene = offlattice(&scene("Kinematic", ""));
    let mut rng = crumble::core::rng::Rng::new(21, 0);
    let mut frags = Vec::new();
    for k in 0..120 {
        if k % 40 == 17 {
            let side = (SPLIT_DISCS as f64).sqrt().ceil() as usize;
            frags.push(Fragment::from_world(
                (0..side * side).map(|i| ((i % side) as f64 * 2.0, (i / side) as f64 * 2.0, 1.0)),
            ));
        } else {
            let n = 1 + (rng.uniform() * 4.0) as usize;
            frags.push(Fragment::from_world((0..n).map(|i| {
                (
                    i as f64 * 1.9,
                    0.3 * (i % 2) as f64,
                    0.9 + 0.1 * rng.uniform(),
                )
            })));
        }
    }
    let releases: Vec<Release> = frags
        .iter()
        .map(|_| Release {
            x: rng.uniform() * 80.0,
            angle: rng.uniform() * std::f64::consts::TAU,
        })
        .collect();
    let bed = || {
        let mut d = Deposit::new(80.0, 1.1);
        for i in 0..60 {
            d.insert(0.7 + 1.3 * i as f64, 1.0 + 0.05 * (i % 3) as f64, 1.0);
        }
        d
    };
    let mut reference = bed();
    let mut m = method_for(&scene);
    let expected: Vec<_> = frags
        .iter()
        .zip(&releases)
        .map(|(f, &r)| settle_into(&mut *m, f, r, &mut reference))
        .collect();
    for threads in [2, 3] {
        let mut lanes: Vec<_> = (0..threads).map(|_| method_for(&scene)).collect();
        let mut deposit = bed();
        let mut got = Vec::new();
        let spec = support::pool(threads).install(|| {
            crumble::offlattice::cycles::settle_speculatively(
                &mut lanes,
                &frags,
                &releases,
                &mut deposit,
                &mut |_, out, _, _, _| got.push(out.clone()),
            )
        });
        assert_eq!(got, expected, "{threads} lanes ({spec:?})");
        assert_eq!(
            deposit.bits(),
            reference.bits(),
            "{threads} lanes: the deposit"
        );
        assert!(spec.accepted > 0, "{threads} lanes kept nothing: {spec:?}");
    }
}
