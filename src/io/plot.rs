//! The one drawing module of crumble's plots (plotters): panels of series (points with
//! error bars, lines, the paper's dashed line, fits), linear or logarithmic axes with
//! ticks at round values, written as SVG and PNG (an in-memory bitmap encoded with the
//! `png` crate), each file atomically, with a CSV of every series drawn; or one panel as
//! SVG alone. The font is embedded in the binary, so that drawing text needs no system
//! font library (plotters' `ab_glyph` feature measures and draws text with it, SVG and PNG
//! alike): DejaVu Sans, `assets/DejaVuSans.ttf`, Bitstream Vera licence.

/// DejaVu Sans (licence in `assets/DejaVuSans-LICENSE.txt`).
pub const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Register [`FONT`] as plotters' "sans-serif" (once per process); call before drawing.
pub fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // Fails only for a font that does not parse, which the embedded one does.
        let _ =
            plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, FONT);
    });
}

use plotters::coord::combinators::BindKeyPoints;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// One data series: points, optionally with vertical error bars (± se), drawn as markers
/// (`line: false`) or a polyline.
#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub errors: Vec<f64>,
    pub line: bool,
    pub dashed: bool,
    /// Show in the legend (the CSV always names the series).
    pub legend: bool,
    /// Drawn in the colour of the series before it (a fit beside its points).
    pub same_colour: bool,
}

impl Series {
    pub fn points(label: impl Into<String>, points: Vec<(f64, f64)>, errors: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            points,
            errors,
            line: false,
            dashed: false,
            legend: true,
            same_colour: false,
        }
    }
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            points,
            errors: vec![],
            line: true,
            dashed: false,
            legend: true,
            same_colour: false,
        }
    }
    /// The paper's line, drawn dashed in black.
    pub fn paper(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            points,
            errors: vec![],
            line: true,
            dashed: true,
            legend: true,
            same_colour: false,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
}

/// Points of a power law c·x^e at 41 points log-spaced over [x0, x1] (the CSV's samples;
/// the plot draws the segment between the ends, [`drawn_points`]).
pub fn power_line(c: f64, e: f64, x0: f64, x1: f64) -> Vec<(f64, f64)> {
    (0..=40)
        .map(|i| {
            let x = x0 * (x1 / x0).powf(i as f64 / 40.0);
            (x, c * x.powf(e))
        })
        .collect()
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x17, 0xbe, 0xcf),
];

