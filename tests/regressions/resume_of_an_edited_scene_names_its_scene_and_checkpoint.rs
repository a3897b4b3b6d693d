//! `crumble run --resume DIR` after DIR/scene.ron was edited says DIR's scene.ron no longer
//! matches its checkpoint, naming both files; with a scene given the old message (which is
//! right then) stays.
//!
//! Pins: `crumble run --resume DIR` after DIR/scene.ron was edited said "the scene and
//! overrides given differ" when none were given.

use crate::support::*;
use std::process::Stdio;

#[test]
fn edited_scene_ron_is_named_with_its_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let scene = "OffLattice(discs: 300, width: 40.0, mesh: 10.0, generations: 100000, seed: 3, output: (checkpoint_every: 1))";
    write(dir.path(), "s.ron", scene);
    let child = crumble()
        .args(["run", "s.ron", "--out", "r", "--quiet"])
        .current_dir(dir.path())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let ckpt = dir.path().join("r").join("checkpoint.bin");
    let t0 = std::time::Instant::now();
    while !ckpt.exists() {
        assert!(t0.elapsed().as_secs() < 120, "no checkpoint written");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    kill(child.id(), "INT");
    let _ = child.wait_with_output();
    let recorded = dir.path().join("r").join("scene.ron");
    let text = std::fs::read_to_string(&recorded).unwrap();
    assert!(text.contains("seed: 3"), "{text}");
    std::fs::write(&recorded, text.replace("seed: 3", "seed: 4")).unwrap();
    let o = run(&["run", "--resume", "r", "--quiet"], dir.path());
    assert_named_error(
        &o,
        "cannot resume r: r/scene.ron no longer matches its checkpoint r/checkpoint.bin",
    );
    assert!(!stderr(&o).contains("overrides given"), "{}", stderr(&o));
}
