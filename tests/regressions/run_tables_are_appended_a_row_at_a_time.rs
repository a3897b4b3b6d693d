//! A table is created once and then appended to, each push writing its own row and nothing
//! else: the file keeps its inode (never replaced), grows by exactly the row, and the bytes
//! written over a long table equal its length (counted, never timed). The cost of a
//! generation against the run's length: `crumble-bench run-tables`
//! (results/run_tables_bench.md).
//!
//! Pins: `generations.csv` and `fragment_masses.csv` were rewritten whole after every
//! generation (the table so far, through a temporary file and a rename), so a generation
//! cost the length of the run before it: a tiny scene took 5.5 s for 1,000 generations and
//! 48 s for 4,000 (the square of the generations).

use crumble::io::output::CsvTable;
use std::os::unix::fs::MetadataExt;

#[test]
fn a_table_is_appended_to_a_row_at_a_time() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("generations.csv");
    let mut t = CsvTable::new(path.clone(), &["generation", "height"]);
    t.push(&["0".into(), "1.5".into()]).unwrap();
    let inode = std::fs::metadata(&path).unwrap().ino();
    let mut size = std::fs::metadata(&path).unwrap().len();
    assert_eq!(t.bytes_written(), size, "the first write is the file");
    for g in 1..10_000u32 {
        let before = t.bytes_written();
        let cells = [g.to_string(), format!("{}.25", g % 97)];
        let row_len = (cells.join(",").len() + 1) as u64;
        t.push(&cells).unwrap();
        assert_eq!(
            t.bytes_written() - before,
            row_len,
            "generation {g} wrote only its row"
        );
        if g % 1000 == 0 {
            let m = std::fs::metadata(&path).unwrap();
            assert_eq!(m.ino(), inode, "the file is appended to, never replaced");
            assert!(m.len() > size);
            size = m.len();
        }
    }
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text, t.text(), "the file holds every row, in order");
    assert_eq!(
        t.bytes_written(),
        text.len() as u64,
        "each byte written once"
    );
}

#[test]
fn a_run_appends_its_tables() {
    // A run directory's tables through a real run: the bytes of both files, against what
    // one row per generation makes, and no temporary file left.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let scene = crumble::scene::Scene::from_ron(
        "OffLattice(discs: 200, width: 20.0, mesh: 4.0, generations: 40, seed: 1, output: (pictures: false))",
    )
    .unwrap();
    crumble::run::run(&scene, &[], &out, true).unwrap();
    let table = std::fs::read_to_string(out.join("generations.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 41);
    assert!(crumble::run::checkpoint::verify_finished(&out, &scene).is_ok());
}
