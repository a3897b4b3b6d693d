//! On SIGINT a sweep's running run stops at the end of a generation and leaves its
//! checkpoint in its `.partial` folder, the sweep exits 130, and the same sweep started
//! again continues that run and ends with the files of a sweep never interrupted.
//!
//! Pins: a sweep stopped by SIGINT exited with status 1 (the interrupt reached the command
//! as an ordinary error), and before that it installed no handler at all, so its run
//! stopped without a checkpoint.

use crate::support;
use std::process::Stdio;
use std::time::{Duration, Instant};
use support::*;

const SWEEP: &str = "Sweep(
    base: OffLattice(discs: 4000, width: 80.0, mesh: 10.0, generations: 1, seed: 1),
    meshes: [10.0],
    seeds: Count(1),
    generations: Fixed(150),
)";

#[test]
fn sweep_stopped_by_sigint_exits_130_keeps_a_checkpoint_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SWEEP);
    let mut child = crumble()
        .args(["sweep", "s.ron", "--out", "out", "--jobs", "1", "--quiet"])
        .current_dir(dir.path())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait for a few generations of the run to be on disk.
    let table = dir
        .path()
        .join("out/offlattice/mesh_10/.seed_1.partial/generations.csv");
    let start = Instant::now();
    loop {
        let rows = std::fs::read_to_string(&table)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if rows >= 5 {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "the run did not start"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    kill(child.id(), "INT");
    let code = child.wait().unwrap().code();
    assert_eq!(code, Some(130));
    let partial = dir.path().join("out/offlattice/mesh_10/.seed_1.partial");
    assert!(
        partial.join("checkpoint.bin").exists(),
        "{:?}",
        names(&partial)
    );
    assert!(!names(&partial).iter().any(|n| n.ends_with(".tmp")));
    // Started again, it continues and finishes.
    let o = run(
        &["sweep", "s.ron", "--out", "out", "--jobs", "1", "--quiet"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(
        &["sweep", "s.ron", "--out", "whole", "--jobs", "1", "--quiet"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_same_run(
        &dir.path().join("out/offlattice/mesh_10/seed_1"),
        &dir.path().join("whole/offlattice/mesh_10/seed_1"),
    );
}
