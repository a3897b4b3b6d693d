//! The mesh offset (`mesh_offset`, both models): the cut by an offset mesh against hand
//! counts and against a brute force that works on the translated packing; the offset 0
//! against the aligned cut; `Random` offsets reproducible from the seed, independent of
//! the number of threads and uniform over [0, l); bad values refused naming the field.

use crumble::core::rng::Rng;
use crumble::lattice::bits::Lattice;
use crumble::lattice::deposit::generation;
use crumble::lattice::fragments::{cell_row_fragments, cell_rows, cell_rows_fragments, CellMesh};
use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::model::fragments::{cut, cut_by, Mesh};
use crumble::scene::{MeshOffset, Scene};
use std::collections::{BTreeMap, HashSet};
use std::path::Path;

/// Contact gap of the hand-built packings: touching discs are exactly 2r apart, up to the
/// rounding of their coordinates (1e-15 at these sizes), far below this.
const GAP: f64 = 1e-9;

/// The fragments of a lattice cut, each as its sorted absolute sites, in deposition order.
fn lattice_cut(l: &Lattice, mesh: CellMesh) -> Vec<Vec<(u32, u32)>> {
    let mut out = Vec::new();
    for cr in cell_rows_fragments(l, mesh, 0..cell_rows(l, mesh)) {
        for i in 0..cr.len() {
            let mut s = cr.sites_in(i, mesh, l.width);
            s.sort_by_key(|&(x, y)| (y, x));
            out.push(s);
        }
    }
    out
}

/// A hand-worked lattice: a solid 8 × 4 slab, mesh 4. Aligned, it is two whole 4 × 4
/// cells: 2 fragments of 16. Offset (2, 1): cell columns [2, 6) and [6, 8) ∪ [0, 2) (the
/// second wraps), cell rows [−3, 1) (only row 0 exists) and [1, 5): 4 fragments, masses
/// 4, 4, 12, 12, in the order bottom row first, each row from the cell at x = 2; the
/// wrapped cell's rows are each one run of 4 (joined across the periodic side).
#[test]
fn lattice_offset_cut_of_a_slab_matches_the_hand_count() {
    let sites: Vec<(u32, u32)> = (0..4).flat_map(|y| (0..8).map(move |x| (x, y))).collect();
    let l = Lattice::from_sites(8, &sites);
    let aligned = lattice_cut(&l, 4.into());
    assert_eq!(aligned.iter().map(Vec::len).collect::<Vec<_>>(), [16, 16]);
    let mesh = CellMesh {
        size: 4,
        x0: 2,
        y0: 1,
    };
    assert_eq!(cell_rows(&l, mesh), 2);
    let frags = lattice_cut(&l, mesh);
    assert_eq!(
        frags.iter().map(Vec::len).collect::<Vec<_>>(),
        [4, 4, 12, 12]
    );
    assert_eq!(frags[0], [(2, 0), (3, 0), (4, 0), (5, 0)]);
    assert_eq!(frags[1], [(0, 0), (1, 0), (6, 0), (7, 0)]);
    assert!(frags[3].iter().all(|&(x, y)| (x < 2 || x >= 6) && y >= 1));
    let row0 = cell_row_fragments(&l, mesh, 0);
    // Local rows: lattice row 0 is row 3 of a cell starting at row −3.
    let runs: Vec<(u16, u16, u16)> = row0.fragment(1).iter().map(|r| (r.y, r.x, r.len)).collect();
    assert_eq!(runs, [(3, 0, 4)]);
    let row1 = cell_row_fragments(&l, mesh, 1);
    assert_eq!(row1.fragment(1).len(), 3, "one run per row, three rows");
    assert!(row1.fragment(1).iter().all(|r| r.x == 0 && r.len == 4));
}

