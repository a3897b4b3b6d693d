//! Reproducing the paper: sweeps over mesh sizes and seeds ([`sweep`]), fits
//! with uncertainties from the spread over seeds ([`fit`]), the paper's observables, the
//! report and its tables ([`analyse`]) and one plot per figure of the paper (`analyse::figures`).
//!
//! `crumble reproduce quick|paper --out DIR` runs the two sweep files of the profile
//! (embedded in the binary, so it works from any directory) and then the analysis.

pub mod analyse;
pub mod fit;
pub mod local_slopes;
pub mod report_run;
pub mod rest_equilibrium;
pub mod rule_variants;
pub mod side_by_side;
pub mod sweep;

use std::path::Path;

/// The shipped sweep files, embedded.
pub const OFFLATTICE_QUICK: &str = include_str!("../../../scenes/reproduce_offlattice_quick.ron");
pub const LATTICE_QUICK: &str = include_str!("../../../scenes/reproduce_lattice_quick.ron");
pub const OFFLATTICE_PAPER: &str = include_str!("../../../scenes/reproduce_offlattice_paper.ron");
pub const LATTICE_PAPER: &str = include_str!("../../../scenes/reproduce_lattice_paper.ron");

/// The two sweep files (off-lattice, lattice) of a profile, with their names.
pub fn profile(name: &str) -> Option<[(&'static str, &'static str); 2]> {
    match name {
        "quick" => Some([
            ("scenes/reproduce_offlattice_quick.ron", OFFLATTICE_QUICK),
            ("scenes/reproduce_lattice_quick.ron", LATTICE_QUICK),
        ]),
        "paper" => Some([
            ("scenes/reproduce_offlattice_paper.ron", OFFLATTICE_PAPER),
            ("scenes/reproduce_lattice_paper.ron", LATTICE_PAPER),
        ]),
        _ => None,
    }
}

/// `crumble reproduce PROFILE --out DIR`: both sweeps of the profile, then the analysis.
pub fn reproduce(
    profile_name: &str,
    out: &Path,
    jobs: usize,
    shard: sweep::Shard,
    quiet: bool,
) -> Result<(), String> {
    let files = profile(profile_name)
        .ok_or_else(|| format!("reproduce: unknown profile `{profile_name}`: quick or paper"))?;
    let t0 = std::time::Instant::now();
    for (name, text) in files {
        let s = sweep::SweepFile::from_ron(text).map_err(|e| format!("{name}: {e}"))?;
        sweep::run_sweep(&s, text, out, jobs, shard, quiet)?;
    }
    let sweep_seconds = t0.elapsed().as_secs_f64();
    let prov = analyse::Provenance {
        command: format!("crumble reproduce {profile_name} --out {}", out.display()),
        sweep_seconds: Some(sweep_seconds),
        jobs: Some(jobs),
        beside: Vec::new(),
    };
    // Kept beside the runs, so that a later `crumble analyse DIR` can say what made them.
    let record = serde_json::json!({
        "command": prov.command,
        "sweep_seconds": sweep_seconds,
        "jobs": jobs,
        "shard": format!("{}/{}", shard.k, shard.m),
    });
    crate::io::output::write_atomic(
        &out.join("reproduce.json"),
        (serde_json::to_string_pretty(&record).unwrap() + "\n").as_bytes(),
    )
    .map_err(|e| e.to_string())?;
    if shard != sweep::Shard::ALL {
        // One slice of a job array: the other slices' runs are not here yet, and the
        // analysis would refuse them as missing; it runs once, after every slice.
        if !quiet {
            eprintln!(
                "reproduce {profile_name}: slice {}/{} done; once every slice has finished: crumble analyse {}",
                shard.k,
                shard.m,
                out.display()
            );
        }
        return Ok(());
    }
    analyse::analyse(out, &prov)?;
    if !quiet {
        eprintln!(
            "reproduce {profile_name}: sweeps {sweep_seconds:.0} s, total {:.0} s; report {}",
            t0.elapsed().as_secs_f64(),
            out.join("REPORT.md").display()
        );
    }
    Ok(())
}
