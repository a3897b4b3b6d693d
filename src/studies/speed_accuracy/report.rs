//! The written results of `crumble speed-accuracy`: the Markdown report and its CSV.

use super::*;

pub(super) fn signed(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else {
        format!("{v:+.4}")
    }
}

pub(super) fn csv(points: &[Point]) -> String {
    let mut s = String::from("point,setting,reference,micros_per_fragment,steps_per_fragment,pose_error_median,pose_error_mean,pose_error_p90,agree,step_cap,violations,max_penetration,solid_fraction_rel_error,height_rel_error\n");
    for (k, p) in points.iter().enumerate() {
        let _ = writeln!(
            s,
            "{},{},{},{:.2},{:.1},{:.6},{:.6},{:.6},{:.4},{},{},{:.3e},{:.6},{:.6}",
            k + 1,
            p.name,
            p.reference,
            p.micros,
            p.steps,
            p.pose_median,
            p.pose_mean,
            p.pose_p90,
            p.agree,
            p.step_cap,
            p.violations,
            p.max_penetration,
            p.phi_err,
            p.h_err
        );
    }
    s
}

pub(super) fn write_emergent(
    md: &mut String,
    command: &str,
    scene: &OffLatticeScene,
    methods: &[(&str, Settling)],
    runs: &[(String, u64, EmergentRun)],
) {
    let _ = write!(
        md,
        "# Emergent packings: kinematic rule against rigid-body dynamics\n\nWritten by `{command}`. Scene: {} discs, width {}, mesh {}, {} generations, seeds {:?}; Dynamics at its defaults (`{:?}`), friction 0.5 and 0.\n\n",
        scene.discs.unwrap_or(0),
        scene.width,
        scene.mesh,
        scene.generations,
        runs.iter().map(|r| r.1).collect::<std::collections::BTreeSet<_>>(),
        DynamicsParams::DEFAULT
    );
    md.push_str("## Initial sedimentation of single discs (generation 0)\n\n| method | seed | solid fraction (bulk) | mean surface height | step cap | violations | seconds |\n|---|---:|---:|---:|---:|---:|---:|\n");
    for (name, seed, r) in runs {
        let s = &r.stats[0];
        let _ = writeln!(
            md,
            "| {name} | {seed} | {:.4} | {:.2} | {} | {} | {:.2} |",
            s.solid_fraction_bulk,
            s.height_mean_surface,
            s.rests.step_cap,
            s.rests.violations,
            s.seconds
        );
    }
    md.push_str("\n## Final generation, mean over seeds (± standard error)\n\n| method | solid fraction (bulk) | mean surface height h_n | mean fragment mass | step cap (all generations) | violations | seconds per run |\n|---|---:|---:|---:|---:|---:|---:|\n");
    let mean_se = |v: &[f64]| {
        let n = v.len() as f64;
        let m = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
        (m, (var / n).sqrt())
    };
    for (name, _) in methods {
        let sel: Vec<&EmergentRun> = runs.iter().filter(|r| r.0 == *name).map(|r| &r.2).collect();
        let last = |f: &dyn Fn(&GenerationStats) -> f64| -> Vec<f64> {
            sel.iter().map(|r| f(r.stats.last().unwrap())).collect()
        };
        let (phi, phi_se) = mean_se(&last(&|s| s.solid_fraction_bulk));
        let (h, h_se) = mean_se(&last(&|s| s.height_mean_surface));
        let (m, m_se) = mean_se(&last(&|s| s.mean_fragment_mass));
        let caps: u64 = sel
            .iter()
            .flat_map(|r| r.stats.iter())
            .map(|s| s.rests.step_cap)
            .sum();
        let viol: u64 = sel
            .iter()
            .flat_map(|r| r.stats.iter())
            .map(|s| s.rests.violations)
            .sum();
        let secs = sel.iter().map(|r| r.seconds).sum::<f64>() / sel.len() as f64;
        let _ = writeln!(
            md,
            "| {name} | {phi:.4} ± {phi_se:.4} | {h:.2} ± {h_se:.2} | {m:.2} ± {m_se:.2} | {caps} | {viol} | {secs:.1} |"
        );
    }
    md.push_str(
        "\n## h_n and bulk solid fraction by generation (mean over seeds)\n\n| generation |",
    );
    for (name, _) in methods {
        let _ = write!(md, " {name} h | {name} φ |");
    }
    md.push_str("\n|---:|");
    for _ in methods {
        md.push_str("---:|---:|");
    }
    md.push('\n');
    let ngen = runs[0].2.stats.len();
    for g in 0..ngen {
        let _ = write!(md, "| {g} |");
        for (name, _) in methods {
            let sel: Vec<&EmergentRun> =
                runs.iter().filter(|r| r.0 == *name).map(|r| &r.2).collect();
            let h = sel
                .iter()
                .map(|r| r.stats[g].height_mean_surface)
                .sum::<f64>()
                / sel.len() as f64;
            let p = sel
                .iter()
                .map(|r| r.stats[g].solid_fraction_bulk)
                .sum::<f64>()
                / sel.len() as f64;
            let _ = write!(md, " {h:.2} | {p:.4} |");
        }
        md.push('\n');
    }
    md.push_str("\n## Fragment masses of the last cut (all seeds pooled)\n\nMass = number of discs; count of fragments in each mass range.\n\n| mass |");
    for (name, _) in methods {
        let _ = write!(md, " {name} |");
    }
    md.push_str("\n|---|");
    for _ in methods {
        md.push_str("---:|");
    }
    md.push('\n');
    for (lo, hi) in [
        (1, 1),
        (2, 2),
        (3, 4),
        (5, 8),
        (9, 16),
        (17, 32),
        (33, 64),
        (65, 10_000),
    ] {
        let _ = write!(md, "| {lo}–{hi} |");
        for (name, _) in methods {
            let c: u64 = runs
                .iter()
                .filter(|r| r.0 == *name)
                .flat_map(|r| r.2.masses.iter())
                .filter(|(m, _)| **m >= lo && **m <= hi)
                .map(|(_, c)| *c)
                .sum();
            let _ = write!(md, " {c} |");
        }
        md.push('\n');
    }
}

