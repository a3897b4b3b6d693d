//! `crumble analyse DIR`: the paper's observables from the run directories of a sweep
//! (`DIR/offlattice/mesh_<l>/seed_<s>/`, `DIR/lattice/...`), with uncertainties from the
//! spread over seeds, written as `analysis.json`, `REPORT.md`, `tables/*.csv` and
//! `plots/*.{svg,png,csv}` (one plot per figure of the paper; each plot's CSV holds every
//! series drawn).
//!
//! # Definitions (also written into REPORT.md)
//! - **Height h_n** (off-lattice): `height_mean_surface` of generation n (mean over columns
//!   one radius wide of the highest disc point): it is the filling height that sets the
//!   number of portions of the next cut, N_p ≈ h W / l², the quantity the paper's argument
//!   for d_f = 2 − α uses. `height_2com` is fitted the same way as a check (`alpha_2com`).
//! - **Relaxation**: h_n = h_∞ − A exp(−(n − n_s) / n0) fitted by least squares to
//!   generations n ≥ n_s of each run, n_s the generation of 1..G/4 farthest from the
//!   second-half mean (generation 0, the dense initial packing, is never on the
//!   exponential; n_s = 1 for a monotone approach). Lattice: the same form for
//!   `density_bulk` ν_n.
//! - **Steady state** of a run: generations n ≥ max(3 n0, G/2 + 1) (exp(−n/n0) < 5 %, and
//!   the second half of a run of G generations); every steady-state average is
//!   the mean over those generations.
//! - M/N_p = discs / `portions`, M/N_f = discs / `fragments`, N_f/N_p, per generation,
//!   then averaged over the steady state.
//! - **f(m)**: fragments of the steady-state generations of a run, log-binned
//!   ([`fit::BINS_PER_OCTAVE`] bins per factor 2), divided by the integers per bin and the
//!   total number of fragments.
//! - **τ**: minus the slope of log f against log m over the dust range 1 ≤ m ≤ (M/N_p)/10
//!   of the largest mesh of the sweep, per seed.
//! - **m_c**: the position of the maximum of m^τ f(m) (τ of the same seed) over
//!   m ≥ (M/N_p)/10, refined by a parabola in log–log (the paper's f̃ has its maximum at
//!   m = m_c); NaN when the maximum is at the edge of that range.
//! - **Box counting** (lattice): `boxcount_<last>.csv` of each run (bulk slab of the last
//!   generation, in the steady state), d_f = −slope of log N(ε) against log ε over
//!   2 ≤ ε ≤ l/2; `boxcount_d_f` is that of the largest mesh.
//! - **Exponents**: one least-squares power law per seed over every mesh of the sweep, then
//!   the mean ± standard error over the seeds ([`fit`]).

use super::fit::{self, Estimate};
use super::plots::{self, power_line, Panel, Series};
use crate::scene::Scene;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Who made the sweep, for the report.
#[derive(Clone, Debug, Default)]
pub struct Provenance {
    pub command: String,
    pub sweep_seconds: Option<f64>,
    pub jobs: Option<usize>,
}

/// One finished run, read back from its directory.
#[derive(Clone, Debug)]
pub struct Run {
    pub mesh: f64,
    pub seed: u64,
    pub generations: u32,
    pub width: f64,
    /// Discs or particles.
    pub size: f64,
    pub columns: BTreeMap<String, Vec<f64>>,
    /// (generation, mass, count).
    pub masses: Vec<(u32, u64, u64)>,
    /// Box counts of the last generation (lattice), (ε, boxes).
    pub boxcount: Option<Vec<(f64, f64)>>,
    pub seconds: f64,
}

fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .ok_or_else(|| format!("{}: empty", path.display()))?
        .split(',')
        .map(str::to_string)
        .collect();
    let mut rows = Vec::new();
    for (i, l) in lines.enumerate() {
        let row: Result<Vec<f64>, _> = l.split(',').map(|c| c.trim().parse::<f64>()).collect();
        rows.push(row.map_err(|e| format!("{}: line {}: {e}", path.display(), i + 2))?);
    }
    Ok((header, rows))
}

/// Read a finished run directory.
pub fn read_run(dir: &Path) -> Result<Run, String> {
    let text = std::fs::read_to_string(dir.join("scene.ron"))
        .map_err(|e| format!("{}: {e}", dir.join("scene.ron").display()))?;
    let scene = Scene::from_ron(&text).map_err(|e| format!("{}: {e}", dir.display()))?;
    let (mesh, seed, generations, width, size) = match &scene {
        Scene::OffLattice(s) => (
            s.mesh,
            s.seed,
            s.generations,
            s.width,
            s.discs.unwrap_or(0) as f64,
        ),
        Scene::Lattice(s) => (
            s.mesh as f64,
            s.seed,
            s.generations,
            s.width as f64,
            s.particles as f64,
        ),
    };
    let (header, rows) = read_csv(&dir.join("generations.csv"))?;
    let mut columns = BTreeMap::new();
    for (j, h) in header.iter().enumerate() {
        columns.insert(h.clone(), rows.iter().map(|r| r[j]).collect::<Vec<f64>>());
    }
    let (_, mrows) = read_csv(&dir.join("fragment_masses.csv"))?;
    let masses = mrows
        .iter()
        .map(|r| (r[0] as u32, r[1] as u64, r[2] as u64))
        .collect();
    let bc = dir.join(format!("boxcount_{generations:04}.csv"));
    let boxcount = if bc.exists() {
        Some(read_csv(&bc)?.1.iter().map(|r| (r[0], r[1])).collect())
    } else {
        None
    };
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("summary.json")).map_err(|e| e.to_string())?,
    )
    .map_err(|e| format!("{}: {e}", dir.join("summary.json").display()))?;
    let seconds = summary["seconds_total"]
        .as_f64()
        .or(summary["timing"]["wall_seconds"].as_f64())
        .unwrap_or(f64::NAN);
    Ok(Run {
        mesh,
        seed,
        generations,
        width,
        size,
        columns,
        masses,
        boxcount,
        seconds,
    })
}

/// Every finished run under `DIR/<model>/` (mesh ascending, then seed).
pub fn read_model(model_dir: &Path) -> Result<Vec<Run>, String> {
    let mut runs = Vec::new();
    if !model_dir.is_dir() {
        return Ok(runs);
    }
    for m in std::fs::read_dir(model_dir).map_err(|e| e.to_string())? {
        let m = m.map_err(|e| e.to_string())?.path();
        if !m.is_dir()
            || !m
                .file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("mesh_")
        {
            continue;
        }
        for s in std::fs::read_dir(&m).map_err(|e| e.to_string())? {
            let s = s.map_err(|e| e.to_string())?.path();
            let name = s.file_name().unwrap().to_string_lossy().into_owned();
            if s.is_dir() && name.starts_with("seed_") && s.join("summary.json").is_file() {
                runs.push(read_run(&s)?);
            }
        }
    }
    runs.sort_by(|a, b| a.mesh.total_cmp(&b.mesh).then(a.seed.cmp(&b.seed)));
    Ok(runs)
}

/// The relaxation fit of one column of a run and its steady-state window.
#[derive(Clone, Debug)]
pub struct Relaxed {
    /// Fitted to generations n ≥ `fit_start` as a function of n − `fit_start`.
    pub fit: Option<fit::Relaxation>,
    pub fit_start: usize,
    /// First generation of the steady state.
    pub steady_start: usize,
    pub relaxation_times: f64,
}

/// Shortest relaxation time that a run sampled once per generation resolves: at
/// n0 = 0.5 the transient is still exp(−2) = 14 % of its amplitude at n = 1; a faster one
/// is over before the first sample and its fitted n0 is a bound, not a measurement.
pub const N0_RESOLVED_MIN: f64 = 0.5;

