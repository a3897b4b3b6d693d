//! Non-negative least squares for 3-row systems: the numerical kernel of the static
//! balance of a fragment (the equilibrium check) and of the frictionless quasi-static
//! descent (the contact forces that project gravity's velocity). A leaf: it knows no physics.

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
