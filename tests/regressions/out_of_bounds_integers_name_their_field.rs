//! An out-of-range integer names its field with its allowed range, a BOM is accepted,
//! `--threads 0` is an error.
//!
//! Pins: out-of-range integers (negative `discs`, `seed` 10^23) gave RON's "Integer is out
//! of bounds" without naming the field; a scene or packing file with a UTF-8 byte order
//! mark was rejected; `--threads 0` silently meant 1.

use crate::support;
use crumble::scene::Scene;
use support::*;

#[test]
fn out_of_bounds_integers_name_their_field() {
    let cases = [
        ("OffLattice(discs: -5, width: 20.0, mesh: 10.0, generations: 1)", "field `discs`"),
        (
            "OffLattice(discs: 5, width: 20.0, mesh: 10.0, generations: 1, seed: 100000000000000000000000)",
            "field `seed`",
        ),
        (
            "OffLattice(discs: 5, width: 20.0, mesh: 10.0,\n  generations: -1)",
            "field `generations`",
        ),
        (
            "Lattice(particles: 10, width: 4294967296, mesh: 8, generations: 1)",
            "field `width`",
        ),
        (
            "OffLattice(discs: 5, width: 20.0, mesh: 10.0, generations: 2, output: (snapshots: [1, -2]))",
            "field `snapshots`",
        ),
    ];
    for (text, want) in cases {
        let e = Scene::from_ron(text).unwrap_err().to_string();
        assert!(e.contains(want) && e.contains("allowed"), "{text}: {e}");
    }
}

#[test]
fn a_byte_order_mark_is_accepted_in_scenes_and_packing_files() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "p.csv", "\u{feff}x,y,r\n5,1,1\n15,1,1\n");
    write(
        dir.path(),
        "s.ron",
        "\u{feff}OffLattice(width: 20.0, mesh: 10.0, generations: 1, radius: Fixed(1.0), initial: File(\"p.csv\"))",
    );
    let s = Scene::load(&dir.path().join("s.ron")).unwrap();
    let Scene::OffLattice(o) = s else { panic!() };
    assert_eq!(o.given_discs().unwrap().unwrap().len(), 2);
}

#[test]
fn threads_0_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let o = run(&["run", "--threads", "0", "--out", "x"], dir.path());
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("--threads") && e.contains("0 is not in 1..="),
        "{e}"
    );
    assert!(!dir.path().join("x").exists());
}
