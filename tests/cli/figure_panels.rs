//! `crumble figure` end to end (the paper's Fig. 1 and Fig. 6 as one panel each), through
//! the binary, on tiny runs of both models.
//!
//! Independent of the composition code:
//! - the panel's PNG is read back with the `png` crate, and its size is checked against the
//!   layout the Markdown file states (equal cells, inside the image, not overlapping, each
//!   picture as wide as its cell and on the cell's bottom);
//! - each sub-panel is compared pixel by pixel with the run's own snapshot picture scaled
//!   by this file's own reference: a 2 × 2 upscaling by pixel copy (exact), and a
//!   downscaling by the area-weighted mean computed directly in two dimensions (the code
//!   scales separably, rows then columns), within 1 of 255 per channel (rounding);
//! - bad input (a missing run directory, a generation without a picture) exits with a
//!   named error, not a panic, and writes no file.

use std::path::{Path, PathBuf};
use std::process::Command;

fn crumble(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_crumble"))
        .args(args)
        .output()
        .expect("crumble runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// An RGB picture read by the `png` crate directly (not by crumble's reader).
struct Rgb {
    w: usize,
    h: usize,
    px: Vec<u8>,
}

impl Rgb {
    fn read(p: &Path) -> Rgb {
        let dec = png::Decoder::new(std::fs::File::open(p).unwrap());
        let mut r = dec.read_info().unwrap();
        let mut buf = vec![0; r.output_buffer_size()];
        let info = r.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb, "{}", p.display());
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        buf.truncate(info.buffer_size());
        Rgb {
            w: info.width as usize,
            h: info.height as usize,
            px: buf,
        }
    }
    fn at(&self, x: usize, y: usize) -> [f64; 3] {
        let i = 3 * (y * self.w + x);
        [
            self.px[i] as f64,
            self.px[i + 1] as f64,
            self.px[i + 2] as f64,
        ]
    }
}

/// The reference scaling: target pixel (tx, ty) of a `tw × th` picture is the mean of the
/// source over the rectangle it covers, each source pixel weighted by its overlap area.
fn box_reference(src: &Rgb, tw: usize, th: usize, tx: usize, ty: usize) -> [f64; 3] {
    let (fx, fy) = (src.w as f64 / tw as f64, src.h as f64 / th as f64);
    let (x0, x1) = (tx as f64 * fx, (tx + 1) as f64 * fx);
    let (y0, y1) = (ty as f64 * fy, (ty + 1) as f64 * fy);
    let mut acc = [0.0; 3];
    let mut area = 0.0;
    for sy in y0.floor() as usize..(y1.ceil() as usize).min(src.h) {
        for sx in x0.floor() as usize..(x1.ceil() as usize).min(src.w) {
            let ox = (x1.min(sx as f64 + 1.0) - x0.max(sx as f64)).max(0.0);
            let oy = (y1.min(sy as f64 + 1.0) - y0.max(sy as f64)).max(0.0);
            let a = ox * oy;
            let c = src.at(sx, sy);
            for k in 0..3 {
                acc[k] += a * c[k];
            }
            area += a;
        }
    }
    acc.map(|v| v / area)
}

/// One row of the Markdown file's table: label, generation, source file, cell, picture.
struct Row {
    generation: u32,
    source: String,
    cell: [usize; 4],
    picture: [usize; 4],
}

fn rows(md: &str) -> (Vec<Row>, (usize, usize)) {
    let rect = |s: &str| -> [usize; 4] {
        let v: Vec<usize> = s.split(',').map(|t| t.trim().parse().unwrap()).collect();
        [v[0], v[1], v[2], v[3]]
    };
    let mut out = Vec::new();
    for l in md
        .lines()
        .filter(|l| l.starts_with("| ") && l.contains(".png`"))
    {
        let c: Vec<&str> = l.split('|').map(|t| t.trim()).collect();
        out.push(Row {
            generation: c[2].parse().unwrap(),
            source: c[3].trim_matches('`').to_string(),
            cell: rect(c[5]),
            picture: rect(c[6]),
        });
    }
    let size = md
        .lines()
        .find_map(|l| l.strip_prefix("Figure: "))
        .expect("the figure's size");
    let v: Vec<usize> = size
        .trim_end_matches(" pixels.")
        .split(" × ")
        .map(|t| t.parse().unwrap())
        .collect();
    (out, (v[0], v[1]))
}

/// Check the layout of the figure `png` against its `md`: `n` cells of equal size, inside
/// the image, disjoint; each picture as wide as its cell, on its bottom. Returns the rows.
fn check_layout(png: &Path, n: usize) -> (Rgb, Vec<Row>) {
    let md = std::fs::read_to_string(png.with_extension("md")).unwrap();
    assert!(md.contains("Stamp: crumble commit"), "{md}");
    assert!(md.contains("Command: `crumble figure"), "{md}");
    let (rows, size) = rows(&md);
    let fig = Rgb::read(png);
    assert_eq!(
        (fig.w, fig.h),
        size,
        "the PNG has the size its report states"
    );
    assert_eq!(rows.len(), n);
    let c0 = rows[0].cell;
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.cell[2..], c0[2..], "every cell the same size");
        assert!(r.cell[0] + r.cell[2] <= fig.w && r.cell[1] + r.cell[3] <= fig.h);
        let p = r.picture;
        assert_eq!(p[0], r.cell[0]);
        assert_eq!(p[2], r.cell[2], "the picture fills the cell's width");
        assert_eq!(
            p[1] + p[3],
            r.cell[1] + r.cell[3],
            "the picture on the cell's bottom"
        );
        for s in &rows[..i] {
            let (a, b) = (r.cell, s.cell);
            let apart = a[0] + a[2] <= b[0]
                || b[0] + b[2] <= a[0]
                || a[1] + a[3] <= b[1]
                || b[1] + b[3] <= a[1];
            assert!(apart, "cells overlap");
        }
    }
    (fig, rows)
}

