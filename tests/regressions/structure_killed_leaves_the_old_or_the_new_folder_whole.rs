//! `structure` writes into a temporary sibling that replaces the old `structure/` only at
//! the end; killed by SIGINT (exit 130) or SIGKILL at any point, the folder afterwards is
//! the old one whole or the new one whole, and the next `structure` cleans what the killed
//! one left.
//!
//! Pins: `crumble structure` killed near its end over an existing `structure/` left the new
//! files mixed with the old ones (it wrote into `structure/` file by file), and it had no
//! SIGINT handler.

use crate::support;
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};
use support::*;

const SCENE: &str = "OffLattice(discs: 1500, width: 40.0, mesh: 10.0, generations: 40, seed: 2, output: (snapshot_every: 2))";

/// A run directory with the structure of generation 40 (`old`) and, known from a run of
/// the same command, the structure of generations 2..40 (`new`); `structure/` left old.
fn setup(dir: &Path) -> (BTreeMap<String, Vec<u8>>, BTreeMap<String, Vec<u8>>) {
    write(dir, "a.ron", SCENE);
    let o = run(&["run", "a.ron", "--out", "r", "--quiet"], dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&["structure", "r", "--generations", "2..40"], dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let new = tree(&dir.join("r/structure"));
    let o = run(&["structure", "r", "--generation", "40"], dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let old = tree(&dir.join("r/structure"));
    assert!(old != new);
    (old, new)
}

fn spawn_new(dir: &Path) -> std::process::Child {
    crumble()
        .args(["structure", "r", "--generations", "2..40"])
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// No temporary sibling of `structure/` in the run directory.
fn no_leftovers(run_dir: &Path) -> bool {
    !names(run_dir).iter().any(|n| n.contains(".structure."))
}

#[test]
fn structure_stopped_by_sigint_keeps_the_old_folder_whole() {
    let dir = tempfile::tempdir().unwrap();
    let (old, new) = setup(dir.path());
    let mut child = spawn_new(dir.path());
    // It holds the run directory: it is measuring, the old folder still in place.
    wait_until_locked_by(&dir.path().join("r"), &mut child, Duration::from_secs(120));
    kill(child.id(), "INT");
    let o = child.wait_with_output().unwrap();
    let now = tree(&dir.path().join("r/structure"));
    match o.status.code() {
        Some(130) => assert!(now == old, "interrupted, yet structure/ is not the old one"),
        // The signal came after the last file: the new folder, whole.
        Some(0) => assert!(now == new, "finished, yet structure/ is not the new one"),
        c => panic!("exit {c:?}: {}", stderr(&o)),
    }
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    assert!(
        no_leftovers(&dir.path().join("r")),
        "{:?}",
        names(&dir.path().join("r"))
    );
}

#[test]
fn structure_killed_while_writing_leaves_the_old_or_the_new_folder() {
    let dir = tempfile::tempdir().unwrap();
    let (old, new) = setup(dir.path());
    let mut child = spawn_new(dir.path());
    // Killed once it writes its files (its temporary folder exists), or whenever it ends.
    let staging = dir.path().join("r/.structure.crumble-new");
    let start = Instant::now();
    while !staging.exists() && child.try_wait().unwrap().is_none() {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "structure never wrote"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    let _ = child.kill();
    let _ = child.wait();
    let now = tree(&dir.path().join("r/structure"));
    assert!(
        now == old || now == new,
        "structure/ mixes the old and new files"
    );
    // The next structure cleans what the killed one left, and writes the new folder.
    let o = run(&["structure", "r", "--generations", "2..40"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(tree(&dir.path().join("r/structure")) == new);
    assert!(
        no_leftovers(&dir.path().join("r")),
        "{:?}",
        names(&dir.path().join("r"))
    );
}
