//! Property-based fuzzing of the built binary (proptest): mutated scenes, sweep files, CSV
//! packings and LAMMPS dumps given to `crumble check`, `crumble run` (one or two
//! generations) and `crumble sweep`, as a user would, in a folder that also holds files
//! crumble did not write. Every command must end within a time limit with exit 0, or exit 1
//! and a `crumble:` line naming a field or a file; never a panic, an abort or a signal; and
//! no file outside `--out` may change. The in-process fuzzing (tests/oracles/fuzz_scenes.rs)
//! reaches more cases per second; this one checks what only the process shows: exit codes,
//! stderr, hangs and the files on disk. Fixed case counts and seed: the same cases on every
//! run.

use crate::support::*;
use crumble::scene::Scene;
use crumble::studies::reproduce::sweep::SweepFile;
use proptest::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::Duration;

/// A command given a small input ends well within this on any test machine (the largest
/// work the cases allow, [`MAX_DISC_GENERATIONS`], takes a fraction of a second); a process
/// still running after it hangs.
const LIMIT: Duration = Duration::from_secs(90);

/// The largest run a case starts: discs × generations summed over a sweep's runs (lattice:
/// particles / [`LATTICE_PER_DISC`]). Larger valid inputs are legitimately long and are
/// only checked, not run.
const MAX_DISC_GENERATIONS: f64 = 3e4;
const LATTICE_PER_DISC: f64 = 50.0;

fn runner(cases: u32, seed: u8) -> proptest::test_runner::TestRunner {
    fixed_runner(cases, seed, 20)
}

/// Tokens a mutation inserts: numbers at and beyond the limits, RON and CSV punctuation.
const TOKENS: &[&str] = &[
    "0",
    "-1",
    "1",
    "7",
    "2.5",
    "1e300",
    "-1e300",
    "1e-300",
    "NaN",
    "inf",
    "1e12",
    "4294967296",
    "18446744073709551616",
    "-0.0",
    "0.001",
    "(",
    ")",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "\n",
    " ",
    "//",
    "\u{feff}",
    "Some(",
    "None",
    "true",
    "x",
    "ITEM: ",
    "e",
    ".",
];

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    prop::collection::vec(edit(TOKENS.len(), 6), 1..4)
}

fn apply(text: &str, edits: &[Edit]) -> String {
    mutate(text, edits, TOKENS)
}

/// A folder with the good test scenes and their packings (inputs the cases refer to), and
/// a file of the user's that no command is asked to touch.
fn workspace() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let good = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/good");
    for e in std::fs::read_dir(good).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, dir.path().join(p.file_name().unwrap())).unwrap();
    }
    std::fs::create_dir(dir.path().join("mine")).unwrap();
    write(dir.path(), "mine/notes.txt", "the user's own file\n");
    dir
}

/// Every file under `root` but `root/out`, with its bytes.
fn files_outside_out(root: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(dir: &Path, root: &Path, into: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p == root.join("out") {
                continue;
            }
            if p.is_dir() {
                walk(&p, root, into);
            } else {
                into.insert(p.clone(), std::fs::read(&p).unwrap_or_default());
            }
        }
    }
    let mut m = BTreeMap::new();
    walk(root, root, &mut m);
    m
}

/// Run the binary in `cwd`; a process still running after [`LIMIT`] is killed and fails
/// the case.
fn run_bounded(args: &[&str], cwd: &Path) -> Result<Output, TestCaseError> {
    crate::support::run_bounded(args, cwd, LIMIT).map_err(TestCaseError::fail)
}

/// Exit 0, or exit 1 with a `crumble:` line that names a field (in backticks or as
/// "field"), a file or a path; never a signal or a panic.
fn assert_clean_end(o: &Output, what: &str) -> Result<(), TestCaseError> {
    let e = String::from_utf8_lossy(&o.stderr);
    prop_assert!(
        !e.contains("panicked") && !e.contains("RUST_BACKTRACE"),
        "{what}: a panic: {e}"
    );
    match o.status.code() {
        Some(0) => Ok(()),
        Some(1) => {
            let line = e.lines().find(|l| l.starts_with("crumble: "));
            prop_assert!(
                line.is_some(),
                "{what}: exit 1 without a `crumble:` line: {e}"
            );
            let named = ["`", "field", ".ron", ".csv", ".dump", "file", "/", "line "];
            prop_assert!(
                named.iter().any(|n| e.contains(n)),
                "{what}: the error names no field or file: {e}"
            );
            Ok(())
        }
        other => Err(TestCaseError::fail(format!(
            "{what}: exit {other:?} ({:?}): {e}",
            o.status
        ))),
    }
}