/// Two sites either side of the periodic side (columns 7 and 0) and a site above one of
/// them: aligned by mesh 4 they are in two cells (2 fragments: {0, (0, 1)} and {7});
/// offset x = 2 puts them in one wrapped cell, where they are one fragment of 3.
#[test]
fn lattice_offset_joins_a_fragment_across_the_periodic_side() {
    let l = Lattice::from_sites(8, &[(7, 0), (0, 0), (0, 1)]);
    let aligned = lattice_cut(&l, 4.into());
    assert_eq!(aligned, vec![vec![(0, 0), (0, 1)], vec![(7, 0)]]);
    let mesh = CellMesh {
        size: 4,
        x0: 2,
        y0: 0,
    };
    assert_eq!(lattice_cut(&l, mesh), vec![vec![(0, 0), (7, 0), (0, 1)]]);
    // The generation deposits it whole: one fragment of mass 3, one portion.
    let (c, stats) = generation(&l, mesh, &mut |_| 0);
    assert_eq!((stats.portions, stats.fragments), (1, 1));
    assert_eq!(stats.mass_counts, [0, 0, 0, 1]);
    assert_eq!(c.lattice.count(), 3);
}

/// Brute force on the translated lattice: the cut by a mesh offset by (x0, y0) is the
/// aligned cut of the lattice moved by −x0 columns (periodically) and up by (l − y0) mod l
/// rows, mapped back; in the same order. The aligned cut is found by flood fill here.
fn brute_force_offset_cut(l: &Lattice, mesh: CellMesh) -> Vec<Vec<(u32, u32)>> {
    let (m, w) = (mesh.size, l.width);
    let shift = (m - mesh.y0) % m;
    let moved: HashSet<(u32, u32)> = l
        .sites()
        .into_iter()
        .map(|(x, y)| ((x + w - mesh.x0) % w, y + shift))
        .collect();
    let rows = l.rows + shift;
    let mut out = Vec::new();
    for cy in 0..rows.div_ceil(m) {
        for cx in 0..w / m {
            let inside = |x: u32, y: u32| x / m == cx && y / m == cy;
            let mut seen = HashSet::new();
            let mut frags: Vec<Vec<(u32, u32)>> = Vec::new();
            for y in cy * m..(cy + 1) * m {
                for x in cx * m..(cx + 1) * m {
                    if !moved.contains(&(x, y)) || !seen.insert((x, y)) {
                        continue;
                    }
                    let mut stack = vec![(x, y)];
                    let mut f = Vec::new();
                    while let Some((a, b)) = stack.pop() {
                        f.push((a, b));
                        let mut nb = vec![(a + 1, b), (a, b + 1)];
                        if a > 0 {
                            nb.push((a - 1, b));
                        }
                        if b > 0 {
                            nb.push((a, b - 1));
                        }
                        for (p, q) in nb {
                            if inside(p, q) && moved.contains(&(p, q)) && seen.insert((p, q)) {
                                stack.push((p, q));
                            }
                        }
                    }
                    f.sort_by_key(|&(x, y)| (y, x));
                    frags.push(f);
                }
            }
            frags.sort_by_key(|f| (f[0].1, f[0].0));
            out.extend(frags);
        }
    }
    out.into_iter()
        .map(|f| {
            let mut back: Vec<(u32, u32)> = f
                .into_iter()
                .map(|(x, y)| ((x + mesh.x0) % w, y - shift))
                .collect();
            back.sort_by_key(|&(x, y)| (y, x));
            back
        })
        .collect()
}

#[test]
fn lattice_offset_cut_equals_the_aligned_cut_of_the_translated_lattice() {
    let mut rng = Rng::new(29, 0);
    // (width, mesh, rows): cells narrower and wider than a word, widths not multiples of
    // 64, a partial top row.
    for &(w, m, rows) in &[
        (16u32, 4u32, 13u32),
        (36, 12, 30),
        (100, 20, 41),
        (192, 96, 70),
    ] {
        for _ in 0..6 {
            let mut l = Lattice::new(w, rows);
            let p = 0.3 + 0.4 * rng.uniform();
            for y in 0..rows {
                for x in 0..w {
                    if rng.uniform() < p {
                        l.set(x, y);
                    }
                }
            }
            let mesh = CellMesh {
                size: m,
                x0: rng.below(m as u64) as u32,
                y0: rng.below(m as u64) as u32,
            };
            assert_eq!(
                lattice_cut(&l, mesh),
                brute_force_offset_cut(&l, mesh),
                "w {w}, mesh {mesh:?}"
            );
        }
    }
}

