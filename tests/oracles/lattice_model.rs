//! The lattice model's rules: fragment finding, deposition, conservation, initial state,
//! and a hand-worked generation.

use crumble::core::rng::Rng;
use crumble::lattice::bits::Lattice;
use crumble::lattice::deposit::{generation, generation_batched, initial, Container};
use crumble::lattice::fragments::{cell_row_fragments, cell_rows, Run};
use crumble::lattice::{initial_state, next_generation};
use crumble::scene::LatticeScene;
use std::collections::{BTreeSet, HashSet};

fn random_lattice(rng: &mut Rng, width: u32, rows: u32, p: f64) -> Lattice {
    let mut l = Lattice::new(width, rows);
    for y in 0..rows {
        for x in 0..width {
            if rng.uniform() < p {
                l.set(x, y);
            }
        }
    }
    l
}

/// Brute force: the fragments of every cell, by flood fill over a site set, in the
/// deposition order (cell rows up, cells left to right, fragments by lowest-then-leftmost
/// site); each fragment's sites sorted by (y, x).
fn brute_force_fragments(l: &Lattice, mesh: u32) -> Vec<Vec<(u32, u32)>> {
    let occupied: HashSet<(u32, u32)> = l.sites().into_iter().collect();
    let mut out = Vec::new();
    for cy in 0..l.rows.div_ceil(mesh) {
        for cx in 0..l.width / mesh {
            let inside = |x: u32, y: u32| x / mesh == cx && y / mesh == cy;
            let mut seen = HashSet::new();
            let mut frags: Vec<Vec<(u32, u32)>> = Vec::new();
            for y in cy * mesh..(cy + 1) * mesh {
                for x in cx * mesh..(cx + 1) * mesh {
                    if !occupied.contains(&(x, y)) || seen.contains(&(x, y)) {
                        continue;
                    }
                    let mut stack = vec![(x, y)];
                    seen.insert((x, y));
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
                            if inside(p, q) && occupied.contains(&(p, q)) && seen.insert((p, q)) {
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
    out
}

#[test]
fn fragments_per_cell_equal_brute_force_flood_fill() {
    let mut rng = Rng::new(11, 0);
    // (width, mesh, rows): powers of two and not, widths not multiples of 64, cells wider
    // than a word, a partial top row of cells.
    let cases = [
        (16, 4, 16),
        (36, 12, 30),
        (30, 5, 23),
        (100, 20, 41),
        (128, 64, 70),
        (256, 128, 130),
        (21, 3, 10),
        (8, 8, 8),
        (192, 96, 100),
    ];
    let mut total = 0;
    for &(w, m, rows) in &cases {
        for &p in &[0.2, 0.5, 0.6, 0.8, 0.97] {
            let l = random_lattice(&mut rng, w, rows, p);
            let mut ours = Vec::new();
            let mut portions = 0;
            for cr in 0..cell_rows(&l, m) {
                let f = cell_row_fragments(&l, m, cr);
                portions += f.portions;
                for i in 0..f.len() {
                    ours.push(f.sites(i, m));
                }
            }
            let expected = brute_force_fragments(&l, m);
            assert_eq!(ours, expected, "width {w} mesh {m} rows {rows} p {p}");
            let nonempty: BTreeSet<(u32, u32)> =
                l.sites().iter().map(|&(x, y)| (x / m, y / m)).collect();
            assert_eq!(portions as usize, nonempty.len());
            total += expected.len();
        }
    }
    assert!(total > 1000);
}

/// Runs of a set of relative sites.
fn runs_of(sites: &BTreeSet<(u16, u16)>) -> Vec<Run> {
    // sites as (y, x), sorted by y then x.
    let mut runs: Vec<Run> = Vec::new();
    for &(y, x) in sites {
        match runs.last_mut() {
            Some(r) if r.y == y && r.x + r.len == x => r.len += 1,
            _ => runs.push(Run { y, x, len: 1 }),
        }
    }
    runs
}

/// Brute force: sink the fragment one row at a time from above everything until a site is
/// directly above an occupied site or on the floor. Returns the base row.
fn brute_force_sink(
    occ: &HashSet<(u32, u32)>,
    w: u32,
    rel: &[(u32, u32)],
    offset: u32,
    top: u32,
) -> u32 {
    let mut base = top;
    loop {
        let stop = rel.iter().any(|&(dx, dy)| {
            let (x, y) = ((offset + dx) % w, base + dy);
            y == 0 || occ.contains(&(x, y - 1))
        });
        if stop {
            return base;
        }
        base -= 1;
    }
}

#[test]
fn landing_height_equals_brute_force_sinking() {
    let mut rng = Rng::new(12, 0);
    let mut wrapped = 0;
    let mut overhangs = 0;
    for &w in &[1u32, 7, 16, 70, 130] {
        let mut c = Container::new(w, 0);
        let mut occ: HashSet<(u32, u32)> = HashSet::new();
        for _ in 0..300 {
            // A random site set (gaps, overhangs, empty inner columns, not necessarily
            // connected) in a box of up to w columns and 12 rows, at an arbitrary origin.
            let bw = 1 + rng.below(w.min(20) as u64) as u16;
            let bh = 1 + rng.below(12) as u16;
            let p = 0.15 + 0.8 * rng.uniform();
            let (ox, oy) = (rng.below(5) as u16, rng.below(5) as u16);
            let mut set = BTreeSet::new();
            for y in 0..bh {
                for x in 0..bw {
                    if rng.uniform() < p {
                        set.insert((oy + y, ox + x));
                    }
                }
            }
            if set.is_empty() {
                continue;
            }
            let xmin = set.iter().map(|s| s.1).min().unwrap();
            let ymin = set.iter().map(|s| s.0).min().unwrap();
            let rel: Vec<(u32, u32)> = set
                .iter()
                .map(|&(y, x)| ((x - xmin) as u32, (y - ymin) as u32))
                .collect();
            let span = rel.iter().map(|r| r.0).max().unwrap() + 1;
            if rel
                .iter()
                .any(|&(x, y)| y > 0 && !rel.contains(&(x, y - 1)))
            {
                overhangs += 1;
            }
            let offset = rng.below(w as u64) as u32;
            if offset + span > w {
                wrapped += 1;
            }
            let top = c.heights.iter().copied().max().unwrap_or(0) + 1;
            let expected = brute_force_sink(&occ, w, &rel, offset, top);
            // Shuffle the run order: deposit must not depend on it.
            let mut runs = runs_of(&set);
            runs.reverse();
            let base = c.deposit(&runs, offset);
            assert_eq!(
                base, expected,
                "width {w}, offset {offset}, fragment {rel:?}"
            );
            for &(dx, dy) in &rel {
                assert!(
                    occ.insert(((offset + dx) % w, base + dy)),
                    "site occupied twice"
                );
            }
            let mut got: Vec<(u32, u32)> = c.lattice.sites();
            let mut want: Vec<(u32, u32)> = occ.iter().copied().collect();
            got.sort();
            want.sort();
            assert_eq!(got, want);
            assert_eq!(c.heights, c.lattice.column_heights());
        }
        assert_eq!(c.overlaps, 0);
    }
    assert!(
        wrapped > 50 && overhangs > 200,
        "wrapped {wrapped}, overhangs {overhangs}"
    );
}

fn scene(particles: u64, width: u32, mesh: u32, generations: u32, seed: u64) -> LatticeScene {
    LatticeScene {
        particles,
        width,
        mesh,
        mesh_offset: Default::default(),
        generations,
        seed,
        output: Default::default(),
    }
}

#[test]
fn particle_count_conserved_and_no_site_occupied_twice() {
    for &(n, w, m) in &[
        (5000u64, 128u32, 8u32),
        (20000, 256, 16),
        (3000, 60, 12),
        (4096, 64, 64),
    ] {
        let s = scene(n, w, m, 25, 3);
        let mut state = initial_state(&s);
        for g in 1..=s.generations {
            let (next, cut) = next_generation(&s, g, &state.lattice);
            assert_eq!(next.overlaps, 0, "generation {g}: a site occupied twice");
            assert_eq!(cut.particles(), n, "fragment masses add up to N");
            assert_eq!(next.lattice.count(), n, "generation {g}: particles");
            assert_eq!(next.heights, next.lattice.column_heights());
            assert_eq!(next.lattice.rows, *next.heights.iter().max().unwrap());
            state = next;
        }
    }
}

#[test]
fn initial_state_is_dense_below_its_surface() {
    let s = scene(100_000, 200, 20, 0, 5);
    let c = initial_state(&s);
    let h = &c.heights;
    assert_eq!(h.iter().map(|&x| x as u64).sum::<u64>(), 100_000);
    assert_eq!(c.lattice.count(), 100_000);
    assert_eq!(*h, c.lattice.column_heights());
    for x in 0..200 {
        for y in 0..c.lattice.rows {
            assert_eq!(c.lattice.get(x, y), y < h[x as usize], "column {x} row {y}");
        }
    }
    // Uniform columns: mean 500, Poisson-like spread (sd ~ 22), not all equal.
    let (mn, mx) = (h.iter().min().unwrap(), h.iter().max().unwrap());
    assert!(mn < mx && *mn > 380 && *mx < 620, "{mn} {mx}");
    // The column draw is the injected one.
    let mut k = 0;
    let c2 = initial(6, 3, &mut |_| {
        k += 1;
        [0, 2, 2, 1, 2, 0][k - 1]
    });
    assert_eq!(c2.heights, vec![2, 1, 3]);
}

#[test]
fn hand_worked_generation_in_a_two_cell_wide_lattice() {
    // W = 4, mesh 2 (two cells wide, two cell rows). Old lattice, top row first:
    //   y=3: . # . .
    //   y=2: # # . #
    //   y=1: . # # #
    //   y=0: # . . #
    // Cells and fragments in deposition order:
    //   cell (0,0): (0,0) and (1,1) touch only diagonally: F1 = {(0,0)}, F2 = {(1,1)};
    //   cell (1,0): F3 = {(3,0), (2,1), (3,1)} (an overhang over column 2);
    //   cell (0,1): F4 = {(0,2), (1,2), (1,3)} (cut off from (1,1) below by the mesh);
    //   cell (1,1): F5 = {(3,2)} (cut off from (3,1)).
    // Offsets (column of the fragment's leftmost column): 2, 2, 3, 1, 3.
    //   F1 at 2: floor → (2,0); heights [0,0,1,0].
    //   F2 at 2: on (2,0) → (2,1); heights [0,0,2,0].
    //   F3 at 3: its columns go to 3 and, wrapping, 0. Lowest offsets: col 3 ← 1 (the
    //     overhang), col 0 ← 0; heights there 0, 0 → base max(0-1, 0-0, 0) = 0: sites
    //     (3,1) (hanging over the empty (3,0)), (0,0), (0,1); heights [2,0,2,2].
    //   F4 at 1: columns 1 (lowest 0) and 2 (lowest 0, top 1); heights 0, 2 → base 2:
    //     sites (1,2), (2,2), (2,3), hanging over the empty column 1; heights [2,3,4,2].
    //   F5 at 3: column 3 height 2 → (3,2). It passes (2,3) sideways without sticking
    //     (horizontal contacts do not stop a fragment); heights [2,3,4,3].
    // Result, top row first:
    //   y=3: . . # .
    //   y=2: . # # #
    //   y=1: # . # #
    //   y=0: # . # .
    let old = Lattice::from_sites(
        4,
        &[
            (0, 0),
            (3, 0),
            (1, 1),
            (2, 1),
            (3, 1),
            (0, 2),
            (1, 2),
            (3, 2),
            (1, 3),
        ],
    );
    let offsets = [2, 2, 3, 1, 3];
    for batch in [1, 2] {
        let mut k = 0;
        let (c, cut) = generation_batched(&old, 2, batch, &mut |w| {
            assert_eq!(w, 4);
            k += 1;
            offsets[k - 1]
        });
        assert_eq!(k, 5, "one offset per fragment");
        let mut sites = c.lattice.sites();
        sites.sort();
        let mut want = vec![
            (0, 0),
            (2, 0),
            (0, 1),
            (2, 1),
            (3, 1),
            (1, 2),
            (2, 2),
            (3, 2),
            (2, 3),
        ];
        want.sort();
        assert_eq!(sites, want);
        assert_eq!(c.heights, vec![2, 3, 4, 3]);
        assert_eq!(cut.portions, 4);
        assert_eq!(cut.fragments, 5);
        assert_eq!(
            cut.histogram().into_iter().collect::<Vec<_>>(),
            vec![(1, 3), (3, 2)]
        );
    }
}

#[test]
fn batching_and_thread_count_do_not_change_a_generation() {
    let s = scene(60_000, 192, 12, 6, 9);
    let start = initial_state(&s).lattice;
    let mut reference: Option<Vec<Lattice>> = None;
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        for batch in [1, 2, 3, 1000] {
            let states = pool.install(|| {
                let mut l = start.clone();
                let mut v = Vec::new();
                for g in 1..=s.generations {
                    let mut rng = Rng::new(s.seed, g as u64);
                    let (c, _) =
                        generation_batched(&l, s.mesh, batch, &mut |w| rng.below(w as u64) as u32);
                    l = c.lattice;
                    v.push(l.clone());
                }
                v
            });
            match &reference {
                None => reference = Some(states),
                Some(r) => assert!(*r == states, "threads {threads}, batch {batch}"),
            }
        }
    }
    // And `generation` (default batch) agrees with them.
    let mut rng = Rng::new(s.seed, 1);
    let (c, _) = generation(&start, s.mesh, &mut |w| rng.below(w as u64) as u32);
    assert!(c.lattice == reference.unwrap()[0]);
}
