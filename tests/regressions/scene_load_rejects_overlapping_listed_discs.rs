//! A scene whose `initial: Discs([...])` list has overlapping discs is rejected by what
//! `crumble check` runs, as every other bad listed disc is (below the floor, outside the
//! width), not only later when `crumble run` builds the packing
//! (`packing::check_no_overlaps`): every bad value gets an error that names the field, the
//! value and the allowed range. `Scene::from_ron` validates the fields alone, and the
//! overlap check of the listed discs is part of the one prepare step (`run::prepare`) that
//! `crumble check`, `crumble run` and the tests share.
//!
//! Pins: overlapping listed discs passed `crumble check` and were refused only by `crumble
//! run`.

use crumble::run::prepare::check_runnable;
use crumble::scene::Scene;

/// What `crumble check` runs on a scene text: parse, validate, read and admit.
fn check(text: &str) -> Result<Scene, crumble::scene::SceneError> {
    let s = Scene::from_ron(text)?;
    check_runnable(&s, 1)?;
    Ok(s)
}

#[test]
fn scene_with_overlapping_listed_discs_does_not_validate() {
    let text = "OffLattice(width: 20.0, mesh: 10.0, generations: 1, \
                initial: Discs([(1.0, 1.0, 1.0), (2.5, 1.0, 1.0)]))";
    let err = check(text).expect_err("discs 1.5 apart with radii 1 overlap by 0.5");
    let msg = err.to_string();
    assert!(
        msg.contains("initial[1]") && msg.contains("overlap"),
        "{msg}"
    );
}

#[test]
fn touching_listed_discs_still_validate() {
    // The counterpart: exactly touching discs (and the rounding of √3) are fine.
    let text = "OffLattice(width: 20.0, mesh: 10.0, generations: 1, radius: Fixed(1.0), \
                initial: Discs([(1.0, 1.0, 1.0), (3.0, 1.0, 1.0), (2.0, 2.7320508075688772, 1.0)]))";
    check(text).unwrap();
}
