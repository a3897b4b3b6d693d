//! Small fragments (a single disc, a dimer, a triangle, an L) dropped on the floor and on a
//! single disc, with the end pose worked out by hand from the settling rule (fall straight
//! down; pivot about the outermost support on the COM's side — the own disc's centre for a
//! floor contact, the deposited disc's centre otherwise — until a new contact; stable when
//! the COM's x lies between the outermost contacts). All discs have radius 1; the container
//! is 100 wide so that periodicity plays no part, except in the last two cases.

use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::kinematic::Settler;
use crumble::offlattice::settle::{settle_into, Fragment, Release, Rest};
use std::f64::consts::{FRAC_PI_2, PI};

const TOL: f64 = 1e-9;
const S3: f64 = 1.732_050_807_568_877_2; // √3

fn dimer() -> Fragment {
    Fragment::from_world([(-1.0, 0.0, 1.0), (1.0, 0.0, 1.0)])
}

fn triangle() -> Fragment {
    Fragment::from_world([(-1.0, 0.0, 1.0), (1.0, 0.0, 1.0), (0.0, S3, 1.0)])
}

/// Three discs in a row and one on top of the right end.
fn ell() -> Fragment {
    Fragment::from_world([
        (0.0, 0.0, 1.0),
        (2.0, 0.0, 1.0),
        (4.0, 0.0, 1.0),
        (4.0, 2.0, 1.0),
    ])
}

/// Drop `frag` (COM at x0, turned by `angle`) into a container of width `w` holding the
/// discs `floor_discs`; returns how it came to rest and its discs' final positions.
fn drop(
    frag: &Fragment,
    x0: f64,
    angle: f64,
    w: f64,
    floor_discs: &[(f64, f64)],
) -> (Rest, Vec<(f64, f64)>, Deposit) {
    let mut dep = Deposit::new(w, 1.0);
    for &(x, y) in floor_discs {
        dep.insert(x, y, 1.0);
    }
    let mut settler = Settler::new(1000);
    let rest = settle_into(&mut settler, frag, Release { x: x0, angle }, &mut dep).rest;
    let world = settler.world.iter().map(|d| (d.0, d.1)).collect();
    (rest, world, dep)
}

/// The discs end at `want` (same order as the fragment's discs), each within TOL.
fn assert_at(got: &[(f64, f64)], want: &[(f64, f64)], what: &str) {
    assert_eq!(got.len(), want.len());
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g.0 - w.0).abs() < TOL && (g.1 - w.1).abs() < TOL,
            "{what}: disc {i} at {g:?}, worked out by hand {w:?} (all: {got:?})"
        );
    }
}

#[test]
fn single_disc_centred_on_a_floor_disc_stays_on_top() {
    // COM exactly above the single contact: stable by rule 3. Ends at (50, 1 + 2).
    let (rest, got, _) = drop(
        &Fragment::from_world([(0.0, 0.0, 1.0)]),
        50.0,
        0.0,
        100.0,
        &[(50.0, 1.0)],
    );
    assert_eq!(rest, Rest::Stable);
    assert_at(&got, &[(50.0, 3.0)], "disc on a disc");
}

#[test]
fn single_disc_dropped_right_of_a_floor_disc_rolls_off_onto_the_floor() {
    // Lands on the disc at (50, 1) with its centre right of 50, rolls clockwise about
    // (50, 1) at distance 2 down to the horizontal, where it meets the floor at the same
    // angle (contact with the floor and roll-off at once): centre (52, 1), touching both.
    let (rest, got, _) = drop(
        &Fragment::from_world([(0.0, 0.0, 1.0)]),
        50.5,
        0.0,
        100.0,
        &[(50.0, 1.0)],
    );
    assert_eq!(rest, Rest::Stable);
    assert_at(&got, &[(52.0, 1.0)], "disc rolled off a disc");
    // Mirror image: dropped left of it, ends at (48, 1).
    let (_, got, _) = drop(
        &Fragment::from_world([(0.0, 0.0, 1.0)]),
        49.2,
        0.0,
        100.0,
        &[(50.0, 1.0)],
    );
    assert_at(&got, &[(48.0, 1.0)], "disc rolled off to the left");
}

