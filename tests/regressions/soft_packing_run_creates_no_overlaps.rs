//! A run from a packing of a soft-contact DEM code keeps every disc and makes no overlap of
//! its own; the overlaps it inherits stay inside bodies. Checked on the shipped soft pour
//! (`scenes/import_lammps.ron`: 1,200 discs, 2,757 overlapping pairs up to 0.147 radii, 29
//! discs pressed into the floor) and on the shipped 12-digit CSV:
//! - every generation keeps every disc (count and the multiset of radii);
//! - overlaps between discs of different bodies (fragments of the last cycle), which only
//!   the settling could make, stay within `CONTACT_TOL`, by the engine's grid search and
//!   by an independent brute-force O(N²) search;
//! - overlaps inside a body are inherited: never larger than the largest of the file, and
//!   never more of them than the generation before (a pair the mesh separates settles
//!   apart and loses its overlap; none is made);
//! - after the first cycle no disc is below the floor;
//! - a pair the file declares in contact with a positive gap below `bond_gap` stays bonded
//!   through later cuts while the mesh leaves it in one portion (the gap, unique to the
//!   pair, is found again generation after generation).
//!
//! Pins: packings from soft-contact DEM codes were rejected at their first overlap, rounded
//! CSVs at their first rounding overlap, and nothing said which overlaps a run inherits and
//! which the settling makes.

use crate::support;

use crumble::core::tolerances::CONTACT_TOL;
use crumble::io::output::Progress;
use crumble::offlattice::cycles::Simulation;
use crumble::offlattice::model::deposit::Disc;
use crumble::offlattice::model::overlaps::overlaps_by_body;
use crumble::scene::{OffLatticeScene, Scene};
use std::path::Path;

fn load(rel: &str) -> OffLatticeScene {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
    match Scene::load(&p) {
        Ok(Scene::OffLattice(s)) => s,
        other => panic!("{rel}: {other:?}"),
    }
}

/// Brute force: the largest overlap between discs of different bodies, and inside bodies.
fn brute_by_body(discs: &[Disc], body: &[u32], width: f64) -> (f64, f64) {
    let (mut between, mut within) = (0.0f64, 0.0f64);
    for i in 0..discs.len() {
        for j in 0..i {
            let (a, b) = (discs[i], discs[j]);
            let dx = support::periodic_dx(a.x, b.x, width);
            let ov = a.r + b.r - dx.hypot(a.y - b.y);
            if body[i] == body[j] {
                within = within.max(ov);
            } else {
                between = between.max(ov);
            }
        }
    }
    (between, within)
}

fn sorted_radii(discs: &[Disc]) -> Vec<f64> {
    let mut r: Vec<f64> = discs.iter().map(|d| d.r).collect();
    r.sort_by(f64::total_cmp);
    r
}

fn run_and_check(rel: &str, generations: u32) -> Simulation {
    let mut scene = load(rel);
    scene.generations = generations;
    let mut progress = Progress::new("test", 0, "discs", true);
    let (mut sim, _) = Simulation::new(&scene, &mut progress).unwrap();
    let report = sim
        .load_report
        .clone()
        .expect("an imported packing has a load report");
    let w = sim.scene.width;
    let radii = sorted_radii(sim.deposit.discs());
    let largest = report.largest_overlaps.first().map_or(0.0, |o| o.overlap);
    let mut within_pairs = report.overlapping_pairs;
    for g in 1..=generations {
        sim.generation(g);
        let discs = sim.deposit.discs();
        assert_eq!(
            sorted_radii(discs),
            radii,
            "{rel}: generation {g} lost or changed discs"
        );
        let o = overlaps_by_body(discs, &sim.body, w, sim.rmax);
        assert!(
            o.between <= CONTACT_TOL,
            "{rel}: generation {g}: new overlap {:e}",
            o.between
        );
        assert!(
            o.within <= largest + 1e-12,
            "{rel}: generation {g}: inherited overlap grew to {}",
            o.within
        );
        assert!(
            o.within_pairs <= within_pairs,
            "{rel}: generation {g}: {} overlapping pairs inside bodies, {within_pairs} before",
            o.within_pairs
        );
        within_pairs = o.within_pairs;
        let (between, within) = brute_by_body(discs, &sim.body, w);
        assert!(
            between <= CONTACT_TOL,
            "{rel}: generation {g}: brute force finds a new overlap {between:e}"
        );
        assert!(
            (within.max(0.0) - o.within).abs() < 1e-12,
            "{rel}: grid {} vs brute {within}",
            o.within
        );
        for d in discs {
            assert!(
                d.y >= d.r - CONTACT_TOL,
                "{rel}: generation {g}: {d:?} below the floor"
            );
        }
    }
    sim
}

