//! `Dynamics(batch: K)` settles up to K fragments at once in one rapier world, each meeting
//! only the deposit, and keeps each only if nothing committed before it in its batch lies
//! where it read the deposit. What is guarded, each against something independent of the
//! batching:
//! - a body of a batch lands where the same fragment lands settled alone (the plain
//!   one-world-per-fragment settling; two discs dropped into grooves of a bed of discs, far
//!   apart, and two dropped onto the same spot, which must not meet each other);
//! - a whole batched run gives the same bits on 1 and 2 threads (which fragments share a
//!   world depends on the order and K only), and its packing has no overlap deeper than
//!   `contact_tol` (brute force over all pairs, no code of the deposit's grid);
//! - `batch` together with `parallel: true` is refused, naming the field.

use crate::support::{brute_max_overlap, offlattice, simulation};
use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::dynamics::Dynamics;
use crumble::offlattice::settle::dynamics::DynamicsParams;
use crumble::offlattice::settle::{Fragment, Release, SettlingMethod};
use crumble::scene::Scene;

/// A bed of unit discs touching on the floor (grooves at every even x).
fn bed() -> Deposit {
    let mut d = Deposit::new(120.0, 1.0);
    for k in 0..60 {
        d.insert(1.0 + 2.0 * k as f64, 1.0, 1.0);
    }
    d
}

fn disc() -> Fragment {
    Fragment::from_world([(0.0, 0.0, 1.0)])
}

#[test]
fn a_body_of_a_batch_lands_where_it_lands_alone() {
    let dep = bed();
    for xs in [[30.3, 90.7], [50.2, 50.2]] {
        let frags = [disc(), disc()];
        let releases = xs.map(|x| Release { x, angle: 0.0 });
        let mut m = Dynamics::new(DynamicsParams::DEFAULT);
        let batch = m.batch(&frags, &releases, &dep);
        for (k, b) in batch.iter().enumerate() {
            let mut alone = Dynamics::new(DynamicsParams::DEFAULT);
            let out = alone.settle(&frags[k], releases[k], &dep);
            let (p, q) = (b.outcome.pose, out.pose);
            eprintln!(
                "x = {}: batch ({}, {}), alone ({}, {})",
                xs[k], p.x, p.y, q.x, q.y
            );
            assert_eq!(b.outcome.rest, out.rest);
            // A disc in a groove of touching unit discs rests at height 1 + √3.
            assert!(
                (p.y - (1.0 + 3f64.sqrt())).abs() < 0.02,
                "in the groove: {p:?}"
            );
            assert!(
                (p.x - q.x).abs() < 1e-6 && (p.y - q.y).abs() < 1e-6,
                "batch {p:?} against alone {q:?}"
            );
        }
    }
}

const SCENE: &str = "discs: 900, width: 96.0, mesh: 8.0, generations: 2, seed: 3, \
                     settling: Dynamics(friction: 0.5, batch: 6), output: (pictures: false)";

fn run(threads: usize) -> Vec<[u64; 3]> {
    let scene = offlattice(SCENE);
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| {
            let mut sim = simulation(&scene);
            for g in 1..=2 {
                sim.generation(g);
            }
            let sp = sim.speculation;
            assert!(sp.accepted > 0 && sp.rejected_columns > 0, "{sp:?}");
            let (overlap, pair) = brute_max_overlap(sim.deposit.discs(), scene.width);
            assert!(
                overlap < DynamicsParams::DEFAULT.contact_tol,
                "overlap {overlap} at {pair:?}"
            );
            sim.deposit
                .discs()
                .iter()
                .map(|d| [d.x.to_bits(), d.y.to_bits(), d.r.to_bits()])
                .collect()
        })
}

#[test]
fn a_batched_run_is_the_same_on_any_number_of_threads_and_overlap_free() {
    assert_eq!(run(1), run(2));
}

#[test]
fn batches_with_parallel_lanes_are_refused_naming_the_field() {
    let e = Scene::from_ron(
        "OffLattice(discs: 10, width: 40.0, mesh: 10.0, generations: 1, \
         settling: Dynamics(batch: 4, parallel: true))",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("settling.Dynamics.batch"), "{e}");
}
