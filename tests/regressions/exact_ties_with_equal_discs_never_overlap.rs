//! Exact ties with equal discs, where naive implementations of deposition with rolling
//! overlap discs, never overlap: a disc that reaches the roll-off point exactly where it
//! touches the next disc and the floor; fragments dropped exactly above a disc's centre or
//! a pocket's axis of a hexagonal crystal (two contacts met at once, the COM exactly above
//! a contact); fragments that touch the deposit at the start of a roll; whole monodisperse
//! runs. For both kinematic methods (closed form `Kinematic`, parry `KinematicParry`): no
//! overlap beyond CONTACT_TOL and no disc below the floor (brute force over all pairs,
//! independent of the methods' own check), and the methods' own violation counts zero.
//!
//! Pins: the overlaps naive deposition codes make at exact ties.

use crate::support;

use crumble::core::tolerances::CONTACT_TOL;
use crumble::offlattice::model::deposit::{Deposit, Disc};
use crumble::offlattice::settle::kinematic::Settler;
use crumble::offlattice::settle::kinematic_parry::KinematicParry;
use crumble::offlattice::settle::{settle_into, Fragment, Release, Rest, SettlingMethod};

fn methods() -> Vec<(&'static str, Box<dyn SettlingMethod>)> {
    vec![
        ("Kinematic", Box::new(Settler::new(10_000))),
        (
            "KinematicParry",
            Box::new(KinematicParry::new(Settler::new(10_000), false)),
        ),
    ]
}

fn assert_clean(name: &str, what: &str, discs: &[Disc], width: f64) {
    let (ov, pair) = support::brute_max_overlap(discs, width);
    assert!(
        ov <= CONTACT_TOL,
        "{name}, {what}: overlap {ov:e} of {pair:?}"
    );
    for d in discs {
        assert!(
            d.y - d.r >= -CONTACT_TOL,
            "{name}, {what}: {d:?} below the floor"
        );
    }
}

#[test]
fn roll_off_point_exactly_at_the_next_disc_and_the_floor() {
    // Floor discs at x = 10 and 14 (a gap of one diameter). A disc dropped on the first,
    // right of its top, rolls clockwise and leaves it where the contact normal is
    // horizontal: at (12, 1), which touches the floor and the second disc as well.
    for (name, mut m) in methods() {
        for dx in [0.3, 0.9, 1.5, 1.9] {
            let mut dep = Deposit::new(40.0, 1.0);
            dep.insert(10.0, 1.0, 1.0);
            dep.insert(14.0, 1.0, 1.0);
            let frag = Fragment {
                discs: vec![(0.0, 0.0, 1.0)],
            };
            let out = settle_into(
                &mut *m,
                &frag,
                Release {
                    x: 10.0 + dx,
                    angle: 0.0,
                },
                &mut dep,
            );
            let d = dep.discs()[2];
            assert_eq!(out.rest, Rest::Stable, "{name} dx {dx}");
            assert!(
                (d.x - 12.0).abs() < 1e-9 && (d.y - 1.0).abs() < 1e-9,
                "{name} dx {dx}: rests at ({}, {})",
                d.x,
                d.y
            );
            assert_eq!(out.steps.violations, 0);
            assert_clean(name, "roll-off", dep.discs(), 40.0);
        }
    }
}

/// A hexagonal crystal of `rows` rows of equal discs (radius 1) across the width.
fn crystal(width: f64, rows: usize) -> Deposit {
    let mut dep = Deposit::new(width, 1.0);
    let n = (width / 2.0).round() as usize;
    for row in 0..rows {
        for k in 0..n {
            let x = 1.0 + 2.0 * k as f64 + if row % 2 == 1 { 1.0 } else { 0.0 };
            dep.insert(x, 1.0 + row as f64 * 3f64.sqrt(), 1.0);
        }
    }
    dep
}

#[test]
fn drops_onto_a_hexagonal_crystal_at_its_symmetry_points() {
    let width = 40.0;
    // Single discs, dimers and a trimer, dropped exactly above disc centres, pocket axes
    // and contact points of the top row, at the angles that put their discs level or
    // upright.
    let dimer = Fragment::from_world([(0.0, 0.0, 1.0), (2.0, 0.0, 1.0)]);
    let trimer = Fragment::from_world([(0.0, 0.0, 1.0), (2.0, 0.0, 1.0), (1.0, 3f64.sqrt(), 1.0)]);
    let single = Fragment {
        discs: vec![(0.0, 0.0, 1.0)],
    };
    for (name, mut m) in methods() {
        let mut dep = crystal(width, 4);
        let mut k = 0;
        for frag in [&single, &dimer, &trimer] {
            for angle in [
                0.0,
                std::f64::consts::FRAC_PI_2,
                std::f64::consts::FRAC_PI_3,
                std::f64::consts::PI,
            ] {
                for x in [2.0, 3.0, 2.5, 21.0, 20.0, 1.0, 0.0, 39.0] {
                    let x = (x + 7.0 * k as f64) % width;
                    k += 1;
                    let out = settle_into(&mut *m, frag, Release { x, angle }, &mut dep);
                    assert_ne!(
                        out.rest,
                        Rest::Frozen,
                        "{name}: frozen at x {x}, angle {angle}"
                    );
                    assert_eq!(out.steps.violations, 0, "{name}: x {x}, angle {angle}");
                }
            }
        }
        assert_clean(name, "crystal", dep.discs(), width);
    }
}

#[test]
fn monodisperse_runs_never_overlap() {
    for settling in ["Kinematic", "KinematicParry"] {
        for seed in [1, 2] {
            let scene = support::offlattice(&format!(
                "discs: 1200, radius: Fixed(1.0), width: 40.0, mesh: 10.0, generations: 4, \
                 seed: {seed}, settling: {settling}"
            ));
            let mut sim = support::simulation(&scene);
            assert_clean(settling, "sedimentation", sim.deposit.discs(), scene.width);
            for g in 1..=scene.generations {
                let (st, _) = sim.generation(g);
                assert_eq!(
                    st.rests.violations, 0,
                    "{settling} seed {seed} generation {g}"
                );
                assert_eq!(st.rests.frozen, 0, "{settling} seed {seed} generation {g}");
                assert_clean(settling, "cycle", sim.deposit.discs(), scene.width);
            }
        }
    }
}

#[test]
fn the_methods_own_check_counts_overlaps_and_discs_below_the_floor() {
    use crumble::offlattice::settle::count_violations;
    let mut dep = Deposit::new(40.0, 1.0);
    dep.insert(39.5, 1.0, 1.0);
    // Touching (gap 0) and clear: no violation.
    assert_eq!(
        count_violations(&[(1.5, 1.0, 1.0), (10.0, 5.0, 1.0)], &dep, CONTACT_TOL),
        0
    );
    // Overlapping across the periodic side by 1e-6, and 1e-6 below the floor.
    assert_eq!(
        count_violations(&[(1.5 - 1e-6, 1.0, 1.0)], &dep, CONTACT_TOL),
        1
    );
    assert_eq!(
        count_violations(&[(10.0, 1.0 - 1e-6, 1.0)], &dep, CONTACT_TOL),
        1
    );
}
