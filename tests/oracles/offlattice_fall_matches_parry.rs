//! The fall of step 2 of the settling rule (closed form: min over the fragment's discs of
//! `Deposit::fall_distance`) gives the same distance as parry2d-f64's linear shape cast of
//! the fragment's `Compound` of balls against the deposit (a `Compound` of balls holding
//! every disc and its periodic images x ± W) and the floor (a `HalfSpace`): a hand-written
//! replacement for parry's cast must agree with it.

use crate::support;

use crumble::core::rng::Rng;
use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::kinematic::Settler;
use crumble::offlattice::settle::{settle_into, Fragment, Release};
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query::{cast_shapes, ShapeCastOptions};
use parry2d_f64::shape::{Compound, HalfSpace, SharedShape};
use std::f64::consts::TAU;

const OPTIONS: ShapeCastOptions = ShapeCastOptions {
    max_time_of_impact: 1e6,
    target_distance: 0.0,
    stop_at_penetration: false,
    compute_impact_geometry_on_penetration: true,
};

/// A random connected fragment of `n` discs: each new disc touches a random earlier one.
fn random_fragment(rng: &mut Rng, n: usize, rmin: f64, rmax: f64) -> Fragment {
    let mut discs: Vec<(f64, f64, f64)> = vec![(0.0, 0.0, rmin + (rmax - rmin) * rng.uniform())];
    while discs.len() < n {
        let r = rmin + (rmax - rmin) * rng.uniform();
        let k = rng.below(discs.len() as u64) as usize;
        let a = rng.uniform() * TAU;
        let (x, y) = (
            discs[k].0 + (discs[k].2 + r) * a.cos(),
            discs[k].1 + (discs[k].2 + r) * a.sin(),
        );
        if discs
            .iter()
            .all(|d| ((d.0 - x).powi(2) + (d.1 - y).powi(2)).sqrt() > d.2 + r - 1e-9)
        {
            discs.push((x, y, r));
        }
    }
    Fragment::from_world(discs)
}

fn sedimented(rng: &mut Rng, w: f64, n: usize, rmin: f64, rmax: f64) -> Deposit {
    let mut dep = Deposit::new(w, rmax);
    let mut settler = Settler::new(1000);
    for _ in 0..n {
        let r = rmin + (rmax - rmin) * rng.uniform();
        let frag = Fragment {
            discs: vec![(0.0, 0.0, r)],
        };
        let x = rng.uniform() * w;
        settle_into(&mut settler, &frag, Release { x, angle: 0.0 }, &mut dep);
    }
    dep
}

/// The deposit as one parry compound, with the images x − W and x + W of every disc.
fn deposit_compound(dep: &Deposit) -> Compound {
    let w = dep.width();
    let mut balls = Vec::new();
    for d in dep.discs() {
        for shift in [-w, 0.0, w] {
            balls.push((Pose::translation(d.x + shift, d.y), SharedShape::ball(d.r)));
        }
    }
    Compound::new(balls)
}

/// parry's fall distance of the discs `world` (a rigid compound moving straight down).
fn parry_fall(world: &[(f64, f64, f64)], deposit: &Compound) -> f64 {
    let (cx, cy) = support::com(world);
    let frag = Compound::new(
        world
            .iter()
            .map(|&(x, y, r)| (Pose::translation(x - cx, y - cy), SharedShape::ball(r)))
            .collect(),
    );
    let pose = Pose::translation(cx, cy);
    let down = Vector::new(0.0, -1.0);
    let still = Vector::new(0.0, 0.0);
    let floor = HalfSpace::new(Vector::new(0.0, 1.0));
    let on_deposit = cast_shapes(&pose, down, &frag, &Pose::IDENTITY, still, deposit, OPTIONS)
        .expect("compound-compound cast is supported")
        .map(|h| h.time_of_impact);
    let on_floor = cast_shapes(&pose, down, &frag, &Pose::IDENTITY, still, &floor, OPTIONS)
        .expect("compound-halfspace cast is supported")
        .map(|h| h.time_of_impact)
        .expect("a falling fragment always reaches the floor");
    on_deposit.map_or(on_floor, |t| t.min(on_floor))
}

fn closed_fall(world: &[(f64, f64, f64)], dep: &Deposit) -> f64 {
    world
        .iter()
        .map(|&(x, y, r)| dep.fall_distance(x, y, r))
        .fold(f64::INFINITY, f64::min)
}

