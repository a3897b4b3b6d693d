//! Soak test: a run killed at random moments (seeded: SIGKILL, which leaves no chance to
//! clean up, and SIGINT, which checkpoints) and resumed each time, until it finishes, ends
//! with exactly the files of an uninterrupted run (timing fields aside), and no temporary
//! file. Both models. Ten to twenty seconds.
//!
//! The runs are long against the kill moments: the eight interrupted attempts live at most
//! 8 × 250 ms = 2 s together, while each run takes roughly 3 s (off-lattice) and 9 s
//! (lattice) uninterrupted on a quiet 2-core machine (ten times the 0.27 s and 0.86 s
//! measured at 60 generations with the release binary), so no run can finish before it has
//! been interrupted eight times, however fast the machine is within a factor of ~1.5. At 60
//! generations (0.3 s and 0.9 s) the lattice run once finished after two interruptions on
//! a quiet machine and the test failed on its `kills >= 3` guard: it measured the machine's
//! speed, not resume.

use crate::support;
use std::path::Path;
use std::time::Duration;
use support::*;

/// A small seeded generator (SplitMix64) for the kill moments.
struct Moments(u64);

impl Moments {
    fn next_ms(&mut self, lo: u64, hi: u64) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + z % (hi - lo)
    }
}

fn soak(scene: &str, seed: u64, dir: &Path) {
    write(dir, "s.ron", scene);
    let o = run(&["run", "s.ron", "--out", "whole", "--quiet"], dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut moments = Moments(seed);
    let mut kills = 0;
    let mut from_checkpoint = 0;
    for attempt in 0..20 {
        // Resume once the directory records the run; before that, start it.
        let args: Vec<&str> = if dir.join("cut/scene.ron").exists() {
            vec!["run", "--resume", "cut", "--quiet"]
        } else {
            vec!["run", "s.ron", "--out", "cut", "--quiet"]
        };
        if dir.join("cut/checkpoint.bin").exists() {
            from_checkpoint += 1;
        }
        let mut child = crumble().args(&args).current_dir(dir).spawn().unwrap();
        // The last attempts run to the end, so that the test always finishes.
        if attempt < 8 {
            std::thread::sleep(Duration::from_millis(moments.next_ms(10, 250)));
            let signal = if attempt % 2 == 0 { "KILL" } else { "INT" };
            // The child may have finished already: then kill fails, which is fine.
            let _ = std::process::Command::new("kill")
                .args([&format!("-{signal}"), &child.id().to_string()])
                .status();
        }
        let status = child.wait().unwrap();
        if status.success() {
            let summary = std::fs::read_to_string(dir.join("cut/summary.json")).unwrap();
            if summary.contains("\"finished\"") {
                assert!(
                    kills >= 3,
                    "only {kills} interruptions: make the scene longer"
                );
                assert!(
                    from_checkpoint >= 2,
                    "{from_checkpoint} resumes from a checkpoint"
                );
                assert_same_run(&dir.join("cut"), &dir.join("whole"));
                println!(
                    "{kills} interruptions, {} attempts, {from_checkpoint} from a checkpoint",
                    attempt + 1
                );
                return;
            }
        } else {
            // SIGINT: exit 130 after a checkpoint; SIGKILL: killed by the signal.
            assert!(
                status.code() == Some(130) || status.code().is_none(),
                "{status:?}"
            );
            kills += 1;
        }
    }
    panic!("the run did not finish in 20 attempts");
}

#[test]
fn offlattice_run_killed_and_resumed_ends_identical() {
    let dir = tempfile::tempdir().unwrap();
    soak(
        "OffLattice(discs: 2000, width: 50.0, mesh: 10.0, generations: 600, seed: 4, output: (snapshot_every: 200, checkpoint_every: 2, pictures: false))",
        8,
        dir.path(),
    );
}

#[test]
fn lattice_run_killed_and_resumed_ends_identical() {
    let dir = tempfile::tempdir().unwrap();
    soak(
        "Lattice(particles: 300000, width: 256, mesh: 8, generations: 600, seed: 4, output: (snapshot_every: 200, checkpoint_every: 3))",
        9,
        dir.path(),
    );
}
