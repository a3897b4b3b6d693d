//! The memory a scene may use is the lowest of the machine's memory, the process's cgroup
//! limit and its address-space and data rlimits: under `ulimit -v` a scene the machine
//! could hold but the process cannot is refused by `check` and `run` with the estimate
//! and the limit named, before anything is allocated; the same scene under a limit above
//! its estimate is accepted. (The cgroup files are parsed by the unit test of
//! `core::memory`; a cgroup cannot be made without privileges here.)
//!
//! Pins: the estimate compared against MemTotal only, so a run under `ulimit -v` or in a
//! memory-limited container aborted on allocation instead of being refused.

use crate::support::*;
use std::process::{Command, Output, Stdio};

/// About 1.6 GiB by crumble's estimate (3 million discs), far below any test machine's
/// memory.
const SCENE: &str = "OffLattice(discs: 3000000, width: 3000.0, mesh: 10.0, generations: 1)";

/// The binary under `ulimit -v kib` (a shell sets the soft and hard limit, then execs).
fn under_ulimit_v(kib: u64, args: &[&str], cwd: &std::path::Path) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_crumble"))
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .output()
        .expect("sh starts")
}

#[test]
fn a_scene_above_rlimit_as_is_refused_naming_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SCENE);
    let one_gib = 1 << 20;
    let o = under_ulimit_v(one_gib, &["check", "s.ron"], dir.path());
    assert_named_error(&o, "RLIMIT_AS (ulimit -v)");
    let o = under_ulimit_v(
        one_gib,
        &["run", "s.ron", "--out", "out", "--quiet"],
        dir.path(),
    );
    assert_named_error(&o, "RLIMIT_AS (ulimit -v)");
    assert!(
        !dir.path().join("out").exists(),
        "run created its directory"
    );
}

#[test]
fn the_same_scene_under_a_limit_above_its_estimate_is_accepted() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SCENE);
    let o = under_ulimit_v(8 << 20, &["check", "s.ron"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = format!("{}{}", String::from_utf8_lossy(&o.stdout), stderr(&o));
    assert!(
        out.contains("this process may use (RLIMIT_AS"),
        "check does not say the limit it compared against: {out}"
    );
}

#[test]
fn the_lanes_replicas_of_the_deposit_count_in_the_memory_a_run_needs() {
    // The scene fits under 8 GiB alone (the test above); fifteen lanes past the first
    // each replicate its deposit, which does not fit: refused before anything is
    // written, the lanes named as the largest part.
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SCENE);
    let o = under_ulimit_v(
        8 << 20,
        &[
            "run",
            "s.ron",
            "--out",
            "out",
            "--lanes",
            "--threads",
            "16",
            "--quiet",
        ],
        dir.path(),
    );
    assert_named_error(&o, "replicas of the deposit for the speculative lanes");
    assert!(
        !dir.path().join("out").exists(),
        "run created its directory"
    );
}
