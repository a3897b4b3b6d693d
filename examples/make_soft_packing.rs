//! Writes the example packings of `scenes/import_*.ron`. Not LAMMPS: a small soft-sphere
//! relaxation written here, in LAMMPS' `dump custom` format, so that crumble's import can
//! be shown and tested on a packing with the features of a DEM pour (contact overlaps,
//! discs pressed into the floor wall, printed with 6 significant digits).
//!
//! ```sh
//! cargo run --release --example make_soft_packing -- soft-pour scenes/packings/soft_pour_1200.dump
//! cargo run --release --example make_soft_packing -- rounded-csv scenes/packings/sediment_12digits.csv
//! ```
//!
//! `soft-pour`: 1,200 polydisperse discs (radii Gaussian, mean 1, 10 % relative sd,
//! truncated at ±2 sd, from crumble's seeded stream, seed 10), in a box 60 mean radii wide,
//! periodic in x, with a floor wall at y = 0. The discs start on a loose jittered lattice
//! up to about 140 radii high, at rest, and fall under gravity (g = 1, mass ∝ r²) with
//! Hookean normal repulsion (k = 600 per unit overlap, frictionless), a normal dashpot
//! (restitution about 0.5) and a weak drag on the velocity, integrated by velocity Verlet
//! (dt = 0.002), until the fastest disc is slower than 1e-4 (and at least 60 time units).
//! At rest each contact carries the weight above it, so the overlaps are the load divided
//! by k: largest near the floor. Written in metres for a nominal mean radius of 0.5 mm:
//! two snapshots (timestep 0, the start, and the last step), `ITEM: BOX BOUNDS pp fm pp`,
//! columns `id type x y z radius`, numbers with 6 significant digits (LAMMPS' default
//! `%g` has 6).
//!
//! `rounded-csv`: crumble's own sedimentation of 3,000 discs (seed 12, width 30), about 300
//! radii high, written as `x,y,r` with 12 significant digits: a CSV from "another program",
//! whose rounding (up to about 1e-9 at these heights) makes touching discs overlap or open
//! by that much.

use crumble::core::rng::Rng;
use crumble::io::output::Progress;
use crumble::offlattice::cycles::Simulation;
use crumble::scene::{OffLatticeScene, Scene};
use std::fmt::Write;

/// Nominal mean radius in metres (the dump's unit of length is the metre).
const RADIUS_M: f64 = 0.5e-3;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    match (args.get(1).map(String::as_str), args.get(2)) {
        (Some("soft-pour"), Some(out)) => std::fs::write(out, soft_pour()).unwrap(),
        (Some("rounded-csv"), Some(out)) => std::fs::write(out, rounded_csv()).unwrap(),
        _ => {
            eprintln!("usage: make_soft_packing soft-pour OUT.dump | rounded-csv OUT.csv");
            std::process::exit(2);
        }
    }
}

struct Pour {
    w: f64,
    x: Vec<f64>,
    y: Vec<f64>,
    vx: Vec<f64>,
    vy: Vec<f64>,
    r: Vec<f64>,
}

const N: usize = 1200;
const WIDTH: f64 = 60.0;
const K: f64 = 600.0;
const DT: f64 = 0.002;
/// Normal dashpot coefficient (per unit reduced mass and velocity): with k = 200 and
/// masses near 1, restitution exp(-π γ / sqrt(4k/m - γ²)) ≈ 0.5.
const GAMMA: f64 = 10.0;
/// Drag on every disc's velocity (per unit mass), to bring the pour to rest sooner.
const DRAG: f64 = 0.2;

impl Pour {
    fn new() -> Pour {
        let mut rng = Rng::new(10, 0);
        let r: Vec<f64> = (0..N)
            .map(|_| loop {
                let z = rng.normal();
                if z.abs() <= 2.0 {
                    break 1.0 + 0.1 * z;
                }
            })
            .collect();
        let per_row = 22usize;
        let dx = WIDTH / per_row as f64;
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for k in 0..N {
            let (row, col) = (k / per_row, k % per_row);
            x.push((col as f64 + 0.5) * dx + 0.2 * (rng.uniform() - 0.5));
            y.push(1.3 + row as f64 * 2.6 + 0.2 * (rng.uniform() - 0.5));
        }
        Pour {
            w: WIDTH,
            x,
            y,
            vx: vec![0.0; N],
            vy: vec![0.0; N],
            r,
        }
    }

