//! Settling methods side by side (`crumble compare`): the fragments of one generation of a
//! kinematic run, each settled by every method from the same release pose onto the same
//! deposit.
//!
//! The kinematic scene is run to generation G − 1 and cut; generation G's random numbers
//! give each fragment its release (x, angle). The deposit grows by the *kinematic* result
//! only: every method settles fragment k onto a copy of the kinematic deposit of
//! fragments 0..k, so all methods see identical surroundings, and the differences are
//! those of one settling. Each settled pose is then checked for static equilibrium
//! ([`crate::offlattice::checks::equilibrium`]) at μ = 0 and μ = 0.5 from its geometric contacts.

use crate::core::rng::Rng;
use crate::io::output::{num, Progress};
use crate::offlattice::checks::equilibrium::{
    balance_residual, supports_from_contacts, EQUILIBRIUM_TOL,
};
use crate::offlattice::cycles::Simulation;
use crate::offlattice::model::deposit::Deposit;
use crate::offlattice::model::fragments;
use crate::offlattice::settle::dynamics::DynamicsParams;
use crate::offlattice::settle::registry::method_for;
use crate::offlattice::settle::{centre_of_mass, Fragment, Outcome, Release, Rest, SettlingMethod};
use crate::scene::{OffLatticeScene, Settling};

/// The methods `crumble compare` and the equilibrium table compare: every method of the
/// registry with its default settings (`offlattice::settle::registry::METHODS`; the first
/// must be the kinematic rule, the deposit grows by its results), and the dynamics once
/// more without friction.
pub fn methods() -> Vec<(&'static str, Settling)> {
    let mut v: Vec<(&'static str, Settling)> = crate::offlattice::settle::registry::METHODS
        .iter()
        .map(|m| (m.name, m.default_settling()))
        .collect();
    v.push((
        "Dynamics mu=0",
        Settling::new(DynamicsParams {
            friction: 0.0,
            ..DynamicsParams::DEFAULT
        }),
    ));
    v
}

/// Friction coefficients of the equilibrium check.
pub const EQUILIBRIUM_MUS: [f64; 2] = [0.0, 0.5];

/// Residual tolerance of the equilibrium check of a method's rest state: exact geometry
/// (contact tolerance 1e-9) gets [`EQUILIBRIUM_TOL`]; a dynamics pose, whose contacts are
/// located to its resting penetrations (measured: median 1e-3 radii, `compare.md`), gets
/// [`DYNAMICS_EQUILIBRIUM_TOL`].
pub fn equilibrium_tol(method_tolerance: f64) -> f64 {
    if method_tolerance <= 1e-6 {
        EQUILIBRIUM_TOL
    } else {
        DYNAMICS_EQUILIBRIUM_TOL
    }
}

/// A normal off by an angle ε changes the balance by ~ε of the weight; resting
/// penetrations of 1e-3 radii tilt normals by ~1e-3.
pub const DYNAMICS_EQUILIBRIUM_TOL: f64 = 1e-2;

/// Final COM displacement (radii) below which a fragment counts as not moved by another
/// method: well above the dynamics' resting penetrations, well below a disc radius.
pub const MOVED_TOL: f64 = 0.1;

/// A settling's class, as the equilibrium table reads rest kinds.
pub fn class_of(out: &Outcome) -> &'static str {
    match out.rest {
        Rest::Stable if out.steps.own_disc_pivots > 0 => "own_disc",
        Rest::Stable => "stable",
        Rest::Hanging => "hanging",
        Rest::Jammed if out.steps.hooked => "hooked",
        Rest::Jammed => "jammed",
        Rest::Frozen => "frozen_cap",
        Rest::StepCap => "step_cap",
    }
}

/// Classes in table order.
pub const CLASSES: &[&str] = &[
    "stable",
    "own_disc",
    "jammed",
    "hooked",
    "hanging",
    "frozen_cap",
    "step_cap",
];

/// One fragment settled by one method.
#[derive(Clone, Debug)]
pub struct Row {
    pub fragment: usize,
    pub discs: usize,
    pub method: String,
    /// The kinematic rule's class of this fragment (the same for every method).
    pub kinematic_class: &'static str,
    pub class: &'static str,
    pub x: f64,
    pub y: f64,
    pub angle: f64,
    pub contacts: usize,
    pub micros: f64,
    /// Pivot steps (kinematic) or time steps (dynamics).
    pub steps: u64,
    /// Balance residuals at μ = 0 and 0.5.
    pub residual: [f64; 2],
    pub equilibrium: [bool; 2],
    /// Gaps of its contacts (negative: penetration).
    pub gaps: Vec<f64>,
    pub violation: bool,
}

