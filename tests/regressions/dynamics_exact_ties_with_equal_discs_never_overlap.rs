//! Exact ties with equal discs under dynamics never overlap discs: a disc dropped exactly
//! into the symmetric pocket of two touching equal discs, a disc dropped exactly onto the
//! apex of another, and monodisperse packings settled by dynamics (where naive deposition
//! codes overlap discs).
//!
//! Limit it guards: every outcome is overlap-free beyond the method's contact tolerance,
//! no disc is below the floor, and each run's `violations` stay 0; the pocket rest is the
//! closed form y = r (1 + √3) to within the resting penetration, and x the pocket's
//! middle to [`POCKET_X_TOL`].
//!
//! Pins: with rapier's default contact stiffness (60 Hz against fixed bodies)
//! a monodisperse packing at μ = 0.5 had a disc wedged by friction 0.024 radii deep into
//! two others, beyond the contact tolerance (a violation); `contact_frequency` = 240 Hz
//! (the default) brings the largest overlap to ~2e-3.

use crate::support;

/// How far from the pocket's middle the disc may rest. 1e-6 would hold with a 0.5 s sleep;
/// the default sleep is 0.1 s, and the frictionless disc, still centring, is frozen
/// 3e-6 off the middle (measured): the shorter sleep's price in precision, stated here.
const POCKET_X_TOL: f64 = 1e-5;

use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::count_violations;
use crumble::offlattice::settle::dynamics::Dynamics;
use crumble::offlattice::settle::dynamics::DynamicsParams;
use crumble::offlattice::settle::{Fragment, Release, Rest, SettlingMethod};

fn single() -> Fragment {
    Fragment {
        discs: vec![(0.0, 0.0, 1.0)],
    }
}

#[test]
fn disc_in_a_symmetric_pocket_rests_at_the_closed_form() {
    for mu in [0.0, 0.5] {
        let mut dep = Deposit::new(40.0, 1.0);
        dep.insert(19.0, 1.0, 1.0);
        dep.insert(21.0, 1.0, 1.0);
        let p = DynamicsParams {
            friction: mu,
            ..DynamicsParams::DEFAULT
        };
        let tol = p.contact_tol;
        let mut m = Dynamics::new(p);
        let out = m.settle(
            &single(),
            Release {
                x: 20.0,
                angle: 0.0,
            },
            &dep,
        );
        assert_eq!(out.rest, Rest::Stable);
        let (x, y, _) = m.world()[0];
        assert!((x - 20.0).abs() < POCKET_X_TOL, "mu {mu}: x {x}");
        assert!((y - (1.0 + 3f64.sqrt())).abs() < 1e-3, "mu {mu}: y {y}");
        assert_eq!(m.contacts().len(), 2);
        assert!(!(count_violations(m.world(), &dep, tol) > 0));
    }
}

#[test]
fn disc_dropped_on_the_apex_of_an_equal_disc_rests_without_overlap() {
    for mu in [0.0, 0.5] {
        let mut dep = Deposit::new(40.0, 1.0);
        dep.insert(20.0, 1.0, 1.0);
        let p = DynamicsParams {
            friction: mu,
            ..DynamicsParams::DEFAULT
        };
        let tol = p.contact_tol;
        let mut m = Dynamics::new(p);
        let out = m.settle(
            &single(),
            Release {
                x: 20.0,
                angle: 0.0,
            },
            &dep,
        );
        assert!(out.rest == Rest::Stable || out.rest == Rest::StepCap);
        assert!(
            !(count_violations(m.world(), &dep, tol) > 0),
            "{:?}",
            m.world()
        );
        // Perfect symmetry: nothing pushes it sideways, it balances on the apex (as the
        // kinematic rule's COM exactly above a single contact).
        let (x, y, _) = m.world()[0];
        assert!(
            (x - 20.0).abs() < 1e-6 && (y - 3.0).abs() < 1e-3,
            "mu {mu}: {x} {y}"
        );
    }
}

#[test]
fn monodisperse_dynamics_packings_are_overlap_free() {
    for mu in ["0.0", "0.5"] {
        let scene = support::offlattice(&format!(
            "discs: 500, radius: Fixed(1.0), width: 40.0, mesh: 10.0, generations: 2, seed: 11, settling: Dynamics(friction: {mu})"
        ));
        let tol = scene
            .settling
            .get::<crumble::offlattice::settle::dynamics::DynamicsParams>()
            .expect("a Dynamics scene")
            .contact_tol;
        let mut sim = support::simulation(&scene);
        for g in 1..=2 {
            let (st, _) = sim.generation(g);
            let discs = sim.deposit.discs();
            let (ov, pair) = support::brute_max_overlap(discs, scene.width);
            eprintln!(
                "mu {mu} generation {g}: violations {}, largest overlap {ov:.3e}",
                st.rests.violations
            );
            assert_eq!(st.rests.violations, 0, "mu {mu} generation {g}");
            assert!(ov < tol, "mu {mu} generation {g}: overlap {ov} at {pair:?}");
            assert!(discs.iter().all(|d| d.y - d.r > -tol));
            assert_eq!(discs.len(), 500);
        }
    }
}
