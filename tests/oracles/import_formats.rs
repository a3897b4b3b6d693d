//! Packing files of each format, made by hand, load to the discs worked out by hand:
//! a LAMMPS dump with its ITEM lines and box (last snapshot, a chosen timestep, scaled
//! coordinates, diameters), a headerless CSV, a CSV with a header in another order and
//! diameters, rounded coordinates, lengths in metres, a Yade-style column file with z
//! vertical. Expected values are written out below, not computed by the reader's code.

use crumble::io::import::{Floor, Format, Import, Scale, Size, WidthFrom};
use crumble::scene::{InitialPacking, OffLatticeScene, Scene};
use std::path::PathBuf;

/// Write `text` to a file `name` in a fresh temporary folder; returns the folder (kept
/// alive by the caller) and the path.
fn file(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    (dir, p)
}

fn spec(path: PathBuf) -> Import {
    Import {
        path,
        format: None,
        scale: Scale::Factor(1.0),
        floor: Floor::Offset(0.0),
        width: WidthFrom::Scene,
        overlap_tolerance: 0.25,
        bond_gap: 1e-6,
    }
}

fn scene_with(spec: Import, width: f64, mesh: f64) -> OffLatticeScene {
    // Any valid scene, then the import (and the width, 0 for one from the box) put in.
    let Scene::OffLattice(mut s) = Scene::from_ron(&format!(
        "OffLattice(width: 40.0, mesh: {mesh}, generations: 1, initial: Discs([(1.0, 1.0, 1.0)]))"
    ))
    .unwrap() else {
        panic!()
    };
    s.width = width;
    s.initial = InitialPacking::Import(spec);
    s.validate().unwrap();
    s
}

fn close(got: &[(f64, f64, f64)], want: &[(f64, f64, f64)], eps: f64) {
    assert_eq!(got.len(), want.len(), "{got:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g.0 - w.0).abs() <= eps && (g.1 - w.1).abs() <= eps && (g.2 - w.2).abs() <= eps,
            "got {g:?}, want {w:?} (all: {got:?})"
        );
    }
}

/// Two snapshots; box 0..0.02 m periodic in x, wall at y = -0.001; radii 0.5 mm.
const DUMP: &str = "\
ITEM: TIMESTEP
0
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS pp fm pp
0 0.02
-0.001 0.05
-0.0005 0.0005
ITEM: ATOMS id type x y z radius vx
7 1 0.001 0.01 0 0.0005 0
8 1 0.003 0.01 0 0.0005 0
ITEM: TIMESTEP
1000
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS pp fm pp
0.000000e+00 2.000000e-02
-1.000000e-03 5.000000e-02
-5.000000e-04 5.000000e-04
ITEM: ATOMS id type radius y x z vx
3 1 5.000000e-04 -5.000000e-04 1.000000e-03 0 0
1 1 5.000000e-04 -6.000000e-04 2.000000e-03 0 0.1
2 1 5.000000e-04 3.000000e-04 1.500000e-03 0 0
";

#[test]
fn lammps_dump_last_snapshot_in_metres_with_the_floor_and_width_from_its_box() {
    let (_d, p) = file("pour.dump", DUMP);
    let mut s = spec(p);
    s.scale = Scale::MeanRadius; // mean radius 0.5 mm: factor 2000
    s.floor = Floor::FromBox; // the wall at y = -0.001 m
    s.width = WidthFrom::FromBox; // 0.02 m = 40 radii
    let mut scene = scene_with(s, 0.0, 10.0);
    let l = scene.resolve_packing().unwrap().unwrap();
    assert_eq!(scene.width, 40.0);
    assert_eq!(l.ids.as_deref(), Some(&[3, 1, 2][..]));
    // y: (y + 0.001) * 2000; x: x * 2000; r: 1. The first disc touches the wall (y = r),
    // the second is 0.2 below it, the third sits on the first, overlapping it.
    close(
        &l.discs,
        &[(2.0, 1.0, 1.0), (4.0, 0.8, 1.0), (3.0, 2.6, 1.0)],
        1e-9,
    );
    assert_eq!(l.factor, 2000.0);
    // The second is 0.2 below the floor: accepted (tolerance 0.25), recorded.
    assert_eq!(l.below_floor.len(), 1);
    assert_eq!(l.below_floor[0].0, 1);
    assert!((l.below_floor[0].1 - 0.2).abs() < 1e-9);
    // Discs 0 and 1 are sqrt(4.04) = 2.00998 apart: no overlap; 1 and 2 sqrt(1 + 1.8²) =
    // 2.05913: none; 0 and 2 sqrt(1 + 1.6²) = 1.886796: an overlap of 0.113204.
    assert_eq!(l.inherited.len(), 1);
    let (i, j, ov) = l.inherited[0];
    assert_eq!((i, j), (2, 0));
    assert!((ov - (2.0 - 3.56f64.sqrt())).abs() < 1e-9, "{ov}");
    assert!(l.source.contains("timestep 1000"), "{}", l.source);
}

