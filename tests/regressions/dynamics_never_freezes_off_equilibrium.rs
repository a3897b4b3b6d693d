//! The dynamics method never freezes a body that is not at rest: it checks static
//! equilibrium at the scene's friction before it freezes a slow body, and steps it on if
//! that fails.
//!
//! Pins: about 1–2 % of frictionless dynamics rests were single-contact balances that
//! rapier had put to sleep (a disc asleep 1.2–1.5° from the top of another disc; an 18-disc
//! fragment on one floor contact with its COM 0.04 radii to the side).
//!
//! What is guarded, each against something independent of the method's gate:
//! - a rigid dimer landing upright on the floor, tilted 3° (one contact, its COM 0.1 radii
//!   beside it: not an equilibrium at any friction) is not frozen standing: it topples and
//!   ends lying on the floor, both discs at height r (closed form), and at least one wake-up
//!   is counted; with the gate switched off the same setting freezes it standing (so the
//!   test can fail);
//! - a disc dropped into a V pocket of two discs on the floor, frictionless, is frozen at the
//!   bottom of the pocket (closed form, to rapier's resting penetration) with no wake-up;
//! - a disc landing 1.3° from the top of another disc, frictionless (the case pinned),
//!   is not frozen there: it ends in equilibrium by the brute-force vertex check
//!   (`checks::vertex_balance`, no code shared with the gate);
//! - every rest of a small frictionless run passes the vertex check, and the wake-ups are in
//!   generations.csv's `wakeups` column.

use crumble::offlattice::checks::vertex_balance;
use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::dynamics::Dynamics;
use crumble::offlattice::settle::dynamics::DynamicsParams;
use crumble::offlattice::settle::{Fragment, Release, Rest, SettlingMethod};
use crumble::scene::Scene;

/// Resting penetration of rapier's soft contacts at the default contact frequency
/// (results/speed_accuracy.md's "max penetration" column is below 5e-3 at the default dt),
/// plus the tolerance of the geometric contacts: a closed-form rest is matched to this.
const REST_TOL: f64 = 0.02;

fn deposit_of(width: f64, discs: &[(f64, f64, f64)]) -> Deposit {
    let mut d = Deposit::new(width, 1.0);
    for &(x, y, r) in discs {
        d.insert(x, y, r);
    }
    d
}

fn dimer() -> Fragment {
    Fragment::from_world([(0.0, 1.0, 1.0), (0.0, 3.0, 1.0)])
}

#[test]
fn a_tilted_upright_dimer_is_not_frozen_standing() {
    let dep = Deposit::new(40.0, 1.0);
    let tilt = 3f64.to_radians();
    // Sleep thresholds loose enough (ten times the default) that the slowly tipping dimer
    // is slow for the whole countdown right after it lands: the case the gate is for.
    let p = DynamicsParams {
        sleep_linear: 0.5,
        sleep_angular: 5.0,
        ..DynamicsParams::DEFAULT
    };
    let mut m = Dynamics::new(p.clone());
    let out = m.settle(
        &dimer(),
        Release {
            x: 20.0,
            angle: tilt,
        },
        &dep,
    );
    let ys: Vec<f64> = m.world().iter().map(|d| d.1).collect();
    eprintln!(
        "gated: rest {:?}, disc heights {ys:?}, wakeups {}, steps {}",
        out.rest, m.last.wakeups, out.steps.sim_steps
    );
    assert_eq!(out.rest, Rest::Stable);
    for y in &ys {
        assert!(
            (y - 1.0).abs() < REST_TOL,
            "lying flat: both discs at height r, got {ys:?}"
        );
    }
    assert!(
        m.last.wakeups >= 1,
        "it was slow while standing: the gate must have woken it"
    );
    assert!(vertex_balance::balanced(
        m.world(),
        dep.discs(),
        dep.width(),
        p.contact_tol,
        p.friction,
        p.contact_tol
    ));

    // The same setting without the gate freezes it standing: what the gate prevents.
    let mut off = Dynamics::new(p.clone());
    off.speedups.equilibrium_gate = false;
    off.settle(
        &dimer(),
        Release {
            x: 20.0,
            angle: tilt,
        },
        &dep,
    );
    let top = off.world().iter().map(|d| d.1).fold(0.0f64, f64::max);
    assert!(
        top > 2.5,
        "without the gate the dimer is frozen upright (top disc at {top})"
    );
    assert!(!vertex_balance::balanced(
        off.world(),
        dep.discs(),
        dep.width(),
        p.contact_tol,
        p.friction,
        p.contact_tol
    ));
}

