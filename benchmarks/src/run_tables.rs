//! `crumble-bench run-tables`: the cost of a generation of `crumble run` as the run grows
//! long. The tables are appended to, one generation's rows at a time, so a
//! generation's cost must not grow with the generations before it: a tiny off-lattice
//! scene (200 discs) is run for a short and a ten times longer run, and the wall time
//! per generation outside the model's own settling and cutting (the tables, snapshots,
//! checkpoints) and the bytes written per generation are compared.

use crumble::scene::Scene;
use std::fmt::Write as _;
use std::time::Instant;

struct Row {
    generations: u32,
    wall: f64,
    model: f64,
    table_bytes: u64,
}

fn one(generations: u32) -> Row {
    let scene = Scene::from_ron(&format!(
        "OffLattice(discs: 200, width: 20.0, mesh: 4.0, generations: {generations}, seed: 1, output: (pictures: false))"
    ))
    .expect("the benchmark's scene");
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().join("run");
    let t = Instant::now();
    crumble::run::run(&scene, &[], &out, true).expect("the benchmark's run");
    let wall = t.elapsed().as_secs_f64();
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
    )
    .expect("summary.json");
    let timing = &summary["timing"];
    let model = timing["initial_seconds"].as_f64().unwrap_or(0.0)
        + timing["generation_seconds"].as_f64().unwrap_or(0.0);
    let size = |n: &str| std::fs::metadata(out.join(n)).map_or(0, |m| m.len());
    Row {
        generations,
        wall,
        model,
        table_bytes: size("generations.csv") + size("fragment_masses.csv"),
    }
}

/// The report (Markdown), stamped with the commit and the load.
pub fn bench(quick: bool) -> String {
    let stamp = crumble::io::output::Stamp::start();
    let sizes: &[u32] = if quick {
        &[100, 1_000]
    } else {
        &[1_000, 10_000]
    };
    let mut md = String::new();
    let cmd = if quick {
        "cargo run --release -p crumble-bench -- run-tables --quick"
    } else {
        "cargo run --release -p crumble-bench -- run-tables --out results/run_tables_bench.md"
    };
    writeln!(md, "Command: `{cmd}`\n").unwrap();
    writeln!(
        md,
        "# Cost of a generation of a long run (tables appended)\n"
    )
    .unwrap();
    writeln!(
        md,
        "`crumble run` of `OffLattice(discs: 200, width: 20.0, mesh: 4.0, seed: 1, output: (pictures: false))` into a temporary directory, quiet, checkpoints every 60 s (the default), {} rayon threads. Wall: the whole run; model: the run's own settling and cutting (`initial_seconds` + `generation_seconds` of `summary.json`); rest: wall minus model, i.e. the tables (each generation appended and synced), snapshots, checkpoints and the run's set-up. The claim is flatness: the rest per generation of the long run is that of the short one, not ten times it.\n",
        rayon::current_num_threads()
    )
    .unwrap();
    writeln!(md, "| generations | wall (s) | model (s) | rest (s) | rest per generation (ms) | wall per generation (ms) | table bytes per generation |").unwrap();
    writeln!(md, "|---|---|---|---|---|---|---|").unwrap();
    for &g in sizes {
        let r = one(g);
        let rest = (r.wall - r.model).max(0.0);
        writeln!(
            md,
            "| {} | {:.2} | {:.2} | {:.2} | {:.3} | {:.3} | {:.1} |",
            r.generations,
            r.wall,
            r.model,
            rest,
            rest * 1e3 / r.generations as f64,
            r.wall * 1e3 / r.generations as f64,
            r.table_bytes as f64 / (r.generations + 1) as f64
        )
        .unwrap();
    }
    stamp.stamp(&md)
}