/// A chain of 20 touching unit discs on the floor, centres at x = 1, 3, …, 39 of a
/// container 40 wide (the discs at 39 and 1 touch through the periodic side), mesh 10.
/// Aligned: portions [0, 10), … each hold 5 discs: 4 fragments of 5. Offset x = 4: portions
/// [4, 14), [14, 24), [24, 34) and [34, 40) ∪ [0, 4): still 4 fragments of 5, the last
/// one {35, 37, 39, 1, 3} joined through the periodic side and handed back contiguous
/// (x = 35 … 43).
#[test]
fn offlattice_offset_cut_of_a_floor_chain_matches_the_hand_count() {
    let mut d = Deposit::new(40.0, 1.0);
    for i in 0..20 {
        d.insert(1.0 + 2.0 * i as f64, 1.0, 1.0);
    }
    let aligned = cut(&d, 10.0, GAP);
    assert_eq!(aligned.portions, 4);
    assert_eq!(
        aligned.fragments.iter().map(Vec::len).collect::<Vec<_>>(),
        [5, 5, 5, 5]
    );
    let mesh = Mesh {
        l: 10.0,
        x0: 4.0,
        y0: 0.0,
    };
    let c = cut_by(&d, mesh, GAP);
    assert_eq!(c.portions, 4);
    let xs: Vec<Vec<f64>> = c
        .fragments
        .iter()
        .map(|f| f.iter().map(|p| p.0).collect())
        .collect();
    assert_eq!(
        xs,
        vec![
            vec![5.0, 7.0, 9.0, 11.0, 13.0],
            vec![15.0, 17.0, 19.0, 21.0, 23.0],
            vec![25.0, 27.0, 29.0, 31.0, 33.0],
            vec![35.0, 37.0, 39.0, 41.0, 43.0],
        ]
    );
}

/// A tower of 10 touching unit discs at x = 20, centres y = 1, 3, …, 19, mesh 10. Aligned:
/// rows [0, 10) and [10, 20): 2 fragments of 5. Offset y = 4: rows [−6, 4), [4, 14),
/// [14, 24): fragments of 2, 5, 3, bottom to top.
#[test]
fn offlattice_offset_cut_of_a_tower_matches_the_hand_count() {
    let mut d = Deposit::new(40.0, 1.0);
    for i in 0..10 {
        d.insert(20.0, 1.0 + 2.0 * i as f64, 1.0);
    }
    let sizes = |mesh| {
        cut_by(&d, mesh, GAP)
            .fragments
            .iter()
            .map(Vec::len)
            .collect::<Vec<_>>()
    };
    assert_eq!(sizes(Mesh::aligned(10.0)), [5, 5]);
    let mesh = Mesh {
        l: 10.0,
        x0: 0.0,
        y0: 4.0,
    };
    assert_eq!(sizes(mesh), [2, 5, 3]);
    let c = cut_by(&d, mesh, GAP);
    assert_eq!(c.fragments[0][0].1, 1.0, "the bottom fragment first");
}

/// A packing the kinematic rule built, 1500 discs in a container 60 wide.
fn settled_packing() -> Deposit {
    let scene = match Scene::from_ron(
        "OffLattice(discs: 1500, width: 60.0, mesh: 10.0, generations: 1, seed: 5)",
    )
    .unwrap()
    {
        Scene::OffLattice(s) => s,
        _ => unreachable!(),
    };
    let mut progress = crumble::io::output::Progress::new("test", 0, "discs", true);
    let (mut sim, _) = crumble::offlattice::cycles::Simulation::new(&scene, &mut progress).unwrap();
    sim.generation(1);
    sim.deposit
}

