//! Snapshots carry the fragment each disc settled in and how it came to rest.
//!
//! Independent check: the cut of generation g − 1 is recomputed here by brute force
//! (portions of the mesh, contacts by an O(n²) scan of each portion with the gap below
//! CONTACT_TOL, union–find, the ordering rule of the paper's reading in
//! `offlattice::fragments`), not by `fragments::cut`; the discs with fragment id k in
//! `packing_g` must be exactly the k-th fragment of that cut — same number of discs, same
//! radii, same pairwise distances (they settled as one rigid body), in settling order.
//! The rest words are checked against the rest counters of `generations.csv`.

use crumble::core::tolerances::CONTACT_TOL;
use crumble::io::import::read_packing_file;
use crumble::scene::Scene;
use std::collections::BTreeMap;
use std::path::Path;

struct Row {
    x: f64,
    y: f64,
    r: f64,
    fragment: i64,
    rest: String,
}

/// Parse `packing_NNNN.csv` by hand: header `x,y,r,fragment,rest`.
fn read_rows(path: &Path) -> Vec<Row> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "x,y,r,fragment,rest");
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 5, "{l}");
            Row {
                x: f[0].parse().unwrap(),
                y: f[1].parse().unwrap(),
                r: f[2].parse().unwrap(),
                fragment: f[3].parse().unwrap(),
                rest: f[4].to_string(),
            }
        })
        .collect()
}

fn find(p: &mut [usize], mut a: usize) -> usize {
    while p[a] != a {
        p[a] = p[p[a]];
        a = p[a];
    }
    a
}

/// Brute-force cut: fragments (lists of (x, y, r)) in deposition order.
fn brute_cut(rows: &[Row], mesh: f64, width: f64) -> Vec<Vec<(f64, f64, f64)>> {
    let ncol = (width / mesh).round() as i64;
    let mut portions: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
    for (j, d) in rows.iter().enumerate() {
        let col = ((d.x / mesh).floor() as i64).clamp(0, ncol - 1);
        let row = (d.y / mesh).floor().max(0.0) as i64;
        portions.entry((row, col)).or_default().push(j);
    }
    let mut out = Vec::new();
    for (_, mut idx) in portions {
        idx.sort_by(|&a, &b| {
            rows[a]
                .y
                .total_cmp(&rows[b].y)
                .then(rows[a].x.total_cmp(&rows[b].x))
        });
        let n = idx.len();
        let mut p: Vec<usize> = (0..n).collect();
        for a in 0..n {
            for b in a + 1..n {
                let (u, v) = (&rows[idx[a]], &rows[idx[b]]);
                let gap = ((u.x - v.x).powi(2) + (u.y - v.y).powi(2)).sqrt() - u.r - v.r;
                if gap < CONTACT_TOL {
                    let (ra, rb) = (find(&mut p, a), find(&mut p, b));
                    p[ra.max(rb)] = ra.min(rb);
                }
            }
        }
        // Components in the order of their lowest disc, discs in (y, x) order.
        let mut slot: BTreeMap<usize, usize> = BTreeMap::new();
        let first = out.len();
        for a in 0..n {
            let root = find(&mut p, a);
            let k = *slot.entry(root).or_insert_with(|| {
                out.push(Vec::new());
                out.len() - 1
            });
            let d = &rows[idx[a]];
            out[k].push((d.x, d.y, d.r));
        }
        debug_assert!(out.len() >= first);
    }
    out
}

fn column(csv: &str, name: &str) -> Vec<u64> {
    let mut lines = csv.lines();
    let h: Vec<&str> = lines.next().unwrap().split(',').collect();
    let c = h.iter().position(|&x| x == name).unwrap();
    lines
        .map(|l| l.split(',').nth(c).unwrap().parse().unwrap())
        .collect()
}

const SCENE: &str = "OffLattice(discs: 3000, width: 80.0, mesh: 10.0, generations: 4, seed: 3,
    output: (snapshot_every: 1, pictures: false))";

