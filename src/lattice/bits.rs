//! The lattice as a bitset: one bit per site, row-major, row 0 the floor.

/// A `width × rows` lattice, one bit per site. Row `y` is the words
/// `bits[y * words_per_row .. (y + 1) * words_per_row]`; column `x` is bit `x % 64` of word
/// `x / 64`. Bits at or past `width` in the last word of a row are always 0.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Lattice {
    pub width: u32,
    pub rows: u32,
    pub words_per_row: usize,
    pub bits: Vec<u64>,
}

impl Lattice {
    pub fn new(width: u32, rows: u32) -> Lattice {
        let words_per_row = (width as usize).div_ceil(64);
        Lattice {
            width,
            rows,
            words_per_row,
            bits: vec![0; words_per_row * rows as usize],
        }
    }

    /// A lattice holding exactly the given sites `(x, y)` (rows: highest y + 1).
    pub fn from_sites(width: u32, sites: &[(u32, u32)]) -> Lattice {
        let rows = sites.iter().map(|&(_, y)| y + 1).max().unwrap_or(0);
        let mut l = Lattice::new(width, rows);
        for &(x, y) in sites {
            assert!(x < width, "site ({x}, {y}) outside width {width}");
            l.set(x, y);
        }
        l
    }

    /// Every occupied site, row by row from the floor, each row left to right.
    pub fn sites(&self) -> Vec<(u32, u32)> {
        let mut v = Vec::new();
        for y in 0..self.rows {
            for (wi, &w) in self.row(y).iter().enumerate() {
                let mut w = w;
                while w != 0 {
                    let b = w.trailing_zeros();
                    v.push((wi as u32 * 64 + b, y));
                    w &= w - 1;
                }
            }
        }
        v
    }

    #[inline]
    pub fn row(&self, y: u32) -> &[u64] {
        let s = y as usize * self.words_per_row;
        &self.bits[s..s + self.words_per_row]
    }

    #[inline]
    pub fn row_mut(&mut self, y: u32) -> &mut [u64] {
        let s = y as usize * self.words_per_row;
        &mut self.bits[s..s + self.words_per_row]
    }

    /// Is site (x, y) occupied? Sites above the top row are empty.
    #[inline]
    pub fn get(&self, x: u32, y: u32) -> bool {
        if y >= self.rows || x >= self.width {
            return false;
        }
        let w = self.bits[y as usize * self.words_per_row + (x / 64) as usize];
        (w >> (x % 64)) & 1 == 1
    }

    /// Occupy site (x, y), growing the lattice if y is above its top row.
    #[inline]
    pub fn set(&mut self, x: u32, y: u32) {
        debug_assert!(x < self.width);
        self.ensure_rows(y + 1);
        self.bits[y as usize * self.words_per_row + (x / 64) as usize] |= 1 << (x % 64);
    }

    /// Grow to at least `rows` rows (new rows empty).
    pub fn ensure_rows(&mut self, rows: u32) {
        if rows > self.rows {
            self.bits.resize(rows as usize * self.words_per_row, 0);
            self.rows = rows;
        }
    }

    /// Drop empty rows at the top and release spare capacity.
    pub fn trim(&mut self) {
        while self.rows > 0 && self.row(self.rows - 1).iter().all(|&w| w == 0) {
            self.rows -= 1;
        }
        self.bits.truncate(self.rows as usize * self.words_per_row);
        self.bits.shrink_to_fit();
    }

    /// Occupy `len` sites of row `y` from column `x` rightwards, wrapping around the
    /// periodic side (`x < width`, `len <= width`). Returns how many of them were already
    /// occupied (0 in a valid deposit).
    #[inline]
    pub fn set_run_wrapping(&mut self, x: u32, y: u32, len: u32) -> u32 {
        let w = self.width;
        debug_assert!(x < w && len <= w);
        let row = self.row_mut(y);
        if x + len <= w {
            set_range(row, x as usize, (x + len) as usize)
        } else {
            set_range(row, x as usize, w as usize) + set_range(row, 0, (x + len - w) as usize)
        }
    }

    /// Number of occupied sites.
    pub fn count(&self) -> u64 {
        self.bits.iter().map(|w| w.count_ones() as u64).sum()
    }

    /// Number of occupied sites of each row.
    pub fn row_counts(&self) -> Vec<u32> {
        self.bits
            .chunks_exact(self.words_per_row.max(1))
            .take(self.rows as usize)
            .map(|r| r.iter().map(|w| w.count_ones()).sum())
            .collect()
    }

    /// Height of each column: its top occupied row + 1 (0 for an empty column).
    pub fn column_heights(&self) -> Vec<u32> {
        let mut h = vec![0u32; self.width as usize];
        let mut unknown = self.width as usize;
        for y in (0..self.rows).rev() {
            if unknown == 0 {
                break;
            }
            for (wi, &w) in self.row(y).iter().enumerate() {
                let mut w = w;
                while w != 0 {
                    let x = wi * 64 + w.trailing_zeros() as usize;
                    if h[x] == 0 {
                        h[x] = y + 1;
                        unknown -= 1;
                    }
                    w &= w - 1;
                }
            }
        }
        h
    }
}

/// Set bits `[a, b)` of a row; returns how many were set already.
#[inline]
pub fn set_range(row: &mut [u64], a: usize, b: usize) -> u32 {
    let mut already = 0;
    let mut p = a;
    while p < b {
        let wi = p / 64;
        let lo = p % 64;
        let hi = (b - wi * 64).min(64);
        let mask = mask_bits(lo, hi);
        already += (row[wi] & mask).count_ones();
        row[wi] |= mask;
        p = wi * 64 + hi;
    }
    already
}

/// Bits `[lo, hi)` of a word, `lo < hi <= 64`.
#[inline]
pub fn mask_bits(lo: usize, hi: usize) -> u64 {
    let upper = if hi == 64 { !0u64 } else { (1u64 << hi) - 1 };
    upper & (!0u64 << lo)
}

/// Is any bit of `[a, b)` set?
#[inline]
pub fn any_in(row: &[u64], a: usize, b: usize) -> bool {
    let mut p = a;
    while p < b {
        let wi = p / 64;
        let lo = p % 64;
        let hi = (b - wi * 64).min(64);
        if row[wi] & mask_bits(lo, hi) != 0 {
            return true;
        }
        p = wi * 64 + hi;
    }
    false
}

/// First set bit at or after `p`, or `end` if none before `end`.
#[inline]
pub fn next_one(row: &[u64], p: usize, end: usize) -> usize {
    next_bit::<false>(row, p, end)
}

/// First clear bit at or after `p`, or `end` if none before `end`.
#[inline]
pub fn next_zero(row: &[u64], p: usize, end: usize) -> usize {
    next_bit::<true>(row, p, end)
}

/// First bit at or after `p` that is set (`CLEAR` false) or clear (`CLEAR` true), or `end`.
#[inline]
fn next_bit<const CLEAR: bool>(row: &[u64], p: usize, end: usize) -> usize {
    if p >= end {
        return end;
    }
    let word = |wi: usize| if CLEAR { !row[wi] } else { row[wi] };
    let mut wi = p / 64;
    let mut w = word(wi) & (!0u64 << (p % 64));
    loop {
        if w != 0 {
            return (wi * 64 + w.trailing_zeros() as usize).min(end);
        }
        wi += 1;
        if wi * 64 >= end {
            return end;
        }
        w = word(wi);
    }
}
