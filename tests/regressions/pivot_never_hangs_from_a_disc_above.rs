//! Rule 4 pivots only about a *supporting* contact. A fragment disc touching a deposited
//! disc from below (the contact normal points down) is not supported by it: turning about
//! that disc's centre would swing the fragment round its underside as if it were glued
//! there, and end it `Hanging` beneath it (adhesion, which the model excludes). Such a
//! fragment falls.
//!
//! Pins: found in review: the pivot chose the outermost contact whatever its normal.

use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::kinematic::Settler;
use crumble::offlattice::settle::{Fragment, FromPose, Pose, Rest};

#[test]
fn a_disc_touching_a_deposited_disc_from_below_falls_to_the_floor() {
    // Deposited disc A (radius 1) at (10, 5), held up by nothing but the deposit (frozen).
    let mut dep = Deposit::new(100.0, 1.0);
    dep.insert(10.0, 5.0, 1.0);
    // A single disc touching A from below-right: centre at 30° below A's horizontal.
    let a = -std::f64::consts::PI / 6.0;
    let (x0, y0) = (10.0 + 2.0 * a.cos(), 5.0 + 2.0 * a.sin());
    let frag = Fragment {
        discs: vec![(0.0, 0.0, 1.0)],
    };
    let mut pose = Pose {
        x: x0,
        y: y0,
        angle: 0.0,
    };
    let mut settler = Settler::new(1000);
    let (rest, _) = settler.settle_from(&frag, &mut pose, &dep);
    // It drops straight down, away from A, onto the floor: centre (x0, 1), at rest.
    assert_eq!(rest, Rest::Stable);
    let (x, y, _) = settler.world[0];
    assert!(
        (x - x0).abs() < 1e-12 && (y - 1.0).abs() < 1e-12,
        "ended at ({x}, {y})"
    );
}
