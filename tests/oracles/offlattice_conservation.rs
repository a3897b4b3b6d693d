//! What the cycles conserve: the number of discs and the multiset of radii (exactly);
//! the shape of every fragment (settling is a rigid motion: the pairwise distances of its
//! discs in the old packing are those in the new one); and what a cut is: the fragments
//! are exactly the connected components of the contact graph inside each mesh cell,
//! checked against a brute-force O(N²) component search.

use crate::support;

use crumble::core::tolerances::CONTACT_TOL;
use crumble::offlattice::model::deposit::Disc;
use crumble::offlattice::model::fragments::cut;
use std::collections::BTreeMap;

fn pairwise(discs: &[(f64, f64, f64)]) -> Vec<f64> {
    let mut out = Vec::new();
    for i in 0..discs.len() {
        for j in i + 1..discs.len() {
            out.push(
                ((discs[i].0 - discs[j].0).powi(2) + (discs[i].1 - discs[j].1).powi(2)).sqrt(),
            );
        }
    }
    out
}

#[test]
fn cycles_conserve_discs_radii_and_fragment_shapes() {
    for fields in [
        "discs: 3000, width: 60.0, mesh: 10.0, generations: 5, seed: 11",
        "discs: 3000, radius: Uniform(min: 0.5, max: 1.5), width: 60.0, mesh: 20.0, generations: 4, seed: 12",
    ] {
        let scene = support::offlattice(fields);
        let mut sim = support::simulation(&scene);
        let n = sim.deposit.len();
        assert_eq!(n, 3000);
        let radii = support::radii_multiset(sim.deposit.discs());
        for g in 1..=scene.generations {
            // The cut the generation will make (cut is deterministic): the fragments'
            // discs in the old packing, in settling order.
            let old = cut(&sim.deposit, scene.mesh, CONTACT_TOL).fragments;
            let mut k = 0;
            let mut worst = 0.0f64;
            let (stats, masses) = sim.generation_observed(g, &mut |s| {
                let before = &old[k];
                assert_eq!(s.world.len(), before.len(), "{fields}: g {g} fragment {k}");
                // Same radii in the same order, and (rigidity) the same pairwise distances
                // as in the old packing and as in the body frame.
                for (a, b) in s.world.iter().zip(before) {
                    assert_eq!(a.2, b.2);
                }
                let d_new = pairwise(s.world);
                let d_old = pairwise(before);
                let d_body = pairwise(&s.fragment.discs);
                for ((a, b), c) in d_new.iter().zip(&d_old).zip(&d_body) {
                    worst = worst.max((a - b).abs());
                    assert!(
                        (a - b).abs() < 1e-9 && (a - c).abs() < 1e-9,
                        "{fields}: generation {g}, fragment {k}: distance {b} became {a}"
                    );
                }
                k += 1;
            });
            assert_eq!(k, old.len());
            assert_eq!(stats.discs, n, "{fields}: generation {g} disc count");
            assert_eq!(sim.deposit.len(), n);
            assert_eq!(support::radii_multiset(sim.deposit.discs()), radii, "{fields}: g {g} radii");
            // The mass histogram adds up to the discs and the fragments.
            let total: u64 = masses.iter().map(|(m, c)| m * c).sum();
            let count: u64 = masses.values().sum();
            assert_eq!((total, count as usize), (n as u64, stats.fragments));
            assert!(stats.fragments > 1 && stats.fragments < n, "{fields}: g {g}");
            eprintln!("{fields}: generation {g}: worst distance change {worst:e}");
        }
    }
}