fn range(panel: &Panel, axis_x: bool, log: bool) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in &panel.series {
        for (i, p) in s.points.iter().enumerate() {
            let e = s
                .errors
                .get(i)
                .copied()
                .filter(|e| e.is_finite())
                .unwrap_or(0.0);
            let (a, b) = if axis_x {
                (p.0, p.0)
            } else {
                (p.1 - e, p.1 + e)
            };
            for v in [a, b, if axis_x { p.0 } else { p.1 }] {
                if v.is_finite() && (!log || v > 0.0) {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
    }
    if !lo.is_finite() {
        return if log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        let (l, h) = (lo.log10(), hi.log10());
        // At least a factor 4, so that a base-2 axis shows two labels.
        let pad = ((h - l) * 0.05)
            .max(0.5 * (4f64.log10() - (h - l)))
            .max(0.03);
        (10f64.powf(l - pad), 10f64.powf(h + pad))
    } else {
        let pad = ((hi - lo) * 0.05).max(1e-9 * hi.abs().max(1.0));
        (lo - pad, hi + pad)
    }
}

/// Tick values of a logarithmic axis over [lo, hi], all round: 1, 2 and 5 × 10^k; only
/// 10^k where those are more than [`MAX_TICKS`]; 1 … 9 × 10^k where they are fewer than
/// three (an axis spanning less than a factor 2.5).
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo > 0.0 && hi > lo && lo.is_finite() && hi.is_finite()) {
        return vec![];
    }
    let pick = |mantissas: &[f64]| -> Vec<f64> {
        let mut v = Vec::new();
        let (k0, k1) = (lo.log10().floor() as i32 - 1, hi.log10().ceil() as i32 + 1);
        for k in k0..=k1 {
            for &m in mantissas {
                // Round to the decimal so that e.g. 0.3 is 0.3, not 0.30000000000000004.
                let t: f64 = format!("{m}e{k}").parse().unwrap();
                if t >= lo * (1.0 - 1e-12) && t <= hi * (1.0 + 1e-12) {
                    v.push(t);
                }
            }
        }
        v
    };
    let v = pick(&[1.0, 2.0, 5.0]);
    if v.len() > MAX_TICKS {
        return pick(&[1.0]);
    }
    if v.len() < 3 {
        return pick(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    }
    v
}

/// Most labelled ticks on a log axis before only the powers of ten are kept.
const MAX_TICKS: usize = 10;

/// How far from a straight line in log–log (relative to the span of log y) the points of
/// a series may lie and still be drawn as one segment: 1e-9, far below a pixel (a panel
/// is 480 pixels high) and above the rounding of c · x^e.
pub const COLLINEAR_TOL: f64 = 1e-9;

/// Whether `pts` lie on one straight line in the axes' coordinates (log where `log_x`,
/// `log_y`) to [`COLLINEAR_TOL`]: a power law on log–log axes, a line on linear ones.
pub fn collinear(pts: &[(f64, f64)], log_x: bool, log_y: bool) -> bool {
    let t = |v: f64, log: bool| if log { v.ln() } else { v };
    let q: Vec<(f64, f64)> = pts.iter().map(|p| (t(p.0, log_x), t(p.1, log_y))).collect();
    if q.len() < 3 || q.iter().any(|p| !p.0.is_finite() || !p.1.is_finite()) {
        return false;
    }
    let (a, b) = (q[0], q[q.len() - 1]);
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let norm = (dx * dx + dy * dy).sqrt();
    if norm == 0.0 {
        return false;
    }
    q.iter().all(|p| {
        ((p.0 - a.0) * dy - (p.1 - a.1) * dx).abs() / norm <= COLLINEAR_TOL * norm.max(1.0)
    })
}

/// The points a line series is drawn through: its two ends where it is straight in the
/// axes' coordinates (a power law on log–log axes is then one segment, with no rounding
/// of intermediate points to pixels), else every point.
pub fn drawn_points(pts: &[(f64, f64)], log_x: bool, log_y: bool) -> Vec<(f64, f64)> {
    if collinear(pts, log_x, log_y) {
        vec![pts[0], pts[pts.len() - 1]]
    } else {
        pts.to_vec()
    }
}

/// The corner of a panel with the fewest points within [`LEGEND_BOX`] of it (axes'
/// coordinates scaled to [0, 1]), for the legend; ties: upper left, upper right, lower
/// left, lower right.
fn legend_corner(p: &Panel, x: (f64, f64), y: (f64, f64)) -> SeriesLabelPosition {
    let scale = |v: f64, r: (f64, f64), log: bool| {
        if log {
            (v.ln() - r.0.ln()) / (r.1.ln() - r.0.ln())
        } else {
            (v - r.0) / (r.1 - r.0)
        }
    };
    let pts: Vec<(f64, f64)> = p
        .series
        .iter()
        .flat_map(|s| {
            // Lines count by their samples, drawn densely enough to see where they run.
            let mut v = s.points.clone();
            if s.line && v.len() == 2 {
                v = (0..=20)
                    .map(|i| {
                        let t = i as f64 / 20.0;
                        (
                            v[0].0 + t * (v[1].0 - v[0].0),
                            v[0].1 + t * (v[1].1 - v[0].1),
                        )
                    })
                    .collect();
            }
            v
        })
        .filter(|q| q.0.is_finite() && q.1.is_finite())
        .map(|q| (scale(q.0, x, p.log_x), scale(q.1, y, p.log_y)))
        .collect();
    let corners = [
        (SeriesLabelPosition::UpperLeft, 0.0, 1.0),
        (SeriesLabelPosition::UpperRight, 1.0, 1.0),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.0),
        (SeriesLabelPosition::LowerRight, 1.0, 0.0),
    ];
    let count = |cx: f64, cy: f64| {
        pts.iter()
            .filter(|q| (q.0 - cx).abs() < LEGEND_BOX.0 && (q.1 - cy).abs() < LEGEND_BOX.1)
            .count()
    };
    corners
        .into_iter()
        .min_by_key(|c| count(c.1, c.2))
        .map(|c| c.0)
        .unwrap()
}

/// The share of a panel's width and height that a legend takes from a corner.
const LEGEND_BOX: (f64, f64) = (0.5, 0.4);

/// A tick label: at most 6 significant digits, trailing zeros dropped, exponent form
/// outside [0.001, 10^5).
pub fn tick(v: f64) -> String {
    fn trim(m: &str) -> &str {
        if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        }
    }
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
        trim(&format!("{v:.digits$}")).to_string()
    } else {
        let s = format!("{v:.5e}");
        let (m, e) = s.split_once('e').unwrap();
        format!("{}e{e}", trim(m))
    }
}

