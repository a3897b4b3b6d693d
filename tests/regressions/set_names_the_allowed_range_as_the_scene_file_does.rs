//! An integer out of its type's range given with `--set` names the field and its allowed
//! range, exactly as the same value in the scene file does (`--set discs=-5` said only
//! RON's "Integer is out of bounds"), also for a field inside the value
//! (`settling=Dynamics(max_steps: -1)`); exit 1, nothing written.

use crate::support::*;

const SCENE: &str = "OffLattice(discs: 50, width: 20.0, mesh: 10.0, generations: 1)";

/// The part of the error after RON's words: `field `F` (allowed ..)`.
fn field_and_range(e: &str) -> String {
    let at = e
        .find("field `")
        .unwrap_or_else(|| panic!("no field named: {e}"));
    e[at..].trim().to_string()
}

#[test]
fn a_negative_disc_count_names_the_same_range_from_set_and_from_the_file() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SCENE);
    write(
        dir.path(),
        "neg.ron",
        &SCENE.replace("discs: 50", "discs: -5"),
    );
    let from_set = run(&["check", "s.ron", "--set", "discs=-5"], dir.path());
    assert_named_error(
        &from_set,
        "override `discs=-5`: 1:3: Integer is out of bounds: field `discs` (allowed 1 ..= 50000000)",
    );
    let from_file = run(&["check", "neg.ron"], dir.path());
    assert_named_error(&from_file, "field `discs` (allowed 1 ..= 50000000)");
    assert_eq!(
        field_and_range(&stderr(&from_set)),
        field_and_range(&stderr(&from_file))
    );
    let o = run(
        &[
            "run", "s.ron", "--set", "discs=-5", "--out", "out", "--quiet",
        ],
        dir.path(),
    );
    assert_named_error(&o, "field `discs` (allowed 1 ..= 50000000)");
    assert!(!dir.path().join("out").exists());
}

#[test]
fn other_integers_name_their_field_and_range() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SCENE);
    for (set, want) in [
        (
            "seed=-1",
            "field `seed` (allowed 0 ..= 18446744073709551615)",
        ),
        (
            "generations=-1",
            "field `generations` (allowed 0 ..= 4294967295)",
        ),
        (
            "max_pivot_steps=-3",
            "field `max_pivot_steps` (allowed 1 ..= 4294967295)",
        ),
        (
            "settling=Dynamics(max_steps: -1)",
            "field `max_steps` (allowed 1 ..= 4294967295)",
        ),
    ] {
        let o = run(&["check", "s.ron", "--set", set], dir.path());
        assert_named_error(&o, want);
    }
}
