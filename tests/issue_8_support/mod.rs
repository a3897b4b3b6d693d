//! Helpers of the issue 8 regression tests: the built binary, small scenes, run
//! directories compared file by file with the timing fields left out.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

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

/// The file names of a directory, sorted.
pub fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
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