/// Settle every fragment of generation `generation` (≥ 1) of `scene` by each of
/// `methods` (the first the kinematic rule), as described in the module header.
pub fn settle_generation(
    scene: &OffLatticeScene,
    generation: u32,
    methods: &[(&str, Settling)],
    quiet: bool,
) -> Result<Vec<Row>, String> {
    if generation == 0 {
        return Err("--generation must be >= 1 (generation 0 is the initial packing)".into());
    }
    if methods.first().map(|(_, s)| s.name()) != Some(crate::scene::DEFAULT_METHOD) {
        return Err("the first method compared must be Kinematic".into());
    }
    let mut base = scene.clone();
    base.settling = Settling::default();
    let mut progress = Progress::new("kinematic run", 0, "discs", quiet);
    let (mut sim, _) = Simulation::new(&base, &mut progress).map_err(|e| e.to_string())?;
    progress.finish();
    for g in 1..generation {
        sim.generation(g);
    }
    // The scene's mesh of this generation (its offset, if it has one).
    let cut = fragments::cut_by(&sim.deposit, sim.mesh(generation), sim.bond_gap);
    let mut ms: Vec<(String, Box<dyn SettlingMethod>)> = methods
        .iter()
        .map(|(name, s)| {
            let mut sc = base.clone();
            sc.settling = s.clone();
            sc.validate().map_err(|e| format!("method {name}: {e}"))?;
            Ok((name.to_string(), method_for(&sc)))
        })
        .collect::<Result<_, String>>()?;
    let mut rng = Rng::new(base.seed, generation as u64);
    let mut next = Deposit::with_capacity(base.width, sim.rmax, sim.deposit.len());
    let mut rows = Vec::new();
    let mut progress = Progress::new(
        "settling by every method",
        cut.fragments.len() as u64,
        "fragments",
        quiet,
    );
    for (k, discs) in cut.fragments.iter().enumerate() {
        let frag = Fragment::from_world(discs.iter().copied());
        let angle = rng.uniform() * std::f64::consts::TAU;
        let x = rng.uniform() * base.width;
        let release = Release { x, angle };
        let mut kin_class = "";
        for (name, m) in ms.iter_mut() {
            // CPU time of this thread: the machine's load does not inflate it.
            let t0 = crate::io::output::thread_cpu_seconds();
            let out = m.settle(&frag, release, &next);
            let micros = (crate::io::output::thread_cpu_seconds() - t0) * 1e6;
            let class = class_of(&out);
            if kin_class.is_empty() {
                kin_class = class;
            }
            let world = m.world();
            let contacts = m.contacts();
            let sup = supports_from_contacts(world, contacts);
            let com = centre_of_mass(world);
            let tol = equilibrium_tol(m.tolerance());
            let residual = EQUILIBRIUM_MUS.map(|mu| balance_residual(com, &sup, mu));
            rows.push(Row {
                fragment: k,
                discs: frag.len(),
                method: name.clone(),
                kinematic_class: kin_class,
                class,
                x: out.pose.x,
                y: out.pose.y,
                angle: out.pose.angle,
                contacts: contacts.len(),
                micros,
                steps: out.steps.pivots as u64 + out.steps.sim_steps as u64,
                residual,
                equilibrium: residual.map(|r| r <= tol),
                gaps: contact_gaps(world, contacts, &next),
                violation: out.steps.violations > 0,
            });
        }
        // The deposit grows by the kinematic result.
        for &(x, y, r) in ms[0].1.world() {
            next.insert(x, y, r);
        }
        progress.inc(1);
    }
    progress.finish();
    Ok(rows)
}

/// Gaps (negative: penetrations) of a fragment's contacts with `deposit` and the floor.
pub fn contact_gaps(
    world: &[(f64, f64, f64)],
    contacts: &[crate::offlattice::settle::Contact],
    deposit: &Deposit,
) -> Vec<f64> {
    contacts
        .iter()
        .map(|c| {
            let (x, y, r) = world[c.disc];
            match c.with {
                None => y - r,
                Some((j, xj, yj)) => {
                    let rj = deposit.discs()[j as usize].r;
                    ((xj - x).powi(2) + (yj - y).powi(2)).sqrt() - r - rj
                }
            }
        })
        .collect()
}

