//! Deposition: a fragment, unrotated, sinks straight down into the container at a given
//! horizontal offset until one of its sites is directly above an occupied site or on the
//! floor (first vertical contact). Per fragment this is a column-profile computation:
//! for each column it spans, its lowest site there against the container's column height.

use super::bits::Lattice;
use super::fragments::{cell_rows, cell_rows_fragments, CellMesh, CellRowFragments, Run};

/// The container being filled: the lattice and the height of each column (top occupied
/// row + 1, 0 when empty).
pub struct Container {
    pub lattice: Lattice,
    pub heights: Vec<u32>,
    /// Scratch: lowest / highest row offset of the fragment in each of its columns.
    low: Vec<u32>,
    high: Vec<u32>,
    /// Sites written onto already occupied sites (0 unless the rule is broken).
    pub overlaps: u64,
    /// Where each fragment went, in deposition order: (the container column of its
    /// leftmost column, the row of its lowest row); kept only when asked for (the
    /// coloured pictures, [`super::io::picture_deposited`]), `None` otherwise.
    pub placements: Option<Vec<(u32, u32)>>,
}

const NONE: u32 = u32::MAX;

impl Container {
    /// An empty container of width `width`, with room reserved for `rows_hint` rows.
    pub fn new(width: u32, rows_hint: u32) -> Container {
        let mut lattice = Lattice::new(width, 0);
        lattice
            .bits
            .reserve(rows_hint as usize * lattice.words_per_row);
        Container::from_state(lattice, vec![0; width as usize])
    }

    /// A container holding `lattice` with its column `heights` (e.g. a checkpoint's state).
    pub fn from_state(lattice: Lattice, heights: Vec<u32>) -> Container {
        Container {
            lattice,
            heights,
            low: Vec::new(),
            high: Vec::new(),
            overlaps: 0,
            placements: None,
        }
    }

    /// Deposit the fragment made of `runs` (any common origin; only relative positions
    /// matter) with its leftmost column at container column `offset` (< width), the
    /// columns to its right wrapping around the periodic side. Returns the row on which
    /// the fragment's lowest row comes to rest.
    pub fn deposit(&mut self, runs: &[Run], offset: u32) -> u32 {
        let w = self.lattice.width;
        debug_assert!(offset < w && !runs.is_empty());
        let (mut xmin, mut xmax, mut ymin, mut ymax) = (u32::MAX, 0u32, u32::MAX, 0u32);
        for r in runs {
            xmin = xmin.min(r.x as u32);
            xmax = xmax.max(r.x as u32 + r.len as u32 - 1);
            ymin = ymin.min(r.y as u32);
            ymax = ymax.max(r.y as u32);
        }
        let span = (xmax - xmin + 1) as usize;
        assert!(span <= w as usize, "fragment wider than the container");
        if self.low.len() < span {
            self.low.resize(span, NONE);
            self.high.resize(span, 0);
        }
        let (low, high) = (&mut self.low[..span], &mut self.high[..span]);
        low.fill(NONE);
        high.fill(0);
        for r in runs {
            let dy = r.y as u32 - ymin;
            let c0 = (r.x as u32 - xmin) as usize;
            for c in c0..c0 + r.len as usize {
                low[c] = low[c].min(dy);
                high[c] = high[c].max(dy);
            }
        }
        // Landing: base = max over columns of (height - lowest offset), and >= 0 (floor).
        let mut base: i64 = 0;
        let mut col = offset as usize;
        for &l in low.iter() {
            if l != NONE {
                base = base.max(self.heights[col] as i64 - l as i64);
            }
            col += 1;
            if col == w as usize {
                col = 0;
            }
        }
        let base = base as u32;
        let mut col = offset as usize;
        for (&l, &h) in low.iter().zip(high.iter()) {
            if l != NONE {
                self.heights[col] = base + h + 1;
            }
            col += 1;
            if col == w as usize {
                col = 0;
            }
        }
        self.lattice.ensure_rows(base + (ymax - ymin) + 1);
        let mut overlaps = 0u64;
        for r in runs {
            let mut x = offset + (r.x as u32 - xmin);
            if x >= w {
                x -= w;
            }
            overlaps += self
                .lattice
                .set_run_wrapping(x, base + (r.y as u32 - ymin), r.len as u32)
                as u64;
        }
        self.overlaps += overlaps;
        if let Some(p) = &mut self.placements {
            p.push((offset, base));
        }
        base
    }
}

/// What one generation's cut produced.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CutStats {
    /// Non-empty cells.
    pub portions: u64,
    pub fragments: u64,
    /// `mass_counts[m]`: number of fragments of `m` sites.
    pub mass_counts: Vec<u64>,
}

impl CutStats {
    pub fn histogram(&self) -> std::collections::BTreeMap<u64, u64> {
        self.mass_counts
            .iter()
            .enumerate()
            .filter(|(_, &c)| c > 0)
            .map(|(m, &c)| (m as u64, c))
            .collect()
    }

