//! Records the commit the binary is built from, for the provenance line of every results
//! file (`io::output::Provenance`). Without `rerun-if-changed` lines cargo reruns this
//! whenever a file of the package changes, so the "uncommitted changes" mark stays true.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let commit = git(&["rev-parse", "--short=12", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let dirty =
        git(&["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
    let mark = if dirty { "+uncommitted" } else { "" };
    println!("cargo:rustc-env=CRUMBLE_COMMIT={commit}{mark}");
}
