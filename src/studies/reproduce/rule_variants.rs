//! `crumble rule-variants`: the quick off-lattice reproduction of the paper for each
//! settling-rule variant, through the sweep and analysis pipeline, side by side with the
//! paper (`results/rule_variants.md` and the h_∞(l) figure of every variant), and a check
//! of every rest state of each variant against the static equilibrium of its own model.
//!
//! The variants are data: the plan file `scenes/rule_variants.ron` (embedded, [`PLAN`])
//! lists per variant a label, a slug, the scene fields that differ from the sweep's base
//! scene (`--set` overrides) and its equilibrium model ([`EquilibriumModel`]). For each
//! variant:
//!
//! 1. the sweep (the embedded quick off-lattice sweep, `scenes/reproduce_offlattice_quick.ron`,
//!    or the plan's own for `--quick`) with the variant's fields is run into
//!    `RUNS/<slug>/` by [`sweep::run_sweep`] (finished runs are skipped, so adding a variant
//!    and rerunning runs only the new one; a finished run made from another scene stops
//!    the command rather than being mixed in);
//! 2. [`analyse::analyse`] writes `RUNS/<slug>/analysis.json` (and its REPORT.md, tables,
//!    plots), which the table reads: every number of the table comes from it;
//! 3. one separate, smaller run ([`EquilibriumRun`]) settles fragments through
//!    [`Simulation::generation_observed`](crate::offlattice::cycles::Simulation::generation_observed), and every settled fragment of every generation
//!    is checked against the variant's model at the moment it comes to rest
//!    ([`rest_check::Tally`](crate::offlattice::checks::rest_check::Tally)); the counts are kept in `RUNS/<slug>/equilibrium.json`
//!    (reused when its scene and model are those of the plan).

use super::analyse::{self, AnalysisFile, Columns, EstimateFile, ModelFile, Provenance};
use super::fit;
pub use super::rest_equilibrium::{equilibrium_pass, EquilibriumResult};
use super::sweep::{self, Shard, SweepFile};
use crate::io::output::write_atomic;
use crate::io::plot::{self as plots, Panel, Series};
use crate::offlattice::checks::rest_check::EquilibriumModel;
use crate::scene::Scene;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The plan file, embedded.
pub const PLAN: &str = include_str!("../../../scenes/rule_variants.ron");

/// The paper's "narrow size distribution (10% variance)" read as a variance of 10 % of the
/// squared mean: relative sd √0.1 = 0.316 (crumble's default reads it as a 10 % sd). The
/// plan's `kinematic_sd31` variant sets it.
pub const VARIANCE_READING: &str =
    "radius=Gaussian(mean: 1.0, relative_sd: 0.31623, truncate_sd: 2.0)";

/// The plan of the comparison (`scenes/rule_variants.ron`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, rename = "RuleVariants")]
pub struct Plan {
    pub variants: Vec<Variant>,
    /// The comparison of `results/rule_variants.md`.
    pub full: Profile,
    /// A tiny one, for tests (`--quick`).
    pub quick: Profile,
}

/// One row of the comparison.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Variant {
    pub label: String,
    /// Its run folder under the runs directory: lower-case letters, digits, `_`, `-`.
    pub slug: String,
    /// Scene fields that differ from the sweep's base scene, as `--set` overrides
    /// (`key=value`, the value RON of the field's type), applied in order.
    pub set: Vec<String>,
    /// The static-equilibrium model every rest state is checked against.
    pub check: EquilibriumModel,
}

/// The size of a comparison.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    /// The sweep; `None`: the embedded quick off-lattice reproduction
    /// (`scenes/reproduce_offlattice_quick.ron`).
    pub sweep: Option<SweepFile>,
    pub equilibrium: EquilibriumRun,
}

/// The run whose every settled fragment is checked (the variant's scene otherwise).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EquilibriumRun {
    pub discs: usize,
    pub width: f64,
    pub mesh: f64,
    pub generations: u32,
    pub seed: u64,
}

fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(
        ron::extensions::Extensions::IMPLICIT_SOME
            | ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES,
    )
}

