//! Fits used by the analysis: least-squares lines and power laws, the exponential
//! relaxation h_n = h_inf − A exp(−n / n0), the mean and standard error over seeds, the
//! dust exponent and chunk mass of a fragment mass distribution, and box-counting slopes.
//!
//! Uncertainties: every quantity the report quotes is estimated once per seed (each seed
//! is an independent run of the whole mesh series), and quoted as the mean over seeds ±
//! its standard error s / √S (S seeds, s the sample standard deviation). For Gaussian
//! per-seed estimates this interval covers the truth with the probability of Student's t
//! with S − 1 degrees of freedom inside ±1: 1/√3 = 57.7 % for 3 seeds, 63.7 % for 6, → 68.3 %.

/// A value with its standard error (NaN when it cannot be estimated, e.g. one seed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    pub value: f64,
    pub se: f64,
    /// Number of per-seed values it is made of.
    pub n: usize,
}

impl Estimate {
    pub const NAN: Estimate = Estimate {
        value: f64::NAN,
        se: f64::NAN,
        n: 0,
    };
}

/// Mean and standard error of the mean of the finite values.
pub fn mean_se(values: &[f64]) -> Estimate {
    let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    let n = v.len();
    if n == 0 {
        return Estimate::NAN;
    }
    let mean = v.iter().sum::<f64>() / n as f64;
    let se = if n > 1 {
        let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64;
        (var / n as f64).sqrt()
    } else {
        f64::NAN
    };
    Estimate { value: mean, se, n }
}

/// Ordinary least-squares line y = intercept + slope x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    pub slope: f64,
    pub intercept: f64,
}

/// Least-squares line through the finite points; None with fewer than two distinct x.
pub fn line(x: &[f64], y: &[f64]) -> Option<Line> {
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(&a, &b)| (a, b))
        .collect();
    let k = pts.len() as f64;
    if pts.len() < 2 {
        return None;
    }
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / k;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / k;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    Some(Line {
        slope,
        intercept: my - slope * mx,
    })
}

/// Power law y = prefactor · x^exponent fitted by least squares in log–log (points with
/// x, y > 0 only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerLaw {
    pub exponent: f64,
    pub prefactor: f64,
}

pub fn power_law(x: &[f64], y: &[f64]) -> Option<PowerLaw> {
    let (lx, ly): (Vec<f64>, Vec<f64>) = x
        .iter()
        .zip(y)
        .filter(|(a, b)| **a > 0.0 && **b > 0.0 && a.is_finite() && b.is_finite())
        .map(|(a, b)| (a.ln(), b.ln()))
        .unzip();
    line(&lx, &ly).map(|l| PowerLaw {
        exponent: l.slope,
        prefactor: l.intercept.exp(),
    })
}

/// Per-seed power laws, then the mean ± standard error over seeds of the exponent and of
/// the log prefactor (returned as a prefactor estimate with its standard error by the
/// delta rule). `y[s][i]` is seed s at `x[i]`.
pub fn power_law_over_seeds(x: &[f64], y: &[Vec<f64>]) -> (Estimate, Estimate) {
    let fits: Vec<PowerLaw> = y.iter().filter_map(|ys| power_law(x, ys)).collect();
    let exps: Vec<f64> = fits.iter().map(|f| f.exponent).collect();
    let logs: Vec<f64> = fits.iter().map(|f| f.prefactor.ln()).collect();
    let e = mean_se(&exps);
    let lp = mean_se(&logs);
    let p = Estimate {
        value: lp.value.exp(),
        se: lp.value.exp() * lp.se,
        n: lp.n,
    };
    (e, p)
}

/// h_n = h_inf − a · exp(−n / n0), fitted to points n ≥ 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Relaxation {
    pub h_inf: f64,
    pub a: f64,
    pub n0: f64,
    /// Residual sum of squares.
    pub rss: f64,
}

/// For a fixed n0 the model is linear in (h_inf, a): solve it, return the fit.
fn relaxation_at(n: &[f64], h: &[f64], n0: f64) -> Option<Relaxation> {
    let e: Vec<f64> = n.iter().map(|&k| -(-k / n0).exp()).collect();
    let l = line(&e, h)?;
    let rss = e
        .iter()
        .zip(h)
        .map(|(x, y)| {
            let r = y - (l.intercept + l.slope * x);
            r * r
        })
        .sum();
    Some(Relaxation {
        h_inf: l.intercept,
        a: l.slope,
        n0,
        rss,
    })
}