/// Columns of `compare.csv`.
pub const COMPARE_COLUMNS: &[&str] = &[
    "fragment",
    "discs",
    "method",
    "kinematic_rest",
    "rest",
    "com_x",
    "com_y",
    "angle",
    "contacts",
    "micros",
    "steps",
    "residual_mu0",
    "residual_mu0.5",
    "equilibrium_mu0",
    "equilibrium_mu0.5",
    "max_penetration",
    "violation",
];

pub fn csv(rows: &[Row]) -> String {
    let mut s = COMPARE_COLUMNS.join(",");
    s.push('\n');
    for r in rows {
        let pen = r.gaps.iter().fold(0.0f64, |m, &g| m.max(-g));
        let cells = [
            r.fragment.to_string(),
            r.discs.to_string(),
            r.method.clone(),
            r.kinematic_class.to_string(),
            r.class.to_string(),
            num(r.x),
            num(r.y),
            num(r.angle),
            r.contacts.to_string(),
            format!("{:.1}", r.micros),
            r.steps.to_string(),
            format!("{:.3e}", r.residual[0]),
            format!("{:.3e}", r.residual[1]),
            r.equilibrium[0].to_string(),
            r.equilibrium[1].to_string(),
            format!("{pen:.3e}"),
            r.violation.to_string(),
        ];
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// Quantile q of sorted values (nearest rank; NaN for none).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let k = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[k.min(sorted.len() - 1)]
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

/// Angle difference wrapped into [-π, π].
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

/// Rows of method `m`, indexed by fragment (None where missing).
fn by_fragment<'a>(rows: &'a [Row], m: &str, n: usize) -> Vec<Option<&'a Row>> {
    let mut v = vec![None; n];
    for r in rows.iter().filter(|r| r.method == m) {
        v[r.fragment] = Some(r);
    }
    v
}

fn fmt_g(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else if v == 0.0 {
        "0".into()
    } else if v.abs() >= 0.01 && v.abs() < 1e4 {
        format!("{v:.3}")
    } else {
        format!("{v:.2e}")
    }
}

/// The equilibrium table: per method and rest class, the fraction in equilibrium at each
/// μ of [`EQUILIBRIUM_MUS`] (and the count).
pub fn equilibrium_table(rows: &[Row], methods: &[String]) -> String {
    let mut s = String::from(
        "| method | rest kind | fragments | in equilibrium at μ = 0 | at μ = 0.5 |\n|---|---|---:|---:|---:|\n",
    );
    for m in methods {
        for c in CLASSES {
            let sel: Vec<&Row> = rows
                .iter()
                .filter(|r| &r.method == m && r.class == *c)
                .collect();
            if sel.is_empty() {
                continue;
            }
            let f = |i: usize| {
                sel.iter().filter(|r| r.equilibrium[i]).count() as f64 / sel.len() as f64
            };
            s.push_str(&format!(
                "| {m} | {c} | {} | {:.3} | {:.3} |\n",
                sel.len(),
                f(0),
                f(1)
            ));
        }
    }
    s
}

