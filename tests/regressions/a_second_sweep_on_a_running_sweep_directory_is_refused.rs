//! A sweep owns its directory through an OS lock for its whole duration; a second sweep on
//! it is refused at once (exit 1, a message naming the directory and the holder's pid), and
//! the first sweep's result is whole: the same files as a sweep run alone (timing fields
//! aside). The shards of one sweep (a job array into one directory, docs/cluster.md) still
//! run side by side; the same shard twice, or an unsharded sweep beside shards, is refused.
//! The shards' test also pins a later failure (found while sweeps were readied for SLURM):
//! a shard frozen between writing its `sweep.ron` temporary file and renaming it failed
//! with `out/offlattice/sweep.ron: No such file or directory`, because the other shard
//! removed every temporary file it found there; on a loaded machine it failed every time.
//!
//! Pins: two `crumble sweep`s on one sweep directory, started a second apart, left a run
//! with `summary.json` but no `scene.ron` or `packing_0000.csv` (each sweep cleared and
//! renamed the other's run folders).

use crate::support;
use std::time::Duration;
use support::*;

const SWEEP: &str = "Sweep(
    base: OffLattice(discs: 600, width: 30.0, mesh: 10.0, generations: 1, seed: 1),
    meshes: [10.0],
    seeds: Count(2),
    generations: Fixed(100),
)";

#[test]
fn a_second_sweep_on_a_running_sweep_directory_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SWEEP);
    let args = ["sweep", "s.ron", "--out", "out", "--jobs", "1", "--quiet"];
    let mut first = spawn(&args, dir.path());
    let out = dir.path().join("out");
    wait_until_locked_by(&out, &mut first, Duration::from_secs(120));
    assert_refused_while_frozen(&first, &out, &args, dir.path());
    let done = first.wait_with_output().unwrap();
    assert!(done.status.success(), "{}", stderr(&done));
    let o = run(
        &["sweep", "s.ron", "--out", "alone", "--jobs", "1", "--quiet"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (a, b) = (tree(&out), tree(&dir.path().join("alone")));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the files of the contested sweep and of a sweep alone"
    );
    for (k, v) in &a {
        assert!(v == &b[k], "{k} differs from a sweep run alone");
    }
    for seed in ["seed_1", "seed_2"] {
        let run_dir = out.join("offlattice/mesh_10").join(seed);
        for f in ["scene.ron", "summary.json", "packing_0000.csv"] {
            assert!(
                run_dir.join(f).is_file(),
                "{}/{f} missing",
                run_dir.display()
            );
        }
    }
}

#[test]
fn shards_share_the_sweep_directory_but_a_shard_runs_once() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SWEEP);
    fn shard(k: &str) -> [&str; 9] {
        [
            "sweep", "s.ron", "--out", "out", "--jobs", "1", "--quiet", "--shard", k,
        ]
    }
    let mut first = spawn(&shard("0/2"), dir.path());
    let out = dir.path().join("out");
    let slice = out.join(".crumble-sweep-offlattice-shard-0-of-2.lock");
    wait_until_file_locked_by(&slice, &mut first, Duration::from_secs(120));
    kill(first.id(), "STOP");
    let again = run(&shard("0/2"), dir.path());
    let unsharded = run(
        &["sweep", "s.ron", "--out", "out", "--jobs", "1", "--quiet"],
        dir.path(),
    );
    // The other shard runs while the first is frozen.
    let other = run(&shard("1/2"), dir.path());
    kill(first.id(), "CONT");
    assert_named_error(&again, "out is in use by another crumble process");
    assert_named_error(&unsharded, "out is in use by another crumble process");
    assert!(other.status.success(), "{}", stderr(&other));
    let done = first.wait_with_output().unwrap();
    assert!(done.status.success(), "{}", stderr(&done));
    let o = run(
        &["sweep", "s.ron", "--out", "alone", "--jobs", "1", "--quiet"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        tree(&out) == tree(&dir.path().join("alone")),
        "the shards' sweep differs from a sweep alone"
    );
}
