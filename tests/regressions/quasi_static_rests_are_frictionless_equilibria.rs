//! The frictionless quasi-static descent (`settling: QuasiStatic`,
//! `src/offlattice/settle/quasi_static.rs`), checked against things independent of its code:
//!
//! - hand-worked rests: a disc dropped into a V of two equal discs ends at the bottom of the
//!   pocket (closed form); a disc dropped off-centre on a single disc slides round it and
//!   ends on the floor beside it, at exactly one diameter from its centre; a dimer dropped
//!   tilted onto the floor ends lying flat with its COM straight below its release point
//!   (no horizontal force acts on it, so its COM cannot move sideways);
//! - every rest state of real runs is a frictionless equilibrium by two tests: (1)
//!   `equilibrium::in_equilibrium` with μ = 0 on contacts found by brute force (every
//!   deposited disc, nearest image; it shares the NNLS solver with the method, so it checks
//!   the contacts and the balance's columns, not the solver), and (2), which shares no code
//!   with the method, Farkas by exhaustion: no
//!   rigid velocity that opens or keeps every contact (a_k · q ≥ 0) lowers the COM. Every
//!   face of that cone of velocities is tried (the directions keeping 2, 1 or 0 chosen
//!   contacts shut: exactly for a line, densely sampled for a plane or the whole space),
//!   because a descent on a linkage of two contacts lies on a face of measure zero, which
//!   random sampling of the whole space would never hit;
//! - what is not a rest fails (2): the test's own check is shown to catch a disc off-centre
//!   on one disc, so the check can fail;
//! - no overlap and no violation, no frozen fragment, and the same run with 1 and 2
//!   threads.

use crate::support;

use crumble::core::rng::Rng;
use crumble::offlattice::checks::equilibrium::{in_equilibrium, Support, EQUILIBRIUM_TOL};
use crumble::offlattice::model::deposit::{Deposit, Disc};
use crumble::offlattice::settle::quasi_static::QuasiStatic;
use crumble::offlattice::settle::{Fragment, Release, Rest, SettlingMethod};

fn deposit_of(width: f64, discs: &[(f64, f64, f64)]) -> Deposit {
    let mut d = Deposit::new(width, 1.0);
    for &(x, y, r) in discs {
        d.insert(x, y, r);
    }
    d
}

fn single(r: f64) -> Fragment {
    Fragment::from_world([(0.0, 0.0, r)])
}

#[test]
fn a_disc_slides_to_the_bottom_of_a_v_pocket() {
    // Deposited discs r = 1 at x = 9 and 11.4 on the floor; the bottom of the pocket is at
    // x = 10.2, y = 1 + sqrt(2² − 1.2²) = 2.6. Released at x = 10.5, the disc first meets
    // the right-hand disc (the higher contact) and slides into the pocket.
    let deposit = deposit_of(40.0, &[(9.0, 1.0, 1.0), (11.4, 1.0, 1.0)]);
    let mut qs = QuasiStatic::new(1000);
    let out = qs.settle(
        &single(1.0),
        Release {
            x: 10.5,
            angle: 0.0,
        },
        &deposit,
    );
    assert_eq!(out.rest, Rest::Stable);
    assert!((out.pose.x - 10.2).abs() < 1e-7, "x = {}", out.pose.x);
    assert!((out.pose.y - 2.6).abs() < 1e-7, "y = {}", out.pose.y);
    assert_eq!(qs.contacts().len(), 2);
    assert_eq!(out.steps.violations, 0);
}

#[test]
fn a_disc_slides_off_a_single_disc_onto_the_floor_beside_it() {
    // Frictionless, the disc keeps its contact while that contact pushes against gravity
    // (above the support's equator) and leaves it at the equator, where its centre is at
    // height r = 1: on the floor, one diameter from the support's centre.
    for (x0, side) in [(20.5, 1.0), (19.2, -1.0), (21.9, 1.0)] {
        let deposit = deposit_of(40.0, &[(20.0, 1.0, 1.0)]);
        let mut qs = QuasiStatic::new(1000);
        let out = qs.settle(&single(1.0), Release { x: x0, angle: 0.3 }, &deposit);
        assert_eq!(out.rest, Rest::Stable);
        assert!((out.pose.y - 1.0).abs() < 1e-9, "y = {}", out.pose.y);
        assert!(
            (out.pose.x - (20.0 + 2.0 * side)).abs() < 1e-6,
            "released at {x0}: x = {}",
            out.pose.x
        );
    }
}

