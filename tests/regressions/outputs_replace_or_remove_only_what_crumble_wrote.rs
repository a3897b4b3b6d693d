//! Every output folder carries a manifest of what crumble wrote there
//! (`src/io/ownership.rs`); an output holding anything else is refused naming it (exit 1)
//! unless `--force`, which writes beside the foreign files and never replaces or removes
//! them; an input is never replaced; no symbolic link is followed; a single-file `--out`
//! never replaces a file of a run directory.
//!
//! Pins: output commands deleted or overwrote files crumble did not write, with no
//! `--force`: `crumble analyse SWEEP --out proj` replaced the user's `proj/tables/` (their
//! `mine.csv` gone) and `proj/REPORT.md`, exit 0; a run whose `initial: File(...)` packing
//! lay in `--out` overwrote its input with a snapshot; `--force` decided what to remove by
//! file names; a lock file planted as a symbolic link had the lock's record written through
//! it into the file it pointed to.

use crate::support::*;
use std::path::Path;

const SWEEP: &str = "Sweep(base: Lattice(particles: 4096, width: 64, mesh: 8, generations: 1), \
    meshes: [8.0], seeds: Count(2), generations: Fixed(4))";
const A: &str = "OffLattice(discs: 300, width: 40.0, mesh: 10.0, generations: 4, seed: 1, output: (snapshots: [2, 3], pictures: false))";
const B: &str = "OffLattice(discs: 300, width: 40.0, mesh: 10.0, generations: 1, seed: 2, output: (snapshots: []))";

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn ok(o: &std::process::Output) {
    assert!(o.status.success(), "{}", stderr(o));
}

fn sweep_into(dir: &Path, out: &str) {
    write(dir, "s.ron", SWEEP);
    ok(&run(
        &["sweep", "s.ron", "--out", out, "--jobs", "1", "--quiet"],
        dir,
    ));
}

#[test]
fn analyse_refuses_an_out_holding_the_users_files_and_force_keeps_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep_into(d, "sw");
    // The user's project folder: their own table and report.
    std::fs::create_dir_all(d.join("proj/tables")).unwrap();
    write(&d.join("proj/tables"), "mine.csv", "a,b\n1,2\n");
    write(&d.join("proj"), "REPORT.md", "# My own report\n");
    for force in [false, true] {
        let mut args = vec!["analyse", "sw", "--out", "proj"];
        if force {
            // REPORT.md is the name of crumble's report: never replaced, even so.
            args.push("--force");
        }
        let o = run(&args, d);
        assert_named_error(&o, "proj/REPORT.md");
        assert_named_error(&o, "was not written by crumble");
        assert_eq!(read(&d.join("proj/tables/mine.csv")), b"a,b\n1,2\n");
        assert_eq!(read(&d.join("proj/REPORT.md")), b"# My own report\n");
        assert!(!d.join("proj/analysis.json").exists());
    }
    // Crumble's own earlier analysis, the user's files added into it and beside it.
    ok(&run(&["analyse", "sw", "--out", "proj2"], d));
    write(&d.join("proj2/tables"), "mine.csv", "a,b\n1,2\n");
    write(&d.join("proj2"), "notes.md", "my notes\n");
    let o = run(&["analyse", "sw", "--out", "proj2"], d);
    assert_named_error(&o, "mine.csv");
    assert_named_error(&o, "--force");
    assert_eq!(read(&d.join("proj2/tables/mine.csv")), b"a,b\n1,2\n");
    // --force: crumble's outputs written, the user's files there byte-identical.
    std::fs::remove_file(d.join("proj2/analysis.json")).unwrap();
    let o = run(&["analyse", "sw", "--out", "proj2", "--force"], d);
    ok(&o);
    assert_eq!(read(&d.join("proj2/tables/mine.csv")), b"a,b\n1,2\n");
    assert_eq!(read(&d.join("proj2/notes.md")), b"my notes\n");
    assert!(d.join("proj2/analysis.json").is_file());
    assert!(d.join("proj2/REPORT.md").is_file());
    let tables = names(&d.join("proj2/tables"));
    assert!(
        tables.iter().filter(|n| n.ends_with(".csv")).count() > 1,
        "{tables:?}"
    );
}

