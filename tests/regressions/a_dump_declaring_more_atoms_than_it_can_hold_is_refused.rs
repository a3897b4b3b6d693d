//! A declared count is checked against what the file can hold (an atom line is at least
//! `MIN_BYTES_PER_ATOM_LINE` bytes) before anything is allocated, and refused with a named
//! error: the file and line, the field, the count, what the file can hold.
//!
//! Pins: a LAMMPS dump whose `ITEM: NUMBER OF ATOMS` said 10^12 made `crumble check` abort
//! (exit 134, "memory allocation of 8000000000000 bytes failed"): the reader reserved room
//! for the declared count before reading a line.

use crate::support::*;
use crumble::io::import::lammps::{max_atoms_in, MIN_BYTES_PER_ATOM_LINE};

const DUMP: &str = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1000000000000\nITEM: BOX BOUNDS pp fm pp\n0 20\n0 20\n-1 1\nITEM: ATOMS id type x y z radius\n1 1 1 1 0 1\n";

#[test]
fn declared_atom_count_beyond_the_file_size_is_refused_by_check_and_run() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "big.dump", DUMP);
    write(
        dir.path(),
        "s.ron",
        "OffLattice(width: 20.0, mesh: 10.0, generations: 1, initial: Import(path: \"big.dump\"))",
    );
    let most = max_atoms_in(DUMP.len());
    let want = format!(
        "big.dump:4: `ITEM: NUMBER OF ATOMS` declares 1000000000000 atoms; a file of {} bytes holds at most {most}",
        DUMP.len()
    );
    for args in [
        &["check", "s.ron"][..],
        &["run", "s.ron", "--out", "out", "--quiet"],
    ] {
        let o = run(args, dir.path());
        assert_named_error(&o, &want);
    }
    assert!(!dir.path().join("out").exists());
}

#[test]
fn the_bound_is_the_shortest_atom_line() {
    // `1 1 1\n` (x, y, radius of one character each) is the shortest atom line.
    assert_eq!("1 1 1\n".len(), MIN_BYTES_PER_ATOM_LINE);
    assert_eq!(max_atoms_in("1 1 1\n1 1 1".len()), 2);
}