#[test]
fn lammps_dump_timestep_chosen_scaled_coordinates_and_diameters() {
    let (_d, p) = file("pour.dump", DUMP);
    let mut s = spec(p.clone());
    s.format = Some(Format::LammpsDump { timestep: Some(0) });
    s.scale = Scale::Factor(2000.0);
    let l = scene_with(s, 40.0, 10.0)
        .imported_packing()
        .unwrap()
        .unwrap();
    close(&l.discs, &[(2.0, 20.0, 1.0), (6.0, 20.0, 1.0)], 1e-9);
    // Scaled coordinates (xs = x / 0.02, ys = (y + 0.001) / 0.051) and diameters.
    let scaled = "\
ITEM: TIMESTEP
5
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS pp ff pp
0.0 0.02
-0.001 0.05
-0.0005 0.0005
ITEM: ATOMS id type xs ys diameter
1 1 0.05 0.0392156862745098 0.001
2 1 0.975 0.0392156862745098 0.001
";
    let (_d2, p2) = file("scaled.dump", scaled);
    let mut s = spec(p2);
    s.scale = Scale::Factor(2000.0);
    s.floor = Floor::FromBox;
    let l = scene_with(s, 40.0, 10.0)
        .imported_packing()
        .unwrap()
        .unwrap();
    // x = 0.001 m and 0.0195 m -> 2 and 39 radii; y = 0.001 m above the wall -> 2... minus
    // nothing: ys * 0.051 = 0.002 m above ylo -> 4 radii; r = 0.0005 m -> 1.
    close(&l.discs, &[(2.0, 4.0, 1.0), (39.0, 4.0, 1.0)], 1e-9);
    // 2 and 39 are 3 apart across the periodic boundary (width 40): gap 1, no contact.
    assert!(l.inherited.is_empty());
}

#[test]
fn headerless_csv_and_csv_with_a_header_of_diameters_in_another_order() {
    let (_d, p) = file(
        "a.csv",
        "# a comment\n1.0, 1.0, 1.0\n3,1,1\n\n2.0,2.7320508075688772,1e0\n",
    );
    let l = scene_with(spec(p), 20.0, 10.0)
        .imported_packing()
        .unwrap()
        .unwrap();
    close(
        &l.discs,
        &[
            (1.0, 1.0, 1.0),
            (3.0, 1.0, 1.0),
            (2.0, 2.732_050_807_568_877, 1.0),
        ],
        0.0,
    );
    let (_d, p) = file("b.csv", "d,x,y\n2,1,1\n2.0,3,1\n");
    let l = scene_with(spec(p), 20.0, 10.0)
        .imported_packing()
        .unwrap()
        .unwrap();
    close(&l.discs, &[(1.0, 1.0, 1.0), (3.0, 1.0, 1.0)], 0.0);
    assert!(l.source.contains("diameters halved"), "{}", l.source);
}

