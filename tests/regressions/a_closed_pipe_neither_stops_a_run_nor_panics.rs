//! With stderr (and stdout) a pipe whose reader has gone after the first line, the run goes
//! on to its last generation and writes every file, and `check` exits 0 without a panic.
//! `crumble report-run DIR | head -1` still panicked (exit 101) after that fix, found when
//! the command line was split one file per command: it printed its report with `print!`.
//!
//! Pins: `crumble run … 2>&1 | head -1` panicked on the broken pipe and killed the run
//! after generation 0; `crumble check X | head -1` panicked the same way.

use crate::support;
use std::io::{BufRead, BufReader};
use std::process::Stdio;
use support::*;

#[test]
fn a_closed_stderr_does_not_stop_the_run() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "s.ron",
        "OffLattice(discs: 3000, width: 60.0, mesh: 10.0, generations: 12, seed: 1)",
    );
    let mut child = crumble()
        .args(["run", "s.ron", "--out", "out"])
        .current_dir(dir.path())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read the first line (as `head -1` does), then close both pipes.
    let mut first = String::new();
    BufReader::new(child.stderr.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    drop(child.stdout.take());
    assert!(!first.is_empty());
    let status = child.wait().unwrap();
    assert!(status.success(), "{status:?}");
    let summary = std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"finished\""), "{summary}");
    let rows = std::fs::read_to_string(dir.path().join("out/generations.csv")).unwrap();
    assert_eq!(
        rows.lines().count(),
        1 + 13,
        "header and generations 0..=12"
    );
    assert!(dir.path().join("out/packing_0012.csv").exists());
}

#[test]
fn check_into_a_closed_pipe_does_not_panic() {
    let dir = tempfile::tempdir().unwrap();
    for _ in 0..5 {
        // crumble checks the scene first: stdout is closed before it writes.
        run_into_closed_stdout(&["check"], dir.path());
    }
}

#[test]
fn report_run_into_a_closed_pipe_does_not_panic() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "s.ron",
        "OffLattice(discs: 400, width: 20.0, mesh: 10.0, generations: 2, seed: 1)",
    );
    let st = crumble()
        .args(["run", "s.ron", "--out", "out", "--quiet"])
        .current_dir(dir.path())
        .status()
        .unwrap();
    assert!(st.success());
    // Closed before crumble has read the run directory: its write gets EPIPE.
    run_into_closed_stdout(&["report-run", "out", "--out", "report.md"], dir.path());
    // The report file is still written whole.
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(md.starts_with("Command: `crumble report-run out"), "{md}");
}
