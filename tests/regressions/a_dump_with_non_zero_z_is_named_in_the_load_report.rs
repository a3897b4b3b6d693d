//! A LAMMPS dump with non-zero z (a 3D pour) is projected onto the x–y plane and the load
//! report says so, naming the largest |z| and its line; a 2D dump (z = 0) gets no such note
//! (its report is unchanged).
//!
//! Pins: a LAMMPS dump with non-zero z (a 3D pour) was projected onto the x–y plane without
//! a word.

use crate::support::*;

const HEAD: &str = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp fm pp\n0 20\n0 20\n-1 1\nITEM: ATOMS id type x y z radius\n";

fn check_output(atoms: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "p.dump", &format!("{HEAD}{atoms}"));
    write(
        dir.path(),
        "s.ron",
        "OffLattice(width: 20.0, mesh: 10.0, generations: 1, initial: Import(path: \"p.dump\"))",
    );
    let o = run(&["check", "s.ron"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    format!("{}{}", String::from_utf8_lossy(&o.stdout), stderr(&o))
}

#[test]
fn non_zero_z_is_named_in_the_load_report() {
    let out = check_output("1 1 5 1 0.7 1\n2 1 12 1 -3 1\n");
    assert!(
        out.contains("note: column z is not 0: the discs are projected onto the x–y plane (z dropped); the largest |z| is 3 (line 11)"),
        "{out}"
    );
    let out = check_output("1 1 5 1 0 1\n2 1 12 1 0 1\n");
    assert!(!out.contains("projected"), "{out}");
}
