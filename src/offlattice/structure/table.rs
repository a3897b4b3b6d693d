//! `crumble structure --table RUNDIR...`: the fractal dimension of the packing from every
//! estimator, over a set of run directories of different meshes, side by side.
//!
//! Off-lattice run directories (grouped by mesh l; the steady state is the second half of
//! the generations, g ≥ G/2):
//! - **2 − α**: h_∞ per run is the mean `height_mean_surface` of `generations.csv` over the
//!   steady state; α the slope of ln h_∞ (mean over the runs of a mesh) against ln l.
//! - **2 + β**: the same from the bulk: φ, the steady-state mean `solid_fraction_bulk`,
//!   against l, φ ∝ l^β = l^{d_f − 2} (the off-lattice twin of the lattice's ν).
//! - **m_c(l)**: the chunk mass of a run is the mass-weighted mean fragment mass over the
//!   steady state's fragments (`fragment_masses.csv`), m_c = Σ m² n(m) / Σ m n(m): for
//!   f(m) = m^−τ f̃(m / m_c) with τ < 2 it is proportional to m_c, whatever τ, and dominated
//!   by the chunks; d_f the slope of ln m_c against ln l.
//! - **box counting, sandbox, mass–radius**: [`super::report`] on the run's snapshots of the
//!   steady state, pooled; per mesh the mean over the runs. Its ± is the larger of the
//!   standard error over the runs and the mean standard error of the fits.
//!
//! Lattice run directories: the box counts `boxcount_NNNN.csv` of the steady-state
//! snapshots averaged, fitted over ε from 1 to l; the bulk density ν (`density_bulk`,
//! steady-state mean) against l, ν ∝ l^{d_f − 2}.

use super::report::{self, run_info, snapshot_generations, RunInfo, Selection};
use super::{fit_line, fit_loglog, local_slopes, Fit};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Paper: d_f = 2 − α = 1.67 ± 0.03 (α = 0.327) and m_c = 0.304 l^1.695.
pub const PAPER_2_MINUS_ALPHA: (f64, f64) =
    (crate::core::paper::D_F.value, crate::core::paper::D_F.se);
pub const PAPER_CHUNK_EXPONENT: f64 = crate::core::paper::M_C_EXPONENT.value;

fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let text = crate::io::input::read_text(path, "table")?;
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let rows = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|v| v.trim().parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    Ok((header, rows))
}