/// Smallest and largest n0 searched, relative to the span of n: a relaxation much faster
/// than one generation or much slower than the run cannot be told from a constant or a line.
const N0_MIN: f64 = 0.05;
const N0_MAX_SPAN: f64 = 20.0;

/// Least-squares fit of h_n = h_inf − a exp(−n/n0): n0 by a log-spaced scan then golden
/// section in log n0, (h_inf, a) by linear least squares at each n0. None with fewer than
/// four points.
pub fn relaxation(n: &[f64], h: &[f64]) -> Option<Relaxation> {
    if n.len() < 4 || n.len() != h.len() {
        return None;
    }
    let span = n.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = (N0_MIN.ln(), (N0_MAX_SPAN * span.max(1.0)).ln());
    const GRID: usize = 200;
    let mut best: Option<(usize, Relaxation)> = None;
    for i in 0..=GRID {
        let t = lo + (hi - lo) * i as f64 / GRID as f64;
        if let Some(r) = relaxation_at(n, h, t.exp()) {
            if best.as_ref().is_none_or(|b| r.rss < b.1.rss) {
                best = Some((i, r));
            }
        }
    }
    let (i, mut r) = best?;
    let step = (hi - lo) / GRID as f64;
    let (mut a, mut b) = (
        lo + step * (i.saturating_sub(1)) as f64,
        lo + step * (i + 1).min(GRID) as f64,
    );
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..60 {
        let c = b - g * (b - a);
        let d = a + g * (b - a);
        let (rc, rd) = (relaxation_at(n, h, c.exp())?, relaxation_at(n, h, d.exp())?);
        if rc.rss < rd.rss {
            b = d;
            if rc.rss < r.rss {
                r = rc;
            }
        } else {
            a = c;
            if rd.rss < r.rss {
                r = rd;
            }
        }
    }
    Some(r)
}

/// A log-binned, normalised fragment mass distribution: `f` is the number of fragments in
/// the bin divided by the number of integer masses in it and by the total number of
/// fragments (the paper's f(m), "number of fragments of mass m divided by the total").
#[derive(Clone, Debug, PartialEq)]
pub struct MassDistribution {
    /// Geometric centre of the integer masses of each bin.
    pub m: Vec<f64>,
    pub f: Vec<f64>,
    /// Fragments in each bin.
    pub counts: Vec<u64>,
}

/// Bins per factor 2 of mass.
pub const BINS_PER_OCTAVE: f64 = 4.0;

/// Log-bin a histogram (mass, count). Bin k holds the integer masses m with
/// floor(BINS_PER_OCTAVE · log2 m) = k; empty bins are left out.
pub fn log_binned(hist: &[(u64, u64)]) -> MassDistribution {
    log_binned_with(hist, BINS_PER_OCTAVE)
}

/// [`log_binned`] with `bins_per_octave` bins per factor 2.
pub fn log_binned_with(hist: &[(u64, u64)], bins_per_octave: f64) -> MassDistribution {
    let total: u64 = hist.iter().map(|h| h.1).sum();
    let mut bins: std::collections::BTreeMap<i64, u64> = Default::default();
    for &(m, c) in hist {
        if m == 0 || c == 0 {
            continue;
        }
        let k = ((m as f64).log2() * bins_per_octave + 1e-9).floor() as i64;
        *bins.entry(k).or_default() += c;
    }
    let mut out = MassDistribution {
        m: vec![],
        f: vec![],
        counts: vec![],
    };
    for (k, c) in bins {
        // Integer masses in [2^(k/B), 2^((k+1)/B)).
        let lo = (2f64.powf(k as f64 / bins_per_octave) - 1e-9)
            .ceil()
            .max(1.0);
        let hi = (2f64.powf((k + 1) as f64 / bins_per_octave) - 1e-9).ceil() - 1.0;
        let width = (hi - lo + 1.0).max(1.0);
        out.m.push((lo * hi.max(lo)).sqrt());
        out.f.push(c as f64 / width / total as f64);
        out.counts.push(c);
    }
    out
}

