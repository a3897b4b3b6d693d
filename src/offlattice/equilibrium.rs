//! Static equilibrium of a settled fragment: an independent check of every rest state,
//! whatever method produced it.
//!
//! Given the fragment's contacts at its final pose (point and inward normal, from the
//! geometry), do non-negative contact forces exist that balance its weight and the torque
//! about its centre of mass (COM)?
//!
//! - Frictionless (μ = 0): normal forces only; contact i adds the column
//!   (n_i, (p_i − c) × n_i).
//! - Coulomb friction μ: the force at contact i lies in the cone |f_t| ≤ μ f_n, which in
//!   2D is exactly the non-negative combinations of its two edge rays n_i ± μ t_i; each
//!   adds a column.
//!
//! With the weight normalised to 1 (pointing down), balance reads A f = b = (0, 1, 0),
//! f ≥ 0. It is solved as non-negative least squares (Lawson & Hanson 1974, chapter 23:
//! [`nnls`]), and the fragment is in equilibrium when the residual |A f − b| is at most
//! [`EQUILIBRIUM_TOL`] (forces in units of the weight, torques in weight × mean radius).
//! `tests/offlattice_equilibrium.rs` checks it on hand-worked cases and against a brute
//! force over every subset of at most three columns (Carathéodory: a point of a cone in
//! R³ is a non-negative combination of at most three of its generators).

use crate::offlattice::settling::Contact;

/// Largest residual of the force and torque balance (in units of the weight and of weight
/// × mean radius) that still counts as balanced. The kinematic rule's geometry is exact to
/// ~1e-12 and the NNLS solve to ~1e-14, so an exact rest state passes by orders of
/// magnitude; a COM one 1e-6 radius beside a single support fails, as it should to the
/// precision of the contacts. Dynamics poses carry contact-normal errors of order the
/// resting penetration (1e-4); their check uses [`equilibrium_tol_for`].
pub const EQUILIBRIUM_TOL: f64 = 1e-6;

/// The residual tolerance for contacts located to within `contact_tol` (a dynamics pose):
/// a normal tilted by δ/r changes the torque by ~δ, so the tolerance is the contact
/// tolerance itself, and never below [`EQUILIBRIUM_TOL`].
pub fn equilibrium_tol_for(contact_tol: f64) -> f64 {
    contact_tol.max(EQUILIBRIUM_TOL)
}

/// One contact as the balance sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Support {
    /// Contact point (world).
    pub point: (f64, f64),
    /// Unit normal pointing into the fragment (the direction a normal force pushes it).
    pub normal: (f64, f64),
}

/// The supports of a fragment (discs `world`, x unwrapped) from its contacts: the floor
/// pushes up at the disc's lowest point; a deposited disc pushes along the line of centres.
pub fn supports_from_contacts(world: &[(f64, f64, f64)], contacts: &[Contact]) -> Vec<Support> {
    contacts
        .iter()
        .filter_map(|c| {
            let (x, y, r) = world[c.disc];
            match c.with {
                None => Some(Support {
                    point: (x, y - r),
                    normal: (0.0, 1.0),
                }),
                Some((_, xj, yj)) => {
                    let (dx, dy) = (x - xj, y - yj);
                    let d = (dx * dx + dy * dy).sqrt();
                    if d == 0.0 {
                        return None; // concentric: no direction, no force
                    }
                    let n = (dx / d, dy / d);
                    Some(Support {
                        point: (x - n.0 * r, y - n.1 * r),
                        normal: n,
                    })
                }
            }
        })
        .collect()
}

/// The columns of the balance: one per contact (μ = 0) or two (the friction cone's
/// edge rays n ± μ t), each (force x, force y, torque about the COM).
pub fn balance_columns(com: (f64, f64), supports: &[Support], mu: f64) -> Vec<[f64; 3]> {
    let mut cols = Vec::with_capacity(supports.len() * 2);
    for s in supports {
        let arm = (s.point.0 - com.0, s.point.1 - com.1);
        let col = |f: (f64, f64)| [f.0, f.1, arm.0 * f.1 - arm.1 * f.0];
        if mu == 0.0 {
            cols.push(col(s.normal));
        } else {
            let t = (-s.normal.1, s.normal.0);
            cols.push(col((s.normal.0 + mu * t.0, s.normal.1 + mu * t.1)));
            cols.push(col((s.normal.0 - mu * t.0, s.normal.1 - mu * t.1)));
        }
    }
    cols
}

/// The right-hand side: contact forces carry the unit weight, and no net torque.
pub const WEIGHT_BALANCE: [f64; 3] = [0.0, 1.0, 0.0];

