//! What every benchmark's report shares: the stamp (commit, machine, load at start and
//! end) taken around its body, and the report of a dynamics benchmark in a build without
//! the `dynamics` feature.

use std::fmt::Write;

/// A benchmark's report: its body, with the stamp taken around it.
pub fn stamped(body: impl FnOnce() -> String) -> String {
    let stamp = crumble::io::output::Stamp::start();
    let mut md = String::new();
    let _ = write!(md, "{}", body());
    stamp.stamp(&md)
}

/// The report of a dynamics benchmark in a build without the feature.
#[cfg_attr(feature = "dynamics", allow(dead_code))]
pub fn needs_dynamics(name: &str, _quick: bool) -> String {
    stamped(|| format!("crumble-bench {name} needs `--features dynamics`\n"))
}
