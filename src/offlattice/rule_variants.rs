//! `crumble rule-variants`: the quick off-lattice reproduction for each settling rule
//! variant, side by side with the paper (`results/rule_variants.md`, `.svg`, `.csv`).
//!
//! For each variant, mesh l and seed, one run of the same scene (only `settling` differs);
//! the steady state is the second half of the generations. Per run: h_∞ = mean of
//! `height_mean_surface`, the bulk solid fraction, M/N_f (mean fragment mass), the shares of
//! jammed and hanging fragments, and the cost (seconds per disc per generation, settling
//! and cutting, on whatever machine runs it). Per variant and seed, α is the least-squares
//! slope of ln h_∞ against ln l over the meshes, and the M/N_f exponent likewise; the
//! table gives the mean over seeds ± the standard error of that mean (seed scatter only:
//! it does not include the fit range or the finite size).

use crate::offlattice::cycles::Simulation;
use crate::output::{write_atomic, Progress};
use crate::scene::{Scene, Settling};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// The size of the comparison.
#[derive(Clone, Debug)]
pub struct Plan {
    pub discs: usize,
    pub width: f64,
    pub meshes: Vec<f64>,
    pub seeds: Vec<u64>,
    /// Generations of each mesh's runs (the relaxation time grows with l, the paper's z = 1).
    pub generations: Vec<u32>,
    pub variants: Vec<Variant>,
}

/// One row of the comparison: a settling rule, and scene fields that differ from the
/// default (RON, appended to the scene), e.g. another reading of the polydispersity.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    pub label: String,
    pub settling: Settling,
    pub extra: String,
}

impl Variant {
    pub fn rule(settling: Settling) -> Variant {
        Variant {
            label: format!("{settling:?}"),
            settling,
            extra: String::new(),
        }
    }
}

/// The paper's "narrow size distribution (10% variance)" read as a variance of 10 % of the
/// squared mean: relative sd √0.1 = 0.316 (crumble's default reads it as a 10 % sd).
pub const VARIANCE_READING: &str =
    "radius: Gaussian(mean: 1.0, relative_sd: 0.31623, truncate_sd: 2.0)";

impl Plan {
    /// The plan of `results/rule_variants.md` (about 20 minutes on a loaded 2-core machine).
    pub fn full() -> Plan {
        Plan {
            discs: 40_000,
            width: 400.0,
            meshes: vec![5.0, 10.0, 20.0, 40.0],
            seeds: vec![1, 2],
            generations: vec![60, 80, 120, 160],
            variants: vec![
                Variant::rule(Settling::Kinematic),
                Variant::rule(Settling::Rolling),
                Variant {
                    label: "Kinematic, radii sd 31.6 % (\"10 % variance\" read as σ²/μ²)".into(),
                    settling: Settling::Kinematic,
                    extra: VARIANCE_READING.into(),
                },
                Variant {
                    label: "Kinematic, monodisperse".into(),
                    settling: Settling::Kinematic,
                    extra: "radius: Fixed(1.0)".into(),
                },
            ],
        }
    }

    /// The larger meshes in a twice wider system: does a slope drift with l?
    /// (`results/rule_variants_large.md`; about 20 minutes on a loaded 2-core machine.)
    pub fn large() -> Plan {
        Plan {
            discs: 80_000,
            width: 800.0,
            meshes: vec![20.0, 40.0, 80.0],
            seeds: vec![1, 2],
            generations: vec![120, 160, 240],
            variants: vec![
                Variant::rule(Settling::Kinematic),
                Variant::rule(Settling::Rolling),
            ],
        }
    }

    /// A smoke test of the command (seconds).
    pub fn quick() -> Plan {
        Plan {
            discs: 3_000,
            width: 80.0,
            meshes: vec![5.0, 10.0, 20.0],
            seeds: vec![1, 2],
            generations: vec![12, 12, 12],
            variants: vec![
                Variant::rule(Settling::Kinematic),
                Variant::rule(Settling::Rolling),
                Variant {
                    label: "Kinematic, sd 31.6 %".into(),
                    settling: Settling::Kinematic,
                    extra: VARIANCE_READING.into(),
                },
            ],
        }
    }
}

