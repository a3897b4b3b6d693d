//! `check` and `run` both estimate the memory first (`crumble::core::memory`) and refuse
//! with a named error giving the estimate and the machine's memory (or a range error for
//! the radius); `run` writes nothing. The estimate is an upper bound: the limit is the
//! machine's memory, so the scenes here are all far beyond any machine (10^4 times and
//! more).
//!
//! Pins: `check` accepted what `run` then could not allocate: `width: 1e300` panicked
//! (capacity overflow in `Deposit::new`), `width: 1e12` and `radius: Fixed(1e-300)` aborted
//! on allocation, a packing-file disc at y = 1e11 aborted in the cut after generation 0 was
//! written, a lattice 2^30 wide aborted.

use crate::support;
use support::*;

fn case(scene: &str, extra: &[(&str, &str)], want: &str) {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in extra {
        write(dir.path(), name, text);
    }
    write(dir.path(), "s.ron", scene);
    let o = run(&["check", "s.ron"], dir.path());
    assert_named_error(&o, want);
    let o = run(&["run", "s.ron", "--out", "out", "--quiet"], dir.path());
    assert_named_error(&o, want);
    assert!(
        !dir.path().join("out").exists(),
        "run created its directory for a scene it refuses"
    );
}

const TOO_BIG: &str = "more than the machine's memory";

#[test]
fn width_1e300_is_refused_by_check_and_run() {
    case(
        "OffLattice(discs: 100, width: 1e300, mesh: 10.0, generations: 1)",
        &[],
        TOO_BIG,
    );
}

#[test]
fn width_1e12_is_refused() {
    case(
        "OffLattice(discs: 100, width: 1e12, mesh: 10.0, generations: 1)",
        &[],
        TOO_BIG,
    );
}

#[test]
fn radius_1e_minus_300_is_a_range_error() {
    case(
        "OffLattice(discs: 100, radius: Fixed(1e-300), width: 20.0, mesh: 10.0, generations: 1)",
        &[],
        "`radius` = 1e-300",
    );
}

#[test]
fn packing_disc_at_y_1e11_is_refused_before_generation_0() {
    case(
        "OffLattice(width: 20.0, mesh: 10.0, generations: 1, radius: Fixed(1.0), initial: File(\"p.csv\"))",
        &[("p.csv", "x,y,r\n5,1,1\n5,1e11,1\n")],
        "portions of the cut",
    );
}

#[test]
fn lattice_2_pow_30_wide_is_refused() {
    case(
        "Lattice(particles: 10, width: 1073741824, mesh: 32, generations: 1)",
        &[],
        TOO_BIG,
    );
}

#[test]
fn the_error_gives_the_estimate_and_the_machine_memory() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "s.ron",
        "OffLattice(discs: 100, width: 1e12, mesh: 10.0, generations: 1)",
    );
    let e = stderr(&run(&["check", "s.ron"], dir.path()));
    assert!(
        e.contains("estimated") && e.contains("TiB") && e.contains("GiB"),
        "{e}"
    );
}

#[test]
fn the_estimate_of_a_real_run_bounds_its_peak_memory() {
    // Independent of the estimate's own arithmetic: the process's peak RSS (VmHWM) after a
    // run of the scene must stay below the estimate (else the refusals above could come
    // too late). No pictures, so that their fixed allowance does not hide the disc
    // term. Skipped where /proc is missing.
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "s.ron",
        "OffLattice(discs: 100000, width: 200.0, mesh: 20.0, generations: 2, seed: 2, output: (pictures: false))",
    );
    let o = run(
        &["run", "s.ron", "--out", "out", "--quiet", "--threads", "2"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("out/summary.json")).unwrap())
            .unwrap();
    let Some(peak) = summary["timing"]["peak_rss_bytes"].as_f64() else {
        return;
    };
    let s = crumble::scene::Scene::load(&dir.path().join("s.ron")).unwrap();
    let est = crumble::run::prepare::check_runnable(&s, 2)
        .unwrap()
        .bytes();
    assert!(peak < est, "peak RSS {peak} above the estimate {est}");
}