/// Brute force: connected components (gap < CONTACT_TOL, no periodic images: a portion
/// never straddles the boundary) of the discs of each mesh cell, as sets of disc indices.
fn brute_fragments(discs: &[Disc], mesh: f64) -> Vec<(u64, u64, Vec<usize>)> {
    let cell = |d: &Disc| ((d.y / mesh).floor() as u64, (d.x / mesh).floor() as u64);
    let n = discs.len();
    let mut label = vec![usize::MAX; n];
    let mut out = Vec::new();
    for s in 0..n {
        if label[s] != usize::MAX {
            continue;
        }
        label[s] = s;
        let mut stack = vec![s];
        let mut members = vec![];
        while let Some(i) = stack.pop() {
            members.push(i);
            for j in 0..n {
                if label[j] == usize::MAX && cell(&discs[j]) == cell(&discs[i]) {
                    let (a, b) = (discs[i], discs[j]);
                    let dist = ((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt();
                    if dist - (a.r + b.r) < CONTACT_TOL {
                        label[j] = s;
                        stack.push(j);
                    }
                }
            }
        }
        members.sort();
        let (row, col) = cell(&discs[s]);
        out.push((row, col, members));
    }
    out
}

fn check_cut(discs: &[Disc], width: f64, mesh: f64, what: &str) {
    let mut dep = crumble::offlattice::model::deposit::Deposit::new(
        width,
        discs.iter().map(|d| d.r).fold(0.0, f64::max),
    );
    for d in discs {
        dep.insert(d.x, d.y, d.r);
    }
    let got = cut(&dep, mesh, CONTACT_TOL);
    // Identify the cut's discs by their exact coordinates.
    let index: BTreeMap<(u64, u64, u64), usize> = discs
        .iter()
        .enumerate()
        .map(|(i, d)| ((d.x.to_bits(), d.y.to_bits(), d.r.to_bits()), i))
        .collect();
    let mut got_sets: Vec<Vec<usize>> = got
        .fragments
        .iter()
        .map(|f| {
            let mut v: Vec<usize> = f
                .iter()
                .map(|&(x, y, r)| index[&(x.to_bits(), y.to_bits(), r.to_bits())])
                .collect();
            v.sort();
            v
        })
        .collect();
    let want = brute_fragments(discs, mesh);
    let cells: std::collections::BTreeSet<_> = want.iter().map(|w| (w.0, w.1)).collect();
    assert_eq!(got.portions, cells.len(), "{what}: number of portions");
    let mut want_sets: Vec<Vec<usize>> = want.iter().map(|w| w.2.clone()).collect();
    // Multiset of masses per portion, then the exact partition.
    let masses_per_cell = |sets: &[Vec<usize>]| {
        let mut m: BTreeMap<(u64, u64), Vec<usize>> = BTreeMap::new();
        for s in sets {
            let d = discs[s[0]];
            m.entry(((d.y / mesh).floor() as u64, (d.x / mesh).floor() as u64))
                .or_default()
                .push(s.len());
        }
        for v in m.values_mut() {
            v.sort();
        }
        m
    };
    assert_eq!(
        masses_per_cell(&got_sets),
        masses_per_cell(&want_sets),
        "{what}: masses per portion"
    );
    got_sets.sort();
    want_sets.sort();
    assert_eq!(
        got_sets, want_sets,
        "{what}: fragments differ from the connected components"
    );
    // Deposition order: portions bottom row first, left to right; inside a portion, by
    // lowest disc (y, then x).
    let key = |f: &Vec<(f64, f64, f64)>| {
        let low = f
            .iter()
            .copied()
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.total_cmp(&b.0)))
            .unwrap();
        (
            (low.1 / mesh).floor() as u64,
            (low.0 / mesh).floor() as u64,
            low.1,
            low.0,
        )
    };
    for w in got.fragments.windows(2) {
        let (a, b) = (key(&w[0]), key(&w[1]));
        assert!(
            (a.0, a.1) < (b.0, b.1) || ((a.0, a.1) == (b.0, b.1) && (a.2, a.3) < (b.2, b.3)),
            "{what}: fragments out of order: {a:?} before {b:?}"
        );
    }
}

#[test]
fn cut_fragments_are_the_connected_components_of_each_mesh_cell() {
    // A sedimented packing (contacts made by single discs) and the packing after two
    // cycles (contacts inside settled fragments and between them), polydisperse and
    // monodisperse.
    for fields in [
        "discs: 800, width: 24.0, mesh: 6.0, generations: 2, seed: 13",
        "discs: 800, radius: Fixed(1.0), width: 24.0, mesh: 4.0, generations: 2, seed: 14",
    ] {
        let scene = support::offlattice(fields);
        let mut sim = support::simulation(&scene);
        check_cut(
            sim.deposit.discs(),
            scene.width,
            scene.mesh,
            &format!("{fields}, g 0"),
        );
        for g in 1..=scene.generations {
            sim.generation(g);
            check_cut(
                sim.deposit.discs(),
                scene.width,
                scene.mesh,
                &format!("{fields}, g {g}"),
            );
        }
    }
}