/// Fit `values[n]` for n ≥ 1 and choose the steady window (see the module documentation).
/// An n0 below [`N0_RESOLVED_MIN`] or above the run's length is reported as NaN (the
/// asymptote is kept).
pub fn relax(values: &[f64]) -> Relaxed {
    let g = values.len().saturating_sub(1);
    let half = g / 2 + 1;
    // Start of the fit: the generation of 1..=G/4 farthest from the second-half mean. For a
    // monotone approach (the off-lattice h_n) that is generation 1; where the first cut of
    // the dense initial state overshoots and comes back (the lattice's ν_n dips at n = 1,
    // rises, then decays slowly) it is the turning point, so that the exponential follows
    // the approach to the steady state rather than the first cut's jump.
    let late = steady_mean(values, half);
    let fit_start = (1..=(g / 4).max(1).min(g))
        .max_by(|&a, &b| {
            (values[a] - late)
                .abs()
                .total_cmp(&(values[b] - late).abs())
                .then(b.cmp(&a))
        })
        .unwrap_or(1);
    let n: Vec<f64> = (fit_start..=g).map(|k| (k - fit_start) as f64).collect();
    let fit = fit::relaxation(&n, &values[fit_start.min(values.len())..]).map(|mut f| {
        if !(f.n0 >= N0_RESOLVED_MIN && f.n0 <= g as f64) {
            f.n0 = f64::NAN;
        }
        f
    });
    // The later of fit start + 3 n0 and the run's midpoint: a single exponential can miss a
    // slow tail, which the second half leaves out.
    let start = match fit {
        Some(f) if f.n0.is_finite() => (fit_start + (3.0 * f.n0).ceil() as usize).max(half),
        _ => half,
    };
    Relaxed {
        fit_start,
        steady_start: start.min(g.max(1)),
        relaxation_times: fit.map_or(f64::NAN, |f| g as f64 / f.n0),
        fit,
    }
}

fn steady_mean(v: &[f64], start: usize) -> f64 {
    let w: Vec<f64> = v[start.min(v.len())..]
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .collect();
    if w.is_empty() {
        f64::NAN
    } else {
        w.iter().sum::<f64>() / w.len() as f64
    }
}

/// Sum of `v[start..]`; NaN when that is empty (a column the run did not write).
fn sum_from(v: &[f64], start: usize) -> f64 {
    let w = &v[start.min(v.len())..];
    if w.is_empty() {
        f64::NAN
    } else {
        w.iter().sum()
    }
}

/// Σ num / Σ den over generations ≥ `start` (a count as a share of the fragments).
fn steady_share(num: &[f64], den: &[f64], start: usize) -> f64 {
    sum_from(num, start) / sum_from(den, start)
}

/// Steady-state mass histogram of a run: (mass, count) summed over generations ≥ start.
fn steady_histogram(run: &Run, start: usize) -> Vec<(u64, u64)> {
    let mut h: BTreeMap<u64, u64> = BTreeMap::new();
    for &(g, m, c) in &run.masses {
        if g as usize >= start {
            *h.entry(m).or_default() += c;
        }
    }
    h.into_iter().collect()
}

/// A quantity of the report: crumble's estimate beside the paper's value.
#[derive(Clone, Debug)]
pub struct Quantity {
    pub key: &'static str,
    pub what: &'static str,
    pub value: Estimate,
    pub paper: f64,
    /// The paper's uncertainty (0 when it gives none).
    pub paper_se: f64,
    pub paper_note: &'static str,
    pub fit_range: String,
    /// The same quantity over another range (the three largest meshes for an exponent,
    /// the second-largest mesh for τ and the box-counting dimension): a check of how much
    /// the choice of range moves it, beyond the statistical ±.
    pub alt: Option<(Estimate, String)>,
}

impl Quantity {
    /// (crumble − paper) / √(se² + paper_se²).
    pub fn sigmas(&self) -> f64 {
        let s = (self.value.se.powi(2) + self.paper_se.powi(2)).sqrt();
        (self.value.value - self.paper) / s
    }
    fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "value": finite(self.value.value),
            "se": finite(self.value.se),
            "seeds": self.value.n,
            "paper": self.paper,
            "paper_se": self.paper_se,
            "paper_note": self.paper_note,
            "difference_in_sigmas": finite(self.sigmas()),
            "fit_range": self.fit_range,
            "what": self.what,
            "other_range": self.alt.as_ref().map(|(e, r)| serde_json::json!({
                "value": finite(e.value), "se": finite(e.se), "range": r,
            })),
        })
    }
}

fn finite(x: f64) -> serde_json::Value {
    if x.is_finite() {
        serde_json::json!(x)
    } else {
        serde_json::Value::Null
    }
}

/// Per-seed values of a per-run quantity: `[seed][mesh index]`.
fn by_seed(meshes: &[f64], seeds: &[u64], value: &dyn Fn(f64, u64) -> f64) -> Vec<Vec<f64>> {
    seeds
        .iter()
        .map(|&s| meshes.iter().map(|&l| value(l, s)).collect())
        .collect()
}

fn uniq_sorted<T: PartialOrd + Copy>(v: impl Iterator<Item = T>) -> Vec<T> {
    let mut out: Vec<T> = Vec::new();
    for x in v {
        if !out.contains(&x) {
            out.push(x);
        }
    }
    out.sort_by(|a, b| a.partial_cmp(b).unwrap());
    out
}

/// Per-run results, keyed by (mesh bits, seed).
type PerRun = BTreeMap<(u64, u64), BTreeMap<&'static str, f64>>;

fn key(l: f64, s: u64) -> (u64, u64) {
    (l.to_bits(), s)
}

fn get(per: &PerRun, l: f64, s: u64, k: &str) -> f64 {
    per.get(&key(l, s))
        .and_then(|m| m.get(k))
        .copied()
        .unwrap_or(f64::NAN)
}

/// The analysis of one model's runs.
pub struct ModelAnalysis {
    pub model: &'static str,
    pub meshes: Vec<f64>,
    pub seeds: Vec<u64>,
    pub quantities: Vec<Quantity>,
    pub per_run: PerRun,
    pub system: String,
    pub json: serde_json::Value,
}

fn mesh_range(meshes: &[f64]) -> String {
    format!(
        "l = {}..{} ({} meshes)",
        crate::output::num(meshes[0]),
        crate::output::num(*meshes.last().unwrap()),
        meshes.len()
    )
}

/// Meshes of the alternative fit range: the three largest (None with fewer than 4 meshes).
const ALT_MESHES: usize = 3;

/// The last [`ALT_MESHES`] meshes and their per-seed values.
fn upper(meshes: &[f64], per_seed: &[Vec<f64>]) -> Option<(Vec<f64>, Vec<Vec<f64>>)> {
    if meshes.len() <= ALT_MESHES {
        return None;
    }
    let k = meshes.len() - ALT_MESHES;
    Some((
        meshes[k..].to_vec(),
        per_seed.iter().map(|y| y[k..].to_vec()).collect(),
    ))
}

fn exponent_quantity(
    key: &'static str,
    what: &'static str,
    meshes: &[f64],
    per_seed: &[Vec<f64>],
    paper: (f64, f64, &'static str),
) -> (Quantity, Estimate) {
    let (e, p) = fit::power_law_over_seeds(meshes, per_seed);
    let alt =
        upper(meshes, per_seed).map(|(m, y)| (fit::power_law_over_seeds(&m, &y).0, mesh_range(&m)));
    (
        Quantity {
            key,
            what,
            value: e,
            paper: paper.0,
            paper_se: paper.1,
            paper_note: paper.2,
            fit_range: mesh_range(meshes),
            alt,
        },
        p,
    )
}

/// Per-mesh mean ± se over seeds of a per-run value.
fn per_mesh(per: &PerRun, meshes: &[f64], seeds: &[u64], k: &str) -> Vec<Estimate> {
    meshes
        .iter()
        .map(|&l| fit::mean_se(&seeds.iter().map(|&s| get(per, l, s, k)).collect::<Vec<_>>()))
        .collect()
}

fn pts(meshes: &[f64], e: &[Estimate]) -> (Vec<(f64, f64)>, Vec<f64>) {
    (
        meshes.iter().zip(e).map(|(&l, e)| (l, e.value)).collect(),
        e.iter().map(|e| e.se).collect(),
    )
}

/// A line of slope `e` through the geometric means of the finite points (for drawing the
/// paper's exponent when the paper gives no prefactor).
pub fn anchored(points: &[(f64, f64)], e: f64, x0: f64, x1: f64) -> Vec<(f64, f64)> {
    let ok: Vec<&(f64, f64)> = points
        .iter()
        .filter(|p| p.0 > 0.0 && p.1 > 0.0 && p.1.is_finite())
        .collect();
    if ok.is_empty() {
        return vec![];
    }
    let lx = ok.iter().map(|p| p.0.ln()).sum::<f64>() / ok.len() as f64;
    let ly = ok.iter().map(|p| p.1.ln()).sum::<f64>() / ok.len() as f64;
    power_line((ly - e * lx).exp(), e, x0, x1)
}

fn csv_write(path: &Path, header: &str, rows: &[String]) -> Result<(), String> {
    let mut s = String::from(header);
    s.push('\n');
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    crate::output::write_atomic(path, s.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))
}

