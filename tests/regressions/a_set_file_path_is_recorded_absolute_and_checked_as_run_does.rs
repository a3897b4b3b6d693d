//! The path is taken from the working directory and recorded absolute (as a path in a scene
//! file is), and `check` reads and checks the packing as `run` does.
//!
//! Pins: a `File` packing named by `--set initial=File(..)` was resolved from the working
//! directory but recorded relative in the run's `scene.ron`, and `--set width=40` on a
//! `File` packing passed `check` and failed in `run` after `scene.ron` was written.

use crate::support;
use support::*;

#[test]
fn a_file_named_by_set_is_recorded_absolute_and_loads_from_anywhere() {
    let dir = tempfile::tempdir().unwrap();
    let work = dir.path().join("work");
    std::fs::create_dir(&work).unwrap();
    write(&work, "pack.csv", "x,y,r\n5,1,1\n15,1,1\n");
    write(
        &work,
        "s.ron",
        "OffLattice(discs: 20, width: 20.0, mesh: 10.0, generations: 1, radius: Fixed(1.0))",
    );
    let o = run(
        &[
            "run",
            "s.ron",
            "--out",
            "out",
            "--quiet",
            "--set",
            "initial=File(\"pack.csv\")",
            "--set",
            "discs=2",
        ],
        &work,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let recorded = std::fs::read_to_string(work.join("out/scene.ron")).unwrap();
    let abs = std::fs::canonicalize(work.join("pack.csv")).unwrap();
    assert!(
        recorded.contains(&format!("File(\"{}\")", abs.display())),
        "{recorded}"
    );
    // The recorded scene checks from another directory.
    let o = run(
        &["check", work.join("out/scene.ron").to_str().unwrap()],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn check_reads_the_packing_as_run_does_and_run_writes_nothing_for_a_bad_one() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "pack.csv", "x,y,r\n5,1,1\n35,1,1\n");
    write(
        dir.path(),
        "s.ron",
        "OffLattice(width: 50.0, mesh: 10.0, generations: 1, radius: Fixed(1.0), initial: File(\"pack.csv\"))",
    );
    assert!(run(&["check", "s.ron"], dir.path()).status.success());
    // A narrower container wraps the disc at x = 35 onto x = 5 (imports wrap x into
    // [0, W)), where it overlaps the first disc.
    let o = run(&["check", "s.ron", "--set", "width=30"], dir.path());
    assert_named_error(&o, "initial[1]");
    let o = run(
        &["run", "s.ron", "--set", "width=30", "--out", "out"],
        dir.path(),
    );
    assert_named_error(&o, "initial[1]");
    assert!(
        !dir.path().join("out").exists(),
        "run wrote files for a scene check rejects"
    );
}

#[test]
fn check_without_a_scene_checks_the_embedded_default() {
    let dir = tempfile::tempdir().unwrap();
    let o = run(&["check"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let s = crumble::scene::Scene::from_ron(&text).unwrap();
    assert_eq!(s, crumble::scene::Scene::default_scene());
}
