//! Soak (property test): a small sweep SIGKILLed at seeded moments and rerun after each
//! kill, then to the end, ends with exactly the files of an uninterrupted sweep (timing
//! fields aside): its runs resume from the checkpoints in their `.partial` folders with
//! their tables put back to the checkpoint's generation, and a run counts finished only
//! with every file there. A moment is an event, never a time: "run k of the sweep has
//! written n rows of `generations.csv`" (drawn by proptest, seeded). Under a minute on a
//! 2-core machine.

use crate::support::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

const SWEEP: &str = "Sweep(
    base: OffLattice(discs: 800, width: 30.0, mesh: 6.0, generations: 1, seed: 2,
        output: (checkpoint_every: 4, snapshot_every: 10)),
    meshes: [6.0],
    seeds: Count(2),
    generations: Fixed(30),
)";

/// Run the sweep into `out` and SIGKILL it once run `k` (seed k + 1) has `n` rows in its
/// `.partial` folder; false when the sweep ended first.
fn sweep_killed_at(dir: &Path, out: &str, k: usize, n: usize) -> bool {
    let mut child = crumble()
        .args(["sweep", "s.ron", "--out", out, "--jobs", "1", "--quiet"])
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let table = dir.join(format!(
        "{out}/offlattice/mesh_6/.seed_{}.partial/generations.csv",
        k + 1
    ));
    let start = Instant::now();
    loop {
        let rows = std::fs::read_to_string(&table).map_or(0, |t| t.lines().count());
        if rows > n {
            kill(child.id(), "KILL");
            child.wait().unwrap();
            return true;
        }
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success(), "the sweep failed: {status}");
            return false;
        }
        assert!(start.elapsed() < Duration::from_secs(120));
        std::thread::sleep(Duration::from_millis(1));
    }
}

#[test]
fn sweeps_killed_at_seeded_moments_end_as_uninterrupted() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SWEEP);
    let o = run(
        &["sweep", "s.ron", "--out", "whole", "--jobs", "1", "--quiet"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let whole = tree(&dir.path().join("whole"));
    let config = Config {
        cases: 8,
        failure_persistence: None,
        max_shrink_iters: 0,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[17; 32]));
    let moments = prop::collection::vec((0usize..2, 1usize..31), 1..4);
    let case = std::cell::Cell::new(0);
    let (kills, resumed) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    runner
        .run(&moments, |moments| {
            case.set(case.get() + 1);
            let out = format!("cut_{}", case.get());
            for &(k, n) in &moments {
                kills.set(kills.get() + sweep_killed_at(dir.path(), &out, k, n) as u32);
            }
            let o = run(
                &["sweep", "s.ron", "--out", &out, "--jobs", "1"],
                dir.path(),
            );
            prop_assert!(o.status.success(), "{}", stderr(&o));
            if stderr(&o).contains("resumed from its checkpoint after generation") {
                resumed.set(resumed.get() + 1);
            }
            let got = tree(&dir.path().join(&out));
            let differ: Vec<&String> = got
                .keys()
                .chain(whole.keys())
                .filter(|k| got.get(*k) != whole.get(*k))
                .collect();
            prop_assert!(differ.is_empty(), "{moments:?}: files differ: {differ:?}");
            std::fs::remove_dir_all(dir.path().join(&out)).unwrap();
            Ok(())
        })
        .unwrap();
    // The moments were met: runs were killed, and some final reruns resumed from a
    // checkpoint (others found the run killed before its first one, or finished).
    assert!(kills.get() >= 4, "{} kills", kills.get());
    assert!(resumed.get() >= 1, "no rerun resumed from a checkpoint");
}
