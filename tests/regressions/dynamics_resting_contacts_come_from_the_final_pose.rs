//! The dynamics method's resting contacts are those of the final pose, not of rapier's
//! contact manifolds.
//!
//! Pins: after a rapier body falls asleep its contact manifolds can be stale (contact
//! recycling keeps points up to 0.05 radii away, or leaves an empty list), so contacts read
//! from the narrow phase are not the resting contacts of the final pose.
//!
//! Limit it guards: the dynamics method's contacts are computed from the final pose
//! geometrically, and equal, pair for pair, a brute-force search over every deposited disc
//! (nearest periodic image, no grid) with the method's contact tolerance. How often the
//! manifold count differs is printed (a measurement, not asserted).

use crate::support;

use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::model::fragments;
use crumble::offlattice::settle::dynamics::Dynamics;
use crumble::offlattice::settle::dynamics::DynamicsParams;
use crumble::offlattice::settle::{Fragment, Release, SettlingMethod};

fn brute(world: &[(f64, f64, f64)], dep: &Deposit, tol: f64) -> Vec<(usize, Option<u32>)> {
    let w = dep.width();
    let mut out = Vec::new();
    for (i, &(x, y, r)) in world.iter().enumerate() {
        if y - r < tol {
            out.push((i, None));
        }
        for (j, d) in dep.discs().iter().enumerate() {
            let dx = support::periodic_dx(x, d.x, w);
            let dist = (dx * dx + (d.y - y).powi(2)).sqrt();
            if dist - (r + d.r) < tol {
                out.push((i, Some(j as u32)));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn resting_contacts_come_from_the_final_pose_not_the_manifolds() {
    let scene = support::offlattice("discs: 800, width: 40.0, mesh: 10.0, generations: 1, seed: 4");
    let sim = support::simulation(&scene);
    let cut = fragments::cut(&sim.deposit, scene.mesh, sim.bond_gap);
    let p = DynamicsParams::DEFAULT;
    let tol = p.contact_tol;
    let mut m = Dynamics::new(p);
    let mut rng = crumble::core::rng::Rng::new(4, 1);
    let mut dep = Deposit::new(scene.width, sim.rmax);
    let (mut checked, mut manifold_differs) = (0, 0);
    for discs in &cut.fragments {
        let frag = Fragment::from_world(discs.iter().copied());
        let angle = rng.uniform() * std::f64::consts::TAU;
        let x = rng.uniform() * scene.width;
        m.settle(&frag, Release { x, angle }, &dep);
        let mut ours: Vec<(usize, Option<u32>)> = m
            .contacts()
            .iter()
            .map(|c| (c.disc, c.with.map(|w| w.0)))
            .collect();
        ours.sort();
        assert_eq!(ours, brute(m.world(), &dep, tol), "fragment {checked}");
        assert!(!ours.is_empty(), "a settled fragment touches something");
        manifold_differs += (m.last.manifold_contacts != ours.len()) as u32;
        checked += 1;
        for &(x, y, r) in m.world() {
            dep.insert(x, y, r);
        }
    }
    eprintln!(
        "{checked} fragments: rapier's manifold point count (dist < {tol}) differs from the geometric contact count for {manifold_differs}"
    );
    assert!(checked > 20);
}
