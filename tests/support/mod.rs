//! Helpers shared by the integration test binaries (tests/oracles, tests/regressions,
//! tests/soak), one module so that every binary includes the same file:
//! - the built `crumble` binary run as a user would: small scenes, signals, locks, run
//!   directories compared file by file with the timing fields left out;
//! - off-lattice scenes built from RON text, a simulation of them, and brute-force geometry
//!   (periodic images, contacts, overlaps) that does not use the engine's spatial grid.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crumble::core::tolerances::CONTACT_TOL;
use crumble::io::output::Progress;
use crumble::offlattice::cycles::Simulation;
use crumble::offlattice::model::deposit::Disc;
use crumble::scene::{OffLatticeScene, Scene};

pub fn crumble() -> Command {
    Command::new(env!("CARGO_BIN_EXE_crumble"))
}

/// Run the binary to the end; stdout and stderr captured.
pub fn run(args: &[&str], cwd: &Path) -> Output {
    crumble()
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .output()
        .expect("crumble starts")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// No panic, no abort: a normal exit with a `crumble:` error line.
pub fn assert_named_error(o: &Output, want: &str) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(1), "exit status {:?}: {e}", o.status);
    assert!(!e.contains("panicked"), "{e}");
    assert!(
        e.contains("crumble: ") && e.contains(want),
        "`{e}` does not name `{want}`"
    );
}

pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Send a signal to a process by pid with the system's `kill`.
pub fn kill(pid: u32, signal: &str) {
    let ok = Command::new("kill")
        .args([&format!("-{signal}"), &pid.to_string()])
        .status()
        .expect("kill runs")
        .success();
    assert!(ok, "kill -{signal} {pid}");
    if signal == "STOP" {
        // A signal is delivered asynchronously: wait until the kernel reports the process
        // stopped (state T in /proc/PID/stat), so that nothing it writes can land after
        // the caller looks at its files.
        let stat = format!("/proc/{pid}/stat");
        let start = Instant::now();
        loop {
            let state = std::fs::read_to_string(&stat)
                .ok()
                .and_then(|t| t.rsplit(')').next().map(|r| r.trim_start().chars().next()))
                .flatten();
            if state == Some('T') || state.is_none() {
                break;
            }
            assert!(
                start.elapsed() < Duration::from_secs(10),
                "{pid} did not stop"
            );
            std::thread::sleep(Duration::from_millis(1));
        }
    }
}

/// Values of `summary.json` that measure time or memory, not the run.
const TIMING_KEYS: &[&str] = &[
    "seconds",
    "seconds_total",
    "discs_per_second",
    "microseconds_per_disc_per_generation",
    "peak_memory_bytes",
    "timing",
];

fn strip_timing(v: &mut serde_json::Value) {
    if let Some(m) = v.as_object_mut() {
        for k in TIMING_KEYS {
            m.remove(*k);
        }
        for (_, x) in m.iter_mut() {
            strip_timing(x);
        }
    }
}

/// A result file with its timing fields left out: the `seconds` column of
/// `generations.csv`, the timing values of `summary.json`; other files as they are.
pub fn comparable(path: &Path) -> Vec<u8> {
    let name = path.file_name().unwrap().to_string_lossy();
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    if name == "generations.csv" {
        let text = String::from_utf8(bytes).unwrap();
        let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let col = header.iter().position(|c| *c == "seconds").unwrap();
        let mut out = String::new();
        for line in text.lines() {
            let cells: Vec<&str> = line
                .split(',')
                .enumerate()
                .filter(|(i, _)| *i != col)
                .map(|(_, c)| c)
                .collect();
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out.into_bytes()
    } else if name == "summary.json" {
        let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
        strip_timing(&mut v);
        serde_json::to_vec_pretty(&v).unwrap()
    } else {
        bytes
    }
}

/// The file names of a directory, sorted; the lock file (`.crumble.lock`, whose content
/// is the owner's pid) left out: it is not part of what a run directory holds.
pub fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.ends_with(".lock"))
        .collect();
    v.sort();
    v
}

