//! Shared set-up of the plots (plotters): the font is embedded in the binary, so that
//! drawing text needs no system font library (plotters' `ab_glyph` feature measures and
//! draws text with it, SVG and PNG alike).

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
