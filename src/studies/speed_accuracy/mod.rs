//! `crumble speed-accuracy`: the speed–accuracy chart of the settling methods, and the
//! emergent comparison of kinematic and dynamics runs.
//!
//! **Per-fragment error.** The fragments of one generation of a kinematic run are settled
//! by every setting from the same release pose onto the same (kinematic) deposit
//! ([`crate::studies::compare::settle_generation`]). A setting's pose error is the
//! median over fragments of the distance between its final COM and that of the
//! *reference*, the finest dynamics setting with the same friction ([`REFERENCE`]: dt =
//! 1/480 s, 8 solver iterations, CCD on). The kinematic rule (no friction parameter) is
//! compared with both references. Cost: mean wall time per settled fragment.
//!
//! **Emergent error.** A small scene run to its end by a setting: the relative difference
//! of its final bulk solid fraction and mean surface height from the reference's.
//!
//! **Emergent comparison.** The small scene run to the end by Kinematic and Dynamics
//! (μ = 0.5 and μ = 0), several seeds: h_n, bulk solid fraction, fragment masses, and the
//! initial sedimentation of single discs (generation 0) by each.

mod chart;
mod report;
use crate::io::output::Progress;
use crate::offlattice::cycles::{GenerationStats, Simulation};
use crate::offlattice::settle::dynamics::DynamicsParams;
use crate::scene::{OffLatticeScene, Scene, Settling};
use crate::studies::compare::{quantile, settle_generation, Row};
use chart::*;
use report::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// The reference of the per-fragment error: the finest dynamics setting, with the strict
/// sleep of rapier's order (0.05 radii/s, 0.5 rad/s, 0.5 s), which freezes no body early.
pub const REFERENCE: DynamicsParams = DynamicsParams {
    dt: 1.0 / 480.0,
    solver_iterations: 8,
    ..STRICT_SLEEP
};

/// The defaults with the strict sleep (0.5 s), so that the dt, iterations, CCD and contact
/// series measure their own error, not the shorter sleep's.
pub const STRICT_SLEEP: DynamicsParams = DynamicsParams {
    dt: 1.0 / 120.0,
    solver_iterations: 4,
    sleep_linear: 0.05,
    sleep_angular: 0.5,
    time_until_sleep: 0.5,
    ..DynamicsParams::DEFAULT
};

/// The name of the default dynamics setting's point at friction `mu`.
pub fn default_name(mu: f64) -> String {
    format!("Dynamics mu={mu} default")
}

/// A chart setting: name, settling, friction of its reference (None: compared with both).
pub struct Setting {
    pub name: String,
    pub settling: Settling,
}

fn dynamics(name: &str, p: DynamicsParams) -> Setting {
    Setting {
        name: name.to_string(),
        settling: Settling::new(p),
    }
}

/// Every setting charted (the parry methods join here, from the same list as
/// [`crate::studies::compare::methods`]).
pub fn settings() -> Vec<Setting> {
    // Every method of the one list that is not rigid-body dynamics (the kinematic rule,
    // and any method added to that list), then the dynamics settings.
    let mut v: Vec<Setting> = crate::studies::compare::methods()
        .iter()
        .filter(|(_, s)| s.get::<DynamicsParams>().is_none())
        .map(|(name, s)| Setting {
            name: name.to_string(),
            settling: s.clone(),
        })
        .collect();
    for mu in [0.5, 0.0] {
        v.push(dynamics(
            &default_name(mu),
            DynamicsParams {
                friction: mu,
                ..DynamicsParams::DEFAULT
            },
        ));
        let d = DynamicsParams {
            friction: mu,
            ..STRICT_SLEEP
        };
        for (label, dt) in [
            ("1/30", 1.0 / 30.0),
            ("1/60", 1.0 / 60.0),
            ("1/120", 1.0 / 120.0),
            ("1/240", 1.0 / 240.0),
        ] {
            v.push(dynamics(
                &format!("Dynamics mu={mu} dt={label}"),
                DynamicsParams { dt, ..d.clone() },
            ));
        }
        for it in [1, 2, 8] {
            v.push(dynamics(
                &format!("Dynamics mu={mu} dt=1/120 iterations={it}"),
                DynamicsParams {
                    solver_iterations: it,
                    ..d.clone()
                },
            ));
        }
        v.push(dynamics(
            &format!("Dynamics mu={mu} dt=1/120 contacts 60 Hz"),
            DynamicsParams {
                contact_frequency: 60.0,
                ..d.clone()
            },
        ));
        for (label, dt) in [("1/60", 1.0 / 60.0), ("1/30", 1.0 / 30.0)] {
            v.push(dynamics(
                &format!("Dynamics mu={mu} dt={label} no CCD"),
                DynamicsParams {
                    dt,
                    ccd: false,
                    ..d.clone()
                },
            ));
        }
        // Looser sleep (the equilibrium gate keeps it from freezing a body that is not
        // at rest), the candidates for the default.
        for (label, dt, sleep, thr, it) in [
            ("1/120 sleep 0.1 s", 1.0 / 120.0, 0.1, 1.0, 4),
            (
                "1/120 sleep 0.1 s thresholds x10",
                1.0 / 120.0,
                0.1,
                10.0,
                4,
            ),
            ("1/60 sleep 0.1 s", 1.0 / 60.0, 0.1, 1.0, 4),
            ("1/60 sleep 0.1 s thresholds x4", 1.0 / 60.0, 0.1, 4.0, 4),
            ("1/60 sleep 0.1 s thresholds x10", 1.0 / 60.0, 0.1, 10.0, 4),
            (
                "1/60 sleep 0.1 s thresholds x10 iterations=2",
                1.0 / 60.0,
                0.1,
                10.0,
                2,
            ),
            (
                "1/30 sleep 0.1 s thresholds x10 iterations=2",
                1.0 / 30.0,
                0.1,
                10.0,
                2,
            ),
        ] {
            v.push(dynamics(
                &format!("Dynamics mu={mu} dt={label}"),
                DynamicsParams {
                    dt,
                    time_until_sleep: sleep,
                    sleep_linear: d.sleep_linear * thr,
                    sleep_angular: d.sleep_angular * thr,
                    solver_iterations: it,
                    ..d.clone()
                },
            ));
        }
        // The noise of the reference: the same setting at twice its step.
        v.push(dynamics(
            &format!("Reference dt=1/240 mu={mu}"),
            DynamicsParams {
                friction: mu,
                dt: 1.0 / 240.0,
                ..REFERENCE
            },
        ));
        v.push(dynamics(
            &format!("Reference mu={mu}"),
            DynamicsParams {
                friction: mu,
                ..REFERENCE
            },
        ));
    }
    v
}

