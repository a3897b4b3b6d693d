//! The frame of an imported packing: lengths scaled to mean radii, the floor moved to
//! y = 0, x wrapped into [0, W); then its contacts checked against the declared
//! tolerances (overlaps up to `overlap_tolerance` accepted and recorded as inherited,
//! discs below the floor by up to it accepted as touching it).

use super::overlaps;
use crate::core::error::SceneError;
use crate::core::tolerances::CONTACT_TOL;
use crate::io::import::{BoxBounds, Floor, Import, Raw, Scale, WidthFrom};

/// A gap computed from printed numbers is off by at most 2√2 δ (the two centres) + 2 δ
/// (the two radii) ≈ 4.8 δ, δ the rounding of one number; 6 δ bounds it with a margin.
pub const ROUNDING_TO_GAP: f64 = 6.0;

/// An imported packing in crumble's frame, with what was applied to get there.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// `(x, y, r)` in mean radii, floor at y = 0, x in [0, width).
    pub discs: Vec<(f64, f64, f64)>,
    /// LAMMPS atom ids of the discs, when the file has them.
    pub ids: Option<Vec<i64>>,
    /// The container width (mean radii).
    pub width: f64,
    /// Lengths were multiplied by this.
    pub factor: f64,
    /// The floor, at this y in the file's units.
    pub floor_at: f64,
    /// x was measured from this x in the file's units (the box's lower x bound, or 0).
    pub x_origin: f64,
    /// Discs whose x was wrapped into [0, width).
    pub wrapped: usize,
    /// Discs below the floor by more than the contact tolerance (up to `overlap_tolerance`),
    /// accepted where they are as touching it: (index, depth).
    pub below_floor: Vec<(usize, f64)>,
    /// Pairs overlapping by more than the contact tolerance, as read: (i, j, overlap).
    /// They stay overlapping inside their fragments; the settling never adds any.
    pub inherited: Vec<(usize, usize, f64)>,
    pub overlap_tolerance: f64,
    pub bond_gap: f64,
    /// Rounding of a gap computed from the printed numbers (mean radii), an estimate.
    pub rounding: f64,
    /// The box, when the file has one.
    pub bounds: Option<BoxBounds>,
    /// What was read, in words.
    pub source: String,
    /// What was applied, in words, one line each.
    pub notes: Vec<String>,
}

impl Loaded {
    /// A disc's name in messages: `initial[i]`, with its atom id when the file has ids.
    pub fn name(&self, i: usize) -> String {
        name(self.ids.as_deref(), i)
    }
}

fn name(ids: Option<&[i64]>, i: usize) -> String {
    match ids {
        Some(ids) => format!("initial[{i}] (atom id {})", ids[i]),
        None => format!("initial[{i}]"),
    }
}

/// Bring `raw` into the scene's frame and check it; `scene_width` is the scene's `width`
/// (used unless the spec takes the width from the box). `guard` sees the discs in the
/// scene's frame and the width before the overlap search allocates its grid (the caller's
/// radius and memory checks: no input may make that search abort).
pub fn apply(
    spec: &Import,
    raw: Raw,
    scene_width: f64,
    guard: impl FnOnce(&[(f64, f64, f64)], f64) -> Result<(), SceneError>,
) -> Result<Loaded, SceneError> {
    check_finite(&raw)?;
    let n = raw.discs.len();
    let mut notes = vec![format!("read {n} discs: {}", raw.source)];
    notes.extend(raw.notes.iter().cloned());
    let mean_r = raw.discs.iter().map(|d| d.2).sum::<f64>() / n as f64;
    let factor = scale_factor(spec, mean_r, &mut notes);
    let floor_at = floor_of(spec, &raw, &mut notes)?;
    let x_origin = raw.bounds.map_or(0.0, |b| b.xlo);
    let width = width_of(spec, &raw, factor, scene_width, &mut notes)?;
    let tol = spec.overlap_tolerance;
    let frame = Frame {
        x_origin,
        floor_at,
        factor,
        width,
    };
    let (discs, wrapped, below_floor) = place(spec, &raw, &frame, &mut notes)?;
    guard(&discs, width)?;
    let inherited = inherited_overlaps(&discs, &raw, width, tol, &mut notes)?;
    let rounding = ROUNDING_TO_GAP * raw.precision.rounding() * factor;
    let bond_gap = spec.bond_gap;
    notes.push(format!(
        "bond_gap {bond_gap}: gaps below it are contacts (rounding of a printed gap: about {rounding:.1e}, {} significant digits)",
        raw.precision.digits
    ));
    if bond_gap < rounding {
        notes.push(format!("warning: bond_gap {bond_gap} is below the rounding of the printed numbers ({rounding:.1e}): contacts may be missed; see the gap histogram"));
    }
    Ok(Loaded {
        discs,
        ids: raw.ids,
        width,
        factor,
        floor_at,
        x_origin,
        wrapped,
        below_floor,
        inherited,
        overlap_tolerance: tol,
        bond_gap,
        rounding,
        bounds: raw.bounds,
        source: raw.source,
        notes,
    })
}

