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
use crumble::offlattice::settle::kinematic::{pivot_sweep, pivot_sweep_grouped};
use crumble::offlattice::settle::sweep_cells::{Groups, CELL_DISCS, CELL_SIDE};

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
    configurations_of(
        &format!(
            "discs: 1500, width: 60.0, mesh: 10.0, generations: 2, seed: {seed}, radius: {radius}"
        ),
        0,
        0.5,
        keep,
        rng,
    )
}

/// Settled fragments of at least `min_discs` discs of the first two cycles of the run
/// `scene`, each taken with probability `take`, with the deposit it settled on.
fn configurations_of(
    scene: &str,
    min_discs: usize,
    take: f64,
    keep: usize,
    rng: &mut Rng,
) -> Vec<Config> {
    let scene = support::offlattice(scene);
    let mut sim = support::simulation(&scene);
    let mut out = Vec::new();
    for g in 1..=2 {
        sim.generation_observed(g, &mut |s| {
            if out.len() >= keep || s.fragment.len() < min_discs || rng.uniform() > take {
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

/// What the turns of a set of configurations came to.
#[derive(Default)]
struct Counts {
    turns: u32,
    contacts: u32,
    blocked: u32,
    grazes: u32,
    skipped: u32,
    worst_angle: f64,
}

/// Every turn of `cfg` (about the centres of the deposited discs it touches and one of its
/// own, both senses, as settled and lifted) by the sweep against the march.
fn check_turns(cfg: &Config, rng: &mut Rng, n: &mut Counts) {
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
                n.skipped += 1; // a lifted fragment hooked under a deposited disc
                continue;
            }
            n.turns += 1;
            if phi <= LIMIT {
                n.contacts += 1;
                n.blocked += (phi == 0.0) as u32;
                let g = at(phi);
                assert!(g.abs() <= GAP_TOL, "gap {g:e} at the sweep's contact {phi}");
            }
            match brute {
                Some(b) => {
                    // Not later than the first overlap (b is where a gap reaches
                    // −GAP_TOL, a little after the contact itself).
                    assert!(
                        phi <= b + 1e-12,
                        "sweep {phi} after the first overlap {b} (pivot {pivot:?}, sense {sense})"
                    );
                    if b - phi > ANGLE_TOL {
                        n.grazes += 1; // a graze the march stepped over, checked above
                    } else {
                        n.worst_angle = n.worst_angle.max(b - phi);
                    }
                }
                None => {
                    // No overlap at any march step; the sweep may still report a
                    // graze (checked above) but nothing the march would see.
                    n.grazes += (phi <= LIMIT) as u32;
                }
            }
        }
    }
}

fn report(n: &Counts) {
    eprintln!(
        "{} turns, {} contacts ({} at once), {} grazes finer than the march, largest angle \
         difference {:e}; {} lifted starts overlapping",
        n.turns, n.contacts, n.blocked, n.grazes, n.worst_angle, n.skipped
    );
}

#[test]
fn windowed_pivot_sweep_equals_marched_rotation_on_real_packings() {
    let mut rng = Rng::new(77, 0);
    let mut n = Counts::default();
    for (radius, seed) in [
        ("Gaussian(mean: 1.0, relative_sd: 0.1, truncate_sd: 2.0)", 5),
        ("Fixed(1.0)", 6),
    ] {
        for cfg in configurations(radius, seed, 60, &mut rng) {
            check_turns(&cfg, &mut rng, &mut n);
        }
    }
    report(&n);
    assert!(n.turns > 500 && n.contacts > 200 && n.blocked > 20);
}

/// Large fragments are searched group by group (`sweep_cells`: a group whose swept box lies
/// above the deposit's column tops is passed over): the same march finds no earlier
/// contact, and the sweep with the groups gives the very bits of the sweep disc by disc.
#[test]
fn grouped_pivot_sweep_of_large_fragments_equals_marched_rotation() {
    let mut rng = Rng::new(78, 0);
    let mut n = Counts::default();
    let scene = "discs: 4000, width: 90.0, mesh: 30.0, generations: 2, seed: 7, \
                 radius: Gaussian(mean: 1.0, relative_sd: 0.1, truncate_sd: 2.0)";
    let cfgs = configurations_of(scene, 2 * CELL_DISCS, 0.5, 6, &mut rng);
    assert!(cfgs.len() >= 4, "large fragments to test: {}", cfgs.len());
    for cfg in &cfgs {
        check_turns(cfg, &mut rng, &mut n);
        // Bit for bit the sweep without groups, about many pivots.
        let groups = Groups::of(&cfg.world, CELL_SIDE);
        for _ in 0..20 {
            let k = rng.below(cfg.world.len() as u64) as usize;
            let pivot = (cfg.world[k].0, cfg.world[k].1 - 1.0);
            for sense in [1.0, -1.0] {
                let a = pivot_sweep_grouped(
                    &cfg.world,
                    Some(&groups),
                    pivot,
                    sense,
                    LIMIT,
                    &cfg.deposit,
                );
                let b = pivot_sweep_grouped(&cfg.world, None, pivot, sense, LIMIT, &cfg.deposit);
                assert_eq!(
                    a.to_bits(),
                    b.to_bits(),
                    "grouped {a} against disc by disc {b}"
                );
            }
        }
    }
    report(&n);
    assert!(n.turns > 40 && n.contacts > 20);
}

/// The contacts of a large fragment, found group by group (`ClosedForm`, its groups made
/// from the fragment's body frame as a settling makes them: a group whose box
/// lies above the deposit's column tops is not searched), are exactly those of a linear
/// scan of the whole deposit (nearest periodic image, gap below the contact tolerance) and
/// the floor, and come in the order of the disc-by-disc search.
#[test]
fn grouped_contacts_of_large_fragments_equal_a_linear_scan() {
    use crumble::offlattice::settle::kinematic::{ClosedForm, RuleGeometry};
    use crumble::offlattice::settle::{find_contacts, Fragment, Pose};
    let mut rng = Rng::new(79, 0);
    let scene = "discs: 4000, width: 90.0, mesh: 30.0, generations: 2, seed: 8";
    let cfgs = configurations_of(scene, 2 * CELL_DISCS, 0.5, 8, &mut rng);
    assert!(cfgs.len() >= 4, "large fragments to test: {}", cfgs.len());
    let mut found = 0;
    for cfg in &cfgs {
        let w = cfg.deposit.width();
        // As settled (touching), and lowered into the deposit (overlapping: many more).
        for drop in [0.0, 0.5, 1.5] {
            let world: Vec<_> = cfg
                .world
                .iter()
                .map(|&(x, y, r)| (x, y - drop, r))
                .collect();
            let mut brute = Vec::new();
            for (i, &(x, y, r)) in world.iter().enumerate() {
                if y - r < CONTACT_TOL {
                    brute.push((i, None));
                }
                for (j, d) in cfg.deposit.discs().iter().enumerate() {
                    let dx = support::periodic_dx(d.x, x, w);
                    if (dx * dx + (d.y - y).powi(2)).sqrt() - r - d.r < CONTACT_TOL {
                        brute.push((i, Some(j as u32)));
                    }
                }
            }
            let pose = Pose {
                x: 0.0,
                y: 0.0,
                angle: 0.0,
            };
            let (mut grouped, mut plain) = (Vec::new(), Vec::new());
            let mut geo = ClosedForm::default();
            geo.begin(&Fragment::from_world(world.iter().copied()), &cfg.deposit);
            geo.contacts(&pose, &world, &cfg.deposit, &mut grouped);
            find_contacts(&world, &cfg.deposit, &mut plain);
            let key = |c: &crumble::offlattice::settle::Contact| (c.disc, c.with.map(|w| w.0));
            let g: Vec<_> = grouped.iter().map(key).collect();
            assert_eq!(
                g,
                plain.iter().map(key).collect::<Vec<_>>(),
                "order of the plain search"
            );
            let mut g = g;
            g.sort();
            brute.sort();
            assert_eq!(g, brute, "contacts against the linear scan");
            found += brute.len();
        }
    }
    assert!(found > 100, "contacts compared: {found}");
}
