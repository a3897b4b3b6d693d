//! The deposit: the discs that have settled in the container, frozen in place, with a
//! uniform grid over them for the contact searches of the settling rule.
//!
//! The container is periodic in x with width W. It is divided into `ncol` columns of
//! width `cell = W / ncol >= 2 rmax` (rmax: the largest radius), so two touching discs are
//! in the same or neighbouring columns. Each column keeps its discs (data inline) sorted by
//! the height of their centre: the searches of the settling rule happen near the surface,
//! so they start from a column's top and walk down contiguous memory, and a disc settling
//! near the surface is inserted near the end. A search over an x range that crosses the
//! periodic boundary visits the wrapped columns and hands back the disc's periodic image
//! (its x shifted by a multiple of W) nearest to the searched range, so callers work with
//! plain unwrapped coordinates.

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

/// No search yet: the x range of [`Deposit::searches_of`] before any search.
const NO_SEARCH: (f64, f64) = (f64::INFINITY, f64::NEG_INFINITY);

thread_local! {
    /// The x range (unwrapped) spanned by the searches of any deposit on this thread
    /// since the innermost [`Deposit::searches_of`] began. A thread-local rather than a
    /// field: the speculative lanes search one shared deposit at once, each on its own
    /// thread, and a settling runs on the thread that called it.
    static SEARCHED: std::cell::Cell<(f64, f64)> = const { std::cell::Cell::new(NO_SEARCH) };
}

/// Widen this thread's searched range ([`Deposit::searches_of`]) over [xlo, xhi].
#[inline]
fn note_search(xlo: f64, xhi: f64) {
    SEARCHED.with(|s| {
        // A NaN bound (a broken pose) still reads some column: recorded as everything
        // (f64::min and max would drop it).
        let (a, b) = s.get();
        if xlo.is_nan() || xhi.is_nan() {
            s.set((f64::NEG_INFINITY, f64::INFINITY));
        } else {
            s.set((a.min(xlo), b.max(xhi)));
        }
    });
}

thread_local! {
    /// Off on the threads of the speculative lanes ([`Deposit::without_splitting`]): each
    /// already holds a core, and a split would wait on a pool they do not belong to.
    static SPLITS: std::cell::Cell<bool> = const { std::cell::Cell::new(true) };
}

/// Fragments of at least this many discs have their per-disc searches split over the
/// thread pool ([`Deposit::min_over`]). A search costs about 0.1–1 µs per disc and a split
/// a few µs to hand out and join, so below a few hundred discs the split costs more than it
/// saves; the threshold only sets the cost, never the result.
pub const SPLIT_DISCS: usize = 512;

/// Relative slack of the pruning bounds of [`Deposit::fall_distance_within`]: a fall and
/// its bound are each a few roundings of heights of size |y|, so they differ from their
/// exact values by a few ulps of |y| (2.2e-16 each); 1e-12 is thousands of those, and far
/// below any gap that matters (it only makes the search visit a few more candidates).
const FALL_BOUND_SLACK: f64 = 1e-12;

/// The smallest share of a split: as many discs as make a task worth its hand-off.
const SPLIT_CHUNK: usize = 128;

/// A settled disc.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disc {
    pub x: f64,
    pub y: f64,
    pub r: f64,
}

#[derive(Clone)]
pub struct Deposit {
    width: f64,
    rmax: f64,
    ncol: usize,
    cell: f64,
    /// The discs of each column (with their index), sorted by centre height.
    columns: Vec<Vec<(Disc, u32)>>,
    /// Highest point (y + r) of the discs of each column (0 when empty): a lower bound on
    /// how far a disc falls before it can touch anything in the column.
    col_top: Vec<f64>,
    /// The number of discs the deposit held just after the last insert into each column
    /// (0: none yet): a column is unchanged since the deposit held n discs iff its stamp is
    /// at most n ([`Self::changed_since`]).
    col_stamp: Vec<u32>,
    discs: Vec<Disc>,
    /// Highest point of any disc (0 when empty).
    top: f64,
}