/// What `speed_accuracy.md` reports.
pub(super) struct ChartReport<'a> {
    pub command: &'a str,
    pub seconds: f64,
    pub generation: u32,
    pub frag_scene: &'a OffLatticeScene,
    /// Fragments of the settled generation.
    pub fragments: usize,
    pub err_scene: &'a OffLatticeScene,
    pub points: &'a [Point],
    /// The seed and the resting gaps of the emergent run by `Dynamics`, if it ran.
    pub dynamics_gaps: Option<(u64, &'a [f64])>,
}

/// `speed_accuracy.md` (without the stamp).
pub(super) fn speed_accuracy_md(c: &ChartReport<'_>) -> String {
    let (command, generation, frag_scene, err_scene, points) =
        (c.command, c.generation, c.frag_scene, c.err_scene, c.points);
    let kin = points
        .iter()
        .find(|p| p.name == "Kinematic")
        .map(|p| p.micros)
        .unwrap_or(f64::NAN);
    let find = |name: &str, rf: &str| {
        points
            .iter()
            .find(|p| p.name == name && p.reference == rf)
            .cloned()
    };
    let mut md = format!(
        "# Speed against accuracy of the settling methods\n\nWritten by `{command}` in {:.0} s.\n\n",
        c.seconds
    );
    let _ = write!(
        md,
        "![speed-accuracy chart](speed_accuracy.svg)\n\n## Definitions\n\n\
- **Per-fragment pose error** (y of the chart): the fragments of generation {generation} of a kinematic run (scene: {} discs, width {}, mesh {}, seed {}; {} fragments) are settled by every setting from the same release pose onto the same deposit (the kinematic deposit as it grows). Error = mean over fragments of |COM − COM_reference| in mean radii (median and p90 in the table: the median is 0 for most settings, as most fragments land where the reference does, so the mean, carried by the fragments that end elsewhere, is charted). The **reference** is the finest dynamics setting with the same friction: dt = 1/480 s, 8 solver iterations, CCD on, the strict sleep (0.05 radii/s, 0.5 rad/s for 0.5 s). Its **noise** is the error of the same setting at dt = 1/240 (`Reference dt=1/240`): a setting whose error is no larger is as good as the reference can tell. Rows without `sleep` in their name have the strict sleep; `thresholds xN` multiplies both sleep thresholds. Every dynamics row has the default method's speed-ups: ballistic start, the world kept between fragments, the equilibrium gate before freezing. The kinematic rule has no friction parameter: it is compared with both references (two points).\n\
- **Cost** (x, log scale): mean CPU time of the settling thread per settled fragment, µs, one thread (the time the thread waited for a core on the loaded machine is not in it).\n\
- **Emergent error**: a small scene ({} discs, width {}, mesh {}, {} generations, seed {}) run to its end by the setting (the dt series, the defaults, the sleep candidates and the references); relative difference of the final bulk solid fraction (φ) and mean surface height (h) from the reference run's. One seed: the seed-to-seed spread of the emergent comparison (`emergent_dynamics.md`) is the noise floor of this error.\n\
- `agree`: fraction of fragments within {} radii of the reference pose.\n\n\
The PNG is drawn with the same labels as the SVG (text by plotters' ab_glyph with the embedded DejaVu Sans, `assets/`).\n\n",
        frag_scene.discs.unwrap_or(0),
        frag_scene.width,
        frag_scene.mesh,
        frag_scene.seed,
        c.fragments,
        err_scene.discs.unwrap_or(0),
        err_scene.width,
        err_scene.mesh,
        err_scene.generations,
        err_scene.seed,
        crate::studies::compare::MOVED_TOL,
    );
    for mu in [0.5, 0.0] {
        let rf = format!("Reference mu={mu}");
        let (Some(d), Some(noise)) = (
            find(&default_name(mu), &rf),
            find(&format!("Reference dt=1/240 mu={mu}"), &rf),
        ) else {
            continue;
        };
        let _ = writeln!(
            md,
            "**Cost ratio dynamics (μ = {mu}, the default: dt = {:.4} s, {} iterations, sleep after {} s below {} radii/s and {} rad/s, ballistic start, equilibrium gate) / kinematic: {:.0}** ({:.1} µs against {:.1} µs per fragment, CPU time of the settling thread). Its pose error against the reference: mean {:.3}, median {:.3}, p90 {:.3}, agree {:.2}; the noise of the reference (the reference's own setting at twice its step, `Reference dt=1/240`): mean {:.3}, median {:.3}, p90 {:.3}, agree {:.2}.\n",
            DynamicsParams::DEFAULT.dt,
            DynamicsParams::DEFAULT.solver_iterations,
            DynamicsParams::DEFAULT.time_until_sleep,
            DynamicsParams::DEFAULT.sleep_linear,
            DynamicsParams::DEFAULT.sleep_angular,
            d.micros / kin,
            d.micros,
            kin,
            d.pose_mean,
            d.pose_median,
            d.pose_p90,
            d.agree,
            noise.pose_mean,
            noise.pose_median,
            noise.pose_p90,
            noise.agree,
        );
    }
    md.push_str("| # | setting | reference | µs per fragment | steps | pose error median | mean | p90 | agree | step cap | violations | max penetration | φ error | h error |\n|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (k, p) in points.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.1} | {:.0} | {:.3} | {:.3} | {:.3} | {:.2} | {} | {} | {:.2e} | {} | {} |",
            k + 1,
            p.name,
            p.reference,
            p.micros,
            p.steps,
            p.pose_median,
            p.pose_mean,
            p.pose_p90,
            p.agree,
            p.step_cap,
            p.violations,
            p.max_penetration,
            signed(p.phi_err),
            signed(p.h_err)
        );
    }
    // Gap distribution of a dynamics run: the contact tolerance.
    if let Some((seed, gaps)) = c.dynamics_gaps {
        let _ = write!(
            md,
            "\n## Resting gaps of a dynamics packing: the bond gap of its cut\n\nEvery pair of discs of the final packing of the emergent run by `Dynamics` (μ = 0.5, seed {}) with a gap below 0.3 radii (negative: penetration). The pairs in resting contact form a peak at |gap| < 1e-3 (rapier's resting penetrations and its contact prediction distance, 0.02 radii); above about 0.02 radii the density of pairs per unit gap is flat, the background of pairs that are merely close. The dynamics' contact tolerance `contact_tol` = {} (default) is therefore the bond gap of the cut of a dynamics run (`Simulation.bond_gap`): it keeps the peak and admits about 0.02 × (background density) spurious bonds.\n\n{}",
            seed,
            DynamicsParams::DEFAULT.contact_tol,
            gap_histogram(gaps)
        );
    }
    md.push_str("\nThe emergent comparison of kinematic and dynamics runs is in `emergent_dynamics.md` (same command).\n");
    md
}
