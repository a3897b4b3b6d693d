//! The same scene and seed give byte-identical run directories with 1 and with 2 worker
//! threads (the cut sorts and searches portions in parallel), and a different seed gives a
//! different packing.
//!
//! Wall-time and memory figures differ from run to run by nature and are stripped before
//! comparing: the column `seconds` of `generations.csv`, and in `summary.json` the
//! `timing` object. Every other byte of
//! every file (scene.ron, CSVs, PNGs) is compared as is.

use crumble::scene::Scene;
use std::collections::BTreeMap;
use std::path::Path;

const SCENE: &str = "OffLattice(discs: 3000, width: 60.0, mesh: 10.0, generations: 4, seed: 17, \
                     output: (snapshot_every: 2))";

fn run_with_threads(scene: &Scene, threads: usize) -> tempfile::TempDir {
    crate::support::run_in_pool(scene, threads)
}

fn strip_generations_seconds(text: &str) -> String {
    let mut lines = text.lines();
    let header = lines.next().expect("header");
    let col = header
        .split(',')
        .position(|h| h == "seconds")
        .unwrap_or_else(|| panic!("a `seconds` column: {header}"));
    let drop = |l: &str| {
        l.split(',')
            .enumerate()
            .filter(|&(k, _)| k != col)
            .map(|(_, c)| c)
            .collect::<Vec<_>>()
            .join(",")
    };
    let mut out = vec![drop(header)];
    out.extend(lines.map(drop));
    out.join("\n")
}

fn strip_summary(text: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(text).expect("summary.json parses");
    let o = v.as_object_mut().unwrap();
    // Every reading of the clock and the machine is in `timing` (one schema for both
    // models), and only there.
    let timing = o.remove("timing").expect("summary.json has `timing`");
    for k in [
        "wall_seconds",
        "microseconds_per_disc_per_generation",
        "peak_rss_bytes",
        "initial_seconds",
        "initial_discs_per_second",
    ] {
        assert!(timing.get(k).is_some(), "summary.json has `timing.{k}`");
    }
    v
}

fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        // The run's lock (its owner's pid) is not part of its output.
        .filter(|e| {
            !e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(".lock")
        })
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().into_string().unwrap(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

#[test]
fn one_and_two_threads_give_byte_identical_run_directories() {
    let scene = Scene::from_ron(SCENE).unwrap();
    let a = run_with_threads(&scene, 1);
    let b = run_with_threads(&scene, 2);
    let (fa, fb) = (files(&a.path().join("run")), files(&b.path().join("run")));
    assert_eq!(
        fa.keys().collect::<Vec<_>>(),
        fb.keys().collect::<Vec<_>>(),
        "same file names"
    );
    for name in [
        "scene.ron",
        "generations.csv",
        "fragment_masses.csv",
        "summary.json",
        "packing_0000.csv",
        "packing_0002.csv",
        "packing_0004.csv",
        "packing_0000.png",
        "packing_0004.png",
    ] {
        assert!(
            fa.contains_key(name),
            "run directory lacks {name}: {:?}",
            fa.keys()
        );
    }
    for (name, bytes) in &fa {
        let other = &fb[name];
        match name.as_str() {
            "generations.csv" => assert_eq!(
                strip_generations_seconds(std::str::from_utf8(bytes).unwrap()),
                strip_generations_seconds(std::str::from_utf8(other).unwrap()),
                "generations.csv (seconds stripped)"
            ),
            "summary.json" => assert_eq!(
                strip_summary(std::str::from_utf8(bytes).unwrap()),
                strip_summary(std::str::from_utf8(other).unwrap()),
                "summary.json (times and memory stripped)"
            ),
            _ => assert!(bytes == other, "{name} differs between 1 and 2 threads"),
        }
    }
}

#[test]
fn a_different_seed_gives_a_different_packing() {
    let a = run_with_threads(&Scene::from_ron(SCENE).unwrap(), 2);
    let b = run_with_threads(
        &Scene::from_ron(&SCENE.replace("seed: 17", "seed: 18")).unwrap(),
        2,
    );
    for name in ["packing_0000.csv", "packing_0004.csv"] {
        let pa = std::fs::read(a.path().join("run").join(name)).unwrap();
        let pb = std::fs::read(b.path().join("run").join(name)).unwrap();
        assert!(pa != pb, "{name} is the same for seeds 17 and 18");
        // Same number of discs all the same.
        assert_eq!(
            pa.iter().filter(|&&c| c == b'\n').count(),
            pb.iter().filter(|&&c| c == b'\n').count()
        );
    }
}

/// Cells of 80 × 80 over a dense start: the first cuts give fragments of over a thousand
/// discs, whose searches are split over the pool (`Deposit::min_over`).
const LARGE_FRAGMENTS: &str =
    "OffLattice(discs: 20000, width: 160.0, mesh: 80.0, generations: 3, seed: 3)";

#[test]
fn runs_whose_large_fragments_are_split_over_threads_are_the_one_thread_run() {
    let scene = Scene::from_ron(LARGE_FRAGMENTS).unwrap();
    let a = run_with_threads(&scene, 1);
    let masses = std::fs::read_to_string(a.path().join("run/fragment_masses.csv")).unwrap();
    let largest = masses
        .lines()
        .skip(1)
        .filter_map(|l| l.split(',').nth(1)?.parse::<usize>().ok())
        .max()
        .unwrap();
    assert!(
        largest >= crumble::offlattice::model::deposit::SPLIT_DISCS,
        "the scene must hold fragments that are split: largest {largest}"
    );
    for threads in [2, 3] {
        let b = run_with_threads(&scene, threads);
        for name in [
            "packing_0000.csv",
            "packing_0003.csv",
            "fragment_masses.csv",
        ] {
            let pa = std::fs::read(a.path().join("run").join(name)).unwrap();
            let pb = std::fs::read(b.path().join("run").join(name)).unwrap();
            assert!(pa == pb, "{name} differs between 1 and {threads} threads");
        }
    }
}