#[test]
fn a_tilted_dimer_lies_down_flat_below_its_release_point() {
    let dimer = Fragment::from_world([(-1.0, 0.0, 1.0), (1.0, 0.0, 1.0)]);
    let deposit = Deposit::new(40.0, 1.0);
    for angle in [0.3, 1.2, -0.7, 2.5] {
        let mut qs = QuasiStatic::new(1000);
        let out = qs.settle(&dimer, Release { x: 17.0, angle }, &deposit);
        assert_eq!(out.rest, Rest::Stable);
        for &(_, y, r) in qs.world() {
            assert!((y - r).abs() < 1e-9, "angle {angle}: a disc at height {y}");
        }
        assert!(
            (out.pose.x - 17.0).abs() < 1e-9,
            "COM moved sideways to {}",
            out.pose.x
        );
    }
}

/// Contact rows a_k (gap rate a_k · (vx, vy, ω)) of discs `world` at contacts found by brute
/// force against `deposit` (nearest image), and the supports for the balance check.
fn brute_rows(
    world: &[(f64, f64, f64)],
    deposit: &[Disc],
    width: f64,
) -> (Vec<[f64; 3]>, Vec<Support>, (f64, f64)) {
    let com = support::com(world);
    let mut rows = Vec::new();
    let mut supports = Vec::new();
    for c in support::brute_contacts(world, deposit, width) {
        let (x, y, r) = world[c.disc];
        let n = match c.with {
            None => (0.0, 1.0),
            Some(_) => {
                let (dx, dy) = (x - c.centre.0, y - c.centre.1);
                let d = dx.hypot(dy);
                (dx / d, dy / d)
            }
        };
        let (rx, ry) = (x - com.0, y - com.1);
        rows.push([n.0, n.1, rx * n.1 - ry * n.0]);
        supports.push(Support {
            point: (x - n.0 * r, y - n.1 * r),
            normal: n,
        });
    }
    (rows, supports, com)
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> Option<[f64; 3]> {
    let n = dot(&a, &a).sqrt();
    (n > 1e-9).then(|| [a[0] / n, a[1] / n, a[2] / n])
}

/// The steepest feasible descent found by trying every face of the cone {a_k · q ≥ 0}:
/// the most negative vy over unit velocities (ω scaled by `arm`) that keep every contact
/// open or shut to `slack`. Negative: a frictionless motion lowers the COM.
fn steepest_feasible_vy(rows: &[[f64; 3]], arm: f64, slack: f64) -> f64 {
    steepest_feasible_vy_with(rows, arm, slack, true)
}

/// As [`steepest_feasible_vy`], with the faces of dimension 1 and 2 tried or not (`faces`
/// false: the sphere sampling alone, to show that it is not enough).
fn steepest_feasible_vy_with(rows: &[[f64; 3]], arm: f64, slack: f64, faces: bool) -> f64 {
    // Work in q' = (vx, vy, ω·arm): rows become (a0, a1, a2/arm).
    let rows: Vec<[f64; 3]> = rows.iter().map(|a| [a[0], a[1], a[2] / arm]).collect();
    let rows: Vec<[f64; 3]> = rows.iter().filter_map(|a| unit(*a)).collect();
    let feasible = |q: &[f64; 3]| rows.iter().all(|a| dot(a, q) >= -slack);
    let mut best = f64::INFINITY;
    let mut try_q = |q: [f64; 3]| {
        if feasible(&q) {
            best = best.min(q[1]);
        }
    };
    // Faces of dimension 1: two contacts shut.
    for i in (0..rows.len()).filter(|_| faces) {
        for j in i + 1..rows.len() {
            if let Some(q) = unit(cross(&rows[i], &rows[j])) {
                try_q(q);
                try_q([-q[0], -q[1], -q[2]]);
            }
        }
    }
    // Faces of dimension 2: one contact shut; a dense circle in its plane.
    for a in rows.iter().filter(|_| faces) {
        let e1 = unit(cross(a, &[0.3, 0.5, 0.8])).or_else(|| unit(cross(a, &[1.0, 0.0, 0.0])));
        let e1 = e1.unwrap();
        let e2 = cross(a, &e1);
        for k in 0..3600 {
            let t = k as f64 * std::f64::consts::TAU / 3600.0;
            let (s, c) = t.sin_cos();
            try_q([
                c * e1[0] + s * e2[0],
                c * e1[1] + s * e2[1],
                c * e1[2] + s * e2[2],
            ]);
        }
    }
    // The interior: the whole sphere, on a Fibonacci lattice.
    let n = 20_000;
    for k in 0..n {
        let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
        let rho = (1.0 - z * z).sqrt();
        let phi = k as f64 * 2.399963229728653;
        try_q([rho * phi.cos(), z, rho * phi.sin()]);
    }
    best
}

/// Slack of the first-order feasibility test and depth of descent that counts: the method's
/// rest tolerance is 1e-7 of the weight, and directions that lower the COM by less than 1e-6
/// per unit speed count as a rest. Close to a minimum along a linkage the descent of a state
/// that is not at rest tends to zero, so this threshold catches wrong rows, signs or contact
/// sets and states well away from rest, not a rest missed by less than 1e-6.
const FARKAS_SLACK: f64 = 1e-9;
const DESCENT_THRESHOLD: f64 = -1e-6;

#[test]
fn the_farkas_check_catches_a_fragment_that_is_not_at_rest() {
    // A disc touching a single deposited disc 0.25 rad off the top: it can slide down.
    let (a, r) = (std::f64::consts::FRAC_PI_2 - 0.25, 2.0);
    let world = [(10.0 + r * a.cos(), 1.0 + r * a.sin(), 1.0)];
    let deposit = [Disc {
        x: 10.0,
        y: 1.0,
        r: 1.0,
    }];
    let (rows, supports, com) = brute_rows(&world, &deposit, 40.0);
    assert_eq!(rows.len(), 1);
    let vy = steepest_feasible_vy(&rows, 1.0, FARKAS_SLACK);
    assert!(vy < -0.2, "descent {vy}");
    assert!(!in_equilibrium(com, &supports, 0.0, EQUILIBRIUM_TOL));
    // A dimer on two discs whose normals both lean left (each deposited disc below and to
    // the right of its fragment disc, 60° and 70° down): no horizontal balance, and the
    // descent keeps both contacts shut (a face of dimension 1).
    let world = [(9.0, 5.0, 1.0), (12.0, 5.0, 1.0)];
    let dep: Vec<Disc> = world
        .iter()
        .zip([-60f64, -70.0])
        .map(|(&(x, y, _), a)| Disc {
            x: x + 2.0 * a.to_radians().cos(),
            y: y + 2.0 * a.to_radians().sin(),
            r: 1.0,
        })
        .collect();
    let (rows, supports, com) = brute_rows(&world, &dep, 40.0);
    assert_eq!(rows.len(), 2);
    assert!(steepest_feasible_vy(&rows, 1.0, FARKAS_SLACK) < -0.1);
    assert!(!in_equilibrium(com, &supports, 0.0, EQUILIBRIUM_TOL));
    // A disc held between two discs level with it (line of centres horizontal): it can only
    // slide straight down between them, a velocity on a face of measure zero (vx = 0). The
    // face search finds that descent; sampling the whole sphere alone misses it, which is
    // why the check tries every face.
    let world = [(10.0, 5.0, 1.0)];
    let dep = [
        Disc {
            x: 8.0,
            y: 5.0,
            r: 1.0,
        },
        Disc {
            x: 12.0,
            y: 5.0,
            r: 1.0,
        },
    ];
    let (rows, supports, com) = brute_rows(&world, &dep, 40.0);
    assert_eq!(rows.len(), 2);
    assert!(steepest_feasible_vy(&rows, 1.0, FARKAS_SLACK) < -0.99);
    assert!(steepest_feasible_vy_with(&rows, 1.0, FARKAS_SLACK, false) > -0.1);
    assert!(!in_equilibrium(com, &supports, 0.0, EQUILIBRIUM_TOL));
}

fn check_run(fields: &str) -> (usize, usize) {
    let scene = support::offlattice(fields);
    let mut sim = support::simulation(&scene);
    let width = scene.width;
    let (mut checked, mut contacts) = (0usize, 0usize);
    for g in 1..=scene.generations {
        let (stats, _) = sim.generation_observed(g, &mut |s| {
            assert_eq!(s.rest, Rest::Stable, "generation {g}: rest {:?}", s.rest);
            let all = s.deposit.discs();
            let below = &all[..all.len() - s.fragment.len()];
            let (rows, supports, com) = brute_rows(s.world, below, width);
            assert!(!rows.is_empty(), "a rest without contact");
            assert!(
                in_equilibrium(com, &supports, 0.0, EQUILIBRIUM_TOL),
                "generation {g}: not a frictionless equilibrium ({} contacts)",
                rows.len()
            );
            let arm = s
                .world
                .iter()
                .map(|&(x, y, _)| (x - com.0).hypot(y - com.1))
                .fold(1.0f64, f64::max);
            let vy = steepest_feasible_vy(&rows, arm, FARKAS_SLACK);
            assert!(
                vy >= DESCENT_THRESHOLD,
                "generation {g}: a frictionless motion lowers the COM (vy = {vy}, {} contacts)",
                rows.len()
            );
            checked += 1;
            contacts += rows.len();
        });
        assert_eq!(stats.rests.violations, 0);
        assert_eq!(stats.rests.frozen, 0);
        let (overlap, pair) = support::brute_max_overlap(sim.deposit.discs(), width);
        assert!(
            overlap < 1e-9,
            "generation {g}: overlap {overlap} at {pair:?}"
        );
    }
    (checked, contacts)
}

#[test]
fn every_rest_of_a_polydisperse_run_is_a_frictionless_equilibrium() {
    let (n, c) = check_run(
        "discs: 1500, width: 60.0, mesh: 10.0, generations: 3, seed: 5, settling: QuasiStatic",
    );
    assert!(n > 150, "{n} fragments checked");
    assert!(c >= n, "{c} contacts");
}

#[test]
fn every_rest_of_a_monodisperse_run_is_a_frictionless_equilibrium() {
    // Equal discs make exact ties and crystal-like pockets.
    check_run(
        "discs: 1200, radius: Fixed(1.0), width: 60.0, mesh: 20.0, generations: 3, seed: 8, settling: QuasiStatic",
    );
}

#[test]
fn random_fragments_on_random_heaps_come_to_rest_in_equilibrium() {
    // Irregular clusters dropped on an irregular heap (made by the default rule), each
    // settled on the same heap: a wider range of contact states than the runs give.
    let scene =
        support::offlattice("discs: 1500, width: 50.0, mesh: 10.0, generations: 1, seed: 2");
    let sim = support::simulation(&scene);
    let heap = &sim.deposit;
    let mut rng = Rng::new(44, 0);
    let mut qs = QuasiStatic::new(scene.max_pivot_steps);
    for _ in 0..200 {
        // A random walk of touching discs.
        let n = 1 + (rng.uniform() * 12.0) as usize;
        let mut discs = vec![(0.0, 0.0, 0.9 + 0.2 * rng.uniform())];
        while discs.len() < n {
            let k = (rng.uniform() * discs.len() as f64) as usize;
            let (x, y, r) = discs[k];
            let r2 = 0.9 + 0.2 * rng.uniform();
            let a = rng.uniform() * std::f64::consts::TAU;
            let c = (x + (r + r2) * a.cos(), y + (r + r2) * a.sin());
            if discs
                .iter()
                .all(|&(u, v, s)| (u - c.0).hypot(v - c.1) >= s + r2 - 1e-12)
            {
                discs.push((c.0, c.1, r2));
            }
        }
        let frag = Fragment::from_world(discs);
        let release = Release {
            x: rng.uniform() * 50.0,
            angle: rng.uniform() * std::f64::consts::TAU,
        };
        let out = qs.settle(&frag, release, heap);
        assert_eq!(out.rest, Rest::Stable);
        assert_eq!(out.steps.violations, 0);
        let (rows, supports, com) = brute_rows(qs.world(), heap.discs(), 50.0);
        assert!(in_equilibrium(com, &supports, 0.0, EQUILIBRIUM_TOL));
        let arm = qs
            .world()
            .iter()
            .map(|&(x, y, _)| (x - com.0).hypot(y - com.1))
            .fold(1.0f64, f64::max);
        assert!(steepest_feasible_vy(&rows, arm, FARKAS_SLACK) >= DESCENT_THRESHOLD);
    }
}

#[test]
fn quasi_static_run_is_the_same_with_1_and_2_threads() {
    let scene = "OffLattice(discs: 2000, width: 50.0, mesh: 10.0, generations: 3, seed: 17, settling: QuasiStatic, output: (snapshot_every: 1))";
    assert_eq!(
        support::run_with_threads(scene, 1, "packing_0003.csv"),
        support::run_with_threads(scene, 2, "packing_0003.csv")
    );
}
