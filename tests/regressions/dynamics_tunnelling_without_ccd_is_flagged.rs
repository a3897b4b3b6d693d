//! A fragment that passes through the deposit under rigid-body dynamics without continuous
//! collision detection (CCD) is flagged by the outcome check, and with CCD (the default)
//! the same drop stops on the deposit.
//!
//! Pins: rigid-body dynamics lets a fast fragment pass through the deposit when it moves
//! more than a disc diameter per time step and CCD is off. Found while building the method:
//! rapier 0.36 runs CCD against fixed colliders for fast bodies even when the body's CCD
//! flag is off; crumble's `ccd: false` therefore also sets `max_ccd_substeps = 0`, so that
//! "CCD off" is measurable.
//!
//! Limit it guards: the release pose puts the fragment one radius above the deposit, so
//! it meets it at < sqrt(2 g · 1 radius) = 4.4 radii/s: without CCD a released disc
//! tunnels through a column of three discs at dt = 1 s (9.8 radii in the first step) and
//! not at dt ≤ 0.25 s; a body moving fast (dropped from 400 radii, 89 radii/s) tunnels at
//! dt = 0.1 s. Each time the outcome check (`settling::count_violations`: below the floor or
//! overlapping beyond the tolerance, counted in generations.csv's `violations`) flags it,
//! and with CCD (the default) the same drop stops on the column.

use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::count_violations;
use crumble::offlattice::settle::dynamics::world::World;
use crumble::offlattice::settle::dynamics::Dynamics;
use crumble::offlattice::settle::dynamics::DynamicsParams;
use crumble::offlattice::settle::{Fragment, Release, SettlingMethod};

/// The sleep of rapier's order (0.5 s, stricter than the default's): these drops are about
/// tunnelling, and a body must not count as asleep while it still falls.
fn strict_sleep() -> DynamicsParams {
    DynamicsParams {
        sleep_linear: 0.05,
        sleep_angular: 0.5,
        time_until_sleep: 0.5,
        ..DynamicsParams::DEFAULT
    }
}

fn column() -> Deposit {
    let mut dep = Deposit::new(40.0, 1.0);
    for k in 0..3 {
        dep.insert(20.0, 1.0 + 2.0 * k as f64, 1.0);
    }
    dep
}

/// One disc released by the method (one radius above the column at x = 20).
fn release_drop(dt: f64, ccd: bool) -> (f64, bool) {
    let dep = column();
    let p = DynamicsParams {
        dt,
        ccd,
        max_steps: 2000,
        ..strict_sleep()
    };
    let tol = p.contact_tol;
    let mut m = Dynamics::new(p);
    // The release fall stepped, as the limit above describes (the default ballistic start
    // would skip it: it starts 0.1 radii above the contact at the same landing speed).
    m.speedups.ballistic = false;
    let frag = Fragment {
        discs: vec![(0.0, 0.0, 1.0)],
    };
    m.settle(
        &frag,
        Release {
            x: 20.0,
            angle: 0.0,
        },
        &dep,
    );
    let y = m.world()[0].1;
    (y, (count_violations(m.world(), &dep, tol) > 0))
}

/// One disc dropped from `height` straight over the column, stepped until it is below
/// y = -5 or asleep or 3000 steps; its final centre height.
fn high_drop(height: f64, dt: f64, ccd: bool) -> (f64, bool) {
    let dep = column();
    let p = DynamicsParams {
        dt,
        ccd,
        ..strict_sleep()
    };
    let mut w = World::new(&dep, &p, 1.0);
    w.begin(
        &[(0.0, 0.0, 1.0)],
        (20.0, height, 0.0),
        0.0,
        true,
        true,
        &dep,
    );
    let mut y = height;
    for _ in 0..3000 {
        w.physics.step();
        let b = w.body();
        y = b.translation().y;
        if b.is_sleeping() || y < -5.0 {
            break;
        }
    }
    let x = w.body().translation().x;
    (y, count_violations(&[(x, y, 1.0)], &dep, p.contact_tol) > 0)
}

#[test]
fn released_disc_tunnels_at_one_second_steps_without_ccd_and_is_flagged() {
    // dt = 1 s: the first step moves the disc 9.81 radii down, through the column of
    // three discs, to the floor.
    let (y, bad) = release_drop(1.0, false);
    assert!(y < 5.0, "passes into or through the column: y = {y}");
    assert!(bad, "the tunnelled disc must be flagged (y = {y})");
    // With CCD the same step stops on top of the column.
    let (y, bad) = release_drop(1.0, true);
    assert!(!bad && (y - 7.0).abs() < 0.05, "with CCD: y = {y}");
}

#[test]
fn released_disc_does_not_tunnel_at_steps_up_to_a_quarter_second_without_ccd() {
    for dt in [0.25, 0.1, 1.0 / 30.0, DynamicsParams::DEFAULT.dt] {
        let (y, bad) = release_drop(dt, false);
        assert!(!bad && (y - 7.0).abs() < 0.05, "dt {dt}: y = {y}");
    }
}

#[test]
fn fast_body_without_ccd_tunnels_and_is_flagged() {
    let (y, bad) = high_drop(400.0, 0.1, false);
    assert!(y < 5.0, "passes into or through the column: y = {y}");
    assert!(bad, "the tunnelled disc must be flagged (y = {y})");
}

#[test]
fn fast_body_with_ccd_stops_on_the_column() {
    let (y, bad) = high_drop(400.0, 0.1, true);
    assert!(!bad && (y - 7.0).abs() < 0.05, "y = {y}");
}
