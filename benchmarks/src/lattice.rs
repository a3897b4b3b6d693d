//! `crumble-bench lattice`: speed and memory of the lattice model's generations.

use crumble::io::output::peak_rss_bytes;
use crumble::lattice::{initial_state, next_generation};
use crumble::scene::{LatticeScene, MeshOffset};
use std::fmt::Write as _;
use std::time::Instant;

/// One benchmark size: ns per particle per generation over `measured` generations after
/// `warmup` ones, and the memory.
struct BenchRow {
    particles: u64,
    ns: f64,
    ns_min: f64,
    rows: u32,
    model_bytes: u64,
    peak: Option<u64>,
}

fn bench_size(particles: u64, width: u32, mesh: u32, warmup: u32, measured: u32) -> BenchRow {
    let s = LatticeScene {
        particles,
        width,
        mesh,
        // The mesh fixed at the origin: the workload results/lattice_bench.md was measured on.
        mesh_offset: MeshOffset::Fixed(0, 0),
        generations: warmup + measured,
        seed: 1,
        output: Default::default(),
    };
    let mut state = initial_state(&s);
    let mut times = Vec::new();
    let mut model_bytes = 0u64;
    for g in 1..=warmup + measured {
        let t = Instant::now();
        let (next, _) = next_generation(&s, g, &state.lattice);
        let dt = t.elapsed().as_secs_f64();
        // Both lattices are alive at the end of a generation.
        model_bytes = model_bytes.max(
            8 * (state.lattice.bits.capacity() + next.lattice.bits.capacity()) as u64
                + 4 * width as u64,
        );
        state = next;
        if g > warmup {
            times.push(dt);
        }
    }
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    let min = times.iter().copied().fold(f64::INFINITY, f64::min);
    BenchRow {
        particles,
        ns: mean * 1e9 / particles as f64,
        ns_min: min * 1e9 / particles as f64,
        rows: state.lattice.rows,
        model_bytes,
        peak: peak_rss_bytes(),
    }
}

pub fn bench(quick: bool) -> String {
    let stamp = crumble::io::output::Stamp::start();
    let (width, mesh) = (4096u32, 32u32);
    let (sizes, warmup, measured): (&[u64], u32, u32) = if quick {
        (&[1 << 16, 1 << 18], 2, 3)
    } else {
        // The steady state is reached after n0 ~ mesh generations.
        (&[1 << 22, 1 << 26], 40, 10)
    };
    let mut md = String::new();
    let cmd = if quick {
        "cargo run --release -p crumble-bench -- lattice --quick"
    } else {
        "cargo run --release -p crumble-bench -- lattice --out results/lattice_bench.md"
    };
    writeln!(md, "Command: `{cmd}`\n").unwrap();
    writeln!(md, "# Lattice model benchmark\n").unwrap();
    writeln!(
        md,
        "W = {width}, mesh = {mesh}, seed 1, {} rayon threads; per size: {warmup} warm-up generations, then the mean (and best) of {measured} generations. Peak RSS is the process high-water mark (cumulative over the sizes, in order). Model memory: the two lattices (old and new, 1 bit per site each, capacity) and the height profile. Target: 8 B/particle + 1 bit/site.\n",
        rayon::current_num_threads()
    )
    .unwrap();
    writeln!(md, "| N | ns / particle / generation (mean) | best | lattice rows at end | model memory (B) | peak RSS (B) | peak RSS / particle (B) | target 8 N + W H / 8 (B) |").unwrap();
    writeln!(md, "|---|---|---|---|---|---|---|---|").unwrap();
    for &n in sizes {
        let r = bench_size(n, width, mesh, warmup, measured);
        let target = 8.0 * r.particles as f64 + width as f64 * r.rows as f64 / 8.0;
        writeln!(
            md,
            "| 2^{} | {:.2} | {:.2} | {} | {} | {} | {} | {:.0} |",
            r.particles.trailing_zeros(),
            r.ns,
            r.ns_min,
            r.rows,
            r.model_bytes,
            r.peak.map_or("n/a".into(), |p| p.to_string()),
            r.peak.map_or("n/a".into(), |p| format!(
                "{:.2}",
                p as f64 / r.particles as f64
            )),
            target
        )
        .unwrap();
    }
    stamp.stamp(&md)
}

#[cfg(test)]
mod tests {
    #[test]
    fn quick_bench_reports_both_sizes_with_finite_costs() {
        let md = super::bench(true);
        assert!(
            md.starts_with("Command: `cargo run --release -p crumble-bench -- lattice --quick`")
        );
        for n in ["2^16", "2^18"] {
            let line = md
                .lines()
                .find(|l| l.starts_with(&format!("| {n} |")))
                .unwrap_or_else(|| panic!("no row for {n} in\n{md}"));
            let ns: f64 = line.split('|').nth(2).unwrap().trim().parse().unwrap();
            assert!(ns.is_finite() && ns > 0.0, "{line}");
        }
    }
}
