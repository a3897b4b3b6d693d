//! A packing snapshot (CSV, formatted in blocks on the pool's threads) and its picture
//! (drawn beside it) are the same bytes on one thread as on three, for a packing of
//! several blocks (70,000 discs: three blocks of 2^15 rows). The one-thread run is the
//! reference: its blocks are formatted one after the other.

use crate::support::run;

#[test]
fn a_snapshot_of_several_blocks_is_the_same_on_one_and_three_threads() {
    let dir = tempfile::tempdir().unwrap();
    let set = [
        "--set",
        "discs=70000",
        "--set",
        "width=700.0",
        "--set",
        "mesh=20.0",
        "--set",
        "generations=0",
    ];
    for (threads, out) in [("1", "one"), ("3", "three")] {
        let mut args = vec!["run", "--quiet", "--threads", threads, "--out", out];
        args.extend(set);
        let o = run(&args, dir.path());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    for f in ["packing_0000.csv", "packing_0000.png"] {
        let a = std::fs::read(dir.path().join("one").join(f)).unwrap();
        let b = std::fs::read(dir.path().join("three").join(f)).unwrap();
        assert!(a == b, "{f} differs between one and three threads");
    }
    let csv = std::fs::read_to_string(dir.path().join("one/packing_0000.csv")).unwrap();
    // Every disc once, in order: the header and 70,000 rows.
    assert_eq!(csv.lines().count(), 70_001);
}
