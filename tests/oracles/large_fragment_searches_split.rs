//! A large fragment's per-disc searches are split over the thread pool
//! (`Deposit::min_over`, from `SPLIT_DISCS` discs on). Guarantees:
//! - its fall and its pivot turns are the same bits on 1, 2 and 3 threads, and the x range
//!   its split searches report (the footprint the speculative lanes test) holds every
//!   column the one-thread search visited (a consistency check of the split against the
//!   unsplit code path);
//! - independently, its fall equals a brute-force minimum over every pair of fragment disc
//!   and deposited disc (each periodic image) and the floor, with no column pruning;
//! - a fall whose rounded value lies an ulp under the pruning bound that guards it (a case
//!   found by review) is the same on any number of threads: the pruning never skips a
//!   fall below the best so far, whatever order the discs come in.

use crumble::core::rng::Rng;
use crumble::offlattice::contact::fall_disc_disc::fall_disc_disc;
use crumble::offlattice::contact::fall_disc_floor::fall_disc_floor;
use crumble::offlattice::model::deposit::{Deposit, SPLIT_DISCS};
use crumble::offlattice::settle::fall_distance;
use crumble::offlattice::settle::kinematic::pivot_sweep;

const WIDTH: f64 = 60.0;
const RMAX: f64 = 0.55;

/// A rough bed of discs (radii 0.45–0.55, rows one diameter apart, heights jittered) and a
/// block fragment of 40 × 20 discs above it, in world positions.
fn scene() -> (Deposit, Vec<(f64, f64, f64)>) {
    let mut rng = Rng::new(5, 0);
    let mut d = Deposit::new(WIDTH, RMAX);
    for row in 0..12 {
        for col in 0..60 {
            let hump = 4.0 * (col as f64 * 0.21).sin().abs();
            d.insert(
                col as f64 + 0.5 + 0.1 * rng.uniform(),
                0.5 + row as f64 * 1.1 + hump + 0.3 * rng.uniform(),
                0.45 + 0.1 * rng.uniform(),
            );
        }
    }
    let base = d.top() + 3.0;
    let mut world = Vec::new();
    for i in 0..40 {
        for j in 0..20 {
            world.push((
                10.0 + i as f64 * 1.0 + 0.05 * rng.uniform(),
                base + 0.5 + j as f64 * 1.0,
                0.45 + 0.05 * rng.uniform(),
            ));
        }
    }
    assert!(world.len() >= SPLIT_DISCS, "the fragment must be split");
    (d, world)
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

#[test]
fn a_large_fragments_fall_and_turns_are_the_same_bits_on_any_number_of_threads() {
    let (d, world) = scene();
    let searches = |threads: usize| {
        pool(threads).install(|| {
            let (fall, fall_range) = Deposit::searches_of(|| fall_distance(&world, &d));
            let landed: Vec<_> = world.iter().map(|&(x, y, r)| (x, y - fall, r)).collect();
            // Turns about the centres of the block's bottom corner discs, lifted clear of
            // the bed, both senses.
            let lifted: Vec<_> = landed.iter().map(|&(x, y, r)| (x, y + 0.5, r)).collect();
            let (left, right) = (lifted[0], lifted[lifted.len() - 20]);
            let mut turns = Vec::new();
            for (pivot, sense) in [
                ((left.0, left.1), -1.0),
                ((left.0, left.1), 1.0),
                ((right.0, right.1), 1.0),
                ((right.0, right.1), -1.0),
            ] {
                turns.push(Deposit::searches_of(|| {
                    pivot_sweep(&lifted, pivot, sense, 2.5, &d)
                }));
            }
            (fall, fall_range, turns)
        })
    };
    let (fall1, range1, turns1) = searches(1);
    assert!(fall1.is_finite() && fall1 > 0.0, "fall {fall1}");
    assert!(
        turns1.iter().all(|(phi, _)| *phi > 0.0 && *phi <= 2.5),
        "every turn meets the bed within the limit: {turns1:?}"
    );
    for threads in [2, 3] {
        let (fall, range, turns) = searches(threads);
        assert_eq!(fall.to_bits(), fall1.to_bits(), "fall on {threads} threads");
        assert!(
            range.0 <= range1.0 && range.1 >= range1.1,
            "fall footprint {range:?} on {threads} threads misses part of {range1:?}"
        );
        for (k, ((phi, r), (phi1, r1))) in turns.iter().zip(&turns1).enumerate() {
            assert_eq!(
                phi.to_bits(),
                phi1.to_bits(),
                "turn {k} on {threads} threads"
            );
            assert!(
                r.0 <= r1.0 && r.1 >= r1.1,
                "turn {k}: footprint {r:?} misses part of {r1:?}"
            );
        }
    }
}

#[test]
fn a_large_fragments_split_fall_is_the_brute_force_minimum() {
    let (d, block) = scene();
    // The block at several places along the bed, so that its lowest contact falls in
    // different chunks of the split.
    for shift in 0..12 {
        let world: Vec<_> = block
            .iter()
            .map(|&(x, y, r)| (x + 4.3 * shift as f64, y, r))
            .collect();
        check_fall_against_brute_force(&d, &world);
    }
}

fn check_fall_against_brute_force(d: &Deposit, world: &[(f64, f64, f64)]) {
    let fall = pool(3).install(|| fall_distance(world, d));
    let mut brute = f64::INFINITY;
    for &(x, y, r) in world {
        if let Some(t) = fall_disc_floor(y, r) {
            brute = brute.min(t);
        }
        for disc in d.discs() {
            for image in [-WIDTH, 0.0, WIDTH] {
                if let Some(t) = fall_disc_disc(x - (disc.x + image), y, r, disc.y, disc.r) {
                    brute = brute.min(t);
                }
            }
        }
    }
    assert!(brute.is_finite() && brute > 0.0);
    assert!(
        (fall - brute).abs() <= 1e-12 * brute.max(1.0),
        "split fall {fall}, brute force {brute}"
    );
}

#[test]
fn a_fall_an_ulp_under_its_pruning_bound_is_the_same_on_any_number_of_threads() {
    // Disc A falls to the floor (38.34692592423691). Disc B, later and in another chunk of a
    // split, lies straight above J: its fall rounds to 38.346925924236906, an ulp below
    // A's, while the bound that prunes it rounds to A's value. A loop carrying A's fall as
    // its best must still visit B, as a chunk starting from nothing does.
    let mut d = Deposit::new(WIDTH, 0.6);
    d.insert(10.0, 30.787210140087947, 0.45101380514788436);
    let a = (30.0, 38.84692592423691, 0.5);
    let b = (10.0, 70.15463661686019, 0.5694867473874465);
    let mut world = vec![a];
    for i in 1..600 {
        if i == 300 {
            world.push(b);
        } else {
            world.push((40.0 + (i % 20) as f64 * 0.5, 100.0 + (i / 20) as f64, 0.2));
        }
    }
    let one = pool(1).install(|| fall_distance(&world, &d));
    for threads in [2, 3] {
        let split = pool(threads).install(|| fall_distance(&world, &d));
        assert_eq!(
            split.to_bits(),
            one.to_bits(),
            "{threads} threads: {split} against {one}"
        );
    }
    check_fall_against_brute_force(&d, &world);
}
