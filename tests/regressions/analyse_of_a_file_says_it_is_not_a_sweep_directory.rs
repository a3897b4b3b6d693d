//! `crumble analyse` of a file says the path is not a sweep directory, exit 1, and leaves
//! the file alone.
//!
//! Pins: `crumble analyse afile` (a file, not a directory) said `File exists (os error
//! 17)`.

use crate::support::*;

#[test]
fn a_file_is_not_a_sweep_directory() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "afile", "not a sweep");
    let o = run(&["analyse", "afile"], dir.path());
    assert_named_error(&o, "afile: not a sweep directory (a file)");
    assert_eq!(
        std::fs::read_to_string(dir.path().join("afile")).unwrap(),
        "not a sweep"
    );
    let o = run(&["analyse", "missing"], dir.path());
    assert_named_error(&o, "missing: not a sweep directory (it does not exist)");
}
