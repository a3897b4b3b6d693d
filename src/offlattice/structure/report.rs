//! `crumble structure RUNDIR`: every estimator on the snapshots of an off-lattice run
//! directory, written to `RUNDIR/structure/` as CSV files, SVG plots and `structure.json`.
//!
//! Several snapshots (`--generations a..b`) are pooled: box counts and sandbox masses are
//! averaged at equal ε and R, pair counts and coordination histograms summed, fragments
//! pooled for the mass–radius fit; each snapshot's own fitted dimensions are listed too.

use super::{
    boxcount, coordination, mass_radius, pair_correlation, porosity, sandbox, Fit, Snapshot,
};
use crate::io::plot::{Panel, Series};
use std::path::{Path, PathBuf};

/// Fragments drawn at most in `mass_radius.svg` (the CSV lists them all).
pub const PLOT_POINTS: usize = 3000;

/// Which snapshots to analyse.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Selection {
    /// The last snapshot of the run directory.
    Last,
    One(u32),
    /// Every snapshot with a ≤ g ≤ b.
    Range(u32, u32),
}

impl Selection {
    /// `G` or `a..b` (inclusive).
    pub fn parse(s: &str) -> Result<Selection, String> {
        let bad = || format!("generations `{s}`: expected G or a..b (whole numbers)");
        match s.split_once("..") {
            Some((a, b)) => {
                let a = a.trim().parse().map_err(|_| bad())?;
                let b = b
                    .trim()
                    .trim_start_matches('=')
                    .parse()
                    .map_err(|_| bad())?;
                if a > b {
                    return Err(bad());
                }
                Ok(Selection::Range(a, b))
            }
            None => s.trim().parse().map(Selection::One).map_err(|_| bad()),
        }
    }
}

/// What `summary.json` says about a run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct RunInfo {
    pub model: String,
    pub width: f64,
    pub mesh: f64,
    pub generations: u32,
    pub seed: u64,
    pub discs: u64,
}

/// Read `summary.json` of a run directory.
pub fn run_info(dir: &Path) -> Result<RunInfo, String> {
    let p = dir.join("summary.json");
    let text = crate::io::input::read_to_string(&p).map_err(|e| {
        format!(
            "{}: {e} (a run directory written by `crumble run`, run to its end)",
            p.display()
        )
    })?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))?;
    let f = |k: &str| v.get(k).and_then(|x| x.as_f64());
    if v.get("status").and_then(|s| s.as_str()) == Some("interrupted") {
        let resume = v.get("resume").and_then(|r| r.as_str());
        return Err(format!(
            "{}: the run is interrupted (summary.json: status \"interrupted\" after generation {} of {}); finish it first with `{}`",
            dir.display(),
            f("generation").unwrap_or(0.0),
            f("generations").unwrap_or(0.0),
            resume.map_or_else(|| format!("crumble run --resume {}", dir.display()), str::to_string)
        ));
    }
    let model = v
        .get("model")
        .and_then(|m| m.as_str())
        .unwrap_or("")
        .to_string();
    let width = f("width").ok_or_else(|| format!("{}: no `width`", p.display()))?;
    let mesh = f("mesh").ok_or_else(|| format!("{}: no `mesh`", p.display()))?;
    Ok(RunInfo {
        model,
        width,
        mesh,
        generations: f("generations").unwrap_or(0.0) as u32,
        seed: f("seed").unwrap_or(0.0) as u64,
        discs: f("discs").or_else(|| f("particles")).unwrap_or(0.0) as u64,
    })
}

/// Generations with a snapshot file `PREFIX_NNNN.EXT` in the directory, ascending.
pub fn snapshot_generations(dir: &Path, prefix: &str, ext: &str) -> Vec<u32> {
    let mut v: Vec<u32> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let num = name.strip_prefix(prefix)?.strip_suffix(ext)?;
            (num.len() == 4).then(|| num.parse().ok()).flatten()
        })
        .collect();
    v.sort_unstable();
    v
}