#[test]
fn a_run_never_overwrites_its_input_packing_in_out() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "a.ron", A);
    ok(&run(&["run", "a.ron", "--out", "prev", "--quiet"], d));
    // The packing of generation 3, as a user keeps it in a folder of their own.
    std::fs::create_dir(d.join("data")).unwrap();
    std::fs::copy(
        d.join("prev/packing_0003.csv"),
        d.join("data/packing_0003.csv"),
    )
    .unwrap();
    let input = read(&d.join("data/packing_0003.csv"));
    let from = |p: &str| {
        format!(
            "OffLattice(initial: File(\"{p}\"), width: 40.0, mesh: 10.0, generations: 4, seed: 2, output: (snapshots: [3]))"
        )
    };
    write(d, "b.ron", &from("data/packing_0003.csv"));
    for force in [false, true] {
        let mut args = vec!["run", "b.ron", "--out", "data", "--quiet"];
        if force {
            args.push("--force");
        }
        let o = run(&args, d);
        assert_named_error(&o, "data/packing_0003.csv");
        assert_eq!(read(&d.join("data/packing_0003.csv")), input);
    }
    // Crumble's own snapshot as the input of a run into its own directory: an input is
    // never replaced, whatever the flags.
    write(d, "c.ron", &from("prev/packing_0003.csv"));
    let before = read(&d.join("prev/packing_0003.csv"));
    for force in [false, true] {
        let mut args = vec!["run", "c.ron", "--out", "prev", "--quiet"];
        if force {
            args.push("--force");
        }
        let o = run(&args, d);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert_eq!(read(&d.join("prev/packing_0003.csv")), before);
    }
}

#[cfg(unix)]
#[test]
fn a_symlink_planted_in_an_output_directory_is_never_followed() {
    use std::os::unix::fs::symlink;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "a.ron", A);
    write(d, "victim.txt", "precious\n");
    // The lock file, a link to the user's file.
    std::fs::create_dir(d.join("out")).unwrap();
    symlink(d.join("victim.txt"), d.join("out/.crumble.lock")).unwrap();
    for force in [false, true] {
        let mut args = vec!["run", "a.ron", "--out", "out", "--quiet"];
        if force {
            args.push("--force");
        }
        let o = run(&args, d);
        assert_named_error(&o, "symbolic link");
        assert_eq!(read(&d.join("victim.txt")), b"precious\n");
    }
    // A run's table, and the manifest itself, replaced by links.
    ok(&run(&["run", "a.ron", "--out", "run", "--quiet"], d));
    std::fs::remove_file(d.join("run/generations.csv")).unwrap();
    symlink(d.join("victim.txt"), d.join("run/generations.csv")).unwrap();
    for force in [false, true] {
        let mut args = vec!["run", "a.ron", "--out", "run", "--quiet"];
        if force {
            args.push("--force");
        }
        let o = run(&args, d);
        assert_named_error(&o, "run/generations.csv");
        assert_eq!(read(&d.join("victim.txt")), b"precious\n");
        assert!(std::fs::symlink_metadata(d.join("run/generations.csv"))
            .unwrap()
            .file_type()
            .is_symlink());
    }
    // The manifest itself replaced by a link to the user's file.
    std::fs::remove_file(d.join("run/generations.csv")).unwrap();
    std::fs::remove_file(d.join("run/.crumble-manifest.json")).unwrap();
    symlink(d.join("victim.txt"), d.join("run/.crumble-manifest.json")).unwrap();
    for force in [false, true] {
        let mut args = vec!["run", "a.ron", "--out", "run", "--quiet"];
        if force {
            args.push("--force");
        }
        let o = run(&args, d);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert_eq!(read(&d.join("victim.txt")), b"precious\n");
    }
    // An analysis' folder replaced by a link to the user's folder.
    sweep_into(d, "sw");
    ok(&run(&["analyse", "sw"], d));
    std::fs::create_dir(d.join("mine")).unwrap();
    write(&d.join("mine"), "data.csv", "1\n");
    std::fs::remove_dir_all(d.join("sw/tables")).unwrap();
    symlink(d.join("mine"), d.join("sw/tables")).unwrap();
    for force in [false, true] {
        let mut args = vec!["analyse", "sw"];
        if force {
            args.push("--force");
        }
        let o = run(&args, d);
        assert_named_error(&o, "sw/tables");
        assert_eq!(names(&d.join("mine")), vec!["data.csv".to_string()]);
        assert_eq!(read(&d.join("mine/data.csv")), b"1\n");
    }
}