fn friction_of(s: &Settling) -> Option<f64> {
    s.get::<DynamicsParams>().map(|p| p.friction)
}

/// Settings whose emergent error is measured (the dt series, the kinematic rule and the
/// references; the others would multiply the runtime).
fn has_emergent_error(name: &str) -> bool {
    !name.starts_with("Dynamics")
        || name.starts_with("Reference mu=")
        || name.ends_with(" default")
        || name.contains("sleep")
        || (name.contains(" dt=") && !name.contains("iterations") && !name.contains("CCD"))
}

/// The scene of the emergent errors: small, so that the reference run takes a minute.
fn error_scene(quick: bool) -> OffLatticeScene {
    let t = if quick {
        "OffLattice(discs: 200, width: 40.0, mesh: 10.0, generations: 2, seed: 1)"
    } else {
        "OffLattice(discs: 400, width: 40.0, mesh: 10.0, generations: 10, seed: 1)"
    };
    match Scene::from_ron(t) {
        Ok(Scene::OffLattice(s)) => s,
        other => panic!("built-in scene: {other:?}"),
    }
}

/// The small scenes: (per-fragment scene, its generation; emergent scene, seeds).
fn scenes(quick: bool) -> (OffLatticeScene, u32, OffLatticeScene, Vec<u64>) {
    let parse = |t: &str| match Scene::from_ron(t) {
        Ok(Scene::OffLattice(s)) => s,
        other => panic!("built-in scene: {other:?}"),
    };
    if quick {
        (
            parse("OffLattice(discs: 400, width: 40.0, mesh: 10.0, generations: 2, seed: 1)"),
            2,
            parse("OffLattice(discs: 300, width: 40.0, mesh: 10.0, generations: 3, seed: 1)"),
            vec![1, 2],
        )
    } else {
        (
            parse("OffLattice(discs: 1500, width: 60.0, mesh: 10.0, generations: 6, seed: 1)"),
            6,
            parse("OffLattice(discs: 1200, width: 60.0, mesh: 10.0, generations: 10, seed: 1)"),
            vec![1, 2, 3],
        )
    }
}

/// A scene run to its end: the figures of every generation and the fragment masses of the
/// last cut, and the final packing's pair gaps.
pub struct EmergentRun {
    pub stats: Vec<GenerationStats>,
    pub masses: BTreeMap<u64, u64>,
    pub gaps: Vec<f64>,
    pub seconds: f64,
}

