//! The deposit: the discs that have settled in the container, frozen in place, with a
//! uniform grid over them for the contact searches of the settling rule.
//!
//! The container is periodic in x with width W. The grid has `ncol` columns of width
//! `cell = W / ncol >= 2 rmax` (rmax: the largest radius), so two touching discs are in the
//! same or neighbouring cells, and square cells; rows are added as the deposit grows. A
//! search over an x range that crosses the periodic boundary visits the cells of the
//! wrapped columns and hands back the disc's periodic image (its x shifted by a multiple of
//! W) nearest to the searched range, so callers work with plain unwrapped coordinates.

/// ⌊v⌋ as an integer, without a libm call (v well inside the i64 range).
#[inline]
fn floor_i64(v: f64) -> i64 {
    let t = v as i64;
    if (t as f64) > v {
        t - 1
    } else {
        t
    }
}

/// A settled disc.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disc {
    pub x: f64,
    pub y: f64,
    pub r: f64,
}

pub struct Deposit {
    width: f64,
    rmax: f64,
    ncol: usize,
    cell: f64,
    /// The grid, column-major: `columns[col][row]` holds the discs (with their index)
    /// whose centre lies in that cell. A column holds as many rows as its highest disc
    /// needs, so a column's length is one more than its highest non-empty row, and a
    /// search down a column walks contiguous memory with the disc data inline.
    columns: Vec<Vec<Vec<(Disc, u32)>>>,
    /// Rows in use in each column: one more than its highest non-empty row. (A column may
    /// hold more, empty, rows: cells keep their memory across [`Deposit::clear`].)
    col_rows: Vec<u32>,
    /// Highest point (y + r) of the discs of each column (0 when empty): a lower bound on
    /// how far a disc falls before it can touch anything in the column.
    col_top: Vec<f64>,
    discs: Vec<Disc>,
    /// Highest point of any disc (0 when empty).
    top: f64,
}

impl Deposit {
    /// An empty container of width `width` for discs of radius at most `rmax`.
    pub fn new(width: f64, rmax: f64) -> Self {
        assert!(width > 0.0 && rmax > 0.0);
        let ncol = ((width / (2.0 * rmax)).floor() as usize).max(1);
        Deposit {
            width,
            rmax,
            ncol,
            cell: width / ncol as f64,
            columns: vec![Vec::new(); ncol],
            col_rows: vec![0; ncol],
            col_top: vec![0.0; ncol],
            discs: Vec::new(),
            top: 0.0,
        }
    }

    pub fn with_capacity(width: f64, rmax: f64, n: usize) -> Self {
        let mut d = Deposit::new(width, rmax);
        d.discs.reserve(n);
        d
    }

    /// Empty the container, keeping its memory (the cells' allocations) for reuse.
    pub fn clear(&mut self) {
        for (column, rows) in self.columns.iter_mut().zip(&mut self.col_rows) {
            for cell in &mut column[..*rows as usize] {
                cell.clear();
            }
            *rows = 0;
        }
        self.col_top.iter_mut().for_each(|t| *t = 0.0);
        self.discs.clear();
        self.top = 0.0;
    }

    pub fn width(&self) -> f64 {
        self.width
    }

    pub fn rmax(&self) -> f64 {
        self.rmax
    }

    pub fn len(&self) -> usize {
        self.discs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.discs.is_empty()
    }

    pub fn discs(&self) -> &[Disc] {
        &self.discs
    }

    pub fn into_discs(self) -> Vec<Disc> {
        self.discs
    }

    pub fn disc(&self, j: u32) -> Disc {
        self.discs[j as usize]
    }

    /// Highest point of the deposit (0 for an empty container).
    pub fn top(&self) -> f64 {
        self.top
    }

    /// Add a settled disc; its x is wrapped into [0, W). Returns its index.
    pub fn insert(&mut self, x: f64, y: f64, r: f64) -> u32 {
        debug_assert!(
            r <= self.rmax * (1.0 + 1e-12),
            "radius {r} above rmax {}",
            self.rmax
        );
        let x = x.rem_euclid(self.width);
        let x = if x >= self.width { 0.0 } else { x };
        let col = ((x / self.cell) as usize).min(self.ncol - 1);
        let row = self.row_of(y).max(0) as usize;
        let column = &mut self.columns[col];
        if column.len() <= row {
            column.resize_with(row + 1, Vec::new);
        }
        let idx = self.discs.len() as u32;
        let disc = Disc { x, y, r };
        column[row].push((disc, idx));
        self.col_rows[col] = self.col_rows[col].max(row as u32 + 1);
        self.col_top[col] = self.col_top[col].max(y + r);
        self.discs.push(disc);
        self.top = self.top.max(y + r);
        idx
    }

    #[inline]
    fn row_of(&self, y: f64) -> i64 {
        floor_i64(y / self.cell)
    }

