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
//!   ([`BINS_PER_OCTAVE`](super::fit::BINS_PER_OCTAVE) bins per factor 2), divided by the integers per bin and the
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
//!   the mean ± standard error over the seeds ([`fit`](super::fit)).
//!
//! - **Systematic uncertainty**: the analysis rerun under each variant of
//!   [`systematics::SOURCES`] (one choice at a time), per source the half-range of the
//!   values, the sources in quadrature; σ = √(stat² + sys²).
//! - **Relaxation times**: the integrated time, the time to within 10 %, the slow time of
//!   two exponentials, and the single exponential, each fitted as n0 ∝ l^z.
//!
//! # Files
//! Each model's analysis is declared as data in [`offlattice`] and [`lattice`]: its
//! per-run columns, its fitted quantities (key, fit, the paper's value, its figure) and
//! its figures; [`quantities`] holds the declaration types and evaluates them (the fits,
//! apart from the plots, which [`offlattice_figures`] and [`lattice`] draw from the fitted
//! values). [`runs`] reads the run directories back; [`relax`] fits the relaxation and
//! picks the steady state; [`systematics`] holds the analysis choices and their spread;
//! [`table`] holds what both models share (the per-run table, the quantity type, the CSV
//! tables and the JSON) and [`figures`] the shared plot pieces; [`report`] writes
//! REPORT.md; [`analysis_file`] reads analysis.json back, typed.

mod analysis_file;
mod figures;
mod lattice;
mod offlattice;
mod offlattice_figures;
mod quantities;
mod relax;
mod report;
mod runs;
mod systematics;
mod table;
mod uncertainty;

pub use analysis_file::{
    AnalysisFile, Columns, EstimateFile, MeshRow, ModelFile, Num, OtherRange, QuantityFile, RunRow,
};
pub use figures::anchored;
pub use lattice::lattice;
pub use offlattice::offlattice;
pub use relax::{relax, Relaxed, N0_RESOLVED_MIN};
pub use runs::{read_model, read_run, read_sweep_model, Run, SweepRuns};
pub use systematics::{systematic, Choices, Systematic, Variant, SOURCES};
pub use table::{ModelAnalysis, Quantity};

use report::{report_md, DEFINITIONS};
use std::path::{Path, PathBuf};

/// Who made the sweep, for the report.
#[derive(Clone, Debug, Default)]
pub struct Provenance {
    pub command: String,
    pub sweep_seconds: Option<f64>,
    pub jobs: Option<usize>,
    /// Analyses of the same profile under another reading of the model (`crumble analyse
    /// --beside NAME=DIR`): REPORT.md's differences from the paper say, for each, whether
    /// the difference persists under that reading.
    pub beside: Vec<Beside>,
}

/// An analysis of another reading of the model, put beside this one's differences from
/// the paper ([`Provenance::beside`]).
#[derive(Clone, Debug)]
pub struct Beside {
    /// What differs (e.g. `mesh_offset: Random`).
    pub name: String,
    /// Its folder or analysis.json, as given.
    pub path: PathBuf,
    pub file: AnalysisFile,
}

impl Beside {
    /// `NAME=DIR` of the command line, its analysis.json read.
    pub fn parse(arg: &str) -> Result<Beside, String> {
        let (name, path) = arg.split_once('=').filter(|(n, p)| !n.is_empty() && !p.is_empty()).ok_or_else(|| {
            format!("--beside {arg:?}: expected NAME=DIR, the name of the other reading and the folder `crumble analyse` wrote for it")
        })?;
        let path = PathBuf::from(path);
        if !path.exists() {
            return Err(format!("--beside {name}: {}: it does not exist; give the folder `crumble analyse` wrote for that reading", path.display()));
        }
        let file = AnalysisFile::read(&path).map_err(|e| format!("--beside {name}: {e}"))?;
        Ok(Beside {
            name: name.to_string(),
            path,
            file,
        })
    }
}

/// `crumble analyse DIR`: read both models' runs, write everything into `out`
/// (analysis.json, REPORT.md, tables/, plots/). `extra_report`: also write REPORT.md
/// there, its links pointing into `out`.
pub fn analyse_into(
    dir: &Path,
    out: &Path,
    prov: &Provenance,
    extra_report: Option<&Path>,
) -> Result<(), String> {
    analyse_into_partial(dir, out, prov, extra_report, false)
}

