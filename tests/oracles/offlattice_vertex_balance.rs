//! The brute-force static-equilibrium check over contact-force vertices
//! (`checks::vertex_balance`), the judge of the dynamics' gated rests, against hand-worked
//! cases (closed forms of the force and torque balance), and against the NNLS predicate
//! (`settle::balance`) on random contact sets: two implementations that share no code (their
//! own contact search, their own columns, Cramer's rule on every subset against
//! Lawson–Hanson) must give the same smallest residual.

use crumble::core::rng::Rng;
use crumble::offlattice::checks::vertex_balance::{balanced, edge_wrenches, min_residual};
use crumble::offlattice::model::deposit::{Deposit, Disc};
use crumble::offlattice::settle::balance::{balance_residual, supports_from_contacts};
use crumble::offlattice::settle::{centre_of_mass, find_contacts_tol};

const TOL: f64 = 1e-9;

fn discs(v: &[(f64, f64, f64)]) -> Vec<Disc> {
    v.iter().map(|&(x, y, r)| Disc { x, y, r }).collect()
}

#[test]
fn a_disc_on_the_floor_is_balanced_and_one_in_the_air_is_not() {
    let none = discs(&[]);
    assert!(balanced(&[(5.0, 1.0, 1.0)], &none, 20.0, TOL, 0.0, TOL));
    // No contact: the whole weight is unbalanced, residual 1.
    let r = min_residual(&edge_wrenches(&[(5.0, 1.5, 1.0)], &none, 20.0, TOL, 0.0));
    assert!((r - 1.0).abs() < 1e-12);
}

#[test]
fn a_disc_tilted_on_a_disc_is_not_held_even_with_friction() {
    // A unit disc on a unit disc, the line of centres θ from the vertical. Frictionless the
    // normal force n can only cancel the weight's component along n: residual sin θ. A
    // friction force at the contact would have a torque about the disc's centre (its COM)
    // that nothing balances: on one contact the force must pass through the centre, along
    // n, so friction does not hold it either (a disc cannot rest off the top of a disc).
    let dep = discs(&[(10.0, 1.0, 1.0)]);
    for deg in [1.3f64, 10.0, 30.0] {
        let t = deg.to_radians();
        let w = [(10.0 + 2.0 * t.sin(), 1.0 + 2.0 * t.cos(), 1.0)];
        let r0 = min_residual(&edge_wrenches(&w, &dep, 20.0, 1e-9, 0.0));
        assert!(
            (r0 - t.sin()).abs() < 1e-9,
            "{deg}°: residual {r0} against sin θ {}",
            t.sin()
        );
        for mu in [0.5, 5.0] {
            assert!(
                !balanced(&w, &dep, 20.0, 1e-9, mu, 1e-6),
                "{deg}° at μ = {mu}"
            );
        }
    }
    // Straight on top it is (unstably) balanced.
    assert!(balanced(&[(10.0, 3.0, 1.0)], &dep, 20.0, 1e-9, 0.0, 1e-12));
}

#[test]
fn an_upright_dimer_on_one_floor_contact_is_not_balanced_a_lying_one_is() {
    let none = discs(&[]);
    let t = 3f64.to_radians();
    // Standing on its lower disc, tilted: the COM is 2 sin θ beside the single contact; the
    // torque of the weight about the contact cannot be balanced by a force through it.
    let standing = [(0.0, 1.0, 1.0), (2.0 * t.sin(), 1.0 + 2.0 * t.cos(), 1.0)];
    for mu in [0.0, 0.5, 5.0] {
        assert!(
            !balanced(&standing, &none, 20.0, 1e-9, mu, 1e-3),
            "μ = {mu}"
        );
    }
    let lying = [(0.0, 1.0, 1.0), (2.0, 1.0, 1.0)];
    assert!(balanced(&lying, &none, 20.0, 1e-9, 0.0, 1e-12));
}

#[test]
fn the_periodic_image_of_a_support_counts() {
    // A disc at x = 0.5 resting in a V made of a disc at x = 39.6 (its image at −0.4) and one
    // at 1.4, width 40.
    let dep = discs(&[(39.6, 1.0, 1.0), (1.4, 1.0, 1.0)]);
    let h = (4.0f64 - 0.9 * 0.9).sqrt();
    assert!(balanced(
        &[(0.5, 1.0 + h, 1.0)],
        &dep,
        40.0,
        1e-9,
        0.0,
        1e-9
    ));
}

#[test]
fn the_vertex_brute_force_and_nnls_give_the_same_residual_on_random_rests() {
    let mut rng = Rng::new(16, 2);
    let mut checked = 0;
    for _ in 0..400 {
        // A random heap of discs and a random small fragment near its surface, contacts at
        // a generous tolerance so that there are several, some one-sided.
        let width = 20.0;
        let mut dep = Deposit::new(width, 1.2);
        for _ in 0..30 {
            let x = rng.uniform() * width;
            let r = 0.8 + 0.4 * rng.uniform();
            let y = r + 3.0 * rng.uniform();
            dep.insert(x, y, r);
        }
        let cx = rng.uniform() * width;
        let cy = 2.0 + 3.0 * rng.uniform();
        let n = 1 + (rng.uniform() * 3.0) as usize;
        let world: Vec<(f64, f64, f64)> = (0..n)
            .map(|k| {
                (
                    cx + 1.7 * k as f64 * rng.uniform(),
                    cy + 0.5 * rng.uniform(),
                    0.9 + 0.2 * rng.uniform(),
                )
            })
            .collect();
        let tol = 0.6;
        for mu in [0.0, 0.5] {
            let mut contacts = Vec::new();
            find_contacts_tol(&world, &dep, tol, &mut contacts);
            let nnls = balance_residual(
                centre_of_mass(&world),
                &supports_from_contacts(&world, &contacts),
                mu,
            );
            let brute = min_residual(&edge_wrenches(&world, dep.discs(), width, tol, mu));
            assert!(
                (nnls - brute).abs() < 1e-7,
                "μ = {mu}, {} contacts: NNLS {nnls} against vertices {brute}",
                contacts.len()
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 800);
}