/// One snapshot's own fitted dimensions.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PerSnapshot {
    pub generation: u32,
    pub discs: usize,
    pub height_mean_surface: f64,
    pub boxcount: Option<Fit>,
    pub sandbox: Option<Fit>,
    pub mass_radius: Option<Fit>,
    pub coordination_mean: f64,
}

/// Everything `crumble structure` measures.
#[derive(Clone, Debug, serde::Serialize)]
pub struct StructureReport {
    pub run: RunInfo,
    pub generations: Vec<u32>,
    pub contact_tol: f64,
    pub boxcount: boxcount::BoxCount,
    pub sandbox: sandbox::Sandbox,
    pub mass_radius: Option<mass_radius::MassRadius>,
    pub pair_correlation: pair_correlation::PairCorrelation,
    pub coordination: coordination::Coordination,
    pub porosity: Vec<(u32, porosity::Profile)>,
    pub per_snapshot: Vec<PerSnapshot>,
    #[serde(skip)]
    pub fragments: Vec<(u32, mass_radius::FragmentSize)>,
}

/// Run every estimator on the selected snapshots of an off-lattice run directory.
pub fn analyse(dir: &Path, sel: Selection, contact_tol: f64) -> Result<StructureReport, String> {
    let info = run_info(dir)?;
    if info.model != "OffLattice" {
        return Err(format!(
            "{}: `crumble structure` measures off-lattice packings; this run is `{}`",
            dir.display(),
            info.model
        ));
    }
    let all = snapshot_generations(dir, "packing_", ".csv");
    let gens: Vec<u32> = match sel {
        Selection::Last => all.last().copied().into_iter().collect(),
        Selection::One(g) => all.iter().copied().filter(|&x| x == g).collect(),
        Selection::Range(a, b) => all.iter().copied().filter(|&x| x >= a && x <= b).collect(),
    };
    if gens.is_empty() {
        return Err(format!(
            "{}: no snapshot packing_NNNN.csv for generations {sel:?} (snapshots: {all:?})",
            dir.display()
        ));
    }
    let snaps: Vec<Snapshot> = gens
        .iter()
        .map(|&g| Snapshot::read(&dir.join(format!("packing_{g:04}.csv")), g, info.width))
        .collect::<Result<_, _>>()?;
    Ok(analyse_snapshots(info, &snaps, contact_tol))
}

