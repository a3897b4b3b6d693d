//! Settling a generation's fragments in parallel changes no bit of the output:
//! byte-identical for any `--threads`, and identical to the sequential order.
//!
//! What is guarded: `settling: Dynamics(parallel: true)` settles each batch of fragments (one
//! per thread) at once on the deposit as it is, and keeps a speculative result only when
//! nothing committed before it since could have changed it (the deposit's top unchanged, no
//! new disc in a column its searches visited: `offlattice::cycles::settle_speculatively`);
//! otherwise it settles the fragment again. Each test compares against the plain sequential
//! loop, which settles one fragment after the other with no speculation at all (the
//! independent reference: it shares the settling method, not the speculation or its
//! validation):
//! - whole runs (the sedimentation of generation 0 and the cycles) in a library (2 and 3
//!   lanes) and by `crumble::run::run`: with 2 threads every file of the
//!   run directory equals the 1-thread run's byte for byte (timing fields aside: the
//!   `seconds` column, the `timing` object of summary.json, where the speculation's counts
//!   are), and every fragment's final discs and contacts equal the plain loop's; the run
//!   must have kept some speculative results and rejected some for each reason, else the
//!   test would not test the validation;
//! - hand-made pairs of fragments on a hand-made deposit whose outcome is known from the
//!   geometry: far apart below the top (kept), side by side (rejected: the second's corridor
//!   holds the first), the first landing on the highest point (rejected: the release height
//!   of the second moves), each equal to the sequential settling bit for bit;
//! - `Deposit::search_visits` against a brute force over the discs a search returns;
//! - the footprint's claim itself: a settling repeated with discs added in columns its
//!   footprint does not visit (the top unchanged) gives the same bits, and a disc added on
//!   its path changes them;
//! - structurally, every deposit disc a settling's rapier world models (its corridor and
//!   every growth) lies in a column its footprint visits, releases at the periodic edges
//!   included (a footprint without the corridor passed every other test; this one fails
//!   then);
//! - a lane gets a world per fragment even if its `reuse` field is set (a public field; a
//!   kept world would carry the fragment before into the next one's bits).
//!
//! Limits: the exactness argument holds for a method whose result depends only on what its
//! footprint covers (a `Dynamics` world per fragment); the counts are consistency checks of
//! the validation rule on hand-worked geometry, the equality with the sequential loop is the
//! independent check.

use crate::support::{self, assert_same_trace, deposit_bits, offlattice, pool, simulation, Trace};
use crumble::offlattice::cycles::{settle_speculatively, Speculation};
use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::settle::dynamics::Dynamics;
use crumble::offlattice::settle::dynamics::DynamicsParams;
use crumble::offlattice::settle::{settle_into, Fragment, Release, SettlingMethod};
use crumble::scene::Scene;
use std::path::Path;

/// A dynamics scene with many fragments per generation, settled in parallel.
const SCENE: &str = "discs: 900, width: 96.0, mesh: 8.0, generations: 2, seed: 3, \
                     settling: Dynamics(friction: 0.5, parallel: true), \
                     output: (pictures: false)";

fn trace(threads: usize, speculate: bool) -> (Trace, Speculation) {
    support::trace(&offlattice(SCENE), threads, speculate)
}

#[test]
fn two_lanes_settle_every_fragment_as_the_sequential_loop() {
    // One thread: the plain loops, for the sedimentation and the cycles.
    let (reference, none) = trace(1, false);
    assert_eq!(
        none,
        Speculation::default(),
        "the plain loop speculates nothing"
    );
    let (parallel, spec) = trace(2, true);
    assert_same_trace(&parallel, &reference, &format!("in parallel ({spec:?})"));
    // The validation was exercised both ways, for both reasons.
    assert!(spec.speculated > 0 && spec.accepted > 0, "{spec:?}");
    assert!(
        spec.rejected_top > 0 && spec.rejected_columns > 0,
        "{spec:?}"
    );
    assert_eq!(
        spec.rejected_unknown, 0,
        "Dynamics(parallel) reports its footprint"
    );
    assert_eq!(
        spec.speculated,
        spec.accepted + spec.rejected_top + spec.rejected_columns + spec.rejected_unknown,
        "{spec:?}"
    );
}

#[test]
fn three_lanes_settle_every_fragment_as_the_sequential_loop() {
    // Three lanes: speculations two fragments deep, and those behind a rejected one in
    // their round waiting for a later round with their own snapshot; the same result.
    let (reference, _) = trace(1, false);
    let (parallel, spec) = trace(3, true);
    assert_eq!(parallel, reference, "{spec:?}");
    assert!(
        spec.accepted > 0 && spec.rejected_top + spec.rejected_columns > 0,
        "{spec:?}"
    );
}