/// Every disc of the file with finite coordinates and a finite radius > 0.
fn check_finite(raw: &Raw) -> Result<(), SceneError> {
    for (i, &(x, y, r)) in raw.discs.iter().enumerate() {
        if !(x.is_finite() && y.is_finite()) {
            return Err(SceneError::field(
                &name(raw.ids.as_deref(), i),
                format!("({x}, {y}, {r})"),
                "finite coordinates",
            ));
        }
        if !(r.is_finite() && r > 0.0) {
            return Err(SceneError::field(
                &format!("{}.r", name(raw.ids.as_deref(), i)),
                r,
                "a finite radius > 0",
            ));
        }
    }
    Ok(())
}

/// The factor lengths are multiplied by.
fn scale_factor(spec: &Import, mean_r: f64, notes: &mut Vec<String>) -> f64 {
    match spec.scale {
        Scale::MeanRadius => {
            notes.push(format!(
                "scale MeanRadius: lengths divided by the mean radius {mean_r} (factor {})",
                1.0 / mean_r
            ));
            1.0 / mean_r
        }
        Scale::Factor(f) => {
            notes.push(format!(
                "scale Factor({f}): mean radius {} after scaling",
                mean_r * f
            ));
            f
        }
    }
}

/// The file's box, for a field that takes it `FromBox`.
fn need_box(raw: &Raw, what: &str) -> Result<crate::io::import::BoxBounds, SceneError> {
    raw.bounds.ok_or_else(|| {
        SceneError::field(
            what,
            "FromBox",
            "FromBox only for files with a box (ITEM: BOX BOUNDS)",
        )
    })
}

/// The floor's y in the file's units.
fn floor_of(spec: &Import, raw: &Raw, notes: &mut Vec<String>) -> Result<f64, SceneError> {
    Ok(match spec.floor {
        Floor::Lowest => {
            let y0 = raw
                .discs
                .iter()
                .map(|d| d.1 - d.2)
                .fold(f64::INFINITY, f64::min);
            notes.push(format!(
                "floor Lowest: at the packing's lowest point, y = {y0} (file units)"
            ));
            y0
        }
        Floor::Offset(y0) => {
            notes.push(format!("floor Offset: at y = {y0} (file units)"));
            y0
        }
        Floor::FromBox => {
            let b = need_box(raw, "initial.floor")?;
            notes.push(format!(
                "floor FromBox: at the box's lower y bound, y = {} (file units)",
                b.ylo
            ));
            b.ylo
        }
    })
}

/// The container width in mean radii, checked against the scene's and the file's box.
fn width_of(
    spec: &Import,
    raw: &Raw,
    factor: f64,
    scene_width: f64,
    notes: &mut Vec<String>,
) -> Result<f64, SceneError> {
    let width = match spec.width {
        WidthFrom::FromBox => {
            let b = need_box(raw, "initial.width")?;
            let w = (b.xhi - b.xlo) * factor;
            if scene_width != 0.0 && (w - scene_width).abs() > 1e-9 * w {
                return Err(SceneError::field(
                    "width",
                    scene_width,
                    format!(
                        "left out, or the width of the box ({w} mean radii), with `width: FromBox`"
                    ),
                ));
            }
            notes.push(format!(
                "width FromBox: the box is {} wide (file units), {w} mean radii",
                b.xhi - b.xlo
            ));
            w
        }
        WidthFrom::Scene => {
            if let Some(b) = raw.bounds {
                let w = (b.xhi - b.xlo) * factor;
                if b.x_periodic && (w - scene_width).abs() > 1e-9 * scene_width.max(w) {
                    return Err(SceneError::field(
                        "width",
                        scene_width,
                        format!("the width of the dump's periodic box ({w} mean radii): set `width` to it, or `width: FromBox` in the Import"),
                    ));
                }
            }
            scene_width
        }
    };
    if !(width.is_finite() && width > 0.0) {
        return Err(SceneError::field("width", width, "a finite number > 0"));
    }
    if let Some(b) = raw.bounds {
        if !b.x_periodic {
            notes.push("note: the box is not periodic in x; crumble's container is, so discs at x = 0 and x = W now touch across the boundary if close".into());
        }
    }
    Ok(width)
}

