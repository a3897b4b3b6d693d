//! The off-lattice model's observables (Figs. 2–5 of the paper): the asymptotic filling
//! height h_∞ and relaxation time n0, the masses per portion and per fragment, the
//! fragment mass distribution f(m) with its dust exponent τ and chunk mass m_c, and the
//! bulk solid fraction. Declared here as data: [`COLUMNS`] (each run's values),
//! [`QUANTITIES`] (what is fitted over them, against the paper) and [`FIGURES`] (what
//! [`super::offlattice_figures`] draws).

use super::figures::{output_dirs, SysOf};
use super::quantities::{
    column_keys, fit_all, run_row, z_quantity, Extract, Fit, FittedQuantity, RunColumn,
};
use super::relax::{relax_with, steady_histogram, steady_mean, steady_share, sum_from, Relaxed};
use super::runs::Run;
use super::systematics::Choices;
use super::table::{csv_write, n, ModelAnalysis, Table};
use crate::core::paper;
use crate::studies::reproduce::fit;
use std::path::Path;

/// What the off-lattice analysis derives once per run, for [`COLUMNS`] to read.
pub(super) struct OffRun {
    /// The relaxation of `height_mean_surface` (h_n), which sets the steady state.
    pub rel: Relaxed,
    /// The relaxation of `height_2com`, the check of α.
    rel2: Relaxed,
    /// discs / portions, per generation, averaged over the steady state (M/N_p).
    portion_mass: f64,
    /// f(m) of the steady state, binned as the choices say.
    pub dist: fit::MassDistribution,
    c: Choices,
}

impl OffRun {
    fn st(&self) -> usize {
        self.rel.steady_start
    }
}

/// a / b per generation, NaN where b is 0.
fn ratio(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter()
        .zip(b)
        .map(|(x, y)| if *y > 0.0 { x / y } else { f64::NAN })
        .collect()
}

/// The steady-state mean of `num / den`, per generation, of run `r`.
fn steady_ratio(r: &Run, d: &OffRun, num: &str, den: &str) -> f64 {
    steady_mean(&ratio(r.column(num), r.column(den)), d.st())
}

/// The rest kind `kind` as a share of the steady state's fragments.
fn share(r: &Run, d: &OffRun, kind: &str) -> f64 {
    steady_share(r.column(kind), r.column("fragments"), d.st())
}

/// The columns of `tables/offlattice_runs.csv` and of each run in analysis.json, after
/// the relaxation columns both models share. Rest kinds are shares of the steady
/// state's fragments; the capped and faulty outcomes counts over every generation (the
/// initial sedimentation, generation 0, included); the cost is per disc and generation
/// (each generation's `seconds`: settling and cutting; generation 0, the initial packing,
/// left out).
pub(super) const COLUMNS: &[RunColumn<OffRun>] = &[
    RunColumn {
        key: "h_inf",
        value: Extract::Run(|_, d| d.rel.fit.map_or(f64::NAN, |f| f.h_inf)),
    },
    RunColumn {
        key: "h_inf_2com",
        value: Extract::Run(|_, d| d.rel2.fit.map_or(f64::NAN, |f| f.h_inf)),
    },
    RunColumn {
        key: "n0_2com",
        value: Extract::Run(|_, d| d.rel2.fit.map_or(f64::NAN, |f| f.n0)),
    },
    RunColumn {
        key: "h_steady",
        value: Extract::Run(|r, d| steady_mean(r.column("height_mean_surface"), d.st())),
    },
    RunColumn {
        key: "solid_fraction",
        value: Extract::Run(|r, d| steady_mean(r.column("solid_fraction_bulk"), d.st())),
    },
    RunColumn {
        key: "portion_mass",
        value: Extract::Run(|_, d| d.portion_mass),
    },
    RunColumn {
        key: "fragment_mass",
        value: Extract::Run(|r, d| steady_ratio(r, d, "discs", "fragments")),
    },
    RunColumn {
        key: "fragments_per_portion",
        value: Extract::Run(|r, d| steady_ratio(r, d, "fragments", "portions")),
    },
    // Over the dust range 1 ≤ m ≤ (M/N_p)/10 (as the choices say).
    RunColumn {
        key: "tau",
        value: Extract::Run(|_, d| {
            fit::dust_tau(&d.dist, d.c.dust_lo, d.portion_mass / d.c.dust_hi_div)
        }),
    },
    // With the τ of its seed at the largest mesh: `chunk_masses`.
    RunColumn {
        key: "m_c",
        value: Extract::AcrossRuns,
    },
    RunColumn {
        key: "seconds",
        value: Extract::Run(|r, _| r.seconds),
    },
    RunColumn {
        key: "jammed_share",
        value: Extract::Run(|r, d| share(r, d, "jammed")),
    },
    RunColumn {
        key: "jammed_hooked_share",
        value: Extract::Run(|r, d| share(r, d, "jammed_hooked")),
    },
    RunColumn {
        key: "hanging_share",
        value: Extract::Run(|r, d| share(r, d, "hanging")),
    },
    RunColumn {
        key: "frozen_cap_share",
        value: Extract::Run(|r, d| share(r, d, "frozen_cap")),
    },
    RunColumn {
        key: "step_cap_share",
        value: Extract::Run(|r, d| share(r, d, "step_cap")),
    },
    RunColumn {
        key: "frozen_cap_count",
        value: Extract::Run(|r, _| sum_from(r.column("frozen_cap"), 0)),
    },
    RunColumn {
        key: "step_cap_count",
        value: Extract::Run(|r, _| sum_from(r.column("step_cap"), 0)),
    },
    RunColumn {
        key: "violations",
        value: Extract::Run(|r, _| sum_from(r.column("violations"), 0)),
    },
    RunColumn {
        key: "seconds_per_disc_generation",
        value: Extract::Run(|r, _| {
            sum_from(r.column("seconds"), 1) / sum_from(r.column("discs"), 1)
        }),
    },
];