fn column(path: &Path, name: &str, first_gen: u32) -> Result<Vec<f64>, String> {
    let (h, rows) = read_csv(path)?;
    let c = h
        .iter()
        .position(|x| x == name)
        .ok_or_else(|| format!("{}: no column `{name}`", path.display()))?;
    Ok(rows
        .iter()
        .filter(|r| r[0] >= first_gen as f64)
        .map(|r| r[c])
        .collect())
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Standard error of the mean (NaN for one value).
fn sem(v: &[f64]) -> f64 {
    let n = v.len() as f64;
    if v.len() < 2 {
        return f64::NAN;
    }
    let m = mean(v);
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt()
}

/// Mass-weighted mean fragment mass over generations ≥ first_gen.
pub fn chunk_mass(dir: &Path, first_gen: u32) -> Result<f64, String> {
    let (_, rows) = read_csv(&dir.join("fragment_masses.csv"))?;
    let (mut s1, mut s2) = (0.0, 0.0);
    for r in rows.iter().filter(|r| r[0] >= first_gen as f64) {
        s1 += r[1] * r[2];
        s2 += r[1] * r[1] * r[2];
    }
    Ok(s2 / s1)
}

fn seconds_total(dir: &Path) -> f64 {
    crate::io::input::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        // `timing.wall_seconds`; `seconds_total` in run directories of older crumbles.
        .and_then(|v| {
            v["timing"]["wall_seconds"]
                .as_f64()
                .or_else(|| v.get("seconds_total").and_then(|x| x.as_f64()))
        })
        .unwrap_or(f64::NAN)
}

struct OffRun {
    dir: PathBuf,
    info: RunInfo,
    overrides: Vec<String>,
    h_inf: f64,
    /// Steady-state mean `solid_fraction_bulk`.
    phi: f64,
    m_c: f64,
    seconds: f64,
    rep: report::StructureReport,
}

struct LatRun {
    dir: PathBuf,
    info: RunInfo,
    overrides: Vec<String>,
    nu: f64,
    boxfit: Option<Fit>,
}

fn overrides(dir: &Path) -> Vec<String> {
    crate::io::input::read_to_string(dir.join("scene.ron"))
        .unwrap_or_default()
        .lines()
        .filter_map(|l| l.strip_prefix("// Override: ").map(str::to_string))
        .collect()
}

fn pm(v: f64, e: f64, d: usize) -> String {
    if e.is_finite() {
        format!("{v:.d$} ± {e:.d$}")
    } else {
        format!("{v:.d$}")
    }
}

/// Fit with ± as described in the module header: mean over runs of fitted slopes.
fn combine(fits: &[Option<Fit>]) -> Option<(f64, f64, f64, f64)> {
    let f: Vec<&Fit> = fits.iter().flatten().collect();
    if f.is_empty() {
        return None;
    }
    let s: Vec<f64> = f.iter().map(|x| x.slope).collect();
    let fit_se = mean(&f.iter().map(|x| x.slope_se).collect::<Vec<_>>());
    let se = match (sem(&s), fit_se) {
        (a, b) if a.is_finite() && b.is_finite() => a.max(b),
        (a, _) if a.is_finite() => a,
        (_, b) => b,
    };
    let lo = f.iter().map(|x| x.x_min).fold(f64::INFINITY, f64::min);
    let hi = f.iter().map(|x| x.x_max).fold(f64::NEG_INFINITY, f64::max);
    Some((mean(&s), se, lo, hi))
}

/// Local slopes are read from two diameters on: below, the sandbox's M(R) oscillates with
/// the shells of neighbours (the contact peak of g at r = 2, the next near 4), which are
/// the packing of discs, not its fractal structure.
pub const LOCAL_SLOPE_FROM: f64 = 4.0;

/// Smallest local slope at x in [[`LOCAL_SLOPE_FROM`], l].
fn smallest_slope(slopes: &[(f64, f64)], mesh: f64) -> f64 {
    slopes
        .iter()
        .filter(|p| p.0 >= LOCAL_SLOPE_FROM && p.0 <= mesh)
        .map(|p| p.1)
        .fold(f64::NAN, f64::min)
}

fn cell(c: Option<(f64, f64, f64, f64)>) -> String {
    match c {
        Some((v, e, lo, hi)) => format!("{} | {:.3}–{:.3}", pm(v, e, 3), lo, hi),
        None => "— | —".into(),
    }
}

/// Build the Markdown table over the run directories; each off-lattice run's structure is
/// also written to `RUNDIR/structure/`. `command` is the table's own command line.
/// Files of `RUNDIR/structure/` copied by [`copy_plots`] (the small ones).
pub const COPIED: &[&str] = &[
    "boxcount.csv",
    "boxcount.svg",
    "boxcount_slopes.svg",
    "sandbox.csv",
    "sandbox.svg",
    "sandbox_slopes.svg",
    "mass_radius_bins.csv",
    "mass_radius.svg",
    "pair_correlation.csv",
    "pair_correlation.svg",
    "coordination.csv",
    "coordination.svg",
    "porosity.csv",
    "porosity.svg",
];

/// Copy the small files of the `structure/` of the first run directory of each mesh (in
/// the order given) into `dest/<run directory name>/`.
pub fn copy_plots(dirs: &[PathBuf], dest: &Path) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    let mut seen = Vec::new();
    for d in dirs {
        let src = d.join("structure");
        if !src.join("structure.json").exists() {
            continue;
        }
        let mesh = run_info(d)?.mesh;
        if seen.contains(&mesh.to_bits()) {
            continue;
        }
        seen.push(mesh.to_bits());
        let name = d.file_name().map(|n| n.to_owned()).unwrap_or_default();
        let to = dest.join(name);
        std::fs::create_dir_all(&to).map_err(|e| format!("{}: {e}", to.display()))?;
        for f in COPIED {
            if let Ok(bytes) = crate::io::input::read(src.join(f)) {
                crate::io::output::write_atomic(&to.join(f), &bytes)
                    .map_err(|e| format!("{}: {e}", to.display()))?;
            }
        }
        out.push(to);
    }
    Ok(out)
}

pub fn table(
    dirs: &[PathBuf],
    contact_tol: f64,
    command: &str,
    notes: &[String],
) -> Result<String, String> {
    let stamp = crate::io::output::Stamp::start();
    let (off, lat) = read_runs(dirs, contact_tol)?;
    let mut md = header(command, notes, &off, &lat);
    let meshes = by_mesh(&off);
    if !meshes.is_empty() {
        off_estimators(&mut md, &meshes);
        off_per_mesh(&mut md, &meshes);
    }
    if !lat.is_empty() {
        lattice(&mut md, &lat);
    }
    Ok(stamp.stamp(&md))
}