fn n(x: f64) -> String {
    crate::output::num(x)
}

/// The off-lattice analysis; writes its tables and plots under `out`.
pub fn offlattice(runs: &[Run], out: &Path) -> Result<ModelAnalysis, String> {
    let meshes = uniq_sorted(runs.iter().map(|r| r.mesh));
    let seeds = uniq_sorted(runs.iter().map(|r| r.seed));
    let mut per: PerRun = BTreeMap::new();
    let mut dists: BTreeMap<(u64, u64), fit::MassDistribution> = BTreeMap::new();
    let mut relax_rows = Vec::new();
    for r in runs {
        let col = |c: &str| r.columns.get(c).cloned().unwrap_or_default();
        let h = col("height_mean_surface");
        let rel = relax(&h);
        let rel2 = relax(&col("height_2com"));
        let st = rel.steady_start;
        let discs = col("discs");
        let portions = col("portions");
        let frags = col("fragments");
        let ratio = |a: &[f64], b: &[f64]| -> Vec<f64> {
            a.iter()
                .zip(b)
                .map(|(x, y)| if *y > 0.0 { x / y } else { f64::NAN })
                .collect()
        };
        let mut m = BTreeMap::new();
        let f = rel.fit;
        m.insert("h_inf", f.map_or(f64::NAN, |f| f.h_inf));
        m.insert("n0", f.map_or(f64::NAN, |f| f.n0));
        m.insert("h_inf_2com", rel2.fit.map_or(f64::NAN, |f| f.h_inf));
        m.insert("n0_2com", rel2.fit.map_or(f64::NAN, |f| f.n0));
        m.insert("relaxation_times", rel.relaxation_times);
        m.insert("steady_start", st as f64);
        m.insert("fit_start", rel.fit_start as f64);
        m.insert("generations", r.generations as f64);
        m.insert("h_steady", steady_mean(&h, st));
        m.insert(
            "solid_fraction",
            steady_mean(&col("solid_fraction_bulk"), st),
        );
        let pm = steady_mean(&ratio(&discs, &portions), st);
        m.insert("portion_mass", pm);
        m.insert("fragment_mass", steady_mean(&ratio(&discs, &frags), st));
        m.insert(
            "fragments_per_portion",
            steady_mean(&ratio(&frags, &portions), st),
        );
        m.insert("seconds", r.seconds);
        // Rest kinds of the steady state as shares of its fragments, the capped and
        // faulty outcomes as counts over every generation (the initial sedimentation,
        // generation 0, included), and the cost per disc and
        // generation (each generation's `seconds`: settling and cutting; generation 0,
        // the initial packing, left out).
        for (k, c) in [
            ("jammed_share", "jammed"),
            ("jammed_hooked_share", "jammed_hooked"),
            ("hanging_share", "hanging"),
            ("frozen_cap_share", "frozen_cap"),
            ("step_cap_share", "step_cap"),
        ] {
            m.insert(k, steady_share(&col(c), &frags, st));
        }
        for (k, c) in [
            ("frozen_cap_count", "frozen_cap"),
            ("step_cap_count", "step_cap"),
            ("violations", "violations"),
        ] {
            m.insert(k, sum_from(&col(c), 0));
        }
        m.insert(
            "seconds_per_disc_generation",
            sum_from(&col("seconds"), 1) / sum_from(&discs, 1),
        );
        let d = fit::log_binned(&steady_histogram(r, st));
        m.insert("tau", fit::dust_tau(&d, 1.0, pm / 10.0));
        dists.insert(key(r.mesh, r.seed), d);
        per.insert(key(r.mesh, r.seed), m);
        for (g, v) in h.iter().enumerate() {
            let fitted = f.map_or(f64::NAN, |f| {
                if g >= rel.fit_start {
                    f.h_inf - f.a * (-((g - rel.fit_start) as f64) / f.n0).exp()
                } else {
                    f64::NAN
                }
            });
            relax_rows.push(format!(
                "{},{},{g},{},{}",
                n(r.mesh),
                r.seed,
                n(*v),
                n(fitted)
            ));
        }
    }
    let lmax = *meshes.last().unwrap();
    // τ of each seed from the largest mesh; m_c of every run with its seed's τ.
    let taus: BTreeMap<u64, f64> = seeds
        .iter()
        .map(|&s| (s, get(&per, lmax, s, "tau")))
        .collect();
    let tau_of = |s: u64| taus.get(&s).copied().unwrap_or(f64::NAN);
    for &l in &meshes {
        for &s in &seeds {
            let pm = get(&per, l, s, "portion_mass");
            let mc = dists
                .get(&key(l, s))
                .map_or(f64::NAN, |d| fit::chunk_mass(d, tau_of(s), pm / 10.0));
            if let Some(m) = per.get_mut(&key(l, s)) {
                m.insert("m_c", mc);
            }
        }
    }
    let ps = |k: &str| by_seed(&meshes, &seeds, &|l, s| get(&per, l, s, k));
    let mut q = Vec::new();
    let (alpha, alpha_pref) = exponent_quantity(
        "alpha",
        "h_∞ ∝ l^α (Fig. 2)",
        &meshes,
        &ps("h_inf"),
        (0.327, 0.03, "best fit; ± from d_f = 1.67 ± 0.03"),
    );
    let (alpha2, _) = exponent_quantity(
        "alpha_2com",
        "α from height_2com (check)",
        &meshes,
        &ps("h_inf_2com"),
        (0.327, 0.03, "as α"),
    );
    let (z, z_pref) = exponent_quantity(
        "z",
        "n0 ∝ l^z (Fig. 2 inset)",
        &meshes,
        &ps("n0"),
        (1.0, 0.0, "z = 1"),
    );
    let alpha_seeds: Vec<f64> = ps("h_inf")
        .iter()
        .map(|y| fit::power_law(&meshes, y).map_or(f64::NAN, |p| 2.0 - p.exponent))
        .collect();
    let d_f = Quantity {
        key: "d_f",
        what: "d_f = 2 − α",
        value: fit::mean_se(&alpha_seeds),
        paper: 1.67,
        paper_se: 0.03,
        paper_note: "Eq. (3)",
        fit_range: mesh_range(&meshes),
        alt: alpha.alt.as_ref().map(|(e, r)| {
            (
                Estimate {
                    value: 2.0 - e.value,
                    ..*e
                },
                r.clone(),
            )
        }),
    };
    let (pme, _) = exponent_quantity(
        "portion_mass_exponent",
        "M/N_p ∝ l^d_f, portions counted in the cut",
        &meshes,
        &ps("portion_mass"),
        (1.67, 0.03, "= d_f"),
    );
    let (fme, fme_pref) = exponent_quantity(
        "fragment_mass_exponent",
        "M/N_f ∝ l (Fig. 3)",
        &meshes,
        &ps("fragment_mass"),
        (1.0, 0.0, "M/N_f ∝ l"),
    );
    let (fpp, _) = exponent_quantity(
        "fragments_per_portion_exponent",
        "N_f/N_p ∝ l^(d_f − 1), Eq. (4)",
        &meshes,
        &ps("fragments_per_portion"),
        (0.67, 0.03, "d_f − 1"),
    );
    let tau = Quantity {
        key: "tau",
        what: "dust exponent τ (Fig. 4)",
        value: fit::mean_se(&seeds.iter().map(|&s| tau_of(s)).collect::<Vec<_>>()),
        paper: 1.41,
        paper_se: 0.0,
        paper_note: "from d_f (2 − τ) = 1 with d_f = 1.695",
        fit_range: format!("l = {}, 1 ≤ m ≤ (M/N_p)/10", n(lmax)),
        alt: (meshes.len() > 1).then(|| {
            let l2 = meshes[meshes.len() - 2];
            (
                fit::mean_se(
                    &seeds
                        .iter()
                        .map(|&s| get(&per, l2, s, "tau"))
                        .collect::<Vec<_>>(),
                ),
                format!("l = {}", n(l2)),
            )
        }),
    };
    let mc_seed = ps("m_c");
    let (mce, mcp) = exponent_quantity(
        "m_c_exponent",
        "m_c ∝ l^d_f (Fig. 5)",
        &meshes,
        &mc_seed,
        (1.695, 0.0, "m_c = 0.304 l^1.695"),
    );
    let mc_pref = Quantity {
        key: "m_c_prefactor",
        what: "prefactor of m_c (Fig. 5)",
        value: mcp,
        paper: 0.304,
        paper_se: 0.0,
        paper_note: "m_c = 0.304 l^1.695",
        fit_range: format!("{}, meshes with an interior maximum", mesh_range(&meshes)),
        alt: upper(&meshes, &mc_seed)
            .map(|(m, y)| (fit::power_law_over_seeds(&m, &y).1, mesh_range(&m))),
    };
    let scaling: Vec<f64> = seeds
        .iter()
        .zip(&mc_seed)
        .map(|(&s, y)| {
            fit::power_law(&meshes, y).map_or(f64::NAN, |p| p.exponent * (2.0 - tau_of(s)))
        })
        .collect();
    let scaling_q = Quantity {
        key: "scaling_relation",
        what: "d_f (2 − τ), d_f = m_c exponent, Eq. (6)",
        value: fit::mean_se(&scaling),
        paper: 1.0,
        paper_se: 0.0,
        paper_note: "d_f (2 − τ) = 1",
        fit_range: "as m_c_exponent and tau".into(),
        alt: upper(&meshes, &mc_seed).map(|(m, y)| {
            let v: Vec<f64> = seeds
                .iter()
                .zip(&y)
                .map(|(&s, ys)| {
                    fit::power_law(&m, ys).map_or(f64::NAN, |p| p.exponent * (2.0 - tau_of(s)))
                })
                .collect();
            (
                fit::mean_se(&v),
                format!("m_c exponent over {}", mesh_range(&m)),
            )
        }),
    };
    let (sfe, _) = exponent_quantity(
        "solid_fraction_exponent",
        "bulk solid fraction ∝ l^(d_f − 2)",
        &meshes,
        &ps("solid_fraction"),
        (-0.33, 0.03, "implied: d_f − 2 with d_f = 1.67 ± 0.03"),
    );
    q.extend([
        alpha.clone(),
        alpha2,
        z.clone(),
        d_f,
        pme.clone(),
        fme.clone(),
        fpp,
        tau.clone(),
        mce.clone(),
        mc_pref,
        scaling_q,
        sfe.clone(),
    ]);

    // Tables.
    let tables = out.join("tables");
    let plots_dir = out.join("plots");
    for d in [&tables, &plots_dir] {
        std::fs::create_dir_all(d).map_err(|e| format!("{}: {e}", d.display()))?;
    }
    const RUN_KEYS: [&str; 25] = [
        "generations",
        "n0",
        "relaxation_times",
        "fit_start",
        "steady_start",
        "h_inf",
        "h_inf_2com",
        "n0_2com",
        "h_steady",
        "solid_fraction",
        "portion_mass",
        "fragment_mass",
        "fragments_per_portion",
        "tau",
        "m_c",
        "seconds",
        "jammed_share",
        "jammed_hooked_share",
        "hanging_share",
        "frozen_cap_share",
        "step_cap_share",
        "frozen_cap_count",
        "step_cap_count",
        "violations",
        "seconds_per_disc_generation",
    ];
    let rows: Vec<String> = runs
        .iter()
        .map(|r| {
            let mut s = format!("{},{}", n(r.mesh), r.seed);
            for k in RUN_KEYS {
                s.push(',');
                s.push_str(&n(get(&per, r.mesh, r.seed, k)));
            }
            s
        })
        .collect();
    csv_write(
        &tables.join("offlattice_runs.csv"),
        &format!("mesh,seed,{}", RUN_KEYS.join(",")),
        &rows,
    )?;
    csv_write(
        &tables.join("offlattice_relaxation.csv"),
        "mesh,seed,generation,height_mean_surface,fit",
        &relax_rows,
    )?;
    let mut mrows = Vec::new();
    for &l in &meshes {
        let mut s = n(l);
        for k in RUN_KEYS {
            let e = fit::mean_se(
                &seeds
                    .iter()
                    .map(|&sd| get(&per, l, sd, k))
                    .collect::<Vec<_>>(),
            );
            write!(s, ",{},{}", n(e.value), n(e.se)).unwrap();
        }
        mrows.push(s);
    }
    csv_write(
        &tables.join("offlattice_per_mesh.csv"),
        &format!(
            "mesh,{}",
            RUN_KEYS
                .iter()
                .map(|k| format!("{k},{k}_se"))
                .collect::<Vec<_>>()
                .join(",")
        ),
        &mrows,
    )?;

    // Plots.
    let (l0, l1) = (meshes[0], lmax);
    let mk = |k: &str| per_mesh(&per, &meshes, &seeds, k);
    let (hp, he) = pts(&meshes, &mk("h_inf"));
    let (np, ne) = pts(&meshes, &mk("n0"));
    plots::figure(
        &plots_dir.join("fig2_height"),
        &[
            Panel {
                title: "Fig. 2: asymptotic filling height".into(),
                x_label: "mesh size l (mean radii)".into(),
                y_label: "h_∞ (mean radii)".into(),
                log_x: true,
                log_y: true,
                series: vec![
                    Series::points("crumble, mean ± se over seeds", hp.clone(), he),
                    Series::line(
                        format!("fit α = {:.3} ± {:.3}", alpha.value.value, alpha.value.se),
                        power_line(alpha_pref.value, alpha.value.value, l0, l1),
                    ),
                    Series::paper(
                        "paper: α = 0.327 (slope only)",
                        anchored(&hp, 0.327, l0, l1),
                    ),
                ],
            },
            Panel {
                title: "Fig. 2 inset: relaxation time".into(),
                x_label: "mesh size l (mean radii)".into(),
                y_label: "n0 (generations)".into(),
                log_x: true,
                log_y: true,
                series: vec![
                    Series::points("crumble", np.clone(), ne),
                    Series::line(
                        format!("fit z = {:.2} ± {:.2}", z.value.value, z.value.se),
                        power_line(z_pref.value, z.value.value, l0, l1),
                    ),
                    Series::paper("paper: z = 1 (slope only)", anchored(&np, 1.0, l0, l1)),
                ],
            },
        ],
    )?;
    let (fp, fe) = pts(&meshes, &mk("fragment_mass"));
    let (pp, pe) = pts(&meshes, &mk("portion_mass"));
    plots::figure(
        &plots_dir.join("fig3_fragment_mass"),
        &[
            Panel {
                title: "Fig. 3: mean fragment mass, steady state".into(),
                x_label: "mesh size l (mean radii)".into(),
                y_label: "M/N_f (discs)".into(),
                log_x: true,
                log_y: true,
                series: vec![
                    Series::points("crumble", fp.clone(), fe),
                    Series::line(
                        format!("fit slope {:.3} ± {:.3}", fme.value.value, fme.value.se),
                        power_line(fme_pref.value, fme.value.value, l0, l1),
                    ),
                    Series::paper("paper: M/N_f ∝ l (slope only)", anchored(&fp, 1.0, l0, l1)),
                ],
            },
            Panel {
                title: "Eq. (3): mass per portion".into(),
                x_label: "mesh size l (mean radii)".into(),
                y_label: "M/N_p (discs)".into(),
                log_x: true,
                log_y: true,
                series: vec![
                    Series::points(
                        format!(
                            "crumble, slope {:.3} ± {:.3}",
                            pme.value.value, pme.value.se
                        ),
                        pp.clone(),
                        pe,
                    ),
                    Series::paper(
                        "paper: d_f = 1.67 (slope only)",
                        anchored(&pp, 1.67, l0, l1),
                    ),
                ],
            },
        ],
    )?;
    // Fig. 4: f(m) pooled over seeds per mesh, and the collapse.
    let mut f_series = Vec::new();
    let mut c_series = Vec::new();
    let tau_v = tau.value.value;
    let mcs = mk("m_c");
    for (i, &l) in meshes.iter().enumerate() {
        let mut h: BTreeMap<u64, u64> = BTreeMap::new();
        for r in runs.iter().filter(|r| r.mesh == l) {
            let st = get(&per, l, r.seed, "steady_start") as usize;
            for (m, c) in steady_histogram(r, st) {
                *h.entry(m).or_default() += c;
            }
        }
        let d = fit::log_binned(&h.into_iter().collect::<Vec<_>>());
        let p: Vec<(f64, f64)> = d.m.iter().copied().zip(d.f.iter().copied()).collect();
        f_series.push(Series::line(format!("l = {}", n(l)), p.clone()));
        let mc = mcs[i].value;
        if mc.is_finite() && tau_v.is_finite() {
            c_series.push(Series::line(
                format!("l = {}", n(l)),
                p.iter()
                    .map(|&(m, f)| (m / mc, m.powf(tau_v) * f))
                    .collect(),
            ));
        }
    }
    let anchor_f = f_series.last().and_then(|s| s.points.first().copied());
    let mmax = f_series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .fold(1.0, f64::max);
    if let Some((m1, f1)) = anchor_f {
        f_series.push(Series::paper(
            "paper: m^−1.41 dust (slope only)",
            power_line(f1 * m1.powf(1.41), -1.41, 1.0, mmax),
        ));
    }
    plots::figure(
        &plots_dir.join("fig4_mass_distribution"),
        &[
            Panel {
                title: "Fig. 4: fragment mass distribution, steady state".into(),
                x_label: "fragment mass m (discs)".into(),
                y_label: "f(m)".into(),
                log_x: true,
                log_y: true,
                series: f_series,
            },
            Panel {
                title: format!("Fig. 4 inset: collapse, τ = {tau_v:.3}, measured m_c"),
                x_label: "m / m_c".into(),
                y_label: "m^τ f(m)".into(),
                log_x: true,
                log_y: true,
                series: c_series,
            },
        ],
    )?;
    let (cp, ce) = pts(&meshes, &mcs);
    plots::figure(
        &plots_dir.join("fig5_chunk_mass"),
        &[Panel {
            title: "Fig. 5: chunk mass".into(),
            x_label: "mesh size l (mean radii)".into(),
            y_label: "m_c (discs)".into(),
            log_x: true,
            log_y: true,
            series: vec![
                Series::points("crumble", cp, ce),
                Series::line(
                    format!("fit {:.3} l^{:.3}", mcp.value, mce.value.value),
                    power_line(mcp.value, mce.value.value, l0, l1),
                ),
                Series::paper("paper: 0.304 l^1.695", power_line(0.304, 1.695, l0, l1)),
            ],
        }],
    )?;
    let (sp, se) = pts(&meshes, &mk("solid_fraction"));
    plots::figure(
        &plots_dir.join("solid_fraction"),
        &[Panel {
            title: "Steady-state bulk solid fraction".into(),
            x_label: "mesh size l (mean radii)".into(),
            y_label: "solid fraction".into(),
            log_x: true,
            log_y: true,
            series: vec![
                Series::points(
                    format!(
                        "crumble, slope {:.3} ± {:.3}",
                        sfe.value.value, sfe.value.se
                    ),
                    sp.clone(),
                    se,
                ),
                Series::paper(
                    "paper (implied): slope d_f − 2 = −0.33",
                    anchored(&sp, -0.33, l0, l1),
                ),
            ],
        }],
    )?;
    relaxation_plot(
        &plots_dir.join("height_relaxation"),
        runs,
        &meshes,
        "height_mean_surface",
        "Off-lattice: filling height h_n, mean over seeds",
        "h_n (mean radii)",
        &per,
        "h_inf",
    )?;
    let disc_counts = uniq_sorted(runs.iter().map(|r| r.size));
    let widths = uniq_sorted(runs.iter().map(|r| r.width));
    let system = format!(
        "N = {} discs, W = {}, {}, {} seeds",
        disc_counts
            .iter()
            .map(|x| n(*x))
            .collect::<Vec<_>>()
            .join("/"),
        widths.iter().map(|x| n(*x)).collect::<Vec<_>>().join("/"),
        mesh_range(&meshes),
        seeds.len()
    );
    let json = model_json("offlattice", &q, &per, &meshes, &seeds, &system, &RUN_KEYS);
    Ok(ModelAnalysis {
        model: "offlattice",
        meshes,
        seeds,
        quantities: q,
        per_run: per,
        system,
        json,
    })
}