/// Steady-state figures of one run.
#[derive(Clone, Debug)]
pub struct RunFigures {
    pub variant: Variant,
    pub mesh: f64,
    pub seed: u64,
    pub h_inf: f64,
    /// Mean height over the last quarter of the generations minus that over the quarter
    /// before it: near zero once the run is in its steady state.
    pub h_drift: f64,
    /// Steady-state mean of `height_2com` (another height definition).
    pub h_2com: f64,
    pub solid_fraction: f64,
    pub mass_per_fragment: f64,
    pub jammed_share: f64,
    /// Jammed fragments that are nevertheless static equilibria with unlimited friction
    /// ([`crate::offlattice::no_slip`]), as a share of all fragments.
    pub jammed_held_share: f64,
    pub hooked_share: f64,
    pub hanging_share: f64,
    pub frozen_share: f64,
    pub violations: u64,
    pub seconds_per_disc_generation: f64,
}

/// Run one scene and average its steady state.
pub fn run_one(
    plan: &Plan,
    variant: &Variant,
    mesh: f64,
    generations: u32,
    seed: u64,
) -> Result<RunFigures, String> {
    let ron = format!(
        "OffLattice(discs: {}, width: {:?}, mesh: {:?}, generations: {}, seed: {}, settling: {:?}{}{})",
        plan.discs,
        plan.width,
        mesh,
        generations,
        seed,
        variant.settling,
        if variant.extra.is_empty() { "" } else { ", " },
        variant.extra
    );
    let scene = match Scene::from_ron(&ron).map_err(|e| e.to_string())? {
        Scene::OffLattice(s) => s,
        _ => unreachable!(),
    };
    let mut progress = Progress::new("rule-variants", 0, "discs", true);
    let (mut sim, _) = Simulation::new(&scene, &mut progress).map_err(|e| e.to_string())?;
    let first = generations / 2 + 1;
    let (mut h, mut h2, mut phi, mut mass, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut frags, mut jam, mut hook, mut hang, mut frozen, mut viol, mut secs) =
        (0u64, 0u64, 0u64, 0u64, 0u64, 0u64, 0.0);
    let mut jam_held = 0u64;
    let (mut early, mut late, mut ne, mut nl) = (0.0, 0.0, 0.0, 0.0);
    let third = first + (generations - first).div_ceil(2);
    for g in 1..=generations {
        let steady = g >= first;
        let (st, _) = sim.generation_observed(g, &mut |s| {
            if steady && s.rest == crate::offlattice::settling::Rest::Jammed {
                let com = crate::offlattice::settling::centre_of_mass(s.world);
                let frames = crate::offlattice::no_slip::contact_frames(s.world, s.contacts);
                jam_held += crate::offlattice::no_slip::held_no_slip(com, &frames) as u64;
            }
        });
        if !steady {
            continue;
        }
        n += 1.0;
        h += st.height_mean_surface;
        if g < third {
            early += st.height_mean_surface;
            ne += 1.0;
        } else {
            late += st.height_mean_surface;
            nl += 1.0;
        }
        h2 += st.height_2com;
        phi += st.solid_fraction_bulk;
        mass += st.mean_fragment_mass;
        frags += st.fragments as u64;
        jam += st.rests.jammed;
        hook += st.rests.jammed_hooked;
        hang += st.rests.hanging;
        frozen += st.rests.frozen;
        viol += st.rests.violations;
        secs += st.seconds;
    }
    let f = frags.max(1) as f64;
    Ok(RunFigures {
        variant: variant.clone(),
        mesh,
        seed,
        h_inf: h / n,
        h_drift: late / nl - early / ne,
        h_2com: h2 / n,
        solid_fraction: phi / n,
        mass_per_fragment: mass / n,
        jammed_share: jam as f64 / f,
        jammed_held_share: jam_held as f64 / f,
        hooked_share: hook as f64 / f,
        hanging_share: hang as f64 / f,
        frozen_share: frozen as f64 / f,
        violations: viol,
        seconds_per_disc_generation: secs / (n * plan.discs as f64),
    })
}