impl Plan {
    /// Parse and check a plan: at least one variant, slugs and labels without repeats,
    /// each variant's fields valid for every run of both profiles' sweeps.
    pub fn from_ron(text: &str) -> Result<Plan, String> {
        let plan: Plan = ron_options()
            .from_str(text)
            .map_err(|e| format!("rule-variants plan does not parse: {e}"))?;
        if plan.variants.is_empty() {
            return Err("rule-variants plan: `variants` is empty: allowed at least one".into());
        }
        for (i, v) in plan.variants.iter().enumerate() {
            let ok = !v.slug.is_empty()
                && v.slug
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '-');
            if !ok {
                return Err(format!(
                    "rule-variants plan: variants[{i}].slug = {:?} is out of range: allowed lower-case letters, digits, `_` and `-` (a folder name)",
                    v.slug
                ));
            }
            if plan.variants[..i]
                .iter()
                .any(|w| w.slug == v.slug || w.label == v.label)
            {
                return Err(format!(
                    "rule-variants plan: variants[{i}] ({}) repeats a slug or label: allowed each once",
                    v.slug
                ));
            }
            v.check
                .validate()
                .map_err(|e| format!("rule-variants plan: variants[{i}] ({}): {e}", v.slug))?;
            for p in [&plan.full, &plan.quick] {
                let base = p.base_sweep()?;
                variant_sweep(&base, v)?;
                equilibrium_scene(&base, v, &p.equilibrium)?;
            }
        }
        Ok(plan)
    }

    /// The embedded plan (`scenes/rule_variants.ron`).
    pub fn embedded() -> Result<Plan, String> {
        Plan::from_ron(PLAN)
    }

    pub fn profile(&self, quick: bool) -> &Profile {
        if quick {
            &self.quick
        } else {
            &self.full
        }
    }
}

impl Profile {
    /// The profile's sweep, before any variant's fields.
    pub fn base_sweep(&self) -> Result<SweepFile, String> {
        match &self.sweep {
            Some(s) => {
                s.runs()
                    .map_err(|e| format!("rule-variants plan: sweep: {e}"))?;
                Ok(s.clone())
            }
            None => SweepFile::from_ron(super::OFFLATTICE_QUICK)
                .map_err(|e| format!("scenes/reproduce_offlattice_quick.ron: {e}")),
        }
    }
}

/// The sweep of one variant: the base sweep with the variant's fields set on its base
/// scene, every run checked.
pub fn variant_sweep(base: &SweepFile, v: &Variant) -> Result<SweepFile, String> {
    let mut s = base.clone();
    if !matches!(s.base, Scene::OffLattice(_)) {
        return Err("rule-variants: the sweep's base must be an OffLattice scene".into());
    }
    s.base
        .apply_overrides(&v.set)
        .map_err(|e| format!("rule-variants: variant `{}`: {e}", v.slug))?;
    s.runs()
        .map_err(|e| format!("rule-variants: variant `{}`: {e}", v.slug))?;
    Ok(s)
}

/// The scene of a variant's equilibrium run: the sweep's base scene with the variant's
/// fields, then the run's size.
pub fn equilibrium_scene(
    base: &SweepFile,
    v: &Variant,
    e: &EquilibriumRun,
) -> Result<Scene, String> {
    let mut scene = base.base.clone();
    let mut set = v.set.clone();
    set.extend([
        format!("discs={}", e.discs),
        format!("width={:?}", e.width),
        format!("mesh={:?}", e.mesh),
        format!("generations={}", e.generations),
        format!("seed={}", e.seed),
    ]);
    scene
        .apply_overrides(&set)
        .map_err(|e| format!("rule-variants: variant `{}`, equilibrium run: {e}", v.slug))?;
    Ok(scene)
}

/// A finished run of the sweep that was made from another scene (the plan or the code
/// changed since): stop rather than mix it in.
fn check_finished_runs(sweep: &SweepFile, dir: &Path) -> Result<(), String> {
    for r in sweep.runs().map_err(|e| e.to_string())? {
        if !sweep::holds_finished_run(dir, &r) {
            continue;
        }
        let p = dir.join(&r.rel_dir).join("scene.ron");
        let text =
            crate::io::input::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        let theirs =
            Scene::from_recorded_ron(&text).map_err(|e| format!("{}: {e}", p.display()))?;
        if theirs != r.scene {
            return Err(format!(
                "{} is a finished run of another scene than this variant's; move {} away (or give another --runs) and rerun",
                p.display(),
                dir.display()
            ));
        }
    }
    Ok(())
}

