//! Shards started together into one directory all succeed, and the sweep they leave holds
//! the same files as one unsharded sweep (timing fields aside). A shard takes a temporary
//! file already gone as no error, and writes `sweep.ron` again when its temporary file was
//! taken before the rename. (A lock waited for, tried first, made a shard frozen by SIGSTOP
//! in that step hold every other: the frozen-shard case of
//! `a_second_sweep_on_a_running_sweep_directory_is_refused` hung on it.)
//!
//! Pins: the shards of a SLURM job array start at the same moment, and most of them failed
//! with `crumble: OUT/offlattice/sweep.ron: No such file or directory`. Each shard removed
//! the temporary files it found in `OUT/MODEL/` (left by a sweep killed while it wrote
//! `sweep.ron`), and so removed the temporary `sweep.ron` another live shard was about to
//! rename (or lost the race to the rename and failed its own removal). Found by
//! scripts/slurm/ci-test.sh under a real single-node SLURM: 1 of 4 tasks of an array
//! failed; 8 shards started together here failed 119 times in 160 before the fix.
//!
//! Limit: a race, so a statistical test. Processes are spawned one after the other (a
//! fraction of a millisecond apart), `ROUNDS` times; before the fix each round had most of
//! its shards fail, so a pass of all `ROUNDS × SHARDS` shards without the fix is not
//! credible, but a pass does not prove the absence of any other race.

use crate::support::*;
use std::process::Stdio;

const SWEEP: &str = "Sweep(
    base: OffLattice(discs: 50, width: 20.0, mesh: 5.0, generations: 1),
    meshes: [5.0, 10.0],
    seeds: Count(4),
    generations: Fixed(1),
)";
/// One run per shard (2 meshes × 4 seeds).
const SHARDS: usize = 8;
/// Before the fix 119 of 160 shards (20 rounds) failed: a round with none failing was
/// never seen; 4 rounds keep the test short.
const ROUNDS: usize = 4;

#[test]
fn shards_started_together_all_finish_the_sweep() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SWEEP);
    let o = run(
        &["sweep", "s.ron", "--out", "alone", "--jobs", "1", "--quiet"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let alone = tree(&dir.path().join("alone"));
    for round in 0..ROUNDS {
        let out = format!("out{round}");
        let children: Vec<_> = (0..SHARDS)
            .map(|k| {
                crumble()
                    .args(["sweep", "s.ron", "--out", &out, "--jobs", "1", "--quiet"])
                    .args(["--shard", &format!("{k}/{SHARDS}")])
                    .current_dir(dir.path())
                    .stdin(Stdio::null())
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        let failed: Vec<String> = children
            .into_iter()
            .enumerate()
            .filter_map(|(k, c)| {
                let o = c.wait_with_output().unwrap();
                (!o.status.success()).then(|| format!("shard {k}/{SHARDS}: {}", stderr(&o)))
            })
            .collect();
        assert!(
            failed.is_empty(),
            "round {round}: shards started together failed:\n{}",
            failed.join("")
        );
        let sharded = tree(&dir.path().join(&out));
        assert_eq!(
            sharded.keys().collect::<Vec<_>>(),
            alone.keys().collect::<Vec<_>>(),
            "round {round}: the files of the sharded sweep and of the sweep alone"
        );
        for (k, v) in &sharded {
            assert!(
                v == &alone[k],
                "round {round}: {k} differs from the sweep alone"
            );
        }
    }
}
