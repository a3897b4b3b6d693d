//! Pictures of an off-lattice packing (as Fig. 1 of the paper): discs to scale, each
//! fragment of the last cycle in its own colour, the fragmentation mesh in light grey
//! ([`MESH_GREY`]).

use crate::io::output::{fragment_colour as palette, Picture, MESH_GREY};
use crate::offlattice::model::deposit::Disc;
use crate::offlattice::model::fragments::Mesh;

/// Pixels per mean radius of the pictures: at most 2000 pixels across and 4000 high,
/// at most 8 (a disc 16 pixels wide), at least 0.25.
fn pixels_per_unit(width: f64, height: f64) -> f64 {
    (2000.0 / width).min(4000.0 / height).clamp(0.25, 8.0)
}

/// Picture of discs (x, y, r) coloured by `body`, the lines of `mesh` under them.
pub fn draw_packing(discs: &[Disc], body: &[u32], width: f64, mesh: Mesh) -> Picture {
    let Mesh {
        l: mesh,
        x0: ox,
        y0: oy,
    } = mesh;
    let top = discs.iter().map(|d| d.y + d.r).fold(mesh, f64::max);
    let s = pixels_per_unit(width, top * 1.02);
    let (pw, ph) = (
        (width * s).ceil() as u32,
        ((top * 1.02) * s).ceil().min(16000.0) as u32,
    );
    let mut pic = Picture::new(pw, ph, [255, 255, 255]);
    // Mesh lines a quarter of a mean radius wide (at least a pixel), under the discs.
    let line = ((s / 4.0).round() as u32).max(1);
    let ncells = (width / mesh).round() as u32;
    // With an x offset the line at x0 + W is the one at x0.
    let last = if ox > 0.0 { ncells - 1 } else { ncells };
    for c in 0..=last {
        let x = ((c as f64 * mesh + ox) * s) as u32;
        for dx in 0..line {
            for y in 0..ph {
                pic.put((x + dx).min(pw - 1), y, MESH_GREY);
            }
        }
    }
    let mut yl = oy;
    while yl < top * 1.02 {
        let y = ph.saturating_sub(1 + (yl * s) as u32);
        for dy in 0..line {
            for x in 0..pw {
                pic.put(x, y.saturating_sub(dy), MESH_GREY);
            }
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