/// How to run the comparison.
#[derive(Clone, Debug)]
pub struct Options {
    /// The runs directory (one folder per variant).
    pub runs: PathBuf,
    /// The Markdown table; the figure is written beside it (same stem, .svg/.png/.csv).
    pub out: PathBuf,
    pub quick: bool,
    /// Runs of a sweep at once.
    pub jobs: usize,
    pub quiet: bool,
    /// The command line, for the report.
    pub command: String,
    /// The plan's file, for the report (`scenes/rule_variants.ron` for the embedded one).
    pub plan_name: String,
}

/// What one variant gave.
#[derive(Clone, Debug)]
pub struct VariantResult {
    pub variant: Variant,
    pub dir: PathBuf,
    /// `analysis.json`'s off-lattice analysis.
    pub analysis: ModelFile,
    pub equilibrium: EquilibriumResult,
    /// Runs made now, and runs found finished.
    pub ran: usize,
    pub skipped: usize,
}

/// Run the comparison: each variant's sweep and analysis, its equilibrium check, then the
/// table and the figure.
pub fn run(plan: &Plan, opts: &Options) -> Result<Vec<VariantResult>, String> {
    let stamp = crate::io::output::Stamp::start();
    let profile = plan.profile(opts.quick);
    let base = profile.base_sweep()?;
    let t0 = Instant::now();
    let mut results = Vec::new();
    for v in &plan.variants {
        let dir = opts.runs.join(&v.slug);
        let sw = variant_sweep(&base, v)?;
        check_finished_runs(&sw, &dir)?;
        let t = Instant::now();
        if !opts.quiet {
            eprintln!("rule-variants: {} ({})", v.label, dir.display());
        }
        let text = format!(
            "// Sweep of the rule variant `{}` ({}), written by `{}`: the {} sweep with {}.\n{}\n",
            v.slug,
            v.label,
            opts.command,
            if profile.sweep.is_none() {
                "embedded quick off-lattice (scenes/reproduce_offlattice_quick.ron)".to_string()
            } else {
                format!("plan's own ({})", opts.plan_name)
            },
            v.set.join(", "),
            sw.to_ron()
        );
        let rep = sweep::run_sweep(&sw, &text, &dir, opts.jobs, Shard::ALL, opts.quiet)?;
        let prov = Provenance {
            command: opts.command.clone(),
            sweep_seconds: Some(t.elapsed().as_secs_f64()),
            jobs: Some(opts.jobs),
            beside: Vec::new(),
        };
        analyse::analyse(&dir, &prov)?;
        let aj = dir.join("analysis.json");
        let analysis = AnalysisFile::read(&aj)?
            .offlattice
            .ok_or_else(|| format!("{}: no off-lattice analysis", aj.display()))?;
        // The equilibrium check, reused when it was made of the same scene and model.
        let scene = equilibrium_scene(&base, v, &profile.equilibrium)?;
        let ej = dir.join("equilibrium.json");
        let cached: Option<EquilibriumResult> = crate::io::input::read_to_string(&ej)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .filter(|e: &EquilibriumResult| e.scene == scene.to_ron() && e.model == v.check);
        let equilibrium = match cached {
            Some(e) => e,
            None => {
                if !opts.quiet {
                    eprintln!(
                        "rule-variants: {}: equilibrium check ({})",
                        v.slug,
                        v.check.name()
                    );
                }
                let e = equilibrium_pass(&scene, v.check)?;
                write_atomic(
                    &ej,
                    (serde_json::to_string_pretty(&e).unwrap() + "\n").as_bytes(),
                )
                .map_err(|e| format!("{}: {e}", ej.display()))?;
                e
            }
        };
        results.push(VariantResult {
            variant: v.clone(),
            dir,
            analysis,
            equilibrium,
            ran: rep.ran.len(),
            skipped: rep.skipped.len(),
        });
    }
    if let Some(d) = opts.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(d).map_err(|e| format!("{}: {e}", d.display()))?;
    }
    let stem = opts.out.with_extension("");
    figure(&stem, &results)?;
    let md = report(profile, &results, opts, &stem, t0.elapsed().as_secs_f64());
    write_atomic(&opts.out, stamp.stamp(&md).as_bytes())
        .map_err(|e| format!("{}: {e}", opts.out.display()))?;
    Ok(results)
}