#[test]
fn run_from_the_soft_lammps_pour_creates_no_overlaps_and_keeps_every_disc() {
    let sim = run_and_check("scenes/import_lammps.ron", 6);
    // The inherited overlaps are still there in part (fragments carry them), so the test
    // saw them and told them apart from new ones.
    let o = overlaps_by_body(sim.deposit.discs(), &sim.body, sim.scene.width, sim.rmax);
    assert!(
        o.within_pairs > 0,
        "no inherited overlap left to tell apart"
    );
}

#[test]
fn run_from_the_rounded_csv_creates_no_overlaps_and_keeps_every_disc() {
    run_and_check("scenes/import_csv.ron", 3);
}

#[test]
fn a_near_contact_the_file_declares_stays_bonded_while_the_mesh_keeps_it_together() {
    // Ten pairs of discs on the floor with a gap of 4e-4 (below bond_gap 1e-3), each pair
    // inside one mesh cell, far apart from the others.
    let gap = 4e-4;
    let mut rows = Vec::new();
    for k in 0..10 {
        let x = 10.0 * k as f64 + 3.0;
        rows.push(format!("({x:?}, 1.0, 1.0)"));
        rows.push(format!("({:?}, 1.0, 1.0)", x + 2.0 + gap));
    }
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("pairs.csv");
    let csv: String = rows
        .iter()
        .map(|r| r.trim_matches(|c| c == '(' || c == ')').replace(' ', "") + "\n")
        .collect();
    std::fs::write(&p, csv).unwrap();
    let Scene::OffLattice(scene) = Scene::from_ron(&format!(
        "OffLattice(width: 100.0, mesh: 10.0, generations: 8, seed: 4, initial: Import(path: {:?}, \
         scale: Factor(1.0), floor: Offset(0.0), bond_gap: 1e-3))",
        p.to_str().unwrap()
    ))
    .unwrap() else {
        panic!()
    };
    let mut progress = Progress::new("test", 0, "discs", true);
    let (mut sim, _) = Simulation::new(&scene, &mut progress).unwrap();
    // Pairs at the declared gap (to rounding of a rigid motion), and whether the mesh
    // leaves both centres in one portion.
    let pairs = |sim: &Simulation| -> (usize, usize) {
        let d = sim.deposit.discs();
        let (mut n, mut together) = (0, 0);
        for i in 0..d.len() {
            for j in 0..i {
                let dx = support::periodic_dx(d[i].x, d[j].x, 100.0);
                let g = dx.hypot(d[i].y - d[j].y) - d[i].r - d[j].r;
                if (g - gap).abs() < 1e-9 {
                    n += 1;
                    let cell = |e: &Disc| ((e.x / 10.0).floor(), (e.y / 10.0).floor());
                    together += (cell(&d[i]) == cell(&d[j])) as usize;
                }
            }
        }
        (n, together)
    };
    let (mut n, mut together) = pairs(&sim);
    assert_eq!((n, together), (10, 10));
    for g in 1..=scene.generations {
        sim.generation(g);
        let (n2, t2) = pairs(&sim);
        // Every pair the mesh kept together is found again; one it cut settles apart.
        assert_eq!(
            n2, together,
            "generation {g}: {n2} declared pairs, {together} expected (of {n})"
        );
        (n, together) = (n2, t2);
    }
    assert!(n > 0, "the mesh cut every pair: the test saw no later cut");
}
