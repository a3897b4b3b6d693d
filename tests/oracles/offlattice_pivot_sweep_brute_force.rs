//! The windowed pivot sweep (`settling::pivot_sweep`: angular windows, a grid search per
//! window, an exact bound deciding which pairs reach the closed-form solver) against brute
//! force: the rotation marched in small angular steps against every deposited disc (a
//! linear scan of the whole deposit, nearest periodic image, no grid) and the floor, with
//! bisection to the first contact.
//!
//! Configurations come from real packings: each fragment of the first cycles of small
//! kinematic runs (poly- and monodisperse), at its final pose on the deposit it settled
//! on, turned about the centre of every deposited disc it touches and about the centres of
//! its own discs, in both senses; and the same fragments lifted by a random height (not
//! touching at the start). For each turn:
//! - where the sweep reports a contact, the brute-force smallest gap there is zero within
//!   [`GAP_TOL`] (a real contact, nothing overlapping);
//! - the march finds no overlap beyond [`GAP_TOL`] before it (no earlier contact missed),
//!   nor within the turn when the sweep reports none;
//! - the sweep's contact is not later than the first overlap the march finds (bisected);
//!   the two agree within [`ANGLE_TOL`] except for grazes too shallow for the march's step
//!   (the sweep's contact there checked by the first point); the counts are printed.

use crate::support;

use crumble::core::rng::Rng;
use crumble::core::tolerances::CONTACT_TOL;
use crumble::offlattice::model::deposit::{Deposit, Disc};
use crumble::offlattice::settle::kinematic::pivot_sweep;

/// A contact found by the sweep is a gap of zero to within this (positions are exact to
/// ~1e-12; the contact tolerance is 1e-9).
const GAP_TOL: f64 = 1e-9;
/// Above this (radians) between the sweep's contact and the bisected first overlap, the
/// contact is counted as a graze the march stepped over (reported, not an error).
const ANGLE_TOL: f64 = 1e-8;
/// Arc length (radii) moved by the farthest disc per march step.
const MARCH_ARC: f64 = 0.01;
/// The turns are searched up to this angle (radians): more than any turn of the rule
/// between two contacts in these packings, and more than one window of the sweep.
const LIMIT: f64 = 2.5;

fn rotate(p: (f64, f64), pivot: (f64, f64), phi: f64) -> (f64, f64) {
    let (s, c) = phi.sin_cos();
    let (x, y) = (p.0 - pivot.0, p.1 - pivot.1);
    (pivot.0 + c * x - s * y, pivot.1 + s * x + c * y)
}

/// Smallest gap of the discs `world` turned by `sense * phi` about `pivot` against the
/// floor and the candidate deposited discs (already placed at their nearest image).
fn min_gap(
    world: &[(f64, f64, f64)],
    cands: &[Vec<Disc>],
    pivot: (f64, f64),
    sense: f64,
    phi: f64,
) -> f64 {
    let mut g = f64::INFINITY;
    for (k, &(x, y, r)) in world.iter().enumerate() {
        let (x, y) = rotate((x, y), pivot, sense * phi);
        g = g.min(y - r);
        for d in &cands[k] {
            g = g.min(((x - d.x).powi(2) + (y - d.y).powi(2)).sqrt() - r - d.r);
        }
    }
    g
}