#[test]
fn horizontal_dimer_lands_flat_on_the_floor() {
    let (rest, got, _) = drop(&dimer(), 50.0, 0.0, 100.0, &[]);
    assert_eq!(rest, Rest::Stable);
    assert_at(&got, &[(49.0, 1.0), (51.0, 1.0)], "flat dimer");
}

#[test]
fn tilted_dimer_tips_over_about_its_lower_disc() {
    // Turned by π/2 − 0.2, disc 1 is up and slightly right of disc 0: disc 0 at offset
    // −(cos, sin)(π/2 − 0.2) = (−sin 0.2, −cos 0.2) from the COM lands first, at
    // x = 50 − sin 0.2. The COM is right of that floor contact: the dimer turns clockwise
    // about disc 0's centre until disc 1 touches the floor, 2 to the right of it.
    let (rest, got, _) = drop(&dimer(), 50.0, FRAC_PI_2 - 0.2, 100.0, &[]);
    assert_eq!(rest, Rest::Stable);
    let xa = 50.0 - 0.2f64.sin();
    assert_at(&got, &[(xa, 1.0), (xa + 2.0, 1.0)], "tipped dimer");
}

#[test]
fn horizontal_dimer_centred_over_a_floor_disc_rests_on_it_with_both_discs() {
    // Discs at x = 49 and 51, each 1 off the floor disc's axis: both touch it at once
    // where dy = √(2² − 1²) = √3, contact points at x = 49.5 and 50.5 around the COM.
    let (rest, got, _) = drop(&dimer(), 50.0, 0.0, 100.0, &[(50.0, 1.0)]);
    assert_eq!(rest, Rest::Stable);
    assert_at(
        &got,
        &[(49.0, 1.0 + S3), (51.0, 1.0 + S3)],
        "dimer bridging a disc",
    );
}

#[test]
fn horizontal_dimer_off_centre_over_a_floor_disc_pivots_down_onto_the_floor() {
    // COM at 50.5: disc 0 at 49.5 (dx = −0.5) lands first, at height 1 + √3.75, where
    // disc 1 is at (1.5, √3.75) from P = (50, 1), |P→disc 1| = √(2.25 + 3.75) = √6.
    // The COM is right of the contact: the dimer turns clockwise about P until disc 1
    // touches the floor, at (50 + √6, 1); disc 0, 2 from both P and disc 1, sits above the
    // midpoint: (50 + √6/2, 1 + √(4 − 6/4)). The COM (50 + 3√6/4) lies between the contact
    // with P (x = 50 + √6/4) and the floor contact (50 + √6): stable.
    let (rest, got, _) = drop(&dimer(), 50.5, 0.0, 100.0, &[(50.0, 1.0)]);
    assert_eq!(rest, Rest::Stable);
    let s6 = 6f64.sqrt();
    assert_at(
        &got,
        &[(50.0 + s6 / 2.0, 1.0 + 2.5f64.sqrt()), (50.0 + s6, 1.0)],
        "dimer leaning on a disc",
    );
}

#[test]
fn triangle_lands_flat_side_down_on_the_floor() {
    let (rest, got, _) = drop(&triangle(), 50.0, 0.0, 100.0, &[]);
    assert_eq!(rest, Rest::Stable);
    // COM at 50: base discs at 49 and 51, apex at 50.
    assert_at(
        &got,
        &[(49.0, 1.0), (51.0, 1.0), (50.0, 1.0 + S3)],
        "flat triangle",
    );
}

#[test]
fn triangle_apex_down_balances_on_its_apex() {
    // Turned by π the apex (disc 2) is straight below the COM: a single floor contact
    // exactly below the COM is stable by rule 3.
    let (rest, got, _) = drop(&triangle(), 50.0, PI, 100.0, &[]);
    assert_eq!(rest, Rest::Stable);
    assert_at(
        &got,
        &[(51.0, 1.0 + S3), (49.0, 1.0 + S3), (50.0, 1.0)],
        "apex down",
    );
}

