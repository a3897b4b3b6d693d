//! `crumble run --resume DIR` continues from the checkpoint (`checkpoint.bin`, written
//! every `output.checkpoint_every` generations) to the scene's last generation, and every
//! file is byte-identical to an uninterrupted run's (timing fields aside), for both models;
//! a checkpoint of another scene or another crumble version, or a damaged one, is refused
//! with a named error.
//!
//! Pins: there was no way to resume a run; restarting from a snapshot packing restarted the
//! generation count and the random streams.

use crate::support;
use crumble::run::checkpoint::Checkpoint;
use crumble::scene::Scene;
use std::path::Path;
use support::*;

/// Run `scene_text` uninterrupted into `whole`; run it into `cut`, SIGKILL it (no chance
/// to clean up) once its first checkpoint exists, resume it; compare.
fn interrupted_copy(scene_text: &str, dir: &Path) {
    // An uninterrupted run.
    write(dir, "s.ron", scene_text);
    let o = run(&["run", "s.ron", "--out", "whole", "--quiet"], dir);
    assert!(o.status.success(), "{}", stderr(&o));
    // A run killed (SIGKILL: no chance to clean up) once its checkpoint exists.
    let mut child = crumble()
        .args(["run", "s.ron", "--out", "cut", "--quiet"])
        .current_dir(dir)
        .spawn()
        .unwrap();
    let ck = dir.join("cut/checkpoint.bin");
    let t = std::time::Instant::now();
    while !ck.exists() && t.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    kill(child.id(), "KILL");
    let status = child.wait().unwrap();
    assert!(ck.exists(), "no checkpoint within 60 s ({status:?})");
    let o = run(&["run", "--resume", "cut", "--quiet"], dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_same_run(&dir.join("cut"), &dir.join("whole"));
}

#[test]
fn offlattice_resume_is_byte_identical() {
    let dir = tempfile::tempdir().unwrap();
    interrupted_copy(
        "OffLattice(discs: 3000, width: 60.0, mesh: 10.0, generations: 40, seed: 8, output: (snapshot_every: 10, checkpoint_every: 3))",
        dir.path(),
    );
}

/// An imported soft-contact packing: its first cut bonds the file's contacts,
/// later cuts keep them inside bodies; a resumed run must do the same, and its summary
/// must carry the same load report.
#[test]
fn imported_packing_resume_is_byte_identical() {
    let dir = tempfile::tempdir().unwrap();
    let dump = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/packings/soft_pour_1200.dump");
    interrupted_copy(
        &format!(
            "OffLattice(mesh: 10.0, generations: 30, seed: 4, output: (snapshot_every: 10, checkpoint_every: 1), \
             initial: Import(path: {dump:?}, scale: Factor(2000.0), floor: FromBox, width: FromBox, overlap_tolerance: 0.25, bond_gap: 1e-3))"
        ),
        dir.path(),
    );
}

#[test]
fn lattice_resume_is_byte_identical() {
    let dir = tempfile::tempdir().unwrap();
    interrupted_copy(
        "Lattice(particles: 200000, width: 256, mesh: 8, generations: 40, seed: 3, output: (snapshot_every: 10, checkpoint_every: 3))",
        dir.path(),
    );
}

const SCENE: &str = "OffLattice(discs: 500, width: 40.0, mesh: 10.0, generations: 6, seed: 2, output: (checkpoint_every: 2))";

/// A directory holding a checkpoint after generation 2 of SCENE, built through the
/// library (the state of a run interrupted there; its copies of the tables are
/// placeholders: these tests are about refusing checkpoints).
fn checkpointed(dir: &Path) -> std::path::PathBuf {
    write(dir, "s.ron", SCENE);
    let out = dir.join("out");
    let o = run(&["run", "s.ron", "--out", "out", "--quiet"], dir);
    assert!(o.status.success());
    // Build the checkpoint after generation 2 from a run of the same scene.
    let scene = Scene::load(&dir.join("s.ron")).unwrap();
    let Scene::OffLattice(s) = &scene else {
        panic!()
    };
    let mut progress = crumble::io::output::Progress::new("t", 0, "discs", true);
    let (mut sim, st0) = crumble::offlattice::cycles::Simulation::new(s, &mut progress).unwrap();
    let (st1, _) = sim.generation(1);
    let (st2, _) = sim.generation(2);
    let rd = crumble::run::dir::RunDir::resume(&out, "g\n".into(), "m\n".into(), true).unwrap();
    let c = Checkpoint::new(
        &scene,
        2,
        &rd,
        crumble::run::checkpoint::ModelState::OffLattice {
            rmax: sim.rmax,
            bond_gap: sim.bond_gap,
            discs: sim
                .deposit
                .discs()
                .iter()
                .map(|d| (d.x, d.y, d.r))
                .collect(),
            body: sim.body.clone(),
            rest: sim.rest.clone(),
            stats: vec![st0, st1, st2],
        },
    );
    c.write(&out).unwrap();
    out
}

#[test]
fn resume_with_a_changed_scene_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    checkpointed(dir.path());
    let o = run(
        &[
            "run", "--resume", "out", "s.ron", "--set", "seed=3", "--quiet",
        ],
        dir.path(),
    );
    assert_named_error(&o, "checkpoint is of another scene");
    // The same scene given explicitly is accepted.
    let o = run(&["run", "--resume", "out", "s.ron", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn resume_of_another_versions_checkpoint_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = checkpointed(dir.path());
    let p = out.join("checkpoint.bin");
    let mut c = Checkpoint::from_bytes(&std::fs::read(&p).unwrap()).unwrap();
    c.version = "0.0.1-other".into();
    std::fs::write(&p, c.to_bytes()).unwrap();
    let o = run(&["run", "--resume", "out", "--quiet"], dir.path());
    assert_named_error(&o, "written by crumble 0.0.1-other");
}

#[test]
fn a_damaged_checkpoint_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = checkpointed(dir.path());
    let p = out.join("checkpoint.bin");
    let mut b = std::fs::read(&p).unwrap();
    let k = b.len() / 2;
    b[k] ^= 0x10;
    std::fs::write(&p, b).unwrap();
    let o = run(&["run", "--resume", "out", "--quiet"], dir.path());
    assert_named_error(&o, "checksum mismatch");
}

#[test]
fn resume_of_a_finished_run_does_nothing() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SCENE);
    assert!(
        run(&["run", "s.ron", "--out", "out", "--quiet"], dir.path())
            .status
            .success()
    );
    let before = std::fs::read(dir.path().join("out/summary.json")).unwrap();
    let o = run(&["run", "--resume", "out"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("nothing to resume"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(dir.path().join("out/summary.json")).unwrap(),
        before
    );
}