#[test]
fn rounded_coordinates_load_as_contacts() {
    // Three equal discs in a triangle with the top one at y = 1 + √3 = 2.7320508075688772,
    // 300 radii up, printed with 12 significant digits: the rounding makes the top pair
    // overlap by ~1e-10 or open by as much.
    let y0 = 300.0;
    let rows = [
        (10.0, y0 + 1.0, 1.0),
        (12.0, y0 + 1.0, 1.0),
        (11.0, y0 + 1.0 + 3f64.sqrt(), 1.0),
    ];
    let mut text = String::new();
    for (x, y, r) in rows {
        text.push_str(&format!("{x:.11e},{y:.11e},{r:.11e}\n"));
    }
    let (_d, p) = file("rounded.csv", &text);
    let l = scene_with(spec(p), 20.0, 10.0)
        .imported_packing()
        .unwrap()
        .unwrap();
    close(&l.discs, &rows, 1e-9);
    let report = crumble::offlattice::model::import_report::LoadReport::of(&l);
    assert_eq!(report.contacts, 3, "{report}");
    assert_eq!(report.coordination_number, 2.0);
    assert_eq!(report.discs_without_contact, 0);
    // 12 digits at 3e2: rounding 5e-10 a number, ~3e-9 on a gap.
    assert!(
        report.rounding > 1e-9 && report.rounding < 1e-8,
        "{}",
        report.rounding
    );
}

#[test]
fn metres_with_a_factor_and_the_floor_at_the_lowest_point() {
    // Discs of 1 mm radius in metres, on a table at y = 0.5 m; factor 1000: radius 1.
    let (_d, p) = file("m.csv", "x,y,r\n0.005,0.501,0.001\n0.007,0.501,0.001\n");
    let mut s = spec(p);
    s.scale = Scale::Factor(1000.0);
    s.floor = Floor::Lowest;
    let l = scene_with(s, 20.0, 10.0)
        .imported_packing()
        .unwrap()
        .unwrap();
    close(&l.discs, &[(5.0, 1.0, 1.0), (7.0, 1.0, 1.0)], 1e-9);
    assert!((l.floor_at - 0.5).abs() < 1e-15);
}

#[test]
fn yade_columns_with_z_vertical_and_x_wrapped() {
    // Yade's text export: x y z r, z up; x from -1 (wrapped to 19 in a width of 20).
    let (_d, p) = file(
        "pack.txt",
        "#format x_y_z_r\n-1.0 5.0 1.0 1.0\n2.0 5.0 1.0 1.0\n",
    );
    let mut s = spec(p);
    s.format = Some(Format::Columns {
        x: 1,
        y: 3,
        size: Size::Radius(4),
        skip_lines: 0,
    });
    let l = scene_with(s, 20.0, 10.0)
        .imported_packing()
        .unwrap()
        .unwrap();
    close(&l.discs, &[(19.0, 1.0, 1.0), (2.0, 1.0, 1.0)], 0.0);
    assert_eq!(l.wrapped, 1);
    // Disc 0 (at 19) and 1 (at 2) are 3 apart through the boundary: no contact.
    assert!(l.inherited.is_empty());
    // Diameter column.
    let (_d, p) = file("pack2.txt", "header line\n1 2 2.0\n");
    let mut s = spec(p);
    s.format = Some(Format::Columns {
        x: 1,
        y: 2,
        size: Size::Diameter(3),
        skip_lines: 1,
    });
    let l = scene_with(s, 20.0, 10.0)
        .imported_packing()
        .unwrap()
        .unwrap();
    close(&l.discs, &[(1.0, 2.0, 1.0)], 0.0);
}

#[test]
fn legacy_file_is_an_import_in_mean_radii_with_only_rounding_tolerated() {
    let (_d, p) = file("c.csv", "x,y,r\n1,1,1\n3,1,1\n");
    let Scene::OffLattice(mut s) =
        Scene::from_ron("OffLattice(discs: 2, width: 20.0, mesh: 10.0, generations: 1)").unwrap()
    else {
        panic!()
    };
    s.initial = InitialPacking::File(p.clone());
    assert_eq!(
        s.given_discs().unwrap().unwrap(),
        vec![(1.0, 1.0, 1.0), (3.0, 1.0, 1.0)]
    );
    // An overlap of 1e-5 is beyond the legacy tolerance (1e-6).
    std::fs::write(&p, "1,1,1\n2.99999,1,1\n").unwrap();
    let e = s.given_discs().unwrap_err().to_string();
    assert!(
        e.contains("initial[1]")
            && e.contains("overlaps initial[0] by")
            && e.contains("overlap_tolerance (0.000001)"),
        "{e}"
    );
}
