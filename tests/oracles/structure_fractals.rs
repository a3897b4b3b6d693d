//! The dimension estimators of `offlattice::structure` on arrangements of discs whose
//! dimension is known in closed form: a filled square (2), a line (1), the Sierpinski
//! gasket of Pascal's triangle mod 2 (ln 3 / ln 2) and the Sierpinski carpet (ln 8 / ln 3).
//! The exact box counts are counted by hand from the construction (3^(k−m) blocks of a
//! level-k gasket at box size 2^m sites, …), not by the code under test.

use crumble::offlattice::model::deposit::Disc;
use crumble::offlattice::structure::{boxcount, mass_radius, sandbox, Snapshot};

/// Discs of radius 1 centred at (2i + 1, 2j + 1) for the given sites (i, j): neighbouring
/// sites touch, each disc lies inside its own 2 × 2 cell.
fn discs_at(sites: impl IntoIterator<Item = (i64, i64)>) -> Vec<Disc> {
    sites
        .into_iter()
        .map(|(i, j)| Disc {
            x: 2.0 * i as f64 + 1.0,
            y: 2.0 * j as f64 + 1.0,
            r: 1.0,
        })
        .collect()
}

/// Sites (i, j) of the level-k gasket: 0 ≤ i ≤ j < 2^k with C(j, i) odd, i.e. i & j == i.
fn gasket(k: u32) -> Vec<(i64, i64)> {
    let n = 1i64 << k;
    let mut v = Vec::new();
    for j in 0..n {
        for i in 0..=j {
            if i & j == i {
                v.push((i, j));
            }
        }
    }
    v
}

/// Sites of the level-k Sierpinski carpet (no base-3 digit position with both digits 1).
fn in_carpet(mut i: i64, mut j: i64) -> bool {
    while i > 0 || j > 0 {
        if i % 3 == 1 && j % 3 == 1 {
            return false;
        }
        i /= 3;
        j /= 3;
    }
    true
}

#[test]
fn filled_square_has_box_dimension_two() {
    // 64 × 64 sites: W = 128, slab [0, 128]. Every box of side ≥ 2 meets a disc (the holes
    // between four discs are smaller than that), so N(ε) = (W/ε) · ceil(128/ε) exactly.
    let sites = (0..64).flat_map(|i| (0..64).map(move |j| (i, j)));
    let discs = discs_at(sites);
    for m in 1..=6 {
        let eps = (1u32 << m) as f64;
        let n = boxcount::box_count(&discs, 128.0, 0.0, 128.0, eps);
        assert_eq!(n, (128 / (1 << m)) * (128 / (1 << m)), "eps {eps}");
    }
    let bc = boxcount::box_counting(&discs, 128.0, (0.0, 128.0), 2.0, 16.0);
    let f = bc.fit.unwrap();
    assert!((f.slope - 2.0).abs() < 0.06, "fitted {f:?}");
}

#[test]
fn line_of_discs_has_box_dimension_one() {
    // A row of 256 touching discs filling the periodic width W = 512 at the bottom of the
    // slab: one row of boxes at every ε ≥ 2, N = W / ε.
    let discs = discs_at((0..256).map(|i| (i, 0)));
    for m in 1..=7 {
        let eps = (1u32 << m) as f64;
        assert_eq!(
            boxcount::box_count(&discs, 512.0, 0.0, 512.0, eps),
            512 >> m,
            "eps {eps}"
        );
    }
    let bc = boxcount::box_counting(&discs, 512.0, (0.0, 512.0), 2.0, 64.0);
    assert!((bc.fit.unwrap().slope - 1.0).abs() < 0.03, "{:?}", bc.fit);
    // Below a disc each disc is itself a solid: the local slope tends to 2 (within the
    // perimeter correction at ε = r/4).
    assert!(bc.local_slopes[0].1 > 1.6, "{:?}", bc.local_slopes);
}

#[test]
fn sierpinski_gasket_box_counts_are_powers_of_three() {
    let k = 8;
    let discs = discs_at(gasket(k));
    let w = 2.0 * (1u64 << k) as f64;
    let mut pts = Vec::new();
    for m in 0..=k {
        let eps = 2.0 * (1u64 << m) as f64;
        let n = boxcount::box_count(&discs, w, 0.0, w, eps);
        assert_eq!(n, 3u64.pow(k - m), "boxes of {m} levels");
        pts.push((eps, n as f64));
    }
    let ln3_ln2 = 3f64.ln() / 2f64.ln();
    let fit = crumble::offlattice::structure::fit_loglog(&pts, 2.0, w).unwrap();
    assert!((-fit.slope - ln3_ln2).abs() < 1e-9, "{fit:?}");
    // Boxes not aligned with the construction (ε = √2^n, adjusted to divide W): still
    // within a few hundredths over the fractal range.
    let bc = boxcount::box_counting(&discs, w, (0.0, w), 4.0, 128.0);
    assert!(
        (bc.fit.unwrap().slope - ln3_ln2).abs() < 0.05,
        "{:?}",
        bc.fit
    );
}

/// Radius of gyration of the level-k gasket of discs, from its self-similarity alone:
/// G_k = G_{k−1} ∪ (G_{k−1} + (0, h)) ∪ (G_{k−1} + (h, h)), h = 2^k length units
/// (2^{k−1} sites of spacing 2), whose three offsets have variance 4h²/9 about their mean;
/// G_0 is one disc of radius 1 (R_g² = 1/2).
fn gasket_rg(k: u32) -> f64 {
    let mut rg2 = 0.5;
    for level in 1..=k {
        let h = (1u64 << level) as f64; // 2^{level-1} sites × 2
        rg2 += 4.0 * h * h / 9.0;
    }
    rg2.sqrt()
}

