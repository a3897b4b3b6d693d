//! A redesign of the layout does not change what crumble computes.
//!
//! What broke: nothing yet; this pins the outputs of the shipped scenes, as the code before
//! the redesign (commit recorded in the golden file's first line) wrote them, so that moving
//! modules, merging the two run loops or writing the settling rule once cannot change a
//! single byte of a run directory, a sweep's analysis or a structure report unnoticed.
//!
//! How: every scene shipped in `scenes/` is run through the real `crumble` binary, made
//! small with `--set` (the same overrides before and after, so the comparison is exact),
//! plus the rule-variants quick plan (sweep + analyse + equilibrium check) and `crumble
//! structure` on one run. Every output file is hashed after removing only what depends on
//! the clock or the machine (listed in [`normalise`]); the hashes must equal
//! `tests/golden/shipped_scene_outputs.txt`.
//!
//! The golden file is written by the same test with `CRUMBLE_BLESS=1`; it was written once,
//! by the code before the redesign, and is not to be re-blessed to make a refactoring pass.
//! A change that is meant to change outputs (new physics, a new column) re-blesses it in
//! its own commit, saying why.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The shipped scenes that need the `dynamics` feature, with their overrides: pinned in the
/// golden file of the build with the feature.
fn dynamics_cases() -> Vec<(&'static str, Vec<&'static str>)> {
    vec![
        (
            "compare_small.ron",
            vec![
                "discs=300",
                "width=30.0",
                "generations=2",
                "settling=Dynamics()",
            ],
        ),
        (
            "dynamics_small.ron",
            vec!["discs=300", "width=30.0", "generations=2"],
        ),
    ]
}

/// The shipped scenes and the overrides that make each a few-second run. Every scene file
/// in `scenes/` that is a scene (not a sweep or a plan) must be listed here or in
/// [`dynamics_cases`]: checked below.
fn cases() -> Vec<(&'static str, Vec<&'static str>)> {
    let small_off = vec!["discs=2500", "width=60.0", "generations=4"];
    let mut v = vec![
        ("default.ron", small_off.clone()),
        ("mono.ron", small_off.clone()),
        (
            "paper_mesh20.ron",
            vec!["discs=3000", "width=100.0", "generations=4"],
        ),
        ("compare_small.ron", small_off.clone()),
        ("compare_mesh20.ron", small_off.clone()),
        ("custom_packing.ron", vec!["generations=5"]),
        ("import_csv.ron", vec!["generations=3"]),
        ("import_lammps.ron", vec!["generations=5"]),
        ("rule_rolling.ron", small_off.clone()),
        (
            "rule_quasi_static.ron",
            vec!["discs=1500", "width=60.0", "generations=3"],
        ),
        (
            "lattice.ron",
            vec!["particles=65536", "width=256", "generations=20"],
        ),
        (
            "lattice_paper_scale.ron",
            vec!["particles=65536", "width=256", "mesh=16", "generations=10"],
        ),
        (
            "fig1_offlattice.ron",
            vec!["discs=1500", "width=60.0", "generations=4"],
        ),
        (
            "fig6_lattice.ron",
            vec!["particles=16384", "width=256", "generations=40"],
        ),
    ];
    if cfg!(feature = "dynamics") {
        v.extend(dynamics_cases());
    }
    v
}

/// FNV-1a, 64 bits: a fingerprint for equality, not a cryptographic hash.
fn fnv(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

/// Keys of JSON objects whose values are read off the clock or the machine.
fn volatile_key(k: &str) -> bool {
    let k = k.to_ascii_lowercase();
    [
        "seconds",
        "timing",
        "wall",
        "rss",
        "cpu",
        "elapsed",
        "threads",
        "jobs",
        "per_second",
        "memory",
    ]
    .iter()
    .any(|w| k.contains(w))
}

fn strip_json(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            m.retain(|k, _| !volatile_key(k));
            m.values_mut().for_each(strip_json);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(strip_json),
        _ => {}
    }
}

