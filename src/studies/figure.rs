//! `crumble figure`: the snapshot pictures of one run at chosen generations assembled into
//! one panel, as the paper's Fig. 1 (off-lattice) and Fig. 6 (lattice) show the packing at
//! six generations: sub-panels a), b), … in rows of `columns`, the generation under each,
//! every sub-panel at the same scale (each picture spans the container's width, so every
//! one is scaled to the same width in pixels), floors aligned at the sub-panel's bottom.
//!
//! The pictures are the run's own (`packing_NNNN.png`, `lattice_NNNN.png`, written when
//! `output.pictures` is on): fragments of the cut that built the generation coloured,
//! generation 0 coloured by its first cut, mesh in light grey. They are scaled by an
//! area-weighted mean (a box filter: each target pixel the mean of the source area it
//! covers), which keeps the colours of small discs instead of dropping pixels; plotters
//! draws the text and places the bitmaps. Beside the PNG a Markdown file (`OUT` with the
//! extension `.md`) names the command, carries the stamp and lists each sub-panel's
//! source picture and its rectangle in the PNG.
//!
//! Bad input (no run directory, a generation without a picture, too many generations)
//! is an error naming it, and nothing is written.

use crate::io::output::{write_file_out, Picture, Stamp};
use crate::scene::Scene;
use plotters::element::BitMapElement;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What to assemble.
pub struct FigureSpec {
    pub run: PathBuf,
    pub generations: Vec<u32>,
    pub out: PathBuf,
    /// Sub-panels per row (≥ 1).
    pub columns: u32,
    /// Width of a sub-panel in pixels; `None`: [`DEFAULT_PANEL_WIDTH`], or for narrower
    /// pictures the largest whole multiple of their width not above it.
    pub panel_width: Option<u32>,
    /// The line above the panels; `None`: the model, mesh, width, size and seed of the run.
    pub title: Option<String>,
    /// The command line, quoted in the Markdown file.
    pub command: String,
}

/// Sub-panel width when none is given, in pixels.
pub const DEFAULT_PANEL_WIDTH: u32 = 600;
/// Largest number of sub-panels (labelled a) … z)).
pub const MAX_PANELS: usize = 26;
/// Largest sub-panel width, in pixels.
pub const MAX_PANEL_WIDTH: u32 = 4096;
/// Margin around the panels and gap between them, in pixels.
const MARGIN: u32 = 20;
/// Height of the title band and of the label band under each sub-panel, in pixels.
const TITLE_BAND: u32 = 44;
const LABEL_BAND: u32 = 40;
const FONT_SIZE: f64 = 22.0;

/// One sub-panel of the assembled figure.
#[derive(Clone, Debug, PartialEq)]
pub struct SubPanel {
    pub label: String,
    pub generation: u32,
    pub source: PathBuf,
    /// The source picture's size in pixels.
    pub source_size: (u32, u32),
    /// The sub-panel's cell (x, y of its top-left corner, width, height) in the PNG; the
    /// scaled picture fills its width and sits on its bottom.
    pub cell: (u32, u32, u32, u32),
    /// The scaled picture's rectangle (x, y, width, height) inside the cell.
    pub picture: (u32, u32, u32, u32),
}

/// What [`figure`] wrote.
pub struct FigureReport {
    pub size: (u32, u32),
    pub panels: Vec<SubPanel>,
    pub markdown: PathBuf,
}

/// The picture file of generation `g` of a run of `scene`'s model.
fn picture_name(scene: &Scene, g: u32) -> String {
    match scene {
        Scene::OffLattice(_) => format!("packing_{g:04}.png"),
        Scene::Lattice(_) => format!("lattice_{g:04}.png"),
    }
}

/// Generations with a picture in `dir`, sorted.
fn pictured_generations(dir: &Path, scene: &Scene) -> Vec<u32> {
    let prefix = match scene {
        Scene::OffLattice(_) => "packing_",
        Scene::Lattice(_) => "lattice_",
    };
    let mut v: Vec<u32> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| {
                let name = e.ok()?.file_name().into_string().ok()?;
                let digits = name.strip_prefix(prefix)?.strip_suffix(".png")?;
                (digits.len() == 4).then(|| digits.parse().ok())?
            })
            .collect()
        })
        .unwrap_or_default();
    v.sort_unstable();
    v
}

