//! cycles
use crate::scene::Scene;
use std::path::Path;
pub fn run(
    _scene: &Scene,
    _overrides: &[String],
    _out: &Path,
    _quiet: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    todo!()
}