/// The file's bytes without what depends on the clock or the machine: JSON keys of
/// [`volatile_key`]; CSV columns whose header names seconds; Markdown lines that quote wall
/// or CPU time. Everything else is compared to the byte.
fn normalise(path: &Path, bytes: Vec<u8>) -> Vec<u8> {
    let name = path.file_name().unwrap().to_string_lossy().to_string();
    if name.ends_with(".json") {
        let mut v: serde_json::Value = serde_json::from_slice(&bytes).expect("json");
        strip_json(&mut v);
        return serde_json::to_vec(&v).unwrap();
    }
    let text = match String::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => return e.into_bytes(),
    };
    if name.ends_with(".csv") {
        let mut lines = text.lines();
        let Some(header) = lines.next() else {
            return Vec::new();
        };
        let keep: Vec<bool> = header.split(',').map(|c| !volatile_key(c)).collect();
        let pick = |l: &str| -> String {
            l.split(',')
                .zip(&keep)
                .filter(|(_, k)| **k)
                .map(|(c, _)| c)
                .collect::<Vec<_>>()
                .join(",")
        };
        let mut out = pick(header);
        for l in lines {
            out.push('\n');
            out.push_str(&pick(l));
        }
        return out.into_bytes();
    }
    if name.ends_with(".md") {
        return markdown_without_timings(&text).into_bytes();
    }
    text.into_bytes()
}

/// A header cell of a Markdown table that names a time or a cost.
fn timing_header(cell: &str) -> bool {
    let c = cell.to_ascii_lowercase();
    [
        "wall", "seconds", "cost", "µs", " ms", "cpu", "time (s)", " s",
    ]
    .iter()
    .any(|w| c.trim_end().ends_with(w.trim()) || c.contains(w))
}

/// Markdown without what is read off the clock: prose lines that quote wall or CPU time or
/// the machine's load, and the cells of table columns whose header names a time or a cost.
fn markdown_without_timings(text: &str) -> String {
    // The stamp paragraph under the title (commit and load, `io::output::Stamp`, added
    // after the golden files were written): the line and the blank line that closes it.
    let unstamped;
    let text = match text.find("\nStamp: crumble commit") {
        Some(i) => {
            let end = text[i + 1..]
                .find("\n\n")
                .map_or(text.len(), |j| i + 1 + j + 1);
            unstamped = format!("{}{}", &text[..i + 1], &text[end + 1..]);
            unstamped.as_str()
        }
        None => text,
    };
    let prose_volatile = |l: &str| {
        let l = l.to_ascii_lowercase();
        [
            "wall", "seconds", "cpu", "µs", "load", " s ", " s.", " s,", " s)",
        ]
        .iter()
        .any(|w| l.contains(w))
    };
    let mut out = Vec::new();
    let mut drop: Vec<bool> = Vec::new();
    let mut in_table = false;
    for l in text.lines() {
        if l.starts_with('|') {
            let cells: Vec<&str> = l.trim_matches('|').split('|').collect();
            if !in_table {
                drop = cells.iter().map(|c| timing_header(c)).collect();
                in_table = true;
            }
            let kept: Vec<&str> = cells
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    if drop.get(i).copied().unwrap_or(false) {
                        ""
                    } else {
                        *c
                    }
                })
                .collect();
            out.push(kept.join("|"));
        } else {
            in_table = false;
            if !prose_volatile(l) {
                out.push(l.to_string());
            }
        }
    }
    out.join("\n")
}

/// Files whose bytes depend on the clock by design (the structure of the file is checked
/// by other tests): the lock and the pictures of timings; and crumble's manifest of what
/// it wrote in each folder (bookkeeping, not an output: `src/io/ownership.rs`).
fn skipped(rel: &str) -> bool {
    rel.ends_with(".lock")
        || rel.contains("timing")
        || rel.ends_with(crumble::io::ownership::MANIFEST)
}

fn hash_tree(root: &Path, tmp: &Path, label: &str, out: &mut BTreeMap<String, String>) {
    // Paths a run records absolutely (a scene's packing file) are of the temporary folder.
    let tmp = tmp.to_string_lossy().to_string();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let rel = p
                .strip_prefix(root)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            if skipped(&rel) {
                continue;
            }
            let mut bytes = std::fs::read(&p).unwrap();
            if let Ok(t) = String::from_utf8(bytes.clone()) {
                bytes = t.replace(&tmp, "<tmp>").into_bytes();
            }
            let bytes = normalise(&p, bytes);
            out.insert(format!("{label}/{rel}"), format!("{:016x}", fnv(&bytes)));
        }
    }
}

