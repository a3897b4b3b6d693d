//! A fragment whose disc is wedged in a pocket (two contacts) and whose turn about the
//! pivot disc's centre is blocked at once by the other wall of the pocket turns about the
//! centre of its wedged disc instead (the own-disc pivot), lowering its COM, as a disc on
//! the floor does.
//!
//! Pins: without the own-disc pivot the fragment was left jammed with its COM outside its
//! contacts (found while measuring the jam rate: such pockets were a share of the jammed
//! fragments).
//!
//! Worked by hand. Floor discs A = (10, 1), B = (12, 1), radius 1, touching. Dimer of
//! radius-1 discs: a in the pocket at (11, 1 + √3), touching A and B; b touching a at
//! 30° above the horizontal, (11 + √3, 2 + √3). COM = (11 + √3/2, 1.5 + √3), right of
//! both contact points (10.5 and 11.5): unstable. The outermost support is B; the COM is
//! left of B's centre, so the COM-lowering turn about B is counter-clockwise, which
//! drives a into A at once: blocked. a is wedged, so the dimer turns clockwise about a's
//! centre: b swings down on its circle of radius 2 about a until it touches B, which
//! (|a − B| = 2, B at −60° from a) happens with b at 0°, after 30°. Then b = (13, 1 + √3),
//! COM = (12, 1 + √3), contact points 10.5, 11.5 and 12.5 (b on B): stable.

use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::kinematic::Settler;
use crumble::offlattice::settle::{Fragment, FromPose, Pose, Rest};

fn pocket() -> (Deposit, Fragment, Pose) {
    let mut dep = Deposit::new(100.0, 1.0);
    dep.insert(10.0, 1.0, 1.0);
    dep.insert(12.0, 1.0, 1.0);
    let s3 = 3f64.sqrt();
    let (c30, s30) = (s3 / 2.0, 0.5);
    let frag = Fragment {
        discs: vec![(-c30, -s30, 1.0), (c30, s30, 1.0)],
    };
    let pose = Pose {
        x: 11.0 + c30,
        y: 1.0 + s3 + s30,
        angle: 0.0,
    };
    (dep, frag, pose)
}

#[test]
fn a_dimer_wedged_in_a_pocket_turns_about_its_wedged_disc_and_rests() {
    let (dep, frag, mut pose) = pocket();
    let mut settler = Settler::new(1000);
    let (rest, steps) = settler.settle_from(&frag, &mut pose, &dep);
    assert_eq!(rest, Rest::Stable);
    assert_eq!(steps.own_disc_pivots, 1);
    let h = 1.0 + 3f64.sqrt();
    let (a, b) = (settler.world[0], settler.world[1]);
    assert!(
        (a.0 - 11.0).abs() < 1e-9 && (a.1 - h).abs() < 1e-9,
        "a ended at {a:?}"
    );
    assert!(
        (b.0 - 13.0).abs() < 1e-9 && (b.1 - h).abs() < 1e-9,
        "b ended at {b:?}"
    );
}

#[test]
fn without_the_own_disc_pivot_the_same_dimer_is_jammed() {
    let (dep, frag, mut pose) = pocket();
    let start = pose;
    let mut settler = Settler::new(1000).with_own_disc_pivot(false);
    let (rest, _) = settler.settle_from(&frag, &mut pose, &dep);
    assert_eq!(rest, Rest::Jammed);
    assert!((pose.x - start.x).abs() < 1e-12 && (pose.y - start.y).abs() < 1e-12);
}
