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

#[test]
fn a_beside_reading_must_be_a_name_and_an_analysis() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("sweep")).unwrap();
    let o = run(&["analyse", "sweep", "--beside", "results"], dir.path());
    assert_named_error(&o, "--beside \"results\": expected NAME=DIR");
    let o = run(
        &["analyse", "sweep", "--beside", "Random=nowhere"],
        dir.path(),
    );
    assert_named_error(&o, "--beside Random: nowhere: it does not exist");
    // Nothing was written for the refused command.
    assert!(std::fs::read_dir(dir.path().join("sweep"))
        .unwrap()
        .next()
        .is_none());
}