/// Two run directories hold the same files with the same contents, timing aside.
pub fn assert_same_run(a: &Path, b: &Path) {
    assert_eq!(names(a), names(b), "{} vs {}", a.display(), b.display());
    for n in names(a) {
        assert!(
            comparable(&a.join(&n)) == comparable(&b.join(&n)),
            "{n} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

/// The lock file of a directory crumble owns.
pub const LOCK_FILE: &str = ".crumble.lock";

/// Wait until the process `pid` holds the lock of `dir`: its lock file records `pid` (the
/// owner writes it only once it holds the lock) and a `try_lock` from here fails. Panics
/// after `timeout`, or if the process ended first.
pub fn wait_until_locked_by(dir: &Path, child: &mut std::process::Child, timeout: Duration) {
    wait_until_file_locked_by(&dir.join(LOCK_FILE), child, timeout)
}

/// [`wait_until_locked_by`] for the lock file `path` (held alone or shared by `child`).
pub fn wait_until_file_locked_by(path: &Path, child: &mut std::process::Child, timeout: Duration) {
    let dir = path;
    let mark = format!("pid {}\n", child.id());
    let start = Instant::now();
    loop {
        if let Ok(text) = std::fs::read_to_string(path) {
            if text.starts_with(&mark) {
                let f = std::fs::File::open(path).unwrap();
                // Held, alone or shared, by `child` (the record is written once held);
                // got, the owner has ended, and the lock goes with `f`.
                if let Err(std::fs::TryLockError::WouldBlock) = f.try_lock() {
                    return;
                }
            }
        }
        if let Some(status) = child.try_wait().unwrap() {
            panic!(
                "process {} ended ({status}) before it was seen holding {}",
                child.id(),
                dir.display()
            );
        }
        assert!(
            start.elapsed() < timeout,
            "{} was not locked by {} in time",
            dir.display(),
            child.id()
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Every file under `root` (relative path → comparable bytes), the lock files left out.
pub fn tree(root: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut out = std::collections::BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
            if rel.ends_with(".lock") {
                continue;
            }
            out.insert(rel, comparable(&p));
        }
    }
    out
}

/// Start the binary in `cwd` in the background: no stdin, stdout discarded, stderr piped
/// (read it with `wait_with_output`).
pub fn spawn(args: &[&str], cwd: &Path) -> std::process::Child {
    crumble()
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("crumble starts")
}

/// Run `second` while `first`, which holds `out`, is frozen (SIGSTOP), so that the race
/// is decided by the lock and not by which process is faster; then let `first` go on.
/// Asserts that `second` was refused by name with `first`'s pid and changed nothing in
/// `out`.
pub fn assert_refused_while_frozen(
    first: &std::process::Child,
    out: &Path,
    second: &[&str],
    cwd: &Path,
) {
    kill(first.id(), "STOP");
    let before = tree(out);
    let o = run(second, cwd);
    let after = tree(out);
    kill(first.id(), "CONT");
    let name = out.file_name().unwrap().to_string_lossy();
    assert_named_error(&o, &format!("{name} is in use by another crumble process"));
    assert!(
        stderr(&o).contains(&format!("pid {}", first.id())),
        "{}",
        stderr(&o)
    );
    assert!(
        before == after,
        "the refused command changed {}",
        out.display()
    );
}

/// The binary started in `cwd` with stdin closed and stdout and stderr piped.
pub fn spawn_piped(args: &[&str], cwd: &Path) -> std::process::Child {
    crumble()
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("crumble starts")
}

/// Run the binary to its end, or kill it after `limit` and say so (a hang): its output
/// is drained while it runs, so a full pipe cannot stop it.
pub fn run_bounded(args: &[&str], cwd: &Path, limit: Duration) -> Result<Output, String> {
    use std::io::Read;
    let mut child = spawn_piped(args, cwd);
    let drain = |mut r: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut v = Vec::new();
            r.read_to_end(&mut v).ok();
            v
        })
    };
    let out = drain(Box::new(child.stdout.take().unwrap()));
    let err = drain(Box::new(child.stderr.take().unwrap()));
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            child.kill().unwrap();
            let _ = child.wait();
            return Err(format!(
                "crumble {args:?} still running after {limit:?}: it hangs"
            ));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    Ok(Output {
        status: child.wait().unwrap(),
        stdout: out.join().unwrap(),
        stderr: err.join().unwrap(),
    })
}

/// A proptest runner that runs the same cases on every run: a fixed seed, no failure
/// file, `cases` cases, at most `shrink` shrinking steps.
pub fn fixed_runner(cases: u32, seed: u8, shrink: u32) -> proptest::test_runner::TestRunner {
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: shrink,
        ..Config::default()
    };
    TestRunner::new_with_rng(
        config,
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

/// One edit of a text a fuzz test mutates: insert a token, delete up to n characters,
/// or replace up to n characters by a token (positions taken modulo the text's length).
#[derive(Clone, Debug)]
pub enum Edit {
    Insert(usize, usize),
    Delete(usize, usize),
    Replace(usize, usize, usize),
}

/// Edits with tokens drawn from `tokens` tokens, deletions up to `longest` characters.
pub fn edit(tokens: usize, longest: usize) -> impl proptest::strategy::Strategy<Value = Edit> {
    use proptest::prelude::*;
    prop_oneof![
        (any::<usize>(), 0..tokens).prop_map(|(a, t)| Edit::Insert(a, t)),
        (any::<usize>(), 1..longest).prop_map(|(a, n)| Edit::Delete(a, n)),
        (any::<usize>(), 1..longest, 0..tokens).prop_map(|(a, n, t)| Edit::Replace(a, n, t)),
    ]
}

/// `text` with `edits` applied in order, tokens from `tokens`.
pub fn mutate(text: &str, edits: &[Edit], tokens: &[&str]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for e in edits {
        let len = chars.len().max(1);
        let (at, end, token) = match *e {
            Edit::Insert(a, t) => (a % (chars.len() + 1), a % (chars.len() + 1), Some(t)),
            Edit::Delete(a, n) => (a % len, (a % len + n).min(chars.len()), None),
            Edit::Replace(a, n, t) => (a % len, (a % len + n).min(chars.len()), Some(t)),
        };
        if at <= end && end <= chars.len() {
            let with: Vec<char> = token.map_or(vec![], |t| tokens[t].chars().collect());
            chars.splice(at..end, with);
        }
    }
    chars.into_iter().collect()
}

/// Run the binary with its stdout a pipe closed before it gets to write (as `| head -0`
/// would): a closed pipe must be no error and no panic.
pub fn run_into_closed_stdout(args: &[&str], cwd: &Path) -> Output {
    let mut child = spawn_piped(args, cwd);
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let e = stderr(&out);
    assert!(
        out.status.success() && !e.contains("panicked"),
        "{:?}: {e}",
        out.status
    );
    out
}

// Off-lattice scenes, simulations and brute-force geometry.

/// An off-lattice scene from the inside of `OffLattice(...)`.
pub fn offlattice(fields: &str) -> OffLatticeScene {
    match Scene::from_ron(&format!("OffLattice({fields})")) {
        Ok(Scene::OffLattice(s)) => s,
        Ok(_) => panic!("not an off-lattice scene"),
        Err(e) => panic!("test scene does not load: {e}"),
    }
}

/// Generation 0 of `scene`.
pub fn simulation(scene: &OffLatticeScene) -> Simulation {
    let mut progress = Progress::new("test", 0, "discs", true);
    let (sim, _) = Simulation::new(scene, &mut progress).expect("simulation starts");
    sim
}

/// x-distance from b to a reduced to the nearest periodic image: a − (b + kW), |·| ≤ W/2.
pub fn periodic_dx(a: f64, b: f64, width: f64) -> f64 {
    let d = a - b;
    d - width * (d / width).round()
}

/// Largest overlap r_i + r_j − dist over all pairs, brute force O(N²) with the nearest
/// periodic image (exact when W > 2·(2 rmax), which every test scene satisfies), with a
/// cheap cutoff on |dx| and |dy| before the square root. Also returns the worst pair.
pub fn brute_max_overlap(discs: &[Disc], width: f64) -> (f64, Option<(usize, usize)>) {
    let rmax = discs.iter().map(|d| d.r).fold(0.0, f64::max);
    let cut = 2.0 * rmax;
    // Sort by y so that the inner loop stops once dy exceeds the cutoff.
    let mut idx: Vec<usize> = (0..discs.len()).collect();
    idx.sort_by(|&a, &b| discs[a].y.total_cmp(&discs[b].y));
    let mut worst = (0.0f64, None);
    for (k, &i) in idx.iter().enumerate() {
        let a = discs[i];
        for &j in &idx[k + 1..] {
            let b = discs[j];
            let dy = b.y - a.y;
            if dy > cut {
                break;
            }
            let dx = periodic_dx(a.x, b.x, width);
            if dx.abs() > cut {
                continue;
            }
            let ov = a.r + b.r - (dx * dx + dy * dy).sqrt();
            if ov > worst.0 {
                worst = (ov, Some((i, j)));
            }
        }
    }
    worst
}

/// A contact found by brute force: the fragment's disc, the deposited disc (None: floor),
/// and the x of the contact point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BruteContact {
    pub disc: usize,
    pub with: Option<usize>,
    /// Centre of the deposited disc's image touched (the fragment's own disc for the floor).
    pub centre: (f64, f64),
    pub x: f64,
}

/// Every contact (gap < CONTACT_TOL) of the discs `world` (x unwrapped) with the first
/// `n_dep` discs of `deposit` and with the floor, by brute force over all discs and their
/// nearest periodic image.
pub fn brute_contacts(
    world: &[(f64, f64, f64)],
    deposit: &[Disc],
    width: f64,
) -> Vec<BruteContact> {
    let mut out = Vec::new();
    for (i, &(x, y, r)) in world.iter().enumerate() {
        if y - r < CONTACT_TOL {
            out.push(BruteContact {
                disc: i,
                with: None,
                centre: (x, y),
                x,
            });
        }
        for (j, d) in deposit.iter().enumerate() {
            // Image of disc j nearest to x.
            let xj = x - periodic_dx(x, d.x, width);
            let (dx, dy) = (xj - x, d.y - y);
            let dist = (dx * dx + dy * dy).sqrt();
            if dist - (r + d.r) < CONTACT_TOL {
                out.push(BruteContact {
                    disc: i,
                    with: Some(j),
                    centre: (xj, d.y),
                    x: x + dx * r / dist,
                });
            }
        }
    }
    out
}

/// Area-weighted centre of mass, computed here rather than by the engine.
pub fn com(discs: &[(f64, f64, f64)]) -> (f64, f64) {
    let m: f64 = discs.iter().map(|d| d.2 * d.2).sum();
    let x: f64 = discs.iter().map(|d| d.2 * d.2 * d.0).sum();
    let y: f64 = discs.iter().map(|d| d.2 * d.2 * d.1).sum();
    (x / m, y / m)
}

/// Radii as sortable bit patterns (the multiset of radii, exactly).
pub fn radii_multiset(discs: &[Disc]) -> Vec<u64> {
    let mut v: Vec<u64> = discs.iter().map(|d| d.r.to_bits()).collect();
    v.sort_unstable();
    v
}

/// Run `scene_ron` to its end with a rayon pool of `threads`, and return its
/// `generations.csv` without the `seconds` column (wall time differs from run to run) and
/// the text of the snapshot `snapshot` (e.g. "packing_0003.csv"): what must not depend on
/// the number of threads.
pub fn run_with_threads(scene_ron: &str, threads: usize, snapshot: &str) -> (Vec<String>, String) {
    let scene = Scene::from_ron(scene_ron).expect("test scene loads");
    let dir = run_in_pool(&scene, threads);
    let out = dir.path().join("run");
    let text = std::fs::read_to_string(out.join("generations.csv")).unwrap();
    let packing = std::fs::read_to_string(out.join(snapshot)).expect("snapshot");
    let col = text
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "seconds")
        .expect("a seconds column");
    let strip = text
        .lines()
        .map(|l| {
            let mut c: Vec<&str> = l.split(',').collect();
            c.remove(col);
            c.join(",")
        })
        .collect();
    (strip, packing)
}