fn gasket_snapshot(levels: std::ops::RangeInclusive<u32>, width: f64, x_shift: f64) -> Snapshot {
    let mut s = Snapshot::from_discs(width, Vec::new());
    let mut y0 = 0.0;
    for (f, k) in levels.enumerate() {
        for d in discs_at(gasket(k)) {
            s.discs.push(Disc {
                x: (d.x + x_shift).rem_euclid(width),
                y: d.y + y0,
                r: 1.0,
            });
            s.fragment.push(f as i64);
        }
        y0 += 2.0 * (1u64 << k) as f64 + 10.0;
    }
    s
}

#[test]
fn mass_radius_of_sierpinski_fragments_gives_ln3_over_ln2() {
    // One fragment per level 1..=8 (masses 3^k), the last straddling the periodic side.
    let s = gasket_snapshot(1..=8, 2048.0, 1900.0);
    let frags = mass_radius::fragments(&s);
    assert_eq!(frags.len(), 8);
    for (f, k) in frags.iter().zip(1..=8u32) {
        assert_eq!(f.mass, 3usize.pow(k));
        assert!(
            (f.radius_of_gyration - gasket_rg(k)).abs() < 1e-9 * gasket_rg(k),
            "level {k}: {} vs {}",
            f.radius_of_gyration,
            gasket_rg(k)
        );
    }
    let mr = mass_radius::mass_radius(&frags);
    // Levels 3..=8 are the fragments of at least 10 discs; their R_g approaches 2^k only
    // asymptotically (R_g² = 1/2 + (16/27)(4^k − 1)), so the slope is within 0.02.
    let fit = mr.fit.unwrap();
    assert_eq!(fit.points, 6);
    let d = 3f64.ln() / 2f64.ln();
    assert!((fit.slope - d).abs() < 0.02, "{fit:?}");
}

#[test]
fn sandbox_and_box_counting_of_a_periodic_sierpinski_carpet() {
    // Level-4 carpet tiles (81 sites, 162 length units) 2 wide (periodic W = 324) and 6
    // high; the bulk slab is far inside. Dimension ln 8 / ln 3 = 1.893.
    let t = 81i64;
    let sites = (0..2 * t).flat_map(|i| (0..6 * t).map(move |j| (i, j)));
    let discs = discs_at(sites.filter(|&(i, j)| in_carpet(i % t, j % t)));
    let w = 324.0;
    let d = 8f64.ln() / 3f64.ln();
    // Aligned boxes of 3^m sites over whole tiles: 8^(4−m) per tile, 12 tiles.
    for m in 0..=4u32 {
        let eps = 2.0 * 3f64.powi(m as i32);
        let n = boxcount::box_count(&discs, w, 0.0, 6.0 * 162.0, eps);
        assert_eq!(n, 12 * 8u64.pow(4 - m), "boxes of {m} levels");
    }
    let s = Snapshot::from_discs(w, discs);
    let (a, b) = s.bulk_slab();
    // h = 971 + √(3/4) (tops of the discs sampled half a radius off their centres).
    assert!(
        (a - 243.0).abs() < 0.1 && (b - 729.0).abs() < 0.2,
        "{a} {b}"
    );
    // The box counting of the bulk slab: grid not aligned with the carpet.
    let bc = boxcount::of_snapshot(&s, 54.0);
    assert!((bc.fit.unwrap().slope - d).abs() < 0.03, "{:?}", bc.fit);
    // The sandbox from a diameter to 54 (two carpet levels, the holes of 9 sites inside).
    let sb = sandbox::of_snapshot(&s, 54.0);
    assert!(sb.centres > 1000);
    eprintln!("carpet: box counting {:?}\nsandbox {:?}", bc.fit, sb.fit);
    assert!((sb.fit.unwrap().slope - d).abs() < 0.04, "{:?}", sb.fit);
}

#[test]
fn sandbox_of_a_filled_slab_is_two() {
    // Square lattice of touching discs, 100 wide (periodic) and 300 high, solid fraction
    // π/4: M(R) (disc area inside R, over π) ≈ (π/4) R² from a few diameters on.
    let sites = (0..50).flat_map(|i| (0..150).map(move |j| (i, j)));
    let s = Snapshot::from_discs(100.0, discs_at(sites));
    let sb = sandbox::of_snapshot(&s, 16.0);
    assert!((sb.fit.unwrap().slope - 2.0).abs() < 0.03, "{:?}", sb.fit);
    let (r, m) = *sb.mass.last().unwrap();
    assert!(
        (m / (std::f64::consts::FRAC_PI_4 * r * r) - 1.0).abs() < 0.01,
        "M({r}) = {m}"
    );
}

#[test]
fn lens_area_matches_a_grid_integration() {
    // Area of the intersection of two circles counted on a fine grid (independent of the
    // closed form).
    for &(a, b, d) in &[
        (3.0f64, 1.0f64, 2.5f64),
        (1.0, 1.0, 1.0),
        (2.0, 1.2, 0.5),
        (5.0, 0.9, 5.5),
    ] {
        let h = 0.002;
        let mut n = 0u64;
        let (x0, x1) = (-a.max(d + b), a.max(d + b));
        let mut x = x0;
        while x < x1 {
            let mut y = -a;
            while y < a {
                if x * x + y * y < a * a && (x - d) * (x - d) + y * y < b * b {
                    n += 1;
                }
                y += h;
            }
            x += h;
        }
        let grid = n as f64 * h * h;
        let exact = sandbox::lens_area(a, b, d);
        assert!(
            (grid - exact).abs() < 0.01 * exact.max(0.1),
            "{a} {b} {d}: {grid} vs {exact}"
        );
    }
}