fn run_ok(mut c: Command, what: &str) {
    let o = c.output().unwrap();
    assert!(
        o.status.success(),
        "{what}: {}\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Copies `scenes/` (packings included) into `to`, so that every path a run records is
/// relative and the same wherever the repository is checked out.
fn copy_scenes(to: &Path) {
    let mut stack = vec![(repo().join("scenes"), to.join("scenes"))];
    while let Some((from, to)) = stack.pop() {
        std::fs::create_dir_all(&to).unwrap();
        for e in std::fs::read_dir(&from).unwrap() {
            let p = e.unwrap().path();
            let t = to.join(p.file_name().unwrap());
            if p.is_dir() {
                stack.push((p, t));
            } else {
                std::fs::copy(&p, &t).unwrap();
            }
        }
    }
}

fn all_hashes() -> BTreeMap<String, String> {
    let tmp = tempfile::tempdir().unwrap();
    copy_scenes(tmp.path());
    // Every command runs in the temporary folder with relative paths (see copy_scenes).
    let crumble = || {
        let mut c = Command::new(env!("CARGO_BIN_EXE_crumble"));
        c.current_dir(tmp.path());
        c
    };
    let mut hashes = BTreeMap::new();
    for (k, (scene, sets)) in cases().into_iter().enumerate() {
        let mut c = crumble();
        c.arg("run").arg(format!("scenes/{scene}"));
        for s in &sets {
            c.arg("--set").arg(s);
        }
        c.args(["--threads", "1", "--quiet", "--out"])
            .arg(format!("run{k}"));
        run_ok(c, scene);
        hash_tree(
            &tmp.path().join(format!("run{k}")),
            tmp.path(),
            &format!("{scene} {}", sets.join(" ")),
            &mut hashes,
        );
    }
    // `crumble structure` on the default scene's small run.
    let mut c = crumble();
    c.args(["structure", "run0"]);
    run_ok(c, "structure");
    // The pipeline: sweep, analyse and the equilibrium check of every variant (tiny plan).
    let rv = tmp.path().join("rule_variants");
    let mut c = crumble();
    c.args([
        "rule-variants",
        "--quick",
        "--jobs",
        "1",
        "--runs",
        "rule_variants",
    ]);
    run_ok(c, "rule-variants --quick");
    hash_tree(&rv, tmp.path(), "rule-variants --quick", &mut hashes);
    // structure/ after the run's own files were hashed: hash it alone.
    hash_tree(
        &tmp.path().join("run0/structure"),
        tmp.path(),
        "structure default.ron",
        &mut hashes,
    );
    hashes
}

fn golden_path() -> PathBuf {
    let name = if cfg!(feature = "dynamics") {
        "shipped_scene_outputs_dynamics.txt"
    } else {
        "shipped_scene_outputs.txt"
    };
    repo().join("tests/golden").join(name)
}

#[test]
fn every_shipped_scene_is_in_the_list() {
    let listed: Vec<&str> = cases()
        .iter()
        .chain(dynamics_cases().iter())
        .map(|c| c.0)
        .collect();
    for e in std::fs::read_dir(repo().join("scenes")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "ron") {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        let body: String = text
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        let kind = body.trim_start();
        if kind.starts_with("OffLattice") || kind.starts_with("Lattice") {
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            assert!(
                listed.contains(&name.as_str()),
                "{name} is shipped but not pinned"
            );
        }
    }
}

#[test]
fn shipped_scene_outputs_are_byte_identical_to_before_the_redesign() {
    let hashes = all_hashes();
    let text: String = hashes.iter().map(|(k, v)| format!("{v}  {k}\n")).collect();
    let golden = golden_path();
    if std::env::var_os("CRUMBLE_BLESS").is_some() {
        std::fs::create_dir_all(golden.parent().unwrap()).unwrap();
        let commit = Command::new("git")
            .args(["rev-parse", "HEAD"])
            .current_dir(repo())
            .output()
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
            .unwrap_or_default();
        std::fs::write(&golden, format!("# written by commit {commit}\n{text}")).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&golden)
        .unwrap_or_else(|e| panic!("{}: {e} (bless with CRUMBLE_BLESS=1)", golden.display()));
    let want: BTreeMap<String, String> = want
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let (h, k) = l.split_once("  ").unwrap();
            (k.to_string(), h.to_string())
        })
        .collect();
    let mut diffs = Vec::new();
    for (k, h) in &want {
        match hashes.get(k) {
            None => diffs.push(format!("missing now: {k}")),
            Some(g) if g != h => diffs.push(format!("changed: {k}")),
            _ => {}
        }
    }
    for k in hashes.keys() {
        if !want.contains_key(k) {
            diffs.push(format!("new: {k}"));
        }
    }
    assert!(
        diffs.is_empty(),
        "{} outputs differ:\n{}",
        diffs.len(),
        diffs.join("\n")
    );
}