/// `crumble::run::run` of `scene` on a pool of `threads` threads, quiet, into the folder
/// `run/` of a fresh temporary folder (returned: it is removed when dropped).
pub fn run_in_pool(scene: &Scene, threads: usize) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| crumble::run::run(scene, &[], &out, true).map_err(|e| e.to_string()))
        .expect("run succeeds");
    dir
}

/// A rayon pool of `threads` threads (the lanes of the speculative settling).
pub fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// The discs of a deposit, bit for bit.
pub fn deposit_bits(d: &crumble::offlattice::model::deposit::Deposit) -> Vec<[u64; 3]> {
    d.bits()
}

/// `got` is `want` bit for bit: the sedimentation, then fragment by fragment (the first
/// that differs is named), then every figure. `what` says which run `got` is.
pub fn assert_same_trace(got: &Trace, want: &Trace, what: &str) {
    assert_eq!(
        got.initial, want.initial,
        "{what}: the sedimentation differs"
    );
    assert_eq!(got.fragments.len(), want.fragments.len(), "{what}");
    for (k, (a, b)) in got.fragments.iter().zip(&want.fragments).enumerate() {
        assert_eq!(a, b, "{what}: fragment {k} settled elsewhere");
    }
    assert_eq!(got, want, "{what}");
}

