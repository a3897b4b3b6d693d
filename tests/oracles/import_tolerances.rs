//! The contact tolerances of an imported packing, just below and just above each: an
//! overlap below `overlap_tolerance` loads (an inherited overlap), above it is an error
//! naming the pair; a gap below `bond_gap` bonds the pair in the first cut, above it does
//! not; a disc below the floor by less than the tolerance loads as touching it, by more
//! is an error, and after the first cycle it rests on the floor. The cut is checked by
//! counting fragments of hand-placed pairs (each in its own mesh cell), not by reading
//! the bond list.

use crumble::core::tolerances::CONTACT_TOL;
use crumble::io::output::Progress;
use crumble::offlattice::cycles::Simulation;
use crumble::scene::{OffLatticeScene, Scene};

fn scene(rows: &[(f64, f64, f64)], tol: f64, gap: f64) -> (tempfile::TempDir, OffLatticeScene) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.csv");
    let text: String = rows
        .iter()
        .map(|(x, y, r)| format!("{x:?},{y:?},{r:?}\n"))
        .collect();
    std::fs::write(&p, text).unwrap();
    let ron = format!(
        "OffLattice(width: 40.0, mesh: 10.0, generations: 3, seed: 1, initial: Import(path: {:?}, \
         scale: Factor(1.0), floor: Offset(0.0), overlap_tolerance: {tol:?}, bond_gap: {gap:?}))",
        p.to_str().unwrap()
    );
    let Scene::OffLattice(s) = Scene::from_ron(&ron).unwrap() else {
        panic!()
    };
    (dir, s)
}

/// Two equal discs on the floor, centres 2 + gap apart, at x = 3 (cell [0, 10)).
fn pair(gap: f64) -> [(f64, f64, f64); 2] {
    [(3.0, 1.0, 1.0), (5.0 + gap, 1.0, 1.0)]
}

#[test]
fn overlaps_just_below_the_tolerance_load_and_just_above_fail_naming_the_pair() {
    let tol = 0.2;
    let (_d, s) = scene(&pair(-tol * (1.0 - 1e-6)), tol, 1e-6);
    let l = s.imported_packing().unwrap().unwrap();
    assert_eq!(l.inherited.len(), 1);
    assert!((l.inherited[0].2 - tol * (1.0 - 1e-6)).abs() < 1e-12);
    let (_d, s) = scene(&pair(-tol * (1.0 + 1e-6)), tol, 1e-6);
    let e = s.imported_packing().unwrap_err().to_string();
    assert!(
        e.contains("initial[1]") && e.contains("overlaps initial[0] by 2.0000"),
        "{e}"
    );
    assert!(e.contains("overlap_tolerance (0.2)"), "{e}");
}

fn first_cut_fragments(s: &OffLatticeScene) -> usize {
    let mut progress = Progress::new("test", 0, "discs", true);
    let (mut sim, _) = Simulation::new(s, &mut progress).unwrap();
    sim.generation(1).0.fragments
}

#[test]
fn gaps_just_below_the_bond_gap_bond_and_just_above_do_not() {
    let g = 1e-3;
    // Pair A in cell [0, 10) with a gap just below g, pair B in [20, 30) just above.
    let mut rows = pair(g * (1.0 - 1e-6)).to_vec();
    rows.extend(
        pair(g * (1.0 + 1e-6))
            .iter()
            .map(|&(x, y, r)| (x + 20.0, y, r)),
    );
    let (_d, s) = scene(&rows, 0.25, g);
    // A is one fragment, B two.
    assert_eq!(first_cut_fragments(&s), 3);
    // With a smaller bond gap both pairs fall apart; with a larger one both hold.
    let (_d, s) = scene(&rows, 0.25, g * 0.5);
    assert_eq!(first_cut_fragments(&s), 4);
    let (_d, s) = scene(&rows, 0.25, g * 2.0);
    assert_eq!(first_cut_fragments(&s), 2);
}

#[test]
fn a_disc_below_the_floor_within_the_tolerance_loads_as_touching_it_and_then_rests_on_it() {
    let tol = 0.25;
    let rows = [(3.0, 1.0 - 0.24, 1.0), (15.0, 1.0, 1.0), (25.0, 3.0, 1.0)];
    let (_d, s) = scene(&rows, tol, 1e-6);
    let l = s.imported_packing().unwrap().unwrap();
    assert_eq!(l.below_floor.len(), 1);
    assert_eq!(l.below_floor[0].0, 0);
    assert!((l.below_floor[0].1 - 0.24).abs() < 1e-12);
    // Accepted where it is (not lifted), and counted as a floor contact in the report.
    assert_eq!(l.discs[0], rows[0]);
    let report = crumble::offlattice::model::import_report::LoadReport::of(&l);
    assert_eq!(report.floor_contacts, 2, "{report}");
    assert_eq!(report.below_floor, 1);
    // After one cycle every disc is at or above the floor.
    let mut progress = Progress::new("test", 0, "discs", true);
    let (mut sim, _) = Simulation::new(&s, &mut progress).unwrap();
    sim.generation(1);
    for d in sim.deposit.discs() {
        assert!(d.y >= d.r - CONTACT_TOL, "{d:?} below the floor");
    }
    // 0.26 below is an error naming the disc.
    let rows = [(3.0, 1.0 - 0.26, 1.0)];
    let (_d, s) = scene(&rows, tol, 1e-6);
    let e = s.imported_packing().unwrap_err().to_string();
    assert!(
        e.contains("initial[0].y") && e.contains("below the floor"),
        "{e}"
    );
}