/// The frame a file's coordinates are brought into crumble's by.
struct Frame {
    x_origin: f64,
    floor_at: f64,
    factor: f64,
    width: f64,
}

/// The discs in crumble's frame (x wrapped into [0, width)), how many were wrapped, and
/// those below the floor by more than the contact tolerance (within `overlap_tolerance`).
#[allow(clippy::type_complexity)]
fn place(
    spec: &Import,
    raw: &Raw,
    frame: &Frame,
    notes: &mut Vec<String>,
) -> Result<(Vec<(f64, f64, f64)>, usize, Vec<(usize, f64)>), SceneError> {
    let Frame {
        x_origin,
        floor_at,
        factor,
        width,
    } = *frame;
    let n = raw.discs.len();
    let tol = spec.overlap_tolerance;
    let mut wrapped = 0;
    let mut below_floor = Vec::new();
    let mut discs = Vec::with_capacity(n);
    for (i, &(x, y, r)) in raw.discs.iter().enumerate() {
        let xs = (x - x_origin) * factor;
        let mut xw = xs.rem_euclid(width);
        if xw >= width {
            xw = 0.0;
        }
        if xw != xs {
            wrapped += 1;
        }
        let (y, r) = ((y - floor_at) * factor, r * factor);
        if r <= crate::core::tolerances::min_radius(width) {
            return Err(SceneError::field(
                &format!(
                    "{}.r (of {})",
                    name(raw.ids.as_deref(), i),
                    spec.path.display()
                ),
                crate::core::tolerances::short(r),
                crate::core::tolerances::min_radius_allowed(width),
            ));
        }
        let depth = r - y;
        if depth > tol {
            return Err(SceneError::field(
                &format!("{}.y", name(raw.ids.as_deref(), i)),
                y,
                format!(">= its radius ({r}) less overlap_tolerance ({tol}): it is {depth} below the floor (mean radii, after the frame)"),
            ));
        }
        if depth > CONTACT_TOL {
            below_floor.push((i, depth));
        }
        discs.push((xw, y, r));
    }
    if wrapped > 0 {
        notes.push(format!("{wrapped} discs wrapped into [0, {width})"));
    }
    if let Some(deepest) = below_floor.iter().map(|b| b.1).reduce(f64::max) {
        notes.push(format!(
            "{} discs below the floor by up to {deepest:.4} (overlap_tolerance {tol}): accepted where they are, as touching the floor",
            below_floor.len()
        ));
    }
    Ok((discs, wrapped, below_floor))
}

/// The overlapping pairs within `overlap_tolerance`, kept as contacts; a deeper overlap
/// is refused naming the disc.
fn inherited_overlaps(
    discs: &[(f64, f64, f64)],
    raw: &Raw,
    width: f64,
    tol: f64,
    notes: &mut Vec<String>,
) -> Result<Vec<(usize, usize, f64)>, SceneError> {
    let rmax = discs.iter().map(|d| d.2).fold(0.0, f64::max);
    let found = overlaps::search_overlaps(discs, width, rmax, CONTACT_TOL, tol.max(CONTACT_TOL));
    if let Some((i, j, ov)) = found.beyond {
        let (x, y, r) = discs[i];
        return Err(SceneError::field(
            &name(raw.ids.as_deref(), i),
            format!("({x}, {y}, {r})"),
            format!(
                "overlaps up to overlap_tolerance ({tol}); overlaps {} by {ov:e} (mean radii, after the frame)",
                name(raw.ids.as_deref(), j)
            ),
        ));
    }
    let inherited = found.pairs;
    if let Some(&(_, _, ov)) = inherited.iter().max_by(|a, b| a.2.total_cmp(&b.2)) {
        notes.push(format!(
            "{} overlapping pairs (up to {ov:.4}) accepted as contacts (overlap_tolerance {tol}); they stay inside their fragments",
            inherited.len()
        ));
    }
    Ok(inherited)
}
