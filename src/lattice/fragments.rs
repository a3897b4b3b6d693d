//! Cutting the lattice into `mesh × mesh` cells and finding each cell's 4-connected
//! fragments, by runs: each row of a cell is split into maximal horizontal runs of
//! occupied sites, and runs of consecutive rows that share a column are joined by
//! union–find. Work is proportional to the number of runs, not sites.
//!
//! The mesh may be offset ([`CellMesh`]): cell columns then start at `x0 + c·l` and the
//! last one wraps round the periodic side (its runs are joined across it); cell rows
//! start at `y0 + (r − 1)·l`, the bottom one partial. Cells are still taken from the
//! bottom row up, each row left to right from the cell starting at `x0`.

use super::bits::{next_one, next_zero, Lattice};
use rayon::prelude::*;

/// The mesh of a cut: cells of `size × size` sites, cell column c starting at column
/// `(x0 + c·size) mod W`, cell row r at row `y0 + (r − 1)·size` when `y0 > 0`, at
/// `r·size` when `y0 = 0` (the bottom row of cells is then whole). `x0, y0 < size`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellMesh {
    pub size: u32,
    pub x0: u32,
    pub y0: u32,
}

impl From<u32> for CellMesh {
    /// The mesh anchored at the origin.
    fn from(size: u32) -> CellMesh {
        CellMesh { size, x0: 0, y0: 0 }
    }
}

impl CellMesh {
    /// Rows the cells are shifted up by: cell row r starts at `r·size − shift`.
    fn shift(&self) -> u32 {
        (self.size - self.y0) % self.size
    }

    /// First lattice row of cell row `r` (negative for a partial bottom row).
    pub fn row_start(&self, r: u32) -> i64 {
        r as i64 * self.size as i64 - self.shift() as i64
    }

    /// First column of cell column `c` in a lattice of width `width`.
    pub fn col_start(&self, c: u32, width: u32) -> u32 {
        ((self.x0 as u64 + c as u64 * self.size as u64) % width as u64) as u32
    }
}

/// A horizontal run of occupied sites of a fragment: row `y` and columns `x .. x + len`,
/// relative to the bottom-left site of the fragment's cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Run {
    pub y: u16,
    pub x: u16,
    pub len: u16,
}

/// The fragments of one row of cells, in deposition order: cells left to right, and in
/// each cell by the fragment's lowest, then leftmost site.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CellRowFragments {
    /// Index of the cell row (its bottom lattice row is [`CellMesh::row_start`]).
    pub cell_row: u32,
    /// Runs of all fragments; fragment `i` is `runs[starts[i] .. starts[i + 1]]`, its runs
    /// in scan order (row by row from the bottom, each row left to right).
    pub runs: Vec<Run>,
    pub starts: Vec<u32>,
    /// Cell column of each fragment (its cell's left column is [`CellMesh::col_start`]).
    pub cells: Vec<u32>,
    /// Number of non-empty cells in this row.
    pub portions: u32,
}

impl CellRowFragments {
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    pub fn fragment(&self, i: usize) -> &[Run] {
        &self.runs[self.starts[i] as usize..self.starts[i + 1] as usize]
    }

    /// Sites of fragment `i` in lattice coordinates, in scan order (mesh at the origin).
    pub fn sites(&self, i: usize, mesh: u32) -> Vec<(u32, u32)> {
        self.sites_in(i, mesh.into(), u32::MAX)
    }

    /// Sites of fragment `i` of a cut by `mesh` of a lattice of width `width`, in
    /// lattice coordinates (columns wrapped into `[0, width)`), in scan order.
    pub fn sites_in(&self, i: usize, mesh: CellMesh, width: u32) -> Vec<(u32, u32)> {
        let x0 = mesh.col_start(self.cells[i], width) as u64;
        let y0 = mesh.row_start(self.cell_row);
        let mut v = Vec::new();
        for r in self.fragment(i) {
            for dx in 0..r.len as u64 {
                let x = (x0 + r.x as u64 + dx) % width as u64;
                v.push((x as u32, (y0 + r.y as i64) as u32));
            }
        }
        v
    }
}

/// A run while scanning a cell: columns `[x0, x1)` of the cell, row `y` of the cell.
#[derive(Clone, Copy)]
struct ScanRun {
    x0: u32,
    x1: u32,
    y: u16,
}

#[inline]
fn find(parent: &mut [u32], mut a: u32) -> u32 {
    while parent[a as usize] != a {
        let p = parent[parent[a as usize] as usize];
        parent[a as usize] = p;
        a = p;
    }
    a
}

#[inline]
fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        // The root is the smaller index: the run first in scan order.
        let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
        parent[hi as usize] = lo;
    }
}

/// Append the maximal runs of occupied sites of `row` in columns `[a0, b0)` to `scan`,
/// as columns of the cell counted from `local` at `a0`; a run that begins where the last
/// run of this cell row (those from `start` on) ends is joined to it (the two halves of
/// a run cut by the periodic side).
#[allow(clippy::too_many_arguments)]
#[inline]
fn scan_segment(
    row: &[u64],
    a0: usize,
    b0: usize,
    local: u32,
    y: u16,
    start: usize,
    scan: &mut Vec<ScanRun>,
    parent: &mut Vec<u32>,
) {
    let mut p = a0;
    loop {
        let a = next_one(row, p, b0);
        if a >= b0 {
            break;
        }
        let b = next_zero(row, a, b0);
        let (x0, x1) = ((a - a0) as u32 + local, (b - a0) as u32 + local);
        let n = scan.len();
        if n > start && scan[n - 1].x1 == x0 {
            scan[n - 1].x1 = x1;
        } else {
            scan.push(ScanRun { x0, x1, y });
            parent.push(parent.len() as u32);
        }
        p = b;
    }
}