/// Dust exponent τ: minus the least-squares slope of log f against log m over the bins
/// with m_lo ≤ m ≤ m_hi (at least 3 bins, else NaN).
pub fn dust_tau(d: &MassDistribution, m_lo: f64, m_hi: f64) -> f64 {
    let (x, y): (Vec<f64>, Vec<f64>) =
        d.m.iter()
            .zip(&d.f)
            .filter(|(m, f)| **m >= m_lo && **m <= m_hi && **f > 0.0)
            .map(|(m, f)| (m.ln(), f.ln()))
            .unzip();
    if x.len() < 3 {
        return f64::NAN;
    }
    line(&x, &y).map_or(f64::NAN, |l| -l.slope)
}

/// Chunk mass m_c: the position of the maximum of m^τ f(m) over the bins with m ≥ m_min,
/// refined by a parabola through the highest bin and its neighbours in (log m, log m^τ f).
/// NaN when the maximum is at the first or last bin searched (no interior maximum).
pub fn chunk_mass(d: &MassDistribution, tau: f64, m_min: f64) -> f64 {
    chunk_mass_with(d, tau, m_min, ChunkEstimator::Parabola3)
}

/// How the maximum of m^τ f(m) is located.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ChunkEstimator {
    /// A parabola through the highest bin and its two neighbours (log–log).
    Parabola3,
    /// The centre of the highest bin, unrefined.
    HighestBin,
    /// A least-squares parabola through the highest bin and up to two neighbours on each
    /// side (log–log).
    Parabola5,
}

/// [`chunk_mass`] with the peak located by `how`.
pub fn chunk_mass_with(d: &MassDistribution, tau: f64, m_min: f64, how: ChunkEstimator) -> f64 {
    let pts: Vec<(f64, f64)> =
        d.m.iter()
            .zip(&d.f)
            .filter(|(m, f)| **m >= m_min && **f > 0.0)
            .map(|(m, f)| (m.ln(), f.ln() + tau * m.ln()))
            .collect();
    if pts.len() < 3 || !tau.is_finite() {
        return f64::NAN;
    }
    let i = (0..pts.len())
        .max_by(|&a, &b| pts[a].1.total_cmp(&pts[b].1))
        .unwrap();
    if i == 0 || i + 1 == pts.len() {
        return f64::NAN;
    }
    match how {
        ChunkEstimator::HighestBin => return pts[i].0.exp(),
        ChunkEstimator::Parabola5 => {
            let w = &pts[i.saturating_sub(2)..(i + 3).min(pts.len())];
            // Least-squares y = c0 + c1 u + c2 u², u = x − x_i, by the 3 × 3 normal equations.
            let mut m = [[0.0f64; 3]; 3];
            let mut v = [0.0f64; 3];
            for &(x, y) in w {
                let u = x - pts[i].0;
                let b = [1.0, u, u * u];
                for r in 0..3 {
                    v[r] += b[r] * y;
                    for c in 0..3 {
                        m[r][c] += b[r] * b[c];
                    }
                }
            }
            let c = solve3(m, v);
            return match c {
                Some([_, c1, c2]) if c2 < 0.0 => {
                    let (lo, hi) = (w[0].0, w[w.len() - 1].0);
                    (pts[i].0 - c1 / (2.0 * c2)).clamp(lo, hi).exp()
                }
                _ => pts[i].0.exp(),
            };
        }
        ChunkEstimator::Parabola3 => {}
    }
    let ((x0, y0), (x1, y1), (x2, y2)) = (pts[i - 1], pts[i], pts[i + 1]);
    // Vertex of the parabola through the three points.
    let d01 = (y1 - y0) / (x1 - x0);
    let d12 = (y2 - y1) / (x2 - x1);
    let curv = (d12 - d01) / (x2 - x0);
    // Vertex of p(x) = y0 + d01 (x − x0) + curv (x − x0)(x − x1): p' = d01 + curv (2x − x0 − x1).
    let xv = if curv < 0.0 {
        (0.5 * (x0 + x1) - d01 / (2.0 * curv)).clamp(x0, x2)
    } else {
        x1
    };
    xv.exp()
}