/// Most missing runs a message lists by name.
const MISSING_LISTED: usize = 20;

/// `runs` as a list for a message, the first [`MISSING_LISTED`] by name.
fn list_runs(runs: &[String]) -> String {
    let mut s = runs
        .iter()
        .take(MISSING_LISTED)
        .map(|r| format!("`{r}`"))
        .collect::<Vec<_>>()
        .join(", ");
    if runs.len() > MISSING_LISTED {
        s += &format!(" and {} more", runs.len() - MISSING_LISTED);
    }
    s
}

/// [`analyse_into`]; `partial`: analyse a sweep with runs missing (`crumble analyse
/// --partial`), naming them in REPORT.md's first lines and in analysis.json
/// (`missing_runs`), where without it the analysis refuses and lists them (a report of
/// "n/a" would not say which runs are missing).
pub fn analyse_into_partial(
    dir: &Path,
    out: &Path,
    prov: &Provenance,
    extra_report: Option<&Path>,
    partial: bool,
) -> Result<(), String> {
    // Every run must belong to its sweep (its sweep.ron), before anything is written.
    let mut off = read_sweep_model(dir, "offlattice")?;
    let mut lat = read_sweep_model(dir, "lattice")?;
    let missing: Vec<String> = off.missing.iter().chain(&lat.missing).cloned().collect();
    if !missing.is_empty() && !partial {
        return Err(format!(
            "{}: {} of the sweep's runs are missing ({}); finish the sweep (rerun `crumble sweep`, it resumes), or give --partial to analyse the runs there are",
            dir.display(),
            missing.len(),
            list_runs(&missing)
        ));
    }
    let stamp = crate::io::output::Stamp::start();
    // The output directory is this command's while it runs, and its outputs are written
    // aside and moved into place only at the end: a killed analysis leaves the
    // old outputs, or the new ones.
    let _owner = crate::io::lock::lock_dir(out)?;
    // Refused when what the analysis writes in `out` holds files crumble did not write
    // (unless --force, which keeps them), or when one of the outputs' names is taken by
    // one. The runs beside them are the analysis' inputs, checked by it.
    let writes: Vec<String> = OUTPUTS
        .iter()
        .map(|n| match n.contains('.') {
            true => n.to_string(),
            false => format!("{n}/"),
        })
        .collect();
    let names: Vec<String> = OUTPUTS.iter().map(|n| n.to_string()).collect();
    let force = crate::io::ownership::force();
    crate::io::ownership::claim(out, &writes, Some(&names), force)?;
    let staged = crate::io::lock::StagedSet::begin(out, OUTPUTS).map_err(|e| e.to_string())?;
    let final_out = out;
    let out = staged.tmp.as_path();
    // A partial analysis uses whole seeds only (`SweepRuns::whole_seeds_only`).
    let left_out: Vec<String> = off
        .whole_seeds_only()
        .into_iter()
        .chain(lat.whole_seeds_only())
        .collect();
    let (off_runs, lat_runs) = (off.runs, lat.runs);
    if off_runs.is_empty() && lat_runs.is_empty() {
        return Err(format!(
            "{}: no finished runs under offlattice/ or lattice/ (run `crumble sweep` first)",
            dir.display()
        ));
    }
    let models = analyse_models(&off_runs, &lat_runs, out)?;
    let prov = provenance(dir, prov);
    let prov = &prov;
    let text = analysis_json(&models, &missing, &left_out, prov);
    crate::io::output::write_atomic(&out.join("analysis.json"), text.as_bytes())
        .map_err(|e| e.to_string())?;
    let sweeps: Vec<String> = ["offlattice", "lattice"]
        .iter()
        .filter(|m| dir.join(m).join("sweep.ron").exists())
        .map(|m| format!("`{}`", dir.join(m).join("sweep.ron").display()))
        .collect();
    let notice = partial_notice(&missing, &left_out);
    let report = |link: &str| {
        let md = report_md(&models, prov, &sweeps, link, &off_runs, &lat_runs);
        let md = match &notice {
            Some(n) => match md.split_once('\n') {
                Some((title, rest)) => format!("{title}\n\n{n}\n{rest}"),
                None => format!("{n}\n\n{md}"),
            },
            None => md,
        };
        stamp.stamp(&md)
    };
    crate::io::output::write_atomic(&out.join("REPORT.md"), report("").as_bytes())
        .map_err(|e| e.to_string())?;
    staged.commit().map_err(|e| e.to_string())?;
    let out = final_out;
    if let Some(p) = extra_report {
        let base = p
            .parent()
            .filter(|b| !b.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let link = relative(base, out);
        crate::io::output::write_file_out(p, report(&link).as_bytes())
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// Both models' analyses of their runs (a model without runs left out): the nominal
/// analysis, its variants for the systematic spread, then the nominal analysis again
/// writing its tables and plots into `out`, whose legends show the systematic
/// uncertainties beside the statistical ones.
fn analyse_models(
    off_runs: &[Run],
    lat_runs: &[Run],
    out: &Path,
) -> Result<Vec<ModelAnalysis>, String> {
    let mut models = Vec::new();
    let nominal = &systematics::Choices::NOMINAL;
    let none = figures::SysOf::new();
    if !off_runs.is_empty() {
        let mut m = offlattice::offlattice_with(off_runs, None, nominal, &none)?;
        systematics::apply(&mut m, off_runs, |r, c| {
            offlattice::offlattice_with(r, None, c, &none)
        })?;
        offlattice::offlattice_with(off_runs, Some(out), nominal, &m.sys_of())?;
        models.push(m);
    }
    if !lat_runs.is_empty() {
        let mut m = lattice::lattice_with(lat_runs, None, nominal, &none)?;
        systematics::apply(&mut m, lat_runs, |r, c| {
            lattice::lattice_with(r, None, c, &none)
        })?;
        lattice::lattice_with(lat_runs, Some(out), nominal, &m.sys_of())?;
        models.push(m);
    }
    Ok(models)
}

/// `prov` with what made the runs, if `crumble reproduce` did (its `reproduce.json`).
fn provenance(dir: &Path, prov: &Provenance) -> Provenance {
    let mut prov = prov.clone();
    if prov.sweep_seconds.is_none() {
        if let Ok(t) = crate::io::input::read_to_string(dir.join("reproduce.json")) {
            if let Ok(v) = serde_json::from_str::<serde_json::Value>(&t) {
                prov.sweep_seconds = v["sweep_seconds"].as_f64();
                prov.jobs = v["jobs"].as_u64().map(|j| j as usize);
                if let Some(c) = v["command"].as_str() {
                    prov.command = format!("{c}`, then `{}", prov.command);
                }
            }
        }
    }
    prov
}

/// The text of analysis.json: the definitions, each model's analysis, the missing and
/// left-out runs of a partial analysis, and who made it.
fn analysis_json(
    models: &[ModelAnalysis],
    missing: &[String],
    left_out: &[String],
    prov: &Provenance,
) -> String {
    let mut json = serde_json::Map::new();
    json.insert("definitions".into(), serde_json::json!(DEFINITIONS));
    for m in models {
        json.insert(m.model.into(), m.json.clone());
    }
    if !missing.is_empty() {
        json.insert("missing_runs".into(), serde_json::json!(missing));
        json.insert("left_out_runs".into(), serde_json::json!(left_out));
    }
    json.insert("command".into(), serde_json::json!(prov.command));
    json.insert(
        "sweep_seconds".into(),
        serde_json::json!(prov.sweep_seconds),
    );
    serde_json::to_string_pretty(&serde_json::Value::Object(json)).unwrap() + "\n"
}

/// The first lines of the REPORT.md of a partial analysis (None for a whole one).
fn partial_notice(missing: &[String], left_out: &[String]) -> Option<String> {
    (!missing.is_empty()).then(|| {
        let mut n = format!(
            "**Partial analysis** (`--partial`): {} of the sweep's runs are missing and not in any number below: {}.",
            missing.len(),
            list_runs(missing)
        );
        if !left_out.is_empty() {
            n.push_str(&format!(
                " Left out with them, finished but of a seed with a run missing ({}): {}. A seed is one independent estimate of every quantity, a fit over its whole mesh series; a seed with meshes missing would enter the mean over seeds with a fit over fewer meshes.",
                left_out.len(),
                list_runs(left_out)
            ));
        }
        n
    })
}

/// What `analyse` writes, as one set; `analysis.json`, last, is its completion marker
/// (`io::lock::StagedSet`): the other outputs beside it are of the same analysis.
const OUTPUTS: &[&str] = &["tables", "plots", "REPORT.md", "analysis.json"];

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