impl Deposit {
    /// An empty container of width `width` for discs of radius at most `rmax`.
    pub fn new(width: f64, rmax: f64) -> Self {
        assert!(width > 0.0 && rmax > 0.0);
        // Columns at least one largest diameter (plus the contact tolerance, both sides)
        // wide: touching discs are in the same or neighbouring columns.
        let ncol = ((width / (2.0 * rmax + 2.0 * crate::core::tolerances::CONTACT_TOL)).floor()
            as usize)
            .max(1);
        Deposit {
            width,
            rmax,
            ncol,
            cell: width / ncol as f64,
            columns: vec![Vec::new(); ncol],
            col_top: vec![0.0; ncol],
            col_stamp: vec![0; ncol],
            discs: Vec::new(),
            top: 0.0,
        }
    }

    pub fn with_capacity(width: f64, rmax: f64, n: usize) -> Self {
        let mut d = Deposit::new(width, rmax);
        d.discs.reserve(n);
        d
    }

    /// Empty the container, keeping its memory for reuse.
    pub fn clear(&mut self) {
        self.columns.iter_mut().for_each(Vec::clear);
        self.col_top.iter_mut().for_each(|t| *t = 0.0);
        self.col_stamp.iter_mut().for_each(|t| *t = 0);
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

    /// The discs (x, y, r) as their bits, in deposit order: what two settlings that must
    /// agree exactly are compared by.
    pub fn bits(&self) -> Vec<[u64; 3]> {
        self.discs
            .iter()
            .map(|d| [d.x.to_bits(), d.y.to_bits(), d.r.to_bits()])
            .collect()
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
        let x = self.wrap(x);
        let col = self.column_of(x);
        let idx = self.discs.len() as u32;
        let disc = Disc { x, y, r };
        let column = &mut self.columns[col];
        // After every disc at or below y (equal heights keep their order of insertion).
        let pos = upper_bound(column, y);
        column.insert(pos, (disc, idx));
        self.col_top[col] = self.col_top[col].max(y + r);
        self.col_stamp[col] = idx + 1;
        self.discs.push(disc);
        self.top = self.top.max(y + r);
        idx
    }

    /// `x` wrapped into [0, W), as [`Self::insert`] keeps it.
    #[inline]
    fn wrap(&self, x: f64) -> f64 {
        let x = x.rem_euclid(self.width);
        if x >= self.width {
            0.0
        } else {
            x
        }
    }

    /// The column that keeps a disc whose x, wrapped into [0, W), is `x`.
    #[inline]
    fn column_of(&self, x: f64) -> usize {
        ((x / self.cell) as usize).min(self.ncol - 1)
    }

    /// Does a search of this deposit over the x range [xlo, xhi] (unwrapped: the range of
    /// [`Self::for_each_in_box`], or `x ± (r + rmax)` of [`Self::fall_distance_within`])
    /// visit the column that keeps disc `j`? Every search of the deposit reads whole
    /// columns, so a disc whose column no search visited cannot have changed what those
    /// searches returned (nor their order): the test of the speculative parallel settling
    /// (`offlattice::cycles::settle_speculatively`).
    /// A range that is not finite, or as wide as the container, is said to visit every
    /// column (the safe answer: it only makes the settling resettle a fragment).
    pub fn search_visits(&self, xlo: f64, xhi: f64, j: u32) -> bool {
        self.search_visits_x(xlo, xhi, self.discs[j as usize].x)
    }

    /// [`Self::search_visits`] for the column that would keep a disc inserted at `x`
    /// (unwrapped, as [`Self::insert`] takes it).
    pub fn search_visits_x(&self, xlo: f64, xhi: f64, x: f64) -> bool {
        if !(xlo.is_finite() && xhi.is_finite()) || xhi - xlo >= self.width {
            return true;
        }
        let c = self.column_of(self.wrap(x));
        self.columns(xlo, xhi).any(|(k, _)| k == c)
    }

    /// Run `f` and return, beside its result, the x range (unwrapped) spanned by every
    /// search of a deposit ([`Self::for_each_in_box`], [`Self::for_each_near`],
    /// [`Self::fall_distance_within`]) that `f` made on this thread: what a settling that
    /// reads the deposit only through those searches read of it, for
    /// [`Self::search_visits`] (an empty range, +∞ to −∞, when it searched nothing).
    /// Nested calls are fine: an enclosing call's range includes the inner one's.
    pub fn searches_of<R>(f: impl FnOnce() -> R) -> (R, (f64, f64)) {
        // The enclosing range is widened by this one even when `f` unwinds: a pool's
        // worker that ran a panicking job stolen while it waited goes on with its own
        // searches, whose range must still hold everything they read.
        struct Merge((f64, f64));
        impl Drop for Merge {
            fn drop(&mut self) {
                let outer = self.0;
                SEARCHED.with(|s| {
                    let inner = s.get();
                    s.set((outer.0.min(inner.0), outer.1.max(inner.1)));
                });
            }
        }
        let merge = Merge(SEARCHED.with(|s| s.replace(NO_SEARCH)));
        let r = f();
        let inner = SEARCHED.with(|s| s.get());
        drop(merge);
        (r, inner)
    }

    /// The smallest of `f(chunk)` over chunks of `items` that cover them all, each chunk
    /// searched on any thread of the pool, with this thread's searched range
    /// ([`Self::searches_of`]) widened by every chunk's. `f` must return the smallest of a
    /// per-item value (a fall distance, a turning angle) so that the answer does not
    /// depend on how the items are chunked: the minimum of a set of floats is the same in
    /// any order, so the result is the sequential one, bit for bit, on any number of
    /// threads. Split only for at least [`SPLIT_DISCS`] items, on a pool of more than one
    /// thread, on a thread of the pool (from outside it, each split would be a job
    /// injected into the pool and waited for, which costs as much as the searches it
    /// splits, and the calling thread's CPU clock would miss them), and off the lanes'
    /// threads.
    pub fn min_over<T: Sync>(items: &[T], f: impl Fn(&[T]) -> f64 + Sync) -> f64 {
        Self::min_over_sized(items, items.len(), f)
    }

    /// [`Self::min_over`] over items that each stand for several discs (groups of a
    /// fragment's discs), `discs` in all: split as a fragment of that many discs would be,
    /// in shares of as many discs.
    pub fn min_over_sized<T: Sync>(
        items: &[T],
        discs: usize,
        f: impl Fn(&[T]) -> f64 + Sync,
    ) -> f64 {
        use rayon::prelude::*;
        // The size first: most fragments are small, and this is on the settling's path.
        if discs < SPLIT_DISCS
            || rayon::current_thread_index().is_none()
            || !SPLITS.with(|s| s.get())
        {
            return f(items);
        }
        let threads = rayon::current_num_threads();
        if threads < 2 {
            return f(items);
        }
        let per_item = (discs / items.len().max(1)).max(1);
        let chunk = (items.len() / (4 * threads))
            .max(SPLIT_CHUNK / per_item)
            .max(1);
        let (best, (lo, hi)) = items
            .par_chunks(chunk)
            .map(|c| {
                let (m, range) = Self::searches_of(|| f(c));
                (m, range)
            })
            .reduce(
                || (f64::INFINITY, NO_SEARCH),
                |(a, (alo, ahi)), (b, (blo, bhi))| (a.min(b), (alo.min(blo), ahi.max(bhi))),
            );
        if lo <= hi {
            note_search(lo, hi);
        }
        best
    }

    /// Run `f` with [`Self::min_over`] never splitting on this thread (a lane's: it holds
    /// a core of its own already).
    pub fn without_splitting<R>(f: impl FnOnce() -> R) -> R {
        // Restored on unwinding too: the thread may go on (a pool's worker).
        struct Restore(bool);
        impl Drop for Restore {
            fn drop(&mut self) {
                SPLITS.with(|s| s.set(self.0));
            }
        }
        let _restore = Restore(SPLITS.with(|s| s.replace(false)));
        f()
    }

    /// Has a disc been inserted, since the deposit held `len` discs, into a column that a
    /// search over [xlo, xhi] visits? The same answer as [`Self::search_visits`] over the
    /// discs `len..`, in the number of columns the range covers rather than the number of
    /// discs added (not finite, or as wide as the container: yes).
    pub fn changed_since(&self, xlo: f64, xhi: f64, len: usize) -> bool {
        if !(xlo.is_finite() && xhi.is_finite()) || xhi - xlo >= self.width {
            return true;
        }
        self.columns(xlo, xhi)
            .any(|(c, _)| self.col_stamp[c] as usize > len)
    }

    /// The highest point (y + r) of the discs in the columns covering [xlo, xhi]
    /// (unwrapped), 0 if none: every disc a disc falling straight down within that range
    /// can meet lies below it. A search ([`Self::searches_of`]).
    pub fn top_over(&self, xlo: f64, xhi: f64) -> f64 {
        note_search(xlo, xhi);
        if !(xlo.is_finite() && xhi.is_finite()) || xhi - xlo >= self.width {
            return self.top;
        }
        self.columns(xlo, xhi)
            .fold(0.0, |t, (c, _)| t.max(self.col_top[c]))
    }

    /// Columns covering [xlo, xhi] (unwrapped): (wrapped column, x shift of its images).
    #[inline]
    fn columns(&self, xlo: f64, xhi: f64) -> impl Iterator<Item = (usize, f64)> + '_ {
        let c0 = floor_i64(xlo / self.cell);
        let c1 = floor_i64(xhi / self.cell);
        // A range wider than the container visits a column more than once, each time
        // with another periodic image: every image within the range is handed back.
        let n = self.ncol as i64;
        (c0..=c1).map(move |cu| {
            let c = cu.rem_euclid(n);
            (c as usize, (cu.div_euclid(n)) as f64 * self.width)
        })
    }