/// The summary `compare.md` (without its title and command lines).
pub fn summary(rows: &[Row], methods: &[String]) -> String {
    let n = rows.iter().map(|r| r.fragment + 1).max().unwrap_or(0);
    let kin = by_fragment(rows, &methods[0], n);
    let mut s = String::new();
    s.push_str(&format!(
        "{n} fragments ({} discs).\n\n",
        kin.iter().flatten().map(|r| r.discs).sum::<usize>()
    ));
    // Cost.
    s.push_str("## Cost per fragment (one thread; the load is in the stamp at the top)\n\n| method | mean µs | median µs | mean steps | step cap | violations |\n|---|---:|---:|---:|---:|---:|\n");
    for m in methods {
        let sel: Vec<&Row> = rows.iter().filter(|r| &r.method == m).collect();
        let us = sorted(sel.iter().map(|r| r.micros).collect());
        s.push_str(&format!(
            "| {m} | {:.1} | {:.1} | {:.1} | {} | {} |\n",
            us.iter().sum::<f64>() / us.len().max(1) as f64,
            quantile(&us, 0.5),
            sel.iter().map(|r| r.steps as f64).sum::<f64>() / sel.len().max(1) as f64,
            sel.iter().filter(|r| r.class == "step_cap").count(),
            sel.iter().filter(|r| r.violation).count(),
        ));
    }
    // Differences against the kinematic rule.
    s.push_str("\n## Final pose against the kinematic rule\n\n|COM displacement| d (radii), |Δangle| (rad), Δy = y − y_kinematic.\n\n| method | d median | d p90 | d max | moved (d > 0.1) | |Δangle| median | Δy median |\n|---|---:|---:|---:|---:|---:|---:|\n");
    for m in &methods[1..] {
        let other = by_fragment(rows, m, n);
        let (mut d, mut da, mut dy) = (Vec::new(), Vec::new(), Vec::new());
        for (a, b) in kin.iter().zip(&other) {
            if let (Some(a), Some(b)) = (a, b) {
                d.push(((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt());
                da.push(angle_diff(b.angle, a.angle).abs());
                dy.push(b.y - a.y);
            }
        }
        let moved = d.iter().filter(|&&v| v > MOVED_TOL).count();
        let (d, da, dy) = (sorted(d), sorted(da), sorted(dy));
        s.push_str(&format!(
            "| {m} | {} | {} | {} | {moved} of {} | {} | {} |\n",
            fmt_g(quantile(&d, 0.5)),
            fmt_g(quantile(&d, 0.9)),
            fmt_g(quantile(&d, 1.0)),
            d.len(),
            fmt_g(quantile(&da, 0.5)),
            fmt_g(quantile(&dy, 0.5)),
        ));
    }
    // What each method does with each kinematic class.
    s.push_str("\n## What the other methods do with each class of the kinematic rule's rest states\n\nPer kinematic class: how many fragments move by more than 0.1 radii, how far (median and largest COM displacement), how many end lower (Δy < −0.1), and the other method's rest kinds.\n\n| method | kinematic class | fragments | moved | d median | d max | lower | its rest kinds |\n|---|---|---:|---:|---:|---:|---:|---|\n");
    for m in &methods[1..] {
        let other = by_fragment(rows, m, n);
        for c in CLASSES {
            let pairs: Vec<(&Row, &Row)> = kin
                .iter()
                .zip(&other)
                .filter_map(|(a, b)| Some(((*a)?, (*b)?)))
                .filter(|(a, _)| a.class == *c)
                .collect();
            if pairs.is_empty() {
                continue;
            }
            let d = sorted(
                pairs
                    .iter()
                    .map(|(a, b)| ((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt())
                    .collect(),
            );
            let moved = d.iter().filter(|&&v| v > MOVED_TOL).count();
            let lower = pairs.iter().filter(|(a, b)| b.y - a.y < -MOVED_TOL).count();
            let kinds: Vec<String> = CLASSES
                .iter()
                .filter_map(|k| {
                    let c = pairs.iter().filter(|(_, b)| b.class == *k).count();
                    (c > 0).then(|| format!("{k} {c}"))
                })
                .collect();
            s.push_str(&format!(
                "| {m} | {c} | {} | {moved} | {} | {} | {lower} | {} |\n",
                pairs.len(),
                fmt_g(quantile(&d, 0.5)),
                fmt_g(quantile(&d, 1.0)),
                kinds.join(", ")
            ));
        }
    }
    // Gaps and penetrations.
    s.push_str("\n## Resting gaps of the contacts found at the final pose\n\nGap = centre distance − radii sum (floor: y − r); negative: penetration. Quantiles over all contacts.\n\n| method | contacts | min | p1 | p10 | median | p90 | max |\n|---|---:|---:|---:|---:|---:|---:|---:|\n");
    for m in methods {
        let g = sorted(
            rows.iter()
                .filter(|r| &r.method == m)
                .flat_map(|r| r.gaps.iter().copied())
                .collect(),
        );
        s.push_str(&format!(
            "| {m} | {} | {} | {} | {} | {} | {} | {} |\n",
            g.len(),
            fmt_g(quantile(&g, 0.0)),
            fmt_g(quantile(&g, 0.01)),
            fmt_g(quantile(&g, 0.1)),
            fmt_g(quantile(&g, 0.5)),
            fmt_g(quantile(&g, 0.9)),
            fmt_g(quantile(&g, 1.0)),
        ));
    }
    s.push_str("\n## Static equilibrium of the rest states\n\n");
    s.push_str(&equilibrium_note());
    s.push_str(&equilibrium_table(rows, methods));
    s.push_str(&residual_sensitivity(rows, methods));
    s
}

/// Fraction of each method's fragments whose balance residual is at most t, for several
/// t: how much the equilibrium figures depend on the tolerance.
pub fn residual_sensitivity(rows: &[Row], methods: &[String]) -> String {
    let ts = [1e-9, 1e-6, 1e-3, 1e-2, 1e-1];
    let mut s = String::from("\nSensitivity to the residual tolerance: fraction of all fragments of a method with residual ≤ t.\n\n| method | μ |");
    for t in ts {
        s.push_str(&format!(" t = {t:e} |"));
    }
    s.push_str("\n|---|---:|");
    for _ in ts {
        s.push_str("---:|");
    }
    s.push('\n');
    for m in methods {
        let sel: Vec<&Row> = rows.iter().filter(|r| &r.method == m).collect();
        for (i, mu) in EQUILIBRIUM_MUS.iter().enumerate() {
            s.push_str(&format!("| {m} | {mu} |"));
            for t in ts {
                let f = sel.iter().filter(|r| r.residual[i] <= t).count() as f64
                    / sel.len().max(1) as f64;
                s.push_str(&format!(" {f:.3} |"));
            }
            s.push('\n');
        }
    }
    s
}

/// How the equilibrium table is computed.
pub fn equilibrium_note() -> String {
    format!(
        "Non-negative contact forces balancing weight and torque (`src/offlattice/checks/equilibrium.rs`, NNLS), from the contacts found geometrically at the final pose; balanced when the residual is at most {EQUILIBRIUM_TOL:e} (kinematic, exact geometry) or {DYNAMICS_EQUILIBRIUM_TOL:e} (dynamics, contacts located to its resting penetration). Friction: the Coulomb cone's two edge rays.\n\n"
    )
}

/// `crumble compare`: write compare.csv, compare.md and equilibrium.md into `out`.
pub fn run(
    scene: &OffLatticeScene,
    generation: u32,
    out: &std::path::Path,
    equilibrium_out: Option<&std::path::Path>,
    command: &str,
    quiet: bool,
) -> Result<(), String> {
    let stamp = crate::io::output::Stamp::start();
    if !cfg!(feature = "dynamics") {
        return Err("crumble compare settles by rigid-body dynamics too: build with `--features dynamics` (e.g. `cargo run --release --features dynamics -- compare ...`)".into());
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let all = methods();
    let rows = settle_generation(scene, generation, &all, quiet)?;
    let methods: Vec<String> = all.iter().map(|(n, _)| n.to_string()).collect();
    let w = |name: &str, text: &str| {
        crate::io::output::write_atomic(&out.join(name), text.as_bytes())
            .map_err(|e| format!("{}: {e}", out.join(name).display()))
    };
    w("compare.csv", &csv(&rows))?;
    let header = format!(
        "# Settling methods compared, generation {generation}\n\nWritten by `{command}`. Scene: width {}, mesh {}, seed {}.\nEach fragment of generation {generation} of the kinematic run is settled by every method from the same release pose onto the same deposit (the kinematic deposit as it grows); per-fragment rows in `compare.csv`.\n\n",
        scene.width, scene.mesh, scene.seed
    );
    w(
        "compare.md",
        &stamp.stamp(&(header.clone() + &summary(&rows, &methods))),
    )?;
    let eq = format!(
        "# Static equilibrium of rest states, per method and rest kind\n\nWritten by `{command}` (generation {generation}; scene width {}, mesh {}, seed {}). Rest kinds are each method's own: the kinematic rule's stable (rule 3, no own-disc turn), own_disc (stable after a turn about its own wedged disc), jammed (no pivot can turn), hooked (jammed with a non-supporting contact), hanging; the dynamics' stable (asleep) and step_cap. How the other methods move each kinematic class: `compare/compare.md`.\n\n{}{}",
        scene.width,
        scene.mesh,
        scene.seed,
        equilibrium_note(),
        equilibrium_table(&rows, &methods) + &residual_sensitivity(&rows, &methods)
    );
    let eq = stamp.stamp(&eq);
    w("equilibrium.md", &eq)?;
    if let Some(p) = equilibrium_out {
        crate::io::output::write_atomic(p, eq.as_bytes())
            .map_err(|e| format!("{}: {e}", p.display()))?;
    }
    Ok(())
}
