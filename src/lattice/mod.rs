//! The lattice model of the paper (issue 3). Placeholder until it is built.

use crate::scene::Scene;
use std::path::Path;

pub fn run(
    _scene: &Scene,
    _overrides: &[String],
    _out: &Path,
    _quiet: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    Err("the lattice model is not built yet".into())
}

pub fn bench(_quick: bool) -> String {
    "the lattice model is not built yet\n".into()
}
