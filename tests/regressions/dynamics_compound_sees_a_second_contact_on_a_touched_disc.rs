//! A fragment that is one compound collider sees a second ball of its own nearing a
//! deposited disc another of its balls already touches, and never sinks into it by more
//! than `contact_tol`: the world caps rapier's contact recycle distance at the prediction
//! distance for a compound.
//!
//! Pins: rapier's contact recycling covers the whole compound against a deposited disc at
//! once: while one ball of the fragment touches the disc, rapier keeps reusing the pair's
//! contacts until the relative pose drifts by its recycle distance (0.05 radii by default),
//! so another ball of the same fragment could approach that disc unseen and sink into it
//! (with a ball collider per disc, that second pair has no contact yet and rapier caps its
//! recycle window at the prediction distance, 0.02). Found by a review of the compound
//! collider.
//!
//! The case, hand-made: a dimer of unit discs A and B lies across a unit disc D of the
//! deposit, A touching D, B a small gap above it, tilted so that its weight turns it about
//! A's contact onto D: it ends in the notch, both balls on D (a V pocket: at rest). Every
//! step, the gap of each ball to D (closed form: distance of centres − 2, from the body's
//! pose) must stay above −[`MAX_SINK`], for the compound body and for the ball-per-disc body.

use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::dynamics::world::World;
use crumble::offlattice::settle::dynamics::DynamicsParams;

/// Deepest sinking of a ball into D allowed during the motion (radii): in this case the
/// ball-per-disc body sinks at most ~1e-4 (rapier's soft contacts); ten times that. With the
/// recycle distance uncapped the compound's B sank 4e-3 at a tilt of 0.012.
const MAX_SINK: f64 = 1e-3;

/// The deposited disc D (centre, radius 1), resting on the floor.
const D: (f64, f64) = (20.0, 1.0);

/// Steps: the dimer turns onto D and comes to rest well within them.
const STEPS: usize = 600;

/// Body-frame discs of the dimer (COM at the origin, between the two balls).
const DIMER: [(f64, f64, f64); 2] = [(-1.0, 0.0, 1.0), (1.0, 0.0, 1.0)];

/// The start pose: tilted by `tilt` (B higher), lifted so A touches D exactly.
fn start(tilt: f64) -> (f64, f64, f64) {
    let (c, s) = (tilt.cos(), tilt.sin());
    // A = COM + (−c, −s); choose COM = (D.x, y) with |A − D| = 2.
    let ax = D.0 - c;
    let dy = (4.0 - (ax - D.0).powi(2)).sqrt();
    (D.0, D.1 + dy + s, tilt)
}

/// The gaps of A and B to D along the motion: (smallest of A, smallest of B, final of A,
/// final of B).
fn gaps(compound: bool, tilt: f64) -> (f64, f64, f64, f64) {
    let mut dep = Deposit::new(40.0, 1.0);
    dep.insert(D.0, D.1, 1.0);
    let mut w = World::new(&dep, &DynamicsParams::DEFAULT, 1.0);
    w.begin(&DIMER, start(tilt), 0.0, false, compound, &dep);
    let gap = |w: &World, k: usize| {
        let b = w.body();
        let (t, a) = (b.translation(), b.rotation().angle());
        let (x, y, r) = DIMER[k];
        let (c, s) = (a.cos(), a.sin());
        let (px, py) = (t.x + c * x - s * y, t.y + s * x + c * y);
        ((px - D.0).powi(2) + (py - D.1).powi(2)).sqrt() - (r + 1.0)
    };
    let (mut min_a, mut min_b) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..STEPS {
        w.physics.step();
        min_a = min_a.min(gap(&w, 0));
        min_b = min_b.min(gap(&w, 1));
    }
    (min_a, min_b, gap(&w, 0), gap(&w, 1))
}

#[test]
fn a_dimer_turning_into_the_notch_of_a_disc_it_touches_never_sinks_into_it() {
    // Tilts whose B gap starts beyond the prediction distance (0.02) and within the
    // default recycle distance (0.05), where an unseen approach is possible.
    for tilt in [0.011, 0.012, 0.013, 0.014, 0.016, 0.02, 0.03] {
        for compound in [true, false] {
            let (a, b, fa, fb) = gaps(compound, tilt);
            eprintln!(
                "tilt {tilt}, compound {compound}: smallest gap A {a:.5}, B {b:.5}; final A {fa:.5}, B {fb:.5}"
            );
            assert!(
                a > -MAX_SINK && b > -MAX_SINK,
                "tilt {tilt}, compound {compound}: a ball sank into D (A {a}, B {b})"
            );
            // The hand-worked rest: both balls on D (the notch).
            assert!(
                fa.abs() < MAX_SINK && fb.abs() < MAX_SINK,
                "tilt {tilt}, compound {compound}: not resting in the notch (A {fa}, B {fb})"
            );
        }
    }
}