#[allow(clippy::too_many_arguments)]
fn relaxation_plot(
    stem: &Path,
    runs: &[Run],
    meshes: &[f64],
    column: &str,
    title: &str,
    y_label: &str,
    per: &PerRun,
    inf_key: &str,
) -> Result<(), String> {
    let mut series = Vec::new();
    for &l in meshes {
        let rs: Vec<&Run> = runs.iter().filter(|r| r.mesh == l).collect();
        let g = rs
            .iter()
            .map(|r| r.columns[column].len())
            .min()
            .unwrap_or(0);
        let p: Vec<(f64, f64)> = (0..g)
            .map(|k| {
                (
                    k as f64,
                    rs.iter().map(|r| r.columns[column][k]).sum::<f64>() / rs.len() as f64,
                )
            })
            .collect();
        series.push(Series::line(format!("l = {}", n(l)), p));
        let inf = fit::mean_se(
            &rs.iter()
                .map(|r| get(per, l, r.seed, inf_key))
                .collect::<Vec<_>>(),
        );
        if inf.value.is_finite() && g > 1 {
            let mut a = Series::paper(
                format!("fitted asymptote (mean over seeds), l = {}", n(l)),
                vec![(1.0, inf.value), ((g - 1) as f64, inf.value)],
            );
            // One legend entry for all the asymptotes.
            a.legend = l == meshes[0];
            series.push(a);
        }
    }
    plots::figure(
        stem,
        &[Panel {
            title: title.into(),
            x_label: "generation n".into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            series,
        }],
    )
}

