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
