//! Every settled fragment is, by its own geometry, at rest by the rule: its contacts are
//! recomputed here by brute force from its final world positions and the deposit before it
//! (all discs and their nearest periodic image, gap < CONTACT_TOL, floor included), and
//! - `Rest::Stable`: the COM's x (area-weighted, recomputed) lies between the leftmost and
//!   rightmost contact point within STABILITY_TOL;
//! - `Rest::Hanging`: the COM is straight below the centre of one of its supports (a
//!   deposited disc it touches, or its own disc on the floor);
//! - `Rest::Jammed`: at least two contacts (one pivot blocked by another contact);
//! - `Rest::Frozen`: at least one contact.
//! The contacts the settler reports (`Settled::contacts`) are the brute-force ones, and the
//! per-generation counts in `GenerationStats.rests` are what the observer saw.

use crate::support;

use crumble::core::rng::Rng;
use crumble::core::tolerances::STABILITY_TOL;
use crumble::offlattice::model::deposit::{Deposit, Disc};
use crumble::offlattice::settle::kinematic::Settler;
use crumble::offlattice::settle::{settle_into, Contact, Fragment, Release, Rest};
use support::BruteContact;

#[derive(Default, Debug)]
struct Seen {
    stable: u64,
    hanging: u64,
    jammed: u64,
    frozen: u64,
}

fn key_brute(c: &BruteContact) -> (usize, Option<usize>) {
    (c.disc, c.with)
}

fn key_engine(c: &Contact) -> (usize, Option<usize>) {
    (c.disc, c.with.map(|w| w.0 as usize))
}

/// Check one settled fragment: `world` its final discs, `before` the deposit it fell on.
fn check_rest(
    world: &[(f64, f64, f64)],
    before: &[Disc],
    width: f64,
    rest: Rest,
    reported: &[Contact],
    what: &str,
    seen: &mut Seen,
) {
    let contacts = support::brute_contacts(world, before, width);
    assert!(
        !contacts.is_empty(),
        "{what}: {rest:?} fragment touches nothing: {world:?}"
    );
    let mut a: Vec<_> = contacts.iter().map(key_brute).collect();
    let mut b: Vec<_> = reported.iter().map(key_engine).collect();
    a.sort();
    b.sort();
    assert_eq!(a, b, "{what}: reported contacts differ from the geometry's");
    let (cx, cy) = support::com(world);
    let (xmin, xmax) = contacts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), c| {
            (l.min(c.x), h.max(c.x))
        });
    match rest {
        Rest::Stable => {
            seen.stable += 1;
            assert!(
                cx >= xmin - STABILITY_TOL && cx <= xmax + STABILITY_TOL,
                "{what}: Stable but COM x {cx} outside contacts [{xmin}, {xmax}]: {world:?}"
            );
        }
        Rest::Hanging => {
            seen.hanging += 1;
            // The COM hangs straight below its pivot: a supporting deposited disc's
            // centre, or the centre of a fragment disc wedged by two or more contacts.
            let wedged = |disc: usize| contacts.iter().filter(|c| c.disc == disc).count() >= 2;
            assert!(
                contacts.iter().any(|c| {
                    let own = (world[c.disc].0, world[c.disc].1);
                    ((c.centre.0 - cx).abs() < 1e-7 && cy < c.centre.1)
                        || (wedged(c.disc) && (own.0 - cx).abs() < 1e-7 && cy < own.1)
                }),
                "{what}: Hanging but COM ({cx}, {cy}) is below no support: {contacts:?}"
            );
        }
        Rest::Jammed => {
            seen.jammed += 1;
            assert!(contacts.len() >= 2, "{what}: Jammed with one contact");
            // Jammed means: about every supporting contact (the floor, or a deposited disc
            // whose centre is below the fragment disc's), the turn that lowers the COM at
            // once presses some other contact together, about the deposited disc's centre
            // and, when the fragment's disc there is wedged (two or more contacts), about
            // that disc's own centre. Check it by turning a little.
            for c in &contacts {
                let own = (world[c.disc].0, world[c.disc].1);
                if c.with.is_some() && own.1 <= c.centre.1 {
                    continue; // not a support: never a pivot
                }
                let wedged = contacts.iter().filter(|d| d.disc == c.disc).count() >= 2;
                let pivots: &[(f64, f64)] = if wedged {
                    &[c.centre, own]
                } else {
                    &[c.centre]
                };
                for &(px, py) in pivots {
                    let gx = cx - px;
                    if gx == 0.0 {
                        continue;
                    }
                    let turn = if gx > 0.0 { -1e-7 } else { 1e-7 };
                    assert!(
                        turn_presses_a_contact(world, before, width, (px, py), turn),
                        "{what}: Jammed, but turning about {:?} of {c:?} presses no contact: {world:?}",
                        (px, py)
                    );
                }
            }
        }
        Rest::Frozen => seen.frozen += 1,
        Rest::StepCap => panic!("the kinematic rule has no time steps: StepCap is dynamics only"),
    }
}