fn draw_panel<DB, X, Y>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    p: &Panel,
    x: X,
    y: Y,
    legend: SeriesLabelPosition,
) -> Result<(), String>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(76)
        .build_cartesian_2d(x, y)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(RGBColor(235, 235, 235))
        .x_label_formatter(&|v: &f64| tick(*v))
        .y_label_formatter(&|v: &f64| tick(*v))
        .draw()
        .map_err(e)?;
    let mut k = 0;
    for s in &p.series {
        let colour = if s.dashed {
            BLACK
        } else if s.same_colour && k > 0 {
            COLOURS[(k - 1) % COLOURS.len()]
        } else {
            let c = COLOURS[k % COLOURS.len()];
            k += 1;
            c
        };
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .collect();
        if pts.is_empty() {
            continue;
        }
        if s.line {
            let pts = drawn_points(&pts, p.log_x, p.log_y);
            let style = colour.stroke_width(2);
            if s.dashed {
                let a = chart
                    .draw_series(DashedLineSeries::new(pts, 8, 5, style))
                    .map_err(e)?;
                if s.legend {
                    a.label(&s.label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                }
            } else {
                let a = chart.draw_series(LineSeries::new(pts, style)).map_err(e)?;
                if s.legend {
                    a.label(&s.label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                }
            }
        } else {
            let bars: Vec<(f64, f64, f64)> = s
                .points
                .iter()
                .zip(&s.errors)
                .filter(|((a, b), err)| a.is_finite() && b.is_finite() && err.is_finite())
                .map(|(&(a, b), &err)| (a, b, err))
                .collect();
            chart
                .draw_series(bars.iter().map(|&(a, b, err)| {
                    ErrorBar::new_vertical(a, b - err, b, b + err, colour.stroke_width(2), 8)
                }))
                .map_err(e)?;
            chart
                .draw_series(
                    pts.iter()
                        .map(|&q| Circle::new(q, 3, colour.stroke_width(2))),
                )
                .map_err(e)?
                .label(&s.label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, colour.stroke_width(2)));
        }
    }
    chart
        .configure_series_labels()
        .position(legend)
        .label_font(("sans-serif", 12))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(e)?;
    Ok(())
}

fn draw_all<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    panels: &[Panel],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let areas = root.split_evenly((1, panels.len()));
    for (area, p) in areas.iter().zip(panels) {
        let (x0, x1) = range(p, true, p.log_x);
        let (y0, y1) = range(p, false, p.log_y);
        let lin = |a: f64, b: f64| -> RangedCoordf64 { (a..b).into() };
        // Ticks at round values (log_ticks), labelled as such.
        let log = |a: f64, b: f64| {
            let c: LogCoord<f64> = (a..b).log_scale().into();
            c.with_key_points(log_ticks(a, b))
        };
        let legend = legend_corner(p, (x0, x1), (y0, y1));
        match (p.log_x, p.log_y) {
            (true, true) => draw_panel(area, p, log(x0, x1), log(y0, y1), legend)?,
            (true, false) => draw_panel(area, p, log(x0, x1), lin(y0, y1), legend)?,
            (false, true) => draw_panel(area, p, lin(x0, x1), log(y0, y1), legend)?,
            (false, false) => draw_panel(area, p, lin(x0, x1), lin(y0, y1), legend)?,
        }
    }
    root.present().map_err(|e| e.to_string())
}

/// Pixel size of one panel.
const PANEL: (u32, u32) = (640, 480);

/// Write `path` (SVG): one panel, without a PNG or a CSV beside it (the structure report's
/// plots, whose numbers are in its own tables).
pub fn write_svg(path: &Path, panel: &Panel) -> Result<(), String> {
    register_font();
    let mut svg = String::new();
    draw_all(
        SVGBackend::with_string(&mut svg, PANEL).into_drawing_area(),
        std::slice::from_ref(panel),
    )?;
    crate::io::output::write_atomic(path, svg.as_bytes())
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Write `stem.svg` and `stem.png`, the panels side by side, and `stem.csv` with every
/// series drawn (`panel,series,x,y,y_se`).
pub fn figure(stem: &Path, panels: &[Panel]) -> Result<(), String> {
    register_font();
    let mut csv = String::from("panel,series,x,y,y_se\n");
    for (i, p) in panels.iter().enumerate() {
        for s in &p.series {
            let label = s.label.replace(['"', ','], ";");
            for (j, (x, y)) in s.points.iter().enumerate() {
                let e = s.errors.get(j).copied().unwrap_or(f64::NAN);
                csv.push_str(&format!(
                    "{i},{label},{},{},{}\n",
                    crate::io::output::num(*x),
                    crate::io::output::num(*y),
                    crate::io::output::num(e)
                ));
            }
        }
    }
    crate::io::output::write_atomic(&stem.with_extension("csv"), csv.as_bytes())
        .map_err(|e| format!("{}: {e}", stem.display()))?;
    let size = (PANEL.0 * panels.len() as u32, PANEL.1);
    let mut svg = String::new();
    draw_all(
        SVGBackend::with_string(&mut svg, size).into_drawing_area(),
        panels,
    )?;
    let io = |e: std::io::Error| format!("{}: {e}", stem.display());
    crate::io::output::write_atomic(&stem.with_extension("svg"), svg.as_bytes()).map_err(io)?;
    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    draw_all(
        BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area(),
        panels,
    )?;
    crate::io::output::Picture {
        width: size.0,
        height: size.1,
        rgb,
    }
    .write_png(&stem.with_extension("png"))
    .map_err(io)
}