/// Each run directory read back and measured, by model.
fn read_runs(dirs: &[PathBuf], contact_tol: f64) -> Result<(Vec<OffRun>, Vec<LatRun>), String> {
    let mut off: Vec<OffRun> = Vec::new();
    let mut lat: Vec<LatRun> = Vec::new();
    for dir in dirs {
        let info = run_info(dir)?;
        let g0 = info.generations.div_ceil(2);
        let gen_csv = dir.join("generations.csv");
        if info.model == "OffLattice" {
            let h = column(&gen_csv, "height_mean_surface", g0)?;
            let phi = column(&gen_csv, "solid_fraction_bulk", g0)?;
            let rep = report::measure(
                dir,
                Selection::Range(g0, info.generations),
                contact_tol,
                &|| Ok(()),
            )?;
            eprintln!("{}: {}", dir.display(), report::summary(&rep));
            off.push(OffRun {
                dir: dir.clone(),
                overrides: overrides(dir),
                h_inf: mean(&h),
                phi: mean(&phi),
                m_c: chunk_mass(dir, g0)?,
                seconds: seconds_total(dir),
                info,
                rep,
            });
        } else if info.model.eq_ignore_ascii_case("lattice") {
            let nu = mean(&column(&gen_csv, "density_bulk", g0)?);
            let gens: Vec<u32> = snapshot_generations(dir, "boxcount_", ".csv")
                .into_iter()
                .filter(|&g| g >= g0)
                .collect();
            let mut acc: Vec<(f64, f64)> = Vec::new();
            for g in &gens {
                let (_, rows) = read_csv(&dir.join(format!("boxcount_{g:04}.csv")))?;
                if acc.is_empty() {
                    acc = rows.iter().map(|r| (r[0], 0.0)).collect();
                }
                for (a, r) in acc.iter_mut().zip(&rows) {
                    a.1 += r[1] / gens.len() as f64;
                }
            }
            let boxfit = fit_loglog(&acc, 1.0, info.mesh).map(|f| Fit {
                slope: -f.slope,
                ..f
            });
            lat.push(LatRun {
                dir: dir.clone(),
                overrides: overrides(dir),
                nu,
                boxfit,
                info,
            });
        } else {
            return Err(format!("{}: unknown model `{}`", dir.display(), info.model));
        }
    }
    Ok((off, lat))
}

/// The title, the command and notes, and one line per run directory.
fn header(command: &str, notes: &[String], off: &[OffRun], lat: &[LatRun]) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Fractal dimension of the packing, measured several ways\n"
    );
    let _ = writeln!(md, "Written by `{command}`.\n");
    for n in notes {
        let _ = writeln!(md, "{n}\n");
    }
    let _ = writeln!(md, "Run directories (the overrides of each, as its `scene.ron` records them beside the resolved scene):\n");
    for r in off {
        let _ = writeln!(md, "- `{}`: off-lattice, {} discs, W = {}, mesh {}, {} generations, seed {}, {:.0} s (`summary.json` `seconds_total`); overrides `{}`", r.dir.display(), r.info.discs, r.info.width, r.info.mesh, r.info.generations, r.info.seed, r.seconds, r.overrides.join(" "));
    }
    for r in lat {
        let _ = writeln!(md, "- `{}`: lattice, {} particles, W = {}, mesh {}, {} generations, seed {}; overrides `{}`", r.dir.display(), r.info.discs, r.info.width, r.info.mesh, r.info.generations, r.info.seed, r.overrides.join(" "));
    }
    let _ = writeln!(md);
    md
}

/// The off-lattice runs grouped by mesh, smallest first.
fn by_mesh(off: &[OffRun]) -> Vec<(f64, Vec<&OffRun>)> {
    let mut by_mesh: BTreeMap<u64, Vec<&OffRun>> = BTreeMap::new();
    for r in off {
        by_mesh.entry(r.info.mesh.to_bits()).or_default().push(r);
    }
    let mut meshes: Vec<(f64, Vec<&OffRun>)> = by_mesh
        .into_iter()
        .map(|(k, v)| (f64::from_bits(k), v))
        .collect();
    meshes.sort_by(|a, b| a.0.total_cmp(&b.0));
    meshes
}

