//! Settings that leave fragments unsettled are said as such: the progress line of each
//! generation, `summary.json` (`unsettled`, with the counters' totals) and a warning at
//! the run's end (even under `--quiet`) name the fragments frozen at `max_pivot_steps`
//! and those still moving at the dynamics' `max_steps`, and `crumble check` warns about
//! the setting before the run. The progress line said "0 frozen/jammed" while every
//! fragment of a `Dynamics(max_steps: 1)` run stopped at the cap.

use crate::support::*;

const SCENE: &str = "OffLattice(discs: 300, width: 30.0, mesh: 10.0, generations: 2, seed: 3)";

fn summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap()).unwrap()
}

fn rows_sum(dir: &std::path::Path, column: &str) -> u64 {
    let text = std::fs::read_to_string(dir.join("out/generations.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let c = head.iter().position(|h| *h == column).unwrap();
    lines
        .map(|l| l.split(',').nth(c).unwrap().parse::<u64>().unwrap())
        .sum()
}

#[test]
fn a_pivot_cap_of_one_is_warned_by_check_and_counted_by_run() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SCENE);
    let o = run(
        &["check", "s.ron", "--set", "max_pivot_steps=1"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning: max_pivot_steps = 1 is below 30: fragments still turning at the cap are frozen where they are"),
        "{}",
        stderr(&o)
    );
    // The default cap draws no warning.
    let o = run(&["check", "s.ron"], dir.path());
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));

    let o = run(
        &["run", "s.ron", "--set", "max_pivot_steps=1", "--out", "out"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let frozen = rows_sum(dir.path(), "frozen_cap");
    assert!(frozen > 0, "a cap of one pivot freezes fragments");
    let err = stderr(&o);
    assert!(
        err.contains("frozen at the max_pivot_steps cap (frozen_cap)"),
        "{err}"
    );
    let s = summary(dir.path());
    assert_eq!(s["frozen_cap_total"], frozen);
    assert_eq!(
        s["unsettled"][0],
        format!("{frozen} frozen at the max_pivot_steps cap (frozen_cap)")
    );
    assert!(err.contains(&format!(
        "fragments left unsettled over the run: {frozen} frozen at the max_pivot_steps cap"
    )));
}

#[test]
fn a_run_with_no_fragment_at_a_cap_says_nothing_of_it() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SCENE);
    let o = run(&["run", "s.ron", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(rows_sum(dir.path(), "frozen_cap"), 0);
    assert!(!stderr(&o).contains("unsettled"), "{}", stderr(&o));
    assert!(summary(dir.path()).get("unsettled").is_none());
}

#[cfg(feature = "dynamics")]
#[test]
fn a_dynamics_step_cap_of_one_is_warned_by_check_and_counted_in_the_progress_line() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SCENE);
    let set = "settling=Dynamics(max_steps: 1)";
    let o = run(&["check", "s.ron", "--set", set], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning: settling.Dynamics.max_steps = 1 is at most time_until_sleep / dt (12 steps): no fragment can fall asleep before the cap"),
        "{}",
        stderr(&o)
    );
    let o = run(
        &[
            "run",
            "s.ron",
            "--set",
            set,
            "--set",
            "generations=1",
            "--out",
            "out",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let err = stderr(&o);
    // Generation 0 is a sedimentation of 300 single discs: all of them at the cap.
    assert!(
        err.contains("generation 0:")
            && err.contains(
                "(unsettled: 300 still moving at the settling's max_steps cap (step_cap)"
            ),
        "{err}"
    );
    let s = summary(dir.path());
    let capped = rows_sum(dir.path(), "step_cap");
    assert_eq!(s["step_cap_total"], capped);
    assert_eq!(
        s["unsettled"][0],
        format!("{capped} still moving at the settling's max_steps cap (step_cap)")
    );
}
