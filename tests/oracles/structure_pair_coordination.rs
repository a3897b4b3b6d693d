//! Pair correlation and coordination numbers on structures with a known answer: uniform
//! random points and a random sequential adsorption of discs (g → 1 at large r, g = 0
//! inside the exclusion distance), a hexagonal crystal (6 contacts per interior disc,
//! g's first peak at the lattice spacing) and a square crystal (4).

use crumble::core::rng::Rng;
use crumble::core::tolerances::CONTACT_TOL;
use crumble::offlattice::model::deposit::Disc;
use crumble::offlattice::structure::{coordination, pair_correlation, Snapshot};

fn mean_g(pc: &pair_correlation::PairCorrelation, lo: f64, hi: f64) -> f64 {
    let v: Vec<f64> =
        pc.g.iter()
            .filter(|p| p.0 >= lo && p.0 < hi)
            .map(|p| p.1)
            .collect();
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn uniform_random_points_have_g_one() {
    // 40 000 tiny discs uniformly in 200 × 400: an ideal gas, g = 1 at every r (the slab
    // edges corrected by the circle's inside fraction).
    let mut rng = Rng::new(5, 0);
    let discs: Vec<Disc> = (0..40_000)
        .map(|_| Disc {
            x: rng.uniform() * 200.0,
            y: rng.uniform() * 400.0,
            r: 0.01,
        })
        .collect();
    let s = Snapshot::from_discs(200.0, discs);
    let pc = pair_correlation::of_snapshot(&s, 40.0);
    for (lo, hi) in [(1.0, 5.0), (5.0, 15.0), (15.0, 40.0)] {
        let g = mean_g(&pc, lo, hi);
        assert!((g - 1.0).abs() < 0.02, "g over [{lo}, {hi}) = {g}");
    }
}

#[test]
fn random_sequential_adsorption_of_discs_has_g_zero_inside_contact_and_one_far() {
    // Random sequential adsorption of discs of radius 1 (brute-force rejection on a cell
    // list) at area fraction ~0.4 in a periodic 160 × 320 box.
    let (w, h) = (160.0, 320.0);
    let mut rng = Rng::new(9, 1);
    let cell = 2.0;
    let (nx, ny) = ((w / cell) as usize, (h / cell) as usize);
    let mut cells: Vec<Vec<(f64, f64)>> = vec![Vec::new(); nx * ny];
    let mut discs = Vec::new();
    for _ in 0..200_000 {
        let (x, y) = (rng.uniform() * w, 1.0 + rng.uniform() * (h - 2.0));
        let (cx, cy) = ((x / cell) as i64, (y / cell) as i64);
        let mut free = true;
        'scan: for dx in -1..=1 {
            for dy in -1..=1 {
                let (i, j) = ((cx + dx).rem_euclid(nx as i64), cy + dy);
                if j < 0 || j >= ny as i64 {
                    continue;
                }
                for &(px, py) in &cells[j as usize * nx + i as usize] {
                    let ddx = (x - px) - w * ((x - px) / w).round();
                    if ddx * ddx + (y - py).powi(2) < 4.0 {
                        free = false;
                        break 'scan;
                    }
                }
            }
        }
        if free {
            cells[cy as usize * nx + cx as usize].push((x, y));
            discs.push(Disc { x, y, r: 1.0 });
        }
    }
    let phi = discs.len() as f64 * std::f64::consts::PI / (w * h);
    assert!(phi > 0.35, "RSA reached {phi}");
    let s = Snapshot::from_discs(w, discs);
    let pc = pair_correlation::of_snapshot(&s, 30.0);
    assert!(pc.g.iter().filter(|p| p.0 < 1.95).all(|p| p.1 == 0.0));
    // A contact peak just above 2, then g → 1.
    assert!(mean_g(&pc, 2.0, 2.2) > 1.3, "{}", mean_g(&pc, 2.0, 2.2));
    let far = mean_g(&pc, 8.0, 30.0);
    assert!((far - 1.0).abs() < 0.02, "g at large r = {far}");
}

/// Hexagonal crystal of touching discs of radius 1: rows √3 apart, every other row shifted
/// by 1; `cols` discs per row fill the periodic width 2·cols.
fn hexagonal(cols: usize, rows: usize) -> Vec<Disc> {
    let mut v = Vec::new();
    for j in 0..rows {
        for i in 0..cols {
            v.push(Disc {
                x: 2.0 * i as f64 + if j % 2 == 1 { 1.0 } else { 0.0 } + 0.5,
                y: 1.0 + j as f64 * 3f64.sqrt(),
                r: 1.0,
            });
        }
    }
    v
}

#[test]
fn hexagonal_crystal_has_six_contacts_per_interior_disc() {
    let s = Snapshot::from_discs(60.0, hexagonal(30, 60));
    let c = coordination::of_snapshot(&s, CONTACT_TOL);
    assert!(c.discs > 500);
    assert_eq!(c.histogram[6] as usize, c.discs, "{:?}", c.histogram);
    assert_eq!(c.mean, 6.0);
    // g's first shell sits at the spacing 2 (rounding puts the diagonal neighbours at
    // 2 − 2e-16, one bin down), the next at 2√3.
    let pc = pair_correlation::of_snapshot(&s, 8.0);
    let first = pc.g.iter().find(|p| p.1 > 0.0).unwrap();
    assert!((first.0 - 2.0).abs() < 0.05, "first shell at {}", first.0);
    assert!(mean_g(&pc, 2.1, 3.4) == 0.0 && mean_g(&pc, 3.44, 3.5) > 1.0);
}

#[test]
fn square_crystal_has_four_contacts_and_a_gap_above_tolerance_breaks_them() {
    let mut discs = Vec::new();
    for i in 0..30 {
        for j in 0..60 {
            discs.push(Disc {
                x: 2.0 * i as f64 + 1.0,
                y: 2.0 * j as f64 + 1.0,
                r: 1.0,
            });
        }
    }
    let c = coordination::of_snapshot(&Snapshot::from_discs(60.0, discs.clone()), CONTACT_TOL);
    assert_eq!(c.histogram[4] as usize, c.discs);
    // Shrink every disc by 1e-8 (gaps 2e-8, above the 1e-9 tolerance): no contacts left;
    // a tolerance of 1e-7 finds them again.
    for d in &mut discs {
        d.r -= 1e-8;
    }
    let s = Snapshot::from_discs(60.0, discs);
    assert_eq!(coordination::of_snapshot(&s, CONTACT_TOL).mean, 0.0);
    assert_eq!(coordination::of_snapshot(&s, 1e-7).mean, 4.0);
}

#[test]
fn inside_fraction_matches_counting_points_on_the_circle() {
    for &(y, r, a, b) in &[
        (5.0, 3.0, 4.0, 20.0),
        (5.0, 10.0, 0.0, 8.0),
        (1.0, 0.5, 0.0, 2.0),
    ] {
        let n = 100_000;
        let inside = (0..n)
            .filter(|k| {
                let t = (*k as f64 + 0.5) / n as f64 * std::f64::consts::TAU;
                let yy = y + r * t.sin();
                yy >= a && yy <= b
            })
            .count();
        let f = pair_correlation::inside_fraction(y, r, a, b);
        assert!(
            (f - inside as f64 / n as f64).abs() < 1e-4,
            "{f} vs {inside}"
        );
    }
}