#[test]
fn a_disc_in_a_v_pocket_is_frozen_at_its_bottom() {
    // Two unit discs on the floor, centres 2.2 apart; a unit disc dropped over the middle.
    let dep = deposit_of(40.0, &[(19.0, 1.0, 1.0), (21.2, 1.0, 1.0)]);
    let p = DynamicsParams {
        friction: 0.0,
        ..DynamicsParams::DEFAULT
    };
    let mut m = Dynamics::new(p.clone());
    let frag = Fragment::from_world([(0.0, 0.0, 1.0)]);
    let out = m.settle(
        &frag,
        Release {
            x: 20.1,
            angle: 0.0,
        },
        &dep,
    );
    // Closed form: centre above the pocket's middle, at distance 2 from both centres.
    let (x, y) = (20.1, 1.0 + (4.0f64 - 1.1 * 1.1).sqrt());
    let (fx, fy, _) = m.world()[0];
    eprintln!(
        "pocket: at ({fx}, {fy}), closed form ({x}, {y}); wakeups {}",
        m.last.wakeups
    );
    assert_eq!(out.rest, Rest::Stable);
    assert!((fx - x).abs() < REST_TOL && (fy - y).abs() < REST_TOL);
    assert_eq!(m.last.wakeups, 0, "at rest in the pocket: never woken");
}

#[test]
fn a_disc_near_the_top_of_another_slides_off_when_frictionless() {
    let dep = deposit_of(40.0, &[(20.0, 1.0, 1.0)]);
    let p = DynamicsParams {
        friction: 0.0,
        ..DynamicsParams::DEFAULT
    };
    let frag = Fragment::from_world([(0.0, 0.0, 1.0)]);
    // Lands 1.3° from the top of the deposited disc.
    let x = 20.0 + 2.0 * 1.3f64.to_radians().sin();
    let mut m = Dynamics::new(p.clone());
    m.settle(&frag, Release { x, angle: 0.0 }, &dep);
    let (fx, fy, _) = m.world()[0];
    eprintln!(
        "off the top: ends at ({fx}, {fy}), wakeups {}",
        m.last.wakeups
    );
    assert!(
        fy < 1.5,
        "not frozen on top: it slides off onto the floor (ends at y {fy})"
    );
    assert!(vertex_balance::balanced(
        m.world(),
        dep.discs(),
        dep.width(),
        p.contact_tol,
        0.0,
        p.contact_tol
    ));
}

#[test]
fn every_rest_of_a_frictionless_run_passes_the_vertex_check() {
    let text = "OffLattice(discs: 300, width: 30.0, mesh: 10.0, generations: 3, seed: 4, \
                settling: Dynamics(friction: 0.0), output: (pictures: false))";
    let scene = match Scene::from_ron(text).expect("scene") {
        Scene::OffLattice(s) => s,
        _ => unreachable!(),
    };
    let mut progress = crumble::io::output::Progress::new("test", 0, "discs", true);
    let (mut sim, s0) = crumble::offlattice::cycles::Simulation::new(&scene, &mut progress)
        .expect("simulation starts");
    let tol = DynamicsParams::DEFAULT.contact_tol;
    let (mut n, mut fail, mut wakeups) = (0u64, 0u64, s0.rests.wakeups);
    for g in 1..=scene.generations {
        let (st, _) = sim.generation_observed(g, &mut |s| {
            let before = s.deposit.len() - s.fragment.len();
            n += 1;
            fail += !vertex_balance::balanced(
                s.world,
                &s.deposit.discs()[..before],
                s.deposit.width(),
                tol,
                0.0,
                tol,
            ) as u64;
        });
        wakeups += st.rests.wakeups;
    }
    eprintln!("{n} rests, {fail} not in equilibrium by the vertex check, {wakeups} wake-ups");
    assert!(n > 50);
    assert!(fail * 1000 <= n, "{fail} of {n} rests are not equilibria");

    // The column is in generations.csv.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    crumble::run::run(&Scene::OffLattice(scene), &[], &out, true).expect("run");
    let csv = std::fs::read_to_string(out.join("generations.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "wakeups")
        .expect("wakeups column");
    let total: u64 = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap().parse::<u64>().unwrap())
        .sum();
    assert_eq!(total, wakeups, "the column counts the same wake-ups");
}