/// The off-lattice quantities of the report, in its order.
pub(super) const QUANTITIES: &[FittedQuantity] = &[
    FittedQuantity {
        key: "alpha",
        what: "h_∞ ∝ l^α (Fig. 2)",
        fit: Fit::Exponent("h_inf"),
        paper: paper::ALPHA,
        paper_note: "best fit; ± from d_f = 1.67 ± 0.03",
        plot: Some("fig2_height"),
    },
    FittedQuantity {
        key: "alpha_2com",
        what: "α from height_2com (check)",
        fit: Fit::Exponent("h_inf_2com"),
        paper: paper::ALPHA,
        paper_note: "as α",
        plot: None,
    },
    z_quantity(0, "fig2_height"),
    z_quantity(1, "fig2_height"),
    z_quantity(2, "fig2_height"),
    z_quantity(3, "fig2_height"),
    z_quantity(4, "fig2_height"),
    z_quantity(5, "fig2_height"),
    FittedQuantity {
        key: "d_f",
        what: "d_f = 2 − α",
        fit: Fit::TwoMinusExponent("h_inf"),
        paper: paper::D_F,
        paper_note: "Eq. (3)",
        plot: None,
    },
    FittedQuantity {
        key: "portion_mass_exponent",
        what: "M/N_p ∝ l^d_f, portions counted in the cut",
        fit: Fit::Exponent("portion_mass"),
        paper: paper::D_F,
        paper_note: "= d_f",
        plot: Some("fig3_fragment_mass"),
    },
    FittedQuantity {
        key: "fragment_mass_exponent",
        what: "M/N_f ∝ l (Fig. 3)",
        fit: Fit::Exponent("fragment_mass"),
        paper: paper::FRAGMENT_MASS_EXPONENT,
        paper_note: "M/N_f ∝ l",
        plot: Some("fig3_fragment_mass"),
    },
    FittedQuantity {
        key: "fragments_per_portion_exponent",
        what: "N_f/N_p ∝ l^(d_f − 1), Eq. (4)",
        fit: Fit::Exponent("fragments_per_portion"),
        paper: paper::FRAGMENTS_PER_PORTION_EXPONENT,
        paper_note: "d_f − 1",
        plot: None,
    },
    FittedQuantity {
        key: "tau",
        what: "dust exponent τ (Fig. 4)",
        fit: Fit::AtLargestMesh {
            column: "tau",
            range: |l| format!("l = {}, 1 ≤ m ≤ (M/N_p)/10", n(l)),
            alt_range: |l| format!("l = {}", n(l)),
        },
        paper: paper::TAU,
        paper_note: "from d_f (2 − τ) = 1 with d_f = 1.695",
        plot: Some("fig4_mass_distribution"),
    },
    FittedQuantity {
        key: "m_c_exponent",
        what: "m_c ∝ l^d_f (Fig. 5)",
        fit: Fit::Exponent("m_c"),
        paper: paper::M_C_EXPONENT,
        paper_note: "m_c = 0.304 l^1.695",
        plot: Some("fig5_chunk_mass"),
    },
    FittedQuantity {
        key: "m_c_prefactor",
        what: "prefactor of m_c (Fig. 5)",
        fit: Fit::Prefactor {
            column: "m_c",
            range_note: "meshes with an interior maximum",
        },
        paper: paper::M_C_PREFACTOR,
        paper_note: "m_c = 0.304 l^1.695",
        plot: Some("fig5_chunk_mass"),
    },
    FittedQuantity {
        key: "scaling_relation",
        what: "d_f (2 − τ), d_f = m_c exponent, Eq. (6)",
        fit: Fit::ChunkScaling {
            mass: "m_c",
            tau: "tau",
        },
        // An identity of the paper's scaling argument, not a measured value.
        paper: paper::PaperValue {
            value: 1.0,
            se: 0.0,
        },
        paper_note: "d_f (2 − τ) = 1",
        plot: None,
    },
    FittedQuantity {
        key: "solid_fraction_exponent",
        what: "bulk solid fraction ∝ l^(d_f − 2)",
        fit: Fit::Exponent("solid_fraction"),
        paper: paper::SOLID_FRACTION_EXPONENT,
        paper_note: "implied: d_f − 2 with d_f = 1.67 ± 0.03",
        plot: Some("solid_fraction"),
    },
];

