//! SVG plots of the structure observables (plotters, SVG backend only: the text is SVG
//! `<text>`, drawn by the viewer's fonts, so no font is embedded and no system library is
//! needed; no PNG is written).

use plotters::prelude::*;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    Line,
    Points,
    /// A fitted line, dashed-looking thin black.
    Fit,
}

pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
}

impl Series {
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Series {
        Series {
            name: name.into(),
            points,
            style,
        }
    }
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn bounds(series: &[Series], log: bool, axis: usize) -> (f64, f64) {
    let vals = series
        .iter()
        .flat_map(|s| s.points.iter())
        .map(|p| if axis == 0 { p.0 } else { p.1 });
    let vals: Vec<f64> = vals
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .collect();
    let lo = vals.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() {
        return (if log { 0.1 } else { 0.0 }, 1.0);
    }
    if log {
        (lo / 1.3, hi * 1.3)
    } else {
        let pad = ((hi - lo) * 0.05).max(1e-9);
        (lo - pad, hi + pad)
    }
}

/// A tick label: whole numbers without decimals, others with three significant digits.
fn tick(v: &f64) -> String {
    if *v == v.round() && v.abs() < 1e7 {
        format!("{}", *v as i64)
    } else {
        let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    }
}

macro_rules! draw {
    ($buf:expr, $title:expr, $xl:expr, $yl:expr, $series:expr, $xr:expr, $yr:expr, $logx:expr, $logy:expr) => {{
        crate::io::plot::register_font();
        let root = SVGBackend::with_string($buf, (720, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .caption($title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(64)
            .build_cartesian_2d($xr, $yr)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .light_line_style(TRANSPARENT)
            .x_labels(8)
            .y_labels(8)
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .x_desc($xl)
            .y_desc($yl)
            .draw()
            .map_err(|e| e.to_string())?;
        let ok = |p: &(f64, f64)| {
            p.0.is_finite() && p.1.is_finite() && (!$logx || p.0 > 0.0) && (!$logy || p.1 > 0.0)
        };
        for (k, s) in $series.iter().enumerate() {
            let c = PALETTE[k % PALETTE.len()];
            let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(ok).collect();
            match s.style {
                Style::Line => chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                    .map_err(|e| e.to_string())?
                    .label(s.name.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                    }),
                Style::Points => chart
                    .draw_series(pts.into_iter().map(|p| Circle::new(p, 3, c.filled())))
                    .map_err(|e| e.to_string())?
                    .label(s.name.clone())
                    .legend(move |(x, y)| Circle::new((x + 9, y), 3, c.filled())),
                Style::Fit => chart
                    .draw_series(LineSeries::new(pts, BLACK.stroke_width(1)))
                    .map_err(|e| e.to_string())?
                    .label(s.name.clone())
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK)),
            };
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }};
}

/// An SVG plot of `series`, each axis logarithmic or linear.
pub fn svg(
    title: &str,
    xlabel: &str,
    ylabel: &str,
    logx: bool,
    logy: bool,
    series: &[Series],
) -> Result<String, String> {
    let mut buf = String::new();
    let (x0, x1) = bounds(series, logx, 0);
    let (y0, y1) = bounds(series, logy, 1);
    {
        let b = &mut buf;
        match (logx, logy) {
            (true, true) => draw!(
                b,
                title,
                xlabel,
                ylabel,
                series,
                (x0..x1).log_scale(),
                (y0..y1).log_scale(),
                true,
                true
            ),
            (true, false) => draw!(
                b,
                title,
                xlabel,
                ylabel,
                series,
                (x0..x1).log_scale(),
                y0..y1,
                true,
                false
            ),
            (false, true) => draw!(
                b,
                title,
                xlabel,
                ylabel,
                series,
                x0..x1,
                (y0..y1).log_scale(),
                false,
                true
            ),
            (false, false) => draw!(
                b,
                title,
                xlabel,
                ylabel,
                series,
                x0..x1,
                y0..y1,
                false,
                false
            ),
        }
    }
    Ok(buf)
}

/// Write an SVG plot atomically.
pub fn write_svg(
    path: &std::path::Path,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    logx: bool,
    logy: bool,
    series: &[Series],
) -> Result<(), String> {
    let s = svg(title, xlabel, ylabel, logx, logy, series)?;
    crate::io::output::write_atomic(path, s.as_bytes())
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Points of a fitted power law y = e^a x^b over [x0, x1].
pub fn power_law(intercept: f64, slope: f64, x0: f64, x1: f64) -> Vec<(f64, f64)> {
    [x0, x1]
        .iter()
        .map(|&x| (x, (intercept + slope * x.ln()).exp()))
        .collect()
}