    /// Is every disc of the columns covering [xlo, xhi] (x unwrapped) below `ylo` (as the
    /// columns' tops bound them)? Then [`Self::for_each_in_box`] over any box inside
    /// [xlo, xhi] × [ylo, ∞) visits nothing: a search ([`Self::searches_of`]) over a
    /// whole group of boxes at once. No (without looking) for a range not finite or as
    /// wide as the container.
    #[inline]
    pub fn is_clear_from(&self, xlo: f64, xhi: f64, ylo: f64) -> bool {
        if !(xlo.is_finite() && xhi.is_finite() && ylo.is_finite()) || xhi - xlo >= self.width {
            return false;
        }
        note_search(xlo, xhi);
        self.columns(xlo, xhi).all(|(c, _)| self.col_top[c] < ylo)
    }

    /// Visit every disc whose centre lies in the box [x ± reach] × [y ± reach] (x: the
    /// columns covering the range), as (index, image x, disc).
    #[inline]
    pub fn for_each_near(&self, x: f64, y: f64, reach: f64, f: impl FnMut(u32, f64, &Disc)) {
        self.for_each_in_box(x - reach, x + reach, y - reach, y + reach, f)
    }

    /// Visit every disc of the columns covering [xlo, xhi] (x unwrapped) whose centre
    /// height is in [ylo, yhi], as (index, image x, disc).
    #[inline]
    pub fn for_each_in_box(
        &self,
        xlo: f64,
        xhi: f64,
        ylo: f64,
        yhi: f64,
        mut f: impl FnMut(u32, f64, &Disc),
    ) {
        note_search(xlo, xhi);
        for (c, shift) in self.columns(xlo, xhi) {
            if self.col_top[c] < ylo {
                continue; // every disc of the column is below ylo
            }
            let column = &self.columns[c];
            let mut k = upper_bound(column, yhi);
            while k > 0 {
                k -= 1;
                let (d, j) = &column[k];
                if d.y < ylo {
                    break;
                }
                f(*j, d.x + shift, d);
            }
        }
    }

