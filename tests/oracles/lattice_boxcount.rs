//! Box counting of the lattice model on shapes of known dimension, exactly by counts.

use crumble::lattice::analysis::{box_count, box_counts_pow2, box_dimension, bulk_slab};
use crumble::lattice::bits::Lattice;

fn filled(w: u32, h: u32) -> Lattice {
    let mut l = Lattice::new(w, h);
    for y in 0..h {
        for x in 0..w {
            l.set(x, y);
        }
    }
    l
}

#[test]
fn filled_square_has_box_dimension_2() {
    let l = filled(64, 64);
    let counts = box_counts_pow2(&l, 0, 64);
    let eps: Vec<u32> = counts.iter().map(|c| c.0).collect();
    assert_eq!(eps, vec![1, 2, 4, 8, 16, 32, 64]);
    for &(e, n) in &counts {
        assert_eq!(n, (64 / e as u64).pow(2), "eps {e}");
    }
    assert!((box_dimension(&counts) - 2.0).abs() < 1e-12);
}

#[test]
fn line_has_box_dimension_1() {
    // A horizontal line in row 5 and a vertical one in column 40, each counted alone.
    let mut h = Lattice::new(64, 64);
    let mut v = Lattice::new(64, 64);
    for i in 0..64 {
        h.set(i, 5);
        v.set(40, i);
    }
    for l in [&h, &v] {
        let counts = box_counts_pow2(l, 0, 64);
        for &(e, n) in &counts {
            assert_eq!(n, 64 / e as u64, "eps {e}");
        }
        assert!((box_dimension(&counts) - 1.0).abs() < 1e-12);
    }
}

#[test]
fn sierpinski_carpet_has_box_dimension_log8_over_log3() {
    // 3^5 = 243 sites wide (not a multiple of 64: the last word of a row is partial).
    let k = 5;
    let side = 3u32.pow(k);
    let mut l = Lattice::new(side, side);
    for y in 0..side {
        for x in 0..side {
            let (mut a, mut b, mut hole) = (x, y, false);
            while a > 0 || b > 0 {
                hole |= a % 3 == 1 && b % 3 == 1;
                a /= 3;
                b /= 3;
            }
            if !hole {
                l.set(x, y);
            }
        }
    }
    let mut counts = Vec::new();
    for j in 0..=k {
        let e = 3u32.pow(j);
        let n = box_count(&l, 0, side, e);
        assert_eq!(n, 8u64.pow(k - j), "eps {e}");
        counts.push((e, n));
    }
    let d = box_dimension(&counts);
    assert!((d - 8f64.ln() / 3f64.ln()).abs() < 1e-12, "{d}");
}

#[test]
fn box_count_is_restricted_to_the_slab_and_counts_cut_boxes() {
    // A full 32 × 40 block: slab rows [10, 30), eps 8 → 4 columns × 3 bands (the last one
    // cut to 4 rows by the top of the slab).
    let l = filled(32, 40);
    assert_eq!(box_count(&l, 10, 30, 8), 12);
    assert_eq!(box_count(&l, 10, 30, 1), 32 * 20);
    // Slab of a surface height 40: rows [10, 30).
    assert_eq!(bulk_slab(40.0), (10, 30));
    // Empty slab, slab above the lattice.
    assert_eq!(box_count(&l, 50, 60, 4), 0);
    // eps not dividing the width: 32 = 3 · 10 + 2 → 4 box columns.
    assert_eq!(box_count(&l, 0, 10, 10), 4);
}
