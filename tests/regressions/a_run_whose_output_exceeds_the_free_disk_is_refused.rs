//! `check` and `run` estimate the bytes a run writes (an upper bound) and refuse a scene
//! whose estimate exceeds the free space of `--out`'s filesystem, at once (exit 1), naming
//! the estimate, the free space, the largest part and the field to change, and writing
//! nothing.
//!
//! Pins: `generations: 1000000000` with `snapshot_every: 5` passed `crumble check`, and
//! `crumble run` started writing some 2·10^8 snapshots with no estimate of the disk or the
//! time.

use crate::support::*;
use std::time::{Duration, Instant};

const SCENE: &str = "OffLattice(discs: 2000, width: 40.0, mesh: 10.0, generations: 1000000000, \
    output: (snapshot_every: 5))";

#[test]
fn a_billion_generations_snapshotted_every_5_is_refused_for_the_disk() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SCENE);
    let t = Instant::now();
    let o = run(&["check", "s.ron", "--out", "out"], dir.path());
    assert!(t.elapsed() < Duration::from_secs(10), "{:?}", t.elapsed());
    assert_named_error(&o, "the run would write an estimated");
    let e = stderr(&o);
    for want in [
        "200000001 snapshots",
        "free on its filesystem",
        "largest part: ",
        "output.snapshot_every",
    ] {
        assert!(e.contains(want), "`{want}` not in: {e}");
    }
    // The same scene as `crumble run`: refused before anything is written.
    let o = run(&["run", "s.ron", "--out", "out", "--quiet"], dir.path());
    assert_named_error(&o, "the run would write an estimated");
    assert!(!dir.path().join("out").exists());
    assert!(!dir.path().join("runs").exists());
    // A run of a few generations passes, and `check` prints its estimate.
    let o = run(
        &["check", "s.ron", "--set", "generations=10", "--out", "out"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("disk estimate (an upper bound)"),
        "{}",
        stderr(&o)
    );
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("s.ron")]);
}
