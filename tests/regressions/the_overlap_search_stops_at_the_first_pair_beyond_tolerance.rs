//! The search stops at the first pair beyond the overlap tolerance and names it, and the
//! pairs it examines are O(N) whatever the input (counted, never timed): until it stops, no
//! two discs in its grid overlap beyond the tolerance, so a neighbourhood holds a bounded
//! number of them. The same for discs listed in a scene (10^5 identical discs took 14 s to
//! find the pair that overlaps most).
//!
//! Pins: a dump of 20,000 identical atom lines took 12 s and 4.7 GB before one overlap was
//! reported, and 10^6 lines did not finish in 120 s: the overlap search collected every
//! overlapping pair (2·10^8 of them) before looking at the worst.

use crate::support::*;
use crumble::offlattice::model::overlaps::search_overlaps;

const N: usize = 100_000;

#[test]
fn duplicate_lines_are_refused_at_the_first_pair() {
    let dir = tempfile::tempdir().unwrap();
    let mut dump = format!(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{N}\nITEM: BOX BOUNDS pp fm pp\n0 20\n0 20\n-1 1\nITEM: ATOMS id type x y z radius\n"
    );
    for i in 0..N {
        dump.push_str(&format!("{} 1 5 1 0 1\n", i + 1));
    }
    write(dir.path(), "dup.dump", &dump);
    write(
        dir.path(),
        "s.ron",
        "OffLattice(width: 20.0, mesh: 10.0, generations: 1, initial: Import(path: \"dup.dump\"))",
    );
    let o = run(&["check", "s.ron"], dir.path());
    assert_named_error(
        &o,
        "`initial[1] (atom id 2)` = (5, 1, 1) is out of range: allowed overlaps up to overlap_tolerance (0.25); overlaps initial[0] (atom id 1) by 2e0",
    );
}

#[test]
fn duplicates_stop_the_search_at_once() {
    let discs = vec![(5.0, 1.0, 1.0); N];
    let s = search_overlaps(&discs, 20.0, 1.0, 1e-9, 0.25);
    assert_eq!(s.beyond, Some((1, 0, 2.0)));
    assert_eq!(s.pairs_examined, 1);
}

#[test]
fn pairs_examined_are_linear_in_the_discs() {
    // Every disc overlapping its six neighbours by 0.2 (within the tolerance 0.25): a
    // hexagonal packing pressed together, the densest a tolerated file can be.
    let (d, cols) = (1.8, 200usize);
    let width = d * cols as f64;
    let mut discs = Vec::new();
    let mut row = 0;
    while discs.len() < N {
        let y = 1.0 + row as f64 * d * 3f64.sqrt() / 2.0;
        let shift = if row % 2 == 1 { d / 2.0 } else { 0.0 };
        for c in 0..cols {
            discs.push((c as f64 * d + shift, y, 1.0));
        }
        row += 1;
    }
    let n = discs.len() as u64;
    let s = search_overlaps(&discs, width, 1.0, 1e-9, 0.25);
    assert_eq!(s.beyond, None);
    // Three pairs per disc (each against the earlier of its six neighbours) are found.
    assert!(
        s.pairs.len() as u64 >= 3 * n - 2 * cols as u64,
        "{}",
        s.pairs.len()
    );
    assert!(
        s.pairs_examined < 20 * n,
        "{} pairs examined for {n} discs",
        s.pairs_examined
    );
}

#[test]
fn listed_duplicates_are_refused_at_the_first_pair() {
    let dir = tempfile::tempdir().unwrap();
    let list = vec!["(5.0, 1.0, 1.0)"; N].join(", ");
    write(
        dir.path(),
        "s.ron",
        &format!("OffLattice(width: 20.0, mesh: 10.0, generations: 1, initial: Discs([{list}]))"),
    );
    let o = run(&["check", "s.ron"], dir.path());
    assert_named_error(
        &o,
        "`initial[1]` = (5, 1, 1) is out of range: allowed no overlap with other discs; overlaps initial[0] by 2e0",
    );
}