/// Brute force: portion by (⌊((x − x0) mod W) / l⌋, ⌊(y − y0) / l⌋), bonds between every
/// pair of one portion closer than r + r' + GAP in the nearest periodic image, components
/// by repeated relabelling; fragments ordered by portion (row, then column), then by their
/// lowest disc in (y, x measured from the portion's left side).
fn brute_force_offlattice(d: &Deposit, mesh: Mesh) -> Vec<Vec<u32>> {
    let w = d.width();
    let discs = d.discs();
    let n = discs.len();
    let portion = |i: usize| {
        let p = &discs[i];
        let col = (((p.x - mesh.x0).rem_euclid(w)) / mesh.l).floor() as i64;
        let row = ((p.y - mesh.y0) / mesh.l).floor() as i64;
        (row, col)
    };
    let from_left = |i: usize| (discs[i].x - mesh.x0).rem_euclid(w);
    let mut label: Vec<usize> = (0..n).collect();
    loop {
        let mut changed = false;
        for i in 0..n {
            for j in i + 1..n {
                if portion(i) != portion(j) {
                    continue;
                }
                let (a, b) = (&discs[i], &discs[j]);
                let mut dx = (a.x - b.x).abs();
                dx = dx.min(w - dx);
                if dx.hypot(a.y - b.y) - (a.r + b.r) < GAP && label[i] != label[j] {
                    let m = label[i].min(label[j]);
                    label[i] = m;
                    label[j] = m;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    let mut groups: BTreeMap<usize, Vec<u32>> = BTreeMap::new();
    for i in 0..n {
        groups.entry(label[i]).or_default().push(i as u32);
    }
    let key = |f: &Vec<u32>| {
        let low = *f
            .iter()
            .min_by(|&&a, &&b| {
                let (a, b) = (a as usize, b as usize);
                discs[a]
                    .y
                    .total_cmp(&discs[b].y)
                    .then(from_left(a).total_cmp(&from_left(b)))
            })
            .unwrap() as usize;
        let (row, col) = portion(low);
        (row, col, discs[low].y, from_left(low))
    };
    let mut frags: Vec<Vec<u32>> = groups.into_values().collect();
    for f in &mut frags {
        f.sort_unstable();
    }
    frags.sort_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        (ka.0, ka.1)
            .cmp(&(kb.0, kb.1))
            .then(ka.2.total_cmp(&kb.2))
            .then(ka.3.total_cmp(&kb.3))
    });
    frags
}

/// The fragments of a cut as sorted disc indices, from its `fragment_of`.
fn fragment_sets(fragment_of: &[u32]) -> Vec<Vec<u32>> {
    let k = fragment_of
        .iter()
        .map(|&f| f as usize + 1)
        .max()
        .unwrap_or(0);
    let mut v = vec![Vec::new(); k];
    for (i, &f) in fragment_of.iter().enumerate() {
        v[f as usize].push(i as u32);
    }
    v
}

#[test]
fn offlattice_offset_cut_equals_the_brute_force_portions_and_components() {
    let d = settled_packing();
    let mut rng = Rng::new(2929, 0);
    let mut offsets = vec![(0.0, 0.0), (4.0, 0.0), (0.0, 7.5)];
    offsets.extend((0..4).map(|_| (10.0 * rng.uniform(), 10.0 * rng.uniform())));
    for (x0, y0) in offsets {
        let mesh = Mesh { l: 10.0, x0, y0 };
        let c = cut_by(&d, mesh, crumble::core::tolerances::CONTACT_TOL);
        let expected = brute_force_offlattice(&d, mesh);
        assert_eq!(
            fragment_sets(&c.fragment_of),
            expected,
            "offset ({x0}, {y0})"
        );
        assert_eq!(c.fragments.len(), expected.len());
        // Each fragment handed back in one piece: no two of its discs farther apart in x
        // than a cell plus a disc diameter.
        for f in &c.fragments {
            let (lo, hi) = f
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                    (a.min(p.0), b.max(p.0))
                });
            assert!(
                hi - lo <= 10.0 + 2.0 * d.rmax(),
                "offset ({x0}, {y0}): span {}",
                hi - lo
            );
        }
    }
}

