//! A dynamics fragment still awake at the step cap stops there and is counted, never kept
//! silently as if it had settled.
//!
//! Pins: a dynamics fragment that never falls asleep (rapier measured one needing 15,594
//! steps; with sleep thresholds at 0 it never sleeps) would run for ever, or, capped
//! silently, be kept as if it had settled.
//!
//! Limit it guards: a fragment still awake at `max_steps` is frozen where it is, reported
//! as `Rest::StepCap`, and counted in generations.csv's `step_cap` column (and
//! summary.json's `step_cap_total`); it still joins the deposit (no disc is lost), and the
//! outcome check still runs on it.

use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::dynamics::Dynamics;
use crumble::offlattice::settle::dynamics::DynamicsParams;
use crumble::offlattice::settle::{Fragment, Release, Rest, SettlingMethod};
use crumble::scene::Scene;

#[test]
fn awake_fragment_stops_at_the_cap_and_says_so() {
    let mut dep = Deposit::new(40.0, 1.0);
    dep.insert(20.0, 1.0, 1.0);
    let mut m = Dynamics::new(DynamicsParams {
        sleep_linear: 0.0,
        sleep_angular: 0.0,
        max_steps: 150,
        ..DynamicsParams::DEFAULT
    });
    let frag = Fragment::from_world([(0.0, 0.0, 1.0), (2.0, 0.0, 1.0)]);
    let out = m.settle(
        &frag,
        Release {
            x: 21.0,
            angle: 0.3,
        },
        &dep,
    );
    assert_eq!(out.rest, Rest::StepCap);
    assert_eq!(out.steps.sim_steps, 150);
    // The same fragment with the default thresholds sleeps well before the default cap.
    let mut m = Dynamics::new(DynamicsParams::DEFAULT);
    let out = m.settle(
        &frag,
        Release {
            x: 21.0,
            angle: 0.3,
        },
        &dep,
    );
    assert_eq!(out.rest, Rest::Stable);
    assert!(out.steps.sim_steps < DynamicsParams::DEFAULT.max_steps);
}

#[test]
fn a_run_counts_every_capped_fragment_in_generations_csv() {
    let text = "OffLattice(discs: 60, width: 40.0, mesh: 10.0, generations: 1, seed: 2, \
                settling: Dynamics(sleep_linear: 0.0, sleep_angular: 0.0, max_steps: 100), \
                output: (pictures: false))";
    let scene = Scene::from_ron(text).expect("scene loads");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    crumble::run::run(&scene, &[], &out, true).expect("run");
    let csv = std::fs::read_to_string(out.join("generations.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    // The dynamics columns are appended at the end, so the other columns keep their places.
    assert_eq!(
        &header[header.len() - 3..],
        &["step_cap", "violations", "wakeups"]
    );
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let fragments: u64 = cells[col("fragments")].parse().unwrap();
        let capped: u64 = cells[col("step_cap")].parse().unwrap();
        let discs: u64 = cells[col("discs")].parse().unwrap();
        // Nothing sleeps: every fragment is capped and counted, and no disc is lost.
        assert_eq!(capped, fragments, "{line}");
        assert_eq!(discs, 60);
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(summary["step_cap_total"].as_u64().unwrap() >= 60);
}
