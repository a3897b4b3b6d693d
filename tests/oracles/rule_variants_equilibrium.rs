//! Rest states of the rolling variant are static equilibria of its own model, rolling
//! without slipping (friction unlimited: each contact force in the closed half-plane
//! f·n ≥ 0, the limit μ → ∞ of the Coulomb cone): the contacts can carry the fragment's weight by
//! forces that press on it (f·n ≥ 0, tangential part unlimited) with no net force or torque.
//!
//! The check (`src/offlattice/checks/no_slip.rs`) is independent of the engine's rule 3: it is the
//! Farkas dual of the force balance (no rigid no-slip virtual motion lowers the COM), and
//! is itself tested on hand-worked cases below.
//!
//! Not every stable rest passes: rule 3 ("the COM's x between two contacts") counts every
//! contact, also one touching the fragment from the side or above, which cannot carry
//! weight. On the pipeline's equilibrium runs (`results/rule_variants.md`) 0.02–0.03 % of
//! the stable rests of every rule fail for that reason. The test asserts the cause: every
//! stable rest that fails the check has its COM outside the span of its *supporting*
//! contacts (the floor, or a deposited disc whose centre is below the fragment disc's).
//!
//! The default rule's rests are checked the same way and reported (its rule 3 ignores the
//! contacts' directions as well; the numbers are printed, not asserted).
use crate::support;

use crumble::offlattice::checks::no_slip::{contact_frames, held_no_slip};
use crumble::offlattice::settle::Rest;

#[test]
fn hand_worked_no_slip_equilibria() {
    // A disc on the floor: held. On a single disc, off its top: no-slip holds it only
    // if the COM is straight above the contact; a disc sitting 30° off the top rolls off.
    assert!(held_no_slip((0.0, 1.0), &[((0.0, 0.0), (0.0, 1.0))]));
    let n = (0.5f64, 0.75f64.sqrt());
    assert!(!held_no_slip((n.0 * 2.0, n.1 * 2.0), &[((n.0, n.1), n)]));
    // A bar on two floor contacts, COM between: held; COM outside: tips over.
    let c = [((-1.0, 0.0), (0.0, 1.0)), ((1.0, 0.0), (0.0, 1.0))];
    assert!(held_no_slip((0.3, 1.0), &c));
    assert!(!held_no_slip((1.5, 1.0), &c));
    // A body leaning on a wall (contact from the side) and on the floor: with unlimited
    // friction at the floor the pair holds it when the COM is between them.
    let wall = [((0.0, 0.0), (0.0, 1.0)), ((2.0, 1.5), (-1.0, 0.0))];
    assert!(held_no_slip((1.0, 1.0), &wall));
}

fn count(settling: &str) -> (u64, u64) {
    count_rest(settling, Rest::Stable)
}

/// Does the COM's x lie within the span of the supporting contacts (floor, or a deposited
/// disc whose centre is below the fragment disc's)? Computed here, not by the engine.
fn com_over_supports(
    world: &[(f64, f64, f64)],
    contacts: &[crumble::offlattice::settle::Contact],
) -> bool {
    let com = support::com(world);
    let xs: Vec<f64> = contacts
        .iter()
        .filter(|c| c.with.is_none_or(|(_, _, y)| world[c.disc].1 > y))
        .map(|c| c.x)
        .collect();
    let lo = xs.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    com.0 >= lo - 1e-9 && com.0 <= hi + 1e-9
}

fn count_rest(settling: &str, rest: Rest) -> (u64, u64) {
    let scene = support::offlattice(&format!(
        "discs: 4000, width: 80.0, mesh: 10.0, generations: 4, seed: 21, settling: {settling}"
    ));
    let mut sim = support::simulation(&scene);
    let (mut stable, mut held) = (0u64, 0u64);
    for g in 1..=scene.generations {
        sim.generation_observed(g, &mut |s| {
            if s.rest != rest {
                return;
            }
            stable += 1;
            let com = support::com(s.world);
            let cs = contact_frames(s.world, s.contacts);
            let ok = held_no_slip(com, &cs);
            held += ok as u64;
            if rest == Rest::Stable && !ok {
                assert!(
                    !com_over_supports(s.world, s.contacts),
                    "{settling}: a stable rest over its supports fails the no-slip check"
                );
            }
        });
    }
    (stable, held)
}