fn default_title(scene: &Scene) -> String {
    match scene {
        Scene::OffLattice(s) => format!(
            "off-lattice model: l = {}, W = {}, {} discs, seed {}",
            crate::io::output::num(s.mesh),
            crate::io::output::num(s.width),
            s.discs.map_or("given".to_string(), |n| n.to_string()),
            s.seed
        ),
        Scene::Lattice(s) => format!(
            "lattice model: l = {}, W = {}, {} particles, seed {}",
            s.mesh, s.width, s.particles, s.seed
        ),
    }
}

/// `pic` scaled to `w × h` pixels by the area-weighted mean (box filter), separably:
/// rows first, then columns, in f64, rounded once at the end.
pub fn resample(pic: &Picture, w: u32, h: u32) -> Picture {
    // For each target index t: the source indices and weights covering
    // [t * src / dst, (t + 1) * src / dst), weights summing to 1.
    fn weights(src: u32, dst: u32) -> Vec<Vec<(usize, f64)>> {
        let f = src as f64 / dst as f64;
        (0..dst)
            .map(|t| {
                let (a, b) = (t as f64 * f, ((t + 1) as f64 * f).min(src as f64));
                let mut v = Vec::new();
                let mut i = a.floor() as usize;
                while (i as f64) < b && i < src as usize {
                    let cover = (b.min(i as f64 + 1.0) - a.max(i as f64)).max(0.0);
                    if cover > 0.0 {
                        v.push((i, cover / (b - a)));
                    }
                    i += 1;
                }
                v
            })
            .collect()
    }
    let (sw, sh) = (pic.width as usize, pic.height as usize);
    let wx = weights(pic.width, w);
    let wy = weights(pic.height, h);
    // Rows scaled to width w.
    let mut rows = vec![0.0f64; sh * w as usize * 3];
    for y in 0..sh {
        for (tx, ws) in wx.iter().enumerate() {
            for c in 0..3 {
                rows[(y * w as usize + tx) * 3 + c] = ws
                    .iter()
                    .map(|&(i, k)| k * pic.rgb[(y * sw + i) * 3 + c] as f64)
                    .sum();
            }
        }
    }
    let mut out = Picture::new(w, h, [255; 3]);
    for (ty, ws) in wy.iter().enumerate() {
        for tx in 0..w as usize {
            let mut px = [0u8; 3];
            for (c, p) in px.iter_mut().enumerate() {
                let v: f64 = ws
                    .iter()
                    .map(|&(j, k)| k * rows[(j * w as usize + tx) * 3 + c])
                    .sum();
                *p = v.round().clamp(0.0, 255.0) as u8;
            }
            out.put(tx as u32, ty as u32, px);
        }
    }
    out
}

/// Assemble the figure of `spec` into `spec.out` (PNG) and its Markdown file.
pub fn figure(spec: &FigureSpec) -> Result<FigureReport, String> {
    let stamp = Stamp::start();
    let run = &spec.run;
    if !run.is_dir() {
        return Err(format!(
            "run directory {}: not found (give a directory `crumble run` wrote)",
            run.display()
        ));
    }
    let scene_path = run.join("scene.ron");
    let text = crate::io::input::read_to_string(&scene_path)
        .map_err(|e| format!("{}: {e} (not a run directory?)", scene_path.display()))?;
    let scene =
        Scene::from_recorded_ron(&text).map_err(|e| format!("{}: {e}", scene_path.display()))?;
    check(spec)?;
    let pictures = read_pictures(run, &scene, &spec.generations)?;
    let sheet = lay_out(spec, &pictures)?;
    let title = spec.title.clone().unwrap_or_else(|| default_title(&scene));
    let png = draw(&title, &sheet)?;
    let md_path = spec.out.with_extension("md");
    let md = stamp.stamp(&markdown(spec, &title, &sheet, &text));
    // Both are single files the user named (the .md by the PNG's name): never a file of an
    // output folder, nor one crumble did not write without --force; checked before either
    // is written.
    for p in [&spec.out, &md_path] {
        crate::io::ownership::before_write(p, crate::io::ownership::Kind::FileOut)
            .map_err(|e| e.to_string())?;
    }
    let bytes = png
        .png_bytes()
        .map_err(|e| format!("{}: {e}", spec.out.display()))?;
    write_file_out(&spec.out, &bytes).map_err(|e| e.to_string())?;
    write_file_out(&md_path, md.as_bytes()).map_err(|e| e.to_string())?;
    Ok(FigureReport {
        size: (sheet.width, sheet.height),
        panels: sheet.panels,
        markdown: md_path,
    })
}