/// The files of a run directory, timing fields removed: `seconds` columns of the CSV
/// tables and the `timing` object of `summary.json`.
fn run_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
        .into_iter()
        .map(|n| {
            let bytes = std::fs::read(dir.join(&n)).unwrap();
            let bytes = if n.ends_with(".json") {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                v.as_object_mut().unwrap().remove("timing");
                serde_json::to_vec(&v).unwrap()
            } else if n.ends_with(".csv") {
                let text = String::from_utf8(bytes).unwrap();
                let col = text
                    .lines()
                    .next()
                    .and_then(|h| h.split(',').position(|c| c == "seconds"));
                text.lines()
                    .map(|l| {
                        let mut c: Vec<&str> = l.split(',').collect();
                        if let Some(i) = col {
                            c.remove(i);
                        }
                        c.join(",")
                    })
                    .collect::<Vec<_>>()
                    .join("\n")
                    .into_bytes()
            } else {
                bytes
            };
            (n, bytes)
        })
        .collect()
}

#[test]
fn run_directory_is_byte_identical_for_1_and_2_threads() {
    let scene = Scene::from_ron(&format!("OffLattice({SCENE})")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    let mut speculation = Vec::new();
    for threads in [1, 2] {
        let out = dir.path().join(format!("t{threads}"));
        pool(threads).install(|| crumble::run::run(&scene, &[], &out, true).unwrap());
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
        speculation.push(summary["timing"]["speculation"].clone());
        files.push(run_files(&out));
    }
    assert!(
        files[0].len() >= 4,
        "{:?}",
        files[0].iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    assert_eq!(
        files[0].iter().map(|f| &f.0).collect::<Vec<_>>(),
        files[1].iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    for (a, b) in files[0].iter().zip(&files[1]) {
        assert!(a.1 == b.1, "{} differs between 1 and 2 threads", a.0);
    }
    // One thread settles in order, without speculating; two speculate.
    assert!(speculation[0].is_null(), "{}", speculation[0]);
    assert!(
        speculation[1]["accepted"].as_u64().unwrap() > 0,
        "{}",
        speculation[1]
    );
}

/// A hand-made deposit, width 120: a bed of touching unit discs on the floor (centres at
/// odd x, y = 1) and two stacks of unit discs at x = 4 and 6 up to y = 19: its top is 20,
/// far above the bed (2).
fn towered_bed() -> Deposit {
    let mut d = Deposit::new(120.0, 1.0);
    for k in 0..60 {
        d.insert(1.0 + 2.0 * k as f64, 1.0, 1.0);
    }
    for k in 0..9 {
        for x in [4.0, 6.0] {
            d.insert(x, 3.0 + 2.0 * k as f64, 1.0);
        }
    }
    d
}

fn method() -> Box<dyn SettlingMethod> {
    Box::new(Dynamics::new(DynamicsParams {
        parallel: true,
        ..DynamicsParams::DEFAULT
    }))
}

/// Settle a unit disc at `xa`, then one at `xb`, on two lanes and one after the other;
/// the final discs must agree bit for bit. Returns the speculation's counts.
fn pair(xa: f64, xb: f64) -> Speculation {
    let disc = Fragment::from_world([(0.0, 0.0, 1.0)]);
    let frags = vec![disc.clone(), disc];
    let releases = [Release { x: xa, angle: 0.3 }, Release { x: xb, angle: 0.3 }];
    let mut sequential = towered_bed();
    let mut one = method();
    for (f, r) in frags.iter().zip(releases) {
        settle_into(&mut *one, f, r, &mut sequential);
    }
    let mut parallel = towered_bed();
    let mut lanes = vec![method(), method()];
    let spec = settle_speculatively(
        &mut lanes,
        &frags,
        &releases,
        &mut parallel,
        &mut |_, _, _, _, _| {},
    );
    assert_eq!(
        deposit_bits(&parallel),
        deposit_bits(&sequential),
        "{xa} then {xb}: {spec:?}"
    );
    assert_eq!(spec.speculated, 1);
    spec
}

#[test]
fn disjoint_corridors_below_the_top_are_kept() {
    // Grooves of the bed at x = 30 and 90: each disc settles at y = 1 + √3 < 20, 60 radii
    // apart; a unit disc's corridor spans its x ± (1 + 4 margin), its footprint 3 more.
    let spec = pair(30.0, 90.0);
    assert_eq!(spec.accepted, 1, "{spec:?}");
}

#[test]
fn overlapping_corridors_are_settled_again() {
    // The second disc falls 2 radii beside the first, inside the first's corridor and it
    // inside the second's: its speculative result, computed without the first, is rejected.
    let spec = pair(60.0, 62.0);
    assert_eq!(spec.rejected_columns, 1, "{spec:?}");
    assert_eq!(spec.accepted, 0);
}

#[test]
fn a_raised_top_moves_every_later_release() {
    // The first lands in the groove between the stacks' top discs (y = 19 + √3: the top
    // rises from 20 to 21.7); the second, 85 radii away, is released from higher up.
    let spec = pair(5.0, 90.0);
    assert_eq!(spec.rejected_top, 1, "{spec:?}");
    assert_eq!(spec.accepted, 0);
}

#[test]
fn search_visits_the_columns_a_search_returns() {
    // Brute force: the discs a search over all heights of the x range returns are exactly
    // those whose column it visits (searches read whole columns).
    let mut d = Deposit::new(50.0, 1.2);
    let mut rng = crumble::core::rng::Rng::new(7, 0);
    for _ in 0..400 {
        d.insert(
            rng.uniform() * 50.0,
            rng.uniform() * 30.0,
            0.5 + 0.7 * rng.uniform(),
        );
    }
    for q in 0..200 {
        let xlo = -60.0 + 170.0 * rng.uniform();
        let xhi = xlo + 30.0 * rng.uniform();
        let mut seen = vec![false; d.len()];
        d.for_each_in_box(xlo, xhi, f64::NEG_INFINITY, f64::INFINITY, |j, _, _| {
            seen[j as usize] = true
        });
        for (j, &s) in seen.iter().enumerate() {
            assert_eq!(
                d.search_visits(xlo, xhi, j as u32),
                s,
                "query {q}: [{xlo}, {xhi}], disc {j}"
            );
        }
    }
}

/// The same deposit, its discs inserted in the same order (so its columns are the same).
fn copy(d: &Deposit) -> Deposit {
    let mut c = Deposit::new(d.width(), d.rmax());
    for disc in d.discs() {
        c.insert(disc.x, disc.y, disc.r);
    }
    c
}

/// Bits of a settling: its discs' final world positions and its rest.
fn settled_bits(m: &mut dyn SettlingMethod, f: &Fragment, r: Release, d: &Deposit) -> String {
    let out = m.settle(f, r, d);
    let world: Vec<[u64; 3]> = m
        .world()
        .iter()
        .map(|&(x, y, r)| [x.to_bits(), y.to_bits(), r.to_bits()])
        .collect();
    format!("{world:?} {:?} {:?}", out.rest, out.steps)
}

/// A packing of 800 discs (width 80, scene seed `seed`) and the first `n` fragments of its
/// cut by a mesh of 10: the real fragments the footprint tests settle onto it.
fn real_fragments(seed: u64, n: usize) -> (Deposit, Vec<Fragment>) {
    let scene = offlattice(&format!(
        "discs: 800, width: 80.0, mesh: 10.0, generations: 1, seed: {seed}"
    ));
    let base = simulation(&scene).deposit;
    let cut = crumble::offlattice::model::fragments::cut(&base, 10.0, 1e-9);
    let frags = cut
        .fragments
        .iter()
        .take(n)
        .map(|d| Fragment::from_world(d.iter().copied()))
        .collect();
    (base, frags)
}

#[test]
fn discs_outside_the_footprint_change_no_bit_of_a_settling() {
    // The footprint's claim, directly: a settling repeated on the deposit with discs added
    // in columns its footprint does not visit (below the top, so the top stays) gives the
    // same bits; discs added on its path change them (so the comparison can fail).
    let (base, frags) = real_fragments(5, 12);
    let mut rng = crumble::core::rng::Rng::new(11, 0);
    let mut changed_on_path = 0;
    let mut tried = 0;
    for frag in &frags {
        let release = Release {
            x: rng.uniform() * 80.0,
            angle: rng.uniform() * std::f64::consts::TAU,
        };
        let mut m = method();
        let before = settled_bits(&mut *m, &frag, release, &base);
        let fp = m
            .footprint()
            .expect("a world per fragment reports its footprint");
        let path: Vec<(f64, f64, f64)> = m.world().to_vec();
        // 40 discs of radius 0.5 outside the footprint's columns, below the top.
        let mut outside = copy(&base);
        let mut added = 0;
        while added < 40 {
            let x = rng.uniform() * 80.0;
            if base.search_visits_x(fp.xlo, fp.xhi, x) {
                continue;
            }
            outside.insert(x, 0.5 + rng.uniform() * (base.top() - 1.5), 0.5);
            added += 1;
        }
        assert_eq!(outside.top(), base.top());
        tried += 1;
        assert_eq!(
            settled_bits(&mut *method(), &frag, release, &outside),
            before,
            "fragment of {} discs released at {release:?}: footprint {fp:?}",
            frag.len()
        );
        // One disc on its path: just above where its first disc came to rest.
        let mut on_path = copy(&base);
        let (x, y, r) = path[0];
        on_path.insert(x, y + r + 0.6, 0.5);
        if on_path.top() == base.top()
            && settled_bits(&mut *method(), &frag, release, &on_path) != before
        {
            changed_on_path += 1;
        }
    }
    assert_eq!(tried, 12);
    assert!(changed_on_path > 0, "no disc on a path changed a settling");
}

#[test]
fn every_disc_a_world_models_lies_in_a_column_its_footprint_visits() {
    // The corridor part of the footprint, structurally (a review found that a footprint of
    // the body's own searches only passed every other test: rapier happened to give the
    // same bits without the corridor's far colliders, which it does not promise). Every
    // deposit disc put in the fragment's rapier world (the corridor, all its growths)
    // must lie in a column the footprint visits, else a disc committed there by an earlier
    // lane could change the world and the speculation would be kept wrongly. Fragments of
    // a real cut released across the whole width, the periodic edges included.
    let (base, frags) = real_fragments(7, 24);
    let mut rng = crumble::core::rng::Rng::new(13, 0);
    let (mut checked, mut near_edge, mut grown) = (0, 0, 0);
    for (k, frag) in frags.iter().enumerate() {
        // Every fourth release within 3 radii of x = 0 or W (the corridor wraps).
        let x = if k % 4 == 0 {
            near_edge += 1;
            if k % 8 == 0 {
                rng.uniform() * 3.0
            } else {
                80.0 - rng.uniform() * 3.0
            }
        } else {
            rng.uniform() * 80.0
        };
        let release = Release {
            x,
            angle: rng.uniform() * std::f64::consts::TAU,
        };
        let mut m = Dynamics::new(DynamicsParams {
            parallel: true,
            ..DynamicsParams::DEFAULT
        });
        let mut d = copy(&base);
        settle_into(&mut m, &frag, release, &mut d);
        let fp = m
            .footprint()
            .expect("a world per fragment reports its footprint");
        assert!(
            !m.last.modelled_discs.is_empty(),
            "a world with no deposit disc"
        );
        for &j in &m.last.modelled_discs {
            assert!(
                base.search_visits(fp.xlo, fp.xhi, j),
                "fragment {k} released at {release:?}: modelled disc {j} at x = {} outside \
                 the footprint {fp:?}",
                base.discs()[j as usize].x
            );
            checked += 1;
        }
        grown += (m.last.grew > 0) as u32;
    }
    assert!(checked > 100 && near_edge >= 6, "{checked} {near_edge}");
    // Not every world stays at its first corridor (else the growth is not tested).
    assert!(grown > 0, "no corridor grew");
}

/// The exactness argument needs a world per fragment; `Dynamics.speedups.reuse` is a public field,
/// and a lane with it set would carry the world (and its contact order) of the fragment
/// before into the next one. With `parallel: true` it is ignored: the second of two
/// settlings on one lane builds its own world, reports a footprint, and gives the bits of
/// a fresh method.
#[test]
fn a_parallel_lane_builds_a_world_per_fragment_even_with_reuse_set() {
    let disc = Fragment::from_world([(0.0, 0.0, 1.0)]);
    let params = DynamicsParams {
        parallel: true,
        ..DynamicsParams::DEFAULT
    };
    let mut lane = Dynamics::new(params.clone());
    lane.speedups.reuse = true;
    let mut dep = towered_bed();
    settle_into(
        &mut lane,
        &disc,
        Release {
            x: 30.0,
            angle: 0.3,
        },
        &mut dep,
    );
    let second = Release {
        x: 31.0,
        angle: 0.3,
    };
    let mut fresh = Dynamics::new(params);
    let expected = settled_bits(&mut fresh, &disc, second, &dep);
    let got = settled_bits(&mut lane, &disc, second, &dep);
    assert!(
        lane.last.built,
        "the second settling built a world of its own"
    );
    assert!(lane.footprint().is_some(), "and reports its footprint");
    assert_eq!(got, expected, "bit for bit a fresh method's");
}
