//! The pivot turn's first contact is found in closed form (`contact::pivot_disc_disc`, law
//! of cosines), which finds every grazing contact, not by parry's rotational cast, which
//! misses some.
//!
//! Pins: parry2d-f64 0.31's `cast_shapes_nonlinear` (a ball turning about a pivot, a
//! `NonlinearRigidMotion`) misses contacts: a disc whose circle about the pivot passes a
//! fixed disc's edge by a shallow graze goes through it within the sweep unreported (its
//! conservative advancement steps over the short stretch of overlap). The settling method
//! `KinematicParryNonlinearPivot` uses that cast, to measure this
//! (results/kinematic_parry.md).
//!
//! Limit guarded: for grazes of every depth from 1e-1 down to 1e-9 radii, at every
//! position along a half turn, the closed form reports the contact at the angle where the
//! centre distance first equals r_i + r_j (checked against a march of the rotation); this
//! test fails if it ever misses one. The second test documents parry's misses on the same
//! family (it pins parry's limitation: if it fails, parry's cast has been fixed and the
//! nonlinear pivot could be reconsidered).

use crumble::offlattice::contact::pivot_disc_disc;
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query::{cast_shapes_nonlinear, NonlinearRigidMotion};
use parry2d_f64::shape::Ball;

/// Disc i (radius 1) at distance d = 3 from the pivot at the origin, polar angle 0;
/// disc j (radius 1) at distance D = d + 2 − depth (its edge grazed by i's circle to
/// `depth`), at polar angle `beta` ahead in the counter-clockwise sense.
fn graze(depth: f64, beta: f64) -> ((f64, f64), (f64, f64)) {
    let d = 3.0;
    let dd = d + 2.0 - depth;
    ((d, 0.0), (dd * beta.cos(), dd * beta.sin()))
}

/// The grazing family: depths 1e-1 .. 1e-9, positions along a half turn (clear of the
/// start: at the start the discs would overlap).
fn family() -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for e in 1..=9 {
        let depth = 10f64.powi(-e);
        for k in 1..=30 {
            out.push((depth, 0.5 + 2.5 * k as f64 / 30.0));
        }
    }
    out
}

fn dist_at(u: (f64, f64), v: (f64, f64), phi: f64) -> f64 {
    let (s, c) = phi.sin_cos();
    let w = (c * u.0 - s * u.1, s * u.0 + c * u.1);
    ((w.0 - v.0).powi(2) + (w.1 - v.1).powi(2)).sqrt()
}

#[test]
fn closed_form_finds_every_grazing_contact() {
    for (depth, beta) in family() {
        let (u, v) = graze(depth, beta);
        let phi = pivot_disc_disc(u, v, 2.0, 1.0)
            .unwrap_or_else(|| panic!("closed form misses the graze: depth {depth}, at {beta}"));
        // Touching there, and apart at every marched angle before it.
        assert!(
            (dist_at(u, v, phi) - 2.0).abs() < 1e-12,
            "depth {depth}, at {beta}"
        );
        let n = 2000;
        for k in 0..n {
            let a = phi * k as f64 / n as f64;
            assert!(
                dist_at(u, v, a) > 2.0 - 1e-12,
                "overlap before the contact: {depth}"
            );
        }
        // And it is the first root: the graze's entry, before the deepest point at beta.
        assert!(phi < beta, "depth {depth}, at {beta}: {phi}");
    }
}

#[test]
fn parry_nonlinear_cast_misses_grazing_contacts() {
    let mut missed = Vec::new();
    let mut hits = 0;
    for (depth, beta) in family() {
        let (u, v) = graze(depth, beta);
        let truth = pivot_disc_disc(u, v, 2.0, 1.0).unwrap();
        let motion = NonlinearRigidMotion::new(
            Pose::translation(u.0, u.1),
            Vector::new(-u.0, -u.1), // the pivot, in the ball's local frame
            Vector::ZERO,
            1.0,
        );
        let still = NonlinearRigidMotion::constant_position(Pose::translation(v.0, v.1));
        let hit = cast_shapes_nonlinear(
            &motion,
            &Ball::new(1.0),
            &still,
            &Ball::new(1.0),
            0.0,
            std::f64::consts::PI,
            false,
        )
        .expect("ball-ball nonlinear cast is supported");
        match hit {
            Some(h) if (h.time_of_impact - truth).abs() < 1e-6 => hits += 1,
            other => missed.push((depth, beta, other.map(|h| h.time_of_impact))),
        }
    }
    let n = family().len();
    eprintln!(
        "parry's nonlinear cast: {hits} of {n} grazing contacts found, {} missed or wrong",
        missed.len()
    );
    for e in 1..=9 {
        let depth = 10f64.powi(-e);
        let none = missed
            .iter()
            .filter(|x| x.0 == depth && x.2.is_none())
            .count();
        let wrong = missed
            .iter()
            .filter(|x| x.0 == depth && x.2.is_some())
            .count();
        eprintln!("  depth 1e-{e}: of 30, {none} missed, {wrong} at another angle");
    }
    assert!(
        !missed.is_empty(),
        "parry's nonlinear cast found every grazing contact"
    );
}
