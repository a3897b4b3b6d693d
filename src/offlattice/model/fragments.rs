//! Fragmentation: the packing cut by a square mesh of size l into portions, and each
//! portion into its connected fragments.
//!
//! - Portion of a disc: the mesh cell that holds its centre. The mesh is anchored at the
//!   offset (x₀, y₀) ∈ [0, l)² ([`Mesh`]; (0, 0) by default): column ⌊(x − x₀) / l⌋, the
//!   discs left of x₀ in the last column (the portion straddling the periodic side, whose
//!   discs are handed back unwrapped, x in [W, W + x₀)), row ⌊(y − y₀) / l⌋ + 1 when y₀ > 0
//!   (the bottom row [y₀ − l, y₀) partial), ⌊y / l⌋ when y₀ = 0. W is a multiple of l.
//! - Fragments: connected components of the contact graph inside a portion; two discs are
//!   in contact when their gap is below the bond gap, by default [`CONTACT_TOL`](crate::core::tolerances::CONTACT_TOL) (the
//!   tolerance the settling rule uses to make contacts, so every contact it made is a bond
//!   and nothing else is).
//! - Order: portions from the bottom row to the top, each row from left to right; inside a
//!   portion, fragments in the order of their lowest disc (ties: leftmost). Each fragment
//!   lists its discs in the same (y, x) order.

use crate::offlattice::model::deposit::{Deposit, Disc};
use rayon::prelude::*;

/// The outcome of cutting a packing.
pub struct Cut {
    /// Non-empty portions.
    pub portions: usize,
    /// Fragments in deposition order, discs in world coordinates (x in [0, W), or up to
    /// W + x₀ in the portion straddling the periodic side, so that each is contiguous).
    pub fragments: Vec<Vec<(f64, f64, f64)>>,
    /// For each disc of the deposit (in the deposit's order), the index of its fragment
    /// in `fragments` (for the picture of a packing coloured by its cut).
    pub fragment_of: Vec<u32>,
}

/// The mesh of a cut: cells of size `l`, anchored at (`x0`, `y0`), each in [0, l).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mesh {
    pub l: f64,
    pub x0: f64,
    pub y0: f64,
}

impl Mesh {
    /// The mesh anchored at the origin.
    pub fn aligned(l: f64) -> Mesh {
        Mesh {
            l,
            x0: 0.0,
            y0: 0.0,
        }
    }

    /// Does a portion straddle the periodic side (the x offset is not 0)?
    pub fn wraps(&self) -> bool {
        self.x0 > 0.0
    }

    /// What the cell rows are shifted up by: row r is [r·l − shift, (r + 1)·l − shift).
    fn shift(&self) -> f64 {
        if self.y0 > 0.0 {
            self.l - self.y0
        } else {
            0.0
        }
    }
}

/// Portion of a disc: its mesh cell's row and column. With the mesh at the origin the
/// arithmetic is that of ⌊x / l⌋, ⌊y / l⌋ exactly (x − 0 and y + 0 are x and y).
#[inline]
fn portion_of(d: &Disc, mesh: &Mesh, shift: f64, ncol: usize) -> (usize, usize) {
    let c = ((d.x - mesh.x0) / mesh.l).floor();
    let col = if c < 0.0 && mesh.wraps() {
        ncol - 1
    } else {
        (c.max(0.0) as usize).min(ncol - 1)
    };
    let row = ((d.y + shift) / mesh.l).floor().max(0.0) as usize;
    (row, col)
}

/// Cut the packing held by `deposit` with a mesh of size `mesh` anchored at the origin;
/// two discs are bonded when their gap is below `bond_gap` (overlaps included):
/// [`CONTACT_TOL`](crate::core::tolerances::CONTACT_TOL) for packings the kinematic rule
/// built, a method's or an imported packing's own tolerance otherwise.
pub fn cut(deposit: &Deposit, mesh: f64, bond_gap: f64) -> Cut {
    cut_by(deposit, Mesh::aligned(mesh), bond_gap)
}

/// [`cut`] by a mesh at any offset; pairs touching across the periodic side are bonded
/// when a portion straddles it.
pub fn cut_by(deposit: &Deposit, mesh: Mesh, bond_gap: f64) -> Cut {
    let bonds = if mesh.wraps() {
        deposit.touching_pairs_periodic(bond_gap)
    } else {
        deposit.touching_pairs(bond_gap)
    };
    cut_with_bonds_by(deposit, mesh, bonds)
}

