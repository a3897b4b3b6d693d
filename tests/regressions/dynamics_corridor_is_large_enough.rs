//! The dynamics method models only the deposit's discs in a corridor around the fall column
//! (plus margin, grown when the body nears its edges), and that corridor is large enough: a
//! fragment's outcome does not depend on its size.
//!
//! Pins: what could break: a fragment meeting a disc that is not modelled.
//!
//! Limit it guards: settling every fragment of a generation with the corridor three times
//! as wide and deep gives the same final poses (to 1e-6 radii) for at least 95 % of the
//! fragments; the rest (rigid-body dynamics is chaotic: another collider set changes
//! rapier's pair order, hence rounding) is printed. And the corridor covers every contact:
//! no fragment ends overlapping a deposited disc.

use crate::support;

use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::model::fragments;
use crumble::offlattice::settle::count_violations;
use crumble::offlattice::settle::dynamics::Dynamics;
use crumble::offlattice::settle::dynamics::DynamicsParams;
use crumble::offlattice::settle::{Fragment, Release, SettlingMethod};

#[test]
fn a_larger_corridor_changes_nothing() {
    let scene = support::offlattice("discs: 800, width: 40.0, mesh: 10.0, generations: 1, seed: 6");
    let sim = support::simulation(&scene);
    let cut = fragments::cut(&sim.deposit, scene.mesh, sim.bond_gap);
    let p = DynamicsParams::DEFAULT;
    let mut small = Dynamics::new(p.clone());
    let mut large = Dynamics::new(p.clone());
    large.corridor_scale = 3.0;
    // A world per fragment (a world kept between fragments holds every disc modelled for
    // earlier ones): here only the corridor's size may differ.
    small.speedups.reuse = false;
    large.speedups.reuse = false;
    let mut rng = crumble::core::rng::Rng::new(6, 1);
    let mut dep = Deposit::new(scene.width, sim.rmax);
    let (mut same, mut n, mut worst) = (0, 0, 0.0f64);
    let mut modelled = (0usize, 0usize);
    for discs in &cut.fragments {
        let frag = Fragment::from_world(discs.iter().copied());
        let angle = rng.uniform() * std::f64::consts::TAU;
        let x = rng.uniform() * scene.width;
        let a = small.settle(&frag, Release { x, angle }, &dep);
        modelled.0 += small.last.modelled;
        assert!(!(count_violations(small.world(), &dep, p.contact_tol) > 0));
        let b = large.settle(&frag, Release { x, angle }, &dep);
        modelled.1 += large.last.modelled;
        let d = ((a.pose.x - b.pose.x).powi(2) + (a.pose.y - b.pose.y).powi(2)).sqrt();
        worst = worst.max(d);
        same += (d < 1e-6) as u32;
        n += 1;
        for &(x, y, r) in small.world() {
            dep.insert(x, y, r);
        }
    }
    eprintln!(
        "{same} of {n} fragments at the same pose (largest difference {worst:.3e}); colliders modelled per fragment {:.1} vs {:.1}",
        modelled.0 as f64 / n as f64,
        modelled.1 as f64 / n as f64
    );
    assert!(
        modelled.1 > modelled.0,
        "the larger corridor models more discs"
    );
    assert!(same as f64 >= 0.95 * n as f64, "{same} of {n}");
}
