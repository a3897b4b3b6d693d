//! summary.json records the wall *and the CPU* time of every run: its `timing` object has
//! `cpu_seconds_process` (every thread of the process, from the run's start to its end) and
//! `cpu_seconds_thread` (the thread that drove the run).
//!
//! Checked against the kernel's own account of the child process, which crumble does not
//! read: `wait4`'s resource usage (user + system time of the whole process, start-up and
//! exit included). The run's process CPU time must not exceed it (it is part of it) and must
//! be most of it ([`OUTSIDE_RUN`]: the CPU the process spends outside the run's own clock
//! readings: loading the scene, the memory and disk checks, exiting); the driving thread's
//! cannot exceed the process's.

#![cfg(target_os = "linux")]

use std::process::{Command, Stdio};

/// CPU seconds a `crumble run` process may spend outside its run (start-up, the checks
/// before the run, exit): measured 5–7 ms for this scene; seven times that.
const OUTSIDE_RUN: f64 = 0.05;

/// Resolution of the CPU clocks compared (the kernel's rusage is in microseconds; the
/// scheduler's accounting of a short process can lag by a tick, 4 ms at 250 Hz).
const CLOCK_SLACK: f64 = 0.01;

fn seconds(t: libc::timeval) -> f64 {
    t.tv_sec as f64 + t.tv_usec as f64 * 1e-6
}

#[test]
fn a_runs_cpu_seconds_agree_with_the_kernels_account_of_its_process() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let child = Command::new(env!("CARGO_BIN_EXE_crumble"))
        .args([
            "run",
            "--threads",
            "1",
            "--quiet",
            "--set",
            "discs=40000",
            "--set",
            "width=400.0",
            "--set",
            "generations=4",
            "--out",
        ])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: rusage is plain data; wait4 fills it for the child it reaps.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let reaped = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(reaped, pid, "wait4 reaped the run's process");
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "the run succeeded"
    );
    let kernel = seconds(usage.ru_utime) + seconds(usage.ru_stime);
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    let t = &summary["timing"];
    let process = t["cpu_seconds_process"]
        .as_f64()
        .expect("cpu_seconds_process");
    let thread = t["cpu_seconds_thread"]
        .as_f64()
        .expect("cpu_seconds_thread");
    let wall = t["wall_seconds"].as_f64().unwrap();
    eprintln!(
        "kernel {kernel:.3} s, process {process:.3} s, thread {thread:.3} s, wall {wall:.3} s"
    );
    assert!(
        kernel > 4.0 * OUTSIDE_RUN,
        "the run is long enough to compare: {kernel} s"
    );
    assert!(
        process <= kernel + CLOCK_SLACK,
        "the run's CPU time ({process}) is part of its process's ({kernel})"
    );
    assert!(
        process >= kernel - OUTSIDE_RUN,
        "the run's CPU time ({process}) is most of its process's ({kernel})"
    );
    assert!(
        (0.0..=process + CLOCK_SLACK).contains(&thread),
        "the driving thread's CPU time ({thread}) is part of the process's ({process})"
    );
}
