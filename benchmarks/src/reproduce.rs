//! `crumble-bench reproduce`: a whole reproduction profile (both sweeps and the analysis,
//! as `crumble reproduce` runs it) on one thread and on every core, each in a fresh output
//! folder, one after the other in the same machine state; the ratio of their wall times is
//! what a user gains from the cores on the profile as a whole (run-level parallelism, the
//! lanes and the split searches together).
//!
//! Each profile runs in a child process (this program run again, [`CHILD`] naming the
//! profile, folder and jobs) so that its rayon pool can be sized by RAYON_NUM_THREADS: a
//! sweep's runs are threads of their own, and what they split goes to the process's global
//! pool, which cannot be resized within one process.

use std::fmt::Write;
use std::path::Path;
use std::process::Command;
use std::time::Instant;

/// The environment variable that makes this program the child: `PROFILE|OUT|JOBS`.
pub const CHILD: &str = "CRUMBLE_BENCH_REPRODUCE_CHILD";

/// The child: run the profile and print the process's CPU seconds (every thread's).
pub fn child(spec: &str) -> Result<(), String> {
    let mut it = spec.splitn(3, '|');
    let (Some(profile), Some(out), Some(jobs)) = (it.next(), it.next(), it.next()) else {
        return Err(format!("{CHILD}={spec}: expected PROFILE|OUT|JOBS"));
    };
    let jobs: usize = jobs.parse().map_err(|e| format!("{CHILD} jobs: {e}"))?;
    crumble::studies::reproduce::reproduce(
        profile,
        Path::new(out),
        jobs,
        crumble::studies::reproduce::sweep::Shard::ALL,
        true,
    )?;
    println!("cpu_seconds {}", crumble::io::output::process_cpu_seconds());
    Ok(())
}

/// One measured profile: wall and CPU seconds.
struct Timed {
    wall: f64,
    cpu: f64,
}

fn run_child(profile: &str, threads: usize, jobs: usize) -> Result<Timed, String> {
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let out = dir.path().join("reproduce");
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let t0 = Instant::now();
    let o = Command::new(exe)
        .arg("reproduce")
        .env(CHILD, format!("{profile}|{}|{jobs}", out.display()))
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .map_err(|e| e.to_string())?;
    let wall = t0.elapsed().as_secs_f64();
    if !o.status.success() {
        return Err(format!(
            "the {profile} profile on {threads} threads failed: {}",
            String::from_utf8_lossy(&o.stderr)
        ));
    }
    let stdout = String::from_utf8_lossy(&o.stdout);
    let cpu = stdout
        .lines()
        .find_map(|l| l.strip_prefix("cpu_seconds ")?.trim().parse().ok())
        .ok_or("the child did not report its CPU time")?;
    Ok(Timed { wall, cpu })
}

/// The report: the quick profile (with `quick`, the same: it is the smallest whole
/// profile), one thread then every core.
pub fn bench(_quick: bool) -> String {
    crate::report::stamped(|| match measure("quick") {
        Ok(md) => md,
        Err(e) => format!("crumble-bench reproduce: {e}\n"),
    })
}

fn measure(profile: &str) -> Result<String, String> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let one = run_child(profile, 1, 1)?;
    let all = run_child(profile, cores, cores)?;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# `crumble reproduce {profile}` on one thread and on every core\n\n\
Written by `cargo run --release -p crumble-bench -- reproduce --out results/reproduce_threads.md` \
(benchmarks/src/reproduce.rs). Each row is the whole profile, both sweeps and the analysis, \
in a fresh folder, in a child process whose rayon pool has that many threads \
(RAYON_NUM_THREADS) and whose sweeps run that many runs at once (`--jobs`); the two rows ran \
one after the other. Wall times are the least reliable figures on a shared machine (the stamp \
gives its load); CPU is the child's, every thread's.\n"
    );
    let _ = writeln!(
        md,
        "| threads and jobs | wall s | CPU s | wall / one thread's |"
    );
    let _ = writeln!(md, "|---:|---:|---:|---:|");
    for (n, t) in [(1, &one), (cores, &all)] {
        let _ = writeln!(
            md,
            "| {n} | {:.1} | {:.1} | {:.3} |",
            t.wall,
            t.cpu,
            t.wall / one.wall
        );
    }
    let _ = writeln!(
        md,
        "\nThe paper's profile (`crumble reproduce paper`) is not measured here: on one thread it \
takes hours (the sum of its runs' own wall times is in results/paper/REPORT.md). Each of its \
sweeps ends with its longest runs, when fewer runs are left to run beside each other, so its \
ratio can be higher than this profile's."
    );
    Ok(md)
}