fn model_json(
    model: &str,
    q: &[Quantity],
    per: &PerRun,
    meshes: &[f64],
    seeds: &[u64],
    system: &str,
    run_keys: &[&str],
) -> serde_json::Value {
    let mut quantities = serde_json::Map::new();
    for x in q {
        quantities.insert(x.key.into(), x.json());
    }
    let runs: Vec<serde_json::Value> = meshes
        .iter()
        .flat_map(|&l| {
            seeds.iter().filter_map(move |&s| {
                let m = per.get(&key(l, s))?;
                let mut o = serde_json::Map::new();
                o.insert("mesh".into(), serde_json::json!(l));
                o.insert("seed".into(), serde_json::json!(s));
                for k in run_keys {
                    o.insert((*k).into(), finite(m.get(k).copied().unwrap_or(f64::NAN)));
                }
                Some(serde_json::Value::Object(o))
            })
        })
        .collect();
    // Every per-run value as mean ± standard error over the seeds, per mesh (as
    // tables/<model>_per_mesh.csv).
    let per_mesh: Vec<serde_json::Value> = meshes
        .iter()
        .map(|&l| {
            let mut o = serde_json::Map::new();
            o.insert("mesh".into(), serde_json::json!(l));
            for k in run_keys {
                let e = fit::mean_se(&seeds.iter().map(|&s| get(per, l, s, k)).collect::<Vec<_>>());
                o.insert(
                    (*k).into(),
                    serde_json::json!({"value": finite(e.value), "se": finite(e.se), "seeds": e.n}),
                );
            }
            serde_json::Value::Object(o)
        })
        .collect();
    serde_json::json!({
        "model": model,
        "system": system,
        "meshes": meshes,
        "seeds": seeds,
        "quantities": quantities,
        "runs": runs,
        "per_mesh": per_mesh,
    })
}