/// `v ± se` with `d` decimals ("n/a" for NaN; "(one seed)" without a standard error).
pub fn pm(v: f64, se: f64, d: usize) -> String {
    if !v.is_finite() {
        "n/a".into()
    } else if se.is_finite() {
        format!("{v:.d$} ± {se:.d$}")
    } else {
        format!("{v:.d$} (no ±)")
    }
}

/// The h_∞(l) figure of every variant (`stem.svg`, `.png`, `.csv`).
fn figure(stem: &Path, results: &[VariantResult]) -> Result<(), String> {
    let mut series = Vec::new();
    let mut first: Option<Vec<(f64, f64)>> = None;
    let (mut l0, mut l1) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut paper_alpha = f64::NAN;
    for r in results {
        let a = &r.analysis;
        let ms = a.mesh_values();
        let h = |l| a.at_mesh_value(l, |c| c.h_inf);
        let pts: Vec<(f64, f64)> = ms.iter().map(|&l| (l, h(l).0)).collect();
        let err: Vec<f64> = ms.iter().map(|&l| h(l).1).collect();
        let alpha = a.quantity("alpha");
        let (al, ae) = (alpha.value.get(), alpha.se.get());
        paper_alpha = alpha.paper.get();
        for &l in &ms {
            l0 = l0.min(l);
            l1 = l1.max(l);
        }
        series.push(Series::points(
            format!("{}: α = {}", r.variant.label, pm(al, ae, 3)),
            pts.clone(),
            err,
        ));
        first.get_or_insert(pts);
    }
    if let Some(p) = first {
        series.push(Series::paper(
            format!("paper: slope α = {paper_alpha} (through the first variant's points)"),
            analyse::anchored(&p, paper_alpha, l0, l1),
        ));
    }
    plots::figure(
        stem,
        &[Panel {
            title: "h_∞(l) of every rule variant, mean ± se over seeds".into(),
            x_label: "mesh size l (mean radii)".into(),
            y_label: "h_∞ (mean radii)".into(),
            log_x: true,
            log_y: true,
            series,
        }],
    )
}

/// A per-mesh column of the analysis (mean ± se over seeds).
type MeshColumn = fn(&Columns<EstimateFile>) -> EstimateFile;

/// The rest kinds tabulated as shares of the steady state's fragments, with the caption
/// of their per-mesh table.
const SHARES: [(MeshColumn, &str); 3] = [
    (|c| c.jammed_share, "Jammed share"),
    (
        |c| c.jammed_hooked_share,
        "Hooked share (jammed with a non-supporting contact)",
    ),
    (|c| c.hanging_share, "Hanging share"),
];

/// The analysis quantities of the main table: (key, header, decimals).
pub const COLUMNS: [(&str, &str, usize); 10] = [
    ("alpha", "α", 3),
    ("d_f", "d_f = 2 − α", 3),
    ("z", "z (n0 ∝ l^z, integrated time)", 2),
    ("z_fraction", "z (time to within 10 %)", 2),
    ("fragment_mass_exponent", "M/N_f exponent", 3),
    ("tau", "τ", 3),
    ("m_c_exponent", "m_c exponent", 3),
    ("m_c_prefactor", "m_c prefactor", 3),
    ("solid_fraction_exponent", "bulk solid fraction exponent", 3),
    ("scaling_relation", "d_f (2 − τ)", 3),
];