/// Run every estimator on snapshots of one run, pooled.
pub fn analyse_snapshots(info: RunInfo, snaps: &[Snapshot], contact_tol: f64) -> StructureReport {
    let mesh = info.mesh;
    let (lo, hi) = boxcount::fit_range(mesh);
    let mut per = Vec::new();
    // Box counting: N(ε) averaged at equal ε over the common ε range.
    let bcs: Vec<boxcount::BoxCount> = snaps
        .iter()
        .map(|s| boxcount::of_snapshot(s, mesh))
        .collect();
    let nb = bcs.iter().map(|b| b.counts.len()).min().unwrap_or(0);
    let counts: Vec<(f64, f64)> = (0..nb)
        .map(|k| {
            (
                bcs[0].counts[k].0,
                bcs.iter().map(|b| b.counts[k].1).sum::<f64>() / bcs.len() as f64,
            )
        })
        .collect();
    let boxcount = boxcount::finish(bcs[0].slab, counts, lo, hi);
    // Sandbox on common radii.
    let rmax = snaps
        .iter()
        .map(|s| sandbox::r_max(s, mesh))
        .fold(f64::INFINITY, f64::min);
    let radii = sandbox::radii(rmax);
    let mut msum = vec![0.0; radii.len()];
    let mut ncent = 0;
    // Pair correlation on a common r range: to twice the mesh (at least 10 radii).
    let g_rmax = snaps
        .iter()
        .map(|s| {
            let (a, b) = s.bulk_slab();
            (b - a).min(s.width / 2.0)
        })
        .fold((2.0 * mesh).max(10.0), f64::min);
    let mut obs = Vec::new();
    let mut exp = Vec::new();
    let (mut nref, mut rho) = (0, 0.0);
    let mut zhist: Vec<u64> = Vec::new();
    let mut frags = Vec::new();
    let mut profiles = Vec::new();
    for (s, bc) in snaps.iter().zip(&bcs) {
        let (m, n) = sandbox::sums(s, &radii);
        let own_sb = sandbox::finish(&radii, &m, n, mesh);
        for (a, b) in msum.iter_mut().zip(&m) {
            *a += b;
        }
        ncent += n;
        let (o, e, n, r) = pair_correlation::counts(s, s.bulk_slab(), g_rmax);
        if obs.is_empty() {
            obs = vec![0.0; o.len()];
            exp = vec![0.0; e.len()];
        }
        for k in 0..obs.len().min(o.len()) {
            obs[k] += o[k];
            exp[k] += e[k];
        }
        nref += n;
        rho += r / snaps.len() as f64;
        let h = coordination::histogram(s, s.bulk_slab(), contact_tol);
        if zhist.len() < h.len() {
            zhist.resize(h.len(), 0);
        }
        for (z, c) in h.iter().enumerate() {
            zhist[z] += c;
        }
        let own_mr = if s.fragment.is_empty() {
            None
        } else {
            let f = mass_radius::fragments(s);
            let mr = mass_radius::mass_radius(&f).fit;
            frags.extend(f.into_iter().map(|x| (s.generation, x)));
            mr
        };
        profiles.push((s.generation, porosity::profile(s)));
        per.push(PerSnapshot {
            generation: s.generation,
            discs: s.discs.len(),
            height_mean_surface: s.height(),
            boxcount: bc.fit,
            sandbox: own_sb.fit,
            mass_radius: own_mr,
            coordination_mean: coordination::finish(h).mean,
        });
    }
    let mr = (!frags.is_empty()).then(|| {
        let f: Vec<_> = frags.iter().map(|x| x.1).collect();
        mass_radius::mass_radius(&f)
    });
    StructureReport {
        run: info,
        generations: snaps.iter().map(|s| s.generation).collect(),
        contact_tol,
        boxcount,
        sandbox: sandbox::finish(&radii, &msum, ncent, mesh),
        mass_radius: mr,
        pair_correlation: pair_correlation::finish(&obs, &exp, nref, rho),
        coordination: coordination::finish(zhist),
        porosity: profiles,
        per_snapshot: per,
        fragments: frags,
    }
}

fn csv(path: PathBuf, header: &str, rows: impl Iterator<Item = String>) -> Result<(), String> {
    let mut s = String::from(header);
    s.push('\n');
    for r in rows {
        s.push_str(&r);
        s.push('\n');
    }
    crate::io::output::write_atomic(&path, s.as_bytes())
        .map_err(|e| format!("{}: {e}", path.display()))
}

fn fit_label(what: &str, f: &Option<Fit>) -> String {
    match f {
        Some(f) => format!(
            "{what} {:.3} ± {:.3} over {:.3}–{:.3}",
            f.slope, f.slope_se, f.x_min, f.x_max
        ),
        None => format!("{what}: no fit (too few points)"),
    }
}

/// Write the report's CSV files, SVG plots and `structure.json` into `out`. [`analyse`] of
/// the run directory `dir`, written to `dir/structure/` whole (a killed command leaves the
/// old folder or the new one, never a mix): `dir` locked for the while
/// ([`crate::io::lock`]), the files written in a temporary sibling that replaces the old
/// `structure/` only at the end. `stopped` is asked before and after writing; its error (a
/// signal) ends the command with the old `structure/` left as it was and no temporary
/// folder.
pub fn measure(
    dir: &Path,
    sel: Selection,
    contact_tol: f64,
    stopped: &dyn Fn() -> Result<(), String>,
) -> Result<StructureReport, String> {
    if !dir.is_dir() {
        // The analysis says what is wrong with the path; nothing is locked or written.
        return analyse(dir, sel, contact_tol);
    }
    let _owner = crate::io::lock::lock_dir(dir)?;
    // Only `structure/` of the run directory is this command's: refused when it holds
    // files crumble did not write (unless --force, which keeps them).
    crate::io::ownership::claim(
        dir,
        &["structure/".to_string()],
        Some(&["structure".to_string()]),
        crate::io::ownership::force(),
    )?;
    let r = analyse(dir, sel, contact_tol)?;
    stopped()?;
    let staged =
        crate::io::lock::Staged::begin(&dir.join("structure")).map_err(|e| e.to_string())?;
    write(&staged.tmp, &r)?;
    stopped()?;
    staged.commit().map_err(|e| e.to_string())?;
    Ok(r)
}

