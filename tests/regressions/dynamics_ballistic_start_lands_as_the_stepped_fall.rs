//! The dynamics method does not step the free fall from the release to the first contact:
//! the body starts just above the closed-form first contact of its vertical fall with the
//! fall's speed √(2 g d), and lands where the stepped fall lands, at the same speed.
//!
//! Pins: what the ballistic start could break: landing elsewhere than the stepped fall, or
//! at another speed.
//!
//! Tolerances and their reasons:
//! - a disc dropped on the bare floor rests at height r below its release (closed form) by
//!   both starts, to rapier's resting penetration plus the geometric contact tolerance
//!   ([`REST_TOL`]);
//! - on the fragments of a real generation, rest poses are compared per fragment. Rigid-body
//!   settling is chaotic: the two starts differ by rapier's stepping error of the fall (the
//!   stepped fall, semi-implicit Euler, arrives ~g·dt/2 faster at a pose discretised to a
//!   step), and that difference grows in the rolling of some fragments. The limit is the
//!   same chaos measured between two equally valid integrations: the fraction of fragments
//!   whose ballistic rest is within 0.1 radii of the stepped one must be at least the
//!   fraction of fragments whose stepped rest at dt is within 0.1 radii of the stepped rest
//!   at dt/2, less three binomial standard errors. Both fractions are printed (how often
//!   the chaotic rolling parts them).

use crate::support;

use crumble::core::rng::Rng;
use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::model::fragments;
use crumble::offlattice::settle::dynamics::Dynamics;
use crumble::offlattice::settle::dynamics::DynamicsParams;
use crumble::offlattice::settle::{Fragment, Release, SettlingMethod};

/// Resting penetration of rapier's soft contacts plus the contact tolerance (radii).
const REST_TOL: f64 = 0.02;

/// Two rests within this (radii) agree (the speed–accuracy chart's `agree`).
const AGREE: f64 = 0.1;

fn method(p: &DynamicsParams, ballistic: bool) -> Dynamics {
    let mut m = Dynamics::new(p.clone());
    m.speedups.ballistic = ballistic;
    m
}

#[test]
fn a_disc_dropped_on_the_floor_rests_at_its_radius_by_both_starts() {
    let dep = Deposit::new(20.0, 1.0);
    let frag = Fragment::from_world([(0.0, 0.0, 0.8)]);
    for ballistic in [false, true] {
        let mut m = method(&DynamicsParams::DEFAULT, ballistic);
        let out = m.settle(&frag, Release { x: 7.0, angle: 0.3 }, &dep);
        let (x, y, r) = m.world()[0];
        eprintln!(
            "ballistic {ballistic}: ({x}, {y}), drop skipped {:.3}, fall steps {}, steps {}",
            m.last.ballistic_drop, m.last.fall_steps, out.steps.sim_steps
        );
        assert!((x - 7.0).abs() < 1e-9, "no horizontal force: x unchanged");
        assert!(
            (y - r).abs() < REST_TOL,
            "rests on the floor at height r: {y}"
        );
        if ballistic {
            // The last 0.1 radii (BALLISTIC_GAP) are stepped: a few steps at the landing speed.
            assert!(m.last.ballistic_drop > 0.0 && m.last.fall_steps <= 5);
        } else {
            assert!(m.last.fall_steps > 10, "the stepped fall takes steps");
        }
    }
}

#[test]
fn rest_poses_of_a_generation_match_the_stepped_fall_within_its_own_noise() {
    let scene = support::offlattice("discs: 600, width: 40.0, mesh: 5.0, generations: 1, seed: 2");
    let sim = support::simulation(&scene);
    let cut = fragments::cut(&sim.deposit, scene.mesh, sim.bond_gap);
    let p = DynamicsParams::DEFAULT;
    let half = DynamicsParams {
        dt: p.dt / 2.0,
        ..p.clone()
    };
    let mut stepped = method(&p, false);
    let mut stepped_half = method(&half, false);
    let mut ballistic = method(&p, true);
    let mut rng = Rng::new(scene.seed, 1);
    let mut dep = Deposit::new(scene.width, sim.rmax);
    let (mut n, mut same_ballistic, mut same_half) = (0u32, 0u32, 0u32);
    let mut skipped = 0.0;
    for discs in &cut.fragments {
        let frag = Fragment::from_world(discs.iter().copied());
        let angle = rng.uniform() * std::f64::consts::TAU;
        let x = rng.uniform() * scene.width;
        let rel = Release { x, angle };
        let a = stepped.settle(&frag, rel, &dep);
        let b = ballistic.settle(&frag, rel, &dep);
        skipped += ballistic.last.ballistic_drop;
        let c = stepped_half.settle(&frag, rel, &dep);
        let d = |u: &crumble::offlattice::settle::Outcome,
                 v: &crumble::offlattice::settle::Outcome| {
            ((u.pose.x - v.pose.x).powi(2) + (u.pose.y - v.pose.y).powi(2)).sqrt()
        };
        same_ballistic += (d(&a, &b) <= AGREE) as u32;
        same_half += (d(&a, &c) <= AGREE) as u32;
        n += 1;
        for &(x, y, r) in stepped.world() {
            dep.insert(x, y, r);
        }
    }
    let (fb, fh) = (
        same_ballistic as f64 / n as f64,
        same_half as f64 / n as f64,
    );
    let se = (fh * (1.0 - fh) / n as f64).sqrt();
    eprintln!(
        "{n} fragments: ballistic start within {AGREE} of the stepped fall {fb:.3}; stepped at dt/2 within {AGREE} of it {fh:.3} (3 SE = {:.3}); mean fall skipped {:.2} radii",
        3.0 * se,
        skipped / n as f64
    );
    assert!(n >= 40, "enough fragments ({n})");
    assert!(skipped / n as f64 > 1.0, "the start skips a real fall");
    assert!(
        fb >= fh - 3.0 * se,
        "ballistic {fb:.3} against the noise {fh:.3} ± {se:.3}"
    );
}