fn report(
    profile: &Profile,
    results: &[VariantResult],
    opts: &Options,
    stem: &Path,
    wall: f64,
) -> String {
    let mut md = String::new();
    let file = |ext: &str| {
        stem.with_extension(ext)
            .file_name()
            .unwrap()
            .to_string_lossy()
            .into_owned()
    };
    let a0 = &results[0].analysis;
    let lref = a0.reference_mesh();
    if profile.sweep.is_none() {
        writeln!(md, "# Rule variants: the quick off-lattice reproduction of each, side by side with the paper\n").unwrap();
    } else {
        writeln!(md, "# Rule variants: the off-lattice reproduction of each at the plan's size, side by side with the paper\n").unwrap();
    }
    writeln!(md, "Written by `{}` (`src/studies/reproduce/rule_variants.rs`, plan `{}`); every number below is read from the `analysis.json` that `crumble analyse` wrote for each variant's sweep, or from the variant's `equilibrium.json`. Runs: `{}/<slug>/` (each with its own `REPORT.md`, tables and plots). Figure: `{}` (`{}`, `{}`).\n",
        opts.command, opts.plan_name, opts.runs.display(), file("png"), file("svg"), file("csv")).unwrap();
    writeln!(md, "Sweep of every variant: {} (the base scene's fields: {}), each variant's fields set on it (below). Costs are relative figures, not benchmarks (the stamp above gives the load they were taken under). Wall time of this command: {wall:.0} s (runs found finished are not rerun: {}).\n",
        match (&profile.sweep, opts.quick) {
            (None, _) => "the embedded quick off-lattice reproduction `scenes/reproduce_offlattice_quick.ron`",
            (Some(_), true) => "the plan's quick sweep",
            (Some(_), false) => "the plan's sweep",
        },
        a0.system.as_deref().unwrap_or("?"),
        results.iter().map(|r| format!("{} ran {}, found {}", r.variant.slug, r.ran, r.skipped)).collect::<Vec<_>>().join("; ")).unwrap();
    main_table(&mut md, results, lref);
    notes(&mut md, results, lref);
    variants_table(&mut md, results);
    equilibrium_table(&mut md, profile, results);
    per_mesh_tables(&mut md, results);
    alpha_readings(&mut md, results);
    writeln!(
        md,
        "\n## Figure\n\n![h_∞(l) of every variant]({})\n",
        file("png")
    )
    .unwrap();
    md
}

/// The main table: every variant's quantities beside the paper's, the rest shares at the
/// reference mesh `lref`, the capped outcomes, the equilibrium failures and the cost.
fn main_table(md: &mut String, results: &[VariantResult], lref: f64) {
    let a0 = &results[0].analysis;
    let ln = crate::io::output::num(lref);
    let mut head = String::from("| variant |");
    for (_, h, _) in COLUMNS {
        write!(head, " {h} |").unwrap();
    }
    write!(head, " bulk solid fraction (l = {ln}) | jammed share (l = {ln}) | hooked share (l = {ln}) | hanging share (l = {ln}) | frozen (cap) / step cap, all runs | violations, all runs | equilibrium failures, own model | cost µs/disc/gen |").unwrap();
    writeln!(md, "{head}").unwrap();
    writeln!(md, "|{}", "---|".repeat(COLUMNS.len() + 9)).unwrap();
    let mut paper = String::from("| paper |");
    for (k, _, _) in COLUMNS {
        let q = a0.quantity(k);
        let (p, ps) = (q.paper.get(), q.paper_se.get());
        let note = &q.paper_note;
        if ps > 0.0 {
            write!(paper, " {p} ± {ps} ({note}) |").unwrap();
        } else {
            write!(paper, " {p} ({note}) |").unwrap();
        }
    }
    paper.push_str(" – | – | – | – | – | – | – | – |");
    writeln!(md, "{paper}").unwrap();
    for r in results {
        let a = &r.analysis;
        let mut row = format!("| {} |", r.variant.label);
        for (k, _, d) in COLUMNS {
            let q = a.quantity(k);
            let (v, se) = (q.value.get(), q.se.get());
            let sig = q.difference_in_sigmas.get();
            if q.paper_se.get() > 0.0 && sig.is_finite() {
                write!(row, " {} ({sig:+.1} σ) |", pm(v, se, d)).unwrap();
            } else {
                write!(row, " {} |", pm(v, se, d)).unwrap();
            }
        }
        let (phi, phie) = a.at_mesh_value(lref, |c| c.solid_fraction);
        write!(row, " {} |", pm(phi, phie, 4)).unwrap();
        for k in SHARES {
            let (v, se) = a.at_mesh_value(lref, k.0);
            write!(row, " {} % |", pm(100.0 * v, 100.0 * se, 2)).unwrap();
        }
        write!(
            row,
            " {} / {} | {} |",
            a.run_sum(|c| c.frozen_cap_count),
            a.run_sum(|c| c.step_cap_count),
            a.run_sum(|c| c.violations)
        )
        .unwrap();
        let t = &r.equilibrium.tally;
        write!(
            row,
            " {} of {} ({}) |",
            t.failed(),
            t.checked(),
            r.variant.check.name()
        )
        .unwrap();
        let costs: Vec<f64> = a
            .mesh_values()
            .iter()
            .map(|&l| 1e6 * a.at_mesh_value(l, |c| c.seconds_per_disc_generation).0)
            .collect();
        let all = fit::mean_se(
            &a.runs
                .iter()
                .map(|r| 1e6 * r.columns.seconds_per_disc_generation.get())
                .collect::<Vec<_>>(),
        );
        write!(
            row,
            " {:.2} (by mesh {:.2}–{:.2}) |",
            all.value,
            costs.iter().copied().fold(f64::INFINITY, f64::min),
            costs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        )
        .unwrap();
        writeln!(md, "{row}").unwrap();
    }
}

