//! The lattice model's run directory: file round trips, scenes, and thread-count
//! independence of every output file.

use crumble::core::rng::Rng;
use crumble::lattice::bits::Lattice;
use crumble::lattice::io::{lattice_bytes, parse_lattice, picture, read_lattice, write_lattice};
use crumble::scene::Scene;
use std::collections::BTreeMap;
use std::path::Path;

#[test]
fn lattice_file_round_trips_and_rejects_damage() {
    let mut rng = Rng::new(4, 0);
    let dir = tempfile::tempdir().unwrap();
    for &(w, h) in &[(1u32, 1u32), (70, 33), (128, 5), (4096, 3), (5, 0)] {
        let mut l = Lattice::new(w, h);
        for y in 0..h {
            for x in 0..w {
                if rng.uniform() < 0.4 {
                    l.set(x, y);
                }
            }
        }
        let p = dir.path().join(format!("l_{w}_{h}.bin"));
        write_lattice(&p, &l).unwrap();
        assert_eq!(read_lattice(&p).unwrap(), l);
        let b = lattice_bytes(&l);
        assert_eq!(b.len(), 32 + 8 * l.bits.len());
        assert!(parse_lattice(&b[..b.len() - 1]).is_err(), "truncated");
        let mut bad = b.clone();
        bad[0] = b'X';
        assert!(parse_lattice(&bad).is_err(), "magic");
        if h > 0 {
            let mut flipped = b.clone();
            flipped[32] ^= 1;
            assert!(parse_lattice(&flipped).is_err(), "particle count check");
        }
    }
}

#[test]
fn picture_is_one_pixel_per_site_or_scaled_under_4096() {
    let l = Lattice::from_sites(10, &[(0, 0), (9, 4)]);
    let p = picture(&l);
    assert_eq!((p.width, p.height), (10, 5));
    // (0,0) is the bottom-left pixel: black; the top-left pixel is white.
    let px = |x: u32, y: u32| p.rgb[3 * (y * p.width + x) as usize];
    assert_eq!(px(0, 4), 0);
    assert_eq!(px(9, 0), 0);
    assert_eq!(px(0, 0), 255);
    let tall = Lattice::new(64, 10_000);
    let p = picture(&tall);
    assert_eq!((p.width, p.height), (22, 3334));
}

#[test]
fn scene_files_load() {
    for f in ["scenes/lattice.ron", "scenes/lattice_paper_scale.ron"] {
        let s = Scene::load(Path::new(f)).unwrap();
        let Scene::Lattice(l) = s else {
            panic!("{f}: not a lattice scene")
        };
        assert_eq!(l.mesh, 32, "{f}: mesh 32 as in Fig. 6");
    }
    let Scene::Lattice(p) = Scene::load(Path::new("scenes/lattice_paper_scale.ron")).unwrap()
    else {
        unreachable!()
    };
    assert_eq!((p.particles, p.width, p.generations), (1 << 26, 4096, 100));
}

/// Every file of a run directory; `generations.csv` without its `seconds` column and
/// `summary.json` without its `timing` object (the only timing-dependent values).
fn timing_free_files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut m = BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().into_string().unwrap();
        if name.ends_with(".lock") {
            // The run's lock (its owner's pid), not part of its output.
            continue;
        }
        let bytes = std::fs::read(e.path()).unwrap();
        let bytes = match name.as_str() {
            "generations.csv" => {
                let text = String::from_utf8(bytes).unwrap();
                let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
                assert_eq!(header.last(), Some(&"seconds"));
                text.lines()
                    .map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n")
                    .collect::<String>()
                    .into_bytes()
            }
            "summary.json" => {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                assert!(v.as_object_mut().unwrap().remove("timing").is_some());
                serde_json::to_vec(&v).unwrap()
            }
            _ => bytes,
        };
        m.insert(name, bytes);
    }
    m
}

#[test]
fn same_scene_and_seed_give_identical_files_with_1_and_2_threads() {
    let scene = Scene::from_ron(
        "Lattice(particles: 40000, width: 256, mesh: 16, generations: 12, seed: 7, \
         output: (snapshot_every: 5, snapshots: [3]))",
    )
    .unwrap();
    let mut runs = Vec::new();
    for threads in [1, 2] {
        let dir = tempfile::tempdir().unwrap();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            crumble::run::run(&scene, &[], dir.path(), true).map_err(|e| e.to_string())
        })
        .unwrap();
        runs.push((timing_free_files(dir.path()), dir));
    }
    let (a, b) = (&runs[0].0, &runs[1].0);
    let names: Vec<&String> = a.keys().collect();
    for g in [0, 3, 5, 10, 12] {
        for f in ["lattice_{}.bin", "lattice_{}.png", "boxcount_{}.csv"] {
            let n = f.replace("{}", &format!("{g:04}"));
            assert!(a.contains_key(&n), "{n} missing; files {names:?}");
        }
    }
    // scene.ron, the two tables, summary.json, crumble's manifest of what it wrote
    // (.crumble-manifest.json), and three files per snapshot.
    assert_eq!(a.len(), 5 + 5 * 3, "files {names:?}");
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, bytes) in a {
        assert!(bytes == &b[name], "{name} differs between 1 and 2 threads");
    }
    // The snapshot of the last generation reads back to 40000 particles.
    let l = read_lattice(&runs[0].1.path().join("lattice_0012.bin")).unwrap();
    assert_eq!(l.count(), 40000);
    // generations.csv: 13 rows, particles conserved.
    let text = std::fs::read_to_string(runs[0].1.path().join("generations.csv")).unwrap();
    assert_eq!(text.lines().count(), 14);
    assert!(text
        .lines()
        .skip(1)
        .all(|l| l.split(',').nth(1) == Some("40000")));
}