#[test]
fn fixed_zero_offset_is_the_aligned_cut_and_each_models_default_is_the_scene_without_the_field() {
    let d = settled_packing();
    let a = cut(&d, 10.0, crumble::core::tolerances::CONTACT_TOL);
    let b = cut_by(
        &d,
        Mesh::aligned(10.0),
        crumble::core::tolerances::CONTACT_TOL,
    );
    assert_eq!(a.fragments, b.fragments);
    assert_eq!(a.fragment_of, b.fragment_of);
    // A scene that writes its model's default offset (off-lattice `Fixed(0.0, 0.0)`, the
    // lattice `Random`) is the scene without the field: the same text (so the same
    // checkpoint hash) and the same run. The off-lattice default is left out of the written
    // scene; the lattice writes its offset always (a recorded lattice scene without it is
    // the fixed mesh, the default when it was written: the test below).
    for (with, without) in [
        (
            "OffLattice(discs: 500, width: 40.0, mesh: 10.0, mesh_offset: Fixed(0.0, 0.0), generations: 2, seed: 3)",
            "OffLattice(discs: 500, width: 40.0, mesh: 10.0, generations: 2, seed: 3)",
        ),
        (
            "Lattice(particles: 4000, width: 64, mesh: 8, mesh_offset: Random, generations: 3, seed: 3)",
            "Lattice(particles: 4000, width: 64, mesh: 8, generations: 3, seed: 3)",
        ),
    ] {
        let (a, b) = (Scene::from_ron(with).unwrap(), Scene::from_ron(without).unwrap());
        assert_eq!(a, b);
        assert_eq!(a.to_ron(), b.to_ron());
        assert_eq!(
            a.to_ron().contains("mesh_offset"),
            matches!(a, Scene::Lattice(_)),
            "{}",
            a.to_ron()
        );
    }
    // The lattice's fixed mesh at the origin reads back as itself.
    let fixed = Scene::from_ron(
        "Lattice(particles: 4000, width: 64, mesh: 8, mesh_offset: Fixed(0, 0), generations: 3, seed: 3)",
    )
    .unwrap();
    assert!(
        fixed.to_ron().contains("mesh_offset: Fixed(0, 0)"),
        "{}",
        fixed.to_ron()
    );
    assert_eq!(Scene::from_ron(&fixed.to_ron()).unwrap(), fixed);
}

/// Every file of a run directory, with the clock's figures taken out (the `seconds`
/// column of generations.csv, the `timing` object of summary.json).
fn normalised_files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().into_string().unwrap();
        if name.ends_with(".lock") {
            continue;
        }
        let bytes = std::fs::read(e.path()).unwrap();
        let bytes = match name.as_str() {
            "generations.csv" => {
                let text = String::from_utf8(bytes).unwrap();
                let mut lines = text.lines();
                let header: Vec<&str> = lines.next().unwrap().split(',').collect();
                let col = header.iter().position(|h| *h == "seconds").unwrap();
                text.lines()
                    .map(|l| {
                        l.split(',')
                            .enumerate()
                            .filter(|&(k, _)| k != col)
                            .map(|(_, c)| c)
                            .collect::<Vec<_>>()
                            .join(",")
                    })
                    .collect::<Vec<_>>()
                    .join("\n")
                    .into_bytes()
            }
            "summary.json" => {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                v.as_object_mut().unwrap().remove("timing");
                v.to_string().into_bytes()
            }
            _ => bytes,
        };
        out.insert(name, bytes);
    }
    out
}

fn run_with_threads(scene: &Scene, threads: usize) -> BTreeMap<String, Vec<u8>> {
    normalised_files(
        &crate::support::run_in_pool(scene, threads)
            .path()
            .join("run"),
    )
}