/// The notes under the main table, and which variants reach the paper's α.
fn notes(md: &mut String, results: &[VariantResult], lref: f64) {
    let a0 = &results[0].analysis;
    let ln = crate::io::output::num(lref);
    writeln!(md, "\n- ± is the standard error over seeds (each seed an independent run of the whole mesh series; the analysis's definitions, in each variant's `REPORT.md`). (… σ) is (crumble − paper)/√(se² + se_paper²), given where the paper gives an uncertainty (α and d_f from d_f = 1.67 ± 0.03; the solid-fraction exponent d_f − 2 implied by it). The paper's other values are point values (z = 1, M/N_f ∝ l, τ = 1.41 from d_f(2 − τ) = 1, m_c = 0.304 l^1.695).").unwrap();
    writeln!(md, "- Shares: of the fragments of the steady-state generations at l = {ln} (the middle mesh), mean ± se over seeds; every mesh below. Frozen (cap), step cap and violations: counts summed over every generation (the initial sedimentation included) of every run of the sweep.").unwrap();
    writeln!(md, "- Cost: the `seconds` of `generations.csv` (settling and cutting, generations ≥ 1) per disc and generation, mean over the runs of every mesh, and the range of the per-mesh means; on the loaded 2-core machine, one or two runs at a time, beside other jobs.").unwrap();
    writeln!(md, "- Equilibrium failures: from the separate equilibrium run of each variant (table below), not from the sweep.").unwrap();
    // Which variants reach the paper's α within the combined uncertainty.
    let within: Vec<String> = results
        .iter()
        .filter(|r| {
            r.analysis
                .quantity("alpha")
                .difference_in_sigmas
                .get()
                .abs()
                <= 1.0
        })
        .map(|r| r.variant.label.clone())
        .collect();
    let alpha0 = a0.quantity("alpha");
    let (alpha_p, alpha_ps) = (alpha0.paper.get(), alpha0.paper_se.get());
    let se_max = results
        .iter()
        .map(|r| r.analysis.quantity("alpha").se.get())
        .fold(0.0f64, f64::max);
    let sigs: Vec<f64> = results
        .iter()
        .map(|r| {
            r.analysis
                .quantity("alpha")
                .difference_in_sigmas
                .get()
                .abs()
        })
        .collect();
    let sig_lo = sigs.iter().copied().fold(f64::INFINITY, f64::min);
    let sig_hi = sigs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let what = if within.is_empty() {
        format!("No variant's α is within one combined standard error of the paper's {alpha_p} ± {alpha_ps}")
    } else {
        format!(
            "α within one combined standard error of the paper's {alpha_p} ± {alpha_ps}: {}",
            within.join("; ")
        )
    };
    writeln!(md, "- {what}. The paper's ± dominates the combined error: crumble's seed scatter of α is at most {se_max:.3} here, so variants that differ from each other by many of their own standard errors are all {sig_lo:.1}–{sig_hi:.1} combined σ from the paper.").unwrap();
    writeln!(
        md,
        "- The runs' own wall times (`summary.json`), summed per variant: {} (one or two runs at a time).\n",
        results
            .iter()
            .map(|r| format!("{} {:.0} s", r.variant.slug, r.analysis.run_sum(|c| c.seconds)))
            .collect::<Vec<_>>()
            .join(", ")
    )
    .unwrap();
}

