//! `crumble rule-variants` runs each settling-rule variant through the sweep and analysis
//! pipeline and checks every rest state against the equilibrium of its own model.
//!
//! Pins: the command ran its own small runs and its own fits, reported no z, τ or m_c, no
//! uncertainties of the shares, and checked no rest state but the jammed ones.
//!
//! - `quick_plan_end_to_end_...`: the `--quick` plan writes the table, the figure and every
//!   variant's analysis; each number of the table equals the one in the `analysis.json` or
//!   `equilibrium.json` it was read from. This is a **consistency** test (the table against
//!   its own inputs), not a test of the physics: the fits are tested in
//!   `tests/oracles/reproduce_fits.rs`, the equilibrium checks below and in
//!   `tests/oracles/offlattice_equilibrium.rs`, `tests/oracles/rule_variants_equilibrium.rs`.
//! - Rerunning skips every finished run; adding a variant runs only its runs; a finished
//!   run of another scene stops the command.
//! - The equilibrium counter, independently: hand-worked fragment states (a disc in a V of
//!   two discs, a disc off the top of one disc, a dimer on the floor and a steep disc) whose
//!   balance is worked out by hand below, counted or not as they fail or pass.

use crumble::offlattice::checks::rest_check::{EquilibriumModel, Tally};
use crumble::offlattice::cycles::Settled;
use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::{Fragment, Rest};
use crumble::studies::reproduce::analyse::AnalysisFile;
use crumble::studies::reproduce::rule_variants::{self as rv, Options, Plan, Variant};
use crumble::studies::reproduce::sweep::SweepFile;
use serde_json::Value;
use std::path::Path;

fn opts(dir: &Path) -> Options {
    Options {
        runs: dir.join("runs"),
        out: dir.join("res").join("rule_variants.md"),
        quick: true,
        jobs: 2,
        quiet: true,
        command: "test".into(),
        plan_name: "scenes/rule_variants.ron".into(),
    }
}

/// "v ± se" (or "v (…)") at the start of a table cell.
fn parse_pm(cell: &str) -> (f64, f64) {
    let cell = cell.trim().trim_end_matches('%').trim();
    let mut it = cell.split_whitespace();
    let v: f64 = it.next().unwrap().parse().unwrap();
    let se = match (it.next(), it.next()) {
        (Some("±"), Some(s)) => s.parse().unwrap(),
        _ => f64::NAN,
    };
    (v, se)
}

fn close(cell: (f64, f64), json: (f64, f64), decimals: usize, what: &str) {
    let tol = 0.5 * 10f64.powi(-(decimals as i32)) + 1e-12;
    assert!(
        (cell.0 - json.0).abs() <= tol,
        "{what}: table {} against analysis {}",
        cell.0,
        json.0
    );
    if json.1.is_finite() {
        assert!(
            (cell.1 - json.1).abs() <= tol,
            "{what}: table ± {} against analysis ± {}",
            cell.1,
            json.1
        );
    }
}