#[test]
fn random_offset_runs_are_reproducible_from_the_seed_and_independent_of_threads() {
    for text in [
        "OffLattice(discs: 1500, width: 60.0, mesh: 10.0, mesh_offset: Random, generations: 3, seed: 11, output: (snapshot_every: 1))",
        "Lattice(particles: 20000, width: 128, mesh: 16, mesh_offset: Random, generations: 4, seed: 11, output: (snapshot_every: 2))",
    ] {
        let scene = Scene::from_ron(text).unwrap();
        let one = run_with_threads(&scene, 1);
        let two = run_with_threads(&scene, 2);
        assert_eq!(one.keys().collect::<Vec<_>>(), two.keys().collect::<Vec<_>>());
        for (name, bytes) in &one {
            assert!(bytes == &two[name], "{name} differs between 1 and 2 threads: {text}");
        }
        // Again with 2 threads: the same seed gives the same offsets.
        assert_eq!(run_with_threads(&scene, 2), two, "{text}");
        // And the offsets matter: the aligned mesh gives another packing.
        let mut aligned = scene.clone();
        aligned
            .apply_overrides(&["mesh_offset=Fixed(0, 0)".into()])
            .unwrap();
        let other = run_with_threads(&aligned, 2);
        assert_ne!(other["generations.csv"], two["generations.csv"], "{text}");
    }
}

/// χ² of counts against equal expected counts.
fn chi_square(counts: &[u64]) -> f64 {
    let n: u64 = counts.iter().sum();
    let e = n as f64 / counts.len() as f64;
    counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum()
}

/// Loose bound on χ² with k − 1 degrees of freedom: mean k − 1, sd √(2(k − 1)); a fair
/// draw exceeds mean + 6 sd with probability below 1e-5 (the seeds are fixed, so the test
/// is deterministic; the bound only has to catch a skewed or clipped draw, which gives
/// χ² of order the number of draws).
fn chi_square_bound(bins: usize) -> f64 {
    let dof = (bins - 1) as f64;
    dof + 6.0 * (2.0 * dof).sqrt()
}

/// Kolmogorov–Smirnov bound on sup |F_n − F| at about the 1e-5 level: √(ln(2/α)/(2n)).
fn ks_bound(n: usize) -> f64 {
    ((2.0f64 / 1e-5).ln() / (2.0 * n as f64)).sqrt()
}

#[test]
fn random_offsets_are_uniform_over_the_cell_and_independent_in_x_and_y() {
    const GENERATIONS: u32 = 20_000;
    let l = 20.0;
    let off = MeshOffset::<f64>::Random;
    let draws: Vec<(f64, f64)> = (1..=GENERATIONS).map(|g| off.at(7, g, l)).collect();
    assert!(draws
        .iter()
        .all(|&(x, y)| (0.0..l).contains(&x) && (0.0..l).contains(&y)));
    for (axis, v) in [
        ("x", draws.iter().map(|d| d.0).collect::<Vec<_>>()),
        ("y", draws.iter().map(|d| d.1).collect::<Vec<_>>()),
    ] {
        let mut s = v.clone();
        s.sort_by(f64::total_cmp);
        let n = s.len() as f64;
        let d = s
            .iter()
            .enumerate()
            .map(|(i, &x)| {
                let f = x / l;
                (f - i as f64 / n).abs().max(((i + 1) as f64 / n - f).abs())
            })
            .fold(0.0, f64::max);
        assert!(d < ks_bound(s.len()), "{axis}: KS distance {d}");
    }
    // Joint 5 × 5 bins: uniform over the cell, x and y independent.
    let mut joint = vec![0u64; 25];
    for &(x, y) in &draws {
        joint[(x / 4.0) as usize * 5 + (y / 4.0) as usize] += 1;
    }
    let c = chi_square(&joint);
    assert!(c < chi_square_bound(25), "joint χ² {c}");
    // The lattice: integer offsets, each of 0 .. l − 1 equally often.
    let m = 12u32;
    let lat = MeshOffset::<u32>::Random;
    let mut cx = vec![0u64; m as usize];
    let mut cy = vec![0u64; m as usize];
    for g in 1..=GENERATIONS {
        let (x, y) = lat.at(7, g, m);
        cx[x as usize] += 1;
        cy[y as usize] += 1;
    }
    for (axis, counts) in [("x", &cx), ("y", &cy)] {
        let c = chi_square(counts);
        assert!(c < chi_square_bound(m as usize), "lattice {axis}: χ² {c}");
    }
    // Seeded: the same seed and generation give the same offset, another seed another.
    assert_eq!(off.at(7, 5, l), draws[4]);
    assert_ne!(off.at(8, 5, l), draws[4]);
}

