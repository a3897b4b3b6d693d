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
use crate::io::output::{write_atomic, Picture};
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
    parse_lattice(&std::fs::read(path)?)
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
