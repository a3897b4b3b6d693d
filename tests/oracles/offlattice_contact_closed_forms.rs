//! The closed-form contact solvers of `crumble::offlattice::contact` against brute-force searches that
//! only evaluate the gap of a pair along its motion (no law of cosines, no quadratic):
//! march the motion in fine steps to the first step with gap ≤ 0, then bisect.
//!
//! Random configurations are seeded; near-grazing pairs (whose whole overlap could fit
//! between two steps of the march) are left out of the random sets and pinned by the
//! hand-built cases instead.

use crate::support;

use crumble::core::rng::Rng;
use crumble::core::tolerances::CONTACT_TOL;
use crumble::offlattice::contact::{
    fall_disc_disc, fall_disc_floor, pivot_disc_disc, pivot_disc_floor,
};
use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::kinematic::Settler;
use crumble::offlattice::settle::{settle_into, Fragment, Release};
use std::f64::consts::TAU;

const TURN_STEPS: usize = 200_000;

fn rot(p: (f64, f64), a: f64) -> (f64, f64) {
    let (s, c) = a.sin_cos();
    (c * p.0 - s * p.1, s * p.0 + c * p.1)
}

fn gap_pivot_disc(u: (f64, f64), v: (f64, f64), rr: f64, sense: f64, phi: f64) -> f64 {
    let w = rot(u, sense * phi);
    ((w.0 - v.0).powi(2) + (w.1 - v.1).powi(2)).sqrt() - rr
}

fn gap_pivot_floor(u: (f64, f64), py: f64, r: f64, sense: f64, phi: f64) -> f64 {
    py + rot(u, sense * phi).1 - r
}

/// First φ in [from, 2π) at which `gap(φ) ≤ 0`: march in TURN_STEPS steps of the full turn,
/// then bisect the bracketing step to 1e-14. None if the gap stays positive.
fn brute_first_root(gap: impl Fn(f64) -> f64, from: f64) -> Option<f64> {
    let h = TAU / TURN_STEPS as f64;
    let k0 = (from / h).floor() as usize + 1;
    march_and_bisect(
        &gap,
        from,
        (k0..=TURN_STEPS).map(|k| (k as f64 * h).min(TAU)),
    )
}