    /// How far a disc (x, y, r) falls straight down before it touches a deposited disc or
    /// the floor: the smallest fall distance of [`fall_disc_disc`] and [`fall_disc_floor`]
    /// over all discs. Rows are scanned from the top down and the scan of a column stops
    /// as soon as no disc in a lower row could stop the disc higher than the best so far.
    ///
    /// [`fall_disc_disc`]: crate::offlattice::contact::fall_disc_disc
    /// [`fall_disc_floor`]: crate::offlattice::contact::fall_disc_floor
    pub fn fall_distance(&self, x: f64, y: f64, r: f64) -> f64 {
        self.fall_distance_within(x, y, r, f64::INFINITY)
    }

    /// [`Self::fall_distance`] if it is below `best`, else `best`: the columns and rows
    /// that cannot stop the disc within `best` are skipped (for the discs of a fragment,
    /// whose fall is the smallest over its discs).
    pub fn fall_distance_within(&self, x: f64, y: f64, r: f64, best: f64) -> f64 {
        use crate::core::tolerances::CONTACT_TOL;
        use crate::offlattice::contact::{fall_disc_disc, fall_disc_floor};
        let mut best = best.min(fall_disc_floor(y, r).unwrap_or(0.0));
        let reach = r + self.rmax;
        // The two bounds below are below the fall they guard in exact arithmetic; rounded,
        // a fall can come out a few ulps under its bound. A candidate is skipped only when
        // its bound clears `best` by more than that, so a skipped fall is never below
        // `best`: the result is then the least fall over every candidate, whatever `best`
        // came in with, and a fragment's fall is the same in any order of its discs
        // (`Deposit::min_over`). Thousands of ulps of the heights involved.
        let slack = FALL_BOUND_SLACK * (y.abs() + reach + 1.0);
        note_search(x - reach, x + reach);
        for (c, shift) in self.columns(x - reach, x + reach) {
            // Nothing in this column is higher than col_top: the disc falls at least
            // (y - r) - col_top before it can touch any of it.
            if y - r - self.col_top[c] - slack >= best {
                continue;
            }
            // Only discs with centre at most y (+ tolerance) can be met on the way down.
            let column = &self.columns[c];
            let mut k = upper_bound(column, y + CONTACT_TOL);
            while k > 0 {
                k -= 1;
                let d = &column[k].0;
                // The highest centre height at which the disc can rest on this disc, or on
                // any lower one, is d.y + reach.
                if y - (d.y + reach) - slack >= best {
                    break;
                }
                if let Some(t) = fall_disc_disc(x - (d.x + shift), y, r, d.y, d.r) {
                    if t < best {
                        best = t;
                    }
                }
            }
        }
        best
    }

