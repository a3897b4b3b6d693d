//! An argument that is not UTF-8 (a file name, a `--set` value) is refused with exit 1
//! naming it, never a panic: `--out` given a non-UTF-8 name panicked in the lock file's
//! record of the command line, and a non-UTF-8 `--set` was clap's usage error (exit 2).

use crate::support::*;
use std::ffi::OsStr;
use std::os::unix::ffi::OsStrExt;
use std::process::Stdio;

#[test]
fn a_non_utf8_out_or_set_is_refused_with_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "s.ron",
        "OffLattice(discs: 20, width: 20.0, mesh: 10.0, generations: 0)",
    );
    let bad_out = OsStr::from_bytes(b"out\xff");
    let bad_set = OsStr::from_bytes(b"discs=\xfe");
    for (args, k, shown) in [
        (
            vec![
                OsStr::new("run"),
                OsStr::new("s.ron"),
                OsStr::new("--out"),
                bad_out,
            ],
            4,
            "out\u{fffd}",
        ),
        (
            vec![
                OsStr::new("check"),
                OsStr::new("s.ron"),
                OsStr::new("--set"),
                bad_set,
            ],
            4,
            "discs=\u{fffd}",
        ),
    ] {
        let o = crumble()
            .args(&args)
            .current_dir(dir.path())
            .stdin(Stdio::null())
            .output()
            .unwrap();
        assert_named_error(
            &o,
            &format!("crumble: argument {k} (`{shown}`) is not UTF-8: crumble takes UTF-8 arguments only"),
        );
    }
    // Nothing was written: only the scene is there.
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1);
}