pub fn run_to_end(scene: &OffLatticeScene) -> Result<EmergentRun, String> {
    let t0 = std::time::Instant::now();
    let mut progress = Progress::new("run", 0, "discs", true);
    let (mut sim, s0) = Simulation::new(scene, &mut progress).map_err(|e| e.to_string())?;
    let mut stats = vec![s0];
    let mut masses = BTreeMap::new();
    for g in 1..=scene.generations {
        let (st, m) = sim.generation(g);
        stats.push(st);
        masses = m;
    }
    let gaps = pair_gaps(&sim, 0.3);
    Ok(EmergentRun {
        stats,
        masses,
        gaps,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Gaps below `upto` of every pair of discs of the packing (periodic images included).
fn pair_gaps(sim: &Simulation, upto: f64) -> Vec<f64> {
    let d = &sim.deposit;
    let mut out = Vec::new();
    for (i, a) in d.discs().iter().enumerate() {
        d.for_each_near(a.x, a.y, a.r + d.rmax() + upto, |j, xj, b| {
            if (j as usize) > i {
                let g = ((xj - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt() - a.r - b.r;
                if g < upto {
                    out.push(g);
                }
            }
        });
    }
    out
}

/// Gap histogram in Markdown (counts and counts per unit gap).
pub fn gap_histogram(gaps: &[f64]) -> String {
    let edges = [
        f64::NEG_INFINITY,
        -0.02,
        -0.01,
        -3e-3,
        -1e-3,
        -3e-4,
        -1e-4,
        0.0,
        1e-4,
        3e-4,
        1e-3,
        3e-3,
        0.01,
        0.02,
        0.03,
        0.05,
        0.1,
        0.2,
        0.3,
    ];
    let mut s =
        String::from("| gap from | to | pairs | pairs per unit gap |\n|---:|---:|---:|---:|\n");
    for w in edges.windows(2) {
        let c = gaps.iter().filter(|&&g| g >= w[0] && g < w[1]).count();
        let density = if w[0].is_finite() {
            format!("{:.0}", c as f64 / (w[1] - w[0]))
        } else {
            "–".into()
        };
        let _ = writeln!(s, "| {} | {} | {c} | {density} |", w[0], w[1]);
    }
    s
}

/// One point of the chart.
#[derive(Clone, Debug)]
pub struct Point {
    pub name: String,
    pub reference: String,
    pub micros: f64,
    pub steps: f64,
    pub pose_median: f64,
    pub pose_mean: f64,
    pub pose_p90: f64,
    pub agree: f64,
    pub step_cap: usize,
    pub violations: usize,
    pub max_penetration: f64,
    pub phi_err: f64,
    pub h_err: f64,
}

fn pose_errors(rows: &[Row], a: &str, b: &str) -> Vec<f64> {
    let n = rows.iter().map(|r| r.fragment + 1).max().unwrap_or(0);
    let mut pa = vec![None; n];
    let mut pb = vec![None; n];
    for r in rows {
        if r.method == a {
            pa[r.fragment] = Some((r.x, r.y));
        }
        if r.method == b {
            pb[r.fragment] = Some((r.x, r.y));
        }
    }
    let mut d: Vec<f64> = pa
        .iter()
        .zip(&pb)
        .filter_map(|(p, q)| {
            let (p, q) = ((*p)?, (*q)?);
            Some(((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt())
        })
        .collect();
    d.sort_by(f64::total_cmp);
    d
}

/// `crumble speed-accuracy --out DIR`.
pub fn run(out: &Path, quick: bool, quiet: bool) -> Result<(), String> {
    let stamp = crate::io::output::Stamp::start();
    if !cfg!(feature = "dynamics") {
        return Err("crumble speed-accuracy charts rigid-body dynamics: build with `--features dynamics` (e.g. `cargo run --release --features dynamics -- speed-accuracy`)".into());
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let t_all = std::time::Instant::now();
    let (frag_scene, generation, emergent_scene, seeds) = scenes(quick);
    let settings = settings();
    let list: Vec<(&str, Settling)> = settings
        .iter()
        .map(|s| (s.name.as_str(), s.settling.clone()))
        .collect();
    if !quiet {
        eprintln!(
            "speed-accuracy: settling generation {generation} by {} settings",
            list.len()
        );
    }
    let rows = settle_generation(&frag_scene, generation, &list, quiet)?;
    // Emergent errors: the error scene run by the dt series, the rule and the references.
    let err_scene = error_scene(quick);
    let emergent = emergent_errors(&settings, &err_scene, quiet)?;
    let points = chart_points(&settings, &rows, &emergent);
    // Emergent comparison, several seeds, of the methods of the one list (compare::METHODS).
    let methods = &crate::studies::compare::methods();
    let runs = emergent_runs(methods, &seeds, &emergent_scene, quiet)?;
    let command = format!(
        "crumble speed-accuracy --out {}{}",
        out.display(),
        if quick { " --quick" } else { "" }
    );
    let mut emergent_md = String::new();
    write_emergent(&mut emergent_md, &command, &emergent_scene, methods, &runs);
    let w = |name: &str, bytes: &[u8]| {
        crate::io::output::write_atomic(&out.join(name), bytes)
            .map_err(|e| format!("{}: {e}", out.join(name).display()))
    };
    w("speed_accuracy.csv", csv(&points).as_bytes())?;
    let svg = chart_svg(&points)?;
    w("speed_accuracy.svg", svg.as_bytes())?;
    w("speed_accuracy.png", &chart_png(&points)?)?;
    // Gap distribution of a dynamics run: the contact tolerance.
    let dynamics_gaps = runs
        .iter()
        .find(|(n, s, _)| n == "Dynamics" && *s == seeds[0])
        .map(|(_, _, r)| (seeds[0], r.gaps.as_slice()));
    let md = speed_accuracy_md(&ChartReport {
        command: &command,
        seconds: t_all.elapsed().as_secs_f64(),
        generation,
        frag_scene: &frag_scene,
        fragments: rows.iter().filter(|r| r.method == "Kinematic").count(),
        err_scene: &err_scene,
        points: &points,
        dynamics_gaps,
    });
    w("speed_accuracy.md", stamp.stamp(&md).as_bytes())?;
    w("emergent_dynamics.md", stamp.stamp(&emergent_md).as_bytes())?;
    Ok(())
}

/// The final bulk solid fraction and mean surface height of the error scene run to its end
/// by each setting that has an emergent error.
fn emergent_errors(
    settings: &[Setting],
    err_scene: &OffLatticeScene,
    quiet: bool,
) -> Result<BTreeMap<String, (f64, f64)>, String> {
    let mut emergent: BTreeMap<String, (f64, f64)> = BTreeMap::new();
    for s in settings.iter().filter(|s| has_emergent_error(&s.name)) {
        let mut sc = err_scene.clone();
        sc.settling = s.settling.clone();
        if !quiet {
            eprintln!("speed-accuracy: emergent run by {}", s.name);
        }
        let r = run_to_end(&sc)?;
        let last = r.stats.last().unwrap();
        emergent.insert(
            s.name.clone(),
            (last.solid_fraction_bulk, last.height_mean_surface),
        );
    }
    Ok(emergent)
}

/// One point per setting and reference: its cost, its pose errors against the reference
/// and its emergent errors against the reference's run.
fn chart_points(
    settings: &[Setting],
    rows: &[Row],
    emergent: &BTreeMap<String, (f64, f64)>,
) -> Vec<Point> {
    let mut points = Vec::new();
    for s in settings {
        let refs: Vec<String> = match friction_of(&s.settling) {
            Some(mu) => vec![format!("Reference mu={mu}")],
            None => vec!["Reference mu=0.5".into(), "Reference mu=0".into()],
        };
        let sel: Vec<&Row> = rows.iter().filter(|r| r.method == s.name).collect();
        let micros = sel.iter().map(|r| r.micros).sum::<f64>() / sel.len().max(1) as f64;
        let steps = sel.iter().map(|r| r.steps as f64).sum::<f64>() / sel.len().max(1) as f64;
        for rf in refs {
            let d = pose_errors(rows, &s.name, &rf);
            let (phi_r, h_r) = emergent[&rf];
            let (phi, h) = emergent
                .get(&s.name)
                .copied()
                .unwrap_or((f64::NAN, f64::NAN));
            points.push(Point {
                name: s.name.clone(),
                reference: rf,
                micros,
                steps,
                pose_median: quantile(&d, 0.5),
                pose_mean: d.iter().sum::<f64>() / d.len().max(1) as f64,
                pose_p90: quantile(&d, 0.9),
                agree: d
                    .iter()
                    .filter(|&&v| v <= crate::studies::compare::MOVED_TOL)
                    .count() as f64
                    / d.len().max(1) as f64,
                step_cap: sel.iter().filter(|r| r.class == "step_cap").count(),
                violations: sel.iter().filter(|r| r.violation).count(),
                max_penetration: sel
                    .iter()
                    .flat_map(|r| r.gaps.iter())
                    .fold(0.0f64, |m, &g| m.max(-g)),
                phi_err: (phi - phi_r) / phi_r,
                h_err: (h - h_r) / h_r,
            });
        }
    }
    points
}

/// The emergent scene run to its end by every method, for every seed.
fn emergent_runs(
    methods: &[(&'static str, Settling)],
    seeds: &[u64],
    emergent_scene: &OffLatticeScene,
    quiet: bool,
) -> Result<Vec<(String, u64, EmergentRun)>, String> {
    let mut runs: Vec<(String, u64, EmergentRun)> = Vec::new();
    for (name, st) in methods {
        for &seed in seeds {
            let mut sc = emergent_scene.clone();
            sc.settling = st.clone();
            sc.seed = seed;
            if !quiet {
                eprintln!("emergent: {name}, seed {seed}");
            }
            runs.push((name.to_string(), seed, run_to_end(&sc)?));
        }
    }
    Ok(runs)
}