    /// Every pair (j, k) of discs whose gap is below `tol` and that touch directly, not
    /// through the periodic boundary; each pair once, in a fixed order (by column, then
    /// height). A sweep of each column against itself and its right neighbour, both
    /// sorted by height: linear in the number of discs, columns in parallel.
    pub fn touching_pairs(&self, tol: f64) -> Vec<(u32, u32)> {
        use rayon::prelude::*;
        let reach = 2.0 * self.rmax + tol;
        let per_column: Vec<Vec<(u32, u32)>> = (0..self.ncol)
            .into_par_iter()
            .map(|c| {
                let mut out = Vec::new();
                let a = &self.columns[c];
                for (i, (d, j)) in a.iter().enumerate() {
                    for (e, k) in &a[i + 1..] {
                        if e.y - d.y > reach {
                            break;
                        }
                        if touches(d, e, 0.0, tol) {
                            out.push((*j, *k));
                        }
                    }
                }
                if c + 1 < self.ncol {
                    pairs_between(a, &self.columns[c + 1], 0.0, reach, tol, &mut out);
                }
                out
            })
            .collect();
        per_column.concat()
    }
}

/// Do `a` and `b` (its x shifted by `shift`) have a gap below `tol`?
#[inline]
fn touches(a: &Disc, b: &Disc, shift: f64, tol: f64) -> bool {
    let (dx, dy) = (b.x + shift - a.x, b.y - a.y);
    let rr = a.r + b.r + tol;
    dx * dx + dy * dy < rr * rr && (dx * dx + dy * dy).sqrt() - (a.r + b.r) < tol
}

/// Every pair of a disc of column `a` and one of column `b` (x shifted by `shift`), both
/// sorted by height, with a gap below `tol`: a sweep in height, within `reach` of each other.
fn pairs_between(
    a: &[(Disc, u32)],
    b: &[(Disc, u32)],
    shift: f64,
    reach: f64,
    tol: f64,
    out: &mut Vec<(u32, u32)>,
) {
    let mut lo = 0;
    for (d, j) in a {
        while lo < b.len() && b[lo].0.y < d.y - reach {
            lo += 1;
        }
        for (e, k) in &b[lo..] {
            if e.y - d.y > reach {
                break;
            }
            if touches(d, e, shift, tol) {
                out.push((*j, *k));
            }
        }
    }
}

impl Deposit {
    /// [`Self::touching_pairs`], and after them the pairs that touch through the periodic
    /// boundary (a disc of the last column of the grid and one of the first, x shifted by
    /// W), each once.
    pub fn touching_pairs_periodic(&self, tol: f64) -> Vec<(u32, u32)> {
        let mut out = self.touching_pairs(tol);
        if self.ncol < 2 {
            // One grid column as wide as the container: W >= 2 rmax + 2 tol, so no disc
            // touches another's periodic image closer than its own (the scene's width
            // check keeps W far larger).
            return out;
        }
        let reach = 2.0 * self.rmax + tol;
        let (a, b) = (&self.columns[self.ncol - 1], &self.columns[0]);
        pairs_between(a, b, self.width, reach, tol, &mut out);
        out
    }
}

