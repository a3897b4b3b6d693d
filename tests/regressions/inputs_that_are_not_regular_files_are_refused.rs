//! An input (a scene, a packing file, a sweep file) that is not a regular file — a FIFO,
//! a device, a directory — is refused at once with exit 1 naming the path and what it is;
//! nothing is written. A FIFO named as a packing hung `crumble check` forever (the open
//! blocks until a writer comes), and a device such as `/dev/zero` is read without end.

use crate::support::*;
use std::path::Path;
use std::process::Output;
use std::time::Duration;

/// Run the binary, killed if it takes longer than `limit` (the test then fails: a hang).
fn run_within(args: &[&str], cwd: &Path, limit: Duration) -> Output {
    run_bounded(args, cwd, limit).unwrap_or_else(|e| panic!("{e} on its input"))
}

fn mkfifo(p: &Path) {
    let ok = std::process::Command::new("mkfifo")
        .arg(p)
        .status()
        .expect("mkfifo runs")
        .success();
    assert!(ok, "mkfifo {}", p.display());
}

const LIMIT: Duration = Duration::from_secs(20);

#[test]
fn a_fifo_named_as_the_packing_is_refused_without_waiting_for_a_writer() {
    let dir = tempfile::tempdir().unwrap();
    mkfifo(&dir.path().join("p.csv"));
    write(
        dir.path(),
        "s.ron",
        "OffLattice(width: 20.0, mesh: 10.0, generations: 1, initial: File(\"p.csv\"))",
    );
    for args in [
        &["check", "s.ron"][..],
        &["run", "s.ron", "--out", "out", "--quiet"],
    ] {
        let o = run_within(args, dir.path(), LIMIT);
        assert_named_error(
            &o,
            "p.csv: packing file is a FIFO (named pipe): crumble reads inputs only from regular files",
        );
    }
    assert!(!dir.path().join("out").exists());
}

#[test]
fn a_device_or_a_fifo_as_the_scene_or_sweep_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    mkfifo(&dir.path().join("scene.ron"));
    let o = run_within(&["check", "scene.ron"], dir.path(), LIMIT);
    assert_named_error(&o, "scene.ron: scene file is a FIFO (named pipe)");
    let o = run_within(&["check", "/dev/zero"], dir.path(), LIMIT);
    assert_named_error(&o, "/dev/zero: scene file is a character device");
    let o = run_within(&["sweep", "/dev/zero", "--out", "sw"], dir.path(), LIMIT);
    assert_named_error(&o, "/dev/zero: sweep file is a character device");
    assert!(!dir.path().join("sw").exists());
}

#[test]
fn a_directory_as_the_packing_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("p.csv")).unwrap();
    write(
        dir.path(),
        "s.ron",
        "OffLattice(width: 20.0, mesh: 10.0, generations: 1, initial: File(\"p.csv\"))",
    );
    let o = run_within(&["check", "s.ron"], dir.path(), LIMIT);
    assert_named_error(&o, "p.csv: packing file is a directory");
}

#[test]
fn a_fifo_in_place_of_a_run_snapshot_is_refused_by_structure() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "s.ron",
        "OffLattice(discs: 200, width: 20.0, mesh: 10.0, generations: 1)",
    );
    let o = run(&["run", "s.ron", "--out", "r", "--quiet"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let snap = dir.path().join("r/packing_0001.csv");
    std::fs::remove_file(&snap).unwrap();
    mkfifo(&snap);
    let o = run_within(&["structure", "r"], dir.path(), LIMIT);
    assert_named_error(&o, "packing_0001.csv: snapshot is a FIFO (named pipe)");
}

/// A run directory's own files are inputs when crumble reads them back: a FIFO in place of
/// `summary.json`, `scene.ron` or (of an unfinished run) `checkpoint.bin` is refused at
/// once naming the file, never waited on.
#[test]
fn a_fifo_in_place_of_a_run_directorys_own_file_is_refused_naming_it() {
    for (file, args) in [
        ("summary.json", &["structure", "r"][..]),
        ("scene.ron", &["report-run", "r"][..]),
        ("checkpoint.bin", &["run", "--resume", "r", "--quiet"][..]),
    ] {
        let dir = tempfile::tempdir().unwrap();
        write(
            dir.path(),
            "s.ron",
            "OffLattice(discs: 200, width: 20.0, mesh: 10.0, generations: 1)",
        );
        let o = run(&["run", "s.ron", "--out", "r", "--quiet"], dir.path());
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let p = dir.path().join("r").join(file);
        let _ = std::fs::remove_file(&p);
        if file == "checkpoint.bin" {
            // An unfinished run: the resume reads its checkpoint.
            std::fs::remove_file(dir.path().join("r/summary.json")).unwrap();
        }
        mkfifo(&p);
        let o = run_within(args, dir.path(), LIMIT);
        assert_named_error(&o, &format!("{file}: is a FIFO (named pipe)"));
    }
}
