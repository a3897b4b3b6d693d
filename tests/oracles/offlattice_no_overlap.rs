//! No two discs overlap by more than `CONTACT_TOL`, no disc is below the floor and every
//! x is in [0, W), in every generation (the initial packing included) of a polydisperse
//! run, of a monodisperse run (equal discs: exact ties at every contact and roll-off), and
//! of cycles started from a perfect triangular crystal of equal discs (every contact a tie).
//! Checked with `overlaps::max_overlap` and with an independent brute-force pair search.

use crate::support;

use crumble::core::tolerances::CONTACT_TOL;
use crumble::offlattice::model::deposit::Disc;
use crumble::offlattice::model::overlaps::max_overlap;

fn check(discs: &[Disc], width: f64, rmax: f64, what: &str, brute: bool) {
    for (i, d) in discs.iter().enumerate() {
        assert!(
            d.y >= d.r - CONTACT_TOL,
            "{what}: disc {i} {d:?} below the floor"
        );
        assert!(
            (0.0..width).contains(&d.x),
            "{what}: disc {i} {d:?} outside [0, {width})"
        );
    }
    let ov = max_overlap(discs, width, rmax);
    assert!(ov <= CONTACT_TOL, "{what}: packing::max_overlap = {ov:e}");
    if brute {
        let (ov, pair) = support::brute_max_overlap(discs, width);
        let pair = pair.map(|(i, j)| (discs[i], discs[j]));
        assert!(
            ov <= CONTACT_TOL,
            "{what}: brute-force overlap {ov:e} between {pair:?}"
        );
    }
}

fn run_and_check(fields: &str, what: &str) {
    let scene = support::offlattice(fields);
    let mut sim = support::simulation(&scene);
    let (w, rmax) = (scene.width, sim.rmax);
    let n = sim.deposit.len();
    check(
        sim.deposit.discs(),
        w,
        rmax,
        &format!("{what}, generation 0"),
        true,
    );
    for g in 1..=scene.generations {
        let (stats, _) = sim.generation(g);
        assert_eq!(sim.deposit.len(), n);
        // Both checks on every generation (the brute force costs milliseconds here).
        check(
            sim.deposit.discs(),
            w,
            rmax,
            &format!("{what}, generation {g}"),
            true,
        );
        assert!(stats.fragments > 1, "{what}: generation {g} was not cut");
    }
}

#[test]
fn polydisperse_run_never_overlaps() {
    run_and_check(
        "discs: 8000, width: 100.0, mesh: 10.0, generations: 12, seed: 3",
        "polydisperse",
    );
}

#[test]
fn monodisperse_run_with_exact_ties_never_overlaps() {
    run_and_check(
        "discs: 8000, radius: Fixed(1.0), width: 100.0, mesh: 10.0, generations: 12, seed: 4",
        "monodisperse",
    );
}

#[test]
fn monodisperse_run_with_mesh_20_never_overlaps() {
    run_and_check(
        "discs: 3000, radius: Fixed(1.0), width: 60.0, mesh: 20.0, generations: 6, seed: 5",
        "monodisperse, mesh 20",
    );
}

#[test]
fn cycles_of_a_triangular_crystal_of_equal_discs_never_overlap() {
    // 30 rows of 20 touching discs, rows √3 apart and shifted by 1 in turn: every disc
    // touches six neighbours exactly, across the periodic boundary too (width 40).
    let s3 = 3f64.sqrt();
    let mut list = Vec::new();
    for row in 0..30 {
        for k in 0..20 {
            let x = 2.0 * k as f64 + if row % 2 == 1 { 1.0 } else { 0.0 } + 0.5;
            list.push(format!("({x}, {}, 1.0)", 1.0 + s3 * row as f64));
        }
    }
    let fields = format!(
        "radius: Fixed(1.0), width: 40.0, mesh: 8.0, generations: 5, seed: 6, initial: Discs([{}])",
        list.join(", ")
    );
    run_and_check(&fields, "crystal");
}

/// Guards, over a longer run near the steady state (30 generations, the packing's solid
/// fraction halves): no overlap, floor or range violation in any generation, and no
/// fragment ever needs the pivot cap: the COM falls at every pivot turn, so the search
/// cannot cycle (an earlier fallback that let the COM rise first did cycle, to the cap).
fn long_run(fields: &str, what: &str) {
    let scene = support::offlattice(fields);
    let mut sim = support::simulation(&scene);
    let (w, rmax) = (scene.width, sim.rmax);
    let phi0 = crumble::offlattice::model::analysis::solid_fraction_bulk(
        sim.deposit.discs(),
        w,
        crumble::offlattice::model::analysis::height_mean_surface(sim.deposit.discs(), w),
    );
    let mut last = None;
    for g in 1..=scene.generations {
        let (stats, _) = sim.generation(g);
        check(
            sim.deposit.discs(),
            w,
            rmax,
            &format!("{what}, generation {g}"),
            false,
        );
        assert_eq!(
            stats.rests.frozen, 0,
            "{what}: generation {g} hit the pivot cap"
        );
        last = Some(stats);
    }
    let last = last.unwrap();
    assert!(
        last.solid_fraction_bulk < 0.6 * phi0,
        "{what}: the packing did not loosen: {phi0} -> {}",
        last.solid_fraction_bulk
    );
}

#[test]
fn long_polydisperse_run_stays_overlap_free_and_never_hits_the_cap() {
    long_run(
        "discs: 30000, width: 300.0, mesh: 20.0, generations: 30, seed: 11",
        "long polydisperse",
    );
}

#[test]
fn long_monodisperse_run_stays_overlap_free_and_never_hits_the_cap() {
    long_run(
        "discs: 30000, radius: Fixed(1.0), width: 300.0, mesh: 20.0, generations: 30, seed: 12",
        "long monodisperse",
    );
}

#[test]
fn run_with_the_own_disc_pivot_off_never_overlaps() {
    // The strict rule (no turn about a wedged disc of the fragment): more fragments end
    // jammed, none may overlap.
    run_and_check(
        "discs: 8000, width: 100.0, mesh: 10.0, generations: 10, seed: 13, own_disc_pivot: false",
        "own-disc pivot off",
    );
}
