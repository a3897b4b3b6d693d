//! `crumble structure` on an interrupted run says the run is interrupted (its status, the
//! generation it reached) and how to resume it.
//!
//! Pins: `crumble structure` on an interrupted run said `summary.json: no width`.

use crate::support::*;

#[test]
fn interrupted_run_is_named_with_its_resume_command() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("r")).unwrap();
    // The summary.json an interrupted run writes (run/checkpoint.rs).
    write(
        &dir.path().join("r"),
        "summary.json",
        r#"{"generation": 89, "generations": 2000, "model": "OffLattice", "resume": "crumble run --resume r", "signal": "SIGINT", "status": "interrupted"}"#,
    );
    let o = run(&["structure", "r"], dir.path());
    assert_named_error(
        &o,
        "r: the run is interrupted (summary.json: status \"interrupted\" after generation 89 of 2000); finish it first with `crumble run --resume r`",
    );
}