#[test]
fn snapshot_fragments_are_the_components_of_the_previous_cut_in_settling_order() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let scene = Scene::from_ron(SCENE).unwrap();
    crumble::run::run(&scene, &[], &dir, true).unwrap();
    let gens = std::fs::read_to_string(dir.join("generations.csv")).unwrap();
    let (jammed, hooked, hanging, frozen, nfrag) = (
        column(&gens, "jammed"),
        column(&gens, "jammed_hooked"),
        column(&gens, "hanging"),
        column(&gens, "frozen_cap"),
        column(&gens, "fragments"),
    );
    // Generation 0: each sedimented disc is its own fragment, numbered in order.
    let g0 = read_rows(&dir.join("packing_0000.csv"));
    assert!(g0.iter().enumerate().all(|(j, d)| d.fragment == j as i64));
    let w0 = |w: &str| g0.iter().filter(|d| d.rest == w).count() as u64;
    assert_eq!(w0("jammed") + w0("hooked"), jammed[0]);
    assert_eq!((w0("hanging"), w0("frozen")), (hanging[0], frozen[0]));
    assert_eq!(
        w0("stable") + w0("hanging") + w0("jammed") + w0("hooked") + w0("frozen"),
        3000
    );
    let mut prev = g0;
    let mut checked = 0;
    for g in 1..=4u32 {
        let cur = read_rows(&dir.join(format!("packing_{g:04}.csv")));
        let cut = brute_cut(&prev, 10.0, 80.0);
        assert_eq!(cut.len() as u64, nfrag[g as usize], "generation {g}");
        // Fragment ids appear in settling order 0, 1, 2, … as contiguous runs.
        let mut groups: Vec<Vec<&Row>> = Vec::new();
        for d in &cur {
            if d.fragment as usize == groups.len() {
                groups.push(Vec::new());
            }
            assert_eq!(d.fragment as usize, groups.len() - 1, "ids out of order");
            groups.last_mut().unwrap().push(d);
        }
        assert_eq!(groups.len(), cut.len());
        let mut rests: BTreeMap<&str, u64> = BTreeMap::new();
        for (k, (grp, frag)) in groups.iter().zip(&cut).enumerate() {
            assert_eq!(grp.len(), frag.len(), "generation {g}, fragment {k}");
            assert!(grp.iter().all(|d| d.rest == grp[0].rest));
            *rests.entry(grp[0].rest.as_str()).or_default() += 1;
            for a in 0..grp.len() {
                assert_eq!(grp[a].r, frag[a].2, "radii in the cut's disc order");
                for b in a + 1..grp.len() {
                    let dx = grp[a].x - grp[b].x;
                    let dx = dx - 80.0 * (dx / 80.0).round();
                    let now = (dx * dx + (grp[a].y - grp[b].y).powi(2)).sqrt();
                    let then =
                        ((frag[a].0 - frag[b].0).powi(2) + (frag[a].1 - frag[b].1).powi(2)).sqrt();
                    assert!(
                        (now - then).abs() < 1e-9,
                        "generation {g} fragment {k}: {now} vs {then}"
                    );
                    checked += 1;
                }
            }
        }
        let n = |w: &str| rests.get(w).copied().unwrap_or(0);
        let gi = g as usize;
        assert_eq!(
            n("jammed") + n("hooked"),
            jammed[gi],
            "generation {g}: {rests:?}"
        );
        assert_eq!(n("hooked"), hooked[gi]);
        assert_eq!(n("hanging"), hanging[gi]);
        assert_eq!(n("frozen"), frozen[gi]);
        assert_eq!(
            n("stable") + n("hanging") + n("jammed") + n("hooked") + n("frozen"),
            cut.len() as u64
        );
        // The x,y,r reader of initial packings reads the five-column file.
        let xyr = read_packing_file(&dir.join(format!("packing_{g:04}.csv"))).unwrap();
        assert_eq!(xyr.len(), cur.len());
        assert!(xyr.iter().zip(&cur).all(|(a, d)| *a == (d.x, d.y, d.r)));
        prev = cur;
    }
    assert!(checked > 1000, "only {checked} pair distances compared");
}

#[test]
fn a_given_packing_has_no_fragment_and_rest_given() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("hex.csv");
    // Discs of radius 1 in one row on the floor, in a file with extra columns (ignored).
    let mut text = String::from("id,x,y,r,note\n");
    for i in 0..20 {
        text.push_str(&format!("{i},{},1,1,a\n", 2 * i + 1));
    }
    std::fs::write(&file, text).unwrap();
    let discs = read_packing_file(&file).unwrap();
    assert_eq!(discs.len(), 20);
    assert_eq!(discs[3], (7.0, 1.0, 1.0), "columns taken by header name");
    let scene = Scene::from_ron(&format!(
        "OffLattice(width: 40.0, mesh: 10.0, generations: 1, radius: Fixed(1.0), initial: File({:?}), output: (pictures: false))",
        file
    ))
    .unwrap();
    let dir = tmp.path().join("run");
    crumble::run::run(&scene, &[], &dir, true).unwrap();
    let g0 = read_rows(&dir.join("packing_0000.csv"));
    assert!(g0.iter().all(|d| d.fragment == -1 && d.rest == "given"));
    let g1 = read_rows(&dir.join("packing_0001.csv"));
    assert!(g1.iter().all(|d| d.fragment >= 0 && d.rest != "given"));
}
