//! The speed–accuracy chart of `crumble speed-accuracy` (SVG and PNG).

use super::*;

pub(super) fn draw<DB: plotters::prelude::DrawingBackend>(
    root: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    points: &[Point],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    use plotters::prelude::*;
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("chart: {e:?}");
    root.fill(&WHITE).map_err(e)?;
    let pts: Vec<&Point> = points
        .iter()
        .filter(|p| !p.name.starts_with("Reference"))
        .collect();
    let xmin = pts.iter().map(|p| p.micros).fold(f64::INFINITY, f64::min) / 2.0;
    let xmax = pts.iter().map(|p| p.micros).fold(0.0f64, f64::max) * 2.0;
    let ymax = pts.iter().map(|p| p.pose_mean).fold(0.0f64, f64::max) * 1.15 + 1e-3;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Settling methods: cost against per-fragment pose error",
            ("sans-serif", 22),
        )
        .margin(15)
        .margin_bottom(40)
        .x_label_area_size(50)
        .y_label_area_size(60)
        .build_cartesian_2d((xmin..xmax).log_scale(), 0.0..ymax)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("cost per settled fragment (µs, log scale)")
        .y_desc("mean |COM − COM_reference| (radii)")
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    for (k, p) in points.iter().enumerate() {
        if p.name.starts_with("Reference") {
            continue;
        }
        let colour = if p.name == "Kinematic" {
            BLACK
        } else if !p.name.starts_with("Dynamics") {
            GREEN
        } else if p.reference.ends_with("mu=0") {
            BLUE
        } else {
            RED
        };
        // Numbers, not names, beside the points (the table in speed_accuracy.md and the
        // CSV's `point` column name them): names of settings of similar cost overlap.
        chart
            .draw_series(std::iter::once(Circle::new(
                (p.micros, p.pose_mean),
                4,
                colour.filled(),
            )))
            .map_err(e)?;
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{}", k + 1),
                (p.micros * 1.06, p.pose_mean),
                ("sans-serif", 13).into_font().color(&colour),
            )))
            .map_err(e)?;
    }
    root.draw(&Text::new(
        "black: Kinematic (vs both refs)  green: other rule methods  red: Dynamics mu=0.5  blue: Dynamics mu=0  numbers: rows of speed_accuracy.md",
        (80, 675),
        ("sans-serif", 13).into_font(),
    ))
    .map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}

pub(super) fn chart_svg(points: &[Point]) -> Result<String, String> {
    crate::io::plot::register_font();
    let mut s = String::new();
    {
        let root = plotters::prelude::SVGBackend::with_string(&mut s, (1000, 700));
        use plotters::prelude::IntoDrawingArea;
        draw(root.into_drawing_area(), points)?;
    }
    Ok(s)
}

pub(super) fn chart_png(points: &[Point]) -> Result<Vec<u8>, String> {
    crate::io::plot::register_font();
    let (w, h) = (1000u32, 700u32);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    {
        let root = plotters::prelude::BitMapBackend::with_buffer(&mut buf, (w, h));
        use plotters::prelude::IntoDrawingArea;
        draw(root.into_drawing_area(), points)?;
    }
    let mut png = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut png, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header().map_err(|e| e.to_string())?;
        wr.write_image_data(&buf).map_err(|e| e.to_string())?;
    }
    Ok(png)
}
