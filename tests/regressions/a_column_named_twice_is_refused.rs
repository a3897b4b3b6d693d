//! A column named twice (or two names of one quantity, `r` and `radius`) is refused, naming
//! the column and both places.
//!
//! Pins: a CSV header `x,y,r,r` silently took the first `r` (and a dump's `ITEM: ATOMS`
//! naming a column twice its first).

use crate::support::*;

fn check(file: &str, text: &str, want: &str) {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), file, text);
    write(
        dir.path(),
        "s.ron",
        &format!("OffLattice(width: 20.0, mesh: 10.0, generations: 1, initial: Import(path: \"{file}\"))"),
    );
    assert_named_error(&run(&["check", "s.ron"], dir.path()), want);
}

#[test]
fn a_column_named_twice_is_refused() {
    check(
        "p.csv",
        "x,y,r,r\n5,1,1,2\n12,1,1,2\n",
        "p.csv:1: header `x,y,r,r` names column `r` twice (column 3 `r` and column 4 `r`)",
    );
    check(
        "p.csv",
        "x,y,R,radius\n5,1,1,2\n12,1,1,2\n",
        "names column `R` twice (column 3 `R` and column 4 `radius`)",
    );
    check(
        "p.dump",
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y x radius\n1 5 1 7 1\n",
        "`ITEM: ATOMS id x y x radius` names column `x` twice (columns 2 and 4)",
    );
}