/// Every variant's scene fields and equilibrium model.
fn variants_table(md: &mut String, results: &[VariantResult]) {
    writeln!(md, "## The variants\n").unwrap();
    writeln!(
        md,
        "| variant | slug (runs folder) | scene fields set | equilibrium model |"
    )
    .unwrap();
    writeln!(md, "|---|---|---|---|").unwrap();
    for r in results {
        writeln!(
            md,
            "| {} | `{}` | {} | {} |",
            r.variant.label,
            r.variant.slug,
            r.variant
                .set
                .iter()
                .map(|s| format!("`{s}`"))
                .collect::<Vec<_>>()
                .join(", "),
            r.variant.check.name()
        )
        .unwrap();
    }
}

/// The equilibrium check of every variant, by rest kind.
fn equilibrium_table(md: &mut String, profile: &Profile, results: &[VariantResult]) {
    let e = &profile.equilibrium;
    writeln!(
        md,
        "\n## Every rest state against the equilibrium of its own model\n"
    )
    .unwrap();
    writeln!(md, "One run per variant (its scene, with {} discs, width {}, mesh {}, {} generations, seed {}), every fragment settled in generations 1–{} checked at the moment it comes to rest, against the deposit at that time: its contacts found again from the geometry (gap below the method's contact tolerance, `CONTACT_TOL` = 1e-9 for the kinematic methods; the method's own contact list is not used), then the balance of its model: `NoSlip` = unlimited friction (`src/offlattice/checks/no_slip.rs`, every contact force in the half-plane f·n ≥ 0, decided by the Farkas dual), `Frictionless` = normal forces only, `Coulomb(μ)` = the friction cone (`src/offlattice/checks/equilibrium.rs`, non-negative least squares, residual ≤ 1e-6 of the weight). Code: `src/offlattice/checks/rest_check.rs`. The initial sedimentation (generation 0) is not checked.\n",
        e.discs, e.width, e.mesh, e.generations, e.seed, e.generations).unwrap();
    writeln!(md, "Kinematic and Rolling are checked with `NoSlip`: rolling without slipping is that model by construction, and the kinematic rule's rest (rule 3: two supports straddling the COM, or a COM above a single contact) is an equilibrium when friction is large enough, not a frictionless one (`results/equilibrium.md`: 41 % of its stable rests are frictionless equilibria). Its jammed and hooked fragments and its hanging ones are not rests by rule 3, so they may fail; the failures are counted by rest kind.\n").unwrap();
    let mut kinds: Vec<String> = Vec::new();
    for r in results {
        for k in r.equilibrium.tally.by_rest.keys() {
            if !kinds.contains(k) {
                kinds.push(k.clone());
            }
        }
    }
    let order = [
        "stable",
        "hanging",
        "jammed (not hooked)",
        "jammed, hooked",
        "frozen (cap)",
        "step cap",
    ];
    kinds.sort_by_key(|k| order.iter().position(|o| o == k).unwrap_or(99));
    write!(md, "| variant | model | fragments checked | failures |").unwrap();
    for k in &kinds {
        write!(md, " {k}: failed / checked |").unwrap();
    }
    writeln!(md, " seconds |").unwrap();
    writeln!(md, "|---|---|---|---|{}---|", "---|".repeat(kinds.len())).unwrap();
    for r in results {
        let t = &r.equilibrium.tally;
        write!(
            md,
            "| {} | {} | {} | {} |",
            r.variant.label,
            r.variant.check.name(),
            t.checked(),
            t.failed()
        )
        .unwrap();
        for k in &kinds {
            let (c, f) = t.by_rest.get(k).copied().unwrap_or((0, 0));
            write!(md, " {f} / {c} |").unwrap();
        }
        writeln!(md, " {:.0} |", r.equilibrium.seconds).unwrap();
    }
}