#[test]
fn triangle_apex_down_and_tilted_tips_onto_a_side() {
    // Turned by π + 0.3, the apex (body offset (0, 2/√3) from the COM, turned to
    // (sin 0.3, −cos 0.3)·2/√3) is the lowest disc, right of the COM: it lands at
    // xa = 50 + (2/√3) sin 0.3 and the triangle turns counter-clockwise about its centre
    // until the next disc meets the floor, 2 to the left; the third sits on top at
    // (xa − 1, 1 + √3). Turned by π, disc 0 (body (−1, −1/√3)) is at the upper right and
    // disc 1 at the upper left: disc 1 is the one that goes down on the left, disc 0 ends
    // on top.
    let (rest, got, _) = drop(&triangle(), 50.0, PI + 0.3, 100.0, &[]);
    assert_eq!(rest, Rest::Stable);
    let xa = 50.0 + 2.0 / S3 * 0.3f64.sin();
    assert_at(
        &got,
        &[(xa - 1.0, 1.0 + S3), (xa - 2.0, 1.0), (xa, 1.0)],
        "tipped triangle",
    );
}

#[test]
fn triangle_centred_over_a_floor_disc_rests_on_it() {
    // As for the dimer: base discs at 49 and 51 touch the floor disc at height 1 + √3.
    let (rest, got, _) = drop(&triangle(), 50.0, 0.0, 100.0, &[(50.0, 1.0)]);
    assert_eq!(rest, Rest::Stable);
    assert_at(
        &got,
        &[(49.0, 1.0 + S3), (51.0, 1.0 + S3), (50.0, 1.0 + 2.0 * S3)],
        "triangle on a disc",
    );
}

#[test]
fn ell_lands_on_its_row() {
    // COM of (0,0), (2,0), (4,0), (4,2): (2.5, 0.5). Row on the floor.
    let (rest, got, _) = drop(&ell(), 50.0, 0.0, 100.0, &[]);
    assert_eq!(rest, Rest::Stable);
    assert_at(
        &got,
        &[(47.5, 1.0), (49.5, 1.0), (51.5, 1.0), (51.5, 3.0)],
        "ell on its row",
    );
}

#[test]
fn ell_turned_upright_tips_onto_its_foot() {
    // Turned by π/2 the body offsets (−2.5,−0.5), (−0.5,−0.5), (1.5,−0.5), (1.5,1.5)
    // become (0.5,−2.5), (0.5,−0.5), (0.5,1.5), (−1.5,1.5): a column at x = +0.5 with the
    // foot disc 3 sticking out to the upper left. Disc 0 lands at (50.5, 1); the COM is
    // left of it: the L turns counter-clockwise about disc 0's centre. Relative to it the
    // others are at (0,2), (0,4), (−2,4); turned by φ their heights are 2cos φ, 4cos φ,
    // 4cos φ − 2 sin φ: disc 3 meets the floor first, at tan φ = 2 (cos φ = 1/√5,
    // sin φ = 2/√5). Then they sit at (−4,2)/√5, (−8,4)/√5, (−10,0)/√5; the COM,
    // (−5.5/√5 from disc 0), is between the floor contacts at −10/√5 and 0: stable.
    let (rest, got, _) = drop(&ell(), 50.0, FRAC_PI_2, 100.0, &[]);
    assert_eq!(rest, Rest::Stable);
    let s5 = 5f64.sqrt();
    let (xb, yb) = (50.5, 1.0);
    assert_at(
        &got,
        &[
            (xb, yb),
            (xb - 4.0 / s5, yb + 2.0 / s5),
            (xb - 8.0 / s5, yb + 4.0 / s5),
            (xb - 10.0 / s5, yb),
        ],
        "ell tipped onto its foot",
    );
}