pub fn write(out: &Path, r: &StructureReport) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let l = r.run.mesh;
    let gens = if r.generations.len() == 1 {
        format!("generation {}", r.generations[0])
    } else {
        format!(
            "generations {}–{} ({} snapshots)",
            r.generations[0],
            r.generations.last().unwrap(),
            r.generations.len()
        )
    };
    write_boxcount(out, r, l, &gens)?;
    write_sandbox(out, r, l, &gens)?;
    write_mass_radius(out, r, l, &gens)?;
    write_pair_correlation(out, r, l, &gens)?;
    write_coordination(out, r, l, &gens)?;
    write_porosity(out, r, l)?;
    let json = serde_json::to_string_pretty(r).map_err(|e| e.to_string())?;
    crate::io::output::write_atomic(&out.join("structure.json"), json.as_bytes())
        .map_err(|e| e.to_string())
}

/// Box counting of the bulk slab: counts, local slopes, fit.
fn write_boxcount(out: &Path, r: &StructureReport, l: f64, gens: &str) -> Result<(), String> {
    let n = crate::io::output::num;
    let bc = &r.boxcount;
    csv(
        out.join("boxcount.csv"),
        "epsilon,boxes,local_slope",
        bc.counts.iter().enumerate().map(|(k, &(e, c))| {
            let s = bc.local_slopes.get(k).map(|s| n(s.1)).unwrap_or_default();
            format!("{},{},{}", n(e), n(c), s)
        }),
    )?;
    let mut series = vec![line_of("N(ε)", bc.counts.clone(), Style::Points)];
    if let Some(f) = &bc.fit {
        series.push(line_of(
            fit_label("d_f", &bc.fit),
            power_law(f.intercept, -f.slope, f.x_min, f.x_max),
            Style::Fit,
        ));
    }
    write_svg(
        &out.join("boxcount.svg"),
        &format!("Box counting of the bulk slab, mesh {l}, {gens}"),
        "box size ε (mean radii)",
        "boxes N(ε)",
        true,
        true,
        &series,
    )?;
    write_svg(
        &out.join("boxcount_slopes.svg"),
        &format!("Local slope −d ln N / d ln ε, mesh {l} (fit range 2–{l})"),
        "box size ε (mean radii)",
        "local dimension",
        true,
        false,
        &[
            line_of("local slope", bc.local_slopes.clone(), Style::Line),
            line_of(
                "mesh l",
                vec![
                    (
                        l,
                        bc.local_slopes.iter().map(|p| p.1).fold(2.0, f64::min) - 0.05,
                    ),
                    (l, 2.0),
                ],
                Style::Fit,
            ),
        ],
    )?;

    Ok(())
}

/// The sandbox mass around centres of the bulk, and its local slopes.
fn write_sandbox(out: &Path, r: &StructureReport, l: f64, gens: &str) -> Result<(), String> {
    let n = crate::io::output::num;
    let sb = &r.sandbox;
    csv(
        out.join("sandbox.csv"),
        "radius,mass",
        sb.mass.iter().map(|&(a, b)| format!("{},{}", n(a), n(b))),
    )?;
    let mut series = vec![line_of("M(R)", sb.mass.clone(), Style::Points)];
    if let Some(f) = &sb.fit {
        series.push(line_of(
            fit_label("d_f", &sb.fit),
            power_law(f.intercept, f.slope, f.x_min, f.x_max),
            Style::Fit,
        ));
    }
    write_svg(
        &out.join("sandbox.svg"),
        &format!(
            "Sandbox, {} centres of the bulk, mesh {l}, {gens}",
            sb.centres
        ),
        "radius R (mean radii)",
        "disc area within R, over π (≈ discs)",
        true,
        true,
        &series,
    )?;
    let sl = super::local_slopes(&sb.mass);
    write_svg(
        &out.join("sandbox_slopes.svg"),
        &format!("Local slope d ln M / d ln R of the sandbox, mesh {l} (fit range 2–{l})"),
        "radius R (mean radii)",
        "local dimension",
        true,
        false,
        &[
            line_of("local slope", sl.clone(), Style::Line),
            line_of(
                "mesh l",
                vec![
                    (l, sl.iter().map(|p| p.1).fold(2.0, f64::min) - 0.05),
                    (l, 2.0),
                ],
                Style::Fit,
            ),
        ],
    )?;

    Ok(())
}

