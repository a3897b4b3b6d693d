//! REPORT.md of an analysis: the results beside the paper, the definitions, the runs and
//! their relaxation times, the plots, and where crumble and the paper differ.

use super::runs::Run;
use super::table::{get, key, n, ModelAnalysis};
use super::{Beside, Provenance};
use std::fmt::Write as _;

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

/// A difference from the paper larger than this many combined σ is called significant
/// (two-sided 95 % for a Gaussian σ; with 3 seeds the stat part is itself uncertain).
const SIGNIFICANT: f64 = 2.0;

/// A σ above this share of the paper's value: the comparison is not a test (with the
/// paper's z = 1, σ > 0.2 admits both z = 0.6 and z = 1.4 at 2 σ).
const UNMEASURED: f64 = 0.2;

/// `v` with as many decimals as [`fmt_est`] gives an uncertainty `se`.
fn fmt_num(v: f64, se: f64) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    let digits = if se.is_finite() && se > 0.0 {
        ((-se.log10()).floor() as i32 + 1).clamp(0, 6) as usize
    } else {
        3
    };
    format!("{v:.digits$}")
}

pub(super) const DEFINITIONS: &str = "\
- **Uncertainties**: stat: every quantity is estimated once per seed (an independent run of the \
whole mesh series) and quoted as the mean over seeds ± its standard error s/√S. For Gaussian \
per-seed estimates this covers the truth with probability 1/√3 = 58 % for S = 3 seeds, 64 % \
for 6 (Student's t with S − 1 degrees of freedom inside ±1); `tests/oracles/reproduce_fits.rs` \
checks that rate on synthetic data. sys: the analysis is repeated with one choice changed at \
a time (the variants below); per source, the half-range (max − min)/2 of the values of its \
variants and the nominal; the sources (independent choices) added in quadrature. The \
half-range, not the standard deviation of the variants: with two or three variants per \
source a standard deviation is itself a guess, and the half-range is the smallest ± that \
covers every defensible choice (for a value spread uniformly between the variants it is \
√3 standard deviations, so it errs on the wide side). σ = √(stat² + sys²). The difference \
column is (crumble − paper) / √(σ² + σ_paper²), σ_paper = 0 where the paper gives none; \
`tests/oracles/reproduce_systematics.rs` checks the spread on synthetic data with a known \
answer.
- **Sources of sys** (variants; the nominal choice in brackets): fit range in l [every \
mesh]: without the smallest mesh, without the largest (for a value at the largest mesh: \
the second-largest); steady-state start [max(n_s + 3 n0, G/2 + 1)]: G/2 + 1, \
max(n_s + 3 n0, 2G/3 + 1); relaxation-fit start [n_s]: n_s + 1, n_s + 2; binning of f(m) \
[4 bins per factor 2]: 2, 8; dust range of τ [1 ≤ m ≤ (M/N_p)/10, m_c searched above \
(M/N_p)/10]: upper end (M/N_p)/5, (M/N_p)/20, lower end m ≥ 2; m_c estimator [parabola \
through the highest bin of m^τ f and its neighbours]: the highest bin unrefined, a \
least-squares parabola through five bins; z estimator (z quantities but `z_exp`): the \
spread of `z`, `z_fraction`, `z_two_exp_slow`, `z_late50`, `z_late75`.
- **Relaxation times** (each fitted as n0 ∝ l^z, the paper's z = 1): `z`: the integrated \
relaxation time Σ_{n ≥ n_s} (x_∞ − x_n)/(x_∞ − x_{n_s}) − ½, x_∞ the steady mean (n0 for \
one exponential to 1/(12 n0); the amplitude-weighted mean time of several); `z_fraction`: \
the generations after n_s to come within 10 % of x_∞ − x_{n_s} (log-interpolated), / ln 10 \
(n0 for one exponential; 10 %: above the quick profile's noise, a few per cent of the \
initial distance); `z_two_exp_slow`: the slow time of x_n = x_∞ − a₁ e^(−n/n₁) − \
a₂ e^(−n/n₂), n₂ ≥ 2 n₁, not resolved where its share of the amplitude is below 2 % or it \
sits at n₂ = 2 n₁ (one time only); `z_late50`, `z_late75`: one exponential fitted from \
the first generation where 50 % or 75 % of the distance x_∞ − x_{n_s} is covered, so that \
the front of the approach weighs nothing (the late approach); `z_exp`: the single exponential below (kept for \
comparison; it catches the lattice's fast drop, so it is not in the z-estimator \
spread). Each not resolved below 0.5 or above G generations. These are of the column the model relaxes by (off-lattice h_n, lattice ν_n); the lattice's `z_h` and `z_fragments` are the single exponential of its height h_n and of its number of fragments (the paper's n0 ∝ l does not name the observable, and on the lattice they relax differently).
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

pub(super) fn report_md(
    models: &[ModelAnalysis],
    prov: &Provenance,
    sweeps: &[String],
    link: &str,
    off_runs: &[Run],
    lat_runs: &[Run],
) -> String {
    let mut md = header(prov, sweeps, off_runs, lat_runs);
    results(&mut md, models);
    writeln!(md, "\n## Definitions\n\n{DEFINITIONS}").unwrap();
    runs_table(&mut md, models);
    plots(&mut md, models, link);
    differences(&mut md, models, &prov.beside);
    unmeasured(&mut md, models, &prov.beside);
    agree_with_method(&mut md, models);
    reasons(&mut md);
    md
}

/// The title, what made the runs and their wall times.
fn header(prov: &Provenance, sweeps: &[String], off_runs: &[Run], lat_runs: &[Run]) -> String {
    let mut md = String::new();
    writeln!(md, "# crumble against the paper\n").unwrap();
    writeln!(
        md,
        "Written by `crumble analyse` from the runs of {} (made by `{}`). Paper: Wolf et al., \
Powders and Grains 2009. Timings are the runs' own (`summary.json`), taken under the load \
of the machine that ran them: they are not benchmarks.\n",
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
    let cpu = crate::core::sum::sum(off_runs.iter().chain(lat_runs).map(|r| r.seconds));
    writeln!(md, "Sum of the runs' own wall times: {cpu:.0} s.\n").unwrap();
    md
}

/// The table of every quantity beside the paper.
fn results(md: &mut String, models: &[ModelAnalysis]) {
    writeln!(md, "## Results\n").unwrap();
    writeln!(md, "σ = √(stat² + sys²): stat is the standard error over seeds, sys the spread over the analysis choices (half-range per source, sources in quadrature; see Definitions). A difference from the paper is **significant** when |crumble − paper| > {SIGNIFICANT} √(σ² + σ_paper²).\n").unwrap();
    for m in models {
        writeln!(md, "- {}: {}", m.model, m.system).unwrap();
    }
    writeln!(md).unwrap();
    writeln!(md, "| model | quantity | key | paper | crumble ± stat | ± sys (largest sources) | σ | (crumble − paper)/σ | significant | stat only: (crumble − paper)/stat | fit range | crumble, other range (check) |").unwrap();
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|").unwrap();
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
            let sources = q
                .sys
                .sources
                .iter()
                .take(2)
                .map(|(s, v)| format!("{s} {}", fmt_num(*v, q.value.se)))
                .collect::<Vec<_>>()
                .join("; ");
            let f = |x: f64| {
                if x.is_finite() {
                    format!("{x:+.1}")
                } else {
                    "n/a".into()
                }
            };
            writeln!(
                md,
                "| {} | {} | `{}` | {} ({}) | {} | {} ({}) | {} | {} | {} | {} | {} | {} |",
                m.model,
                q.what,
                q.key,
                paper,
                q.paper_note,
                fmt_est(q.value.value, q.value.se),
                fmt_num(q.sys.total, q.value.se),
                if sources.is_empty() {
                    "none moved it".into()
                } else {
                    sources
                },
                fmt_num(q.sigma(), q.value.se),
                f(sig),
                if !sig.is_finite() {
                    "n/a"
                } else if sig.abs() > SIGNIFICANT {
                    "**yes**"
                } else {
                    "no"
                },
                f(q.sigmas_stat()),
                q.fit_range,
                alt,
            )
            .unwrap();
        }
    }
}

/// The relaxation times and steady state of every run.
fn runs_table(md: &mut String, models: &[ModelAnalysis]) {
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
}

/// Every figure of the models analysed ([`ModelAnalysis::figures`]).
fn plots(md: &mut String, models: &[ModelAnalysis], link: &str) {
    writeln!(md, "\n## Plots\n").unwrap();
    writeln!(md, "Each plot is an SVG and a PNG; the CSV beside it holds every series drawn (`panel,series,x,y,y_se`). Tables of every run and mesh: `{link}tables/`. The paper's lines are dashed black; where the paper gives only an exponent, its line has the paper's slope through the geometric mean of crumble's points.\n").unwrap();
    for (stem, what) in models.iter().flat_map(|m| m.figures) {
        writeln!(md, "### {what}\n\n![{what}]({link}plots/{stem}.png)\n\n(`{link}plots/{stem}.svg`, `{link}plots/{stem}.csv`)\n").unwrap();
    }
}

/// The quantities that differ from the paper by more than [`SIGNIFICANT`] σ.
fn differences(md: &mut String, models: &[ModelAnalysis], beside: &[Beside]) {
    writeln!(md, "## Where crumble and the paper differ\n").unwrap();
    if beside.is_empty() {
        writeln!(md, "No analysis of another reading of the model was given (`crumble analyse --beside NAME=DIR`): each difference below is open unless one of the hypotheses at the end is measured.\n").unwrap();
    } else {
        writeln!(md, "Under each quantity listed, the same quantity in the analyses of other readings of the model (`--beside`) and where it stands there against the paper: a difference that is within {SIGNIFICANT} σ under a reading, with σ small enough to be a test, goes with that reading (a measurement: `crumble side-by-side` of the two analyses gives every quantity of both); one that differs from the paper under every reading is not explained by the reading, and is open.\n").unwrap();
    }
    writeln!(
        md,
        "Counting the method (σ = √(stat² + sys²)), these differ by more than {SIGNIFICANT} σ:\n"
    )
    .unwrap();
    let mut any = false;
    for m in models {
        for q in &m.quantities {
            let s = q.sigmas();
            if s.is_finite() && s.abs() > SIGNIFICANT {
                any = true;
                writeln!(
                    md,
                    "- {} `{}`: crumble {} ± {} (stat) ± {} (sys) against the paper's {} ({:+.1} σ).",
                    m.model,
                    q.key,
                    fmt_num(q.value.value, q.value.se),
                    fmt_num(q.value.se, q.value.se),
                    fmt_num(q.sys.total, q.value.se),
                    q.paper,
                    s
                )
                .unwrap();
                for line in beside_lines(m.model, q.key, beside) {
                    writeln!(md, "{line}").unwrap();
                }
            } else if !s.is_finite() {
                any = true;
                writeln!(md, "- {} `{}`: no uncertainty could be estimated (too few seeds or meshes with a value).", m.model, q.key).unwrap();
            }
        }
    }
    if !any {
        writeln!(md, "none.").unwrap();
    }
}

/// The sub-bullets under a difference from the paper: quantity `key` of `model` in each
/// analysis of another reading, and what it says of the difference (explained by that
/// reading, persisting, or not measured there).
fn beside_lines(model: &str, key: &str, beside: &[Beside]) -> Vec<String> {
    let mut out = Vec::new();
    for b in beside {
        let Some(f) = b.file.model(model) else {
            out.push(format!(
                "  - under {}: `{}` has no {model} analysis.",
                b.name,
                b.path.display()
            ));
            continue;
        };
        if !f.quantities.contains_key(key) {
            out.push(format!(
                "  - under {} (`{}`): not in that analysis (made before the quantity existed, or of another profile).",
                b.name,
                b.path.display()
            ));
            continue;
        }
        let q = f.quantity(key);
        let (v, se, sys) = (q.value.get(), q.se.get(), q.sys.get());
        let paper = q.paper.get();
        let paper_se = if q.paper_se.get().is_finite() {
            q.paper_se.get()
        } else {
            0.0
        };
        let sigma = super::uncertainty::combined(se, if sys.is_finite() { sys } else { 0.0 });
        let sigmas = (v - paper) / (sigma.powi(2) + paper_se.powi(2)).sqrt();
        let verdict = if !(v.is_finite() && sigmas.is_finite()) {
            "not estimated there".to_string()
        } else if sigmas.abs() > SIGNIFICANT {
            format!("differs from the paper there ({sigmas:+.1} σ)")
        } else if sigma > UNMEASURED * paper.abs() {
            format!(
                "within {SIGNIFICANT} σ there, but σ exceeds {:.0} % of the paper's value: not a test",
                100.0 * UNMEASURED
            )
        } else {
            format!("within {SIGNIFICANT} σ of the paper there ({sigmas:+.1} σ), σ small enough to be a test")
        };
        out.push(format!(
            "  - under {} (`{}`): {} ± {} (stat) ± {} (sys); {verdict}.",
            b.name,
            b.path.display(),
            fmt_num(v, se),
            fmt_num(se, se),
            fmt_num(sys, se),
        ));
    }
    out
}

/// The quantities within [`SIGNIFICANT`] σ only because σ is large.
fn unmeasured(md: &mut String, models: &[ModelAnalysis], beside: &[Beside]) {
    writeln!(md, "\nWithin {SIGNIFICANT} σ only because σ exceeds {:.0} % of the paper's value: not measured at this size (the choices of the analysis move it more than the test could resolve), neither reproduced nor refuted:\n", 100.0 * UNMEASURED).unwrap();
    let mut any = false;
    for m in models {
        for q in &m.quantities {
            let s = q.sigmas();
            if s.is_finite() && s.abs() <= SIGNIFICANT && q.sigma() > UNMEASURED * q.paper.abs() {
                any = true;
                writeln!(
                    md,
                    "- {} `{}`: {} ± {} (σ; largest source: {}).",
                    m.model,
                    q.key,
                    fmt_num(q.value.value, q.sigma()),
                    fmt_num(q.sigma(), q.value.se),
                    q.sys
                        .sources
                        .first()
                        .map_or("–".to_string(), |(n, v)| format!(
                            "{n}, ± {}",
                            fmt_num(*v, q.sigma())
                        ))
                )
                .unwrap();
                for line in beside_lines(m.model, q.key, beside) {
                    writeln!(md, "{line}").unwrap();
                }
            }
        }
    }
    if !any {
        writeln!(md, "none.").unwrap();
    }
}

/// The quantities significant on the statistical error alone, within [`SIGNIFICANT`] σ
/// once the systematic is counted.
fn agree_with_method(md: &mut String, models: &[ModelAnalysis]) {
    writeln!(md, "\nSignificant on the statistical error alone, but within {SIGNIFICANT} σ once the method is counted, with σ small enough to be a test (these agree with the paper; the analysis choices, not the seeds, set their uncertainty):\n").unwrap();
    let mut any = false;
    for m in models {
        for q in &m.quantities {
            let (s, s0) = (q.sigmas(), q.sigmas_stat());
            let unmeasured = q.sigma() > UNMEASURED * q.paper.abs();
            if s.is_finite() && s.abs() <= SIGNIFICANT && s0.abs() > SIGNIFICANT && !unmeasured {
                any = true;
                writeln!(
                    md,
                    "- {} `{}`: {:+.1} stat-only σ, {:+.1} σ; largest source: {}.",
                    m.model,
                    q.key,
                    s0,
                    s,
                    q.sys
                        .sources
                        .first()
                        .map_or("–".to_string(), |(n, v)| format!(
                            "{n} (± {})",
                            fmt_num(*v, q.sigma())
                        ))
                )
                .unwrap();
            }
        }
    }
    if !any {
        writeln!(md, "none.").unwrap();
    }
}

/// Why crumble and the paper may differ, as hypotheses.
fn reasons(md: &mut String) {
    writeln!(
        md,
        "\nPossible reasons, as hypotheses to test rather than findings: (1) system size — a \
container only a few tens of the largest meshes wide, with few portions per row at the \
largest l, lets h_∞ and the chunk statistics at large l carry finite-size effects (the \
`system` lines above give this sweep's sizes; only sweeps at several sizes can measure \
them); (2) the settling rule's open details \
(crumble's pivot about the outermost supporting contact, the own-disc pivot, jammed \
fragments left in place: README, \"The settling rule\"), which change how loose the packing \
gets; (3) the fit ranges and the definitions above (τ's dust range, m_c as the maximum of \
m^τ f, box counting up to l/2), which the paper does not state; (4) few seeds: with 3 seeds \
the stat ± is itself uncertain by about 50 %, and a 2–3 σ difference is not rare; (5) the \
method: the sys column is the spread over the choices listed in Definitions only; a choice \
not varied (e.g. another form than a power law, the paper's own estimators) is not in it."
    )
    .unwrap();
}

#[cfg(test)]
mod tests {
    use super::*;

    fn beside(name: &str, value: f64, se: f64, sys: f64) -> Beside {
        let json = serde_json::json!({"lattice": {"quantities": {"z": {
            "value": value, "se": se, "sys": sys, "paper": 1.0, "paper_se": 0.0
        }}}});
        Beside {
            name: name.into(),
            path: format!("runs/{name}").into(),
            file: serde_json::from_str(&json.to_string()).unwrap(),
        }
    }

    #[test]
    fn another_reading_explains_a_difference_only_if_it_is_a_test_within_two_sigma() {
        // Hand-worked: (0.95 − 1) / √(0.03² + 0.04²) = −1.0 σ, σ = 0.05 ≤ 0.2: explained;
        // (0.5 − 1) / 0.05 = −10 σ: persists; (0.9 − 1) / √(0.3² + 0.4²) = −0.2 σ but
        // σ = 0.5 > 0.2: no test; a model the file lacks is said so.
        let readings = [
            beside("explains", 0.95, 0.03, 0.04),
            beside("persists", 0.5, 0.03, 0.04),
            beside("wide", 0.9, 0.3, 0.4),
        ];
        let lines = beside_lines("lattice", "z", &readings);
        assert_eq!(lines.len(), 3, "{lines:?}");
        assert!(
            lines[0].contains("(-1.0 σ), σ small enough to be a test"),
            "{}",
            lines[0]
        );
        assert!(
            lines[0].contains("0.95 ± 0.03 (stat) ± 0.04 (sys)"),
            "{}",
            lines[0]
        );
        assert!(
            lines[1].contains("differs from the paper there (-10.0 σ)"),
            "{}",
            lines[1]
        );
        assert!(lines[2].contains("not a test"), "{}", lines[2]);
        // A quantity the other analysis does not have, and one it could not estimate.
        let missing = beside_lines("lattice", "z_h", &readings[..1]);
        assert!(
            missing[0].contains("not in that analysis"),
            "{}",
            missing[0]
        );
        let nan = beside("nan", f64::NAN, f64::NAN, f64::NAN);
        let lines = beside_lines("lattice", "z", &[nan]);
        assert!(lines[0].contains("not estimated there"), "{}", lines[0]);
        let other = beside_lines("offlattice", "z", &readings[..1]);
        assert!(
            other[0].contains("has no offlattice analysis"),
            "{}",
            other[0]
        );
    }
}