/// The first turning angle at which the march finds an overlap beyond GAP_TOL, bisected
/// (a pair touching at the start and pressed together shows one at once, a pair pulled
/// apart never does), with the candidate discs of each fragment disc.
fn brute_first_contact(
    world: &[(f64, f64, f64)],
    deposit: &[Disc],
    width: f64,
    pivot: (f64, f64),
    sense: f64,
) -> (Vec<Vec<Disc>>, Option<f64>) {
    // Every deposited disc, at its image nearest the pivot; kept for disc k when its centre
    // is within reach of k's circle about the pivot (exact: | |v| − |u| | ≤ r + r_j).
    let cands: Vec<Vec<Disc>> = world
        .iter()
        .map(|&(x, y, r)| {
            let du = ((x - pivot.0).powi(2) + (y - pivot.1).powi(2)).sqrt();
            deposit
                .iter()
                .map(|d| Disc {
                    x: pivot.0 + support::periodic_dx(d.x, pivot.0, width),
                    ..*d
                })
                .filter(|d| {
                    let dd = ((d.x - pivot.0).powi(2) + (d.y - pivot.1).powi(2)).sqrt();
                    (dd - du).abs() <= r + d.r + 1e-6
                })
                .collect()
        })
        .collect();
    let dmax = world
        .iter()
        .map(|&(x, y, _)| ((x - pivot.0).powi(2) + (y - pivot.1).powi(2)).sqrt())
        .fold(0.0, f64::max);
    let step = (MARCH_ARC / dmax.max(1e-9)).min(0.01);
    let overlaps = |phi: f64| min_gap(world, &cands, pivot, sense, phi) < -GAP_TOL;
    let mut a = 0.0;
    while a < LIMIT {
        let b = (a + step).min(LIMIT);
        if overlaps(b) {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if overlaps(mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return (cands, Some(hi));
        }
        a = b;
    }
    (cands, None)
}

struct Config {
    world: Vec<(f64, f64, f64)>,
    deposit: Deposit,
}

/// Settled fragments of the first cycles of a small kinematic run, each with the deposit
/// it settled on.
fn configurations(radius: &str, seed: u64, keep: usize, rng: &mut Rng) -> Vec<Config> {
    let scene = support::offlattice(&format!(
        "discs: 1500, width: 60.0, mesh: 10.0, generations: 2, seed: {seed}, radius: {radius}"
    ));
    let mut sim = support::simulation(&scene);
    let mut out = Vec::new();
    for g in 1..=2 {
        sim.generation_observed(g, &mut |s| {
            if out.len() >= keep || rng.uniform() > 0.5 {
                return;
            }
            let n = s.deposit.len() - s.fragment.len();
            let mut dep = Deposit::new(scene.width, s.deposit.rmax());
            for d in &s.deposit.discs()[..n] {
                dep.insert(d.x, d.y, d.r);
            }
            out.push(Config {
                world: s.world.to_vec(),
                deposit: dep,
            });
        });
    }
    out
}

#[test]
fn windowed_pivot_sweep_equals_marched_rotation_on_real_packings() {
    let mut rng = Rng::new(77, 0);
    let mut turns = 0;
    let mut contacts = 0;
    let mut blocked = 0;
    let mut grazes = 0;
    let mut skipped = 0;
    let mut worst_angle = 0.0f64;
    for (radius, seed) in [
        ("Gaussian(mean: 1.0, relative_sd: 0.1, truncate_sd: 2.0)", 5),
        ("Fixed(1.0)", 6),
    ] {
        for cfg in configurations(radius, seed, 60, &mut rng) {
            let discs = cfg.deposit.discs().to_vec();
            let w = cfg.deposit.width();
            // Pivots: centres of touching deposited discs, and of the fragment's own discs.
            let mut pivots = Vec::new();
            for &(x, y, r) in &cfg.world {
                for d in &discs {
                    let dx = support::periodic_dx(d.x, x, w);
                    if ((dx * dx) + (d.y - y).powi(2)).sqrt() - r - d.r < CONTACT_TOL {
                        pivots.push((x + dx, d.y));
                    }
                }
            }
            let k = rng.below(cfg.world.len() as u64) as usize;
            pivots.push((cfg.world[k].0, cfg.world[k].1));
            let lift = 0.05 + 0.5 * rng.uniform();
            let lifted: Vec<_> = cfg
                .world
                .iter()
                .map(|&(x, y, r)| (x, y + lift, r))
                .collect();
            for (world, pivot) in pivots
                .iter()
                .map(|&p| (&cfg.world, p))
                .chain(pivots.iter().map(|&p| (&lifted, (p.0, p.1 + lift))))
            {
                for sense in [1.0, -1.0] {
                    let phi = pivot_sweep(world, pivot, sense, LIMIT, &cfg.deposit);
                    let (cands, brute) = brute_first_contact(world, &discs, w, pivot, sense);
                    let at = |phi: f64| min_gap(world, &cands, pivot, sense, phi);
                    if at(0.0) < -GAP_TOL {
                        skipped += 1; // a lifted fragment hooked under a deposited disc
                        continue;
                    }
                    turns += 1;
                    if phi <= LIMIT {
                        contacts += 1;
                        blocked += (phi == 0.0) as u32;
                        let g = at(phi);
                        assert!(g.abs() <= GAP_TOL, "gap {g:e} at the sweep's contact {phi}");
                    }
                    match brute {
                        Some(b) => {
                            // Not later than the first overlap (b is where a gap reaches
                            // −GAP_TOL, a little after the contact itself).
                            assert!(
                                phi <= b + 1e-12,
                                "sweep {phi} after the first overlap {b} (pivot {pivot:?}, \
                                 sense {sense})"
                            );
                            if b - phi > ANGLE_TOL {
                                grazes += 1; // a graze the march stepped over, checked above
                            } else {
                                worst_angle = worst_angle.max(b - phi);
                            }
                        }
                        None => {
                            // No overlap at any march step; the sweep may still report a
                            // graze (checked above) but nothing the march would see.
                            grazes += (phi <= LIMIT) as u32;
                        }
                    }
                }
            }
        }
    }
    eprintln!(
        "{turns} turns, {contacts} contacts ({blocked} at once), {grazes} grazes finer than \
         the march, largest angle difference {worst_angle:e}; {skipped} lifted starts overlapping"
    );
    assert!(turns > 500 && contacts > 200 && blocked > 20);
}