fn run_scene(dir: &Path, scene: &str) {
    let scene_file = dir.with_extension("ron");
    std::fs::write(&scene_file, scene).unwrap();
    let (code, _, err) = crumble(&[
        "run",
        scene_file.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn offlattice_panel_is_each_snapshot_scaled_down_by_the_area_mean() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("off");
    run_scene(
        &run,
        "OffLattice(discs: 300, width: 30.0, mesh: 10.0, generations: 5, seed: 3,
         output: (snapshots: [1, 2, 3, 4], pictures: true))",
    );
    let out = tmp.path().join("fig.png");
    // The pictures are 8 pixels per radius: 240 wide; a 100-pixel cell scales by 2.4.
    let (code, stdout, err) = crumble(&[
        "figure",
        run.to_str().unwrap(),
        "--generations",
        "0,1,2,3,4,5",
        "--out",
        out.to_str().unwrap(),
        "--panel-width",
        "100",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("6 sub-panels"), "{stdout}");
    let (fig, rows) = check_layout(&out, 6);
    // Two rows of three: the second row lies below the first.
    assert!(rows[3].cell[1] > rows[0].cell[1] + rows[0].cell[3]);
    assert_eq!(rows[1].cell[1], rows[0].cell[1]);
    let mut worst = 0.0f64;
    for (r, g) in rows.iter().zip([0u32, 1, 2, 3, 4, 5]) {
        assert_eq!(r.generation, g);
        assert_eq!(r.source, format!("packing_{g:04}.png"));
        let src = Rgb::read(&run.join(&r.source));
        let [px, py, pw, ph] = r.picture;
        assert_eq!(pw, 100);
        assert_eq!(
            ph,
            (src.h as f64 * 100.0 / src.w as f64).round() as usize,
            "the scale of the width, kept in height"
        );
        for ty in 0..ph {
            for tx in 0..pw {
                let want = box_reference(&src, pw, ph, tx, ty);
                let got = fig.at(px + tx, py + ty);
                for k in 0..3 {
                    worst = worst.max((got[k] - want[k]).abs());
                }
            }
        }
        // Above a shorter picture, the cell is white.
        if r.cell[1] < py {
            assert_eq!(fig.at(px + pw / 2, r.cell[1]), [255.0; 3]);
        }
    }
    // Rounding to the nearest level only (0.5), plus float noise.
    assert!(worst <= 0.5 + 1e-6, "largest channel difference {worst}");
}

#[test]
fn lattice_panel_upscaled_twice_copies_each_pixel_into_a_2x2_block() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("lat");
    run_scene(
        &run,
        "Lattice(particles: 2048, width: 64, mesh: 8, generations: 6, seed: 5,
         output: (snapshots: [1, 2, 4], pictures: true))",
    );
    let out = tmp.path().join("lattice.png");
    // Pictures one pixel per site, 64 wide: the default cell is the largest multiple of
    // 64 up to 600 pixels, 9 × 64 = 576; --panel-width 128 doubles them.
    let (code, _, err) = crumble(&[
        "figure",
        run.to_str().unwrap(),
        "--generations",
        "1,2,4,6",
        "--columns",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--panel-width",
        "128",
    ]);
    assert_eq!(code, 0, "{err}");
    let (fig, rows) = check_layout(&out, 4);
    for r in &rows {
        let src = Rgb::read(&run.join(&r.source));
        assert_eq!(src.w, 64, "one pixel per site");
        let [px, py, pw, ph] = r.picture;
        assert_eq!((pw, ph), (2 * src.w, 2 * src.h));
        for ty in 0..ph {
            for tx in 0..pw {
                assert_eq!(
                    fig.at(px + tx, py + ty),
                    src.at(tx / 2, ty / 2),
                    "generation {} pixel ({tx}, {ty})",
                    r.generation
                );
            }
        }
    }
    // The default width: 576 pixels, a whole multiple of 64.
    let out2 = tmp.path().join("lattice_default.png");
    let (code, _, err) = crumble(&[
        "figure",
        run.to_str().unwrap(),
        "--generations",
        "6",
        "--out",
        out2.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (_, rows) = check_layout(&out2, 1);
    assert_eq!(rows[0].cell[2], 576);
}

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

#[test]
fn bad_input_is_a_named_error_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("off");
    run_scene(
        &run,
        "OffLattice(discs: 200, width: 30.0, mesh: 10.0, generations: 3, seed: 1,
         output: (snapshots: [1], pictures: true))",
    );
    let outdir = tmp.path().join("out");
    std::fs::create_dir(&outdir).unwrap();
    let out = outdir.join("fig.png");
    let o = out.to_str().unwrap();
    let r = run.to_str().unwrap();
    let missing = tmp.path().join("no_such_run");
    let svg = outdir.join("fig.svg");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["figure", r, "--generations", "0,1,2", "--out", o],
            "generation 2: no picture packing_0002.png",
        ),
        (
            vec![
                "figure",
                missing.to_str().unwrap(),
                "--generations",
                "0",
                "--out",
                o,
            ],
            "run directory",
        ),
        (
            vec![
                "figure",
                r,
                "--generations",
                "0",
                "--out",
                o,
                "--columns",
                "0",
            ],
            "--columns: 0",
        ),
        (
            vec![
                "figure",
                r,
                "--generations",
                "0",
                "--out",
                o,
                "--panel-width",
                "0",
            ],
            "--panel-width: 0",
        ),
        (
            vec![
                "figure",
                r,
                "--generations",
                "0",
                "--out",
                svg.to_str().unwrap(),
            ],
            "ending in .png",
        ),
    ];
    for (args, want) in cases {
        let (code, _, err) = crumble(&args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(
            files_in(&outdir).is_empty(),
            "{args:?} left {:?}",
            files_in(&outdir)
        );
    }
    // The missing generation's message lists the generations that have one.
    let (_, _, err) = crumble(&["figure", r, "--generations", "2", "--out", o]);
    assert!(err.contains("generations with a picture: 0, 1, 3"), "{err}");
}
