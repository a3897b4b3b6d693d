//! A sweep SIGKILLed in the middle of a run (no interrupted `summary.json`) and rerun
//! resumes that run from its checkpoint, its progress line naming the generation, the
//! checkpoint's the kill left (never timed), and ends equal to an uninterrupted sweep, file
//! by file (timing aside); a finished run that lost its last row is redone, not skipped; a
//! finished run left in its `.partial` folder is put in place, not rerun.
//!
//! Pins: a sweep rerun counted a run finished by its `summary.json` alone (a `seed_N`
//! holding one beside a `generations.csv` cut short was skipped as done), ran a run that
//! had finished in its `.partial` folder but was killed before the rename again from
//! generation 0, and said nothing of where a run SIGKILLed mid-way resumed.

use crate::support::*;
use crumble::run::checkpoint::Checkpoint;
use std::process::Stdio;
use std::time::{Duration, Instant};

const SWEEP: &str = "Sweep(
    base: OffLattice(discs: 2000, width: 50.0, mesh: 10.0, generations: 1, seed: 1,
        output: (checkpoint_every: 10)),
    meshes: [10.0],
    seeds: Count(2),
    generations: Fixed(120),
)";

#[test]
fn a_sweep_killed_mid_run_resumes_that_run_from_its_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SWEEP);
    let o = run(
        &["sweep", "s.ron", "--out", "whole", "--jobs", "1", "--quiet"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let mut child = crumble()
        .args(["sweep", "s.ron", "--out", "out", "--jobs", "1", "--quiet"])
        .current_dir(dir.path())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mesh = dir.path().join("out/offlattice/mesh_10");
    let start = Instant::now();
    // The first run done, the second past its first checkpoint: SIGKILL. The finished run
    // must be the *other* seed: a run read from its `.partial` folder just before its own
    // rename would otherwise pass as the unfinished one, and be gone by the kill.
    let (partial, generation) = loop {
        let found = [("seed_1", "seed_2"), ("seed_2", "seed_1")]
            .iter()
            .find_map(|(s, other)| {
                if !mesh.join(other).is_dir() {
                    return None;
                }
                let p = mesh.join(format!(".{s}.partial"));
                let c =
                    Checkpoint::from_bytes(&std::fs::read(p.join("checkpoint.bin")).ok()?).ok()?;
                (c.generation >= 20).then_some((p, c.generation))
            });
        if let Some(f) = found {
            break f;
        }
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended first");
        assert!(start.elapsed() < Duration::from_secs(240), "no checkpoint");
        std::thread::sleep(Duration::from_millis(2));
    };
    kill(child.id(), "KILL");
    child.wait().unwrap();
    assert!(
        !partial.join("summary.json").exists(),
        "SIGKILL writes no summary"
    );
    let c =
        Checkpoint::from_bytes(&std::fs::read(partial.join("checkpoint.bin")).unwrap()).unwrap();
    assert!(c.generation >= generation);
    let o = run(
        &["sweep", "s.ron", "--out", "out", "--jobs", "1"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let said = format!(
        "resumed from its checkpoint after generation {}",
        c.generation
    );
    assert!(
        stderr(&o).contains(&said),
        "`{said}` not in: {}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("1 finished already"), "{}", stderr(&o));
    assert_eq!(
        tree(&dir.path().join("out")),
        tree(&dir.path().join("whole"))
    );

    // A finished run that lost its last row is not finished: redone, then equal again.
    let table = mesh.join("seed_1/generations.csv");
    let text = std::fs::read_to_string(&table).unwrap();
    let cut = &text[..text[..text.len() - 1].rfind('\n').unwrap() + 1];
    std::fs::write(&table, cut).unwrap();
    let o = run(
        &["sweep", "s.ron", "--out", "out", "--jobs", "1"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("1 finished already, 1 to run"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        tree(&dir.path().join("out")),
        tree(&dir.path().join("whole"))
    );

    // A run finished in its `.partial` folder, killed before the rename: put in place.
    std::fs::rename(mesh.join("seed_2"), mesh.join(".seed_2.partial")).unwrap();
    let o = run(
        &["sweep", "s.ron", "--out", "out", "--jobs", "1"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("found finished in its .partial folder"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        tree(&dir.path().join("out")),
        tree(&dir.path().join("whole"))
    );
}