/// Fragments' mass against radius of gyration, binned and fitted.
fn write_mass_radius(out: &Path, r: &StructureReport, l: f64, gens: &str) -> Result<(), String> {
    let n = crate::io::output::num;
    if let Some(mr) = &r.mass_radius {
        csv(
            out.join("mass_radius.csv"),
            "generation,fragment,mass,radius_of_gyration",
            r.fragments
                .iter()
                .map(|(g, f)| format!("{g},{},{},{}", f.fragment, f.mass, n(f.radius_of_gyration))),
        )?;
        csv(
            out.join("mass_radius_bins.csv"),
            "mass_from,fragments,mean_mass,geometric_mean_radius_of_gyration",
            mr.bins
                .iter()
                .map(|&(m, c, mm, rg)| format!("{m},{c},{},{}", n(mm), n(rg))),
        )?;
        let chunks: Vec<(f64, f64)> = r
            .fragments
            .iter()
            .filter(|f| f.1.mass >= mass_radius::MIN_MASS)
            .map(|f| (f.1.radius_of_gyration, f.1.mass as f64))
            .collect();
        // At most PLOT_POINTS of them drawn (evenly in fragment order), to keep the SVG small.
        let step = chunks.len().div_ceil(PLOT_POINTS).max(1);
        let chunks: Vec<(f64, f64)> = chunks.into_iter().step_by(step).collect();
        let mut series = vec![
            line_of(
                format!("fragments of ≥ {} discs", mass_radius::MIN_MASS),
                chunks,
                Style::Points,
            ),
            line_of(
                "log-binned (all fragments)",
                mr.bins.iter().map(|b| (b.3, b.2)).collect(),
                Style::Line,
            ),
        ];
        if let Some(f) = &mr.fit {
            series.push(line_of(
                fit_label("d_f", &mr.fit),
                power_law(f.intercept, f.slope, f.x_min, f.x_max),
                Style::Fit,
            ));
        }
        write_svg(
            &out.join("mass_radius.svg"),
            &format!("Fragments: mass against radius of gyration, mesh {l}, {gens}"),
            "radius of gyration R_g (mean radii)",
            "mass m (discs)",
            true,
            true,
            &series,
        )?;
    }

    Ok(())
}

/// The pair correlation g(r) of the bulk.
fn write_pair_correlation(
    out: &Path,
    r: &StructureReport,
    l: f64,
    gens: &str,
) -> Result<(), String> {
    let n = crate::io::output::num;
    let pc = &r.pair_correlation;
    csv(
        out.join("pair_correlation.csv"),
        "r,g",
        pc.g.iter().map(|&(a, b)| format!("{},{}", n(a), n(b))),
    )?;
    write_svg(
        &out.join("pair_correlation.svg"),
        &format!("Pair correlation of the bulk, mesh {l}, {gens}"),
        "r (mean radii)",
        "g(r)",
        false,
        false,
        &[
            line_of("g(r)", pc.g.clone(), Style::Line),
            line_of(
                "1",
                vec![(0.0, 1.0), (pc.g.last().map_or(1.0, |p| p.0), 1.0)],
                Style::Fit,
            ),
        ],
    )?;

    Ok(())
}