#[test]
fn bad_mesh_offsets_are_refused_naming_the_field_and_the_range() {
    for (text, field, range) in [
        (
            "OffLattice(discs: 10, width: 40.0, mesh: 10.0, mesh_offset: Fixed(10.0, 0.0), generations: 1)",
            "mesh_offset.x",
            "0 <= offset < mesh (10)",
        ),
        (
            "OffLattice(discs: 10, width: 40.0, mesh: 10.0, mesh_offset: Fixed(1.0, -0.5), generations: 1)",
            "mesh_offset.y",
            "0 <= offset < mesh (10)",
        ),
        (
            "OffLattice(discs: 10, width: 40.0, mesh: 10.0, mesh_offset: Fixed(inf, 0.0), generations: 1)",
            "mesh_offset.x",
            "0 <= offset < mesh (10)",
        ),
        (
            "OffLattice(discs: 10, width: 40.0, mesh: 10.0, mesh_offset: Fixed(NaN, 0.0), generations: 1)",
            "mesh_offset.x",
            "0 <= offset < mesh (10)",
        ),
        (
            "Lattice(particles: 100, width: 16, mesh: 8, mesh_offset: Fixed(3, 8), generations: 1)",
            "mesh_offset.y",
            "0 ..= mesh - 1 (7)",
        ),
    ] {
        let e = Scene::from_ron(text).unwrap_err().to_string();
        assert!(e.contains(field) && e.contains(range), "{text}: {e}");
    }
    // A negative lattice offset is out of the range of its integer type: RON says so.
    assert!(Scene::from_ron(
        "Lattice(particles: 100, width: 16, mesh: 8, mesh_offset: Fixed(-1, 0), generations: 1)"
    )
    .is_err());
    // Through --set: `Random` is accepted, a bad offset refused naming its field, and the
    // scene is left as it was.
    let mut s =
        Scene::from_ron("OffLattice(discs: 10, width: 40.0, mesh: 10.0, generations: 1)").unwrap();
    s.apply_overrides(&["mesh_offset=Random".into()]).unwrap();
    assert!(s.to_ron().contains("mesh_offset: Random"));
    let before = s.clone();
    let e = s
        .apply_overrides(&["mesh_offset=Fixed(2.0, 12.0)".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("mesh_offset.y"), "{e}");
    assert_eq!(s, before);
    // A fixed offset valid for one mesh is checked again when the mesh changes.
    let mut s = Scene::from_ron(
        "OffLattice(discs: 10, width: 40.0, mesh: 20.0, mesh_offset: Fixed(15.0, 0.0), generations: 1)",
    )
    .unwrap();
    let e = s
        .apply_overrides(&["mesh=10".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("mesh_offset.x"), "{e}");
}

/// Drawing the offset shifts no other draw: a packing of isolated particles is cut into
/// the same single-particle fragments wherever the mesh lies, only in another order, and
/// identical single particles land where the release draws put them whatever the order.
/// So the generation after it is the same for every offset reading if, and only if, the
/// release draws are those of the fixed mesh.
#[test]
fn the_offset_draw_leaves_the_release_draws_unchanged() {
    // Lattice: sites (2i, 2j), no two 4-adjacent.
    let sites: Vec<(u32, u32)> = (0..10)
        .flat_map(|j| (0..32).map(move |i| (2 * i, 2 * j)))
        .collect();
    let old = Lattice::from_sites(64, &sites);
    let scene = |offset: &str| {
        match Scene::from_ron(&format!(
        "Lattice(particles: {}, width: 64, mesh: 8, mesh_offset: {offset}, generations: 3, seed: 4)",
        sites.len()
    ))
    .unwrap()
    {
        Scene::Lattice(s) => s,
        _ => unreachable!(),
    }
    };
    for g in 1..=3 {
        let (fixed, _) = crumble::lattice::next_generation(&scene("Fixed(0, 0)"), g, &old);
        for other in ["Random", "Fixed(3, 5)"] {
            let (c, stats) = crumble::lattice::next_generation(&scene(other), g, &old);
            assert_eq!(stats.fragments, sites.len() as u64);
            assert_eq!(c.lattice, fixed.lattice, "{other}, generation {g}");
        }
    }
    // Off-lattice: 24 unit discs on the floor, 3 apart (gaps of 1: no bonds), each its own
    // fragment; a single disc's release angle does not move it.
    let discs: String = (0..24)
        .map(|i| format!("({}.5, 1.0, 1.0)", 3 * i))
        .collect::<Vec<_>>()
        .join(", ");
    let run = |offset: &str| {
        let s = match Scene::from_ron(&format!(
            "OffLattice(width: 72.0, mesh: 12.0, mesh_offset: {offset}, radius: Fixed(1.0), initial: Discs([{discs}]), generations: 1, seed: 9)"
        ))
        .unwrap()
        {
            Scene::OffLattice(s) => s,
            _ => unreachable!(),
        };
        let mut progress = crumble::io::output::Progress::new("test", 0, "discs", true);
        let (mut sim, _) = crumble::offlattice::cycles::Simulation::new(&s, &mut progress).unwrap();
        let (stats, _) = sim.generation(1);
        assert_eq!(stats.fragments, 24, "{offset}");
        sim.deposit.discs().to_vec()
    };
    let fixed = run("Fixed(0.0, 0.0)");
    assert_eq!(run("Random"), fixed);
    assert_eq!(run("Fixed(5.5, 3.0)"), fixed);
}

#[test]
fn a_recorded_lattice_scene_without_an_offset_is_the_fixed_mesh_run_it_records() {
    // A lattice scene.ron crumble wrote while the fixed mesh was the default leaves the field
    // out; it must not be taken for a run of today's default (the random offset).
    let old = "// Resolved scene written by crumble\nLattice(particles: 4000, width: 64, mesh: 8, generations: 3, seed: 3)";
    let Scene::Lattice(recorded) = Scene::from_recorded_ron(old).unwrap() else {
        unreachable!()
    };
    assert_eq!(recorded.mesh_offset, MeshOffset::Fixed(0, 0));
    // A scene file a user writes without the field is today's default.
    let Scene::Lattice(user) = Scene::from_ron(old).unwrap() else {
        unreachable!()
    };
    assert_eq!(user.mesh_offset, MeshOffset::Random);
    // Every lattice scene crumble writes now names its offset, so it reads back as itself.
    let written = Scene::Lattice(user).to_ron();
    assert!(written.contains("mesh_offset: Random"), "{written}");
    let Scene::Lattice(back) = Scene::from_recorded_ron(&written).unwrap() else {
        unreachable!()
    };
    assert_eq!(back.mesh_offset, MeshOffset::Random);
    // A finished run recorded that way is not a finished run of the random-offset scene.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.ron"), old).unwrap();
    let today = Scene::from_ron(old).unwrap();
    let e = crumble::run::checkpoint::verify_finished(dir.path(), &today).unwrap_err();
    assert!(e.contains("records another scene"), "{e}");
}
