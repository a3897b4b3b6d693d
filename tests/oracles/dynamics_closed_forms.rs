//! The rigid-body dynamics of `settling: Dynamics` (rapier's world as crumble sets it up,
//! `offlattice::settle::dynamics::world`) against closed forms of classical mechanics:
//!
//! - a frictionless disc released at rest at angle θ₀ from the top of a fixed disc slides
//!   on it and leaves it where the normal force vanishes, cos θ = (2/3) cos θ₀ (energy:
//!   v² = 2gR(cos θ₀ − cos θ); radial balance: g cos θ = v²/R), then flies on a parabola.
//!   The angle at which its gap first exceeds a threshold is compared with that of the
//!   closed-form motion (the slide, then the parabola, solved by bisection), at several dt:
//!   rapier's disc (one substep per step) leaves early, by about 0.4° at dt = 1/120, and
//!   the error falls by a factor 4 to 7 per halving of dt (second order or better);
//! - a rigid dimer leaning from the floor against a fixed disc (a ladder on two friction
//!   contacts) holds at a friction coefficient 0.02 above the least one for which static
//!   equilibrium exists, and slides 0.02 below it. The threshold is found by brute force
//!   over the one-parameter family of contact forces that balance the weight (no code of
//!   crumble's balance).

use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::dynamics::world::World;
use crumble::offlattice::settle::dynamics::DynamicsParams;
use crumble::offlattice::settle::dynamics::DYNAMICS_GRAVITY as G;

/// Sum of the two radii: the slide's radius.
const R: f64 = 2.0;
/// The fixed disc's centre.
const C: (f64, f64) = (30.0, 1.0);
/// The gap (radii) at which the sliding disc counts as gone: far above rapier's resting
/// penetrations at 240 Hz contacts (≲ 1e-4 for a disc's weight), far below a radius.
const GONE_GAP: f64 = 0.01;

/// Angle from the vertical of the position of the sliding disc's centre.
fn angle_of(x: f64, y: f64) -> f64 {
    (x - C.0).atan2(y - C.1)
}

