//! `crumble run --lanes` on two threads writes the run directory of `--threads 1` byte for
//! byte (timing fields aside), for each method that settles in lanes.
//!
//! A separate process per run, so the lanes run as a user gets them: the calling thread
//! settles the next untaken fragment itself while it waits and commits the lanes' results
//! in order (the in-process tests force every fragment through the lanes instead). The
//! reference is the plain sequential loop of the one-thread run.

use crate::support::{assert_same_run, run};

/// The runs compared: 6000 discs, mesh 10, 4 generations, no pictures.
const SMALL_RUN: [&str; 10] = [
    "--set",
    "discs=6000",
    "--set",
    "width=120.0",
    "--set",
    "mesh=10.0",
    "--set",
    "generations=4",
    "--set",
    "output.pictures=false",
];

fn same_with_lanes(settling: &str) {
    let dir = tempfile::tempdir().unwrap();
    let set = SMALL_RUN;
    let settle = format!("settling={settling}");
    let mut one: Vec<&str> = vec!["run", "--quiet", "--threads", "1", "--out", "one"];
    one.extend(set);
    one.extend(["--set", &settle]);
    let mut two: Vec<&str> = vec![
        "run",
        "--quiet",
        "--threads",
        "2",
        "--lanes",
        "--out",
        "two",
    ];
    two.extend(set);
    two.extend(["--set", &settle]);
    for args in [&one, &two] {
        let o = run(args, dir.path());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    // The lanes ran: the two-thread run's summary counts what they settled.
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("two/summary.json")).unwrap())
            .unwrap();
    let spec = &summary["timing"]["speculation"];
    assert!(spec["speculated"].as_u64().unwrap_or(0) > 0, "{summary}");
    assert_same_run(&dir.path().join("one"), &dir.path().join("two"));
}

#[test]
fn kinematic_with_lanes_writes_the_one_thread_run() {
    same_with_lanes("Kinematic");
}

#[test]
fn rolling_with_lanes_writes_the_one_thread_run() {
    same_with_lanes("Rolling");
}

#[test]
fn quasi_static_with_lanes_writes_the_one_thread_run() {
    same_with_lanes("QuasiStatic");
}

/// `crumble run` on two threads settles in lanes without being asked, and `--no-lanes`
/// settles one fragment after the other: both write the same run.
#[test]
fn lanes_are_the_default_of_run_and_no_lanes_writes_the_same_run() {
    let dir = tempfile::tempdir().unwrap();
    let set = SMALL_RUN;
    let speculated = |out: &str| {
        let summary: serde_json::Value = serde_json::from_slice(
            &std::fs::read(dir.path().join(out).join("summary.json")).unwrap(),
        )
        .unwrap();
        summary["timing"]["speculation"]["speculated"]
            .as_u64()
            .unwrap_or(0)
    };
    for (out, extra) in [("default", None), ("plain", Some("--no-lanes"))] {
        let mut args: Vec<&str> = vec!["run", "--quiet", "--threads", "2", "--out", out];
        args.extend(set);
        args.extend(extra);
        let o = run(&args, dir.path());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    assert!(speculated("default") > 0, "the default run used no lanes");
    assert_eq!(speculated("plain"), 0, "--no-lanes still speculated");
    assert_same_run(&dir.path().join("default"), &dir.path().join("plain"));
}
