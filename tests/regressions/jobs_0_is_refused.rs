//! `--jobs 0` (sweep, reproduce, rule-variants) is refused naming the flag and the allowed
//! range, exit 1, before any run directory is made.
//!
//! Pins: `--jobs 0` (sweep, reproduce, rule-variants) was taken as 1 without a word.

use crate::support::*;

#[test]
fn jobs_0_is_refused_by_every_command_that_takes_it() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "w.ron",
        "Sweep(base: OffLattice(discs: 20, width: 20.0, mesh: 10.0, generations: 1), meshes: [5.0], seeds: Count(1), generations: Fixed(2))",
    );
    for args in [
        &["sweep", "w.ron", "--out", "out", "--quiet", "--jobs", "0"][..],
        &[
            "reproduce",
            "quick",
            "--out",
            "out",
            "--quiet",
            "--jobs",
            "0",
        ],
        &["rule-variants", "--quick", "--runs", "out", "--jobs", "0"],
    ] {
        let o = run(args, dir.path());
        assert_named_error(&o, "--jobs: 0 runs at once; allowed >= 1");
        assert!(
            !dir.path().join("out").exists(),
            "{args:?} made its directory"
        );
    }
}
