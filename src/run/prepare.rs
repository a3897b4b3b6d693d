//! The one step between a scene file and a run: parse and validate the scene
//! ([`Scene::load`], pure), apply `--set` overrides, then read what it names (a packing
//! file, an import, listed discs checked for overlaps) and admit it against the machine's
//! memory. `crumble run`, `crumble check`, sweeps and the tests all go through here, so
//! each accepts exactly what `run` accepts.

use crate::core::memory::{refuse_if_too_big, Estimate};
use crate::lattice::memory::estimate_lattice;
use crate::offlattice::model::memory::estimate_offlattice;
use crate::scene::{Scene, SceneError};
use std::path::Path;

/// A scene from `path` (the embedded default scene for `None`) with `overrides` applied,
/// read and admitted as `crumble run` would, with its memory estimate for `threads`.
pub fn prepare(
    path: Option<&Path>,
    overrides: &[String],
    threads: usize,
) -> Result<(Scene, Estimate), SceneError> {
    let mut s = match path {
        Some(p) => Scene::load(p)?,
        None => Scene::default_scene(),
    };
    // Every override first, then one validation (coupled fields change together).
    s.apply_overrides(overrides)?;
    if let Scene::OffLattice(o) = &mut s {
        if o.import_spec().is_some() && !overrides.is_empty() {
            // An imported packing is read again against the overridden scene (mesh,
            // width, the import itself), and a width from its box filled in.
            o.resolve_packing()?;
        }
    }
    let est = check_runnable(&s, threads)?;
    Ok((s, est))
}

/// Everything `crumble run` checks before it writes a file, in the order it does: the
/// scene's fields, the given discs (packing file or list, overlaps included), the memory.
/// `crumble check` calls the same, so it accepts exactly what `run` accepts.
pub fn check_runnable(scene: &Scene, threads: usize) -> Result<Estimate, SceneError> {
    scene.validate()?;
    let given = match scene {
        Scene::OffLattice(s) => s.given_discs()?,
        Scene::Lattice(_) => None,
    };
    check(scene, given.as_deref(), threads)
}

/// Refuse a scene whose estimate exceeds the machine's memory; `given`: the discs of an
/// off-lattice scene that gives them (read by [`OffLatticeScene::given_discs`]).
pub fn check(
    scene: &Scene,
    given: Option<&[(f64, f64, f64)]>,
    threads: usize,
) -> Result<Estimate, SceneError> {
    let est = match scene {
        Scene::OffLattice(s) => estimate_offlattice(s, given, threads),
        Scene::Lattice(s) => estimate_lattice(s, threads),
    };
    refuse_if_too_big(est)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_scene_fits_and_a_huge_width_does_not() {
        let s = Scene::default_scene();
        let est = check(&s, None, 2).expect("the default scene fits");
        assert!(est.bytes() > 1e6 && est.bytes() < 1e9, "{}", est.bytes());
        let Scene::OffLattice(mut o) = s else {
            panic!()
        };
        o.width = 1e300;
        let e = check(&Scene::OffLattice(o), None, 2)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("estimated") && e.contains("machine's memory"),
            "{e}"
        );
    }
}
