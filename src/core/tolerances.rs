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

/// Widths are whole multiples of the mesh to this relative tolerance: scene values are
/// decimal f64 literals, whose quotient is exact to a few ulps (1e-16), far below this.
pub const MESH_MULTIPLE_TOL: f64 = 1e-9;
