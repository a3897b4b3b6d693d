//! Named tolerances of the geometry, in one leaf module so that every other module can use
//! them without depending on the settling rule (dependencies run one way:
//! tolerances → contact → deposit → settling → fragments/packing → cycles).

/// Two discs (or a disc and the floor) are in contact when their gap is below this.
/// Contact positions are computed in closed form to about 1e-12 at heights of 10^4 radii
/// (f64 resolution 2e-16 relative, a few operations); 1e-9 leaves three orders of magnitude
/// for rounding, yet is so small that two discs that were never brought into contact are
/// practically never this close by chance (gaps are O(1) random numbers).
pub const CONTACT_TOL: f64 = 1e-9;

/// The COM counts as between the outermost contacts up to this distance, so that a COM
/// that the geometry puts exactly above a contact (a single disc on the floor, a disc on
/// top of another) is not sent pivoting by rounding. Same reasoning as [`CONTACT_TOL`].
pub const STABILITY_TOL: f64 = 1e-9;

/// The smallest radius, in ulps of the container width: a disc's radius must exceed
/// `width * MIN_RADIUS_ULPS_OF_WIDTH * f64::EPSILON` ([`min_radius`]). Coordinates in a
/// container W wide are rounded to about W·ε; a contact on a disc of radius r is then
/// placed with a relative error of W·ε/r per operation, and the closed-form solvers chain
/// a few dozen operations per contact and thousands of contacts per fragment. 2^20 ulps
/// keeps that error below 10^-6 of the radius; far below it the geometry no longer
/// resolves the disc (a disc of radius 1e-300 in a container 60 wide passed the checks and
/// the fall then spun for minutes). At width 60 the floor is 1.4e-8 mean radii.
pub const MIN_RADIUS_ULPS_OF_WIDTH: f64 = (1u64 << 20) as f64;

/// The smallest radius a disc may have in a container `width` wide (mean radii): see
/// [`MIN_RADIUS_ULPS_OF_WIDTH`].
pub fn min_radius(width: f64) -> f64 {
    width * MIN_RADIUS_ULPS_OF_WIDTH * f64::EPSILON
}

/// The refusal of a radius at or below [`min_radius`], in words (the allowed range).
pub fn min_radius_allowed(width: f64) -> String {
    format!(
        "> {:e} (mean radii: 2^20 ulps of the container width {}; f64 coordinates in a container that wide cannot resolve a smaller disc)",
        min_radius(width),
        short(width)
    )
}

/// A length for a message: in exponent form when extreme (Display writes 1e-300 with 300
/// zeros), as written otherwise.
pub fn short(v: f64) -> String {
    if v != 0.0 && !(1e-4..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// Widths are whole multiples of the mesh to this relative tolerance: scene values are
/// decimal f64 literals, whose quotient is exact to a few ulps (1e-16), far below this.
pub const MESH_MULTIPLE_TOL: f64 = 1e-9;
