//! Cutting the lattice into `mesh × mesh` cells and finding each cell's 4-connected
//! fragments, by runs: each row of a cell is split into maximal horizontal runs of
//! occupied sites, and runs of consecutive rows that share a column are joined by
//! union–find. Work is proportional to the number of runs, not sites.

use super::bits::{next_one, next_zero, Lattice};
use rayon::prelude::*;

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
    /// Index of the cell row (its bottom lattice row is `cell_row * mesh`).
    pub cell_row: u32,
    /// Runs of all fragments; fragment `i` is `runs[starts[i] .. starts[i + 1]]`, its runs
    /// in scan order (row by row from the bottom, each row left to right).
    pub runs: Vec<Run>,
    pub starts: Vec<u32>,
    /// Cell column of each fragment (its cell's left column is `cell * mesh`).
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

    /// Sites of fragment `i` in lattice coordinates, in scan order.
    pub fn sites(&self, i: usize, mesh: u32) -> Vec<(u32, u32)> {
        let (x0, y0) = (self.cells[i] * mesh, self.cell_row * mesh);
        let mut v = Vec::new();
        for r in self.fragment(i) {
            for dx in 0..r.len as u32 {
                v.push((x0 + r.x as u32 + dx, y0 + r.y as u32));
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

/// The fragments of cell row `cell_row` of `lattice`, cut by a `mesh × mesh` mesh
/// anchored at (0, 0). `lattice.width` must be a multiple of `mesh`.
pub fn cell_row_fragments(lattice: &Lattice, mesh: u32, cell_row: u32) -> CellRowFragments {
    assert!(mesh > 0 && lattice.width.is_multiple_of(mesh) && mesh <= u16::MAX as u32);
    let m = mesh as usize;
    let ncells = lattice.width / mesh;
    let y0 = cell_row * mesh;
    let y1 = (y0 + mesh).min(lattice.rows);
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
        let (xa, xb) = (cx as usize * m, (cx as usize + 1) * m);
        scan.clear();
        parent.clear();
        let mut prev = 0..0;
        for y in y0..y1 {
            let row = lattice.row(y);
            let start = scan.len();
            let mut p = xa;
            loop {
                let a = next_one(row, p, xb);
                if a >= xb {
                    break;
                }
                let b = next_zero(row, a, xb);
                scan.push(ScanRun {
                    x0: (a - xa) as u32,
                    x1: (b - xa) as u32,
                    y: (y - y0) as u16,
                });
                parent.push(parent.len() as u32);
                p = b;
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

/// Number of cell rows of a lattice: `ceil(rows / mesh)`.
pub fn cell_rows(lattice: &Lattice, mesh: u32) -> u32 {
    lattice.rows.div_ceil(mesh)
}

/// The fragments of cell rows `range`, found in parallel (rayon), returned in order.
pub fn cell_rows_fragments(
    lattice: &Lattice,
    mesh: u32,
    range: std::ops::Range<u32>,
) -> Vec<CellRowFragments> {
    range
        .into_par_iter()
        .with_max_len(1)
        .map(|cr| cell_row_fragments(lattice, mesh, cr))
        .collect()
}
