//! With `output.vtk: true` every snapshot is also a VTK XML PolyData file, read back here
//! with vtkio's parser and compared with the snapshot files written by crumble's own
//! writers (`packing_NNNN.csv`, `lattice_NNNN.bin`): the same points, radii and fragment
//! ids.
//!
//! Pins: there was no output DEM users open in ParaView.

use crate::support;
use std::path::Path;
use support::*;
use vtkio::model::{Attribute, DataSet, IOBuffer, VertexNumbers, Vtk};

struct Poly {
    points: Vec<[f64; 3]>,
    arrays: Vec<(String, IOBuffer)>,
    verts: usize,
}

fn read_vtp(path: &Path) -> Poly {
    let vtk = Vtk::import(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let DataSet::PolyData { pieces, .. } = vtk.data else {
        panic!("not PolyData")
    };
    assert_eq!(pieces.len(), 1);
    let piece = pieces
        .into_iter()
        .next()
        .unwrap()
        .into_loaded_piece_data(None)
        .unwrap();
    let IOBuffer::F64(c) = piece.points else {
        panic!("points are not f64")
    };
    let verts = match piece.verts {
        Some(VertexNumbers::XML { offsets, .. }) => offsets.len(),
        Some(VertexNumbers::Legacy { num_cells, .. }) => num_cells as usize,
        None => 0,
    };
    let arrays = piece
        .data
        .point
        .into_iter()
        .map(|a| match a {
            Attribute::DataArray(d) => (d.name, d.data),
            Attribute::Field { name, .. } => panic!("unexpected field {name}"),
        })
        .collect();
    Poly {
        points: c.chunks(3).map(|p| [p[0], p[1], p[2]]).collect(),
        arrays,
        verts,
    }
}

#[test]
fn offlattice_snapshots_read_back_as_the_csv_packing() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "s.ron",
        "OffLattice(discs: 400, width: 40.0, mesh: 10.0, generations: 2, seed: 3, output: (vtk: true, pictures: false))",
    );
    let o = run(&["run", "s.ron", "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("out");
    let fragments_g2: usize = std::fs::read_to_string(out.join("generations.csv"))
        .unwrap()
        .lines()
        .nth(3)
        .unwrap()
        .split(',')
        .nth(6)
        .unwrap()
        .parse()
        .unwrap();
    for g in [0, 2] {
        let poly = read_vtp(&out.join(format!("packing_{g:04}.vtp")));
        let csv = std::fs::read_to_string(out.join(format!("packing_{g:04}.csv"))).unwrap();
        let discs: Vec<Vec<f64>> = csv
            .lines()
            .skip(1)
            // x, y, r (the columns `fragment` and `rest` follow).
            .map(|l| l.split(',').take(3).map(|c| c.parse().unwrap()).collect())
            .collect();
        let csv_fragment: Vec<i64> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(3).unwrap().parse().unwrap())
            .collect();
        assert_eq!(poly.points.len(), discs.len());
        assert_eq!(poly.verts, discs.len(), "a vertex cell per disc");
        let radius = poly
            .arrays
            .iter()
            .find(|a| a.0 == "radius")
            .expect("radius");
        let IOBuffer::F64(r) = &radius.1 else {
            panic!()
        };
        for (i, d) in discs.iter().enumerate() {
            assert_eq!(poly.points[i], [d[0], d[1], 0.0], "disc {i}");
            assert_eq!(r[i], d[2], "radius of disc {i}");
        }
        let frag = poly
            .arrays
            .iter()
            .find(|a| a.0 == "fragment")
            .expect("fragment");
        let IOBuffer::U32(f) = &frag.1 else { panic!() };
        // The same fragment ids as the CSV snapshot's `fragment` column.
        let as_i64: Vec<i64> = f.iter().map(|&k| k as i64).collect();
        assert_eq!(as_i64, csv_fragment);
        let distinct: std::collections::BTreeSet<u32> = f.iter().copied().collect();
        if g == 2 {
            // One id per fragment settled in generation 2 (generations.csv).
            assert_eq!(distinct.len(), fragments_g2);
        } else {
            assert_eq!(distinct.len(), discs.len(), "sedimented one by one");
        }
    }
}

#[test]
fn lattice_snapshots_read_back_as_the_lattice_file() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "s.ron",
        "Lattice(particles: 3000, width: 64, mesh: 8, generations: 2, seed: 3, output: (vtk: true))",
    );
    let o = run(&["run", "s.ron", "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("out");
    for g in [0, 2] {
        let poly = read_vtp(&out.join(format!("lattice_{g:04}.vtp")));
        let l =
            crumble::lattice::io::read_lattice(&out.join(format!("lattice_{g:04}.bin"))).unwrap();
        let mut want: Vec<[f64; 3]> = l
            .sites()
            .iter()
            .map(|&(x, y)| [x as f64 + 0.5, y as f64 + 0.5, 0.0])
            .collect();
        let mut got = poly.points.clone();
        let key = |p: &[f64; 3]| (p[1] as u64, p[0] as u64);
        want.sort_by_key(key);
        got.sort_by_key(key);
        assert_eq!(got.len(), 3000);
        assert_eq!(got, want);
        assert_eq!(poly.verts, 3000);
    }
}