/// The lattice analysis; writes its tables and plots under `out`.
pub fn lattice(runs: &[Run], out: &Path) -> Result<ModelAnalysis, String> {
    let meshes = uniq_sorted(runs.iter().map(|r| r.mesh));
    let seeds = uniq_sorted(runs.iter().map(|r| r.seed));
    let lmax = *meshes.last().unwrap();
    let mut per: PerRun = BTreeMap::new();
    let mut bc_rows = Vec::new();
    for r in runs {
        let nu = r.columns.get("density_bulk").cloned().unwrap_or_default();
        let rel = relax(&nu);
        let mut m = BTreeMap::new();
        m.insert("nu_inf", rel.fit.map_or(f64::NAN, |f| f.h_inf));
        m.insert("n0", rel.fit.map_or(f64::NAN, |f| f.n0));
        m.insert("relaxation_times", rel.relaxation_times);
        m.insert("steady_start", rel.steady_start as f64);
        m.insert("fit_start", rel.fit_start as f64);
        m.insert("generations", r.generations as f64);
        m.insert("nu", steady_mean(&nu, rel.steady_start));
        m.insert(
            "h_steady",
            steady_mean(
                &r.columns
                    .get("height_mean_surface")
                    .cloned()
                    .unwrap_or_default(),
                rel.steady_start,
            ),
        );
        let d = r
            .boxcount
            .as_ref()
            .map_or(f64::NAN, |c| fit::box_dimension(c, 2.0, r.mesh / 2.0));
        m.insert("boxcount_d_f", d);
        m.insert("seconds", r.seconds);
        if let Some(c) = &r.boxcount {
            let slopes = fit::local_slopes(c);
            for (i, &(e, b)) in c.iter().enumerate() {
                let s = slopes.get(i).map_or(f64::NAN, |x| x.1);
                bc_rows.push(format!(
                    "{},{},{},{},{}",
                    n(r.mesh),
                    r.seed,
                    n(e),
                    n(b),
                    n(s)
                ));
            }
        }
        per.insert(key(r.mesh, r.seed), m);
    }
    let ps = |k: &str| by_seed(&meshes, &seeds, &|l, s| get(&per, l, s, k));
    let (nu_e, nu_p) = exponent_quantity(
        "nu_exponent",
        "steady bulk density ν ∝ l^(d_f − 2) (Fig. 7)",
        &meshes,
        &ps("nu"),
        (-0.387, 0.005, "Fig. 7"),
    );
    let bc = Quantity {
        key: "boxcount_d_f",
        what: "box-counting dimension below l (Fig. 8)",
        value: fit::mean_se(
            &seeds
                .iter()
                .map(|&s| get(&per, lmax, s, "boxcount_d_f"))
                .collect::<Vec<_>>(),
        ),
        paper: 1.5,
        paper_se: 0.1,
        paper_note: "Fig. 8",
        fit_range: format!("l = {}, 2 ≤ ε ≤ l/2 = {}", n(lmax), n(lmax / 2.0)),
        alt: (meshes.len() > 1).then(|| {
            let l2 = meshes[meshes.len() - 2];
            (
                fit::mean_se(
                    &seeds
                        .iter()
                        .map(|&s| get(&per, l2, s, "boxcount_d_f"))
                        .collect::<Vec<_>>(),
                ),
                format!("l = {}, 2 ≤ ε ≤ {}", n(l2), n(l2 / 2.0)),
            )
        }),
    };
    let (z, z_pref) = exponent_quantity(
        "z",
        "n0 ∝ l^z from the relaxation of ν",
        &meshes,
        &ps("n0"),
        (1.0, 0.0, "z = 1"),
    );
    let q = vec![nu_e.clone(), bc.clone(), z.clone()];

    let tables = out.join("tables");
    let plots_dir = out.join("plots");
    for d in [&tables, &plots_dir] {
        std::fs::create_dir_all(d).map_err(|e| format!("{}: {e}", d.display()))?;
    }
    const RUN_KEYS: [&str; 10] = [
        "generations",
        "n0",
        "relaxation_times",
        "fit_start",
        "steady_start",
        "nu_inf",
        "nu",
        "h_steady",
        "boxcount_d_f",
        "seconds",
    ];
    let rows: Vec<String> = runs
        .iter()
        .map(|r| {
            let mut s = format!("{},{}", n(r.mesh), r.seed);
            for k in RUN_KEYS {
                s.push(',');
                s.push_str(&n(get(&per, r.mesh, r.seed, k)));
            }
            s
        })
        .collect();
    csv_write(
        &tables.join("lattice_runs.csv"),
        &format!("mesh,seed,{}", RUN_KEYS.join(",")),
        &rows,
    )?;
    csv_write(
        &tables.join("lattice_boxcount.csv"),
        "mesh,seed,epsilon,boxes,local_slope_to_2epsilon",
        &bc_rows,
    )?;
    let (l0, l1) = (meshes[0], lmax);
    let (np_, ne) = pts(&meshes, &per_mesh(&per, &meshes, &seeds, "nu"));
    plots::figure(
        &plots_dir.join("fig7_density"),
        &[Panel {
            title: "Fig. 7: steady-state bulk density, lattice".into(),
            x_label: "mesh size l (lattice constants)".into(),
            y_label: "ν".into(),
            log_x: true,
            log_y: true,
            series: vec![
                Series::points("crumble, mean ± se over seeds", np_.clone(), ne),
                Series::line(
                    format!("fit slope {:.3} ± {:.3}", nu_e.value.value, nu_e.value.se),
                    power_line(nu_p.value, nu_e.value.value, l0, l1),
                ),
                Series::paper(
                    "paper: slope −0.387 (slope only)",
                    anchored(&np_, -0.387, l0, l1),
                ),
            ],
        }],
    )?;
    // Fig. 8: box counts (mean over seeds) and local slopes, per mesh.
    let mut counts_series = Vec::new();
    let mut slope_series = Vec::new();
    let mut eps_max: f64 = 2.0;
    for &l in &meshes {
        let rs: Vec<&Run> = runs
            .iter()
            .filter(|r| r.mesh == l && r.boxcount.is_some())
            .collect();
        if rs.is_empty() {
            continue;
        }
        let k = rs
            .iter()
            .map(|r| r.boxcount.as_ref().unwrap().len())
            .min()
            .unwrap();
        let mean: Vec<(f64, f64)> = (0..k)
            .map(|i| {
                let e = rs[0].boxcount.as_ref().unwrap()[i].0;
                let b = rs
                    .iter()
                    .map(|r| r.boxcount.as_ref().unwrap()[i].1)
                    .sum::<f64>()
                    / rs.len() as f64;
                (e, b)
            })
            .collect();
        eps_max = eps_max.max(mean.last().map_or(2.0, |p| p.0));
        slope_series.push(Series::line(
            format!("l = {}", n(l)),
            fit::local_slopes(&mean)
                .into_iter()
                .map(|(e, s)| (e / l, s))
                .collect(),
        ));
        counts_series.push(Series::line(format!("l = {}", n(l)), mean));
    }
    if let Some((e1, b1)) = counts_series.last().and_then(|s| s.points.get(1).copied()) {
        counts_series.push(Series::paper(
            "paper: d_f = 1.5 below l (slope only)",
            power_line(b1 * e1.powf(1.5), -1.5, 1.0, lmax),
        ));
    }
    slope_series.push(Series::paper(
        "paper: 1.5 below l",
        vec![(1.0 / lmax, 1.5), (1.0, 1.5)],
    ));
    plots::figure(
        &plots_dir.join("fig8_boxcount"),
        &[
            Panel {
                title: "Fig. 8: box counting, bulk slab, last generation".into(),
                x_label: "box size ε (lattice constants)".into(),
                y_label: "boxes N(ε)".into(),
                log_x: true,
                log_y: true,
                series: counts_series,
            },
            Panel {
                title: "local slopes log2 N(ε)/N(2ε)".into(),
                x_label: "√(ε·2ε) / l".into(),
                y_label: "local dimension".into(),
                log_x: true,
                log_y: false,
                series: slope_series,
            },
        ],
    )?;
    let (zp, ze) = pts(&meshes, &per_mesh(&per, &meshes, &seeds, "n0"));
    plots::figure(
        &plots_dir.join("lattice_relaxation_time"),
        &[Panel {
            title: "Lattice: relaxation time of ν".into(),
            x_label: "mesh size l (lattice constants)".into(),
            y_label: "n0 (generations)".into(),
            log_x: true,
            log_y: true,
            series: vec![
                Series::points("crumble", zp.clone(), ze),
                Series::line(
                    format!("fit z = {:.2} ± {:.2}", z.value.value, z.value.se),
                    power_line(z_pref.value, z.value.value, l0, l1),
                ),
                Series::paper("paper: z = 1 (slope only)", anchored(&zp, 1.0, l0, l1)),
            ],
        }],
    )?;
    relaxation_plot(
        &plots_dir.join("lattice_density_relaxation"),
        runs,
        &meshes,
        "density_bulk",
        "Lattice: bulk density ν_n, mean over seeds",
        "ν_n",
        &per,
        "nu_inf",
    )?;
    let _ = eps_max;
    let system = format!(
        "N = {} particles, W = {}, {}, {} seeds",
        uniq_sorted(runs.iter().map(|r| r.size))
            .iter()
            .map(|x| n(*x))
            .collect::<Vec<_>>()
            .join("/"),
        uniq_sorted(runs.iter().map(|r| r.width))
            .iter()
            .map(|x| n(*x))
            .collect::<Vec<_>>()
            .join("/"),
        mesh_range(&meshes),
        seeds.len()
    );
    let json = model_json("lattice", &q, &per, &meshes, &seeds, &system, &RUN_KEYS);
    Ok(ModelAnalysis {
        model: "lattice",
        meshes,
        seeds,
        quantities: q,
        per_run: per,
        system,
        json,
    })
}

