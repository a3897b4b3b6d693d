//! A run killed by SIGKILL once its checkpoint exists and rows after it are on disk
//! (checked before the resume), then resumed, ends with tables (and every other file) equal
//! to an uninterrupted run's, timing fields aside; the resume says the generation it
//! continues after, the checkpoint's.
//!
//! Pins: once `generations.csv` and `fragment_masses.csv` are appended to a generation at a
//! time (instead of rewritten whole), a run SIGKILLed after its last checkpoint leaves rows
//! of generations the checkpoint does not have; a resume that appended to the file as found
//! would repeat them.

use crate::support::*;
use crumble::run::checkpoint::Checkpoint;
use std::process::Stdio;
use std::time::{Duration, Instant};

const SCENE: &str = "OffLattice(discs: 2000, width: 50.0, mesh: 10.0, generations: 200, seed: 3, output: (snapshot_every: 50, checkpoint_every: 10, pictures: false))";

fn rows(path: &std::path::Path) -> usize {
    std::fs::read_to_string(path).map_or(0, |t| t.lines().count().saturating_sub(1))
}

#[test]
fn a_run_killed_after_its_checkpoint_resumes_to_the_uninterrupted_tables() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SCENE);
    let o = run(&["run", "s.ron", "--out", "whole", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let mut child = crumble()
        .args(["run", "s.ron", "--out", "cut", "--quiet"])
        .current_dir(dir.path())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let cut = dir.path().join("cut");
    let start = Instant::now();
    // Kill once a checkpoint exists and the table holds at least two generations beyond it.
    loop {
        if let Ok(b) = std::fs::read(cut.join("checkpoint.bin")) {
            if let Ok(c) = Checkpoint::from_bytes(&b) {
                if rows(&cut.join("generations.csv")) >= c.generation as usize + 3 {
                    break;
                }
            }
        }
        assert!(child.try_wait().unwrap().is_none(), "the run ended first");
        assert!(start.elapsed() < Duration::from_secs(120), "no checkpoint");
        std::thread::sleep(Duration::from_millis(2));
    }
    kill(child.id(), "KILL");
    child.wait().unwrap();
    let c = Checkpoint::from_bytes(&std::fs::read(cut.join("checkpoint.bin")).unwrap()).unwrap();
    let on_disk = rows(&cut.join("generations.csv"));
    assert!(
        on_disk > c.generation as usize + 1,
        "rows beyond the checkpoint's generation {} on disk: {on_disk}",
        c.generation
    );
    let o = run(&["run", "--resume", "cut"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!("resumed after generation {}", c.generation)),
        "{}",
        stderr(&o)
    );
    assert_same_run(&cut, &dir.path().join("whole"));
    // Byte for byte where no clock is read.
    assert_eq!(
        std::fs::read(cut.join("fragment_masses.csv")).unwrap(),
        std::fs::read(dir.path().join("whole/fragment_masses.csv")).unwrap()
    );
}