/// The d_f of the off-lattice model by each estimator, against the paper's.
fn off_estimators(md: &mut String, meshes: &[(f64, Vec<&OffRun>)]) {
    use crate::core::paper::{ALPHA, D_F, LATTICE_NU_EXPONENT, M_C_EXPONENT, M_C_PREFACTOR};
    let d_f = format!("{} ± {}", D_F.value, D_F.se);
    // A minus sign, not a hyphen, as the report's other negative exponents.
    let nu = format!(
        "ν ∝ l^({} ± {})",
        LATTICE_NU_EXPONENT.value.to_string().replace('-', "−"),
        LATTICE_NU_EXPONENT.se
    );
    let m_c = M_C_EXPONENT.value;
    let hl: Vec<(f64, f64)> = meshes
        .iter()
        .map(|(l, v)| {
            (
                l.ln(),
                mean(&v.iter().map(|r| r.h_inf).collect::<Vec<_>>()).ln(),
            )
        })
        .collect();
    let pl: Vec<(f64, f64)> = meshes
        .iter()
        .map(|(l, v)| {
            (
                l.ln(),
                mean(&v.iter().map(|r| r.phi).collect::<Vec<_>>()).ln(),
            )
        })
        .collect();
    let ml: Vec<(f64, f64)> = meshes
        .iter()
        .map(|(l, v)| {
            (
                l.ln(),
                mean(&v.iter().map(|r| r.m_c).collect::<Vec<_>>()).ln(),
            )
        })
        .collect();
    let lrange = format!("l = {}–{}", meshes[0].0, meshes.last().unwrap().0);
    let _ = writeln!(md, "## Off-lattice model: d_f by estimator\n");
    let _ = writeln!(md, "| estimator | d_f | range | paper |");
    let _ = writeln!(md, "|---|---|---|---|");
    match fit_line(&hl) {
        Some((a, se, _)) => {
            let _ = writeln!(
                md,
                "| 2 − α, h_∞ ∝ l^α (α = {}) | {} | {lrange} | {d_f} (α = {}) |",
                pm(a, se, 3),
                pm(2.0 - a, se, 3),
                ALPHA.value
            );
        }
        None => {
            let _ = writeln!(md, "| 2 − α | — (needs two meshes) | {lrange} | {d_f} |");
        }
    }
    if let Some((b, se, _)) = fit_line(&pl) {
        let _ = writeln!(
            md,
            "| 2 + β, bulk solid fraction φ ∝ l^β (β = {}) | {} | {lrange} | (lattice: {nu}) |",
            pm(b, se, 3),
            pm(2.0 + b, se, 3)
        );
    }
    match fit_line(&ml) {
        Some((b, se, a)) => {
            let _ = writeln!(md, "| m_c ∝ l^d_f (m_c = Σm²n / Σmn; prefactor {:.3}) | {} | {lrange} | {m_c} (m_c = {} l^{m_c}) |", a.exp(), pm(b, se, 3), M_C_PREFACTOR.value);
        }
        None => {
            let _ = writeln!(md, "| m_c(l) | — (needs two meshes) | {lrange} | {m_c} |");
        }
    }
    let (l, big) = meshes.last().unwrap();
    let pick =
        |f: &dyn Fn(&OffRun) -> Option<Fit>| combine(&big.iter().map(|r| f(r)).collect::<Vec<_>>());
    for (name, c) in [
        (
            "box counting of the bulk, ε from a diameter to l",
            pick(&|r| r.rep.boxcount.fit),
        ),
        (
            "sandbox, R from a diameter to l",
            pick(&|r| r.rep.sandbox.fit),
        ),
        (
            "mass–radius of fragments ≥ 10 discs (range: R_g)",
            pick(&|r| r.rep.mass_radius.as_ref().and_then(|m| m.fit)),
        ),
    ] {
        let (v, range) = match c {
            Some((v, e, lo, hi)) => (pm(v, e, 3), format!("{lo:.2}–{hi:.2} at l = {l}")),
            None => ("—".into(), "—".into()),
        };
        let _ = writeln!(md, "| {name} | {v} | {range} | (not measured) |");
    }
    let _ = writeln!(md, "\nThe direct estimators in this table are those of the largest mesh (l = {l}), whose fractal range (a diameter to l) is the widest; every mesh is below.\n");
}