#[test]
fn force_on_a_run_directory_keeps_the_files_crumble_did_not_write() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "a.ron", A);
    write(d, "b.ron", B);
    ok(&run(&["run", "a.ron", "--out", "out", "--quiet"], d));
    // The user's notes and their own picture of snapshot 2 (the run drew none), named as
    // a picture crumble would write.
    write(&d.join("out"), "notes.txt", "mine\n");
    write(&d.join("out"), "packing_0002.png", "my rendering\n");
    // Even a rerun of the same scene is refused, naming the first of them.
    let o = run(&["run", "a.ron", "--out", "out", "--quiet"], d);
    assert_named_error(&o, "notes.txt");
    assert_named_error(&o, "--force");
    // --force replaces the other run: its files go, the user's stay.
    let o = run(&["run", "b.ron", "--out", "out", "--quiet", "--force"], d);
    ok(&o);
    assert_eq!(read(&d.join("out/notes.txt")), b"mine\n");
    assert_eq!(read(&d.join("out/packing_0002.png")), b"my rendering\n");
    let after = names(&d.join("out"));
    for gone in ["packing_0002.csv", "packing_0003.csv", "packing_0004.csv"] {
        assert!(!after.contains(&gone.to_string()), "{after:?}");
    }
    assert!(after.contains(&"packing_0001.csv".to_string()), "{after:?}");
}

#[test]
fn reruns_into_crumbles_own_outputs_still_work() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "a.ron", A);
    ok(&run(&["run", "a.ron", "--out", "out", "--quiet"], d));
    let first = comparable(&d.join("out/generations.csv"));
    ok(&run(&["run", "a.ron", "--out", "out", "--quiet"], d));
    assert_eq!(comparable(&d.join("out/generations.csv")), first);
    let o = run(&["run", "--resume", "out"], d);
    ok(&o);
    assert!(stderr(&o).contains("nothing to resume"), "{}", stderr(&o));
    sweep_into(d, "sw");
    let o = run(&["sweep", "s.ron", "--out", "sw", "--jobs", "1"], d);
    ok(&o);
    assert!(
        stderr(&o).contains("0 runs done, 2 skipped"),
        "{}",
        stderr(&o)
    );
    // The sweep's own copy of its sweep file as the sweep file: an input, left as it is.
    let copy = read(&d.join("sw/lattice/sweep.ron"));
    let o = run(
        &[
            "sweep",
            "sw/lattice/sweep.ron",
            "--out",
            "sw",
            "--jobs",
            "1",
        ],
        d,
    );
    ok(&o);
    assert!(
        stderr(&o).contains("0 runs done, 2 skipped"),
        "{}",
        stderr(&o)
    );
    assert_eq!(read(&d.join("sw/lattice/sweep.ron")), copy);
    ok(&run(&["analyse", "sw"], d));
    let report = read(&d.join("sw/REPORT.md"));
    ok(&run(&["analyse", "sw"], d));
    assert!(d.join("sw/analysis.json").is_file());
    assert_eq!(
        String::from_utf8_lossy(&read(&d.join("sw/REPORT.md")))
            .lines()
            .count(),
        String::from_utf8_lossy(&report).lines().count()
    );
    // A single-file report written twice replaces its own first version.
    ok(&run(&["report-run", "out", "--out", "r.md"], d));
    ok(&run(&["report-run", "out", "--out", "r.md"], d));
}

#[test]
fn a_single_file_out_never_replaces_a_file_of_a_run_directory() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "a.ron", A);
    ok(&run(&["run", "a.ron", "--out", "out", "--quiet"], d));
    let summary = read(&d.join("out/summary.json"));
    for force in [false, true] {
        let mut args = vec!["report-run", "out", "--out", "out/summary.json"];
        if force {
            args.push("--force");
        }
        let o = run(&args, d);
        assert_named_error(&o, "out/summary.json");
        assert_eq!(read(&d.join("out/summary.json")), summary);
    }
    // A figure's --out named as a picture of the run (its .md beside it would be new).
    write(d, "b.ron", B);
    ok(&run(&["run", "b.ron", "--out", "pics", "--quiet"], d));
    let picture = read(&d.join("pics/packing_0001.png"));
    for force in [false, true] {
        let mut args = vec![
            "figure",
            "pics",
            "--generations",
            "1",
            "--out",
            "pics/packing_0001.png",
        ];
        if force {
            args.push("--force");
        }
        let o = run(&args, d);
        assert_named_error(&o, "pics/packing_0001.png");
        assert_eq!(read(&d.join("pics/packing_0001.png")), picture);
    }
    // A file crumble did not write: replaced only with --force.
    write(d, "mine.md", "my notes\n");
    let o = run(&["report-run", "out", "--out", "mine.md"], d);
    assert_named_error(&o, "mine.md");
    assert_named_error(&o, "--force");
    assert_eq!(read(&d.join("mine.md")), b"my notes\n");
    ok(&run(
        &["report-run", "out", "--out", "mine.md", "--force"],
        d,
    ));
    assert_ne!(read(&d.join("mine.md")), b"my notes\n");
}
