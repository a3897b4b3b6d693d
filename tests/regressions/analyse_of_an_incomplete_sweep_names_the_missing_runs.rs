//! Missing runs make the analysis refuse (exit 1), listing every missing run and writing
//! nothing; with `--partial` it runs, REPORT.md names the missing runs in its first lines
//! and analysis.json lists them (`missing_runs`).
//!
//! Pins: `crumble analyse` of a killed sweep (2 of its 6 runs finished) wrote a report of
//! "n/a" with no word of the 4 missing runs, exit 0.

use crate::support::*;

const SWEEP: &str = "Sweep(base: Lattice(particles: 4096, width: 64, mesh: 8, generations: 1), \
    meshes: [8.0, 16.0], seeds: Count(3), generations: Fixed(4))";

/// The runs shard 0/3 does not run: indices 1, 2, 4, 5 of meshes × seeds.
const MISSING: [&str; 4] = [
    "lattice/mesh_8/seed_2",
    "lattice/mesh_8/seed_3",
    "lattice/mesh_16/seed_2",
    "lattice/mesh_16/seed_3",
];

#[test]
fn a_sweep_with_2_of_6_runs_is_refused_naming_the_4_missing() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SWEEP);
    // Two of the six runs, as a sweep killed after them leaves it.
    let o = run(
        &[
            "sweep", "s.ron", "--out", "out", "--shard", "0/3", "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&["analyse", "out"], dir.path());
    assert_named_error(&o, "4 of the sweep's runs are missing");
    let e = stderr(&o);
    for m in MISSING {
        assert!(e.contains(m), "{m} not named: {e}");
    }
    assert!(e.contains("--partial"), "{e}");
    let out = dir.path().join("out");
    assert!(!out.join("REPORT.md").exists() && !out.join("analysis.json").exists());

    let o = run(&["analyse", "out", "--partial"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    let head: String = report.lines().take(5).collect::<Vec<_>>().join("\n");
    assert!(head.contains("Partial analysis"), "{head}");
    for m in MISSING {
        assert!(head.contains(m), "{m} not in the first lines: {head}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("analysis.json")).unwrap()).unwrap();
    let listed: Vec<&str> = json["missing_runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(listed, MISSING);
}

/// A seed with some of its meshes finished (seed 2 here: mesh 8 finished, mesh 16 not)
/// entered the mean over seeds with a fit over the meshes it had, another fit range than
/// the whole seeds' (found when the paper profile's lattice sweep was analysed while its
/// seeds were under way). Guard: `--partial` leaves such a seed out whole, names its
/// finished runs, and gives exactly the analysis of a sweep of the whole seeds alone
/// (the independent reference: the same runs made by a one-seed sweep, analysed in full).
#[test]
fn partial_analysis_leaves_out_a_seed_with_meshes_missing() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.ron", SWEEP);
    for shard in ["0/3", "1/3"] {
        let o = run(
            &[
                "sweep", "s.ron", "--out", "out", "--shard", shard, "--quiet",
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    // Seed 2 at mesh 16 as if it had not finished.
    std::fs::remove_dir_all(dir.path().join("out/lattice/mesh_16/seed_2")).unwrap();
    let o = run(&["analyse", "out", "--partial"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("out");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("analysis.json")).unwrap()).unwrap();
    let left: Vec<&str> = json["left_out_runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(left, ["lattice/mesh_8/seed_2"]);
    let head: String = std::fs::read_to_string(out.join("REPORT.md"))
        .unwrap()
        .lines()
        .take(5)
        .collect::<Vec<_>>()
        .join("\n");
    assert!(head.contains("lattice/mesh_8/seed_2"), "{head}");

    // The reference: seed 1 alone, by a sweep of one seed, analysed whole.
    write(
        dir.path(),
        "one.ron",
        &SWEEP.replace("seeds: Count(3)", "seeds: Count(1)"),
    );
    let o = run(&["sweep", "one.ron", "--out", "one", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&["analyse", "one"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let one: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("one/analysis.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(json["lattice"]["seeds"], one["lattice"]["seeds"]);
    assert_eq!(json["lattice"]["seeds"], serde_json::json!([1]));
    let (q, q1) = (
        &json["lattice"]["quantities"],
        &one["lattice"]["quantities"],
    );
    let keys: Vec<&String> = q1.as_object().unwrap().keys().collect();
    assert!(!keys.is_empty());
    for k in keys {
        assert_eq!(q[k]["value"], q1[k]["value"], "{k}");
    }
}
