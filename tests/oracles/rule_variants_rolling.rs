//! The rolling-without-slipping variant (`settling: Rolling`, `src/offlattice/settle/rolling.rs`):
//!
//! - kinematics, against what rolling without slipping means and not against the code's
//!   formula: along the path the material point of the rolling disc at the contact has zero
//!   velocity (finite differences), the rolling disc keeps touching its support, and the
//!   body turns by (r_i + r_j)/r_i times the angle swept about the support (equal arcs
//!   rolled off both discs); on the floor the body turns by dx / r_i;
//! - the windowed roll sweep (Lipschitz branch-and-bound + bisection) against a brute-force
//!   march over every deposited disc (linear scan, nearest image) on real packings;
//! - a single disc rolls to the same rest as the default rule's pivot (for one disc the
//!   pivot about the support's centre and rolling move its centre alike): two independent
//!   contact solvers, one answer;
//! - no overlaps and no violations in small runs (poly- and monodisperse), and the same
//!   run directory with 1 and 2 threads.

use crate::support;

use crumble::core::rng::Rng;
use crumble::core::tolerances::CONTACT_TOL;
use crumble::offlattice::contact::roll_path::RollPath;
use crumble::offlattice::model::deposit::{Deposit, Disc};
use crumble::offlattice::settle::kinematic::Settler;
use crumble::offlattice::settle::rolling::{roll_sweep, Roller};
use crumble::offlattice::settle::{Contact, Fragment, Release, SettlingMethod};

/// Finite-difference step for velocities (radians).
const FD: f64 = 1e-6;