/// The solution of the 3 × 3 system m p = v by Cramer's rule; None when m is singular to
/// working precision.
fn solve3(m: [[f64; 3]; 3], v: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&m);
    let scale: f64 = m.iter().flatten().map(|a| a.abs()).fold(0.0, f64::max);
    if !(d.abs() > 1e-12 * scale.powi(3)) {
        return None;
    }
    let mut p = [0.0; 3];
    for (c, pc) in p.iter_mut().enumerate() {
        let mut mc = m;
        for r in 0..3 {
            mc[r][c] = v[r];
        }
        *pc = det(&mc) / d;
    }
    Some(p)
}

/// Box-counting dimension: minus the least-squares slope of log N(ε) against log ε over
/// eps_lo ≤ ε ≤ eps_hi (NaN with fewer than two points).
pub fn box_dimension(counts: &[(f64, f64)], eps_lo: f64, eps_hi: f64) -> f64 {
    let (x, y): (Vec<f64>, Vec<f64>) = counts
        .iter()
        .filter(|(e, n)| *e >= eps_lo && *e <= eps_hi && *n > 0.0)
        .map(|(e, n)| (e.ln(), n.ln()))
        .unzip();
    line(&x, &y).map_or(f64::NAN, |l| -l.slope)
}

/// Local slopes log(N(ε) / N(2ε)) / log 2 between successive box sizes (ε, local slope).
pub fn local_slopes(counts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    counts
        .windows(2)
        .filter(|w| w[0].1 > 0.0 && w[1].1 > 0.0)
        .map(|w| {
            (
                (w[0].0 * w[1].0).sqrt(),
                (w[0].1 / w[1].1).ln() / (w[1].0 / w[0].0).ln(),
            )
        })
        .collect()
}

// ---------------------------------------------------------------------------------------
// Relaxation times that do not rest on one exponential fitted from the first generation
// (which catches a fast initial drop, not the slow tail): the integrated relaxation time,
// the time to come within a fixed fraction of the asymptote, and the slow time of a
// two-exponential fit.

/// Integrated relaxation time of a series x_0, x_1, … (x_0 the first generation of the
/// approach) towards `x_inf`: Σ_{k ≥ 0} (x_∞ − x_k)/(x_∞ − x_0) − 1/2.
///
/// For a pure exponential x_k = x_∞ − A q^k, q = exp(−1/n0), over an infinite run, the sum
/// is 1/(1 − q) and the estimator is ½ coth(1/(2 n0)) = n0 + 1/(12 n0) + O(n0^−3): n0 to
/// within 1/(12 n0) (the −1/2 is the trapezoid correction of the sum against the integral
/// ∫ e^(−k/n0) dk = n0). For a sum of exponentials it is their amplitude-weighted mean
/// time, Σ A_i n_i / Σ A_i (each n_i as above), so a slow tail of small amplitude counts
/// in proportion to its area. Sign-free: an approach from above or below gives the same.
/// With x_∞ the mean of the steady window, the window's terms sum to zero, so the sum in
/// effect runs over the transient. NaN when x_∞ − x_0 is 0 or not finite.
pub fn integrated_time(x: &[f64], x_inf: f64) -> f64 {
    let Some(&x0) = x.first() else {
        return f64::NAN;
    };
    let d0 = x_inf - x0;
    if !(d0.is_finite() && d0 != 0.0) {
        return f64::NAN;
    }
    x.iter()
        .filter(|v| v.is_finite())
        .map(|v| (x_inf - v) / d0)
        .sum::<f64>()
        - 0.5
}

/// The fraction of the initial distance to the asymptote within which a series counts as
/// relaxed in [`time_to_fraction`]: 10 %. For one exponential this is n0 ln 10 = 2.30 n0
/// generations, long enough to pass the fast drop of a two-time approach when the slow
/// part carries more than 10 % of the amplitude (the lattice's ν_n), and large enough
/// against the generation-to-generation noise of the quick profile's h_n and ν_n (a few
/// per cent of the initial distance) that noise rarely crosses it early.
pub const RELAXED_FRACTION: f64 = 0.1;

/// ln(1 / [`RELAXED_FRACTION`]): [`time_to_fraction`] divided by this is n0 for a single
/// exponential.
pub fn relaxed_fraction_log() -> f64 {
    (1.0 / RELAXED_FRACTION).ln()
}

