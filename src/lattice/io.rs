//! Snapshot files of a lattice state: the compact binary lattice file and the PNG.
//!
//! Lattice file (`lattice_NNNN.bin`), all integers little-endian:
//!
//! | bytes | content |
//! |---|---|
//! | 0..8 | magic `CRUMBLAT` |
//! | 8..12 | format version, u32 = 1 |
//! | 12..16 | width W, u32 |
//! | 16..20 | rows H, u32 |
//! | 20..24 | words per row, u32 = ceil(W / 64) |
//! | 24..32 | particles (occupied sites), u64 |
//! | 32.. | H rows from the floor up, each `words per row` u64 words; column x is bit x % 64 of word x / 64 |

use super::bits::Lattice;
use super::fragments::{cell_rows, cell_rows_fragments, CellMesh, CellRowFragments};
use crate::io::output::{fragment_colour, write_atomic, Picture, MESH_GREY};
use std::path::Path;

pub const MAGIC: &[u8; 8] = b"CRUMBLAT";
pub const VERSION: u32 = 1;
const HEADER: usize = 32;

pub fn lattice_bytes(l: &Lattice) -> Vec<u8> {
    let mut v = Vec::with_capacity(HEADER + l.bits.len() * 8);
    v.extend_from_slice(MAGIC);
    v.extend_from_slice(&VERSION.to_le_bytes());
    v.extend_from_slice(&l.width.to_le_bytes());
    v.extend_from_slice(&l.rows.to_le_bytes());
    v.extend_from_slice(&(l.words_per_row as u32).to_le_bytes());
    v.extend_from_slice(&l.count().to_le_bytes());
    for w in &l.bits[..l.rows as usize * l.words_per_row] {
        v.extend_from_slice(&w.to_le_bytes());
    }
    v
}

pub fn write_lattice(path: &Path, l: &Lattice) -> std::io::Result<()> {
    write_atomic(path, &lattice_bytes(l))
}

fn bad(m: String) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidData, m)
}

