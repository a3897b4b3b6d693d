//! The scene layer reads no file but the scene's: `Scene::load` and `apply_overrides`
//! parse and validate, and the packing a scene names is read and checked by the one
//! prepare step (`run::prepare::load_with`) that every command goes through.
//!
//! Pins: `Scene::load` and `apply_overrides` read the packing themselves (through the
//! model layer's `given_discs`), a call up the layers from the scene format.

use crumble::run::prepare::load_with;
use crumble::scene::Scene;

fn scene_naming(dir: &std::path::Path, file: &str) -> std::path::PathBuf {
    let p = dir.join("s.ron");
    let text = format!(
        "OffLattice(width: 20.0, mesh: 2.5, generations: 1, radius: Fixed(1.0), initial: File({file:?}))"
    );
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_missing_packing_is_found_by_the_prepare_step_not_by_the_scene_format() {
    let dir = tempfile::tempdir().unwrap();
    let p = scene_naming(dir.path(), "absent.csv");
    // The scene is well formed: the format has nothing to say about the file.
    let mut s = Scene::load(&p).expect("a scene naming an absent file parses");
    s.apply_overrides(&["generations=2".into()])
        .expect("overrides do not read the packing");
    // The prepare step reads it, and names it.
    let e = load_with(Some(&p), &[]).unwrap_err().to_string();
    assert!(e.contains("absent.csv"), "{e}");
}

#[test]
fn the_prepare_step_reads_and_checks_the_packing_after_the_overrides() {
    let dir = tempfile::tempdir().unwrap();
    // Two discs of radius 1 at x = 1 and x = 11.5: apart in a width of 20; in a periodic
    // width of 10 the second is at 1.5, half a radius from the first.
    std::fs::write(
        dir.path().join("p.csv"),
        "x,y,r\n1.0,1.0,1.0\n11.5,1.0,1.0\n",
    )
    .unwrap();
    let p = scene_naming(dir.path(), "p.csv");
    let Scene::OffLattice(s) = load_with(Some(&p), &[]).unwrap() else {
        panic!("off-lattice")
    };
    assert_eq!(s.width, 20.0);
    // The same file against the overridden width is checked again, and refused.
    let e = load_with(Some(&p), &["width=10".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("overlap"), "{e}");
}
