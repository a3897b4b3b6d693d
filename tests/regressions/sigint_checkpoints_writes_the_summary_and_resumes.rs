//! On SIGINT (exit 130) or SIGTERM (exit 143) the run stops at the end of a generation,
//! writes its checkpoint and a `summary.json` with `"status": "interrupted"`, leaves no
//! temporary file, says how to resume; `crumble run --resume DIR` then ends with the files
//! of an uninterrupted run.
//!
//! Pins: SIGINT exited 130 with no message, no `summary.json`, and left a `.crumble-*.tmp`
//! file; there was no way to resume.

use crate::support;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::Stdio;
use support::*;

const SCENE: &str =
    "OffLattice(discs: 4000, width: 80.0, mesh: 10.0, generations: 80, seed: 5, output: (snapshot_every: 20, pictures: false))";

/// Start a run, wait for generation `after` to be reported, send `signal`, wait.
fn interrupt(dir: &Path, signal: &str, after: u32) -> (Option<i32>, String) {
    let mut child = crumble()
        .args(["run", "s.ron", "--out", "out"])
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    let mut log = String::new();
    for line in lines.by_ref() {
        let line = line.unwrap();
        log.push_str(&line);
        log.push('\n');
        if line.starts_with(&format!("generation {after}:")) {
            break;
        }
    }
    kill(child.id(), signal);
    for line in lines {
        log.push_str(&line.unwrap());
        log.push('\n');
    }
    (child.wait().unwrap().code(), log)
}

fn check_interrupted(dir: &Path, code: Option<i32>, log: &str, want_code: i32, name: &str) {
    assert_eq!(code, Some(want_code), "{log}");
    let out = dir.join("out");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted");
    assert_eq!(summary["signal"], name);
    let g = summary["generation"].as_u64().unwrap();
    assert!((3..80).contains(&g), "stopped after generation {g}");
    assert!(out.join("checkpoint.bin").exists());
    assert!(
        !names(&out).iter().any(|n| n.ends_with(".tmp")),
        "{:?}",
        names(&out)
    );
    assert!(log.contains("crumble run --resume"), "{log}");
    // Every generation up to the one stopped at is in the table, nothing after it.
    let rows = std::fs::read_to_string(out.join("generations.csv")).unwrap();
    assert_eq!(rows.lines().count() as u64, 1 + g + 1, "{rows}");
}

#[test]
fn sigint_writes_checkpoint_and_summary_and_resume_finishes_the_run() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SCENE);
    let (code, log) = interrupt(dir.path(), "INT", 3);
    check_interrupted(dir.path(), code, &log, 130, "SIGINT");
    let o = run(&["run", "--resume", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!dir.path().join("out/checkpoint.bin").exists());
    // The same scene, uninterrupted.
    let o = run(&["run", "s.ron", "--out", "whole", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_same_run(&dir.path().join("out"), &dir.path().join("whole"));
}

#[test]
fn sigterm_exits_143_with_the_same_guarantees() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SCENE);
    let (code, log) = interrupt(dir.path(), "TERM", 3);
    check_interrupted(dir.path(), code, &log, 143, "SIGTERM");
}