/// The options against their ranges.
fn check(spec: &FigureSpec) -> Result<(), String> {
    if spec.generations.is_empty() || spec.generations.len() > MAX_PANELS {
        return Err(format!(
            "--generations: {} generations given; allowed 1 ..= {MAX_PANELS}",
            spec.generations.len()
        ));
    }
    if spec.columns == 0 || spec.columns as usize > MAX_PANELS {
        return Err(format!(
            "--columns: {}; allowed 1 ..= {MAX_PANELS}",
            spec.columns
        ));
    }
    if let Some(w) = spec.panel_width {
        if !(16..=MAX_PANEL_WIDTH).contains(&w) {
            return Err(format!(
                "--panel-width: {w} pixels; allowed 16 ..= {MAX_PANEL_WIDTH}"
            ));
        }
    }
    if spec.out.extension().and_then(|e| e.to_str()) != Some("png") {
        return Err(format!(
            "--out {}: the figure is a PNG; give a path ending in .png",
            spec.out.display()
        ));
    }
    Ok(())
}

/// The run's picture of each generation, read.
fn read_pictures(
    run: &Path,
    scene: &Scene,
    generations: &[u32],
) -> Result<Vec<(u32, PathBuf, Picture)>, String> {
    let mut pictures = Vec::new();
    for &g in generations {
        let p = run.join(picture_name(scene, g));
        if !p.is_file() {
            let have = pictured_generations(run, scene);
            return Err(format!(
                "generation {g}: no picture {} in {} (generations with a picture: {}; a run \
                 writes them at its snapshots, with output.pictures on)",
                picture_name(scene, g),
                run.display(),
                if have.is_empty() {
                    "none".to_string()
                } else {
                    have.iter()
                        .map(|g| g.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                }
            ));
        }
        let pic = Picture::read_png(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        if pic.width == 0 || pic.height == 0 {
            return Err(format!("{}: an empty picture", p.display()));
        }
        pictures.push((g, p, pic));
    }
    Ok(pictures)
}

/// The panels placed on the sheet: each picture scaled to one width, in rows of
/// `spec.columns`.
struct Sheet {
    panels: Vec<SubPanel>,
    scaled: Vec<Picture>,
    cell_w: u32,
    width: u32,
    height: u32,
}

fn lay_out(spec: &FigureSpec, pictures: &[(u32, PathBuf, Picture)]) -> Result<Sheet, String> {
    // Every picture spans the container's width: scaled to one width, all share a scale.
    let widest = pictures.iter().map(|(_, _, p)| p.width).max().unwrap_or(1);
    let cell_w = spec
        .panel_width
        .unwrap_or(if widest >= DEFAULT_PANEL_WIDTH {
            DEFAULT_PANEL_WIDTH
        } else {
            widest * (DEFAULT_PANEL_WIDTH / widest)
        });
    let scaled: Vec<Picture> = pictures
        .iter()
        .map(|(_, _, p)| {
            let h = ((p.height as f64 * cell_w as f64 / p.width as f64).round() as u32).max(1);
            resample(p, cell_w, h)
        })
        .collect();
    let cell_h = scaled.iter().map(|p| p.height).max().unwrap_or(1);
    let n = pictures.len() as u32;
    let cols = spec.columns.min(n);
    let rows = n.div_ceil(cols);
    let width = MARGIN + cols * (cell_w + MARGIN);
    let height = MARGIN + TITLE_BAND + rows * (cell_h + LABEL_BAND + MARGIN);
    if width as u64 * height as u64 > 400_000_000 {
        return Err(format!(
            "the figure would be {width} × {height} pixels; give a smaller --panel-width"
        ));
    }
    let mut panels = Vec::new();
    for (k, ((g, p, pic), s)) in pictures.iter().zip(&scaled).enumerate() {
        let (c, r) = (k as u32 % cols, k as u32 / cols);
        let x = MARGIN + c * (cell_w + MARGIN);
        let y = MARGIN + TITLE_BAND + r * (cell_h + LABEL_BAND + MARGIN);
        panels.push(SubPanel {
            label: format!("{})", (b'a' + k as u8) as char),
            generation: *g,
            source: p.clone(),
            source_size: (pic.width, pic.height),
            cell: (x, y, cell_w, cell_h),
            picture: (x, y + cell_h - s.height, s.width, s.height),
        });
    }
    Ok(Sheet {
        panels,
        scaled,
        cell_w,
        width,
        height,
    })
}

/// The sheet drawn: the title, each picture in its cell with a frame and its label.
fn draw(title: &str, sheet: &Sheet) -> Result<Picture, String> {
    let Sheet {
        panels,
        scaled,
        width,
        height,
        ..
    } = sheet;
    let (width, height) = (*width, *height);
    crate::io::plot::register_font();
    let mut rgb = vec![255u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        let draw = |e: DrawingAreaErrorKind<_>| format!("drawing the figure: {e}");
        root.fill(&WHITE).map_err(draw)?;
        let font = ("sans-serif", FONT_SIZE).into_font().color(&BLACK);
        root.draw(&Text::new(
            title.to_string(),
            (MARGIN as i32, (MARGIN + 8) as i32),
            font.clone(),
        ))
        .map_err(draw)?;
        for (sp, s) in panels.iter().zip(scaled) {
            let (x, y, w, h) = sp.picture;
            let bitmap = BitMapElement::with_ref((x as i32, y as i32), (w, h), &s.rgb)
                .ok_or("a scaled picture of the wrong size")?;
            root.draw(&bitmap).map_err(draw)?;
            let (cx, cy, cw, ch) = sp.cell;
            // A frame just outside the cell, so that the cell holds the picture only.
            root.draw(&Rectangle::new(
                [
                    (cx as i32 - 1, cy as i32 - 1),
                    ((cx + cw) as i32, (cy + ch) as i32),
                ],
                BLACK.mix(0.6).stroke_width(1),
            ))
            .map_err(draw)?;
            root.draw(&Text::new(
                format!("{}  generation {}", sp.label, sp.generation),
                (cx as i32, (cy + ch + 10) as i32),
                font.clone(),
            ))
            .map_err(draw)?;
        }
        root.present().map_err(draw)?;
    }
    Ok(Picture { width, height, rgb })
}

/// The figure's Markdown: command, what it shows, each panel's source and place, the scene.
fn markdown(spec: &FigureSpec, title: &str, sheet: &Sheet, scene_text: &str) -> String {
    let (run, cell_w, width, height) = (&spec.run, sheet.cell_w, sheet.width, sheet.height);
    let panels = &sheet.panels;
    let mut md = String::new();
    let name = spec
        .out
        .file_name()
        .map_or(String::new(), |n| n.to_string_lossy().into_owned());
    writeln!(md, "Command: `{}`\n", spec.command).unwrap();
    writeln!(md, "# Figure `{name}`: {title}\n").unwrap();
    writeln!(
        md,
        "Written whole by `crumble figure` from the pictures of the run directory `{}` \
         (its scene: `{}/scene.ron`). ![{name}]({name})\n",
        run.display(),
        run.display()
    )
    .unwrap();
    writeln!(
        md,
        "Each sub-panel is the run's snapshot picture of that generation scaled by the \
         area-weighted mean to {cell_w} pixels across (every picture spans the container's \
         width, so all share one scale), floor at the bottom of the cell. Colours: each \
         fragment of the cut that built the generation in its own colour (generation 0: \
         the fragments of its first cut, where they are before they settle); the mesh in \
         light grey.\n"
    )
    .unwrap();
    writeln!(
        md,
        "| panel | generation | source picture | source pixels | cell (x, y, w, h) | picture (x, y, w, h) |\n|---|---|---|---|---|---|"
    )
    .unwrap();
    let rect = |r: (u32, u32, u32, u32)| format!("{}, {}, {}, {}", r.0, r.1, r.2, r.3);
    for sp in panels {
        writeln!(
            md,
            "| {} | {} | `{}` | {} × {} | {} | {} |",
            sp.label,
            sp.generation,
            sp.source
                .file_name()
                .map_or(String::new(), |n| n.to_string_lossy().into_owned()),
            sp.source_size.0,
            sp.source_size.1,
            rect(sp.cell),
            rect(sp.picture)
        )
        .unwrap();
    }
    writeln!(md, "\nFigure: {width} × {height} pixels.").unwrap();
    writeln!(
        md,
        "\n## The run's scene (`scene.ron`)\n\n```ron\n{}\n```",
        scene_text.trim_end()
    )
    .unwrap();
    md
}
