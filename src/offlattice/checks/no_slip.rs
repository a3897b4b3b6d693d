//! Static equilibrium with unlimited friction (no slip): can contacts that press on a rigid
//! fragment carry its weight with no net force or torque, each contact force in the closed
//! half-plane f·n ≥ 0 (the limit μ → ∞ of the Coulomb cone)? The model of the rolling
//! variant; used to classify rest states (`crumble rule-variants`, tests).
//!
//! Decided by the Farkas dual: the forces exist unless some rigid virtual velocity
//! y = (v_x, v_y, ω) moves every contact point along its normal only (no slip: t_k·u_k = 0;
//! no penetration: n_k·u_k ≥ 0) while it lowers the COM (v_y < 0). The no-slip equalities
//! leave a null space of y of dimension 0 (three independent contacts: held), 1 (a line,
//! both signs tried) or 2 (one contact, or degenerate: a 2-D cone problem, solved by trying
//! its boundary rays and the unconstrained steepest ray).

use crate::offlattice::settle::Contact;

/// A contact as (point, unit normal pointing into the fragment).
pub type Frame = ((f64, f64), (f64, f64));

type V3 = [f64; 3];

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// Tolerance on normalised velocities (positions are exact to ~1e-12, rule 3 to 1e-9).
const TOL: f64 = 1e-7;

/// Is the fragment (COM `com`) held by contacts at points `p` with normals `n` (into the
/// fragment), friction unlimited?
pub fn held_no_slip(com: (f64, f64), contacts: &[Frame]) -> bool {
    // Rows: the velocity of contact point k along t_k (tangent) and n_k is row · y with
    // row = (t_x, t_y, r × t) and (n_x, n_y, r × n), r = p_k − COM.
    let rows = |d: (f64, f64), p: (f64, f64)| -> V3 {
        let r = (p.0 - com.0, p.1 - com.1);
        [d.0, d.1, r.0 * d.1 - r.1 * d.0]
    };
    let t: Vec<V3> = contacts
        .iter()
        .map(|&(p, n)| rows((-n.1, n.0), p))
        .collect();
    let nn: Vec<V3> = contacts.iter().map(|&(p, n)| rows(n, p)).collect();
    let ok = |y: V3| -> bool {
        let l = norm(y);
        l > 0.0
            && nn.iter().all(|r| dot(*r, y) / l >= -TOL)
            && t.iter().all(|r| (dot(*r, y) / l).abs() <= TOL)
    };
    let descends = |y: V3| y[1] / norm(y) < -TOL;
    // Null space of the tangent rows.
    let mut basis: Vec<V3> = Vec::new();
    let mut best: Option<(V3, V3)> = None;
    'pairs: for i in 0..t.len() {
        for j in i + 1..t.len() {
            let c = cross(t[i], t[j]);
            if norm(c) > 1e-9 * norm(t[i]) * norm(t[j]) {
                best = Some((t[i], t[j]));
                break 'pairs;
            }
        }
    }
    match best {
        Some((a, b)) => {
            let z = cross(a, b);
            let z = [z[0] / norm(z), z[1] / norm(z), z[2] / norm(z)];
            if t.iter().all(|r| dot(*r, z).abs() <= TOL * norm(*r)) {
                basis.push(z); // rank 2: a line of motions
            } // else rank 3: no motion at all, held
        }
        None => {
            // Rank ≤ 1: the plane orthogonal to the one row (or everything, no contacts).
            let a = t.first().copied().unwrap_or([0.0, 0.0, 1.0]);
            let e = if a[0].abs() < 0.9 * norm(a) {
                [1.0, 0.0, 0.0]
            } else {
                [0.0, 1.0, 0.0]
            };
            let z1 = cross(a, e);
            let z2 = cross(a, z1);
            basis.push([z1[0] / norm(z1), z1[1] / norm(z1), z1[2] / norm(z1)]);
            basis.push([z2[0] / norm(z2), z2[1] / norm(z2), z2[2] / norm(z2)]);
        }
    }
    let mut candidates: Vec<V3> = Vec::new();
    match basis.len() {
        0 => return true,
        1 => {
            let z = basis[0];
            candidates.push(z);
            candidates.push([-z[0], -z[1], -z[2]]);
        }
        _ => {
            let (z1, z2) = (basis[0], basis[1]);
            let comb = |a: f64, b: f64| {
                [
                    a * z1[0] + b * z2[0],
                    a * z1[1] + b * z2[1],
                    a * z1[2] + b * z2[2],
                ]
            };
            // Steepest descent of v_y within the plane, and the boundary rays of each
            // non-penetration half-plane.
            candidates.push(comb(-z1[1], -z2[1]));
            for r in &nn {
                let (a, b) = (dot(*r, z1), dot(*r, z2));
                candidates.push(comb(-b, a));
                candidates.push(comb(b, -a));
            }
        }
    }
    !candidates.into_iter().any(|y| ok(y) && descends(y))
}

/// The contacts of a settled fragment (discs `world`) as (point, normal into the fragment).
pub fn contact_frames(world: &[(f64, f64, f64)], contacts: &[Contact]) -> Vec<Frame> {
    contacts
        .iter()
        .map(|c| {
            let me = world[c.disc];
            match c.with {
                Some((_, x, y)) => {
                    let d = (me.0 - x).hypot(me.1 - y);
                    let n = ((me.0 - x) / d, (me.1 - y) / d);
                    ((me.0 - n.0 * me.2, me.1 - n.1 * me.2), n)
                }
                None => ((me.0, 0.0), (0.0, 1.0)),
            }
        })
        .collect()
}