fn read_json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn quick_plan_end_to_end_writes_every_row_and_the_table_matches_analysis_json() {
    let plan = Plan::embedded().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let o = opts(dir.path());
    let results = rv::run(&plan, &o).unwrap();
    assert_eq!(results.len(), plan.variants.len());
    let md = std::fs::read_to_string(&o.out).unwrap();
    for ext in ["svg", "png", "csv"] {
        assert!(o.out.with_extension(ext).is_file(), "figure .{ext}");
    }
    let svg = std::fs::read_to_string(o.out.with_extension("svg")).unwrap();
    assert!(svg.contains("<svg"));
    // The figure's CSV holds one series per variant (h_∞ at every mesh) and the paper's.
    let fig = std::fs::read_to_string(o.out.with_extension("csv")).unwrap();
    assert!(md.lines().any(|l| l.starts_with("| paper |")));
    for v in &plan.variants {
        let d = o.runs.join(&v.slug);
        for f in ["analysis.json", "equilibrium.json", "REPORT.md"] {
            assert!(d.join(f).is_file(), "{}/{f}", v.slug);
        }
        let a = read_json(&d.join("analysis.json"))["offlattice"].clone();
        let e = read_json(&d.join("equilibrium.json"));
        let line = md
            .lines()
            .find(|l| l.starts_with(&format!("| {} |", v.label)))
            .unwrap_or_else(|| panic!("a row for {}", v.label));
        let cells: Vec<&str> = line.trim_matches('|').split(" | ").collect();
        for (i, (k, _, d)) in rv::COLUMNS.iter().enumerate() {
            let q = &a["quantities"][k];
            let json = (
                q["value"].as_f64().unwrap_or(f64::NAN),
                q["se"].as_f64().unwrap_or(f64::NAN),
            );
            if json.0.is_finite() {
                close(parse_pm(cells[i + 1]), json, *d, &format!("{} {k}", v.slug));
            }
        }
        // The typed reading rule-variants uses, against the raw JSON above.
        let typed = AnalysisFile::read(&d).unwrap().offlattice.unwrap();
        let lref = typed.reference_mesh();
        let n = rv::COLUMNS.len() + 1;
        close(
            parse_pm(cells[n]),
            typed.at_mesh_value(lref, |c| c.solid_fraction),
            4,
            "solid fraction",
        );
        let (j, js) = typed.at_mesh_value(lref, |c| c.jammed_share);
        close(
            parse_pm(cells[n + 1]),
            (100.0 * j, 100.0 * js),
            2,
            "jammed share",
        );
        // Failures "F of N": the tally of equilibrium.json.
        let by: &serde_json::Map<String, Value> = e["tally"]["by_rest"].as_object().unwrap();
        let checked: u64 = by.values().map(|x| x[0].as_u64().unwrap()).sum();
        let failed: u64 = by.values().map(|x| x[1].as_u64().unwrap()).sum();
        assert!(checked > 0);
        assert!(
            cells[n + 6].starts_with(&format!("{failed} of {checked} ")),
            "{}: {}",
            v.slug,
            cells[n + 6]
        );
        // The kinematic methods are exact: the sweep's violations are 0, as the table says.
        assert_eq!(typed.run_sum(|c| c.violations), 0.0);
        assert_eq!(cells[n + 5].trim(), "0");
        assert!(fig.contains(&v.label.replace(['"', ','], ";")));
        // Every run of the variant's sweep has the variant's fields.
        let sw = std::fs::read_to_string(d.join("offlattice/sweep.ron")).unwrap();
        let sw = SweepFile::from_ron(&sw).unwrap();
        for r in sw.runs().unwrap() {
            let text = std::fs::read_to_string(d.join(&r.rel_dir).join("scene.ron")).unwrap();
            assert_eq!(crumble::scene::Scene::from_ron(&text).unwrap(), r.scene);
        }
    }

    // Rerun: nothing runs again, the runs and the equilibrium check are reused.
    let gen_csv = o
        .runs
        .join(&plan.variants[0].slug)
        .join("offlattice/mesh_5/seed_1/generations.csv");
    let before = std::fs::read(&gen_csv).unwrap();
    let eq = o.runs.join(&plan.variants[0].slug).join("equilibrium.json");
    let eq_before = std::fs::read(&eq).unwrap();
    let again = rv::run(&plan, &o).unwrap();
    for r in &again {
        assert_eq!(r.ran, 0, "{} ran again", r.variant.slug);
        assert_eq!(r.skipped, 6);
    }
    assert_eq!(std::fs::read(&gen_csv).unwrap(), before);
    assert_eq!(std::fs::read(&eq).unwrap(), eq_before);

    // A variant added to the plan: only its runs run.
    let mut more = plan.clone();
    more.variants.push(Variant {
        label: "Kinematic, no own-disc pivot".into(),
        slug: "kinematic_no_own".into(),
        set: vec!["own_disc_pivot=false".into()],
        check: EquilibriumModel::NoSlip,
    });
    let third = rv::run(&more, &o).unwrap();
    for r in &third {
        let new = r.variant.slug == "kinematic_no_own";
        assert_eq!(r.ran, if new { 6 } else { 0 }, "{}", r.variant.slug);
    }
    let md = std::fs::read_to_string(&o.out).unwrap();
    assert!(md.contains("| Kinematic, no own-disc pivot |"));

    // A variant whose fields changed under the same slug: its finished runs are of another
    // scene, and the command stops instead of mixing them in.
    let mut changed = plan.clone();
    changed.variants[0].set = vec!["settling=Kinematic".into(), "radius=Fixed(1.0)".into()];
    let err = rv::run(&changed, &o).unwrap_err();
    assert!(err.contains("another scene"), "{err}");
}

#[test]
fn plan_is_checked_field_by_field() {
    let plan = Plan::embedded().unwrap();
    assert!(plan.variants.len() >= 4);
    let text = rv::PLAN.replace("slug: \"rolling\"", "slug: \"kinematic\"");
    let e = Plan::from_ron(&text).unwrap_err();
    assert!(e.contains("repeats a slug"), "{e}");
    let text = rv::PLAN.replace("set: [\"settling=Rolling\"]", "set: [\"setling=Rolling\"]");
    let e = Plan::from_ron(&text).unwrap_err();
    assert!(e.contains("rolling") && e.contains("setling"), "{e}");
    let text = rv::PLAN.replace("check: NoSlip)", "check: Coulomb(-1.0))");
    let e = Plan::from_ron(&text).unwrap_err();
    assert!(e.contains("Coulomb(-1)"), "{e}");
    // The variant's sweep written into its run folder reads back as the same sweep.
    let base = plan.full.base_sweep().unwrap();
    let s = rv::variant_sweep(&base, &plan.variants[2]).unwrap();
    assert_eq!(SweepFile::from_ron(&s.to_ron()).unwrap(), s);
}

