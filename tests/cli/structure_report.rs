//! `crumble structure` end to end on small run directories: every file of
//! `RUNDIR/structure/` written, pooled generations, errors that name the problem, and the
//! side-by-side table over two meshes and a lattice run.

use crumble::core::tolerances::CONTACT_TOL;
use crumble::offlattice::structure::report::{self, Selection};
use crumble::offlattice::structure::table;
use crumble::scene::Scene;

fn offlattice_run(dir: &std::path::Path, mesh: f64) {
    let s = Scene::from_ron(&format!(
        "OffLattice(discs: 4000, width: 80.0, mesh: {mesh:?}, generations: 6, seed: 2,
         output: (snapshot_every: 2, pictures: false))"
    ))
    .unwrap();
    crumble::run::run(&s, &[], dir, true).unwrap();
}

#[test]
fn structure_writes_every_file_and_pools_generations() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    offlattice_run(&dir, 10.0);
    let r = report::analyse(&dir, Selection::Last, CONTACT_TOL).unwrap();
    assert_eq!(r.generations, vec![6]);
    let pooled = report::analyse(&dir, Selection::parse("2..6").unwrap(), CONTACT_TOL).unwrap();
    assert_eq!(pooled.generations, vec![2, 4, 6]);
    assert_eq!(pooled.per_snapshot.len(), 3);
    // Pooled box counts are the mean of the snapshots' own counts.
    let own: Vec<f64> = [2, 4, 6]
        .iter()
        .map(|&g| {
            report::analyse(&dir, Selection::One(g), CONTACT_TOL)
                .unwrap()
                .boxcount
                .counts[4]
                .1
        })
        .collect();
    let mean = own.iter().sum::<f64>() / 3.0;
    assert!((pooled.boxcount.counts[4].1 - mean).abs() < 1e-9 * mean);
    // Every fragment of the last generation is found, with the right total mass.
    let mr = r.mass_radius.as_ref().unwrap();
    assert_eq!(r.fragments.iter().map(|f| f.1.mass).sum::<usize>(), 4000);
    assert_eq!(mr.fragments, r.fragments.len());
    let out = dir.join("structure");
    report::write(&out, &pooled).unwrap();
    for f in [
        "boxcount.csv",
        "boxcount.svg",
        "boxcount_slopes.svg",
        "sandbox.csv",
        "sandbox.svg",
        "sandbox_slopes.svg",
        "mass_radius.csv",
        "mass_radius_bins.csv",
        "mass_radius.svg",
        "pair_correlation.csv",
        "pair_correlation.svg",
        "coordination.csv",
        "coordination.svg",
        "porosity.csv",
        "porosity.svg",
        "structure.json",
    ] {
        let p = out.join(f);
        assert!(
            p.exists() && std::fs::metadata(&p).unwrap().len() > 50,
            "{f} missing"
        );
    }
    let svg = std::fs::read_to_string(out.join("boxcount.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("Box counting"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("structure.json")).unwrap())
            .unwrap();
    assert_eq!(json["generations"], serde_json::json!([2, 4, 6]));
    // Coordination of a settled packing: every disc touches something (≥ 1 contact); a
    // rigid fragment's own bonds are among them.
    assert_eq!(
        pooled.coordination.histogram[0], 0,
        "{:?}",
        pooled.coordination
    );
}

#[test]
fn structure_errors_name_what_is_wrong() {
    let tmp = tempfile::tempdir().unwrap();
    let e = report::analyse(tmp.path(), Selection::Last, CONTACT_TOL).unwrap_err();
    assert!(e.contains("summary.json"), "{e}");
    let dir = tmp.path().join("run");
    offlattice_run(&dir, 10.0);
    let e = report::analyse(&dir, Selection::One(5), CONTACT_TOL).unwrap_err();
    assert!(
        e.contains("no snapshot") && e.contains("[0, 2, 4, 6]"),
        "{e}"
    );
    assert!(Selection::parse("9..3").is_err() && Selection::parse("a").is_err());
    assert_eq!(Selection::parse("3..9").unwrap(), Selection::Range(3, 9));
}

#[test]
fn table_sets_meshes_and_a_lattice_run_side_by_side() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b, c) = (
        tmp.path().join("m5"),
        tmp.path().join("m10"),
        tmp.path().join("lat"),
    );
    offlattice_run(&a, 5.0);
    offlattice_run(&b, 10.0);
    let lat = Scene::from_ron(
        "Lattice(particles: 16384, width: 128, mesh: 8, generations: 6, seed: 1, output: (snapshot_every: 2, pictures: false))",
    )
    .unwrap();
    crumble::run::run(&lat, &[], &c, true).unwrap();
    let md = table::table(
        &[a.clone(), b, c],
        CONTACT_TOL,
        "crumble structure --table …",
        &["note".into()],
    )
    .unwrap();
    assert!(md.contains("| 2 − α"), "{md}");
    assert!(
        md.contains("| 5 | 1 |") && md.contains("| 10 | 1 |"),
        "{md}"
    );
    assert!(
        md.contains("## Lattice model") && md.contains("| 8 | 1 |"),
        "{md}"
    );
    assert!(md.contains("1.67 ± 0.03") && md.contains("1.695"));
    assert!(a.join("structure/structure.json").exists());
    // m_c is the mass-weighted mean fragment mass of the steady state (generations 3..6).
    let text = std::fs::read_to_string(a.join("fragment_masses.csv")).unwrap();
    let (mut s1, mut s2) = (0.0, 0.0);
    for l in text.lines().skip(1) {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        if v[0] >= 3.0 {
            s1 += v[1] * v[2];
            s2 += v[1] * v[1] * v[2];
        }
    }
    assert!((table::chunk_mass(&a, 3).unwrap() - s2 / s1).abs() < 1e-12);
}