/// discs × generations of a scene, for [`MAX_DISC_GENERATIONS`]; a packing file's discs are
/// few (the cases' files are small).
fn work(scene: &Scene) -> f64 {
    match scene {
        Scene::OffLattice(s) => s.discs.unwrap_or(1000) as f64 * f64::from(s.generations.max(1)),
        Scene::Lattice(s) => {
            s.particles as f64 / LATTICE_PER_DISC * f64::from(s.generations.max(1))
        }
    }
}

/// `check` then, when it accepts a small scene, `run` into `out`; nothing outside `out`
/// changes.
fn check_and_run(dir: &Path, scene_file: &str, text: &str) -> Result<bool, TestCaseError> {
    let before = files_outside_out(dir);
    let o = run_bounded(&["check", scene_file], dir)?;
    assert_clean_end(&o, &format!("check of {text:?}"))?;
    let small = Scene::load(&dir.join(scene_file)).is_ok_and(|s| work(&s) <= MAX_DISC_GENERATIONS);
    let ran = o.status.code() == Some(0) && small;
    if ran {
        let o = run_bounded(&["run", scene_file, "--out", "out", "--quiet"], dir)?;
        assert_clean_end(&o, &format!("run of {text:?}"))?;
    }
    prop_assert_eq!(
        files_outside_out(dir),
        before,
        "a file outside --out changed ({:?})",
        text
    );
    let _ = std::fs::remove_dir_all(dir.join("out"));
    Ok(ran)
}

fn texts(dir: &str, ext: &str) -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut v: Vec<String> = std::fs::read_dir(root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == ext))
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    v.sort();
    v
}

#[test]
fn mutated_scenes_through_the_binary_end_cleanly_and_touch_only_out() {
    let seeds = texts("tests/scenes/good", "ron");
    let dir = workspace();
    let ran = std::sync::atomic::AtomicUsize::new(0);
    runner(80, 11)
        .run(&(0..seeds.len(), edits()), |(k, e)| {
            let text = apply(&seeds[k], &e);
            write(dir.path(), "fuzz.ron", &text);
            if check_and_run(dir.path(), "fuzz.ron", &text)? {
                ran.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
            Ok(())
        })
        .unwrap();
    // The cases reach `run`, not only the parser's refusals.
    let ran = ran.into_inner();
    assert!(ran >= 3, "only {ran} of 80 mutated scenes ran");
    println!("{ran} of 80 mutated scenes ran");
}

#[test]
fn mutated_packing_files_and_dumps_through_the_binary_end_cleanly_and_touch_only_out() {
    let dir = workspace();
    let cases = [
        ("packing_file.ron", "packing_small.csv"),
        ("import_dump.ron", "import_soft.dump"),
    ];
    let originals: Vec<String> = cases
        .iter()
        .map(|(_, p)| std::fs::read_to_string(dir.path().join(p)).unwrap())
        .collect();
    let ran = std::sync::atomic::AtomicUsize::new(0);
    runner(80, 12)
        .run(&(0..cases.len(), edits()), |(k, e)| {
            let (scene, packing) = cases[k];
            let text = apply(&originals[k], &e);
            write(dir.path(), packing, &text);
            if check_and_run(dir.path(), scene, &text)? {
                ran.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
            Ok(())
        })
        .unwrap();
    let ran = ran.into_inner();
    // Most edits of a three-disc file break it (refusals are the point); some must run.
    assert!(ran >= 3, "only {ran} of 80 mutated packings ran");
    println!("{ran} of 80 mutated packings ran");
}

#[test]
fn mutated_sweep_files_through_the_binary_end_cleanly_and_touch_only_out() {
    let seeds = texts("tests/sweeps/good", "ron");
    let dir = workspace();
    let ran = std::sync::atomic::AtomicUsize::new(0);
    runner(40, 13)
        .run(&(0..seeds.len(), edits()), |(k, e)| {
            let text = apply(&seeds[k], &e);
            write(dir.path(), "fuzz_sweep.ron", &text);
            let before = files_outside_out(dir.path());
            // A valid sweep too large to run here is checked in process only.
            let small = match SweepFile::from_ron(&text).and_then(|s| s.runs()) {
                Ok(runs) => {
                    runs.iter().map(|r| work(&r.scene)).sum::<f64>() <= MAX_DISC_GENERATIONS
                }
                Err(_) => true,
            };
            if small {
                let args = [
                    "sweep",
                    "fuzz_sweep.ron",
                    "--out",
                    "out",
                    "--jobs",
                    "1",
                    "--quiet",
                ];
                let o = run_bounded(&args, dir.path())?;
                assert_clean_end(&o, &format!("sweep of {text:?}"))?;
                if o.status.code() == Some(0) {
                    ran.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                }
            }
            prop_assert_eq!(
                files_outside_out(dir.path()),
                before,
                "a file outside --out changed ({:?})",
                text
            );
            let _ = std::fs::remove_dir_all(dir.path().join("out"));
            Ok(())
        })
        .unwrap();
    println!("{} of 40 mutated sweeps ran", ran.into_inner());
}
