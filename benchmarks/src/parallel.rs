//! `crumble-bench parallel`: what the two ways of settling a generation on several threads
//! gain: the split of a large fragment's searches over the pool (`Deposit::min_over`) and
//! the speculative lanes (`offlattice::cycles::parallel`), per method and number of lanes.
//!
//! Three parts, each in this one process:
//! - **Threads**: the sedimentation of 300,000 discs (W = 600; the plain loop on any
//!   number of threads) and the cycles of 10^6 discs at l = 20 and l = 160 with the
//!   kinematic rule (after warm-up generations), on one thread (the plain loop), on two
//!   threads with the splits, and on two lanes: wall and CPU time per disc and
//!   generation, the kept share, the share of discs in split fragments, the peak resident
//!   memory per disc, and whether the two-thread packings equal the one-thread ones bit
//!   for bit.
//! - **Lanes**: every method that settles in lanes, on 1, 2 and 4 lanes: the kept share,
//!   the wall time against one lane, and the bound the committing thread's serial work
//!   puts on any number of lanes.
//! - The figures of the stamp (commit, machine, load).

use crumble::io::output::{peak_rss_bytes, process_cpu_seconds, Progress};
use crumble::offlattice::cycles::{Simulation, Speculation};
use crumble::scene::{OffLatticeScene, Scene};
use std::fmt::Write;
use std::time::Instant;

/// The report (Markdown, with the stamp).
pub fn bench(quick: bool) -> String {
    crate::report::stamped(|| run(quick))
}

struct System {
    settling: &'static str,
    discs: usize,
    width: f64,
    mesh: f64,
    /// Generations run before the clock starts (the cycles' timings are then of a state
    /// past the dense start's transient, whose first cuts give few, huge fragments).
    warmup: u32,
    generations: u32,
}

impl System {
    fn scene(&self) -> OffLatticeScene {
        let ron = format!(
            "OffLattice(discs: {}, width: {:?}, mesh: {:?}, generations: {}, seed: 1, settling: {})",
            self.discs,
            self.width,
            self.mesh,
            self.warmup + self.generations,
            self.settling
        );
        match Scene::from_ron(&ron) {
            Ok(Scene::OffLattice(s)) => s,
            other => panic!("built-in scene: {other:?}"),
        }
    }

    fn label(&self) -> String {
        format!(
            "{}, {} discs, W = {}, l = {}",
            self.settling, self.discs, self.width, self.mesh
        )
    }
}

/// One run on `threads` lanes: its timings, speculation and final packing.
struct Run {
    wall0: f64,
    cpu0: f64,
    spec0: Speculation,
    wall: f64,
    cpu: f64,
    spec: Speculation,
    /// Share of the timed cycles' discs in fragments of at least `SPLIT_DISCS` discs.
    large_share: f64,
    /// Peak resident memory of the run (the high-water mark reset before it), bytes.
    peak: Option<u64>,
    /// Digests of the bits of the packing after generation 0 and at the end (a digest,
    /// not a copy: a copy of 10^6 discs would count in this run's peak and stay resident
    /// through the next runs').
    initial: u64,
    last: u64,
}

/// A digest of the bits of every disc of the deposit, in order.
fn digest(deposit: &crumble::offlattice::model::deposit::Deposit) -> u64 {
    use std::hash::Hasher;
    let mut h = std::hash::DefaultHasher::new();
    for d in deposit.discs() {
        h.write_u64(d.x.to_bits());
        h.write_u64(d.y.to_bits());
        h.write_u64(d.r.to_bits());
    }
    h.finish()
}

