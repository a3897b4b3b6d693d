//! A directory holding a different run is refused unless `--force` (which removes that
//! run's files and nothing else) or `--resume`; a rerun of the same scene is allowed (with
//! `--force` when the user's files are there); a `scene.ron` crumble did not write is never
//! touched; errors name the path; files get the umask's permissions.
//!
//! Pins: an `--out` holding an earlier run had its files overwritten without a word, and
//! its stale snapshots stayed mixed in with the new run's; I/O errors came without the path
//! (`File exists (os error 17)`, `Not a directory`); output files were created mode 0600
//! whatever the umask.

use crate::support;
use std::os::unix::fs::PermissionsExt;
use support::*;

const A: &str = "OffLattice(discs: 300, width: 40.0, mesh: 10.0, generations: 4, seed: 1, output: (snapshots: [2]))";

#[test]
fn a_different_run_is_refused_and_force_removes_only_its_files() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "a.ron", A);
    assert!(
        run(&["run", "a.ron", "--out", "out", "--quiet"], dir.path())
            .status
            .success()
    );
    write(&dir.path().join("out"), "notes.txt", "mine");
    write(
        &dir.path().join("out"),
        "packing_0003.csv",
        "mine, named like a snapshot",
    );
    let before = names(&dir.path().join("out"));
    // Another scene: refused, nothing changed.
    let o = run(
        &[
            "run",
            "a.ron",
            "--set",
            "generations=1",
            "--set",
            "output.snapshots=[]",
            "--out",
            "out",
            "--quiet",
        ],
        dir.path(),
    );
    assert_named_error(&o, "--force");
    assert_eq!(names(&dir.path().join("out")), before);
    // The same scene again: refused while the directory holds files crumble did not
    // write, allowed with --force, which keeps them.
    assert_named_error(
        &run(&["run", "a.ron", "--out", "out", "--quiet"], dir.path()),
        "notes.txt",
    );
    assert!(run(
        &["run", "a.ron", "--out", "out", "--quiet", "--force"],
        dir.path()
    )
    .status
    .success());
    // --force: the old run's files go (its snapshot of generation 2 included), the
    // user's stay, even one named like a snapshot the old run did not write.
    let o = run(
        &[
            "run",
            "a.ron",
            "--set",
            "generations=1",
            "--set",
            "output.snapshots=[]",
            "--out",
            "out",
            "--quiet",
            "--force",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let after = names(&dir.path().join("out"));
    assert!(
        !after.contains(&"packing_0002.csv".to_string()),
        "{after:?}"
    );
    assert!(
        !after.contains(&"packing_0004.csv".to_string()),
        "{after:?}"
    );
    assert!(after.contains(&"notes.txt".to_string()), "{after:?}");
    assert_eq!(
        std::fs::read_to_string(dir.path().join("out/packing_0003.csv")).unwrap(),
        "mine, named like a snapshot"
    );
    assert!(after.contains(&"packing_0001.csv".to_string()), "{after:?}");
}

#[test]
fn a_scene_ron_crumble_did_not_write_is_never_touched() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "a.ron", A);
    std::fs::create_dir(dir.path().join("out")).unwrap();
    write(&dir.path().join("out"), "scene.ron", "// my own scene\n");
    for force in [false, true] {
        let mut args = vec!["run", "a.ron", "--out", "out", "--quiet"];
        if force {
            args.push("--force");
        }
        let o = run(&args, dir.path());
        assert_named_error(&o, "was not written by crumble");
        assert_eq!(
            std::fs::read_to_string(dir.path().join("out/scene.ron")).unwrap(),
            "// my own scene\n"
        );
    }
}

#[test]
fn io_errors_name_the_path() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "a.ron", A);
    write(dir.path(), "file", "");
    // --out under a regular file: "Not a directory" with the path.
    let o = run(
        &["run", "a.ron", "--out", "file/sub", "--quiet"],
        dir.path(),
    );
    assert_named_error(&o, "file/sub");
    let o = run(&["run", "a.ron", "--out", "file", "--quiet"], dir.path());
    assert_named_error(&o, "file");
    // A read-only run directory (skipped when running as root, who may write anyway).
    let ro = dir.path().join("ro");
    std::fs::create_dir(&ro).unwrap();
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    if std::fs::write(ro.join("probe"), "").is_err() {
        let o = run(&["run", "a.ron", "--out", "ro", "--quiet"], dir.path());
        assert_named_error(&o, "ro/scene.ron");
    }
}

#[test]
fn files_get_the_umask_permissions() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "a.ron", A);
    let o = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!(
            "umask 027 && exec '{}' run a.ron --out out --quiet",
            env!("CARGO_BIN_EXE_crumble")
        ))
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    for n in names(&dir.path().join("out")) {
        let mode = std::fs::metadata(dir.path().join("out").join(&n))
            .unwrap()
            .permissions()
            .mode()
            & 0o777;
        assert_eq!(mode, 0o640, "{n}: {mode:o}");
    }
}
