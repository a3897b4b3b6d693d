//! A run owns its directory through an OS lock for as long as it runs; a second run into
//! it, with or without `--force`, is refused at once (exit 1, a message naming the
//! directory and the holder's pid) and changes nothing, and the directory the first run
//! finishes equals an uncontested run's, file by file (timing fields aside).
//!
//! Pins: two `crumble run`s into one `--out` both exited 0 and left the directory mixing
//! the two runs (the second with `--force`), or one deleted the other's files and that one
//! failed with a misleading `generations.csv: No such file or directory`.

use crate::support;
use std::time::Duration;
use support::*;

const SCENE: &str =
    "OffLattice(discs: 600, width: 30.0, mesh: 10.0, generations: 200, seed: 3, output: (snapshots: [100]))";
const OTHER: &str = "OffLattice(discs: 300, width: 30.0, mesh: 10.0, generations: 20, seed: 4)";

/// The first run holds `out`, frozen (SIGSTOP) while `second` is tried, so that the race
/// is decided by the lock and not by which process is faster.
fn race(second: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "a.ron", SCENE);
    write(dir.path(), "b.ron", OTHER);
    let mut first = spawn(
        &["run", "a.ron", "--out", "out", "--quiet", "--threads", "1"],
        dir.path(),
    );
    let out = dir.path().join("out");
    wait_until_locked_by(&out, &mut first, Duration::from_secs(120));
    assert_refused_while_frozen(&first, &out, second, dir.path());
    let done = first.wait_with_output().unwrap();
    assert!(done.status.success(), "{}", stderr(&done));
    let solo = run(
        &["run", "a.ron", "--out", "solo", "--quiet", "--threads", "1"],
        dir.path(),
    );
    assert!(solo.status.success(), "{}", stderr(&solo));
    assert_same_run(&out, &dir.path().join("solo"));
}

#[test]
fn a_second_run_into_a_running_out_is_refused() {
    race(&["run", "a.ron", "--out", "out", "--quiet"]);
}

#[test]
fn a_second_run_with_force_does_not_remove_a_running_runs_files() {
    race(&["run", "b.ron", "--out", "out", "--force", "--quiet"]);
}