/// Reset the process's peak resident memory to its current value (Linux: `clear_refs` 5),
/// so that the next reading of VmHWM is this run's own peak. The memory the earlier runs
/// of this process freed is handed back to the system first (glibc's `malloc_trim`):
/// kept by the allocator, it would count in every later run's peak, which a run of its
/// own (`crumble run`, its `peak_rss_bytes`) does not pay.
fn reset_peak() -> bool {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only returns free memory of the allocator to the system.
    unsafe {
        libc::malloc_trim(0);
    }
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// One run on a pool of `threads` threads, with the lanes on or off: its timings,
/// speculation and final packing.
fn one(s: &System, threads: usize, lanes: bool) -> Run {
    crumble::offlattice::cycles::SPECULATIVE_LANES
        .store(lanes, std::sync::atomic::Ordering::Relaxed);
    let scene = s.scene();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    let reset = reset_peak();
    pool.install(|| {
        let (w, c) = (Instant::now(), process_cpu_seconds());
        let mut progress = Progress::new("bench", 0, "discs", true);
        let (mut sim, _) = Simulation::new(&scene, &mut progress).expect("built-in scene");
        let (wall0, cpu0) = (w.elapsed().as_secs_f64(), process_cpu_seconds() - c);
        let spec0 = sim.speculation;
        let initial = digest(&sim.deposit);
        for g in 1..=s.warmup {
            sim.generation(g);
        }
        let before = sim.speculation;
        let (w, c) = (Instant::now(), process_cpu_seconds());
        let (mut all, mut large) = (0u64, 0u64);
        for g in s.warmup + 1..=s.warmup + s.generations {
            let (_, masses) = sim.generation(g);
            for (&m, &n) in &masses {
                all += m * n;
                if m as usize >= crumble::offlattice::model::deposit::SPLIT_DISCS {
                    large += m * n;
                }
            }
        }
        let (wall, cpu) = (w.elapsed().as_secs_f64(), process_cpu_seconds() - c);
        // The timed cycles' own counts: the simulation's sum less what came before.
        let spec = sim.speculation.since(&before);
        Run {
            wall0,
            cpu0,
            spec0,
            wall,
            cpu,
            spec,
            large_share: if all > 0 {
                large as f64 / all as f64
            } else {
                0.0
            },
            peak: if reset { peak_rss_bytes() } else { None },
            initial,
            last: digest(&sim.deposit),
        }
    })
}

fn share(sp: &Speculation) -> String {
    sp.kept_share()
        .map_or("—".into(), |k| format!("{:.0} %", 100.0 * k))
}

/// A size of the full benchmark, or of the quick one (a twentieth).
fn scale(quick: bool, n: usize) -> usize {
    if quick {
        n / 20
    } else {
        n
    }
}

/// The configurations of the part "one thread against two": (label, threads, lanes).
const CONFIGS: [(&str, usize, bool); 3] =
    [("1", 1, false), ("2 split", 2, false), ("2 lanes", 2, true)];

/// The numbers of lanes of the part "lanes".
const LANES: [usize; 3] = [1, 2, 4];

fn run(quick: bool) -> String {
    let t0 = Instant::now();
    let mut md = String::new();
    intro(&mut md, quick);

    // Part 1: one thread against two, the kinematic rule at the sizes.
    threads_header(&mut md, quick);
    // (system, configuration, two-thread speed-up of the cycles), for the prediction.
    let mut measured: Vec<(String, &'static str, f64)> = Vec::new();
    for s in &big_systems(quick) {
        let runs: Vec<Run> = CONFIGS.iter().map(|&(_, t, l)| one(s, t, l)).collect();
        threads_rows(&mut md, s, &runs, &mut measured);
    }
    let _ = writeln!(
        md,
        "\n**speed-up** > 1 is a gain in elapsed time. **peak RSS** is the process's high-water mark over the run \
(reset before it), per disc, every phase together.\n"
    );
    more_cores(&mut md, &measured);
    ceiling(&mut md, &big_systems(quick)[1], &measured);

    // Part 2: every method on 1, 2 and 4 lanes.
    lanes_header(&mut md);
    let methods = [
        ("Kinematic", 20.0),
        ("Kinematic", 80.0),
        ("Rolling", 20.0),
        ("QuasiStatic", 20.0),
    ];
    for (settling, mesh) in methods {
        let s = lanes_system(quick, settling, mesh);
        let runs: Vec<Run> = LANES.iter().map(|&l| one(&s, l, true)).collect();
        lanes_row(&mut md, &s, &runs);
    }
    let _ = writeln!(md, "\nWritten in {:.0} s.", t0.elapsed().as_secs_f64());
    md
}

/// The report's title and how the speculative lanes work.
fn intro(md: &mut String, quick: bool) {
    let _ = writeln!(
        md,
        "# Speculative parallel settling: threads, lanes and the kept share\n\n\
Written by `crumble-bench parallel{}` (benchmarks/src/parallel.rs). Release build, one process. \
The machine may be shared (the stamp gives its load): wall times are the least reliable figures; CPU times are the \
process's (every thread's) or the lanes' own thread clocks, which do not count time spent waiting for a core.\n\n\
`crumble run --lanes` settles the cycles' fragments of the kinematic methods on lanes: each extra thread keeps a \
replica of the deposit, brought up to date with the fragments committed so far, and settles the next fragment \
nobody has taken, a few ahead of the last committed one; the calling thread commits in order, keeps a lane's \
result if no disc committed since its replica's length lies in a column its searches visited (its footprint), \
else settles it again itself, and settles the next untaken fragment itself while it waits; a fragment of at least \
`SPLIT_DISCS` discs is left to the calling thread, which settles it at its turn with its searches split over the \
pool. Generation 0 (single \
discs, about 1 µs each) is settled by the plain loop on any number of threads. The output is the plain sequential \
loop's for any number of lanes (tested: tests/regressions/every_method_settles_in_lanes_as_the_sequential_loop.rs; \
the **same** column below checks it again on these runs). **kept** = the share of the speculative results kept.\n",
        if quick { " --quick" } else { "" }
    );
}

/// The heading, the explanation and the table head of the part "one thread against two".
fn threads_header(md: &mut String, quick: bool) {
    let _ = writeln!(
        md,
        "## One thread against two (Kinematic)\n\n\
Three configurations per system: **1** thread (the plain loop); **2 split**: two threads, the plain loop, each \
fragment of at least {split} discs having its per-disc searches (fall, pivot turns) split over the pool \
(`Deposit::min_over`; on by default); **2 lanes**: two threads with `--lanes` as well (a generation with more \
than {share:.0} % of its discs in such fragments settles as **2 split** does, `LANES_MAX_LARGE_SHARE`). The \
cycles are timed after {warm} warm-up generations (l = 20: {warm20}), past the dense start's transient. \
**large** = share of the timed cycles' discs in fragments of at least {split} discs.\n\n\
| system | phase | configuration | wall s | CPU s | µs per disc (wall) | kept | large | speed-up (wall 1 / wall) | peak RSS B/disc | same |\n\
|---|---|---|---:|---:|---:|---:|---:|---:|---:|---|",
        split = crumble::offlattice::model::deposit::SPLIT_DISCS,
        share = 100.0 * crumble::offlattice::cycles::parallel::LANES_MAX_LARGE_SHARE,
        warm = if quick { 10 } else { 60 },
        warm20 = if quick { 10 } else { 40 },
    );
}

/// The systems of the part "one thread against two": the sedimentation of 300,000 discs,
/// and the cycles of 10^6 discs at l = 20 and l = 160.
fn big_systems(quick: bool) -> [System; 3] {
    [
        System {
            settling: "Kinematic",
            discs: scale(quick, 300_000),
            width: if quick { 120.0 } else { 600.0 },
            mesh: 20.0,
            warmup: 0,
            generations: 0,
        },
        System {
            settling: "Kinematic",
            discs: scale(quick, 1_000_000),
            width: if quick { 320.0 } else { 1280.0 },
            mesh: 20.0,
            warmup: if quick { 10 } else { 40 },
            generations: 4,
        },
        System {
            settling: "Kinematic",
            discs: scale(quick, 1_000_000),
            width: if quick { 320.0 } else { 1280.0 },
            mesh: 160.0,
            warmup: if quick { 10 } else { 60 },
            generations: 4,
        },
    ]
}

/// The rows of system `s`, whose `runs` are those of [`CONFIGS`] in order: per phase
/// (generation 0, and the cycles if it has any), one row per configuration. The cycles'
/// two-thread speed-ups are pushed onto `measured`.
fn threads_rows(
    md: &mut String,
    s: &System,
    runs: &[Run],
    measured: &mut Vec<(String, &'static str, f64)>,
) {
    let per_disc = |wall: f64, gens: u32| 1e6 * wall / (s.discs as f64 * gens.max(1) as f64);
    let rss = |r: &Run| {
        r.peak.map_or("—".into(), |p| {
            format!("{:.0}", p as f64 / s.discs as f64)
        })
    };
    let mut phases = vec![("generation 0", true)];
    if s.generations > 0 {
        phases.push(("cycles", false));
    }
    for (name, gen0) in phases {
        let pick = |r: &Run| {
            if gen0 {
                (r.wall0, r.cpu0, r.spec0, 1)
            } else {
                (r.wall, r.cpu, r.spec, s.generations)
            }
        };
        let (w1, ..) = pick(&runs[0]);
        for (k, ((label, ..), r)) in CONFIGS.iter().zip(runs).enumerate() {
            let (w, c, sp, gens) = pick(r);
            if !gen0 && k > 0 {
                measured.push((s.label(), label, w1 / w));
            }
            let same = r.initial == runs[0].initial && r.last == runs[0].last;
            let _ = writeln!(
                md,
                "| {} | {name} | {label} | {w:.2} | {c:.2} | {:.3} | {} | {} | {} | {} | {} |",
                s.label(),
                per_disc(w, gens),
                share(&sp),
                if gen0 {
                    "—".into()
                } else {
                    format!("{:.0} %", 100.0 * r.large_share)
                },
                if k == 0 {
                    String::new()
                } else {
                    format!("**{:.2}**", w1 / w)
                },
                rss(r),
                if k == 0 {
                    ""
                } else if same {
                    "yes"
                } else {
                    "**NO**"
                }
            );
        }
    }
}

/// The section "what more cores would give": Amdahl's law fitted to each `measured`
/// two-thread speed-up.
fn more_cores(md: &mut String, measured: &[(String, &str, f64)]) {
    let _ = writeln!(
        md,
        "### What more cores would give (a model, not a measurement)\n\n\
Amdahl's law fitted to each measured two-thread speed-up S2 of the cycles: the share of the work that stays on \
one thread is s = 2 / S2 − 1, and T cores give 1 / (s + (1 − s) / T). It assumes the rest splits evenly over any \
number of cores; the lanes' kept share falls with more lanes (the table below: 4 lanes keep fewer results than 2), \
and a split of a fragment's searches has fewer discs per core, so these are upper bounds. What would raise them: \
the parts of a generation that stay on one thread (the commits into the deposit, the per-generation statistics, \
parts of the cut), done in parallel.\n\n\
| system | configuration | S2 measured | s | 4 cores | 8 | 16 | 32 | 64 |\n|---|---|---:|---:|---:|---:|---:|---:|---:|"
    );
    for (system, label, s2) in measured {
        let serial = (2.0 / s2 - 1.0).clamp(0.0, 1.0);
        let at = |t: f64| 1.0 / (serial + (1.0 - serial) / t);
        let _ = writeln!(
            md,
            "| {system} | {label} | {s2:.2} | {serial:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
            at(4.0),
            at(8.0),
            at(16.0),
            at(32.0),
            at(64.0)
        );
    }
    let _ = writeln!(md);
}

/// Repetitions of the ceiling's measurement, alone and in pairs alternated: the median
/// of each, as a virtual machine's neighbours come and go within a minute.
const CEILING_REPEATS: usize = 3;

/// The section "the machine's own ceiling": system `s` (with fewer warm-up generations:
/// a throughput, not the steady state, is measured) run twice at once, each copy on a
/// one-thread pool of its own, against one copy alone. Two copies share nothing but the
/// machine (its caches, its memory bandwidth, the host under a virtual machine), so their
/// throughput is what any way of splitting this work over two threads could reach at best.
fn ceiling(md: &mut String, s: &System, measured: &[(String, &str, f64)]) {
    let s = System {
        warmup: s.warmup.min(10),
        generations: 8,
        ..*s
    };
    let (mut alone, mut pair) = (Vec::new(), Vec::new());
    for _ in 0..CEILING_REPEATS {
        alone.push(one(&s, 1, false).wall);
        let (a, b) = std::thread::scope(|scope| {
            let a = scope.spawn(|| one(&s, 1, false));
            let b = one(&s, 1, false);
            (a.join().expect("a copy of the run"), b)
        });
        pair.push(0.5 * (a.wall + b.wall));
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let limit = 2.0 * median(&mut alone) / median(&mut pair);
    let list = |v: &[f64]| {
        v.iter()
            .map(|t| format!("{t:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let label = s.label();
    let _ = writeln!(
        md,
        "### The machine's own ceiling\n\n\
The cycles of {label} ({warm} warm-up generations, {gens} timed) run alone on one thread, then twice at once, \
each copy on a one-thread pool of its own (same scene, same seed, nothing shared but the machine: its caches, its \
memory bandwidth, and under a virtual machine the host), {CEILING_REPEATS} times alternated. Two copies at once \
do the work of a perfectly split run on two threads; their throughput, **ceiling** = 2 × median wall alone / \
median mean wall of a pair, is the most any parallel settling of this work can reach on this machine at this \
moment.\n\n\
| system | wall alone s | mean wall of the pair s | ceiling | measured 2-thread speed-ups of this system (above) |\n\
|---|---:|---:|---:|---|\n\
| {label} | {} | {} | **{limit:.2}** | {} |\n",
        list(&alone),
        list(&pair),
        measured
            .iter()
            .filter(|(system, _, _)| *system == label)
            .map(|(_, config, s2)| format!("{config}: {s2:.2}"))
            .collect::<Vec<_>>()
            .join(", "),
        warm = s.warmup,
        gens = s.generations,
    );
}

/// The heading, the explanation and the table head of the part "lanes".
fn lanes_header(md: &mut String) {
    let _ = writeln!(
        md,
        "## Lanes: kept share, wall time and the committing thread's bound\n\n\
One run per method and number of lanes (seed 1), on a rayon pool of that many threads on this machine (4 lanes on \
2 cores oversubscribe it: their wall time is not a prediction). **kept** = share of the lanes' results kept (it \
depends on the threads' timing, never the output). **wall × 1 lane** = the one-lane wall time over this one's. \
**bound** = the one-lane wall time over the committing thread's own serial work at 2 lanes (validation, inserts, \
the run's bookkeeping): no number of lanes can go faster than that (an upper bound: the cut and the other work of \
a generation outside the settling are left out).\n\n\
| system | phase | 2 lanes: kept | 2 lanes: wall × 1 lane | 4 lanes: kept | 4 lanes: wall × 1 lane | bound |\n\
|---|---|---:|---:|---:|---:|---:|"
    );
}

/// The system of the part "lanes" for a method (`settling`) at `mesh`.
fn lanes_system(quick: bool, settling: &'static str, mesh: f64) -> System {
    System {
        settling,
        discs: scale(
            quick,
            if settling == "QuasiStatic" {
                60_000
            } else {
                200_000
            },
        ),
        width: if quick { 160.0 } else { 640.0 },
        mesh,
        warmup: 0,
        generations: 2,
    }
}

/// The row of system `s`, whose `runs` are those on [`LANES`] in order.
fn lanes_row(md: &mut String, s: &System, runs: &[Run]) {
    let same = runs
        .iter()
        .all(|r| r.initial == runs[0].initial && r.last == runs[0].last);
    for (phase, cycles) in [("cycles", true)] {
        let pick = |r: &Run| {
            if cycles {
                (r.wall, r.spec)
            } else {
                (r.wall0, r.spec0)
            }
        };
        let (w1, _) = pick(&runs[0]);
        let (w2, s2) = pick(&runs[1]);
        let (w4, s4) = pick(&runs[2]);
        let bound = if s2.serial_seconds > 0.0 {
            format!("{:.1}", w1 / s2.serial_seconds)
        } else {
            "—".into()
        };
        let _ = writeln!(
            md,
            "| {}{} | {phase} | {} | {:.2} | {} | {:.2} | {bound} |",
            s.label(),
            if same { "" } else { " (**packings differ**)" },
            share(&s2),
            w1 / w2,
            share(&s4),
            w1 / w4,
        );
    }
}
