//! Property-based fuzzing (proptest): random and mutated scene texts, override
//! strings and packing files fed to the loader and to the checks `crumble check` and
//! `crumble run` make (`resources::check_runnable`): never a panic, always a scene or a
//! named error. Random small valid scenes run a few generations without a panic, an
//! overlap (brute force, tests/support) or a lost disc. Fixed case counts and a fixed seed
//! (deterministic runner): the same cases on every run, a few seconds in all.

use crate::support;
use crumble::scene::Scene;
use proptest::prelude::*;

fn runner(cases: u32, seed: u8) -> proptest::test_runner::TestRunner {
    support::fixed_runner(cases, seed, 200)
}

/// Scene texts to mutate: every shipped and test scene.
fn seeds() -> Vec<String> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut v = Vec::new();
    for d in ["scenes", "tests/scenes/good", "tests/scenes/bad"] {
        for e in std::fs::read_dir(root.join(d)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "ron") {
                v.push(std::fs::read_to_string(p).unwrap());
            }
        }
    }
    v.sort();
    v
}

/// Tokens a mutation inserts: numbers at and beyond every limit, RON punctuation, names.
const TOKENS: &[&str] = &[
    "0",
    "-1",
    "1",
    "2.5",
    "1e300",
    "-1e300",
    "1e-300",
    "NaN",
    "inf",
    "-inf",
    "1e12",
    "4294967296",
    "18446744073709551616",
    "100000000000000000000000",
    "-0.0",
    "0.001",
    "(",
    ")",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "//",
    "\u{feff}",
    "Some(",
    "None",
    "true",
    "discs: ",
    "width: ",
    "mesh: ",
    "radius: Fixed(",
    "initial: Discs([(",
    "initial: File(\"",
    "generations: ",
    "seed: ",
    "output: (",
    "snapshots: [",
    "checkpoint_every: ",
    "Lattice(",
    "OffLattice(",
    "particles: ",
    "Uniform(min: ",
    "Gaussian(mean: ",
    "relative_sd: ",
    "truncate_sd: ",
    "max_pivot_steps: ",
    "settling: ",
];

/// Check a scene text as `crumble check` would: load, then the run's checks. Any outcome
/// but a panic is fine; an error must say something.
fn check_text(text: &str) -> bool {
    match Scene::from_ron(text) {
        Ok(s) => {
            if let Err(e) = crumble::run::prepare::check_runnable(&s, 2) {
                assert!(!e.to_string().is_empty());
            }
            true
        }
        Err(e) => {
            assert!(!e.to_string().is_empty());
            false
        }
    }
}

fn edit() -> impl Strategy<Value = support::Edit> {
    support::edit(TOKENS.len(), 8)
}

fn apply(text: &str, edits: &[support::Edit]) -> String {
    support::mutate(text, edits, TOKENS)
}

#[test]
fn mutated_scene_texts_never_panic() {
    let seeds = seeds();
    let strategy = (0..seeds.len(), prop::collection::vec(edit(), 1..6));
    let loaded = std::sync::atomic::AtomicUsize::new(0);
    runner(600, 1)
        .run(&strategy, |(k, edits)| {
            if check_text(&apply(&seeds[k], &edits)) {
                loaded.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
            Ok(())
        })
        .unwrap();
    // The mutations reach the checks after parsing, not only the parser.
    let loaded = loaded.into_inner();
    assert!(
        loaded >= 15,
        "only {loaded} of 600 mutated scenes parsed and validated"
    );
    println!("{loaded} of 600 mutated scenes loaded");
}

#[test]
fn random_bytes_as_scene_text_never_panic() {
    let strategy = prop::collection::vec(any::<u8>(), 0..200);
    runner(400, 2)
        .run(&strategy, |bytes| {
            check_text(&String::from_utf8_lossy(&bytes));
            Ok(())
        })
        .unwrap();
}

const KEYS: &[&str] = &[
    "discs",
    "radius",
    "width",
    "mesh",
    "initial",
    "generations",
    "seed",
    "max_pivot_steps",
    "own_disc_pivot",
    "settling",
    "particles",
    "output.snapshots",
    "output.snapshot_every",
    "output.pictures",
    "output.checkpoint_every",
    "nope",
    "output.nope",
    "",
];

const VALUES: &[&str] = &[
    "0",
    "1",
    "-1",
    "3",
    "10",
    "15",
    "45",
    "1e300",
    "NaN",
    "inf",
    "1e-300",
    "0.5",
    "18446744073709551616",
    "Fixed(1.0)",
    "Fixed(0.001)",
    "Uniform(min: 0.5, max: 1.5)",
    "Gaussian(mean: 1.0, relative_sd: 0.7)",
    "Sedimentation",
    "Discs([(1.0, 1.0, 1.0)])",
    "Discs([])",
    "File(\"no_such_file.csv\")",
    "[1, 2]",
    "[99]",
    "true",
    "false",
    "Kinematic",
    "(",
    "\"",
    "",
    "1e12",
];

#[test]
fn random_override_lists_never_panic_and_never_half_change_the_scene() {
    let bases = [
        Scene::from_ron("OffLattice(discs: 100, width: 20.0, mesh: 10.0, generations: 2)").unwrap(),
        Scene::from_ron("Lattice(particles: 100, width: 64, mesh: 8, generations: 2)").unwrap(),
    ];
    let one = (0..KEYS.len(), 0..VALUES.len(), any::<bool>());
    let strategy = (0..2usize, prop::collection::vec(one, 0..5));
    runner(600, 3)
        .run(&strategy, |(b, list)| {
            let overrides: Vec<String> = list
                .iter()
                .map(|&(k, v, eq)| {
                    if eq {
                        format!("{}={}", KEYS[k], VALUES[v])
                    } else {
                        format!("{}{}", KEYS[k], VALUES[v])
                    }
                })
                .collect();
            let mut s = bases[b].clone();
            match s.apply_overrides(&overrides) {
                Ok(()) => {
                    let _ = crumble::run::prepare::check_runnable(&s, 2);
                }
                Err(e) => {
                    prop_assert!(!e.to_string().is_empty());
                    prop_assert_eq!(&s, &bases[b], "failed overrides changed the scene");
                }
            }
            Ok(())
        })
        .unwrap();
}

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        (-50.0f64..50.0).prop_map(|x| x.to_string()),
        (0.5f64..2.0).prop_map(|x| x.to_string()),
        prop::sample::select(vec![
            "NaN", "inf", "-inf", "1e300", "1e11", "-1", "0", "1e-300", "x", "", "1,2",
        ])
        .prop_map(str::to_string),
    ]
}