/// The smallest residual |A f − b| over f ≥ 0 of the balance of a fragment with COM
/// `com` on `supports` with friction `mu`.
pub fn balance_residual(com: (f64, f64), supports: &[Support], mu: f64) -> f64 {
    let cols = balance_columns(com, supports, mu);
    let (_, res) = nnls(&cols, WEIGHT_BALANCE);
    res
}

/// Is the fragment in static equilibrium (residual at most `tol`)?
pub fn in_equilibrium(com: (f64, f64), supports: &[Support], mu: f64, tol: f64) -> bool {
    balance_residual(com, supports, mu) <= tol
}

/// Non-negative least squares min |A x − b|, x ≥ 0, for a 3-row matrix given by its
/// columns (Lawson & Hanson's active-set algorithm). Returns x and the residual norm.
pub fn nnls(cols: &[[f64; 3]], b: [f64; 3]) -> (Vec<f64>, f64) {
    let n = cols.len();
    let mut x = vec![0.0; n];
    let mut passive = vec![false; n];
    // Columns found dependent on the passive set since x last changed: not tried again.
    let mut skip = vec![false; n];
    // Scale for the optimality test: the largest column norm times |b|.
    let scale = cols
        .iter()
        .map(|c| norm(*c))
        .fold(0.0f64, f64::max)
        .max(1e-300)
        * norm(b).max(1e-300);
    let eps = 1e-13 * scale;
    let residual = |x: &[f64]| {
        let mut r = b;
        for (c, &xi) in cols.iter().zip(x) {
            for k in 0..3 {
                r[k] -= c[k] * xi;
            }
        }
        r
    };
    let mut outer = 0;
    loop {
        outer += 1;
        if outer > 3 * n + 3 {
            break;
        }
        let r = residual(&x);
        let w: Vec<f64> = cols.iter().map(|c| dot(*c, r)).collect();
        let best = (0..n)
            .filter(|&j| !passive[j] && !skip[j])
            .max_by(|&a, &b| w[a].total_cmp(&w[b]));
        let Some(j) = best else { break };
        if w[j] <= eps {
            break;
        }
        passive[j] = true;
        let mut inner = 0;
        loop {
            inner += 1;
            let p: Vec<usize> = (0..n).filter(|&i| passive[i]).collect();
            let z = lstsq(cols, &p, b);
            let Some(z) = z else {
                // Dependent columns: drop the one just added.
                passive[j] = false;
                skip[j] = true;
                break;
            };
            if z.iter().all(|&v| v > 0.0) || inner > 3 * n + 3 {
                for (k, &i) in p.iter().enumerate() {
                    x[i] = z[k].max(0.0);
                }
                skip.iter_mut().for_each(|s| *s = false);
                break;
            }
            // Step towards z until a passive variable hits zero.
            let mut alpha = f64::INFINITY;
            for (k, &i) in p.iter().enumerate() {
                if z[k] <= 0.0 {
                    let a = x[i] / (x[i] - z[k]);
                    alpha = alpha.min(a);
                }
            }
            for (k, &i) in p.iter().enumerate() {
                x[i] += alpha * (z[k] - x[i]);
                if x[i] <= 1e-15 * scale.max(1.0) {
                    x[i] = 0.0;
                    passive[i] = false;
                }
            }
        }
    }
    let res = norm(residual(&x));
    (x, res)
}

/// Least squares over the columns `p` (normal equations, Gaussian elimination with partial
/// pivoting; None when they are dependent).
fn lstsq(cols: &[[f64; 3]], p: &[usize], b: [f64; 3]) -> Option<Vec<f64>> {
    let k = p.len();
    let mut m = vec![vec![0.0; k + 1]; k];
    for a in 0..k {
        for c in 0..k {
            m[a][c] = dot(cols[p[a]], cols[p[c]]);
        }
        m[a][k] = dot(cols[p[a]], b);
    }
    let diag_scale = (0..k).map(|a| m[a][a]).fold(0.0f64, f64::max).max(1e-300);
    for col in 0..k {
        let piv = (col..k).max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))?;
        if m[piv][col].abs() <= 1e-12 * diag_scale {
            return None;
        }
        m.swap(col, piv);
        let pivot = m[col].clone();
        for (row, r) in m.iter_mut().enumerate() {
            if row != col {
                let f = r[col] / pivot[col];
                for (v, p) in r.iter_mut().zip(&pivot).skip(col) {
                    *v -= f * p;
                }
            }
        }
    }
    Some((0..k).map(|a| m[a][k] / m[a][a]).collect())
}

#[inline]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}