/// The contacts per disc of the bulk.
fn write_coordination(out: &Path, r: &StructureReport, l: f64, gens: &str) -> Result<(), String> {
    let n = crate::io::output::num;
    let co = &r.coordination;
    let total = co.discs.max(1) as f64;
    csv(
        out.join("coordination.csv"),
        "contacts,discs,fraction",
        co.histogram
            .iter()
            .enumerate()
            .map(|(z, &c)| format!("{z},{c},{}", n(c as f64 / total))),
    )?;
    write_svg(
        &out.join("coordination.svg"),
        &format!(
            "Contacts per disc of the bulk (mean {:.3}), mesh {l}, {gens}",
            co.mean
        ),
        "contacts z",
        "fraction of discs",
        false,
        false,
        &[line_of(
            "P(z)",
            co.histogram
                .iter()
                .enumerate()
                .map(|(z, &c)| (z as f64, c as f64 / total))
                .collect(),
            Style::Points,
        )],
    )?;

    Ok(())
}

/// The solid fraction in slabs against height.
fn write_porosity(out: &Path, r: &StructureReport, l: f64) -> Result<(), String> {
    let n = crate::io::output::num;
    csv(
        out.join("porosity.csv"),
        "generation,z_low,z_high,solid_fraction",
        r.porosity.iter().flat_map(|(g, p)| {
            p.solid_fraction
                .iter()
                .map(move |&(z, f)| format!("{g},{},{},{}", n(z), n(z + porosity::DZ), n(f)))
        }),
    )?;
    let mut series: Vec<Series> = r
        .porosity
        .iter()
        .take(5)
        .map(|(g, p)| {
            line_of(
                format!("generation {g}"),
                p.solid_fraction
                    .iter()
                    .map(|&(z, f)| (z + 0.5 * porosity::DZ, f))
                    .collect(),
                Style::Line,
            )
        })
        .collect();
    if let Some((_, p)) = r.porosity.last() {
        series.push(line_of(
            format!("bulk slab, generation {}", r.porosity.last().unwrap().0),
            vec![
                (p.bulk_slab.0, 0.0),
                (p.bulk_slab.0, 1.0),
                (p.bulk_slab.1, 1.0),
                (p.bulk_slab.1, 0.0),
            ],
            Style::Fit,
        ));
        series.push(line_of(
            "mean surface height",
            vec![(p.height_mean_surface, 0.0), (p.height_mean_surface, 1.0)],
            Style::Fit,
        ));
    }
    write_svg(
        &out.join("porosity.svg"),
        &format!(
            "Solid fraction in slabs of thickness {} against height, mesh {l}",
            porosity::DZ
        ),
        "height z (mean radii)",
        "solid fraction",
        false,
        false,
        &series,
    )?;
    Ok(())
}

/// One-paragraph summary for the terminal.
pub fn summary(r: &StructureReport) -> String {
    let mr = r.mass_radius.as_ref().map(|m| m.fit).unwrap_or(None);
    format!(
        "mesh {}, generations {:?}: {}; {}; {}; coordination mean {:.3}",
        r.run.mesh,
        r.generations,
        fit_label("box counting", &r.boxcount.fit),
        fit_label("sandbox", &r.sandbox.fit),
        fit_label("mass–radius", &mr),
        r.coordination.mean
    )
}

/// How a series of the structure plots is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Style {
    Line,
    Points,
    /// A fitted line or a marker line, dashed black (as the paper's lines of the analysis).
    Fit,
}

/// A series of a structure plot (a line, points or a fit), drawn by the one plot module
/// (`io::plot`).
fn line_of(name: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Series {
    match style {
        Style::Points => Series::points(name, points, vec![]),
        Style::Line => Series::line(name, points),
        Style::Fit => Series::paper(name, points),
    }
}

/// One panel written as SVG (`io::plot::write_svg`), each axis logarithmic or linear.
fn write_svg(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    log_x: bool,
    log_y: bool,
    series: &[Series],
) -> Result<(), String> {
    let panel = Panel {
        title: title.into(),
        x_label: x_label.into(),
        y_label: y_label.into(),
        log_x,
        log_y,
        series: series.to_vec(),
    };
    crate::io::plot::write_svg(path, &panel)
}

/// Points of a fitted power law y = e^a x^b at the ends of [x0, x1].
fn power_law(intercept: f64, slope: f64, x0: f64, x1: f64) -> Vec<(f64, f64)> {
    [x0, x1]
        .iter()
        .map(|&x| (x, (intercept + slope * x.ln()).exp()))
        .collect()
}