/// The off-lattice model's figures mesh by mesh.
fn off_per_mesh(md: &mut String, meshes: &[(f64, Vec<&OffRun>)]) {
    let _ = writeln!(md, "## Off-lattice model: per mesh\n");
    let _ = writeln!(md, "| l | runs | h_∞ | φ | m_c | box counting d_f | ε range | smallest local slope | sandbox d_f | R range | smallest local slope | mass–radius d_f | R_g range | chunks | coordination |");
    let _ = writeln!(
        md,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for (l, v) in meshes {
        let h: Vec<f64> = v.iter().map(|r| r.h_inf).collect();
        let m: Vec<f64> = v.iter().map(|r| r.m_c).collect();
        let phi: Vec<f64> = v.iter().map(|r| r.phi).collect();
        let bc = combine(&v.iter().map(|r| r.rep.boxcount.fit).collect::<Vec<_>>());
        let sb = combine(&v.iter().map(|r| r.rep.sandbox.fit).collect::<Vec<_>>());
        let mr = combine(
            &v.iter()
                .map(|r| r.rep.mass_radius.as_ref().and_then(|m| m.fit))
                .collect::<Vec<_>>(),
        );
        let chunks: usize = v
            .iter()
            .map(|r| r.rep.mass_radius.as_ref().map_or(0, |m| m.chunks))
            .sum();
        let z = mean(
            &v.iter()
                .map(|r| r.rep.coordination.mean)
                .collect::<Vec<_>>(),
        );
        let bmin = mean(
            &v.iter()
                .map(|r| smallest_slope(&r.rep.boxcount.local_slopes, *l))
                .collect::<Vec<_>>(),
        );
        let smin = mean(
            &v.iter()
                .map(|r| smallest_slope(&local_slopes(&r.rep.sandbox.mass), *l))
                .collect::<Vec<_>>(),
        );
        let _ = writeln!(
            md,
            "| {l} | {} | {} | {} | {} | {} | {bmin:.3} | {} | {smin:.3} | {} | {chunks} | {z:.3} |",
            v.len(),
            pm(mean(&h), sem(&h), 1),
            pm(mean(&phi), sem(&phi), 4),
            pm(mean(&m), sem(&m), 2),
            cell(bc),
            cell(sb),
            cell(mr)
        );
    }
    let _ = writeln!(md, "\nh_∞, φ (steady-state mean `solid_fraction_bulk`), m_c: mean ± standard error over the runs of a mesh. d_f: mean over the runs of each run's fit (snapshots of its steady state pooled); ± the larger of the standard error over the runs and the fits' standard error. Smallest local slope: the smallest d ln N / d ln(1/ε) (box counting) or d ln M / d ln R (sandbox) between neighbouring points (factor √2, slope placed at their geometric mean) inside [4, l], mean over the runs: the flattest part of the curve past the neighbour shells of the discs (below two diameters the sandbox's M(R) oscillates with them), less pulled towards 2 by the crossover at l than the fit over the whole range. Plots and CSV files of each run: `RUNDIR/structure/`.\n");
}

/// The lattice model's box counting beside its bulk density.
fn lattice(md: &mut String, lat: &[LatRun]) {
    let mut lm: BTreeMap<u64, Vec<&LatRun>> = BTreeMap::new();
    for r in lat {
        lm.entry(r.info.mesh.to_bits()).or_default().push(r);
    }
    let mut lm: Vec<(f64, Vec<&LatRun>)> = lm
        .into_iter()
        .map(|(k, v)| (f64::from_bits(k), v))
        .collect();
    lm.sort_by(|a, b| a.0.total_cmp(&b.0));
    let _ = writeln!(md, "## Lattice model: box counting beside ν\n");
    let nl: Vec<(f64, f64)> = lm
        .iter()
        .map(|(l, v)| {
            (
                l.ln(),
                mean(&v.iter().map(|r| r.nu).collect::<Vec<_>>()).ln(),
            )
        })
        .collect();
    match fit_line(&nl) {
        Some((b, se, _)) => {
            let _ = writeln!(md, "Bulk density ν ∝ l^(d_f − 2): exponent {} → d_f = {} over l = {}–{} (paper: ν ∝ l^(−0.387 ± 0.005), d_f = 1.5 ± 0.1 from box counting).\n", pm(b, se, 3), pm(2.0 + b, se, 3), lm[0].0, lm.last().unwrap().0);
        }
        None => {
            let _ = writeln!(md, "Bulk density exponent: needs two meshes.\n");
        }
    }
    let _ = writeln!(
        md,
        "| l | runs | ν (bulk density) | box counting d_f, ε from 1 to l | ε range |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    for (l, v) in &lm {
        let nu: Vec<f64> = v.iter().map(|r| r.nu).collect();
        let bc = combine(&v.iter().map(|r| r.boxfit).collect::<Vec<_>>());
        let _ = writeln!(
            md,
            "| {l} | {} | {} | {} |",
            v.len(),
            pm(mean(&nu), sem(&nu), 4),
            cell(bc)
        );
    }
    let _ = writeln!(md);
}
