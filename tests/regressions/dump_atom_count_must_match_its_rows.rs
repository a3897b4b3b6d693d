//! A LAMMPS dump whose `ITEM: NUMBER OF ATOMS` disagrees with the atom lines that follow
//! `ITEM: ATOMS` is refused (exit 1, the file, the line, both counts), by `check` as by
//! `run`, and nothing is written: a dump cut short or two dumps concatenated is a wrong
//! input, and reading the declared count would drop discs (or read the next snapshot's
//! header as atoms) without a word.

use crate::support::*;

const HEAD: &str = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp fm pp\n0 20\n0 20\n-1 1\nITEM: ATOMS id type x y z radius\n";
const ROW1: &str = "1 1 2 1 0 1\n";
const ROW2: &str = "2 1 5 1 0 1\n";
const ROW3: &str = "3 1 8 1 0 1\n";
const ROW4: &str = "4 1 11 1 0 1\n";

fn refused(dump: &str, want: &str) {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "p.dump", dump);
    write(
        dir.path(),
        "s.ron",
        "OffLattice(width: 20.0, mesh: 10.0, generations: 1, initial: Import(path: \"p.dump\"))",
    );
    for args in [
        &["check", "s.ron"][..],
        &["run", "s.ron", "--out", "out", "--quiet"],
    ] {
        let o = run(args, dir.path());
        assert_named_error(&o, want);
    }
    assert!(!dir.path().join("out").exists());
}

#[test]
fn more_rows_than_declared_are_refused_naming_both_counts() {
    refused(
        &format!("{HEAD}{ROW1}{ROW2}{ROW3}{ROW4}"),
        "p.dump:9: timestep 0: `ITEM: NUMBER OF ATOMS` (line 4) declares 3 atoms, but 4 atom lines follow `ITEM: ATOMS` (lines 10..=13)",
    );
}

#[test]
fn fewer_rows_than_declared_are_refused_before_the_next_snapshot() {
    // The first snapshot is cut short; the second is whole.
    let second = HEAD.replace("TIMESTEP\n0", "TIMESTEP\n100");
    refused(
        &format!("{HEAD}{ROW1}{ROW2}{second}{ROW1}{ROW2}{ROW3}"),
        "p.dump:9: timestep 0: `ITEM: NUMBER OF ATOMS` (line 4) declares 3 atoms, but 2 atom lines follow `ITEM: ATOMS` (lines 10..=11)",
    );
}

#[test]
fn a_dump_whose_rows_match_loads_every_disc() {
    let dir = tempfile::tempdir().unwrap();
    // A trailing blank line is not a row.
    write(dir.path(), "p.dump", &format!("{HEAD}{ROW1}{ROW2}{ROW3}\n"));
    write(
        dir.path(),
        "s.ron",
        "OffLattice(width: 20.0, mesh: 10.0, generations: 1, initial: Import(path: \"p.dump\"))",
    );
    let o = run(&["check", "s.ron"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("read 3 discs"), "{out}");
}