/// The relaxation time of the late approach: one exponential fitted ([`relaxation`]) to
/// the part of `x` (one value per generation, from n_s) from the first generation where
/// `covered` of the distance from x_s to `x_inf` is behind (e.g. 0.5, 0.75) to the end.
/// The front of the approach (a fast first drop, the lattice's compact start eaten away)
/// then weighs nothing, and a slow tail sets the time. NaN when the approach never covers
/// that share or leaves fewer than four generations to fit.
pub fn late_relaxation_time(x: &[f64], x_inf: f64, covered: f64) -> f64 {
    let Some(&x0) = x.first() else {
        return f64::NAN;
    };
    let d0 = (x_inf - x0).abs();
    if !(d0.is_finite() && d0 > 0.0 && (0.0..1.0).contains(&covered)) {
        return f64::NAN;
    }
    let Some(k) = x
        .iter()
        .position(|v| (x_inf - v).abs() <= (1.0 - covered) * d0)
    else {
        return f64::NAN;
    };
    let tail = &x[k..];
    let n: Vec<f64> = (0..tail.len()).map(|i| i as f64).collect();
    relaxation(&n, tail).map_or(f64::NAN, |f| f.n0)
}

/// The first k (generations after x_0) at which |x_∞ − x_k| ≤ `frac` |x_∞ − x_0|, linearly
/// interpolated between the generation before and the one at the crossing (so a pure
/// exponential gives n0 ln(1/frac) to second order in the step, not rounded up to an
/// integer). NaN when the series never comes that close or x_∞ − x_0 is 0.
pub fn time_to_fraction(x: &[f64], x_inf: f64, frac: f64) -> f64 {
    let Some(&x0) = x.first() else {
        return f64::NAN;
    };
    let d0 = (x_inf - x0).abs();
    if !(d0.is_finite() && d0 > 0.0) {
        return f64::NAN;
    }
    let r: Vec<f64> = x.iter().map(|v| (x_inf - v).abs() / d0).collect();
    for k in 1..r.len() {
        if r[k] <= frac {
            let (a, b) = (r[k - 1], r[k]);
            // Interpolate in log r where both are positive (exact for an exponential).
            let t = if a > 0.0 && b > 0.0 && a > b {
                (a.ln() - frac.ln()) / (a.ln() - b.ln())
            } else if a > b {
                (a - frac) / (a - b)
            } else {
                1.0
            };
            return (k - 1) as f64 + t.clamp(0.0, 1.0);
        }
    }
    f64::NAN
}

/// The shares of the distance to the steady state after which [`late_exponential`] fits
/// the approach: from half and from three quarters of it covered, so that a fast front
/// (the first cuts of the dense packing) is left out and the late approach is fitted.
pub const LATE_SHARES: [f64; 2] = [0.5, 0.75];

/// One exponential fitted to the late approach of `x` (x_0 the first generation of the
/// approach) towards `x_inf`: from the first generation k_s at which the share `covered`
/// of the initial distance is covered, |x_∞ − x_k| ≤ (1 − covered) |x_∞ − x_0|, the points
/// k ≥ k_s are fitted by [`relaxation`] as a function of k − k_s (its own asymptote, so a
/// steady mean slightly off does not bend the fit). For one exponential this is n0 for
/// every share; for a sum of exponentials, the slow time once the faster terms have
/// decayed by k_s. Returns the fit and k_s; None when the series never covers that share,
/// x_∞ − x_0 is 0, or fewer than four points are left.
pub fn late_exponential(x: &[f64], x_inf: f64, covered: f64) -> Option<(Relaxation, usize)> {
    let &x0 = x.first()?;
    let d0 = (x_inf - x0).abs();
    if !(d0.is_finite() && d0 > 0.0 && covered > 0.0 && covered < 1.0) {
        return None;
    }
    let left = 1.0 - covered;
    let ks = x.iter().position(|v| (x_inf - v).abs() <= left * d0)?;
    let tail = &x[ks..];
    let n: Vec<f64> = (0..tail.len()).map(|k| k as f64).collect();
    relaxation(&n, tail).map(|r| (r, ks))
}

/// x_n = x_∞ − a_fast exp(−n/n_fast) − a_slow exp(−n/n_slow), n_fast < n_slow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoExponentials {
    pub x_inf: f64,
    pub a_fast: f64,
    pub n_fast: f64,
    pub a_slow: f64,
    pub n_slow: f64,
    pub rss: f64,
}

