//! A pivot turn that starts with a deposited disc touching the fragment's disc *on the line
//! through the pivot* (pivot P, fragment disc i and deposited disc j collinear, i between
//! them: |v| = |u| + r_i + r_j, κ = +1 in `pivot_disc_disc`) is not stopped by j: turning
//! about P only moves i away from j (their distance is smallest at the start, it grows to
//! second order either way). Limit guarded: a touching pair at its closest approach within
//! CONTACT_TOL (|d − D| ≥ r_i + r_j − CONTACT_TOL) is left by either turn (and one at its
//! farthest, d + D ≤ r_i + r_j + CONTACT_TOL, blocks it); the same for a disc touching the
//! floor straight below the pivot.
//!
//! Pins: κ computed in floating point is 1 − ε, acos amplifies ε ~ 1e-16 into roots θ =
//! ±1e-8, and the touching-pair logic took the root on the far side of the current position
//! as the pair's next meeting: the turn stopped after ~2e-8 rad and rule 3 sent the
//! fragment pivoting again (creeping in 1e-8 steps); or, with the rounding of the cross
//! product the other way, the pair counted as pressed together and the turn as blocked at
//! once, so the fragment took the own-disc turn instead and ended jammed. Before the fix,
//! 858 of the 2400 rays below ended jammed after two pivot steps and 35 took an extra
//! creeping step (a creep all the way to the step cap was reported, not seen in this
//! family; the default and monodisperse scenes give the same packings before and after the
//! fix: the case needs an exact tie).

use crumble::core::tolerances::CONTACT_TOL;
use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::kinematic::Settler;
use crumble::offlattice::settle::{Fragment, FromPose, Pose, Rest};

/// Fragment disc i on pivot disc k (centre P) at polar angle `alpha`, deposited disc j on
/// the same ray touching i from beyond, and a second fragment disc o right of i, so that
/// the COM is right of both contacts and the fragment pivots clockwise about P.
fn settle_collinear(alpha: f64) -> (Rest, u32, Vec<(f64, f64, f64)>, Deposit) {
    let p = (20.0, 1.0);
    let (c, s) = (alpha.cos(), alpha.sin());
    let mut dep = Deposit::new(100.0, 1.0);
    dep.insert(p.0, p.1, 1.0); // k, on the floor
    dep.insert(p.0 + 4.0 * c, p.1 + 4.0 * s, 1.0); // j, beyond i on the ray from P
    let i = (p.0 + 2.0 * c, p.1 + 2.0 * s, 1.0);
    let o = (i.0 + 2.0, i.1, 1.0);
    let frag = Fragment::from_world([i, o]);
    let mut pose = Pose {
        x: (i.0 + o.0) / 2.0,
        y: (i.1 + o.1) / 2.0,
        angle: 0.0,
    };
    let mut settler = Settler::new(10_000);
    let (rest, steps) = settler.settle_from(&frag, &mut pose, &dep);
    (rest, steps.pivots, settler.world.clone(), dep)
}

#[test]
fn collinear_touching_pair_does_not_stop_the_turn() {
    // Hand-worked outcome: turning clockwise about P, i leaves j at once, and nothing but
    // the floor lies in o's way (o starts at height 1 + 2 sin α > 2.7, right of P): the
    // fragment turns once, until o touches the floor, and is stable there (COM between the
    // contact of i on k and that of o on the floor).
    let mut wrong = Vec::new();
    for k in 0..2400 {
        // Rays between 61° and 85° above the horizontal (o clear of j and of k).
        let alpha = (61.0 + 0.01 * k as f64).to_radians();
        let (rest, pivots, world, dep) = settle_collinear(alpha);
        let (i, o) = (world[0], world[1]);
        let on_k = ((i.0 - 20.0).powi(2) + (i.1 - 1.0).powi(2)).sqrt() - 2.0;
        if rest != Rest::Stable
            || pivots != 1
            || (o.1 - 1.0).abs() > CONTACT_TOL
            || on_k.abs() > CONTACT_TOL
        {
            wrong.push((alpha, rest, pivots));
        }
        // Independent check of the outcome: no overlap with the deposit, above the floor.
        for &(x, y, r) in &world {
            assert!(y - r > -CONTACT_TOL, "alpha {alpha}: below the floor");
            for d in dep.discs() {
                let dist = ((x - d.x).powi(2) + (y - d.y).powi(2)).sqrt();
                assert!(dist > r + d.r - CONTACT_TOL, "alpha {alpha}: overlap");
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} of 2400 rays end otherwise, e.g. {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(5)]
    );
}