#[test]
fn random_packing_files_never_panic() {
    let dir = tempfile::tempdir().unwrap();
    let line = prop_oneof![
        8 => (number(), number(), number()).prop_map(|(x, y, r)| format!("{x},{y},{r}")),
        1 => Just("x,y,r".to_string()),
        1 => Just("# comment".to_string()),
        1 => Just(String::new()),
        1 => Just("\u{feff}x,y,r".to_string()),
    ];
    let strategy = (prop::collection::vec(line, 0..30), 1u32..4);
    let n = std::sync::atomic::AtomicUsize::new(0);
    runner(300, 4)
        .run(&strategy, |(lines, cells)| {
            let n = n.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let p = dir.path().join(format!("p{n}.csv"));
            std::fs::write(&p, lines.join("\n")).unwrap();
            let w = 10.0 * cells as f64 + 20.0;
            let text = format!(
                "OffLattice(width: {w:?}, mesh: 10.0, generations: 1, initial: File({:?}))",
                p.display().to_string()
            );
            match Scene::from_ron(&text) {
                Ok(s) => {
                    if let Err(e) = crumble::run::prepare::check_runnable(&s, 2) {
                        prop_assert!(!e.to_string().is_empty());
                    }
                }
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn random_small_valid_scenes_run_without_overlap_or_lost_disc() {
    let radius = prop_oneof![
        Just("Fixed(1.0)".to_string()),
        (0.0f64..0.3).prop_map(|sd| format!("Gaussian(mean: 1.0, relative_sd: {sd:?})")),
        (0.5f64..1.0).prop_map(|lo| format!("Uniform(min: {lo:?}, max: {:?})", 2.0 - lo)),
    ];
    let strategy = (
        20usize..400,
        3u32..8,
        prop::sample::select(vec![5.0f64, 6.0, 10.0]),
        radius,
        1u32..4,
        any::<u64>(),
        any::<bool>(),
    );
    let ran = std::sync::atomic::AtomicUsize::new(0);
    runner(24, 5)
        .run(&strategy, |(discs, cells, mesh, radius, generations, seed, own)| {
            let text = format!(
                "discs: {discs}, radius: {radius}, width: {:?}, mesh: {mesh:?}, generations: {generations}, seed: {seed}, own_disc_pivot: {own}",
                mesh * cells as f64
            );
            let scene = match Scene::from_ron(&format!("OffLattice({text})")) {
                Ok(Scene::OffLattice(s)) => s,
                // Too narrow for the mesh and radii: a named error is a valid outcome.
                Err(e) => {
                    prop_assert!(e.to_string().contains("width") || e.to_string().contains("mesh"), "{e}");
                    return Ok(());
                }
                Ok(_) => unreachable!(),
            };
            ran.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let mut sim = support::simulation(&scene);
            for g in 1..=generations {
                let (st, _) = sim.generation(g);
                prop_assert_eq!(st.discs, discs, "generation {} lost discs", g);
                let (ov, pair) = support::brute_max_overlap(sim.deposit.discs(), scene.width);
                prop_assert!(ov < 1e-9, "generation {}: overlap {} at {:?} ({})", g, ov, pair, text);
            }
            Ok(())
        })
        .unwrap();
    let ran = ran.into_inner();
    assert!(ran >= 12, "only {ran} of 24 random scenes were valid");
}