/// h_∞, the solid fraction and the rest shares of every variant, per mesh.
fn per_mesh_tables(md: &mut String, results: &[VariantResult]) {
    let a0 = &results[0].analysis;
    let ms = a0.mesh_values();
    writeln!(md, "\n## h_∞ and the rest shares per mesh\n").unwrap();
    writeln!(
        md,
        "h_∞ (the fitted asymptote of `height_mean_surface`), mean ± se over seeds:\n"
    )
    .unwrap();
    // One row per variant, one column per mesh: key's mean ± se over seeds, × scale.
    let per_mesh = |md: &mut String, key: MeshColumn, scale: f64, digits: usize| {
        write!(md, "| variant |").unwrap();
        for l in &ms {
            write!(md, " l = {} |", crate::io::output::num(*l)).unwrap();
        }
        writeln!(md, "\n|---|{}", "---|".repeat(ms.len())).unwrap();
        for r in results {
            write!(md, "| {} |", r.variant.label).unwrap();
            for &l in &ms {
                let (v, se) = r.analysis.at_mesh_value(l, key);
                write!(md, " {} |", pm(scale * v, scale * se, digits)).unwrap();
            }
            writeln!(md).unwrap();
        }
    };
    per_mesh(&mut *md, |c| c.h_inf, 1.0, 1);
    writeln!(
        md,
        "\nBulk solid fraction of the steady state (`solid_fraction`), mean ± se over seeds:\n"
    )
    .unwrap();
    per_mesh(&mut *md, |c| c.solid_fraction, 1.0, 4);
    for (k, what) in SHARES {
        writeln!(
            md,
            "\n{what} of the steady-state fragments, %, mean ± se over seeds:\n"
        )
        .unwrap();
        per_mesh(&mut *md, k, 100.0, 2);
    }
}

/// α by the other readings: from height_2com, over the three largest meshes, and the
/// local slopes.
fn alpha_readings(md: &mut String, results: &[VariantResult]) {
    let a0 = &results[0].analysis;
    writeln!(md, "\n## α by other readings\n").unwrap();
    writeln!(md, "From `height_2com` (twice the mean centre height) instead of the mean surface height (`alpha_2com`); fitted over the three largest meshes only (the analysis's other range of `alpha`); and the local slopes of ln h_∞ between neighbouring meshes (per seed, then mean ± se). All from `analysis.json`.\n").unwrap();
    let slopes0 = a0.local_slopes(|c| c.h_inf);
    let alt_range = a0
        .quantity("alpha")
        .other_range
        .map_or("–".to_string(), |o| o.range);
    write!(md, "| variant | α (h_2com) | α ({alt_range}) |").unwrap();
    for ((x, y), _) in &slopes0 {
        write!(
            md,
            " slope {}–{} |",
            crate::io::output::num(*x),
            crate::io::output::num(*y)
        )
        .unwrap();
    }
    writeln!(md, "\n|---|---|---|{}", "---|".repeat(slopes0.len())).unwrap();
    for r in results {
        let a = &r.analysis;
        let q2 = a.quantity("alpha_2com");
        let (v2, s2) = (q2.value.get(), q2.se.get());
        let o = a.quantity("alpha").other_range.unwrap_or_default();
        write!(
            md,
            "| {} | {} | {} |",
            r.variant.label,
            pm(v2, s2, 3),
            pm(o.value.get(), o.se.get(), 3)
        )
        .unwrap();
        for (_, e) in a.local_slopes(|c| c.h_inf) {
            write!(md, " {} |", pm(e.value, e.se, 3)).unwrap();
        }
        writeln!(md).unwrap();
    }
}