/// Index of the first disc of a column (sorted by centre height) above height `y`:
/// galloping back from the top, where the searches of the settling rule happen, then a
/// binary search.
#[inline]
fn upper_bound(column: &[(Disc, u32)], y: f64) -> usize {
    let n = column.len();
    let mut step = 1;
    let mut hi = n;
    let mut lo = n;
    while lo > 0 {
        let probe = lo.saturating_sub(step);
        if column[probe].0.y <= y {
            lo = probe + 1;
            break;
        }
        hi = probe;
        lo = probe;
        step *= 2;
    }
    // Every disc below lo - 1 is at most y, column[hi..] are above it.
    let lo = lo.saturating_sub(1).min(hi);
    lo + column[lo..hi].partition_point(|e| e.0.y <= y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upper_bound_equals_a_plain_binary_search() {
        let mut rng = crate::core::rng::Rng::new(4, 0);
        for n in 0..70 {
            // Heights with many repeats, sorted.
            let mut col: Vec<(Disc, u32)> = (0..n)
                .map(|k| {
                    (
                        Disc {
                            x: 0.0,
                            y: (rng.below(20) as f64) * 0.5,
                            r: 1.0,
                        },
                        k,
                    )
                })
                .collect();
            col.sort_by(|a, b| a.0.y.total_cmp(&b.0.y));
            for q in -2..25 {
                let y = q as f64 * 0.5;
                for y in [y, y + 0.25] {
                    assert_eq!(
                        upper_bound(&col, y),
                        col.partition_point(|e| e.0.y <= y),
                        "n {n} y {y}"
                    );
                }
            }
        }
    }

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

    /// A deposit of random discs, and a random generator to query it with.
    fn random_deposit(n: usize) -> (Deposit, crate::core::rng::Rng) {
        let mut d = Deposit::new(50.0, 1.2);
        let mut rng = crate::core::rng::Rng::new(9, 0);
        for _ in 0..n {
            d.insert(
                rng.uniform() * 50.0,
                rng.uniform() * 30.0,
                0.5 + 0.7 * rng.uniform(),
            );
        }
        (d, rng)
    }

    #[test]
    fn changed_since_is_the_search_visits_of_the_discs_added_since() {
        // Brute force: the discs len.. whose column a search over the range visits.
        let (d, mut rng) = random_deposit(300);
        for _ in 0..400 {
            let xlo = -60.0 + 170.0 * rng.uniform();
            let xhi = xlo + 30.0 * rng.uniform();
            let len = (rng.uniform() * 301.0) as usize;
            let brute = (len..d.len()).any(|j| d.search_visits(xlo, xhi, j as u32));
            assert_eq!(
                d.changed_since(xlo, xhi, len),
                brute,
                "[{xlo}, {xhi}] since {len}"
            );
        }
        assert!(
            d.changed_since(0.0, 50.0, 300),
            "as wide as the container: yes"
        );
        assert!(
            d.changed_since(f64::INFINITY, f64::NEG_INFINITY, 300),
            "nothing searched: yes"
        );
    }

    #[test]
    fn top_over_is_the_highest_point_of_the_discs_its_columns_hold() {
        // Brute force over the discs a search of the range returns (it reads whole columns).
        let (d, mut rng) = random_deposit(200);
        for _ in 0..300 {
            let xlo = -60.0 + 170.0 * rng.uniform();
            let xhi = xlo + 20.0 * rng.uniform();
            let mut brute: f64 = 0.0;
            d.for_each_in_box(xlo, xhi, f64::NEG_INFINITY, f64::INFINITY, |_, _, disc| {
                brute = brute.max(disc.y + disc.r)
            });
            assert_eq!(d.top_over(xlo, xhi), brute, "[{xlo}, {xhi}]");
        }
    }

    #[test]
    fn searches_of_spans_every_search_and_nests() {
        let (d, _) = random_deposit(50);
        let ((_, inner), outer) = Deposit::searches_of(|| {
            d.fall_distance(10.0, 40.0, 1.0);
            Deposit::searches_of(|| d.for_each_near(30.0, 5.0, 2.0, |_, _, _| {}))
        });
        assert_eq!(inner, (28.0, 32.0));
        assert_eq!(
            outer,
            (10.0 - 2.2, 32.0),
            "the enclosing range holds the inner one"
        );
        let (_, none) = Deposit::searches_of(|| ());
        assert_eq!(none, NO_SEARCH);
    }
}
