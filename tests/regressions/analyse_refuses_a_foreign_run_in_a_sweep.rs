//! Every run is checked against the sweep's `sweep.ron` (its `scene.ron` must be the scene
//! the sweep gives its mesh and seed); a foreign run is refused (exit 1) naming its
//! directory and the fields that differ, and so is a copy of a run under a name the sweep
//! does not make; nothing is written.
//!
//! Pins: `crumble analyse` folded a foreign run (another scene: other particles and width,
//! copied into a sweep's `mesh_8/seed_2`) into the fits, exit 0.

use crate::support::*;

const SWEEP: &str = "Sweep(base: Lattice(particles: 4096, width: 64, mesh: 8, generations: 1), \
    meshes: [8.0], seeds: Count(2), generations: Fixed(4))";
const OTHER: &str = "Sweep(base: Lattice(particles: 2048, width: 32, mesh: 8, generations: 1), \
    meshes: [8.0], seeds: Count(2), generations: Fixed(4))";

fn copy_dir(from: &std::path::Path, to: &std::path::Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

#[test]
fn a_foreign_run_in_a_sweep_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SWEEP);
    write(dir.path(), "o.ron", OTHER);
    for (file, out) in [("s.ron", "out"), ("o.ron", "other")] {
        let o = run(
            &["sweep", file, "--out", out, "--jobs", "1", "--quiet"],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    // The sweep as it ran is analysed.
    let o = run(&["analyse", "out"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let report = std::fs::read_to_string(dir.path().join("out/REPORT.md")).unwrap();
    // A foreign run in place of one of the sweep's.
    let seed2 = dir.path().join("out/lattice/mesh_8/seed_2");
    let kept = dir.path().join("kept_seed_2");
    copy_dir(&seed2, &kept);
    std::fs::remove_dir_all(&seed2).unwrap();
    copy_dir(&dir.path().join("other/lattice/mesh_8/seed_2"), &seed2);
    let o = run(&["analyse", "out"], dir.path());
    assert_named_error(&o, "lattice/mesh_8/seed_2 is not a run of");
    let e = stderr(&o);
    assert!(
        e.contains("`particles`") && e.contains("`width`") && !e.contains("`seed`"),
        "{e}"
    );
    // Refused before anything was written.
    assert_eq!(
        std::fs::read_to_string(dir.path().join("out/REPORT.md")).unwrap(),
        report
    );
    // Refused with --partial too.
    let o = run(&["analyse", "out", "--partial"], dir.path());
    assert_named_error(&o, "lattice/mesh_8/seed_2 is not a run of");
    // A copy of one of its runs under a name the sweep does not make.
    std::fs::remove_dir_all(&seed2).unwrap();
    copy_dir(&dir.path().join("out/lattice/mesh_8/seed_1"), &seed2);
    let o = run(&["analyse", "out"], dir.path());
    assert_named_error(&o, "`seed`");
    std::fs::remove_dir_all(&seed2).unwrap();
    copy_dir(&kept, &seed2);
    copy_dir(
        &dir.path().join("out/lattice/mesh_8/seed_1"),
        &dir.path().join("out/lattice/mesh_8/seed_1_copy"),
    );
    let o = run(&["analyse", "out"], dir.path());
    assert_named_error(&o, "seed_1_copy is not a run of");
    assert_named_error(&o, "a duplicate of the sweep's run lattice/mesh_8/seed_1");
}