/// Every fragment's final world positions and contacts, the figures of each generation
/// (seconds aside), and the sedimented and final deposits of a whole run, bit for bit:
/// what the speculative settling must reproduce.
#[derive(Debug, PartialEq)]
pub struct Trace {
    pub fragments: Vec<Vec<[u64; 3]>>,
    pub contacts: Vec<Vec<(usize, Option<(u32, u64, u64)>, u64)>>,
    pub generations: Vec<String>,
    /// The sedimented packing (generation 0) and the final one.
    pub initial: Vec<[u64; 3]>,
    pub deposit: Vec<[u64; 3]>,
}

/// The [`Trace`] of `scene` on a pool of `threads`, speculating or with the plain loop
/// (`speculate: false`), and what the speculation did.
pub fn trace(
    scene: &OffLatticeScene,
    threads: usize,
    speculate: bool,
) -> (Trace, crumble::offlattice::cycles::Speculation) {
    pool(threads).install(|| {
        let mut sim = simulation(scene);
        sim.speculate = speculate;
        let mut t = Trace {
            fragments: Vec::new(),
            contacts: Vec::new(),
            generations: Vec::new(),
            initial: deposit_bits(&sim.deposit),
            deposit: Vec::new(),
        };
        for g in 1..=scene.generations {
            let (mut stats, masses) = sim.generation_observed(g, &mut |s| {
                t.fragments.push(
                    s.world
                        .iter()
                        .map(|&(x, y, r)| [x.to_bits(), y.to_bits(), r.to_bits()])
                        .collect(),
                );
                t.contacts.push(
                    s.contacts
                        .iter()
                        .map(|c| {
                            (
                                c.disc,
                                c.with.map(|(j, x, y)| (j, x.to_bits(), y.to_bits())),
                                c.x.to_bits(),
                            )
                        })
                        .collect(),
                );
            });
            stats.seconds = 0.0;
            t.generations.push(format!("{stats:?} {masses:?}"));
        }
        t.deposit = deposit_bits(&sim.deposit);
        (t, sim.speculation)
    })
}