pub fn parse_lattice(b: &[u8]) -> std::io::Result<Lattice> {
    if b.len() < HEADER || &b[0..8] != MAGIC {
        return Err(bad("not a crumble lattice file (magic CRUMBLAT)".into()));
    }
    let u32_at = |i: usize| u32::from_le_bytes(b[i..i + 4].try_into().unwrap());
    let version = u32_at(8);
    if version != VERSION {
        return Err(bad(format!(
            "lattice file version {version}, expected {VERSION}"
        )));
    }
    let (width, rows, wpr) = (u32_at(12), u32_at(16), u32_at(20) as usize);
    let particles = u64::from_le_bytes(b[24..32].try_into().unwrap());
    if wpr != (width as usize).div_ceil(64) {
        return Err(bad(format!(
            "words per row {wpr} does not fit width {width}"
        )));
    }
    let words = rows as usize * wpr;
    if b.len() != HEADER + 8 * words {
        return Err(bad(format!(
            "lattice file of {} bytes, expected {}",
            b.len(),
            HEADER + 8 * words
        )));
    }
    let bits: Vec<u64> = b[HEADER..]
        .chunks_exact(8)
        .map(|c| u64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    let l = Lattice {
        width,
        rows,
        words_per_row: wpr,
        bits,
    };
    if width % 64 != 0 {
        let pad = !0u64 << (width % 64);
        if (0..rows).any(|y| l.row(y)[wpr - 1] & pad != 0) {
            return Err(bad("bits set beyond the width".into()));
        }
    }
    if l.count() != particles {
        return Err(bad(format!(
            "header says {particles} particles, rows hold {}",
            l.count()
        )));
    }
    Ok(l)
}

pub fn read_lattice(path: &Path) -> std::io::Result<Lattice> {
    parse_lattice(&crate::io::input::read(path)?)
}

/// Largest picture side in pixels; bigger lattices are drawn at 1 pixel per
/// `scale × scale` block of sites.
pub const MAX_PICTURE_SIDE: u32 = 4096;

/// Sites per pixel side for a lattice picture.
pub fn picture_scale(l: &Lattice) -> u32 {
    l.rows.max(l.width).div_ceil(MAX_PICTURE_SIDE).max(1)
}

/// The lattice drawn top row up: each pixel a `scale × scale` block of sites, its grey
/// level the block's occupied fraction (black: all occupied, white: empty).
pub fn picture(l: &Lattice) -> Picture {
    let s = picture_scale(l);
    let pw = l.width.div_ceil(s).max(1);
    let ph = l.rows.div_ceil(s).max(1);
    let mut pic = Picture::new(pw, ph, [255; 3]);
    let mut counts = vec![0u32; pw as usize];
    for by in 0..l.rows.div_ceil(s) {
        counts.fill(0);
        let ya = by * s;
        let yb = (ya + s).min(l.rows);
        for y in ya..yb {
            for (wi, &w) in l.row(y).iter().enumerate() {
                let mut w = w;
                while w != 0 {
                    let x = wi as u32 * 64 + w.trailing_zeros();
                    counts[(x / s) as usize] += 1;
                    w &= w - 1;
                }
            }
        }
        for (bx, &c) in counts.iter().enumerate() {
            let xa = bx as u32 * s;
            let sites = ((xa + s).min(l.width) - xa) * (yb - ya);
            let grey = 255 - ((255 * c as u64 + sites as u64 / 2) / sites as u64) as u8;
            if grey != 255 {
                pic.put(bx as u32, ph - 1 - by, [grey; 3]);
            }
        }
    }
    pic
}

/// The mesh is drawn (light grey, on empty pixels only) when a cell is at least this many
/// pixels wide: narrower cells would grey the whole picture of a large lattice.
pub const MESH_MIN_PIXELS: u32 = 4;

/// The lattice `new` as in the paper's Fig. 6: each fragment of the cut of `old` by
/// `mesh` in its own colour ([`fragment_colour`] of its index in deposition order) at
/// the place it was deposited (`placements`, [`super::deposit::Container::placements`]
/// of the generation that built `new` from `old`), and `next`, the mesh of the next cut,
/// in light grey. A pixel of a `scale × scale` block ([`picture_scale`]) is the mean
/// colour of its sites, an empty site counting white, so that a picture of a large
/// lattice keeps the grey levels of its density.
///
/// Panics if `placements` does not hold one entry per fragment of the cut, or the
/// fragments do not land on the sites of `new` (the placements are of another
/// generation): both are errors of the caller, never of a scene.
pub fn picture_deposited(
    new: &Lattice,
    old: &Lattice,
    mesh: impl Into<CellMesh>,
    next: impl Into<CellMesh>,
    placements: &[(u32, u32)],
) -> Picture {
    let mut place = placements.iter();
    let pic = paint(new, old, mesh.into(), next.into(), &mut |_, _, _, _| {
        *place.next().expect("one placement per fragment of the cut")
    });
    assert!(
        place.next().is_none(),
        "one placement per fragment of the cut"
    );
    pic
}

/// The lattice coloured by the fragments of its own cut by `mesh`, each where it is
/// (generation 0, the packing "cut by the mesh" of the paper's figures), mesh in light
/// grey.
pub fn picture_cut(l: &Lattice, mesh: impl Into<CellMesh>) -> Picture {
    let mesh: CellMesh = mesh.into();
    paint(l, l, mesh, mesh, &mut |cr, i, xmin, ymin| {
        (
            (mesh.col_start(cr.cells[i], l.width) + xmin) % l.width,
            (mesh.row_start(cr.cell_row) + ymin as i64) as u32,
        )
    })
}

/// Where fragment i of a cell row goes, given its runs' lowest column and row relative to
/// its cell: the container column of its leftmost column and the row of its lowest row.
type Place<'a> = &'a mut dyn FnMut(&CellRowFragments, usize, u32, u32) -> (u32, u32);

/// Paint the fragments of the cut of `source` by `cut` into the picture of `target`, each
/// where `place` puts it, and the lines of the mesh `lines`.
fn paint(
    target: &Lattice,
    source: &Lattice,
    cut: CellMesh,
    lines: CellMesh,
    place: Place,
) -> Picture {
    let mesh = cut.size;
    let s = picture_scale(target);
    let w = target.width;
    let (pw, ph) = (w.div_ceil(s).max(1), target.rows.div_ceil(s).max(1));
    // Per pixel: the sums of the red, green and blue of its occupied sites, and their count.
    let mut acc = vec![[0u32; 4]; pw as usize * ph as usize];
    let n = cell_rows(source, cut);
    // About 2^20 sites of cell rows at once (the deposition's batches).
    let batch = ((1u64 << 20) / (source.width as u64 * mesh as u64)).max(2) as u32;
    let mut k = 0u32;
    let mut start = 0;
    while start < n {
        let end = (start + batch).min(n);
        for cr in cell_rows_fragments(source, cut, start..end) {
            for i in 0..cr.len() {
                let runs = cr.fragment(i);
                let xmin = runs.iter().map(|r| r.x as u32).min().unwrap_or(0);
                let ymin = runs.iter().map(|r| r.y as u32).min().unwrap_or(0);
                let (offset, base) = place(&cr, i, xmin, ymin);
                let c = fragment_colour(k);
                for r in runs {
                    let y = base + (r.y as u32 - ymin);
                    assert!(y < target.rows, "fragment {k} lands above the lattice");
                    for dx in 0..r.len as u32 {
                        let x = (offset + (r.x as u32 - xmin) + dx) % w;
                        let a = &mut acc[((ph - 1 - y / s) * pw + x / s) as usize];
                        a[0] += c[0] as u32;
                        a[1] += c[1] as u32;
                        a[2] += c[2] as u32;
                        a[3] += 1;
                    }
                }
                k += 1;
            }
        }
        start = end;
    }
    let mut pic = Picture::new(pw, ph, [255; 3]);
    for py in 0..ph {
        let by = ph - 1 - py;
        let rows = ((by + 1) * s).min(target.rows) - by * s;
        for px in 0..pw {
            let a = acc[(py * pw + px) as usize];
            if a[3] == 0 {
                continue;
            }
            let sites = ((px + 1) * s).min(w) - px * s;
            let sites = sites * rows;
            let empty = sites.saturating_sub(a[3]) * 255;
            let mean = |v: u32| ((v + empty + sites / 2) / sites).min(255) as u8;
            pic.put(px, py, [mean(a[0]), mean(a[1]), mean(a[2])]);
        }
    }
    if lines.size / s >= MESH_MIN_PIXELS {
        let empty = |pic: &Picture, x: u32, y: u32| pic.get(x, y) == Some([255; 3]);
        for c in (lines.x0..w).step_by(lines.size as usize) {
            let x = c / s;
            for y in 0..ph {
                if empty(&pic, x, y) {
                    pic.put(x, y, MESH_GREY);
                }
            }
        }
        for r in (lines.row_start(1).rem_euclid(lines.size as i64) as u32..target.rows)
            .step_by(lines.size as usize)
        {
            let y = ph - 1 - r / s;
            for x in 0..pw {
                if empty(&pic, x, y) {
                    pic.put(x, y, MESH_GREY);
                }
            }
        }
    }
    pic
}
