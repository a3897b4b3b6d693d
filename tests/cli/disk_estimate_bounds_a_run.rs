//! The disk estimate of `crumble check` and `crumble run` (`core/disk.rs`) is an
//! upper bound of what a run writes: small runs of both models, their directory's size
//! against the estimate; without pictures (PNGs are bounded by their raw pixels) the
//! estimate is also within 20 times the size, so that it refuses only what is too big.

use crumble::scene::Scene;
use std::path::Path;

fn dir_bytes(dir: &Path) -> u64 {
    let mut total = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let m = e.metadata().unwrap();
        total += if m.is_dir() {
            dir_bytes(&e.path())
        } else {
            m.len()
        };
    }
    total
}

/// (directory bytes, estimate) of a run of `ron`.
fn run(ron: &str) -> (f64, f64) {
    let scene = Scene::from_ron(ron).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    crumble::run::run(&scene, &[], &out, true).unwrap();
    let est = crumble::run::prepare::disk_estimate(&scene, None).bytes();
    let size = dir_bytes(&out) as f64;
    eprintln!(
        "{ron}: {size} B written, estimated {est} B ({:.1} times)",
        est / size
    );
    (size, est)
}

#[test]
fn the_disk_estimate_bounds_small_runs_within_20_times() {
    for ron in [
        "OffLattice(discs: 300, width: 30.0, mesh: 5.0, generations: 6, \
         output: (snapshot_every: 2, pictures: false, vtk: true))",
        "OffLattice(discs: 2000, width: 60.0, mesh: 10.0, generations: 4, \
         output: (snapshots: [1, 3], pictures: false))",
        "Lattice(particles: 4096, width: 64, mesh: 8, generations: 6, \
         output: (snapshot_every: 2, pictures: false, vtk: true))",
    ] {
        let (size, est) = run(ron);
        assert!(size <= est, "{ron}: {size} B written, estimated {est} B");
        assert!(
            est <= 20.0 * size,
            "{ron}: {size} B written, estimated {est} B"
        );
    }
    for ron in [
        "OffLattice(discs: 300, width: 30.0, mesh: 5.0, generations: 3)",
        "Lattice(particles: 4096, width: 64, mesh: 8, generations: 3)",
    ] {
        let (size, est) = run(ron);
        assert!(size <= est, "{ron}: {size} B written, estimated {est} B");
    }
}