/// The off-lattice figures (`plots/<stem>.*`) and their captions in REPORT.md.
pub(super) const FIGURES: &[(&str, &str)] = &[
    ("fig2_height", "Fig. 2: h_∞(l) and n0(l), off-lattice"),
    (
        "height_relaxation",
        "h_n against n for every mesh, off-lattice",
    ),
    (
        "height_deviation",
        "h_∞ − h_n against n on a log axis, off-lattice",
    ),
    ("fig3_fragment_mass", "Fig. 3: M/N_f(l), and M/N_p(l)"),
    ("fig4_mass_distribution", "Fig. 4: f(m, l) and its collapse"),
    ("fig5_chunk_mass", "Fig. 5: m_c(l)"),
    (
        "solid_fraction",
        "steady-state bulk solid fraction, off-lattice",
    ),
];

/// The off-lattice analysis; writes its tables and plots under `out`.
pub fn offlattice(runs: &[Run], out: &Path) -> Result<ModelAnalysis, String> {
    offlattice_with(runs, Some(out), &Choices::NOMINAL, &SysOf::new())
}

/// What the off-lattice analysis derives of run `r` under the choices `c`.
fn derive(r: &Run, c: &Choices) -> OffRun {
    let rel = relax_with(r.column("height_mean_surface"), c);
    let st = rel.steady_start;
    let d = fit::log_binned_with(&steady_histogram(r, st), c.bins_per_octave);
    OffRun {
        rel2: relax_with(r.column("height_2com"), c),
        portion_mass: steady_mean(&ratio(r.column("discs"), r.column("portions")), st),
        dist: d,
        rel,
        c: *c,
    }
}

/// The m_c of every run, with the τ of its seed at the largest mesh: the position of the
/// maximum of m^τ f(m) over m ≥ (M/N_p)/10.
fn chunk_masses(t: &mut Table, runs: &[Run], derived: &[OffRun], c: &Choices) {
    let lmax = t.largest_mesh();
    for (r, d) in runs.iter().zip(derived) {
        let tau = t.get(lmax, r.seed, "tau");
        let mc = fit::chunk_mass_with(&d.dist, tau, d.portion_mass / c.dust_hi_div, c.chunk);
        t.set(r.mesh, r.seed, "m_c", mc);
    }
}

/// The off-lattice analysis under the choices `c`; its tables and plots under `out` if
/// given (a variant of the systematic spread writes none); the plots' legends show the
/// systematic uncertainties `sys` beside the statistical ones.
pub fn offlattice_with(
    runs: &[Run],
    out: Option<&Path>,
    c: &Choices,
    sys: &SysOf,
) -> Result<ModelAnalysis, String> {
    let mut t = Table::new(runs);
    let derived: Vec<OffRun> = runs.iter().map(|r| derive(r, c)).collect();
    for (r, d) in runs.iter().zip(&derived) {
        t.insert(r, run_row(r, &d.rel, d, COLUMNS));
    }
    chunk_masses(&mut t, runs, &derived, c);
    let fitted = fit_all(QUANTITIES, FIGURES, &t);
    let keys = column_keys(COLUMNS);
    if let Some(out) = out {
        let (tables, plots_dir) = output_dirs(out)?;
        t.write_runs(&tables.join("offlattice_runs.csv"), runs, &keys)?;
        csv_write(
            &tables.join("offlattice_relaxation.csv"),
            "mesh,seed,generation,height_mean_surface,fit",
            &relaxation_rows(runs, &derived),
        )?;
        t.write_per_mesh(&tables.join("offlattice_per_mesh.csv"), &keys)?;
        super::offlattice_figures::draw(&plots_dir, runs, &t, &fitted, sys)?;
    }
    let system = t.system(runs, "discs");
    Ok(t.finish("offlattice", fitted.quantities, system, &keys, FIGURES))
}

/// `tables/offlattice_relaxation.csv`: h_n of every run and generation beside its fit.
fn relaxation_rows(runs: &[Run], derived: &[OffRun]) -> Vec<String> {
    let mut rows = Vec::new();
    for (r, d) in runs.iter().zip(derived) {
        let rel = &d.rel;
        for (g, v) in r.column("height_mean_surface").iter().enumerate() {
            let fitted = rel.fit.map_or(f64::NAN, |f| {
                if g >= rel.fit_start {
                    f.h_inf - f.a * (-((g - rel.fit_start) as f64) / f.n0).exp()
                } else {
                    f64::NAN
                }
            });
            rows.push(format!(
                "{},{},{g},{},{}",
                n(r.mesh),
                r.seed,
                n(*v),
                n(fitted)
            ));
        }
    }
    rows
}