/// The first of the points `steps` (increasing, after `start`) at which `gap` ≤ 0,
/// refined by bisection of the bracketing step to 1e-14; `start` itself if gap(start) ≤ 0.
fn march_and_bisect(
    gap: &impl Fn(f64) -> f64,
    start: f64,
    steps: impl Iterator<Item = f64>,
) -> Option<f64> {
    if gap(start) <= 0.0 {
        return Some(start);
    }
    let mut lo = start;
    for hi in steps {
        if gap(hi) <= 0.0 {
            let mut hi = hi;
            while hi - lo > 1e-14 {
                let mid = 0.5 * (lo + hi);
                if gap(mid) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Some(hi);
        }
        lo = hi;
    }
    None
}

fn random_vec(rng: &mut Rng, dmin: f64, dmax: f64) -> (f64, f64) {
    let d = dmin + (dmax - dmin) * rng.uniform();
    let a = rng.uniform() * TAU;
    (d * a.cos(), d * a.sin())
}

fn sense(rng: &mut Rng) -> f64 {
    if rng.uniform() < 0.5 {
        1.0
    } else {
        -1.0
    }
}

#[test]
fn pivot_disc_disc_first_contact_matches_brute_force_on_random_pairs() {
    let mut rng = Rng::new(11, 1);
    let (mut met, mut never) = (0, 0);
    let mut worst = 0.0f64;
    while met + never < 300 {
        let u = random_vec(&mut rng, 0.5, 8.0);
        let v = random_vec(&mut rng, 0.5, 8.0);
        let rr = 1.6 + 0.8 * rng.uniform();
        let s = sense(&mut rng);
        let (d, dd) = (u.0.hypot(u.1), v.0.hypot(v.1));
        // Start apart; leave out grazing pairs (closest approach |d − D| near rr).
        if gap_pivot_disc(u, v, rr, s, 0.0) < 1e-3 || ((d - dd).abs() - rr).abs() < 1e-2 {
            continue;
        }
        let closed = pivot_disc_disc(u, v, rr, s);
        let brute = brute_first_root(|p| gap_pivot_disc(u, v, rr, s, p), 0.0);
        match (closed, brute) {
            (Some(a), Some(b)) => {
                met += 1;
                worst = worst.max((a - b).abs());
                assert!(
                    (a - b).abs() < 1e-9,
                    "u {u:?} v {v:?} rr {rr} sense {s}: closed {a}, brute {b}"
                );
                // The closed form's angle is a contact: gap 0 there.
                assert!(gap_pivot_disc(u, v, rr, s, a).abs() < 1e-9);
            }
            (None, None) => never += 1,
            _ => panic!("u {u:?} v {v:?} rr {rr} sense {s}: closed {closed:?}, brute {brute:?}"),
        }
    }
    // Both kinds of pair were exercised.
    assert!(met > 50 && never > 50, "met {met}, never {never}");
    eprintln!("pivot disc-disc: {met} met, {never} never, worst {worst:e}");
}

#[test]
fn pivot_disc_disc_pairs_touching_at_the_start() {
    let mut rng = Rng::new(12, 1);
    let (mut pressed, mut separating) = (0, 0);
    while pressed + separating < 200 {
        let u = random_vec(&mut rng, 0.5, 8.0);
        let rr = 1.6 + 0.8 * rng.uniform();
        let psi = rng.uniform() * TAU;
        let v = (u.0 + rr * psi.cos(), u.1 + rr * psi.sin());
        let s = sense(&mut rng);
        if v.0.hypot(v.1) < 0.3 {
            continue;
        }
        // Brute force: does a small turn press the pair together or separate it?
        let probe = 1e-5;
        let dg = gap_pivot_disc(u, v, rr, s, probe) - gap_pivot_disc(u, v, rr, s, 0.0);
        if dg.abs() < 1e-9 {
            continue; // tangential start: neither
        }
        let closed = pivot_disc_disc(u, v, rr, s);
        if dg < 0.0 {
            pressed += 1;
            assert_eq!(
                closed,
                Some(0.0),
                "pressed pair u {u:?} v {v:?} rr {rr} sense {s}"
            );
        } else {
            separating += 1;
            // The next contact: the first root after the gap has opened.
            let brute = brute_first_root(|p| gap_pivot_disc(u, v, rr, s, p), probe)
                .expect("a disc orbiting back always meets the disc it left");
            let a = closed.expect("separating pair meets again");
            assert!(
                (a - brute).abs() < 1e-7,
                "separating pair u {u:?} v {v:?} rr {rr} sense {s}: closed {a}, brute {brute}"
            );
            assert!(a > probe);
        }
    }
    assert!(pressed > 50 && separating > 50);
}

#[test]
fn pivot_disc_disc_hand_built_edge_cases() {
    // Grazing from outside: |d − D| = rr + 1e-6 never meets.
    assert_eq!(
        pivot_disc_disc((3.0, 0.0), (0.0, 5.0 + 1e-6), 2.0, 1.0),
        None
    );
    // Just inside grazing: meets, and the brute force agrees where the dip is.
    let (u, v, rr) = ((3.0, 0.0), (0.0, 5.0 - 1e-4), 2.0);
    let a = pivot_disc_disc(u, v, rr, 1.0).expect("meets");
    assert!(gap_pivot_disc(u, v, rr, 1.0, a).abs() < 1e-9);
    // The dip is at a = π/2 (v straight above): the root lies just before it.
    assert!(
        a < std::f64::consts::FRAC_PI_2 && a > std::f64::consts::FRAC_PI_2 - 0.02,
        "{a}"
    );
    // Disc on the pivot never moves; obstacle on the pivot is the pivot itself.
    assert_eq!(pivot_disc_disc((0.0, 0.0), (1.0, 1.0), 2.0, 1.0), None);
    assert_eq!(pivot_disc_disc((2.0, 0.0), (0.0, 0.0), 2.0, 1.0), None);
}

#[test]
fn pivot_disc_floor_matches_brute_force() {
    let mut rng = Rng::new(13, 1);
    let (mut met, mut never) = (0, 0);
    while met + never < 300 {
        let u = random_vec(&mut rng, 0.5, 8.0);
        let py = 0.8 + 6.0 * rng.uniform();
        let r = 0.8 + 0.4 * rng.uniform();
        let s = sense(&mut rng);
        let d = u.0.hypot(u.1);
        // Start above the floor; leave out grazing (lowest point of the circle near r).
        if gap_pivot_floor(u, py, r, s, 0.0) < 1e-3 || ((py - d) - r).abs() < 1e-2 {
            continue;
        }
        let closed = pivot_disc_floor(u, py, r, s);
        let brute = brute_first_root(|p| gap_pivot_floor(u, py, r, s, p), 0.0);
        match (closed, brute) {
            (Some(a), Some(b)) => {
                met += 1;
                assert!(
                    (a - b).abs() < 1e-9,
                    "u {u:?} py {py} r {r} s {s}: {a} vs {b}"
                );
            }
            (None, None) => never += 1,
            _ => panic!("u {u:?} py {py} r {r} sense {s}: closed {closed:?}, brute {brute:?}"),
        }
    }
    assert!(met > 50 && never > 50, "met {met}, never {never}");

    // Touching the floor at the start.
    let (mut pressed, mut separating) = (0, 0);
    while pressed + separating < 200 {
        let r = 0.8 + 0.4 * rng.uniform();
        let u = random_vec(&mut rng, 0.5, 8.0);
        let py = r - u.1;
        if py < 0.5 {
            continue; // the pivot is a disc centre above the floor
        }
        let s = sense(&mut rng);
        let probe = 1e-5;
        let dg = gap_pivot_floor(u, py, r, s, probe) - gap_pivot_floor(u, py, r, s, 0.0);
        if dg.abs() < 1e-9 {
            continue;
        }
        let closed = pivot_disc_floor(u, py, r, s);
        if dg < 0.0 {
            pressed += 1;
            assert_eq!(
                closed,
                Some(0.0),
                "pressed into the floor: u {u:?} py {py} r {r} s {s}"
            );
        } else {
            separating += 1;
            let brute = brute_first_root(|p| gap_pivot_floor(u, py, r, s, p), probe).unwrap();
            let a = closed.expect("comes back to the floor");
            assert!(
                (a - brute).abs() < 1e-7,
                "lifting off: u {u:?} py {py}: {a} vs {brute}"
            );
        }
    }
    assert!(pressed > 50 && separating > 50);
}

/// First fall distance t in [0, tmax] with gap(t) ≤ 0: march by 1e-4, bisect to 1e-14.
fn brute_fall(gap: impl Fn(f64) -> f64, tmax: f64) -> Option<f64> {
    let h = 1e-4;
    let n = (tmax / h).ceil() as usize;
    march_and_bisect(&gap, 0.0, (1..=n).map(|k| k as f64 * h))
}

#[test]
fn fall_disc_disc_matches_a_downward_march() {
    let mut rng = Rng::new(14, 1);
    let (mut met, mut never) = (0, 0);
    while met + never < 400 {
        let ri = 0.8 + 0.4 * rng.uniform();
        let rj = 0.8 + 0.4 * rng.uniform();
        let rr = ri + rj;
        let dx = (rng.uniform() - 0.5) * 3.0 * rr;
        let yj = 1.0 + 5.0 * rng.uniform();
        let yi = yj + (rng.uniform() - 0.3) * 8.0;
        let gap = |t: f64| (dx * dx + (yi - t - yj).powi(2)).sqrt() - rr;
        if gap(0.0) < 1e-3 || (dx.abs() - rr).abs() < 1e-2 {
            continue; // start apart, not grazing
        }
        let closed = fall_disc_disc(dx, yi, ri, yj, rj);
        // March until disc i is well below disc j.
        let brute = brute_fall(gap, (yi - yj + rr + 1.0).max(0.0));
        match (closed, brute) {
            (Some(a), Some(b)) => {
                met += 1;
                assert!((a - b).abs() < 1e-9, "dx {dx} yi {yi} yj {yj}: {a} vs {b}");
            }
            (None, None) => never += 1,
            _ => panic!("dx {dx} yi {yi} ri {ri} yj {yj} rj {rj}: {closed:?} vs {brute:?}"),
        }
    }
    assert!(met > 100 && never > 100, "met {met} never {never}");

    // Touching at the start: on the upper half of disc j the fall presses them together
    // (Some(0)); on the lower half it separates them (None, and the march finds nothing).
    for k in 0..200 {
        let (ri, rj) = (0.8 + 0.4 * rng.uniform(), 0.8 + 0.4 * rng.uniform());
        let psi = rng.uniform() * TAU;
        let (dx, dyij) = ((ri + rj) * psi.cos(), (ri + rj) * psi.sin());
        if dyij.abs() < 1e-3 {
            continue;
        }
        let (yj, yi) = (3.0, 3.0 + dyij);
        let closed = fall_disc_disc(dx, yi, ri, yj, rj);
        if dyij > 0.0 {
            // Zero up to the rounding of the constructed position.
            let t = closed.unwrap_or_else(|| panic!("case {k}: resting on top, psi {psi}: None"));
            assert!(t < 1e-12, "case {k}: resting on top, psi {psi}: falls {t}");
        } else {
            assert_eq!(closed, None, "case {k}: hanging below, psi {psi}");
            let rr = ri + rj;
            let gap = |t: f64| (dx * dx + (yi - t - yj).powi(2)).sqrt() - rr;
            assert_eq!(brute_fall(|t| gap(t + 1e-5), 10.0), None);
        }
    }
}

#[test]
fn fall_disc_floor_matches_a_downward_march() {
    let mut rng = Rng::new(15, 1);
    for _ in 0..200 {
        let r = 0.8 + 0.4 * rng.uniform();
        let y = r + 10.0 * rng.uniform();
        let brute = brute_fall(|t| y - t - r, 12.0).unwrap();
        let closed = fall_disc_floor(y, r).unwrap();
        assert!(
            (closed - brute).abs() < 1e-9,
            "y {y} r {r}: {closed} vs {brute}"
        );
    }
    assert_eq!(fall_disc_floor(1.0, 1.0), Some(0.0));
}

/// Brute-force `Deposit::fall_distance`: the smallest per-pair fall over every deposited
/// disc and its images x − W, x, x + W, and the floor.
fn brute_fall_distance(
    discs: &[crumble::offlattice::model::deposit::Disc],
    w: f64,
    x: f64,
    y: f64,
    r: f64,
) -> f64 {
    let mut best = fall_disc_floor(y, r).unwrap_or(0.0);
    for d in discs {
        for shift in [-w, 0.0, w] {
            if let Some(t) = fall_disc_disc(x - (d.x + shift), y, r, d.y, d.r) {
                best = best.min(t);
            }
        }
    }
    best
}

fn check_fall_distance(dep: &Deposit, rng: &mut Rng, queries: usize, rmin: f64, rmax: f64) {
    let w = dep.width();
    let discs = dep.discs();
    let mut done = 0;
    let mut landed_on_disc = 0;
    while done < queries {
        let r = rmin + (rmax - rmin) * rng.uniform();
        let x = rng.uniform() * w;
        // Anywhere from the floor to above the top (a fragment falls again from inside the
        // deposit after a roll-off), but not overlapping a deposited disc.
        let y = r + (dep.top() + 3.0 - r) * rng.uniform();
        let clear = discs.iter().all(|d| {
            let dx = support::periodic_dx(x, d.x, w);
            (dx * dx + (y - d.y).powi(2)).sqrt() > r + d.r + 1e-6
        });
        if !clear {
            continue;
        }
        done += 1;
        let got = dep.fall_distance(x, y, r);
        let want = brute_fall_distance(discs, w, x, y, r);
        if want < y - r - 1e-9 {
            landed_on_disc += 1;
        }
        assert!(
            (got - want).abs() < 1e-12,
            "disc ({x}, {y}, {r}) in width {w}: fall_distance {got}, brute force {want}"
        );
    }
    assert!(
        landed_on_disc > queries / 4,
        "{landed_on_disc} of {queries} hit a disc"
    );
}

#[test]
fn deposit_fall_distance_is_the_minimum_over_all_discs_and_images() {
    let mut rng = Rng::new(16, 1);
    // (a) Random non-overlapping discs scattered in a narrow periodic box (many images).
    let (w, rmin, rmax) = (12.0, 0.7, 1.3);
    let mut dep = Deposit::new(w, rmax);
    let mut placed: Vec<(f64, f64, f64)> = Vec::new();
    let mut tries = 0;
    while placed.len() < 60 && tries < 100_000 {
        tries += 1;
        let r = rmin + (rmax - rmin) * rng.uniform();
        let (x, y) = (rng.uniform() * w, r + 25.0 * rng.uniform());
        if placed.iter().all(|&(px, py, pr)| {
            let dx = support::periodic_dx(x, px, w);
            (dx * dx + (y - py).powi(2)).sqrt() > r + pr
        }) {
            placed.push((x, y, r));
            dep.insert(x, y, r);
        }
    }
    assert_eq!(placed.len(), 60);
    check_fall_distance(&dep, &mut rng, 2000, rmin, rmax);

    // (b) A sedimented packing (resting contacts everywhere).
    let (w, rmin, rmax) = (30.0, 0.8, 1.2);
    let mut dep = Deposit::new(w, rmax);
    let mut settler = Settler::new(1000);
    for _ in 0..600 {
        let r = rmin + (rmax - rmin) * rng.uniform();
        let f = Fragment {
            discs: vec![(0.0, 0.0, r)],
        };
        let x = rng.uniform() * w;
        settle_into(&mut settler, &f, Release { x, angle: 0.0 }, &mut dep);
    }
    check_fall_distance(&dep, &mut rng, 2000, rmin, rmax);

    // (c) Discs resting exactly on deposited discs: fall distance 0, not the floor.
    let d0 = dep.discs()[dep.len() - 1];
    let (x, y) = (d0.x + 0.3, d0.y + ((d0.r + 1.0f64).powi(2) - 0.09).sqrt());
    let want = brute_fall_distance(dep.discs(), w, x, y, 1.0);
    assert!(want <= CONTACT_TOL);
    assert!(dep.fall_distance(x, y, 1.0) <= CONTACT_TOL);
}
