//! Cutting the lattice into `mesh × mesh` cells and finding each cell's 4-connected
//! fragments, by runs: each row of a cell row is split into maximal horizontal runs of
//! occupied sites (cut at cell boundaries), and runs of consecutive rows that share a
//! column are joined by union–find. Work is proportional to the number of runs, not sites.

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

/// An absolute run while scanning: columns `[x0, x1)` of row offset `y`.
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
    assert!(mesh > 0 && lattice.width % mesh == 0 && mesh <= u16::MAX as u32);
    let width = lattice.width as usize;
    let m = mesh as usize;
    let y0 = cell_row * mesh;
    let y1 = (y0 + mesh).min(lattice.rows);
    let mut scan: Vec<ScanRun> = Vec::new();
    let mut parent: Vec<u32> = Vec::new();
    let mut prev = 0..0;
    for y in y0..y1 {
        let row = lattice.row(y);
        let start = scan.len();
        let mut p = 0;
        loop {
            let a = next_one(row, p, width);
            if a >= width {
                break;
            }
            let b = next_zero(row, a, width);
            // Split at cell boundaries.
            let mut s = a;
            while s < b {
                let e = b.min((s / m + 1) * m);
                scan.push(ScanRun {
                    x0: s as u32,
                    x1: e as u32,
                    y: (y - y0) as u16,
                });
                parent.push(parent.len() as u32);
                s = e;
            }
            p = b;
        }
        let cur = start..scan.len();
        // Join runs of this row with overlapping runs of the previous row. Runs never cross
        // a cell boundary, so sharing a column means sharing a cell.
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
    let ncells = width / m;
    // Stable counting sort of the runs by cell.
    let mut cell_start = vec![0u32; ncells + 1];
    for r in &scan {
        cell_start[r.x0 as usize / m + 1] += 1;
    }
    let portions = cell_start[1..].iter().filter(|&&c| c > 0).count() as u32;
    for c in 0..ncells {
        cell_start[c + 1] += cell_start[c];
    }
    let mut order = vec![0u32; n];
    {
        let mut fill = cell_start.clone();
        for (k, r) in scan.iter().enumerate() {
            let c = r.x0 as usize / m;
            order[fill[c] as usize] = k as u32;
            fill[c] += 1;
        }
    }
    // Fragment numbers: by cell, then by root (the root is the fragment's first run in
    // scan order, which holds its lowest, then leftmost site).
    let mut frag_of = vec![u32::MAX; n];
    let mut cells = Vec::new();
    let mut sizes: Vec<u32> = Vec::new();
    for &k in &order {
        let r = find(&mut parent, k);
        let f = if r == k {
            cells.push(scan[k as usize].x0 / mesh);
            sizes.push(0);
            (cells.len() - 1) as u32
        } else {
            frag_of[r as usize]
        };
        debug_assert!(f != u32::MAX);
        frag_of[k as usize] = f;
        sizes[f as usize] += 1;
    }
    let mut starts = Vec::with_capacity(sizes.len() + 1);
    starts.push(0u32);
    for &s in &sizes {
        starts.push(starts.last().unwrap() + s);
    }
    let mut fill: Vec<u32> = starts[..sizes.len()].to_vec();
    let mut runs = vec![Run { y: 0, x: 0, len: 0 }; n];
    for &k in &order {
        let f = frag_of[k as usize] as usize;
        let s = scan[k as usize];
        let cx = (s.x0 / mesh) * mesh;
        runs[fill[f] as usize] = Run {
            y: s.y,
            x: (s.x0 - cx) as u16,
            len: (s.x1 - s.x0) as u16,
        };
        fill[f] += 1;
    }
    CellRowFragments {
        cell_row,
        runs,
        starts,
        cells,
        portions,
    }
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
