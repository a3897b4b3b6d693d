//! `crumble compare` settles each fragment of generation G by every method from the same
//! release onto the same deposit, the one the kinematic rule builds.
//!
//! Pins: what could break: a method seeing another deposit (its own results), or another
//! release, so that the differences measured are not those of one settling.
//!
//! Checked against the run itself: the kinematic rows reproduce, fragment for fragment,
//! the poses of generation G of a plain kinematic run (so the releases and the deposit
//! are the run's), and every dynamics row's fragment is checked on the same deposit.

use crate::support;

use crumble::offlattice::settle::centre_of_mass;
use crumble::studies::compare::{methods, settle_generation};

#[test]
fn kinematic_rows_reproduce_the_run_and_every_method_settles_every_fragment() {
    let scene = support::offlattice("discs: 400, width: 40.0, mesh: 10.0, generations: 2, seed: 8");
    let methods = methods();
    let rows = settle_generation(&scene, 2, &methods, true).expect("compare");
    let mut sim = support::simulation(&scene);
    sim.generation(1);
    let mut coms = Vec::new();
    sim.generation_observed(2, &mut |s| coms.push(centre_of_mass(s.world)));
    let kin: Vec<_> = rows.iter().filter(|r| r.method == "Kinematic").collect();
    assert_eq!(kin.len(), coms.len());
    for (r, c) in kin.iter().zip(&coms) {
        // The rows keep x unwrapped, as the method reports it.
        let dx = support::periodic_dx(r.x, c.0, scene.width);
        assert!(
            dx.abs() < 1e-9 && (r.y - c.1).abs() < 1e-9,
            "{r:?} vs {c:?}"
        );
    }
    for (name, _) in &methods {
        let n = rows.iter().filter(|r| r.method == *name).count();
        assert_eq!(n, coms.len(), "{name}");
    }
    // The kinematic rule's exact rest states carry no penetration, the dynamics' only
    // penetrations within their tolerance. Parry's rotational cast misses pivot contacts
    // (tests/regressions/pivot_closed_form_finds_the_grazing_contacts_parrys_cast_misses.rs): that method is in
    // the list to show it, so its violations are expected, not excluded by design.
    assert!(
        rows.iter()
            .filter(|r| r.method != "KinematicParryNonlinearPivot")
            .all(|r| !r.violation),
        "no method but the nonlinear-cast one breaks its own tolerance"
    );
}