#[test]
fn rolling_on_a_disc_does_not_slip_and_turns_by_the_radius_ratio() {
    let mut rng = Rng::new(3, 0);
    for _ in 0..50 {
        let ri = 0.5 + rng.uniform();
        let rj = 0.5 + rng.uniform();
        let q = (10.0 * rng.uniform(), 10.0 * rng.uniform());
        let a0 = std::f64::consts::PI * rng.uniform();
        let ci = (q.0 + (ri + rj) * a0.cos(), q.1 + (ri + rj) * a0.sin());
        let sense = if rng.uniform() < 0.5 { 1.0 } else { -1.0 };
        let path = RollPath {
            support: Some((q.0, q.1, rj)),
            ci,
            ri,
            sense,
        };
        // A material point on the rim of disc i, and one elsewhere in the body.
        let rim0 = (ci.0 + ri * 0.3f64.cos(), ci.1 + ri * 0.3f64.sin());
        for k in 0..20 {
            let t = 0.15 * k as f64;
            let c = path.point(ci, t);
            // Keeps touching: |c_i − Q| = r_i + r_j.
            let d = (c.0 - q.0).hypot(c.1 - q.1);
            assert!((d - ri - rj).abs() < 1e-12, "centre distance {d}");
            // Swept angle of the centre about Q: sense·t.
            let swept = (c.1 - q.1).atan2(c.0 - q.0) - a0;
            let swept = (swept - sense * t + std::f64::consts::PI)
                .rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            assert!(swept.abs() < 1e-12);
            // Body turn from a rim point's direction about the centre.
            let p = path.point(rim0, t);
            let turn = (p.1 - c.1).atan2(p.0 - c.0) - 0.3;
            let expect = sense * (ri + rj) / ri * t;
            let dt = (turn - expect + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            assert!(dt.abs() < 1e-9, "turn {turn} expected {expect}");
            // No slip: the material point at the contact has zero velocity. Find the body
            // point that is at the contact at t (carry the contact point back to θ = 0 by
            // the inverse transform), then difference its position in θ.
            let cp = path.contact_point(t);
            let ((cx, cy), (s, co)) = path.at(t);
            let (ux, uy) = (cp.0 - cx, cp.1 - cy);
            let body0 = (ci.0 + co * ux + s * uy, ci.1 - s * ux + co * uy);
            let p1 = path.point(body0, t + FD);
            let p0 = path.point(body0, t - FD);
            let v = ((p1.0 - p0.0) / (2.0 * FD), (p1.1 - p0.1) / (2.0 * FD));
            assert!(v.0.hypot(v.1) < 1e-6, "contact point slips at {v:?}");
            // Equal arcs: a point that is not the contact point does move.
            let pc1 = path.point(ci, t + FD);
            let pc0 = path.point(ci, t - FD);
            let vc = ((pc1.0 - pc0.0) / (2.0 * FD)).hypot((pc1.1 - pc0.1) / (2.0 * FD));
            assert!((vc - (ri + rj)).abs() < 1e-5, "centre speed {vc}");
        }
    }
}

#[test]
fn rolling_on_the_floor_turns_by_dx_over_r() {
    let ri = 1.3;
    let ci = (2.0, ri);
    for sense in [1.0, -1.0] {
        let path = RollPath {
            support: None,
            ci,
            ri,
            sense,
        };
        for k in 0..10 {
            let t = 0.4 * k as f64;
            let c = path.point(ci, t);
            assert!((c.1 - ri).abs() < 1e-15);
            let dx = c.0 - ci.0;
            // Clockwise (sense −1) rolls to +x: turn = −dx / r_i.
            let top = path.point((ci.0, ci.1 + ri), t);
            let turn = (top.1 - c.1).atan2(top.0 - c.0) - std::f64::consts::FRAC_PI_2;
            let d = (turn + dx / ri + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            assert!(d.abs() < 1e-12, "turn {turn}, dx {dx}");
        }
    }
}

/// Smallest gap of the fragment discs `world` carried to θ along `path`, against the floor
/// and `discs` (nearest images), skipping the rolling disc against its support.
fn min_gap(
    path: &RollPath,
    world: &[(f64, f64, f64)],
    discs: &[Disc],
    c: &Contact,
    support: Option<usize>,
    t: f64,
) -> f64 {
    let mut g = f64::INFINITY;
    for (k, &(x, y, r)) in world.iter().enumerate() {
        let p = path.point((x, y), t);
        if !(c.with.is_none() && k == c.disc) {
            g = g.min(p.1 - r);
        }
        for (j, d) in discs.iter().enumerate() {
            if k == c.disc && Some(j) == support {
                continue;
            }
            g = g.min((p.0 - d.x).hypot(p.1 - d.y) - r - d.r);
        }
    }
    g
}

const GAP_TOL: f64 = 1e-9;
const LIMIT: f64 = 2.0;

#[test]
fn roll_sweep_equals_a_brute_force_march_on_real_packings() {
    let mut rng = Rng::new(99, 0);
    let (mut rolls, mut contacts, mut blocked, mut grazes) = (0, 0, 0, 0);
    for (radius, seed) in [
        ("Gaussian(mean: 1.0, relative_sd: 0.1, truncate_sd: 2.0)", 5),
        ("Fixed(1.0)", 6),
    ] {
        let scene = support::offlattice(&format!(
            "discs: 1200, width: 50.0, mesh: 10.0, generations: 2, seed: {seed}, radius: {radius}, settling: Rolling"
        ));
        let mut sim = support::simulation(&scene);
        let mut configs = Vec::new();
        for g in 1..=2 {
            sim.generation_observed(g, &mut |s| {
                if configs.len() < 40 && rng.uniform() < 0.5 {
                    let n = s.deposit.len() - s.fragment.len();
                    let mut dep = Deposit::new(scene.width, s.deposit.rmax());
                    for d in &s.deposit.discs()[..n] {
                        dep.insert(d.x, d.y, d.r);
                    }
                    configs.push((s.world.to_vec(), s.contacts.to_vec(), dep));
                }
            });
        }
        for (world, cs, dep) in configs {
            let w = dep.width();
            for c in &cs {
                let me = world[c.disc];
                let (support, sup) = match c.with {
                    Some((j, x, y)) => (Some((x, y, dep.discs()[j as usize].r)), Some(j as usize)),
                    None => (None, None),
                };
                // Every deposited disc at its image nearest the rolling disc.
                let discs: Vec<Disc> = dep
                    .discs()
                    .iter()
                    .map(|d| Disc {
                        x: me.0 + support::periodic_dx(d.x, me.0, w),
                        ..*d
                    })
                    .collect();
                for sense in [1.0, -1.0] {
                    let path = RollPath {
                        support,
                        ci: (me.0, me.1),
                        ri: me.2,
                        sense,
                    };
                    if min_gap(&path, &world, &discs, c, sup, 0.0) < -GAP_TOL {
                        continue;
                    }
                    rolls += 1;
                    let t = roll_sweep(&path, &world, c, LIMIT, &dep);
                    // March: step moving the fastest disc by at most 0.01.
                    let lmax = world
                        .iter()
                        .map(|&(x, y, _)| path.speed_bound((x, y)))
                        .fold(0.0, f64::max);
                    let step = 0.01 / lmax;
                    let overlaps = |t: f64| min_gap(&path, &world, &discs, c, sup, t) < -GAP_TOL;
                    let mut brute = None;
                    let mut a = 0.0;
                    while a < LIMIT {
                        let b = (a + step).min(LIMIT);
                        if overlaps(b) {
                            let (mut lo, mut hi) = (a, b);
                            for _ in 0..80 {
                                let m = 0.5 * (lo + hi);
                                if overlaps(m) {
                                    hi = m
                                } else {
                                    lo = m
                                }
                            }
                            brute = Some(hi);
                            break;
                        }
                        a = b;
                    }
                    match brute {
                        Some(tb) => {
                            assert!(
                                t <= tb + 1e-9,
                                "sweep {t} misses the march's contact at {tb}"
                            );
                            if t == 0.0 {
                                blocked += 1;
                            } else {
                                contacts += 1;
                                let g = min_gap(&path, &world, &discs, c, sup, t);
                                assert!(g.abs() < GAP_TOL, "gap {g:e} at the sweep's contact {t}");
                                if tb - t > 1e-8 {
                                    grazes += 1;
                                }
                            }
                        }
                        None => {
                            if t <= LIMIT {
                                // A contact the march stepped over (graze): real, nothing overlaps.
                                let g = min_gap(&path, &world, &discs, c, sup, t);
                                assert!(
                                    g > -GAP_TOL && (t == 0.0 || g < GAP_TOL),
                                    "gap {g:e} at {t}"
                                );
                                grazes += 1;
                            }
                        }
                    }
                }
            }
        }
    }
    println!("rolls {rolls}, contacts {contacts}, blocked at once {blocked}, grazes {grazes}");
    assert!(
        rolls > 100 && contacts > 20 && blocked > 5,
        "too few cases: {rolls} {contacts} {blocked}"
    );
}

#[test]
fn a_single_disc_rolls_to_where_the_default_rule_pivots_it() {
    // A deposit from a small default run; single discs released above it.
    let scene =
        support::offlattice("discs: 2000, width: 50.0, mesh: 10.0, generations: 1, seed: 8");
    let mut sim = support::simulation(&scene);
    sim.generation(1);
    let mut rng = Rng::new(12, 0);
    let mut roller = Roller::new(10_000);
    let mut settler = Settler::new(10_000);
    for _ in 0..300 {
        let frag = Fragment {
            discs: vec![(0.0, 0.0, 0.8 + 0.4 * rng.uniform())],
        };
        let rel = Release {
            x: 50.0 * rng.uniform(),
            angle: 0.0,
        };
        let a = roller.settle(&frag, rel, &sim.deposit);
        let b = settler.settle(&frag, rel, &sim.deposit);
        let (pa, pb) = (roller.world()[0], settler.world()[0]);
        assert!(
            (pa.0 - pb.0).abs() < 1e-9 && (pa.1 - pb.1).abs() < 1e-9,
            "{pa:?} vs {pb:?}"
        );
        assert_eq!(a.rest, b.rest);
        assert_eq!(a.steps.pivots, b.steps.pivots);
    }
}

fn no_overlaps(fields: &str) {
    let scene = support::offlattice(fields);
    let mut sim = support::simulation(&scene);
    for g in 1..=scene.generations {
        let (st, _) = sim.generation(g);
        assert_eq!(st.rests.violations, 0, "generation {g}");
        let (ov, pair) = support::brute_max_overlap(sim.deposit.discs(), scene.width);
        assert!(ov <= CONTACT_TOL, "generation {g}: overlap {ov:e} {pair:?}");
        for d in sim.deposit.discs() {
            assert!(d.y >= d.r - CONTACT_TOL && (0.0..scene.width).contains(&d.x));
        }
    }
}

#[test]
fn rolling_runs_never_overlap() {
    no_overlaps(
        "discs: 5000, width: 100.0, mesh: 10.0, generations: 8, seed: 3, settling: Rolling",
    );
    no_overlaps("discs: 4000, radius: Fixed(1.0), width: 80.0, mesh: 20.0, generations: 6, seed: 4, settling: Rolling");
}

#[test]
fn rolling_run_is_the_same_with_1_and_2_threads() {
    let scene = "OffLattice(discs: 2000, width: 50.0, mesh: 10.0, generations: 3, seed: 17, settling: Rolling, output: (snapshot_every: 1))";
    assert_eq!(
        support::run_with_threads(scene, 1, "packing_0003.csv"),
        support::run_with_threads(scene, 2, "packing_0003.csv")
    );
}