#[test]
fn ell_over_a_floor_disc_pivots_down_onto_the_floor() {
    // COM at 50: row discs at 47.5, 49.5, 51.5. Disc 1 (dx = −0.5) lands first on
    // P = (50, 1), at height h = √3.75 above it; the COM is right of the contact: the L turns
    // clockwise about P. Disc 2, at (1.5, h) from P (distance √6, polar angle
    // φ = atan2(h, 1.5)), is the lowest on the right and meets the floor after turning by
    // φ (its centre then at P + (√6, 0)); disc 0 rises, disc 3 stays above disc 2.
    // Everything turns by −φ about P. The COM ends at x = 50 + 2.4365 sin φ ≈ 51.93, between
    // the contact with P and the floor contact at 50 + √6: stable.
    let (rest, got, _) = drop(&ell(), 50.0, 0.0, 100.0, &[(50.0, 1.0)]);
    assert_eq!(rest, Rest::Stable);
    let h = 3.75f64.sqrt();
    let phi = h.atan2(1.5);
    let (s, c) = (-phi).sin_cos();
    let turn = |(x, y): (f64, f64)| (50.0 + c * x - s * y, 1.0 + s * x + c * y);
    let want: Vec<_> = [(-2.5, h), (-0.5, h), (1.5, h), (1.5, h + 2.0)]
        .into_iter()
        .map(turn)
        .collect();
    assert!((want[2].1 - 1.0).abs() < 1e-12 && (want[2].0 - 50.0 - 6f64.sqrt()).abs() < 1e-12);
    assert_at(&got, &want, "ell leaning on a disc");
}

#[test]
fn disc_rolls_off_a_floor_disc_across_the_periodic_boundary() {
    // Width 20, a floor disc at x = 0.3; a disc dropped at x = 19.9 lands on its image at
    // 20.3 (dx = −0.4), rolls counter-clockwise to the left and ends on the floor at
    // 20.3 − 2 = 18.3.
    let (rest, got, dep) = drop(
        &Fragment::from_world([(0.0, 0.0, 1.0)]),
        19.9,
        0.0,
        20.0,
        &[(0.3, 1.0)],
    );
    assert_eq!(rest, Rest::Stable);
    assert_at(&got, &[(18.3, 1.0)], "disc across the boundary");
    let last = dep.discs()[1];
    assert!((last.x - 18.3).abs() < TOL && (last.y - 1.0).abs() < TOL);
}

#[test]
fn dimer_straddling_the_periodic_boundary_pivots_on_an_image() {
    // Width 20, a floor disc at x = 0.5. A horizontal dimer with its COM at 19.5 has disc 1
    // at 20.5, straight above the disc's image at 20.5: it lands there (disc 0, 2 to the
    // left of the image, only grazes it). The COM is left of the contact: the dimer turns
    // counter-clockwise about P = (20.5, 1): disc 0 at (−2, 2) from P (distance 2√2) meets
    // the floor at (20.5 − 2√2, 1), disc 1 turns by 45° to P + (−√2, √2). In the deposit,
    // x wraps into [0, 20): 17.67… and 19.08….
    let (rest, got, dep) = drop(&dimer(), 19.5, 0.0, 20.0, &[(0.5, 1.0)]);
    assert_eq!(rest, Rest::Stable);
    let s2 = 2f64.sqrt();
    let want = [(20.5 - 2.0 * s2, 1.0), (20.5 - s2, 1.0 + s2)];
    // Positions as unwrapped or wrapped x: compare modulo the width.
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        let dx = (g.0 - w.0).rem_euclid(20.0);
        assert!(
            dx.min(20.0 - dx) < TOL && (g.1 - w.1).abs() < TOL,
            "disc {i} at {g:?}, by hand {w:?}"
        );
    }
    for (d, w) in dep.discs()[1..].iter().zip(&want) {
        assert!(
            (0.0..20.0).contains(&d.x),
            "deposit x {} outside [0, 20)",
            d.x
        );
        assert!(
            (d.x - w.0).abs() < TOL && (d.y - w.1).abs() < TOL,
            "{d:?} vs {w:?}"
        );
    }
}