/// Tally one hand-made rest state: the fragment's discs `frag` (world), resting on the
/// deposited discs `under` (inserted first, as the cycles do), declared at rest as `rest`.
/// The tally is given no contact list: it must find the contacts from the deposit.
fn tally(
    frag: &[(f64, f64, f64)],
    under: &[(f64, f64, f64)],
    rest: Rest,
    model: EquilibriumModel,
) -> Tally {
    let mut dep = Deposit::new(40.0, 1.0);
    for &(x, y, r) in under.iter().chain(frag) {
        dep.insert(x, y, r);
    }
    let f = Fragment::from_world(frag.iter().copied());
    let mut t = Tally::default();
    t.observe(
        &Settled {
            fragment: &f,
            world: frag,
            contacts: &[],
            rest,
            deposit: &dep,
        },
        model,
        1e-9,
    );
    t
}

#[test]
fn equilibrium_counter_counts_hand_worked_failures_only() {
    use EquilibriumModel::*;
    let s3 = 3f64.sqrt();
    // A unit disc in the V of two unit discs at x = 9 and 11: centre (10, 1 + √3), normals
    // (±1/2, √3/2) through its centre; two equal forces 1/√3 carry the weight with no
    // torque. At rest in every model.
    let v = [(10.0, 1.0 + s3, 1.0)];
    let v_under = [(9.0, 1.0, 1.0), (11.0, 1.0, 1.0)];
    for m in [NoSlip, Frictionless, Coulomb(0.5)] {
        let t = tally(&v, &v_under, Rest::Stable, m);
        assert_eq!((t.checked(), t.failed()), (1, 0), "V, {m:?}");
        assert_eq!(t.by_rest["stable"], (1, 0));
    }
    // A unit disc 30° off the top of one unit disc: one contact, normal (1/2, √3/2) through
    // the COM: no force along it balances the vertical weight, and any tangential force has
    // a torque about the centre. Fails every model (counted).
    let off = [(11.0, 1.0 + s3, 1.0)];
    let off_under = [(10.0, 1.0, 1.0)];
    for m in [NoSlip, Frictionless, Coulomb(0.5)] {
        let t = tally(&off, &off_under, Rest::Stable, m);
        assert_eq!((t.checked(), t.failed()), (1, 1), "off the top, {m:?}");
    }
    // A horizontal dimer: A (5, 1), radius 1, on the floor, and B (6.9, 1), radius 0.9,
    // 0.1 above it, touching a disc of radius 0.5 at 75° below its right side: normal into
    // B n = (−sin 75°, cos 75°), contact point (7.769, 0.767); COM x = (5 + 0.81 · 6.9) /
    // 1.81 = 5.850. Frictionless: x balance needs B's force 0, then the floor force at
    // x = 5 has a torque about the COM: fails. No slip: vertical forces 0.69 at the floor
    // contact (5, 0) and 0.31 at B's contact balance force and torque (lever rule), and
    // both press (f·n ≥ 0): passes; with Coulomb μ = 10 too (B's vertical force is 75° off
    // its normal, tan 75° = 3.73 < 10).
    let (s75, c75) = (75f64.to_radians().sin(), 75f64.to_radians().cos());
    let dimer = [(5.0, 1.0, 1.0), (6.9, 1.0, 0.9)];
    let steep = [(6.9 + 1.4 * s75, 1.0 - 1.4 * c75, 0.5)];
    let t = tally(&dimer, &steep, Rest::Stable, Frictionless);
    assert_eq!((t.checked(), t.failed()), (1, 1), "dimer, frictionless");
    let t = tally(&dimer, &steep, Rest::Stable, NoSlip);
    assert_eq!((t.checked(), t.failed()), (1, 0), "dimer, no slip");
    let t = tally(&dimer, &steep, Rest::Stable, Coulomb(10.0));
    assert_eq!((t.checked(), t.failed()), (1, 0), "dimer, Coulomb 10");
    // Jammed with a disc touching from above (centre above the fragment disc's centre):
    // counted as hooked; the floor alone holds a single disc, so it passes.
    let hooked = [(10.0, 1.0, 1.0)];
    let above = [(10.0 + s3, 2.0, 1.0)];
    let t = tally(&hooked, &above, Rest::Jammed, Frictionless);
    assert_eq!(t.by_rest.get("jammed, hooked"), Some(&(1, 0)));
    // Counts add up over fragments.
    let mut all = Tally::default();
    for t in [
        tally(&v, &v_under, Rest::Stable, NoSlip),
        tally(&off, &off_under, Rest::Hanging, NoSlip),
    ] {
        for (k, (c, f)) in t.by_rest {
            let e = all.by_rest.entry(k).or_default();
            e.0 += c;
            e.1 += f;
        }
    }
    assert_eq!((all.checked(), all.failed()), (2, 1));
    assert_eq!(all.by_rest["hanging"], (1, 1));
}
