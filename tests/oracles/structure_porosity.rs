//! Porosity profile and snapshot reading on hand-worked cases: a square crystal of touching
//! discs has solid fraction π/4 in every slab of one row (closed form), zero above it; a
//! snapshot file of the old `x,y,r` form reads without fragment and rest columns.

use crumble::offlattice::model::deposit::Disc;
use crumble::offlattice::structure::{porosity, Snapshot};

#[test]
fn square_crystal_has_solid_fraction_pi_over_four_in_every_row_slab() {
    let mut discs = Vec::new();
    for i in 0..20 {
        for j in 0..30 {
            discs.push(Disc {
                x: 2.0 * i as f64 + 1.0,
                y: 2.0 * j as f64 + 1.0,
                r: 1.0,
            });
        }
    }
    let p = porosity::profile(&Snapshot::from_discs(40.0, discs));
    assert_eq!(p.solid_fraction.len(), 30);
    for &(z, f) in &p.solid_fraction {
        assert!(
            (f - std::f64::consts::FRAC_PI_4).abs() < 1e-12,
            "slab at {z}: {f}"
        );
    }
    // A slab cut through a disc's centre: [1, 3) holds the upper half of a disc at y = 1.
    assert!(
        (crumble::offlattice::model::analysis::solid_fraction_in_slab(
            &Snapshot::from_discs(
                40.0,
                vec![Disc {
                    x: 1.0,
                    y: 1.0,
                    r: 1.0
                }]
            )
            .discs,
            40.0,
            1.0,
            3.0
        ) - std::f64::consts::FRAC_PI_2 / 80.0)
            .abs()
            < 1e-12
    );
}

#[test]
fn an_xyr_snapshot_reads_without_fragment_columns() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("packing_0003.csv");
    std::fs::write(&p, "x,y,r\n1,1,1\n3,1,1\n").unwrap();
    let s = Snapshot::read(&p, 3, 10.0).unwrap();
    assert_eq!(s.discs.len(), 2);
    assert!(s.fragment.is_empty() && s.rest.is_empty());
    std::fs::write(
        &p,
        "x,y,r,fragment,rest\n1,1,1,0,stable\n3,1,1,0,sideways\n",
    )
    .unwrap();
    let e = Snapshot::read(&p, 3, 10.0).unwrap_err();
    assert!(e.contains(":3:") && e.contains("sideways"), "{e}");
}
