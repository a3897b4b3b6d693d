//! Pictures of an off-lattice packing (as Fig. 1 of the paper): discs to scale, each
//! fragment of the last cycle in its own colour, the fragmentation mesh in light grey.

use crate::io::output::Picture;
use crate::offlattice::model::deposit::Disc;

/// Pixels per mean radius of the pictures: at most 2000 pixels across and 4000 high,
/// at most 8 (a disc 16 pixels wide), at least 0.25.
fn pixels_per_unit(width: f64, height: f64) -> f64 {
    (2000.0 / width).min(4000.0 / height).clamp(0.25, 8.0)
}

/// Picture of discs (x, y, r) coloured by `body`.
pub fn draw_packing(discs: &[Disc], body: &[u32], width: f64, mesh: f64) -> Picture {
    let top = discs.iter().map(|d| d.y + d.r).fold(mesh, f64::max);
    let s = pixels_per_unit(width, top * 1.02);
    let (pw, ph) = (
        (width * s).ceil() as u32,
        ((top * 1.02) * s).ceil().min(16000.0) as u32,
    );
    let mut pic = Picture::new(pw, ph, [255, 255, 255]);
    let ncells = (width / mesh).round() as u32;
    for c in 0..=ncells {
        let x = ((c as f64 * mesh) * s) as u32;
        for y in 0..ph {
            pic.put(x.min(pw - 1), y, [215, 215, 215]);
        }
    }
    let mut yl = 0.0;
    while yl < top * 1.02 {
        let y = ph.saturating_sub(1 + (yl * s) as u32);
        for x in 0..pw {
            pic.put(x, y, [215, 215, 215]);
        }
        yl += mesh;
    }
    for (i, d) in discs.iter().enumerate() {
        let colour = palette(body.get(i).copied().unwrap_or(0));
        let (x0, x1) = (
            ((d.x - d.r) * s).floor() as i64,
            ((d.x + d.r) * s).ceil() as i64,
        );
        let (y0, y1) = (
            ((d.y - d.r) * s).floor() as i64,
            ((d.y + d.r) * s).ceil() as i64,
        );
        let mut any = false;
        for py in y0..=y1 {
            for px in x0..=x1 {
                let (cx, cy) = ((px as f64 + 0.5) / s, (py as f64 + 0.5) / s);
                if (cx - d.x).powi(2) + (cy - d.y).powi(2) <= d.r * d.r {
                    any = true;
                    let xw = px.rem_euclid(pw as i64) as u32;
                    if py >= 0 && (py as u32) < ph {
                        pic.put(xw, ph - 1 - py as u32, colour);
                    }
                }
            }
        }
        if !any {
            let px = ((d.x * s) as i64).rem_euclid(pw as i64) as u32;
            let py = (d.y * s) as u32;
            if py < ph {
                pic.put(px, ph - 1 - py, colour);
            }
        }
    }
    pic
}

/// A colour per fragment index: well spread hues, dark enough to show on white.
fn palette(k: u32) -> [u8; 3] {
    let h = (k as f64 * 0.618_033_988_749_895).fract();
    let (r, g, b) = hsv(h, 0.65, 0.85);
    [(r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8]
}

fn hsv(h: f64, s: f64, v: f64) -> (f64, f64, f64) {
    let i = (h * 6.0).floor();
    let f = h * 6.0 - i;
    let (p, q, t) = (v * (1.0 - s), v * (1.0 - f * s), v * (1.0 - (1.0 - f) * s));
    match i as i32 % 6 {
        0 => (v, t, p),
        1 => (q, v, p),
        2 => (p, v, t),
        3 => (p, q, v),
        4 => (t, p, v),
        _ => (v, p, q),
    }
}
