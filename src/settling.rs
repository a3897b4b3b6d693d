//! settling
/// placeholder
pub const CONTACT_TOL: f64 = 1e-9;
