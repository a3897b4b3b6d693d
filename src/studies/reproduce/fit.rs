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
    let total: u64 = hist.iter().map(|h| h.1).sum();
    let mut bins: std::collections::BTreeMap<i64, u64> = Default::default();
    for &(m, c) in hist {
        if m == 0 || c == 0 {
            continue;
        }
        let k = ((m as f64).log2() * BINS_PER_OCTAVE + 1e-9).floor() as i64;
        *bins.entry(k).or_default() += c;
    }
    let mut out = MassDistribution {
        m: vec![],
        f: vec![],
        counts: vec![],
    };
    for (k, c) in bins {
        // Integer masses in [2^(k/B), 2^((k+1)/B)).
        let lo = (2f64.powf(k as f64 / BINS_PER_OCTAVE) - 1e-9)
            .ceil()
            .max(1.0);
        let hi = (2f64.powf((k + 1) as f64 / BINS_PER_OCTAVE) - 1e-9).ceil() - 1.0;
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