#[test]
fn rolling_rests_are_no_slip_equilibria() {
    let (stable, held) = count("Rolling");
    println!("Rolling: {held} of {stable} stable rests are no-slip equilibria");
    assert!(stable > 1000);
    // Failures are rare and explained (count_rest asserts the cause of each).
    assert!(held * 1000 >= stable * 999, "{held} of {stable}");
    let (stable, held) = count("Kinematic");
    println!("Kinematic: {held} of {stable} stable rests are no-slip equilibria");
    for (name, rest) in [("jammed", Rest::Jammed), ("hanging", Rest::Hanging)] {
        for s in ["Rolling", "Kinematic"] {
            let (n, held) = count_rest(s, rest);
            println!("{s}: {held} of {n} {name} fragments are no-slip equilibria");
        }
    }
}

/// The no-slip check against the Lawson–Hanson balance of `equilibrium.rs` with
/// a large friction coefficient (the closed half-plane is the limit μ → ∞ of the cone):
/// every stable rest of `Rolling` on supporting contacts balances with μ = 1e3 (a rest
/// that rule 3 calls stable with one contact holding it from the side may not: at most
/// 1 % of them, seen 1 in 1516 here), and on stable and jammed
/// fragments the two checks agree (the count of disagreements is printed and asserted
/// small: a force needing tangential/normal above 1e3 passes only the no-slip check).
#[test]
fn no_slip_check_agrees_with_the_nnls_balance_at_large_friction() {
    use crumble::offlattice::checks::equilibrium::{
        in_equilibrium, supports_from_contacts, EQUILIBRIUM_TOL,
    };
    let scene = support::offlattice(
        "discs: 4000, width: 80.0, mesh: 10.0, generations: 4, seed: 21, settling: Rolling",
    );
    let mut sim = support::simulation(&scene);
    let (mut stable, mut stable_ok, mut checked, mut disagree) = (0u64, 0u64, 0u64, 0u64);
    let mut stable_unheld_unhooked = 0u64;
    for g in 1..=scene.generations {
        sim.generation_observed(g, &mut |s| {
            if s.rest != Rest::Stable && s.rest != Rest::Jammed {
                return;
            }
            let com = support::com(s.world);
            let nnls = in_equilibrium(
                com,
                &supports_from_contacts(s.world, s.contacts),
                1e3,
                EQUILIBRIUM_TOL,
            );
            let mine = held_no_slip(com, &contact_frames(s.world, s.contacts));
            checked += 1;
            disagree += (nnls != mine) as u64;
            if s.rest == Rest::Stable {
                stable += 1;
                stable_ok += nnls as u64;
                // Rule 3 counts every contact, so a fragment can rest with the COM between
                // two contacts of which one holds it from the side or from above (the
                // deposited disc's centre above the fragment disc's): no friction below
                // 1e3 holds that. Any other stable rest must balance.
                let hooked = s
                    .contacts
                    .iter()
                    .any(|c| c.with.is_some_and(|(_, _, y)| y >= s.world[c.disc].1));
                stable_unheld_unhooked += (!nnls && !hooked) as u64;
            }
        });
    }
    println!("stable {stable_ok}/{stable} balance at mu = 1e3; checks disagree on {disagree} of {checked}");
    assert_eq!(
        stable_unheld_unhooked, 0,
        "a stable rest on supporting contacts only that does not balance at mu = 1e3"
    );
    assert!(
        (stable - stable_ok) * 100 <= stable,
        "{} of {stable} stable rests held only from the side",
        stable - stable_ok
    );
    assert!(disagree * 100 <= checked, "{disagree} of {checked}");
}