/// The fragments of cell row `cell_row` of `lattice`, cut by `mesh` (a size, for the
/// mesh anchored at the origin, or a [`CellMesh`]). `lattice.width` must be a multiple
/// of the mesh size.
pub fn cell_row_fragments(
    lattice: &Lattice,
    mesh: impl Into<CellMesh>,
    cell_row: u32,
) -> CellRowFragments {
    let cm: CellMesh = mesh.into();
    let mesh = cm.size;
    assert!(mesh > 0 && lattice.width.is_multiple_of(mesh) && mesh <= u16::MAX as u32);
    assert!(cm.x0 < mesh && cm.y0 < mesh);
    let m = mesh as usize;
    let width = lattice.width as usize;
    let ncells = lattice.width / mesh;
    let start_row = cm.row_start(cell_row);
    let y0 = start_row.max(0) as u32;
    let y1 = (start_row + mesh as i64).clamp(0, lattice.rows as i64) as u32;
    let mut out = CellRowFragments {
        cell_row,
        starts: vec![0],
        ..Default::default()
    };
    // Buffers reused from cell to cell.
    let mut scan: Vec<ScanRun> = Vec::new();
    let mut parent: Vec<u32> = Vec::new();
    let mut frag_of: Vec<u32> = Vec::new();
    let mut fill: Vec<u32> = Vec::new();
    for cx in 0..ncells {
        let xa = cm.x0 as usize + cx as usize * m;
        scan.clear();
        parent.clear();
        let mut prev = 0..0;
        for y in y0..y1 {
            let row = lattice.row(y);
            let start = scan.len();
            let ly = (y as i64 - start_row) as u16;
            if xa + m <= width {
                scan_segment(row, xa, xa + m, 0, ly, start, &mut scan, &mut parent);
            } else {
                // The cell wraps round the periodic side: its columns [xa, W), then [0, ..).
                let first = (width - xa) as u32;
                scan_segment(row, xa, width, 0, ly, start, &mut scan, &mut parent);
                scan_segment(
                    row,
                    0,
                    xa + m - width,
                    first,
                    ly,
                    start,
                    &mut scan,
                    &mut parent,
                );
            }
            let cur = start..scan.len();
            // Join runs of this row with the runs of the previous row they share a
            // column with.
            let (mut i, mut j) = (prev.start, cur.start);
            while i < prev.end && j < cur.end {
                let (pr, cr) = (scan[i], scan[j]);
                if pr.x0 < cr.x1 && cr.x0 < pr.x1 {
                    union(&mut parent, i as u32, j as u32);
                }
                if pr.x1 <= cr.x1 {
                    i += 1;
                } else {
                    j += 1;
                }
            }
            prev = cur;
        }
        let n = scan.len();
        if n == 0 {
            continue;
        }
        out.portions += 1;
        // Fragment numbers in the order of their roots: the root is the fragment's first
        // run in scan order, which holds its lowest, then leftmost site.
        frag_of.clear();
        fill.clear();
        for k in 0..n as u32 {
            let r = find(&mut parent, k);
            let f = if r == k {
                fill.push(0);
                (fill.len() - 1) as u32
            } else {
                frag_of[r as usize]
            };
            frag_of.push(f);
            fill[f as usize] += 1;
        }
        // Fragment f's runs go to out.runs[fill[f] ..], in scan order.
        let run_base = out.runs.len() as u32;
        let mut acc = run_base;
        for c in fill.iter_mut() {
            let size = *c;
            *c = acc;
            acc += size;
            out.starts.push(acc);
            out.cells.push(cx);
        }
        out.runs.resize(acc as usize, Run { y: 0, x: 0, len: 0 });
        for (k, s) in scan.iter().enumerate() {
            let f = frag_of[k] as usize;
            out.runs[fill[f] as usize] = Run {
                y: s.y,
                x: s.x0 as u16,
                len: (s.x1 - s.x0) as u16,
            };
            fill[f] += 1;
        }
    }
    out
}

/// Number of cell rows of a lattice: `ceil(rows / mesh)` for the mesh at the origin, one
/// more when the bottom row of cells is partial and the top one reaches past the lattice.
pub fn cell_rows(lattice: &Lattice, mesh: impl Into<CellMesh>) -> u32 {
    let cm: CellMesh = mesh.into();
    (lattice.rows + cm.shift()).div_ceil(cm.size)
}

/// The fragments of cell rows `range`, found in parallel (rayon), returned in order.
pub fn cell_rows_fragments(
    lattice: &Lattice,
    mesh: impl Into<CellMesh>,
    range: std::ops::Range<u32>,
) -> Vec<CellRowFragments> {
    let mesh: CellMesh = mesh.into();
    range
        .into_par_iter()
        .with_max_len(1)
        .map(|cr| cell_row_fragments(lattice, mesh, cr))
        .collect()
}
