//! The dynamics' fragment is one rapier collider, a compound of its balls (cheaper per step
//! than one ball collider per disc: one broad-phase leaf and one contact pair per deposited
//! disc it nears; `crumble-bench dynamics`), with the mass, centre of mass and moment of
//! inertia of its discs, and the contacts of the same discs as balls.
//!
//! Pins: what the compound could break: the body's mass, centre of mass or moment of
//! inertia (parry sums a compound's parts; a mistake in the parts' poses or density moves
//! the COM or changes the inertia, and with them every rolling motion), or its contacts (a
//! compound's contact manifolds are found through its own BVH, not the broad phase).
//!
//! Against closed forms: a disc of radius r at density 1 has mass π r² and moment of
//! inertia m r² / 2 about its centre; the body's are their sums (parallel axes), the COM the
//! mass-weighted mean. Tolerance [`MASS_TOL`]: relative, f64 rounding of a few sums. And a
//! hand-worked rest: a dimer dropped tilted onto the bare floor ends lying flat, both discs
//! on the floor, with either body.

use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::dynamics::world::World;
use crumble::offlattice::settle::dynamics::Dynamics;
use crumble::offlattice::settle::dynamics::DynamicsParams;
use crumble::offlattice::settle::{Fragment, Release, SettlingMethod};
use std::f64::consts::PI;

/// Relative agreement of rapier's mass properties with the closed form: rounding only.
const MASS_TOL: f64 = 1e-12;

/// Resting penetration of rapier's soft contacts plus the contact tolerance (radii), as in
/// the ballistic-start test.
const REST_TOL: f64 = 0.02;

/// Three unequal discs, not centred on the body origin (x, y, r).
const DISCS: [(f64, f64, f64); 3] = [(0.3, -0.2, 1.0), (2.2, 0.4, 0.9), (0.9, 1.9, 1.1)];

fn closed_form() -> (f64, (f64, f64), f64) {
    let m: Vec<f64> = DISCS.iter().map(|&(_, _, r)| PI * r * r).collect();
    let total: f64 = m.iter().sum();
    let cx = DISCS.iter().zip(&m).map(|(d, m)| m * d.0).sum::<f64>() / total;
    let cy = DISCS.iter().zip(&m).map(|(d, m)| m * d.1).sum::<f64>() / total;
    let inertia = DISCS
        .iter()
        .zip(&m)
        .map(|(&(x, y, r), m)| m * (0.5 * r * r + (x - cx).powi(2) + (y - cy).powi(2)))
        .sum();
    (total, (cx, cy), inertia)
}

#[test]
fn compound_and_per_disc_bodies_have_the_closed_form_mass_com_and_inertia() {
    let (mass, com, inertia) = closed_form();
    let dep = Deposit::new(40.0, 1.1);
    for compound in [true, false] {
        let mut w = World::new(&dep, &DynamicsParams::DEFAULT, 1.0);
        w.begin(&DISCS, (20.0, 30.0, 0.0), 0.0, false, compound, &dep);
        let mp = &w.body().mass_properties().local_mprops;
        let (m, c, i) = (mp.mass(), mp.local_com, mp.principal_inertia());
        eprintln!(
            "compound {compound}: mass {m}, com ({}, {}), inertia {i}",
            c.x, c.y
        );
        assert!(
            (m - mass).abs() <= MASS_TOL * mass,
            "mass {m} against {mass}"
        );
        assert!(
            (c.x - com.0).abs() <= MASS_TOL * 3.0 && (c.y - com.1).abs() <= MASS_TOL * 3.0,
            "COM ({}, {}) against {com:?}",
            c.x,
            c.y
        );
        assert!(
            (i - inertia).abs() <= MASS_TOL * inertia,
            "inertia {i} against {inertia}"
        );
    }
}

#[test]
fn a_tilted_dimer_dropped_on_the_floor_lies_flat_with_either_body() {
    let dep = Deposit::new(40.0, 1.0);
    // Two touching unit discs; released at 0.5 rad: it lands on one disc and tips over.
    let frag = Fragment::from_world([(0.0, 0.0, 1.0), (2.0, 0.0, 1.0)]);
    for compound in [true, false] {
        let mut m = Dynamics::new(DynamicsParams::DEFAULT);
        m.speedups.compound = compound;
        let out = m.settle(
            &frag,
            Release {
                x: 20.0,
                angle: 0.5,
            },
            &dep,
        );
        eprintln!(
            "compound {compound}: {:?} after {} steps, discs {:?}",
            out.rest,
            out.steps.sim_steps,
            m.world()
        );
        for &(_, y, r) in m.world() {
            assert!(
                (y - r).abs() < REST_TOL,
                "compound {compound}: a disc of the dimer is not on the floor: y = {y}"
            );
        }
        assert_eq!(out.steps.violations, 0);
    }
}
