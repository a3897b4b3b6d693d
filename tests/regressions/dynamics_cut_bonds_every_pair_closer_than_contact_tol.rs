//! The cut of a packing bonds exactly the pairs its settling method counts as contacts: a
//! dynamics packing every pair of different bodies closer than `contact_tol` (rapier leaves
//! resting contacts at gaps of 1e-9 … 1e-3 radii), a kinematic one those closer than
//! `CONTACT_TOL`; inside one body (a fragment carried rigidly) the packing's own bond gap,
//! which an imported packing may set larger.
//!
//! The failure it pins: a dynamics packing was cut with pairs of different bodies bonded
//! only below `CONTACT_TOL` = 1e-9, against the documented rule, so its fragments came out
//! smaller and how small depended on how close rapier happened to leave its contacts.
//!
//! Hand-worked: a row of equal discs on the floor, one body each, with chosen gaps inside
//! one mesh cell; the fragments are counted by hand from the gaps.

use crumble::core::tolerances::CONTACT_TOL;
use crumble::offlattice::cycles::packing::RestKind;
use crumble::offlattice::cycles::Simulation;

use crate::support::offlattice;

/// Discs of radius 1 on the floor, left to right, with these gaps between neighbours.
fn row(gaps: &[f64]) -> Vec<(f64, f64, f64)> {
    let mut x = 2.0;
    let mut out = vec![(x, 1.0, 1.0)];
    for g in gaps {
        x += 2.0 + g;
        out.push((x, 1.0, 1.0));
    }
    out
}

/// Fragment sizes of the next cut, in cut order.
fn fragment_sizes(
    settling: &str,
    discs: &[(f64, f64, f64)],
    body: Vec<u32>,
    bond_gap: f64,
) -> Vec<usize> {
    let scene = offlattice(&format!(
        "discs: Some({}), width: 80.0, mesh: 40.0, generations: 1, settling: {settling}",
        discs.len()
    ));
    let rest = vec![RestKind::Stable; discs.len()];
    let sim = Simulation::from_state(&scene, discs, body, rest, 1.0, bond_gap);
    sim.cut(1).fragments.iter().map(|f| f.len()).collect()
}

#[cfg(feature = "dynamics")]
#[test]
fn a_dynamics_packing_is_cut_with_every_pair_closer_than_contact_tol_bonded() {
    // contact_tol is 0.02 by default: the first four gaps bond, 0.03 does not.
    let discs = row(&[1e-6, 1e-4, 1e-3, 1e-2, 0.03]);
    let body = (0..discs.len() as u32).collect();
    let sizes = fragment_sizes("Dynamics()", &discs, body, 0.02);
    assert_eq!(sizes, vec![5, 1], "gaps 1e-6 … 1e-2 bonded, 0.03 not");
}

#[cfg(feature = "dynamics")]
#[test]
fn a_dynamics_packings_bonds_follow_its_contact_tol() {
    let discs = row(&[1e-6, 1e-4, 1e-3, 1e-2, 0.03]);
    let body: Vec<u32> = (0..discs.len() as u32).collect();
    let sizes = fragment_sizes("Dynamics(contact_tol: 0.005)", &discs, body.clone(), 0.005);
    assert_eq!(sizes, vec![4, 1, 1]);
    let sizes = fragment_sizes("Dynamics(contact_tol: 0.05)", &discs, body, 0.05);
    assert_eq!(sizes, vec![6]);
}

#[test]
fn a_kinematic_packing_bonds_only_pairs_closer_than_contact_tol() {
    let discs = row(&[0.5 * CONTACT_TOL, 1e-6, 1e-2]);
    let body = (0..discs.len() as u32).collect();
    let sizes = fragment_sizes("Kinematic", &discs, body, CONTACT_TOL);
    assert_eq!(sizes, vec![2, 1, 1]);
}

#[test]
fn after_its_first_cut_an_imported_packing_bonds_its_own_gaps_only_inside_one_body() {
    // Bond gap 0.05 of the import: inside body 0 a gap of 0.04 stays bonded; between
    // bodies only gaps below the method's tolerance bond (0.02 for the dynamics, 1e-9 for
    // the kinematic rule).
    let discs = row(&[0.04, 0.04, 0.01]);
    let body = vec![0, 0, 1, 2];
    #[cfg(feature = "dynamics")]
    assert_eq!(
        fragment_sizes("Dynamics()", &discs, body.clone(), 0.05),
        vec![2, 2]
    );
    assert_eq!(
        fragment_sizes("Kinematic", &discs, body, 0.05),
        vec![2, 1, 1]
    );
}