fn place(frag: &Fragment, x: f64, y: f64, angle: f64) -> Vec<(f64, f64, f64)> {
    let (s, c) = angle.sin_cos();
    frag.discs
        .iter()
        .map(|&(dx, dy, r)| (x + c * dx - s * dy, y + s * dx + c * dy, r))
        .collect()
}

#[test]
fn fall_of_random_fragments_from_above_equals_parry_shape_cast() {
    let mut rng = Rng::new(21, 1);
    let (w, rmin, rmax) = (40.0, 0.8, 1.2);
    let dep = sedimented(&mut rng, w, 500, rmin, rmax);
    let compound = deposit_compound(&dep);
    let mut worst = 0.0f64;
    let mut on_floor = 0;
    for k in 0..200 {
        let n = 1 + rng.below(10) as usize;
        let frag = random_fragment(&mut rng, n, rmin, rmax);
        let (x, angle) = (rng.uniform() * w, rng.uniform() * TAU);
        let lowest = place(&frag, x, 0.0, angle)
            .iter()
            .map(|d| d.1 - d.2)
            .fold(f64::INFINITY, f64::min);
        let world = place(
            &frag,
            x,
            dep.top() + 1.0 + 3.0 * rng.uniform() - lowest,
            angle,
        );
        let ours = closed_fall(&world, &dep);
        let theirs = parry_fall(&world, &compound);
        worst = worst.max((ours - theirs).abs());
        assert!(
            (ours - theirs).abs() < 1e-9,
            "drop {k}: {n} discs at x {x}, angle {angle}: closed form {ours}, parry {theirs}"
        );
        let floor = world
            .iter()
            .map(|d| d.1 - d.2)
            .fold(f64::INFINITY, f64::min);
        if (ours - floor).abs() < 1e-9 {
            on_floor += 1;
        }
    }
    // The deposit covers the floor: every drop lands on discs.
    assert_eq!(on_floor, 0);
    eprintln!("largest difference from parry: {worst:e}");
}

#[test]
fn fall_from_inside_the_deposit_and_onto_the_floor_equals_parry_shape_cast() {
    // Released inside the deposit's height range (as after a roll-off) over a sparse
    // deposit, so that some fragments fall between discs down to the floor.
    let mut rng = Rng::new(22, 1);
    let (w, rmin, rmax) = (30.0, 0.8, 1.2);
    let mut dep = Deposit::new(w, rmax);
    let mut placed: Vec<(f64, f64, f64)> = Vec::new();
    while placed.len() < 10 {
        let r = rmin + (rmax - rmin) * rng.uniform();
        let (x, y) = (rng.uniform() * w, r + 12.0 * rng.uniform());
        if placed.iter().all(|&(px, py, pr)| {
            let dx = support::periodic_dx(x, px, w);
            (dx * dx + (y - py).powi(2)).sqrt() > r + pr
        }) {
            placed.push((x, y, r));
            dep.insert(x, y, r);
        }
    }
    let compound = deposit_compound(&dep);
    let (mut done, mut floor_hits) = (0, 0);
    while done < 200 {
        let n = 1 + rng.below(4) as usize;
        let frag = random_fragment(&mut rng, n, rmin, rmax);
        let (x, angle) = (rng.uniform() * w, rng.uniform() * TAU);
        let world = place(&frag, x, 2.0 + 14.0 * rng.uniform(), angle);
        let clear = world.iter().all(|&(fx, fy, fr)| {
            fy - fr > 1e-6
                && placed.iter().all(|&(px, py, pr)| {
                    let dx = support::periodic_dx(fx, px, w);
                    (dx * dx + (fy - py).powi(2)).sqrt() > fr + pr + 1e-6
                })
        });
        if !clear {
            continue;
        }
        done += 1;
        let ours = closed_fall(&world, &dep);
        let theirs = parry_fall(&world, &compound);
        assert!(
            (ours - theirs).abs() < 1e-9,
            "drop {done}: {world:?}: closed form {ours}, parry {theirs}"
        );
        let floor = world
            .iter()
            .map(|d| d.1 - d.2)
            .fold(f64::INFINITY, f64::min);
        if (ours - floor).abs() < 1e-12 {
            floor_hits += 1;
        }
    }
    assert!(
        floor_hits >= 10 && floor_hits < 190,
        "{floor_hits} of 200 reached the floor"
    );
}
