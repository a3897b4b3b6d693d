//! Shared helpers of the off-lattice integration tests: scenes built from RON text, a
//! simulation of them, and brute-force geometry (periodic images, contacts, overlaps) that
//! does not use the engine's spatial grid.
#![allow(dead_code)]

use crumble::core::tolerances::CONTACT_TOL;
use crumble::io::output::Progress;
use crumble::offlattice::cycles::Simulation;
use crumble::offlattice::model::deposit::Disc;
use crumble::scene::{OffLatticeScene, Scene};

/// An off-lattice scene from the inside of `OffLattice(...)`.
pub fn offlattice(fields: &str) -> OffLatticeScene {
    match Scene::from_ron(&format!("OffLattice({fields})")) {
        Ok(Scene::OffLattice(s)) => s,
        Ok(_) => panic!("not an off-lattice scene"),
        Err(e) => panic!("test scene does not load: {e}"),
    }
}

/// Generation 0 of `scene`.
pub fn simulation(scene: &OffLatticeScene) -> Simulation {
    let mut progress = Progress::new("test", 0, "discs", true);
    let (sim, _) = Simulation::new(scene, &mut progress).expect("simulation starts");
    sim
}

/// x-distance from b to a reduced to the nearest periodic image: a − (b + kW), |·| ≤ W/2.
pub fn periodic_dx(a: f64, b: f64, width: f64) -> f64 {
    let d = a - b;
    d - width * (d / width).round()
}

/// Largest overlap r_i + r_j − dist over all pairs, brute force O(N²) with the nearest
/// periodic image (exact when W > 2·(2 rmax), which every test scene satisfies), with a
/// cheap cutoff on |dx| and |dy| before the square root. Also returns the worst pair.
pub fn brute_max_overlap(discs: &[Disc], width: f64) -> (f64, Option<(usize, usize)>) {
    let rmax = discs.iter().map(|d| d.r).fold(0.0, f64::max);
    let cut = 2.0 * rmax;
    // Sort by y so that the inner loop stops once dy exceeds the cutoff.
    let mut idx: Vec<usize> = (0..discs.len()).collect();
    idx.sort_by(|&a, &b| discs[a].y.total_cmp(&discs[b].y));
    let mut worst = (0.0f64, None);
    for (k, &i) in idx.iter().enumerate() {
        let a = discs[i];
        for &j in &idx[k + 1..] {
            let b = discs[j];
            let dy = b.y - a.y;
            if dy > cut {
                break;
            }
            let dx = periodic_dx(a.x, b.x, width);
            if dx.abs() > cut {
                continue;
            }
            let ov = a.r + b.r - (dx * dx + dy * dy).sqrt();
            if ov > worst.0 {
                worst = (ov, Some((i, j)));
            }
        }
    }
    worst
}

/// A contact found by brute force: the fragment's disc, the deposited disc (None: floor),
/// and the x of the contact point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BruteContact {
    pub disc: usize,
    pub with: Option<usize>,
    /// Centre of the deposited disc's image touched (the fragment's own disc for the floor).
    pub centre: (f64, f64),
    pub x: f64,
}

/// Every contact (gap < CONTACT_TOL) of the discs `world` (x unwrapped) with the first
/// `n_dep` discs of `deposit` and with the floor, by brute force over all discs and their
/// nearest periodic image.
pub fn brute_contacts(
    world: &[(f64, f64, f64)],
    deposit: &[Disc],
    width: f64,
) -> Vec<BruteContact> {
    let mut out = Vec::new();
    for (i, &(x, y, r)) in world.iter().enumerate() {
        if y - r < CONTACT_TOL {
            out.push(BruteContact {
                disc: i,
                with: None,
                centre: (x, y),
                x,
            });
        }
        for (j, d) in deposit.iter().enumerate() {
            // Image of disc j nearest to x.
            let xj = x - periodic_dx(x, d.x, width);
            let (dx, dy) = (xj - x, d.y - y);
            let dist = (dx * dx + dy * dy).sqrt();
            if dist - (r + d.r) < CONTACT_TOL {
                out.push(BruteContact {
                    disc: i,
                    with: Some(j),
                    centre: (xj, d.y),
                    x: x + dx * r / dist,
                });
            }
        }
    }
    out
}

/// Area-weighted centre of mass, computed here rather than by the engine.
pub fn com(discs: &[(f64, f64, f64)]) -> (f64, f64) {
    let m: f64 = discs.iter().map(|d| d.2 * d.2).sum();
    let x: f64 = discs.iter().map(|d| d.2 * d.2 * d.0).sum();
    let y: f64 = discs.iter().map(|d| d.2 * d.2 * d.1).sum();
    (x / m, y / m)
}

/// Radii as sortable bit patterns (the multiset of radii, exactly).
pub fn radii_multiset(discs: &[Disc]) -> Vec<u64> {
    let mut v: Vec<u64> = discs.iter().map(|d| d.r.to_bits()).collect();
    v.sort_unstable();
    v
}

/// Run `scene_ron` to its end with a rayon pool of `threads`, and return its
/// `generations.csv` without the `seconds` column (wall time differs from run to run) and
/// the text of the snapshot `snapshot` (e.g. "packing_0003.csv"): what must not depend on
/// the number of threads.
pub fn run_with_threads(scene_ron: &str, threads: usize, snapshot: &str) -> (Vec<String>, String) {
    let scene = Scene::from_ron(scene_ron).expect("test scene loads");
    let dir = run_in_pool(&scene, threads);
    let out = dir.path().join("run");
    let text = std::fs::read_to_string(out.join("generations.csv")).unwrap();
    let packing = std::fs::read_to_string(out.join(snapshot)).expect("snapshot");
    let col = text
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "seconds")
        .expect("a seconds column");
    let strip = text
        .lines()
        .map(|l| {
            let mut c: Vec<&str> = l.split(',').collect();
            c.remove(col);
            c.join(",")
        })
        .collect();
    (strip, packing)
}

/// `crumble::run::run` of `scene` on a pool of `threads` threads, quiet, into the folder
/// `run/` of a fresh temporary folder (returned: it is removed when dropped).
pub fn run_in_pool(scene: &Scene, threads: usize) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| crumble::run::run(scene, &[], &out, true).map_err(|e| e.to_string()))
        .expect("run succeeds");
    dir
}