/// The closed-form angle at which the gap first exceeds `GONE_GAP`, released at `theta0`.
fn closed_form_gone_angle(theta0: f64) -> f64 {
    let cos_d = 2.0 / 3.0 * theta0.cos();
    let d = cos_d.acos();
    let v = (2.0 * G * R * (theta0.cos() - cos_d)).sqrt();
    // Leaving the circle at angle d with speed v along the tangent (cos d, −sin d).
    let (x0, y0) = (R * d.sin(), R * d.cos());
    let (vx, vy) = (v * d.cos(), -v * d.sin());
    let at = |t: f64| (x0 + vx * t, y0 + vy * t - 0.5 * G * t * t);
    let gap = |t: f64| {
        let (x, y) = at(t);
        x.hypot(y) - R
    };
    // The gap grows from 0 (as t³ at first); bracket its first crossing, then bisect.
    let (mut lo, mut hi) = (0.0, 1e-3);
    while gap(hi) < GONE_GAP {
        lo = hi;
        hi *= 1.5;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if gap(mid) < GONE_GAP {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let (x, y) = at(hi);
    x.atan2(y)
}

fn deposit_of(discs: &[(f64, f64, f64)]) -> Deposit {
    let mut d = Deposit::new(60.0, 1.0);
    for &(x, y, r) in discs {
        d.insert(x, y, r);
    }
    d
}

/// rapier's angle at which the gap first exceeds `GONE_GAP`, released at `theta0`.
fn simulated_gone_angle(theta0: f64, dt: f64) -> f64 {
    let dep = deposit_of(&[(C.0, C.1, 1.0)]);
    // One substep per step, so that dt is the integrator's step itself (rapier's substeps
    // are steps of dt/n: at the default's 8, dt = 1/120 is already a step of 1/960).
    let p = DynamicsParams {
        dt,
        solver_iterations: 1,
        friction: 0.0,
        ..DynamicsParams::DEFAULT
    };
    let mut w = World::new(&dep, &p, 1.0);
    let start = (C.0 + R * theta0.sin(), C.1 + R * theta0.cos(), 0.0);
    w.begin(&[(0.0, 0.0, 1.0)], start, 0.0, false, true, &dep);
    assert!(w.modelled() >= 1, "the fixed disc is in the world");
    let mut before = (0.0, theta0);
    for _ in 0..(10.0 / dt) as usize {
        w.physics.step();
        let t = w.body().translation();
        let now = ((t.x - C.0).hypot(t.y - C.1) - R, angle_of(t.x, t.y));
        if now.0 > GONE_GAP {
            // Between two steps the disc turns by up to 1° at dt = 1/120: the crossing
            // interpolated linearly between them.
            let s = (GONE_GAP - before.0) / (now.0 - before.0);
            return before.1 + s * (now.1 - before.1);
        }
        before = now;
    }
    panic!("the disc never left the fixed disc");
}

#[test]
fn a_frictionless_disc_leaves_a_fixed_disc_where_its_normal_force_vanishes() {
    for theta0 in [5f64.to_radians(), 20f64.to_radians()] {
        let exact = closed_form_gone_angle(theta0);
        // The departure itself: cos θ = (2/3) cos θ₀ lies before the gap threshold.
        assert!(exact > (2.0 / 3.0 * theta0.cos()).acos());
        let mut errors = Vec::new();
        for hz in [120.0, 240.0, 480.0, 960.0] {
            let sim = simulated_gone_angle(theta0, 1.0 / hz);
            let err = (sim - exact).abs();
            eprintln!(
                "θ0 = {:.0}°, dt = 1/{hz}: gone at {:.4}°, closed form {:.4}°, error {:.2e}°",
                theta0.to_degrees(),
                sim.to_degrees(),
                exact.to_degrees(),
                err.to_degrees()
            );
            errors.push(err);
        }
        // Measured (θ₀ = 5°, 20°, one substep): 0.37°, 0.38° at dt = 1/120 falling to
        // 0.0024°, 0.0032° at 1/960, by a factor 4 to 7 per halving: second order or
        // better. Asserted: within 0.5° at 1/120, and at least a factor 3 per halving
        // (order ≥ 1.6).
        assert!(
            errors[0] < 0.5f64.to_radians(),
            "error at dt = 1/120: {:.3}°",
            errors[0].to_degrees()
        );
        for w in errors.windows(2) {
            assert!(
                w[1] < w[0] / 3.0,
                "the error falls at least threefold per halving of dt: {errors:?}"
            );
        }
    }
}

/// The leaning dimer: lower disc A on the floor at x = 0, upper disc B at angle `phi` above
/// A, leaning on the fixed disc C on the floor. Returns (A, B, C) centres.
fn ladder(phi: f64) -> ((f64, f64), (f64, f64), (f64, f64)) {
    let x0 = 20.0;
    let a = (x0, 1.0);
    let b = (x0 + 2.0 * phi.cos(), 1.0 + 2.0 * phi.sin());
    let c = (x0 + 4.0 * phi.cos(), 1.0);
    (a, b, c)
}

/// The least friction coefficient (same at both contacts) at which the leaning dimer of
/// unit discs has contact forces balancing its weight, each inside its friction cone: brute
/// force over the one free force of the two contacts (three balance equations, four
/// unknowns).
fn least_friction(phi: f64) -> f64 {
    let (a, b, c) = ladder(phi);
    let m = ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0);
    let w = 2.0; // weight of two unit discs (mass ∝ r², g = 1: the threshold is scale-free)
    let p1 = (a.0, 0.0);
    let n2 = ((b.0 - c.0) / 2.0, (b.1 - c.1) / 2.0); // unit, from C into B
    let t2 = (n2.1, -n2.0);
    let p2 = ((b.0 + c.0) / 2.0, (b.1 + c.1) / 2.0);
    let torque = |p: (f64, f64), f: (f64, f64)| (p.0 - p1.0) * f.1 - (p.1 - p1.1) * f.0;
    let mut best = f64::INFINITY;
    // Given F2 (tangential at contact 2), N2 follows from the torque about the floor
    // contact, then F1 and N1 from the force balance.
    let steps = 2_000_000;
    for k in 0..=steps {
        let f2 = -w + 2.0 * w * k as f64 / steps as f64;
        // torque(p2, N2 n2 + F2 t2) + torque(m, (0, −w)) = 0, linear in N2.
        let per_n2 = torque(p2, n2);
        let rest = f2 * torque(p2, t2) + torque(m, (0.0, -w));
        let n2v = -rest / per_n2;
        let fx2 = n2v * n2.0 + f2 * t2.0;
        let fy2 = n2v * n2.1 + f2 * t2.1;
        let f1 = -fx2;
        let n1 = w - fy2;
        if n1 <= 0.0 || n2v <= 0.0 {
            continue;
        }
        best = best.min((f1.abs() / n1).max(f2.abs() / n2v));
    }
    best
}

/// How far the dimer's lower disc moved in `seconds` of rapier's motion at friction `mu`.
fn ladder_slip(phi: f64, mu: f64, seconds: f64) -> f64 {
    let (a, b, c) = ladder(phi);
    let dep = deposit_of(&[(c.0, c.1, 1.0)]);
    let p = DynamicsParams {
        friction: mu,
        ..DynamicsParams::DEFAULT
    };
    let mut w = World::new(&dep, &p, 1.0);
    let com = ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0);
    // Body frame: the dimer along x, COM at the origin; turned by phi.
    w.begin(
        &[(-1.0, 0.0, 1.0), (1.0, 0.0, 1.0)],
        (com.0, com.1, phi),
        0.0,
        false,
        true,
        &dep,
    );
    assert!(w.modelled() >= 1, "the fixed disc is in the world");
    for _ in 0..(seconds / p.dt) as usize {
        w.physics.step();
    }
    let t = w.body().translation();
    let ang = w.body().rotation().angle();
    let lower = (t.x - ang.cos(), t.y - ang.sin());
    (lower.0 - a.0).hypot(lower.1 - a.1)
}

#[test]
fn a_leaning_dimer_holds_by_friction_just_above_its_threshold_and_slides_below_it() {
    for phi in [30f64.to_radians(), 45f64.to_radians()] {
        let mu_c = least_friction(phi);
        let hold = ladder_slip(phi, mu_c + 0.02, 2.0);
        let slide = ladder_slip(phi, (mu_c - 0.02).max(0.0), 2.0);
        eprintln!(
            "φ = {:.0}°: threshold μ = {mu_c:.4}; lower disc moved {hold:.2e} at μ + 0.02, {slide:.2e} at μ − 0.02",
            phi.to_degrees()
        );
        assert!(hold < 0.01, "holds above the threshold: moved {hold}");
        assert!(slide > 0.2, "slides below the threshold: moved {slide}");
    }
}