    /// Forces on every disc: gravity, the floor wall, Hookean repulsion with a dashpot.
    fn forces(&self, fx: &mut [f64], fy: &mut [f64]) {
        let cell = 2.0 * 1.2 + 1e-9;
        let ncol = (self.w / cell).floor() as usize;
        let cw = self.w / ncol as f64;
        let top = self.y.iter().cloned().fold(0.0, f64::max) + 2.0;
        let nrow = (top / cw).ceil() as usize + 1;
        let mut cells: Vec<Vec<usize>> = vec![Vec::new(); ncol * nrow];
        for i in 0..N {
            let c = ((self.x[i] / cw) as usize).min(ncol - 1);
            let rw = ((self.y[i].max(0.0) / cw) as usize).min(nrow - 1);
            cells[rw * ncol + c].push(i);
        }
        for i in 0..N {
            let m = self.r[i] * self.r[i];
            fx[i] = -DRAG * m * self.vx[i];
            fy[i] = -m - DRAG * m * self.vy[i];
            let pen = self.r[i] - self.y[i];
            if pen > 0.0 {
                fy[i] += K * pen - GAMMA * m * self.vy[i].min(0.0);
            }
        }
        for i in 0..N {
            let c = ((self.x[i] / cw) as usize).min(ncol - 1) as i64;
            let rw = ((self.y[i].max(0.0) / cw) as usize).min(nrow - 1) as i64;
            for dr in -1..=1i64 {
                let rr = rw + dr;
                if rr < 0 || rr >= nrow as i64 {
                    continue;
                }
                for dc in -1..=1i64 {
                    let cc = (c + dc).rem_euclid(ncol as i64) as usize;
                    for &j in &cells[rr as usize * ncol + cc] {
                        if j <= i {
                            continue;
                        }
                        let mut ddx = self.x[j] - self.x[i];
                        ddx -= self.w * (ddx / self.w).round();
                        let ddy = self.y[j] - self.y[i];
                        let d = ddx.hypot(ddy);
                        let ov = self.r[i] + self.r[j] - d;
                        if ov <= 0.0 {
                            continue;
                        }
                        let (nx, ny) = (ddx / d, ddy / d);
                        let vn = (self.vx[j] - self.vx[i]) * nx + (self.vy[j] - self.vy[i]) * ny;
                        let (mi, mj) = (self.r[i] * self.r[i], self.r[j] * self.r[j]);
                        let mu = mi * mj / (mi + mj);
                        let f = K * ov - GAMMA * mu * vn;
                        fx[i] -= f * nx;
                        fy[i] -= f * ny;
                        fx[j] += f * nx;
                        fy[j] += f * ny;
                    }
                }
            }
        }
    }

    fn relax(&mut self) -> (f64, f64) {
        let (mut fx, mut fy) = (vec![0.0; N], vec![0.0; N]);
        self.forces(&mut fx, &mut fy);
        let mut t = 0.0;
        loop {
            for i in 0..N {
                let m = self.r[i] * self.r[i];
                self.vx[i] += 0.5 * DT * fx[i] / m;
                self.vy[i] += 0.5 * DT * fy[i] / m;
                self.x[i] = (self.x[i] + DT * self.vx[i]).rem_euclid(self.w);
                self.y[i] += DT * self.vy[i];
            }
            self.forces(&mut fx, &mut fy);
            let mut vmax = 0.0f64;
            for i in 0..N {
                let m = self.r[i] * self.r[i];
                self.vx[i] += 0.5 * DT * fx[i] / m;
                self.vy[i] += 0.5 * DT * fy[i] / m;
                vmax = vmax.max(self.vx[i].hypot(self.vy[i]));
            }
            t += DT;
            if (t > 60.0 && vmax < 1e-4) || t > 400.0 {
                return (t, vmax);
            }
        }
    }

    fn snapshot(&self, out: &mut String, step: u64) {
        let g = |v: f64| format!("{:.5e}", v * RADIUS_M);
        let top = self
            .y
            .iter()
            .zip(&self.r)
            .map(|(y, r)| y + r)
            .fold(0.0, f64::max);
        writeln!(out, "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{N}").unwrap();
        writeln!(out, "ITEM: BOX BOUNDS pp fm pp").unwrap();
        writeln!(out, "{} {}", g(0.0), g(self.w)).unwrap();
        writeln!(out, "{} {}", g(0.0), g(top.ceil() + 1.0)).unwrap();
        writeln!(out, "{} {}", g(-1.0), g(1.0)).unwrap();
        writeln!(out, "ITEM: ATOMS id type x y z radius").unwrap();
        for i in 0..N {
            writeln!(
                out,
                "{} 1 {} {} 0 {}",
                i + 1,
                g(self.x[i]),
                g(self.y[i]),
                g(self.r[i])
            )
            .unwrap();
        }
    }
}

fn soft_pour() -> String {
    let mut p = Pour::new();
    let mut out = String::new();
    for l in [
        "# NOT a LAMMPS output: written by crumble's examples/make_soft_packing.rs (soft-pour),",
        "# a small soft-sphere relaxation in LAMMPS dump custom format (see that file's header):",
        "# 1200 discs, radii Gaussian mean 0.5 mm, 10 % sd; frictionless Hookean contacts",
        "# (k = 600 m g / r_mean per unit overlap), floor wall at y = 0, periodic x, 6 significant digits.",
        "# Snapshots: timestep 0 (start) and the last step (at rest).",
    ] {
        out.push_str(l);
        out.push('\n');
    }
    p.snapshot(&mut out, 0);
    let (t, vmax) = p.relax();
    let steps = (t / DT).round() as u64;
    p.snapshot(&mut out, steps);
    eprintln!("relaxed for {t:.1} time units ({steps} steps), fastest disc {vmax:.2e}");
    out
}

fn rounded_csv() -> String {
    let Ok(Scene::OffLattice(scene)) = Scene::from_ron(
        "OffLattice(discs: 3000, width: 30.0, mesh: 10.0, generations: 0, seed: 12)",
    ) else {
        panic!("scene")
    };
    let scene: OffLatticeScene = scene;
    let mut progress = Progress::new("sedimentation", 0, "discs", true);
    let (sim, _) = Simulation::new(&scene, &mut progress).unwrap();
    let mut out = String::from(
        "# Written by crumble's examples/make_soft_packing.rs (rounded-csv): crumble's own\n\
         # sedimentation of 3000 discs (radii Gaussian, mean 1, 10 % sd; seed 12, width 30),\n\
         # printed with 12 significant digits ({:.11e}) as another program would.\n\
         x,y,r\n",
    );
    for d in sim.deposit.discs() {
        writeln!(out, "{:.11e},{:.11e},{:.11e}", d.x, d.y, d.r).unwrap();
    }
    out
}
