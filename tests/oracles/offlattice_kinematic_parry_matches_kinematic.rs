//! `settling: KinematicParry` (the rule's code with parry2d-f64 doing the fall and the
//! contacts) gives the same packings as `settling: Kinematic` (crumble's closed forms): the
//! two geometries are independent implementations of the same questions (parry's ball casts
//! and contact queries over its own `Bvh`, against closed-form roots over the deposit's
//! grid), so agreement checks both.
//!
//! - Paired: every fragment of several generations of a kinematic run, released from the
//!   same pose onto the same deposit, settles by both methods to the same rest kind and the
//!   same disc positions within [`POSITION_TOL`].
//! - Whole runs: the sedimentation and the first cycle of the same scene by each method
//!   give the same packing (as sets of discs), within the tolerances rounding allows.

use crate::support;

use crumble::core::rng::Rng;
use crumble::core::tolerances::CONTACT_TOL;
use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::model::fragments;
use crumble::offlattice::settle::kinematic::Settler;
use crumble::offlattice::settle::kinematic_parry::KinematicParry;
use crumble::offlattice::settle::{Fragment, Release, SettlingMethod};

/// Positions of the two methods agree to this: parry's ball-ball time of impact and the
/// closed-form root differ by rounding (~1e-14 at these heights); a different decision of
/// the rule (another contact, pivot or rest kind) moves discs by O(1) radii instead.
const POSITION_TOL: f64 = 1e-9;

fn scene(settling: &str, seed: u64, radius: &str) -> crumble::scene::OffLatticeScene {
    support::offlattice(&format!(
        "discs: 1500, width: 60.0, mesh: 10.0, generations: 4, seed: {seed}, radius: {radius}, \
         settling: {settling}, output: (pictures: false)"
    ))
}

#[test]
fn every_fragment_settles_alike_from_the_same_release_on_the_same_deposit() {
    let mut total = 0;
    let mut worst = 0.0f64;
    for (seed, radius) in [
        (1, "Gaussian(mean: 1.0, relative_sd: 0.1, truncate_sd: 2.0)"),
        (2, "Fixed(1.0)"),
    ] {
        let sc = scene("Kinematic", seed, radius);
        let mut sim = support::simulation(&sc);
        for g in 1..=3u32 {
            let cut = fragments::cut(&sim.deposit, sc.mesh, CONTACT_TOL);
            let mut rng = Rng::new(sc.seed, g as u64);
            let mut dep = Deposit::new(sc.width, sim.rmax);
            let mut kin = Settler::new(sc.max_pivot_steps);
            let mut par = KinematicParry::new(Settler::new(sc.max_pivot_steps), false);
            for discs in &cut.fragments {
                let frag = Fragment::from_world(discs.iter().copied());
                let angle = rng.uniform() * std::f64::consts::TAU;
                let x = rng.uniform() * sc.width;
                let rel = Release { x, angle };
                let a = kin.settle(&frag, rel, &dep);
                let b = par.settle(&frag, rel, &dep);
                assert_eq!(
                    a.rest, b.rest,
                    "seed {seed} generation {g}: rest kinds differ"
                );
                assert_eq!(a.steps.pivots, b.steps.pivots, "seed {seed} generation {g}");
                for (p, q) in kin.world.iter().zip(par.world()) {
                    let d = (p.0 - q.0).abs().max((p.1 - q.1).abs());
                    worst = worst.max(d);
                    assert!(
                        d <= POSITION_TOL,
                        "seed {seed} generation {g}: {p:?} vs {q:?}"
                    );
                }
                assert_eq!(b.steps.violations, 0);
                total += 1;
                for &(x, y, r) in &kin.world {
                    dep.insert(x, y, r);
                }
            }
            sim.generation(g);
        }
    }
    eprintln!("{total} fragments compared, largest position difference {worst:e}");
    assert!(total > 500);
}

/// Whole runs diverge slowly: the two geometries' rounding differs by ~1e-14, and the rule
/// amplifies a deposit's differences (a contact met at a shallow angle moves by δ/sin α),
/// to ~1e-11 after the sedimentation and up to ~1e-7 after one cycle of these scenes; after a few
/// cycles a decision of the rule (a bond of the cut within CONTACT_TOL, a pivot choice)
/// flips and the packings part. So the whole-run check is bounded to what rounding allows:
/// the sedimentation within [`POSITION_TOL`], the first cycle's rest kinds and pivot counts
/// equal and its positions within [`FIRST_CYCLE_TOL`].
const FIRST_CYCLE_TOL: f64 = 1e-6;

#[test]
fn sedimentation_and_first_cycle_are_the_same_packing() {
    for (seed, radius) in [
        (3, "Gaussian(mean: 1.0, relative_sd: 0.1, truncate_sd: 2.0)"),
        (4, "Fixed(1.0)"),
    ] {
        let mut a = support::simulation(&scene("Kinematic", seed, radius));
        let mut b = support::simulation(&scene("KinematicParry", seed, radius));
        // Discs compared as sets (each disc's nearest in the other packing): the cut
        // orders a portion's discs by (y, x), and equal discs at equal heights (the floor
        // row of a monodisperse packing) swap places on a rounding difference.
        let max_diff = |a: &crumble::offlattice::cycles::Simulation,
                        b: &crumble::offlattice::cycles::Simulation| {
            assert_eq!(a.deposit.len(), b.deposit.len());
            let w = a.deposit.width();
            a.deposit
                .discs()
                .iter()
                .map(|p| {
                    b.deposit
                        .discs()
                        .iter()
                        .map(|q| {
                            support::periodic_dx(p.x, q.x, w)
                                .abs()
                                .max((p.y - q.y).abs())
                        })
                        .fold(f64::INFINITY, f64::min)
                })
                .fold(0.0f64, f64::max)
        };
        let d0 = max_diff(&a, &b);
        assert!(
            d0 <= POSITION_TOL,
            "seed {seed}: sedimentation differs by {d0}"
        );
        let (sa, _) = a.generation(1);
        let (sb, _) = b.generation(1);
        assert_eq!(sa.fragments, sb.fragments);
        assert_eq!(
            sa.rests, sb.rests,
            "seed {seed}: rest counts of the first cycle"
        );
        let d1 = max_diff(&a, &b);
        assert!(
            d1 <= FIRST_CYCLE_TOL,
            "seed {seed}: first cycle differs by {d1}"
        );
        eprintln!("seed {seed}: sedimentation {d0:e}, first cycle {d1:e}");
    }
}
