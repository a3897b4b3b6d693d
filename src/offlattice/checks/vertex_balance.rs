//! Static equilibrium by brute force over contact-force vertices: the judge of the dynamics'
//! rests that shares no code with the predicate the dynamics method gates its freezing with
//! ([`crate::offlattice::settle::balance`], non-negative least squares).
//!
//! Each contact (found again from the geometry) can push along any direction of its
//! friction cone, whose edges in 2D are n ± μ t (n alone at μ = 0). A balance of the unit
//! weight and of the torque about the COM is a non-negative combination of those edge
//! wrenches (force x, force y, torque) equal to (0, 1, 0). The smallest residual over all
//! non-negative combinations is attained on a set of at most three linearly independent
//! edges whose unconstrained least-squares fit has non-negative coefficients (the KKT
//! conditions of the problem; Carathéodory bounds the set's size by the dimension, 3). So
//! every subset of one, two or three edges is solved exactly here (normal equations by
//! Cramer's rule), those with a negative coefficient are dropped, and the smallest residual
//! left is the answer. Exhaustive and slow (cubic in the number of edges), which is why
//! nothing settles by it; fine for the few contacts of a rest.
//!
//! Its own columns, its own contact normals and points: from the fragment's discs and the
//! deposit's discs, not from the method's contact list.

use crate::offlattice::model::deposit::Disc;

/// A coefficient below this is negative (round-off of the Cramer solve, in units of the
/// weight): a combination with one is not a non-negative one.
const NEGATIVE_COEF: f64 = -1e-12;

/// Determinants of normal equations below this (relative to the product of the columns'
/// squared lengths) are singular: those columns are dependent and a smaller subset covers
/// them.
const SINGULAR: f64 = 1e-12;

/// The edge wrenches of a fragment's contacts (discs `world`, x unwrapped) with the floor
/// and the deposited discs `discs` (a periodic strip of width `width`) whose gap is below
/// `tol`, at friction `mu`.
pub fn edge_wrenches(
    world: &[(f64, f64, f64)],
    discs: &[Disc],
    width: f64,
    tol: f64,
    mu: f64,
) -> Vec<[f64; 3]> {
    let (mut m, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for &(x, y, r) in world {
        m += r * r;
        cx += r * r * x;
        cy += r * r * y;
    }
    let (cx, cy) = (cx / m, cy / m);
    let mut normals: Vec<((f64, f64), (f64, f64))> = Vec::new();
    for &(x, y, r) in world {
        if y - r < tol {
            normals.push(((x, y - r), (0.0, 1.0)));
        }
        // Every deposited disc, every periodic image: brute force, not the deposit's grid.
        let w = width;
        for d in discs {
            for k in -1..=1 {
                let xj = d.x + k as f64 * w;
                let (dx, dy) = (x - xj, y - d.y);
                let dist = (dx * dx + dy * dy).sqrt();
                if dist > 0.0 && dist - r - d.r < tol {
                    let n = (dx / dist, dy / dist);
                    normals.push(((x - n.0 * r, y - n.1 * r), n));
                }
            }
        }
    }
    let mut out = Vec::new();
    for (p, n) in normals {
        let t = (-n.1, n.0);
        let dirs: Vec<(f64, f64)> = if mu == 0.0 {
            vec![n]
        } else {
            vec![
                (n.0 + mu * t.0, n.1 + mu * t.1),
                (n.0 - mu * t.0, n.1 - mu * t.1),
            ]
        };
        for f in dirs {
            out.push([f.0, f.1, (p.0 - cx) * f.1 - (p.1 - cy) * f.0]);
        }
    }
    out
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Residual |b − Σ f_i c_i| of the least-squares fit of `b` by `cols`, if its coefficients
/// are all non-negative and the columns independent.
fn fit(cols: &[&[f64; 3]], b: &[f64; 3]) -> Option<f64> {
    let n = cols.len();
    // Normal equations G f = h.
    let mut g = [[0.0; 3]; 3];
    let mut h = [0.0; 3];
    let mut scale = 1.0;
    for i in 0..n {
        h[i] = dot(cols[i], b);
        scale *= dot(cols[i], cols[i]);
        for j in 0..n {
            g[i][j] = dot(cols[i], cols[j]);
        }
    }
    let det = |m: &[[f64; 3]; 3]| match n {
        1 => m[0][0],
        2 => m[0][0] * m[1][1] - m[0][1] * m[1][0],
        _ => {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        }
    };
    let d = det(&g);
    if d.abs() <= SINGULAR * scale {
        return None;
    }
    let mut f = [0.0; 3];
    for k in 0..n {
        let mut gk = g;
        for i in 0..n {
            gk[i][k] = h[i];
        }
        f[k] = det(&gk) / d;
        if f[k] < NEGATIVE_COEF {
            return None;
        }
    }
    let mut r = *b;
    for i in 0..n {
        for (k, v) in r.iter_mut().enumerate() {
            *v -= f[i] * cols[i][k];
        }
    }
    Some(dot(&r, &r).sqrt())
}

/// The smallest residual of the balance over non-negative combinations of `cols` (the
/// empty combination included: residual 1, the unbalanced weight).
pub fn min_residual(cols: &[[f64; 3]]) -> f64 {
    let b = [0.0, 1.0, 0.0];
    let mut best: f64 = 1.0;
    let n = cols.len();
    for i in 0..n {
        if let Some(r) = fit(&[&cols[i]], &b) {
            best = best.min(r);
        }
        for j in i + 1..n {
            if let Some(r) = fit(&[&cols[i], &cols[j]], &b) {
                best = best.min(r);
            }
            for k in j + 1..n {
                if let Some(r) = fit(&[&cols[i], &cols[j], &cols[k]], &b) {
                    best = best.min(r);
                }
            }
        }
    }
    best
}

/// Is a fragment (discs `world`) resting on the deposited discs `discs` (its own not among
/// them) in static equilibrium at friction `mu`, contacts within `contact_tol`, residual at
/// most `res_tol`?
pub fn balanced(
    world: &[(f64, f64, f64)],
    discs: &[Disc],
    width: f64,
    contact_tol: f64,
    mu: f64,
    res_tol: f64,
) -> bool {
    min_residual(&edge_wrenches(world, discs, width, contact_tol, mu)) <= res_tol
}