/// Gap of disc (x, y, r) to the floor and to every deposited disc (nearest image).
fn gaps(x: f64, y: f64, r: f64, before: &[Disc], width: f64) -> Vec<f64> {
    let mut out = vec![y - r];
    for d in before {
        let dx = support::periodic_dx(x, d.x, width);
        out.push((dx * dx + (y - d.y).powi(2)).sqrt() - r - d.r);
    }
    out
}

/// Does turning `world` by `angle` about `p` shrink the gap of a pair now in contact?
fn turn_presses_a_contact(
    world: &[(f64, f64, f64)],
    before: &[Disc],
    width: f64,
    p: (f64, f64),
    angle: f64,
) -> bool {
    let (s, c) = angle.sin_cos();
    world.iter().any(|&(x, y, r)| {
        let (ux, uy) = (x - p.0, y - p.1);
        let (x2, y2) = (p.0 + c * ux - s * uy, p.1 + s * ux + c * uy);
        let g0 = gaps(x, y, r, before, width);
        let g1 = gaps(x2, y2, r, before, width);
        g0.iter()
            .zip(&g1)
            .any(|(&a, &b)| a < crumble::core::tolerances::CONTACT_TOL && b < a - 1e-13)
    })
}

fn cycles(fields: &str, what: &str) {
    let scene = support::offlattice(fields);
    let mut sim = support::simulation(&scene);
    let w = scene.width;
    let mut total = Seen::default();
    for g in 1..=scene.generations {
        let mut seen = Seen::default();
        let mut k = 0;
        let (stats, _) = sim.generation_observed(g, &mut |s| {
            let all = s.deposit.discs();
            assert_eq!(s.world.len(), s.fragment.len());
            let before = &all[..all.len() - s.fragment.len()];
            let label = format!("{what}, generation {g}, fragment {k}");
            check_rest(s.world, before, w, s.rest, s.contacts, &label, &mut seen);
            k += 1;
        });
        assert_eq!(
            k, stats.fragments,
            "{what}: observer called once per fragment"
        );
        let r = stats.rests;
        assert_eq!(
            (r.stable, r.hanging, r.jammed, r.frozen),
            (seen.stable, seen.hanging, seen.jammed, seen.frozen),
            "{what}, generation {g}: GenerationStats.rests vs the observer"
        );
        total.stable += seen.stable;
        total.hanging += seen.hanging;
        total.jammed += seen.jammed;
        total.frozen += seen.frozen;
    }
    eprintln!("{what}: {total:?}");
    assert!(total.stable > 0);
}

#[test]
fn every_fragment_of_a_polydisperse_run_is_at_rest_by_the_rule() {
    cycles(
        "discs: 4000, width: 80.0, mesh: 10.0, generations: 10, seed: 7",
        "polydisperse mesh 10",
    );
    cycles(
        "discs: 4000, width: 80.0, mesh: 20.0, generations: 4, seed: 8",
        "polydisperse mesh 20",
    );
}

#[test]
fn every_fragment_of_a_monodisperse_run_is_at_rest_by_the_rule() {
    cycles(
        "discs: 4000, radius: Fixed(1.0), width: 80.0, mesh: 10.0, generations: 10, seed: 9",
        "monodisperse",
    );
}

#[test]
fn every_disc_of_a_sedimentation_is_at_rest_by_the_rule() {
    // Generation 0 (single discs, the settling rule without the observer): settle one at
    // a time and check each against the deposit before it.
    for (fixed, seed) in [(false, 1u64), (true, 2)] {
        let w = 40.0;
        let mut rng = Rng::new(seed, 0);
        let mut dep = Deposit::new(w, 1.2);
        let mut settler = Settler::new(10_000);
        let mut seen = Seen::default();
        for k in 0..2000 {
            let r = if fixed {
                1.0
            } else {
                0.8 + 0.4 * rng.uniform()
            };
            let frag = Fragment {
                discs: vec![(0.0, 0.0, r)],
            };
            let x = rng.uniform() * w;
            let rest = settle_into(&mut settler, &frag, Release { x, angle: 0.0 }, &mut dep).rest;
            let all = dep.discs();
            let label = format!("sedimentation (fixed radius: {fixed}), disc {k}");
            check_rest(
                &settler.world,
                &all[..all.len() - 1],
                w,
                rest,
                &settler.contacts,
                &label,
                &mut seen,
            );
        }
        // A single disc comes to rest on two supports or on the floor, never otherwise.
        assert_eq!(
            (seen.hanging, seen.jammed, seen.frozen),
            (0, 0, 0),
            "{seen:?}"
        );
    }
}