/// Least squares of (x_∞, a1, a2) at fixed times (t1, t2): 3 × 3 normal equations solved
/// by Cramer's rule. None when they are singular.
fn two_exp_at(n: &[f64], x: &[f64], t1: f64, t2: f64) -> Option<TwoExponentials> {
    let b: Vec<[f64; 3]> = n
        .iter()
        .map(|&k| [1.0, -(-k / t1).exp(), -(-k / t2).exp()])
        .collect();
    let mut m = [[0.0; 3]; 3];
    let mut v = [0.0; 3];
    for (row, &y) in b.iter().zip(x) {
        for i in 0..3 {
            v[i] += row[i] * y;
            for j in 0..3 {
                m[i][j] += row[i] * row[j];
            }
        }
    }
    let p = solve3(m, v)?;
    let rss = b
        .iter()
        .zip(x)
        .map(|(row, y)| {
            let r = y - (p[0] + p[1] * row[1] + p[2] * row[2]);
            r * r
        })
        .sum();
    Some(TwoExponentials {
        x_inf: p[0],
        a_fast: p[1],
        n_fast: t1,
        a_slow: p[2],
        n_slow: t2,
        rss,
    })
}

/// The slow time must be at least this many times the fast one: two times closer than a
/// factor 2 are one exponential to the noise of a run, and the fit would trade amplitude
/// between them freely.
pub const TWO_EXP_MIN_RATIO: f64 = 2.0;

/// Least-squares fit of two exponentials: (log n_fast, log n_slow) on a grid over
/// [N0_MIN, N0_MAX_SPAN · span] with n_slow ≥ [`TWO_EXP_MIN_RATIO`] n_fast, refined by
/// alternating golden-section searches; the amplitudes and x_∞ linear at each pair. None
/// with fewer than six points.
pub fn two_exponentials(n: &[f64], x: &[f64]) -> Option<TwoExponentials> {
    if n.len() < 6 || n.len() != x.len() {
        return None;
    }
    let span = n.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = (N0_MIN.ln(), (N0_MAX_SPAN * span.max(1.0)).ln());
    let gap = TWO_EXP_MIN_RATIO.ln();
    const GRID: usize = 48;
    let step = (hi - lo) / GRID as f64;
    let fit = |u: f64, w: f64| -> Option<TwoExponentials> {
        if w < u + gap {
            return None;
        }
        two_exp_at(n, x, u.exp(), w.exp())
    };
    let mut best: Option<(f64, f64, TwoExponentials)> = None;
    for i in 0..=GRID {
        for j in 0..=GRID {
            let (u, w) = (lo + step * i as f64, lo + step * j as f64);
            if let Some(r) = fit(u, w) {
                if best.as_ref().is_none_or(|b| r.rss < b.2.rss) {
                    best = Some((u, w, r));
                }
            }
        }
    }
    let (mut u, mut w, mut r) = best?;
    let g = (5f64.sqrt() - 1.0) / 2.0;
    // Coordinate descent: golden section in one log time, then the other, shrinking.
    let mut width = step;
    for _ in 0..8 {
        for axis in 0..2 {
            let c0 = if axis == 0 { u } else { w };
            let (mut a, mut b) = (c0 - width, c0 + width);
            if axis == 0 {
                b = b.min(w - gap);
            } else {
                a = a.max(u + gap);
            }
            if b <= a {
                continue;
            }
            let eval = |c: f64| if axis == 0 { fit(c, w) } else { fit(u, c) };
            for _ in 0..40 {
                let c = b - g * (b - a);
                let d = a + g * (b - a);
                let rc = eval(c).map_or(f64::INFINITY, |f| f.rss);
                let rd = eval(d).map_or(f64::INFINITY, |f| f.rss);
                if rc < rd {
                    b = d;
                } else {
                    a = c;
                }
            }
            let c = 0.5 * (a + b);
            if let Some(f) = eval(c) {
                if f.rss < r.rss {
                    r = f;
                    if axis == 0 {
                        u = c;
                    } else {
                        w = c;
                    }
                }
            }
        }
        width *= 0.5;
    }
    Some(r)
}