fn fmt_est(v: f64, se: f64) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    // Digits from the uncertainty: two significant digits of se.
    let digits = if se.is_finite() && se > 0.0 {
        ((-se.log10()).floor() as i32 + 1).clamp(0, 6) as usize
    } else {
        3
    };
    if se.is_finite() {
        format!("{v:.digits$} ± {se:.digits$}")
    } else {
        format!("{v:.digits$} (one seed: no ±)")
    }
}

const DEFINITIONS: &str = "\
- **Uncertainties**: every quantity is estimated once per seed (an independent run of the \
whole mesh series) and quoted as the mean over seeds ± its standard error s/√S. For Gaussian \
per-seed estimates this covers the truth with probability 1/√3 = 58 % for S = 3 seeds, 64 % \
for 6 (Student's t with S − 1 degrees of freedom inside ±1); `tests/reproduce_fits.rs` \
checks that rate on synthetic data. The difference column is (crumble − paper) / \
√(se² + se_paper²), se_paper = 0 where the paper gives no uncertainty.
- **Exponents**: a least-squares power law (log–log) per seed over every mesh of the sweep.
- **Height h_n** (off-lattice): `height_mean_surface` (mean over columns one radius wide \
of the highest disc point), the filling height that sets the number of portions of the \
next cut, N_p ≈ h W / l², on which the paper's d_f = 2 − α rests; `height_2com` is fitted \
the same way as a check (`alpha_2com`).
- **Relaxation**: h_n = h_∞ − A exp(−(n − n_s)/n0) by least squares over generations \
n ≥ n_s of each run; n0 by a scan and golden-section search, (h_∞, A) linear at each n0. \
Generation 0, the dense initial packing, is never on the exponential; n_s is the \
generation of 1..G/4 farthest from the second-half mean: 1 for a monotone approach (the \
off-lattice h_n), the turning point where the first cut overshoots and comes back (the \
lattice's ν_n dips at n = 1, rises, then decays). Lattice: the same form for the bulk \
density ν_n. The runs table gives n_s (\"fit from\").
- **Steady state** of a run of G generations: n ≥ max(n_s + 3 n0, G/2 + 1), after three \
relaxation times and in the second half of the run (a single exponential can miss a slow \
tail: the lattice's ν_n drops with n0 ≈ 10 at every l, then creeps for ~l generations). \
Steady-state values are means over it. A fitted n0 below 0.5 (the transient is over \
before generation 1) or longer than the run is not a measurement: it is shown as \"not \
resolved\", left out of the z fit, and the steady state is then the second half.
- M/N_p = discs / `portions`, M/N_f = discs / `fragments`, N_f/N_p = `fragments` / \
`portions`, per generation, then averaged over the steady state; the bulk solid fraction \
is `solid_fraction_bulk` (slab 0.25 h ≤ y ≤ 0.75 h).
- **f(m)**: fragments of the steady-state generations, log-binned (4 bins per factor 2), \
divided by the integer masses in the bin and the total number of fragments.
- **τ**: minus the slope of log f against log m over the dust range 1 ≤ m ≤ (M/N_p)/10 \
at the largest mesh.
- **m_c**: the position of the maximum of m^τ f(m) (τ of the same seed) over \
m ≥ (M/N_p)/10, refined by a parabola in log–log; the paper's f̃(x) has its maximum at \
x = 1. Meshes where the maximum lies at the edge of the range give no m_c.
- **scaling_relation**: d_f (2 − τ) per seed with d_f the m_c exponent (the paper's 1.695).
- **Box counting** (lattice): the bulk slab of the last generation (`boxcount_<last>.csv`), \
d_f = −slope of log N(ε) against log ε over 2 ≤ ε ≤ l/2 at the largest mesh.
";

/// `crumble analyse DIR`: read both models' runs, write everything into `out`
/// (analysis.json, REPORT.md, tables/, plots/). `extra_report`: also write REPORT.md
/// there, its links pointing into `out`.
pub fn analyse_into(
    dir: &Path,
    out: &Path,
    prov: &Provenance,
    extra_report: Option<&Path>,
) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let off_runs = read_model(&dir.join("offlattice"))?;
    let lat_runs = read_model(&dir.join("lattice"))?;
    if off_runs.is_empty() && lat_runs.is_empty() {
        return Err(format!(
            "{}: no finished runs under offlattice/ or lattice/ (run `crumble sweep` first)",
            dir.display()
        ));
    }
    let mut models = Vec::new();
    if !off_runs.is_empty() {
        models.push(offlattice(&off_runs, out)?);
    }
    if !lat_runs.is_empty() {
        models.push(lattice(&lat_runs, out)?);
    }
    // What made the runs, if `crumble reproduce` did.
    let mut prov = prov.clone();
    if prov.sweep_seconds.is_none() {
        if let Ok(t) = std::fs::read_to_string(dir.join("reproduce.json")) {
            if let Ok(v) = serde_json::from_str::<serde_json::Value>(&t) {
                prov.sweep_seconds = v["sweep_seconds"].as_f64();
                prov.jobs = v["jobs"].as_u64().map(|j| j as usize);
                if let Some(c) = v["command"].as_str() {
                    prov.command = format!("{c}`, then `{}", prov.command);
                }
            }
        }
    }
    let prov = &prov;
    let mut json = serde_json::Map::new();
    json.insert("definitions".into(), serde_json::json!(DEFINITIONS));
    for m in &models {
        json.insert(m.model.into(), m.json.clone());
    }
    json.insert("command".into(), serde_json::json!(prov.command));
    json.insert(
        "sweep_seconds".into(),
        serde_json::json!(prov.sweep_seconds),
    );
    let text = serde_json::to_string_pretty(&serde_json::Value::Object(json)).unwrap() + "\n";
    crate::output::write_atomic(&out.join("analysis.json"), text.as_bytes())
        .map_err(|e| e.to_string())?;
    let sweeps: Vec<String> = ["offlattice", "lattice"]
        .iter()
        .filter(|m| dir.join(m).join("sweep.ron").exists())
        .map(|m| format!("`{}`", dir.join(m).join("sweep.ron").display()))
        .collect();
    let report = |link: &str| report_md(&models, prov, &sweeps, link, &off_runs, &lat_runs);
    crate::output::write_atomic(&out.join("REPORT.md"), report("").as_bytes())
        .map_err(|e| e.to_string())?;
    if let Some(p) = extra_report {
        let base = p
            .parent()
            .filter(|b| !b.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let link = relative(base, out);
        crate::output::write_atomic(p, report(&link).as_bytes()).map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// `crumble analyse DIR` writing into DIR itself.
pub fn analyse(dir: &Path, prov: &Provenance) -> Result<(), String> {
    analyse_into(dir, dir, prov, None)
}

/// Path of `to` relative to the folder `from` (both made absolute), with a trailing `/`.
fn relative(from: &Path, to: &Path) -> String {
    let abs = |p: &Path| -> PathBuf {
        std::fs::canonicalize(p).unwrap_or_else(|_| std::env::current_dir().unwrap().join(p))
    };
    let (a, b) = (abs(from), abs(to));
    let ac: Vec<_> = a.components().collect();
    let bc: Vec<_> = b.components().collect();
    let common = ac.iter().zip(&bc).take_while(|(x, y)| x == y).count();
    let mut p = PathBuf::new();
    for _ in common..ac.len() {
        p.push("..");
    }
    for c in &bc[common..] {
        p.push(c);
    }
    let s = p.to_string_lossy().into_owned();
    if s.is_empty() {
        s
    } else {
        s + "/"
    }
}

fn report_md(
    models: &[ModelAnalysis],
    prov: &Provenance,
    sweeps: &[String],
    link: &str,
    off_runs: &[Run],
    lat_runs: &[Run],
) -> String {
    let mut md = String::new();
    writeln!(md, "# crumble against the paper\n").unwrap();
    writeln!(
        md,
        "Written by `crumble analyse` from the runs of {} (made by `{}`). Paper: Wolf et al., \
Powders and Grains 2009. Timings are of the project's 2-core machine, which other jobs \
shared (loaded): they are not benchmarks.\n",
        if sweeps.is_empty() {
            "the sweep".into()
        } else {
            sweeps.join(" and ")
        },
        prov.command
    )
    .unwrap();
    if let Some(s) = prov.sweep_seconds {
        writeln!(
            md,
            "Sweeps: {s:.0} s wall time{} (including any runs skipped as already finished).\n",
            prov.jobs
                .map_or(String::new(), |j| format!(", {j} runs at a time"))
        )
        .unwrap();
    }
    let cpu: f64 = off_runs.iter().chain(lat_runs).map(|r| r.seconds).sum();
    writeln!(md, "Sum of the runs' own wall times: {cpu:.0} s.\n").unwrap();
    writeln!(md, "## Results\n").unwrap();
    writeln!(md, "| model | quantity | key | paper | crumble | (crumble − paper)/σ | fit range | crumble, other range (check) | system | command |").unwrap();
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|").unwrap();
    for m in models {
        for q in &m.quantities {
            let paper = if q.paper_se > 0.0 {
                format!("{} ± {}", q.paper, q.paper_se)
            } else {
                format!("{}", q.paper)
            };
            let sig = q.sigmas();
            let alt = q.alt.as_ref().map_or("–".to_string(), |(e, r)| {
                format!("{} ({r})", fmt_est(e.value, e.se))
            });
            writeln!(
                md,
                "| {} | {} | `{}` | {} ({}) | {} | {} | {} | {} | {} | `{}` |",
                m.model,
                q.what,
                q.key,
                paper,
                q.paper_note,
                fmt_est(q.value.value, q.value.se),
                if sig.is_finite() {
                    format!("{sig:+.1}")
                } else {
                    "n/a".into()
                },
                q.fit_range,
                alt,
                m.system,
                prov.command
            )
            .unwrap();
        }
    }
    writeln!(md, "\n## Definitions\n\n{DEFINITIONS}").unwrap();
    writeln!(md, "## Runs: relaxation times run\n").unwrap();
    writeln!(md, "Generations / n0 of each run (n0 fitted to that run), and the first steady-state generation. \"not resolved\": the fitted n0 is below 0.5 (the transient is over by generation 1) or longer than the run.\n").unwrap();
    writeln!(
        md,
        "| model | mesh | seed | generations | n0 | relaxation times run | fit from | steady from | wall s |"
    )
    .unwrap();
    writeln!(md, "|---|---|---|---|---|---|---|---|---|").unwrap();
    for m in models {
        for &l in &m.meshes {
            for &s in &m.seeds {
                let g = |k| get(&m.per_run, l, s, k);
                if !m.per_run.contains_key(&key(l, s)) {
                    continue;
                }
                writeln!(
                    md,
                    "| {} | {} | {} | {} | {} | {} | {} | {} | {:.1} |",
                    m.model,
                    n(l),
                    s,
                    g("generations"),
                    if g("n0").is_finite() {
                        format!("{:.2}", g("n0"))
                    } else {
                        "not resolved".into()
                    },
                    if g("relaxation_times").is_finite() {
                        format!("{:.1}", g("relaxation_times"))
                    } else {
                        "–".into()
                    },
                    g("fit_start"),
                    g("steady_start"),
                    g("seconds")
                )
                .unwrap();
            }
        }
    }
    writeln!(md, "\n## Plots\n").unwrap();
    writeln!(md, "Each plot is an SVG and a PNG; the CSV beside it holds every series drawn (`panel,series,x,y,y_se`). Tables of every run and mesh: `{link}tables/`. The paper's lines are dashed black; where the paper gives only an exponent, its line has the paper's slope through the geometric mean of crumble's points.\n").unwrap();
    let figs: &[(&str, &str)] = &[
        ("fig2_height", "Fig. 2: h_∞(l) and n0(l), off-lattice"),
        (
            "height_relaxation",
            "h_n against n for every mesh, off-lattice",
        ),
        ("fig3_fragment_mass", "Fig. 3: M/N_f(l), and M/N_p(l)"),
        ("fig4_mass_distribution", "Fig. 4: f(m, l) and its collapse"),
        ("fig5_chunk_mass", "Fig. 5: m_c(l)"),
        (
            "solid_fraction",
            "steady-state bulk solid fraction, off-lattice",
        ),
        ("fig7_density", "Fig. 7: ν(l), lattice"),
        (
            "fig8_boxcount",
            "Fig. 8: box counting and local slopes, lattice",
        ),
        ("lattice_relaxation_time", "n0(l), lattice"),
        (
            "lattice_density_relaxation",
            "ν_n against n for every mesh, lattice",
        ),
    ];
    let has_off = models.iter().any(|m| m.model == "offlattice");
    let has_lat = models.iter().any(|m| m.model == "lattice");
    for (stem, what) in figs {
        let lat =
            stem.starts_with("fig7") || stem.starts_with("fig8") || stem.starts_with("lattice");
        if (lat && !has_lat) || (!lat && !has_off) {
            continue;
        }
        writeln!(md, "### {what}\n\n![{what}]({link}plots/{stem}.png)\n\n(`{link}plots/{stem}.svg`, `{link}plots/{stem}.csv`)\n").unwrap();
    }
    writeln!(md, "## Where crumble and the paper differ\n").unwrap();
    let mut any = false;
    for m in models {
        for q in &m.quantities {
            let s = q.sigmas();
            if s.is_finite() && s.abs() > 2.0 {
                any = true;
                writeln!(
                    md,
                    "- {} `{}`: crumble {} against the paper's {} ({:+.1} σ).",
                    m.model,
                    q.key,
                    fmt_est(q.value.value, q.value.se),
                    q.paper,
                    s
                )
                .unwrap();
            } else if !s.is_finite() {
                any = true;
                writeln!(md, "- {} `{}`: no uncertainty could be estimated (too few seeds or meshes with a value).", m.model, q.key).unwrap();
            }
        }
    }
    if !any {
        writeln!(
            md,
            "No quantity differs by more than 2 combined standard errors."
        )
        .unwrap();
    }
    writeln!(
        md,
        "\nPossible reasons, as hypotheses to test rather than findings: (1) system size — the \
quick profile's containers are a few tens of meshes wide and the largest meshes have only a \
few portions per row, so h_∞ and the chunk statistics at large l carry finite-size effects \
the paper's 10^6-disc / 2^26-site systems do not; (2) the settling rule's open details \
(crumble's pivot about the outermost supporting contact, the own-disc pivot, jammed \
fragments left in place: README, \"The settling rule\"), which change how loose the packing \
gets; (3) the fit ranges and the definitions above (τ's dust range, m_c as the maximum of \
m^τ f, box counting up to l/2), which the paper does not state; (4) few seeds: with 3 seeds \
the ± is itself uncertain by about 50 %, and a 2–3 σ difference is not rare; (5) the ± is \
statistical only (the spread over seeds): where the \"other range\" column moves a value by \
more than its ±, the choice of range (corrections to scaling at small l, finite width at \
large l) dominates, and a difference of many σ from the paper may be within that systematic \
spread."
    )
    .unwrap();
    md
}
