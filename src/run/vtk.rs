//! ParaView output (`output.vtk: true`): each snapshot also as VTK XML PolyData, the
//! format DEM users open in ParaView, written with the vtkio crate.
//!
//! - Off-lattice, `packing_NNNN.vtp`: one point per disc at (x, y, 0), a vertex cell per
//!   point, and the point arrays `radius` (f64, mean radii) and `fragment` (u32: the
//!   fragment of the last cycle the disc settled in, as in the pictures). In ParaView,
//!   a "Glyph" filter with a sphere scaled by `radius` draws the discs.
//! - Lattice, `lattice_NNNN.vtp`: one point per occupied site at (x + 0.5, y + 0.5, 0)
//!   (the site's centre, row 0 the floor), a vertex cell per point.

use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataArrayBase, DataSet, ElementType, IOBuffer, PolyDataPiece,
    Version, VertexNumbers, Vtk,
};

fn scalars(name: &str, data: IOBuffer) -> Attribute {
    Attribute::DataArray(DataArrayBase {
        name: name.to_string(),
        elem: ElementType::Scalars {
            num_comp: 1,
            lookup_table: None,
        },
        data,
    })
}

/// The PolyData file of `points` (x, y in the plane) with point arrays.
pub fn polydata(
    title: &str,
    points: &[(f64, f64)],
    arrays: Vec<(&str, IOBuffer)>,
) -> std::io::Result<Vec<u8>> {
    let n = points.len() as u64;
    let coords: Vec<f64> = points.iter().flat_map(|&(x, y)| [x, y, 0.0]).collect();
    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        title: title.to_string(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(PolyDataPiece {
            points: IOBuffer::F64(coords),
            verts: Some(VertexNumbers::XML {
                connectivity: (0..n).collect(),
                offsets: (1..=n).collect(),
            }),
            data: Attributes {
                point: arrays
                    .into_iter()
                    .map(|(name, data)| scalars(name, data))
                    .collect(),
                cell: Vec::new(),
            },
            ..Default::default()
        }),
    };
    let mut bytes = Vec::new();
    vtk.write_xml(&mut bytes)
        .map_err(|e| std::io::Error::other(format!("VTK: {e}")))?;
    Ok(bytes)
}

/// `packing_NNNN.vtp` of an off-lattice packing (discs with the fragment id of each).
pub fn packing_bytes(
    discs: &[crate::offlattice::model::deposit::Disc],
    body: &[u32],
) -> std::io::Result<Vec<u8>> {
    let points: Vec<(f64, f64)> = discs.iter().map(|d| (d.x, d.y)).collect();
    let radius: Vec<f64> = discs.iter().map(|d| d.r).collect();
    let fragment: Vec<u32> = (0..discs.len())
        .map(|i| body.get(i).copied().unwrap_or(0))
        .collect();
    polydata(
        "crumble off-lattice packing",
        &points,
        vec![
            ("radius", IOBuffer::F64(radius)),
            ("fragment", IOBuffer::U32(fragment)),
        ],
    )
}

/// `lattice_NNNN.vtp` of a lattice state: its occupied sites.
pub fn lattice_bytes(l: &crate::lattice::bits::Lattice) -> std::io::Result<Vec<u8>> {
    let points: Vec<(f64, f64)> = l
        .sites()
        .into_iter()
        .map(|(x, y)| (x as f64 + 0.5, y as f64 + 0.5))
        .collect();
    polydata("crumble lattice sites", &points, Vec::new())
}