    pub fn particles(&self) -> u64 {
        self.mass_counts
            .iter()
            .enumerate()
            .map(|(m, &c)| m as u64 * c)
            .sum()
    }
}

fn deposit_cell_rows(
    container: &mut Container,
    rows: &[CellRowFragments],
    offsets: &mut (dyn FnMut(u32) -> u32 + Send),
    stats: &mut CutStats,
) {
    let w = container.lattice.width;
    for cr in rows {
        stats.portions += cr.portions as u64;
        for i in 0..cr.len() {
            let runs = cr.fragment(i);
            let mass: usize = runs.iter().map(|r| r.len as usize).sum();
            if stats.mass_counts.len() <= mass {
                stats.mass_counts.resize(mass + 1, 0);
            }
            stats.mass_counts[mass] += 1;
            stats.fragments += 1;
            let o = offsets(w);
            container.deposit(runs, o);
        }
    }
}

/// Cell rows found per batch: about 2^20 sites, at least 2 rows.
fn batch_rows(width: u32, mesh: u32) -> u32 {
    ((1u64 << 20) / (width as u64 * mesh as u64)).max(2) as u32
}

/// One generation: cut `old` by the mesh (a size, for the mesh at the origin, or a
/// [`CellMesh`]), deposit every fragment in order into an empty
/// container, each at the offset `offsets(width)` returns (called once per fragment, in
/// deposition order). Fragment finding of the next batch of cell rows runs in parallel
/// (rayon) with the sequential deposition of the current one; the result does not depend
/// on the number of threads.
pub fn generation(
    old: &Lattice,
    mesh: impl Into<CellMesh>,
    offsets: &mut (dyn FnMut(u32) -> u32 + Send),
) -> (Container, CutStats) {
    let mesh: CellMesh = mesh.into();
    generation_batched(old, mesh, batch_rows(old.width, mesh.size), offsets)
}

/// [`generation`] with fragments found `batch` cell rows at a time (any `batch >= 1`
/// gives the same result; exposed for the tests).
pub fn generation_batched(
    old: &Lattice,
    mesh: impl Into<CellMesh>,
    batch: u32,
    offsets: &mut (dyn FnMut(u32) -> u32 + Send),
) -> (Container, CutStats) {
    generation_into(old, mesh, batch, offsets, false)
}

/// [`generation`], keeping where each fragment went ([`Container::placements`]): the
/// same container, the same draws.
pub fn generation_placed(
    old: &Lattice,
    mesh: impl Into<CellMesh>,
    offsets: &mut (dyn FnMut(u32) -> u32 + Send),
) -> (Container, CutStats) {
    let mesh: CellMesh = mesh.into();
    generation_into(old, mesh, batch_rows(old.width, mesh.size), offsets, true)
}

fn generation_into(
    old: &Lattice,
    mesh: impl Into<CellMesh>,
    batch: u32,
    offsets: &mut (dyn FnMut(u32) -> u32 + Send),
    placed: bool,
) -> (Container, CutStats) {
    assert!(batch >= 1);
    let mesh: CellMesh = mesh.into();
    let rows_hint = old.rows + old.rows / 4;
    let mut container = Container::new(old.width, rows_hint);
    if placed {
        container.placements = Some(Vec::new());
    }
    let mut stats = CutStats::default();
    let n = cell_rows(old, mesh);
    let b = batch;
    let mut pending = cell_rows_fragments(old, mesh, 0..b.min(n));
    let mut next = b.min(n);
    while next < n {
        let end = (next + b).min(n);
        let (_, found) = rayon::join(
            || deposit_cell_rows(&mut container, &pending, offsets, &mut stats),
            || cell_rows_fragments(old, mesh, next..end),
        );
        pending = found;
        next = end;
    }
    deposit_cell_rows(&mut container, &pending, offsets, &mut stats);
    container.lattice.trim();
    (container, stats)
}

/// The initial state: `particles` single particles, each dropped into a uniformly random
/// column (`column(width)`), stopping on top of it. Every column is filled solid from the
/// floor to its height.
pub fn initial(particles: u64, width: u32, column: &mut dyn FnMut(u32) -> u32) -> Container {
    let mut heights = vec![0u32; width as usize];
    for _ in 0..particles {
        heights[column(width) as usize] += 1;
    }
    let rows = heights.iter().copied().max().unwrap_or(0);
    let mut lattice = Lattice::new(width, rows);
    let wpr = lattice.words_per_row;
    for (x, &h) in heights.iter().enumerate() {
        let (wi, bit) = (x / 64, 1u64 << (x % 64));
        for y in 0..h as usize {
            lattice.bits[y * wpr + wi] |= bit;
        }
    }
    Container::from_state(lattice, heights)
}
