//! The one step between a scene file and a run: parse and validate the scene
//! ([`Scene::load`], pure: it reads no file but the scene's), apply `--set` overrides
//! ([`Scene::apply_overrides`], pure), then read what it names (a packing
//! file, an import, listed discs checked for overlaps) and admit it against the machine's
//! memory, and the disk its run writes against the free space of the run directory's
//! filesystem. `crumble run`, `crumble check`, sweeps and the tests all go through here,
//! so each accepts exactly what `run` accepts.

use crate::core::disk::{refuse_if_disk_too_small, DiskEstimate, FreeSpace};
use crate::core::memory::{refuse_if_too_big, Estimate};
use crate::lattice::memory::{disk_lattice, estimate_lattice};
use crate::offlattice::model::memory::{disk_offlattice, estimate_offlattice};
use crate::scene::{Scene, SceneError};
use std::path::Path;

/// A scene from `path` (the embedded default scene for `None`) with `overrides` applied,
/// read and admitted as `crumble run` would, with its memory estimate for `threads`.
pub fn prepare(
    path: Option<&Path>,
    overrides: &[String],
    threads: usize,
) -> Result<(Scene, Estimate), SceneError> {
    let s = load_with(path, overrides)?;
    let est = check_runnable(&s, threads)?;
    Ok((s, est))
}

/// The scene of `path` (the embedded default for `None`) with `overrides` applied, and
/// the packing it names read and checked ([`read_given`]).
pub fn load_with(path: Option<&Path>, overrides: &[String]) -> Result<Scene, SceneError> {
    let mut s = match path {
        Some(p) => Scene::load(p)?,
        None => Scene::default_scene(),
    };
    // Every override first, then one validation (coupled fields change together).
    s.apply_overrides(overrides)?;
    read_given(&mut s)?;
    Ok(s)
}

/// The discs an off-lattice scene gives, read and checked against the scene as it is
/// (after its overrides: mesh, width, the import itself): a `File` or `Import` packing
/// read once (its width filled in when it comes from the file's box), listed discs
/// checked. Nothing for a sedimentation or a lattice scene.
pub fn read_given(s: &mut Scene) -> Result<(), SceneError> {
    if let Scene::OffLattice(o) = s {
        o.resolve_packing()?;
        o.given_discs()?;
    }
    Ok(())
}

/// [`prepare`], and the disk the run into `out` writes admitted against the free space of
/// `out`'s filesystem, so that a run that would fill the disk is refused before it starts.
pub fn prepare_into(
    path: Option<&Path>,
    overrides: &[String],
    threads: usize,
    out: &Path,
) -> Result<(Scene, Estimate, (DiskEstimate, FreeSpace)), SceneError> {
    let s = load_with(path, overrides)?;
    let (est, disk) = check_runnable_into(&s, threads, out)?;
    Ok((s, est, disk))
}

/// [`check_runnable`], then the disk the run into `out` writes against the free space of
/// its filesystem.
pub fn check_runnable_into(
    scene: &Scene,
    threads: usize,
    out: &Path,
) -> Result<(Estimate, (DiskEstimate, FreeSpace)), SceneError> {
    scene.validate()?;
    let given = match scene {
        Scene::OffLattice(s) => s.given_discs()?,
        Scene::Lattice(_) => None,
    };
    let est = check(scene, given.as_deref(), threads)?;
    let disk = refuse_if_disk_too_small(disk_estimate(scene, given.as_deref()), out)?;
    Ok((est, disk))
}

/// The disk a run of `scene` writes (an upper bound); `given`: its given discs.
pub fn disk_estimate(scene: &Scene, given: Option<&[(f64, f64, f64)]>) -> DiskEstimate {
    let scene_bytes = scene.to_ron().len() as f64 + 1.0;
    match scene {
        Scene::OffLattice(s) => disk_offlattice(
            s,
            given,
            crate::run::observables::offlattice::COLUMNS.len(),
            scene_bytes,
        ),
        Scene::Lattice(s) => disk_lattice(
            s,
            crate::run::observables::lattice::COLUMNS.len(),
            scene_bytes,
        ),
    }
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
/// off-lattice scene that gives them (read by [`OffLatticeScene::given_discs`](crate::scene::OffLatticeScene::given_discs)).
pub fn check(
    scene: &Scene,
    given: Option<&[(f64, f64, f64)]>,
    threads: usize,
) -> Result<Estimate, SceneError> {
    let est = match scene {
        Scene::OffLattice(s) => {
            let lanes = crate::offlattice::cycles::SPECULATIVE_LANES
                .load(std::sync::atomic::Ordering::Relaxed)
                && crate::offlattice::settle::registry::method(&s.settling).lane_replicas;
            let replicas = if lanes { threads.saturating_sub(1) } else { 0 };
            estimate_offlattice(s, given, threads, replicas)
        }
        Scene::Lattice(s) => estimate_lattice(s, threads),
    };
    let est = refuse_if_too_big(est)?;
    if let Scene::OffLattice(s) = scene {
        s.check_radius_floor()?;
    }
    Ok(est)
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