/// [`cut`] with the bonded pairs given (disc indices of the deposit, pairs across the
/// periodic boundary left out): for an imported packing, whose bonds depend on more than
/// the gap (see `Simulation::bonds` in `cycles.rs`).
pub fn cut_with_bonds(deposit: &Deposit, mesh: f64, bonds: Vec<(u32, u32)>) -> Cut {
    cut_with_bonds_by(deposit, Mesh::aligned(mesh), bonds)
}

/// [`cut_with_bonds`] by a mesh at any offset (the pairs across the periodic side among
/// `bonds` when it [`Mesh::wraps`]).
pub fn cut_with_bonds_by(deposit: &Deposit, mesh: Mesh, bonds: Vec<(u32, u32)>) -> Cut {
    let discs = deposit.discs();
    let ncol = (deposit.width() / mesh.l).round() as usize;
    let shift = mesh.shift();
    let width = deposit.width();
    // x as the fragments hand it back: the part of the straddling portion right of the
    // periodic side after W, so that "leftmost" and each fragment's shape are those of the
    // portion as one piece.
    let unwrapped = |d: &Disc| {
        if mesh.wraps() && d.x < mesh.x0 {
            d.x + width
        } else {
            d.x
        }
    };
    // Discs ordered by portion (bottom row first, left to right: a counting sort on the
    // portion index row * ncol + col), then inside each portion by (y, x).
    let key: Vec<u32> = discs
        .iter()
        .map(|d| {
            let (row, col) = portion_of(d, &mesh, shift, ncol);
            (row * ncol + col) as u32
        })
        .collect();
    let nport = key.iter().map(|&k| k as usize + 1).max().unwrap_or(0);
    let mut first = vec![0usize; nport + 1];
    for &k in &key {
        first[k as usize + 1] += 1;
    }
    for p in 0..nport {
        first[p + 1] += first[p];
    }
    let mut order = vec![0u32; discs.len()];
    let mut fill = first.clone();
    for (j, &k) in key.iter().enumerate() {
        order[fill[k as usize]] = j as u32;
        fill[k as usize] += 1;
    }
    drop(fill);
    // Non-empty portions, each sorted by (y, x) in parallel.
    let mut starts: Vec<usize> = (0..nport)
        .filter(|&p| first[p + 1] > first[p])
        .map(|p| first[p])
        .collect();
    let portions = starts.len();
    starts.push(order.len());
    {
        let mut rest: &mut [u32] = &mut order;
        let mut pieces = Vec::with_capacity(portions);
        for p in 0..portions {
            let (piece, tail) = rest.split_at_mut(starts[p + 1] - starts[p]);
            pieces.push(piece);
            rest = tail;
        }
        pieces.into_par_iter().for_each(|piece| {
            piece.sort_unstable_by(|&a, &b| {
                let (da, db) = (&discs[a as usize], &discs[b as usize]);
                da.y.total_cmp(&db.y)
                    .then(unwrapped(da).total_cmp(&unwrapped(db)))
                    .then(a.cmp(&b))
            })
        });
    }
    // Position of each disc in that order.
    let mut rank = vec![0u32; discs.len()];
    for (k, &j) in order.iter().enumerate() {
        rank[j as usize] = k as u32;
    }
    // Union–find over positions: each component's root is its earliest member, its disc
    // lowest in (y, x) order. Only pairs inside one portion are joined (pairs across the
    // periodic boundary only in the portion straddling it).
    let mut parent: Vec<u32> = (0..discs.len() as u32).collect();
    fn find(parent: &mut [u32], mut a: u32) -> u32 {
        while parent[a as usize] != a {
            parent[a as usize] = parent[parent[a as usize] as usize];
            a = parent[a as usize];
        }
        a
    }
    for (j, k) in bonds {
        if key[j as usize] != key[k as usize] {
            continue;
        }
        let a = find(&mut parent, rank[j as usize]);
        let b = find(&mut parent, rank[k as usize]);
        if a < b {
            parent[b as usize] = a;
        } else if b < a {
            parent[a as usize] = b;
        }
    }
    drop(key);
    // Fragments portion by portion, each in the order of its first (lowest) disc.
    let mut slot = vec![u32::MAX; discs.len()];
    let mut fragments: Vec<Vec<(f64, f64, f64)>> = Vec::new();
    let mut fragment_of = vec![0u32; discs.len()];
    for pos in 0..order.len() {
        let root = find(&mut parent, pos as u32) as usize;
        if slot[root] == u32::MAX {
            slot[root] = fragments.len() as u32;
            fragments.push(Vec::new());
        }
        let j = order[pos] as usize;
        let d = discs[j];
        fragments[slot[root] as usize].push((unwrapped(&d), d.y, d.r));
        fragment_of[j] = slot[root];
    }
    Cut {
        portions,
        fragments,
        fragment_of,
    }
}
