//! Rigid-body dynamics goes through the same sweep and analysis as the other rules:
//! `crumble rule-variants --plan scenes/rule_variants_dynamics.ron` runs
//! `Dynamics(friction: 0.5)` and `Dynamics(friction: 0.0)` beside `Kinematic` and
//! `QuasiStatic` at the plan's own size. What this guards:
//!
//! - the shipped plan's quick profile runs end to end in a dynamics build: one table row per
//!   variant, every run of each variant's sweep made from that variant's scene (the
//!   dynamics rows' runs have `settling: Dynamics` at their friction in their `scene.ron`),
//!   the table's solid fraction per mesh equal to the
//!   `analysis.json` it was read from. This is a **consistency** test of the pipeline, not
//!   of the physics: the dynamics rests are judged independently in
//!   `dynamics_never_freezes_off_equilibrium.rs` (the vertex brute force);
//! - a build without the feature refuses the plan before running anything, naming the
//!   field and the feature, and leaves no runs folder.

#[cfg(feature = "dynamics")]
use crumble::studies::reproduce::rule_variants as rv;
use crumble::studies::reproduce::rule_variants::{Options, Plan};
use std::path::Path;

const PLAN: &str = include_str!("../../scenes/rule_variants_dynamics.ron");

fn opts(dir: &Path) -> Options {
    Options {
        runs: dir.join("runs"),
        out: dir.join("res").join("rule_variants_dynamics.md"),
        quick: true,
        jobs: 2,
        quiet: true,
        command: "test".into(),
        plan_name: "scenes/rule_variants_dynamics.ron".into(),
    }
}

#[cfg(feature = "dynamics")]
#[test]
fn dynamics_plan_runs_every_variant_through_the_sweep_and_analysis() {
    use crumble::offlattice::settle::dynamics::DynamicsParams;
    use crumble::scene::Scene;
    let plan = Plan::from_ron(PLAN).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let o = opts(dir.path());
    let results = rv::run(&plan, &o).unwrap();
    assert_eq!(results.len(), 4);
    let md = std::fs::read_to_string(&o.out).unwrap();
    let frictions: Vec<f64> = plan
        .variants
        .iter()
        .filter_map(|v| {
            v.set
                .iter()
                .find(|s| s.starts_with("settling=Dynamics"))
                .map(|_| v)
        })
        .map(|v| {
            let sw =
                std::fs::read_to_string(o.runs.join(&v.slug).join("offlattice/sweep.ron")).unwrap();
            let sw = crumble::studies::reproduce::sweep::SweepFile::from_ron(&sw).unwrap();
            let mut mu = f64::NAN;
            for r in sw.runs().unwrap() {
                let d = o.runs.join(&v.slug).join(&r.rel_dir);
                let text = std::fs::read_to_string(d.join("scene.ron")).unwrap();
                let Scene::OffLattice(s) = Scene::from_ron(&text).unwrap() else {
                    panic!("{}: not off-lattice", d.display())
                };
                let Some(p) = s.settling.get::<DynamicsParams>() else {
                    panic!("{}: not settled by dynamics", d.display())
                };
                mu = p.friction;
            }
            mu
        })
        .collect();
    assert_eq!(frictions, vec![0.5, 0.0]);
    for r in &results {
        assert!(
            md.lines()
                .any(|l| l.starts_with(&format!("| {} |", r.variant.label))),
            "a row for {}",
            r.variant.label
        );
        // The solid fraction per mesh, as the table prints it (4 decimals), is the
        // analysis's.
        let row = md
            .lines()
            .skip_while(|l| !l.starts_with("Bulk solid fraction of the steady state"))
            .find(|l| l.starts_with(&format!("| {} |", r.variant.label)))
            .unwrap();
        let cells: Vec<&str> = row.trim_matches('|').split(" | ").collect();
        for (i, l) in [5.0, 10.0].iter().enumerate() {
            let (v, _) = r.analysis.at_mesh_value(*l, |c| c.solid_fraction);
            let cell: f64 = cells[i + 1]
                .split_whitespace()
                .next()
                .unwrap()
                .parse()
                .unwrap();
            assert!(
                (cell - v).abs() <= 0.5e-4 + 1e-12,
                "{} l = {l}",
                r.variant.slug
            );
        }
    }
    assert!(md.contains("plan `scenes/rule_variants_dynamics.ron`"));
}

#[cfg(not(feature = "dynamics"))]
#[test]
fn dynamics_plan_is_refused_by_a_build_without_the_feature() {
    let err = Plan::from_ron(PLAN).unwrap_err();
    assert!(err.contains("settling"), "{err}");
    assert!(err.contains("--features dynamics"), "{err}");
    // The command: refused before any run, no runs folder.
    let dir = tempfile::tempdir().unwrap();
    let runs = dir.path().join("runs");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_crumble"))
        .args(["rule-variants", "--quick", "--quiet", "--plan"])
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rule_variants_dynamics.ron"))
        .arg("--runs")
        .arg(&runs)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("--features dynamics"), "{stderr}");
    assert!(!runs.exists());
    let _ = opts;
}

/// The 10^5-disc plan of the decisive sweep loads and holds the four variants at the quick
/// reproduction's size, meshes 5 … 80.
#[cfg(feature = "dynamics")]
#[test]
fn the_wide_dynamics_plan_loads_with_every_variant_at_its_size() {
    let plan = Plan::from_ron(include_str!("../../scenes/rule_variants_dynamics_1e5.ron")).unwrap();
    assert_eq!(plan.variants.len(), 4);
    let text = include_str!("../../scenes/rule_variants_dynamics_1e5.ron");
    assert!(text.contains("discs: 100000, width: 960.0"));
    assert!(text.contains("meshes: [5.0, 10.0, 20.0, 40.0, 80.0]"));
}
