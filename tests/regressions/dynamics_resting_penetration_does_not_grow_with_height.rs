//! The resting penetration of rigid-body dynamics does not grow with the height of the
//! deposit.
//!
//! Pins: the suspected failure: resting penetration growing with the height of the deposit
//! (f32 resolution, or a pile's weight pressing down).
//!
//! Measured and bounded: crumble uses the f64 rapier, and the deposit is fixed (each
//! fragment settles alone on fixed colliders: no weight of a pile is carried), so the
//! resting penetrations of discs settling on a layer at height 1 and at height 10^4 radii
//! have the same distribution. The limit guarded: the largest penetration at 10^4 radii
//! is below 1e-3 radii (20 × under the default contact tolerance; measured 1.4e-4 at both
//! heights, median 3.7e-6, with 240 Hz contacts; 2.9e-3 with rapier's 60 Hz) and within a factor 2
//! (+1e-5) of the one at the floor.

use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::dynamics::Dynamics;
use crumble::offlattice::settle::dynamics::DynamicsParams;
use crumble::offlattice::settle::{settle_into, Fragment, Release, SettlingMethod};

/// Sediment 120 single discs onto a row of equal discs centred at height `base`; the
/// largest and the median penetration of their contacts.
fn penetrations(base: f64) -> (f64, f64) {
    let width = 40.0;
    let mut dep = Deposit::new(width, 1.1);
    for k in 0..20 {
        dep.insert(1.0 + 2.0 * k as f64, base, 1.0);
    }
    let mut m = Dynamics::new(DynamicsParams::DEFAULT);
    let mut rng = crumble::core::rng::Rng::new(9, 0);
    let mut pen = Vec::new();
    for _ in 0..120 {
        let r = 0.9 + 0.2 * rng.uniform();
        let frag = Fragment {
            discs: vec![(0.0, 0.0, r)],
        };
        let x = rng.uniform() * width;
        let before = dep.clone_discs();
        settle_into(&mut m, &frag, Release { x, angle: 0.0 }, &mut dep);
        let (x, y, r) = m.world()[0];
        for c in m.contacts() {
            if let Some((j, xj, yj)) = c.with {
                let rj = before[j as usize];
                pen.push(r + rj - ((xj - x).powi(2) + (yj - y).powi(2)).sqrt());
            }
        }
    }
    pen.sort_by(f64::total_cmp);
    (*pen.last().unwrap(), pen[pen.len() / 2])
}

trait Radii {
    fn clone_discs(&self) -> Vec<f64>;
}
impl Radii for Deposit {
    fn clone_discs(&self) -> Vec<f64> {
        self.discs().iter().map(|d| d.r).collect()
    }
}

#[test]
fn resting_penetration_does_not_grow_with_height() {
    let (max_low, med_low) = penetrations(1.0);
    let (max_high, med_high) = penetrations(1.0e4);
    eprintln!("max penetration: {max_low:.3e} at the floor, {max_high:.3e} at 1e4 radii; median {med_low:.3e}, {med_high:.3e}");
    assert!(max_high < 1e-3, "{max_high}");
    assert!(max_high <= 2.0 * max_low + 1e-5, "{max_high} vs {max_low}");
    assert!(
        med_high.abs() <= 2.0 * med_low.abs() + 1e-5,
        "{med_high} vs {med_low}"
    );
}
