//! An out-of-range `seeds` of a sweep file (`Count(-3)`) names the field with its allowed
//! range, through the CLI and the library.
//!
//! Pins: a sweep file's `seeds: Count(-3)` gave RON's "Integer is out of bounds" without
//! naming the field (the scene's parser named it, the sweep's did not, and neither looked
//! inside a variant such as `Count(..)`).

use crate::support::*;
use crumble::studies::reproduce::sweep::SweepFile;

const BASE: &str =
    "base: OffLattice(discs: 20, width: 20.0, mesh: 10.0, generations: 1), meshes: [5.0]";

#[test]
fn negative_seed_count_names_seeds_and_its_range() {
    for (seeds, gens, want) in [
        (
            "Count(-3)",
            "Fixed(2)",
            "field `seeds` (allowed Count(n) with 1 <= n",
        ),
        ("List([1, -2])", "Fixed(2)", "field `seeds` (allowed"),
        (
            "Count(1)",
            "Fixed(-1)",
            "field `generations` (allowed 0 ..=",
        ),
    ] {
        let text = format!("Sweep({BASE}, seeds: {seeds}, generations: {gens})");
        let e = SweepFile::from_ron(&text).unwrap_err().to_string();
        assert!(
            e.contains("Integer is out of bounds") && e.contains(want),
            "{e}"
        );
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "w.ron", &text);
        let o = run(&["sweep", "w.ron", "--out", "out", "--quiet"], dir.path());
        assert_named_error(&o, want);
        assert!(!dir.path().join("out").exists());
    }
}