/// Least-squares slope of ln y against ln x.
pub fn log_slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for &(x, y) in points {
        let (lx, ly) = (x.ln(), y.ln());
        sx += lx;
        sy += ly;
        sxx += lx * lx;
        sxy += lx * ly;
    }
    (n * sxy - sx * sy) / (n * sxx - sx * sx)
}

/// Mean and standard error of the mean.
fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (m, f64::NAN);
    }
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

fn name(v: &Variant) -> String {
    v.label.clone()
}

/// Run the plan and write `<out>` (Markdown), and next to it the `.csv` of every run and the
/// `.svg` figure of h_∞(l).
pub fn run(plan: &Plan, out: &Path, command: &str) -> Result<(), String> {
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let mut jobs = Vec::new();
    for v in &plan.variants {
        for (&m, &g) in plan.meshes.iter().zip(&plan.generations) {
            for &s in &plan.seeds {
                jobs.push((v.clone(), m, g, s));
            }
        }
    }
    let t0 = std::time::Instant::now();
    let runs: Vec<RunFigures> = jobs
        .par_iter()
        .map(|(v, m, g, s)| {
            let r = run_one(plan, v, *m, *g, *s);
            if let Ok(r) = &r {
                eprintln!(
                    "rule-variants: {} mesh {} seed {}: h_inf {:.2}, {:.1} s",
                    r.variant.label,
                    r.mesh,
                    r.seed,
                    r.h_inf,
                    r.seconds_per_disc_generation * plan.discs as f64 * *g as f64
                );
            }
            r
        })
        .collect::<Result<_, _>>()?;
    let wall = t0.elapsed().as_secs_f64();

    // Per-run table (CSV).
    let mut csv = String::from("variant,mesh,seed,h_inf,h_drift,h_2com,solid_fraction_bulk,mass_per_fragment,jammed_share,jammed_held_share,jammed_hooked_share,hanging_share,frozen_share,violations,seconds_per_disc_generation\n");
    for r in &runs {
        let _ = writeln!(
            csv,
            "\"{}\",{},{},{},{},{},{},{},{},{},{},{},{},{},{:e}",
            name(&r.variant),
            r.mesh,
            r.seed,
            r.h_inf,
            r.h_drift,
            r.h_2com,
            r.solid_fraction,
            r.mass_per_fragment,
            r.jammed_share,
            r.jammed_held_share,
            r.hooked_share,
            r.hanging_share,
            r.frozen_share,
            r.violations,
            r.seconds_per_disc_generation
        );
    }
    let csv_path = out.with_extension("csv");
    write_atomic(&csv_path, csv.as_bytes()).map_err(|e| e.to_string())?;
    let svg_path = out.with_extension("svg");
    write_atomic(&svg_path, svg(plan, &runs).as_bytes()).map_err(|e| e.to_string())?;

    let mut md = String::new();
    let _ = writeln!(md, "# Rule variants: exponents and costs side by side\n");
    let _ = writeln!(md, "Written by `{command}` (src/offlattice/rule_variants.rs); every number below comes from that run. Per-run figures: `{}`; figure: `{}`.\n",
        csv_path.file_name().unwrap().to_string_lossy(), svg_path.file_name().unwrap().to_string_lossy());
    let _ = writeln!(md, "Scene: {} discs (radii Gaussian, mean 1, 10 % sd), width {}, meshes {:?}, seeds {:?}, generations {:?} (per mesh); steady state = the second half of each run's generations. α and the M/N_f exponent: least-squares slope of ln(·) against ln l over all meshes, per seed; ± is the standard error over seeds (seed scatter only). Costs: seconds per disc per generation on a loaded 2-core machine shared with other jobs (relative figures only). Wall time of the whole comparison: {:.0} s.\n",
        plan.discs, plan.width, plan.meshes, plan.seeds, plan.generations, wall);
    let _ = writeln!(md, "| variant | α | d_f = 2 − α | M/N_f exponent | bulk solid fraction (l = {}) | jammed share | jammed but held with no slip | jammed, hooked | hanging share | frozen (cap) | violations | cost µs/disc/gen |", plan.meshes[plan.meshes.len() / 2]);
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    let _ = writeln!(
        md,
        "| paper (Fig. 3, eq. 3) | 0.327 | 1.67 ± 0.03 | 1 | – | – | – | – | – | – | – | – |"
    );
    let _ = writeln!(md, "| issue 9: Kinematic at 200k discs, width 1600, meshes 5–80 | 0.371 ± 0.001 | 1.63 | 1.005 | – | 2–9 % | – | – | – | – | – | – |");
    for v in &plan.variants {
        let mine: Vec<&RunFigures> = runs.iter().filter(|r| &r.variant == v).collect();
        let alphas: Vec<f64> = plan
            .seeds
            .iter()
            .map(|&s| {
                log_slope(
                    &mine
                        .iter()
                        .filter(|r| r.seed == s)
                        .map(|r| (r.mesh, r.h_inf))
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        let mexp: Vec<f64> = plan
            .seeds
            .iter()
            .map(|&s| {
                log_slope(
                    &mine
                        .iter()
                        .filter(|r| r.seed == s)
                        .map(|r| (r.mesh, r.mass_per_fragment))
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        let (a, ae) = mean_se(&alphas);
        let (me, mee) = mean_se(&mexp);
        let mid = plan.meshes[plan.meshes.len() / 2];
        let phis: Vec<f64> = mine
            .iter()
            .filter(|r| r.mesh == mid)
            .map(|r| r.solid_fraction)
            .collect();
        let (phi, phie) = mean_se(&phis);
        let share = |f: fn(&RunFigures) -> f64| {
            let lo = mine.iter().map(|r| f(r)).fold(f64::INFINITY, f64::min);
            let hi = mine.iter().map(|r| f(r)).fold(f64::NEG_INFINITY, f64::max);
            format!("{:.1}–{:.1} %", 100.0 * lo, 100.0 * hi)
        };
        let cost = mean_se(
            &mine
                .iter()
                .map(|r| r.seconds_per_disc_generation * 1e6)
                .collect::<Vec<_>>(),
        )
        .0;
        let viol: u64 = mine.iter().map(|r| r.violations).sum();
        let _ = writeln!(
            md,
            "| {} | {:.3} ± {:.3} | {:.3} ± {:.3} | {:.3} ± {:.3} | {:.4} ± {:.4} | {} | {} | {} | {} | {} | {} | {:.1} |",
            name(v), a, ae, 2.0 - a, ae, me, mee, phi, phie,
            share(|r| r.jammed_share), share(|r| r.jammed_held_share), share(|r| r.hooked_share), share(|r| r.hanging_share), share(|r| r.frozen_share), viol, cost
        );
    }
    let _ = writeln!(md, "\nShares are the lowest–highest over meshes and seeds, of all fragments of the steady-state generations. \"Jammed but held with no slip\": jammed fragments whose contacts could hold them with unlimited friction (`src/offlattice/no_slip.rs`), i.e. at rest in the rolling variant's own model rather than stuck. h_∞ per mesh (mean over seeds; drift: mean height of the last quarter of the generations minus that of the quarter before, near 0 in a steady state):\n");
    let _ = write!(md, "| variant |");
    for m in &plan.meshes {
        let _ = write!(md, " l = {m} |");
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "|---|{}", "---|".repeat(plan.meshes.len()));
    for v in &plan.variants {
        let _ = write!(md, "| {} |", name(v));
        for &m in &plan.meshes {
            let hs: Vec<f64> = runs
                .iter()
                .filter(|r| &r.variant == v && r.mesh == m)
                .map(|r| r.h_inf)
                .collect();
            let (h, he) = mean_se(&hs);
            let drift = runs
                .iter()
                .filter(|r| &r.variant == v && r.mesh == m)
                .map(|r| r.h_drift)
                .sum::<f64>()
                / hs.len() as f64;
            let _ = write!(md, " {h:.2} ± {he:.2} (drift {drift:+.1}) |");
        }
        let _ = writeln!(md);
    }
    // What else could move α: the height definition and the fit range.
    let _ = writeln!(md, "\nα by other readings (mean ± standard error over seeds): from `height_2com` (twice the mean centre height) instead of the mean surface height; fitted over the larger meshes only; and the local slopes between neighbouring meshes.\n");
    let _ = write!(md, "| variant | α (h_2com) | α (l ≥ {}) |", plan.meshes[1]);
    for w in plan.meshes.windows(2) {
        let _ = write!(md, " slope {}–{} |", w[0], w[1]);
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "|---|---|---|{}", "---|".repeat(plan.meshes.len() - 1));
    for v in &plan.variants {
        let per_seed = |f: &dyn Fn(&RunFigures) -> f64, lo: f64, hi: f64| {
            let a: Vec<f64> = plan
                .seeds
                .iter()
                .map(|&s| {
                    let pts: Vec<(f64, f64)> = runs
                        .iter()
                        .filter(|r| &r.variant == v && r.seed == s && r.mesh >= lo && r.mesh <= hi)
                        .map(|r| (r.mesh, f(r)))
                        .collect();
                    log_slope(&pts)
                })
                .collect();
            let (m, e) = mean_se(&a);
            format!("{m:.3} ± {e:.3}")
        };
        let big = f64::INFINITY;
        let _ = write!(
            md,
            "| {} | {} | {} |",
            name(v),
            per_seed(&|r| r.h_2com, 0.0, big),
            per_seed(&|r| r.h_inf, plan.meshes[1], big)
        );
        for w in plan.meshes.windows(2) {
            let _ = write!(md, " {} |", per_seed(&|r| r.h_inf, w[0], w[1]));
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(
        md,
        "\n![h_inf(l) of every variant]({})",
        svg_path.file_name().unwrap().to_string_lossy()
    );
    write_atomic(out, md.as_bytes()).map_err(|e| e.to_string())?;
    Ok(())
}

/// Log-log figure of h_∞(l), one colour per variant, every run a point and the seed mean
/// joined by a line.
fn svg(plan: &Plan, runs: &[RunFigures]) -> String {
    let (w, h, ml, mr, mt, mb) = (900.0, 440.0, 70.0, 430.0, 30.0, 50.0);
    let lx = |x: f64| x.ln();
    let (x0, x1) = (
        lx(plan.meshes[0] * 0.8),
        lx(plan.meshes[plan.meshes.len() - 1] * 1.25),
    );
    let ys: Vec<f64> = runs.iter().map(|r| r.h_inf.ln()).collect();
    let (y0, y1) = (
        ys.iter().cloned().fold(f64::INFINITY, f64::min) - 0.05,
        ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max) + 0.05,
    );
    let px = |x: f64| ml + (lx(x) - x0) / (x1 - x0) * (w - ml - mr);
    let py = |y: f64| mt + (y1 - y.ln()) / (y1 - y0) * (h - mt - mb);
    let colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];
    let mut s = format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    let _ = writeln!(
        s,
        "<rect x=\"{ml}\" y=\"{mt}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>",
        w - ml - mr,
        h - mt - mb
    );
    for &m in &plan.meshes {
        let x = px(m);
        let _ = writeln!(s, "<line x1=\"{x}\" y1=\"{}\" x2=\"{x}\" y2=\"{}\" stroke=\"black\"/><text x=\"{x}\" y=\"{}\" text-anchor=\"middle\">{m}</text>", h - mb, h - mb + 5.0, h - mb + 20.0);
    }
    // y ticks at round heights.
    let (hy0, hy1) = (y0.exp(), y1.exp());
    let step = [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0]
        .into_iter()
        .find(|st| (hy1 - hy0) / st <= 8.0)
        .unwrap_or(200.0);
    let mut t = (hy0 / step).ceil() * step;
    while t <= hy1 {
        let y = py(t);
        let _ = writeln!(s, "<line x1=\"{}\" y1=\"{y}\" x2=\"{ml}\" y2=\"{y}\" stroke=\"black\"/><text x=\"{}\" y=\"{}\" text-anchor=\"end\">{t}</text>", ml - 5.0, ml - 8.0, y + 4.0);
        t += step;
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">mesh size l (log scale)</text>",
        ml + (w - ml - mr) / 2.0,
        h - 10.0
    );
    let _ = writeln!(s, "<text transform=\"translate(18,{}) rotate(-90)\" text-anchor=\"middle\">h_inf (log scale)</text>", mt + (h - mt - mb) / 2.0);
    for (k, v) in plan.variants.iter().enumerate() {
        let c = colours[k % colours.len()];
        let mut line = String::new();
        for &m in &plan.meshes {
            let hs: Vec<f64> = runs
                .iter()
                .filter(|r| &r.variant == v && r.mesh == m)
                .map(|r| r.h_inf)
                .collect();
            for &hh in &hs {
                let _ = writeln!(
                    s,
                    "<circle cx=\"{}\" cy=\"{}\" r=\"3\" fill=\"{c}\"/>",
                    px(m),
                    py(hh)
                );
            }
            let mean = hs.iter().sum::<f64>() / hs.len() as f64;
            let _ = write!(line, "{},{} ", px(m), py(mean));
        }
        let _ = writeln!(
            s,
            "<polyline points=\"{line}\" fill=\"none\" stroke=\"{c}\" stroke-width=\"1.5\"/>"
        );
        let ly = mt + 20.0 + 20.0 * k as f64;
        let _ = writeln!(s, "<line x1=\"{}\" y1=\"{ly}\" x2=\"{}\" y2=\"{ly}\" stroke=\"{c}\" stroke-width=\"2\"/><text x=\"{}\" y=\"{}\">{}</text>", w - mr + 10.0, w - mr + 30.0, w - mr + 35.0, ly + 4.0, name(v));
    }
    // The paper's slope, through the first variant's mean at the smallest mesh.
    if let Some(v) = plan.variants.first() {
        let hs: Vec<f64> = runs
            .iter()
            .filter(|r| &r.variant == v && r.mesh == plan.meshes[0])
            .map(|r| r.h_inf)
            .collect();
        let h0 = hs.iter().sum::<f64>() / hs.len() as f64;
        let m1 = plan.meshes[plan.meshes.len() - 1];
        let h1 = h0 * (m1 / plan.meshes[0]).powf(0.327);
        let _ = writeln!(s, "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"grey\" stroke-dasharray=\"5,4\"/>", px(plan.meshes[0]), py(h0), px(m1), py(h1));
        let ly = mt + 20.0 + 20.0 * plan.variants.len() as f64;
        let _ = writeln!(s, "<line x1=\"{}\" y1=\"{ly}\" x2=\"{}\" y2=\"{ly}\" stroke=\"grey\" stroke-dasharray=\"5,4\"/><text x=\"{}\" y=\"{}\">paper: slope 0.327</text>", w - mr + 10.0, w - mr + 30.0, w - mr + 35.0, ly + 4.0);
    }
    s.push_str("</svg>\n");
    s
}
