//! The mesh offset drawn at random in each cycle survives a resume: the offset of
//! generation g is drawn from its own stream of (seed, g), never from a state carried
//! between generations, so a run killed after its checkpoint and resumed ends with every
//! file byte-identical to an uninterrupted run's (timing fields aside), for both models.

use crate::support::*;
use std::path::Path;

fn interrupted_copy(scene_text: &str, dir: &Path) {
    write(dir, "s.ron", scene_text);
    let o = run(&["run", "s.ron", "--out", "whole", "--quiet"], dir);
    assert!(o.status.success(), "{}", stderr(&o));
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
fn offlattice_random_offset_resume_is_byte_identical() {
    let dir = tempfile::tempdir().unwrap();
    interrupted_copy(
        "OffLattice(discs: 3000, width: 60.0, mesh: 10.0, mesh_offset: Random, generations: 30, seed: 8, output: (snapshot_every: 10, checkpoint_every: 3))",
        dir.path(),
    );
}

#[test]
fn lattice_random_offset_resume_is_byte_identical() {
    let dir = tempfile::tempdir().unwrap();
    interrupted_copy(
        "Lattice(particles: 200000, width: 256, mesh: 8, mesh_offset: Random, generations: 40, seed: 3, output: (snapshot_every: 10, checkpoint_every: 3))",
        dir.path(),
    );
}