    /// Columns covering [xlo, xhi] (unwrapped): (wrapped column, x shift of its images).
    #[inline]
    fn columns(&self, xlo: f64, xhi: f64) -> impl Iterator<Item = (usize, f64)> + '_ {
        let c0 = floor_i64(xlo / self.cell);
        let c1 = floor_i64(xhi / self.cell);
        // More columns than the grid has would visit a column twice (the search box is
        // wider than the container); callers never ask for that (fragments fit in W).
        let c1 = c1.min(c0 + self.ncol as i64 - 1);
        let n = self.ncol as i64;
        (c0..=c1).map(move |cu| {
            let c = cu.rem_euclid(n);
            (c as usize, (cu.div_euclid(n)) as f64 * self.width)
        })
    }

    /// Visit every disc whose cell meets the box [x ± reach] × [y ± reach], as
    /// (index, image x, disc).
    #[inline]
    pub fn for_each_near(&self, x: f64, y: f64, reach: f64, f: impl FnMut(u32, f64, &Disc)) {
        self.for_each_in_box(x - reach, x + reach, y - reach, y + reach, f)
    }

    /// Visit every disc whose cell meets the box [xlo, xhi] × [ylo, yhi] (x unwrapped), as
    /// (index, image x, disc).
    #[inline]
    pub fn for_each_in_box(
        &self,
        xlo: f64,
        xhi: f64,
        ylo: f64,
        yhi: f64,
        mut f: impl FnMut(u32, f64, &Disc),
    ) {
        let r0 = self.row_of(ylo).max(0);
        let r1 = self.row_of(yhi);
        if r1 < r0 {
            return;
        }
        for (c, shift) in self.columns(xlo, xhi) {
            let column = &self.columns[c];
            let hi = (r1 + 1).min(self.col_rows[c] as i64);
            if r0 >= hi {
                continue;
            }
            for cell in &column[r0 as usize..hi as usize] {
                for (d, j) in cell {
                    f(*j, d.x + shift, d);
                }
            }
        }
    }

    /// How far a disc (x, y, r) falls straight down before it touches a deposited disc or
    /// the floor: the smallest fall distance of [`fall_disc_disc`] and [`fall_disc_floor`]
    /// over all discs. Rows are scanned from the top down and the scan of a column stops
    /// as soon as no disc in a lower row could stop the disc higher than the best so far.
    ///
    /// [`fall_disc_disc`]: crate::contact::fall_disc_disc
    /// [`fall_disc_floor`]: crate::contact::fall_disc_floor
    pub fn fall_distance(&self, x: f64, y: f64, r: f64) -> f64 {
        self.fall_distance_within(x, y, r, f64::INFINITY)
    }

    /// [`Self::fall_distance`] if it is below `best`, else `best`: the columns and rows
    /// that cannot stop the disc within `best` are skipped (for the discs of a fragment,
    /// whose fall is the smallest over its discs).
    pub fn fall_distance_within(&self, x: f64, y: f64, r: f64, best: f64) -> f64 {
        use crate::contact::{fall_disc_disc, fall_disc_floor};
        use crate::settling::CONTACT_TOL;
        let mut best = best.min(fall_disc_floor(y, r).unwrap_or(0.0));
        let reach = r + self.rmax;
        let start = self.row_of(y + CONTACT_TOL);
        for (c, shift) in self.columns(x - reach, x + reach) {
            // Nothing in this column is higher than col_top: the disc falls at least
            // (y - r) - col_top before it can touch any of it.
            if y - r - self.col_top[c] >= best {
                continue;
            }
            let column = &self.columns[c];
            let mut row = (self.col_rows[c] as i64 - 1).min(start);
            while row >= 0 {
                // Highest centre height at which disc (x, ·, r) can rest on a disc of this
                // row: the row's top plus the largest sum of radii.
                let bound = (row + 1) as f64 * self.cell + reach;
                if y - bound >= best {
                    break;
                }
                for (d, _) in &column[row as usize] {
                    if let Some(t) = fall_disc_disc(x - (d.x + shift), y, r, d.y, d.r) {
                        if t < best {
                            best = t;
                        }
                    }
                }
                row -= 1;
            }
        }
        best
    }

    /// Approximate bytes held (for the benchmark's memory accounting).
    pub fn heap_bytes(&self) -> usize {
        let cells: usize = self
            .columns
            .iter()
            .map(|c| {
                c.capacity() * std::mem::size_of::<Vec<(Disc, u32)>>()
                    + c.iter()
                        .map(|v| v.capacity() * std::mem::size_of::<(Disc, u32)>())
                        .sum::<usize>()
            })
            .sum();
        self.discs.capacity() * std::mem::size_of::<Disc>() + cells + self.col_top.capacity() * 8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_search_finds_periodic_images() {
        let mut d = Deposit::new(20.0, 1.0);
        d.insert(19.5, 1.0, 1.0);
        let mut seen = Vec::new();
        d.for_each_near(0.5, 1.0, 2.5, |j, x, _| seen.push((j, x)));
        assert_eq!(seen, vec![(0, -0.5)]);
    }

    #[test]
    fn fall_onto_a_disc_across_the_boundary() {
        let mut d = Deposit::new(20.0, 1.0);
        d.insert(19.5, 1.0, 1.0);
        // A disc at x = 0.5 is 1.0 from the image at -0.5: rests at 1 + sqrt(3).
        let t = d.fall_distance(0.5, 10.0, 1.0);
        assert!((10.0 - t - (1.0 + 3f64.sqrt())).abs() < 1e-12);
    }
}
