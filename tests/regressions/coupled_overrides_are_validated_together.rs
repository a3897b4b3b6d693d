//! Every override is applied, then the scene is validated once (`Scene::apply_overrides`),
//! in any order, and a failure leaves the scene as it was.
//!
//! Pins: `--set` overrides were validated one at a time, so coupled fields could not be
//! changed together (width 20 / mesh 10 to width 45 / mesh 15 failed in either order;
//! `initial=Sedimentation` with `discs=50` worked in one order only), and a failed override
//! left the scene half-changed.

use crumble::scene::{InitialPacking, Scene};

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

fn scene(text: &str) -> Scene {
    Scene::from_ron(text).unwrap()
}

#[test]
fn width_and_mesh_change_together_in_either_order() {
    for order in [["width=45", "mesh=15"], ["mesh=15", "width=45"]] {
        let mut s = scene("OffLattice(discs: 100, width: 20.0, mesh: 10.0, generations: 2)");
        s.apply_overrides(&strings(&order))
            .unwrap_or_else(|e| panic!("{order:?}: {e}"));
        let Scene::OffLattice(o) = &s else { panic!() };
        assert_eq!((o.width, o.mesh), (45.0, 15.0));
    }
    // Each alone is invalid (45 is no multiple of 10; 20 none of 15): checked once, at the end.
    for one in ["width=45", "mesh=15"] {
        let mut s = scene("OffLattice(discs: 100, width: 20.0, mesh: 10.0, generations: 2)");
        let e = s.apply_overrides(&strings(&[one])).unwrap_err().to_string();
        assert!(e.contains("multiple of mesh"), "{one}: {e}");
    }
}

#[test]
fn initial_and_discs_change_together_in_either_order() {
    for order in [
        ["initial=Sedimentation", "discs=50"],
        ["discs=50", "initial=Sedimentation"],
    ] {
        let mut s = scene(
            "OffLattice(width: 20.0, mesh: 10.0, generations: 2, initial: Discs([(1.0, 1.0, 1.0)]))",
        );
        s.apply_overrides(&strings(&order))
            .unwrap_or_else(|e| panic!("{order:?}: {e}"));
        let Scene::OffLattice(o) = &s else { panic!() };
        assert_eq!(
            (o.discs, &o.initial),
            (Some(50), &InitialPacking::Sedimentation)
        );
    }
}

#[test]
fn generations_and_snapshots_of_the_paper_scene_change_together() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/paper_mesh20.ron");
    let mut s = Scene::load(&path).unwrap();
    // Alone, generations=3 is below the scene's snapshot 4: the error says how to fix it.
    let e = s
        .clone()
        .apply_overrides(&strings(&["generations=3"]))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("output.snapshots") && e.contains("together"),
        "{e}"
    );
    s.apply_overrides(&strings(&["generations=3", "output.snapshots=[1, 2]"]))
        .unwrap();
    assert_eq!(s.generations(), 3);
    assert_eq!(s.output().snapshots, vec![1, 2]);
}

#[test]
fn a_failed_override_list_leaves_the_scene_unchanged() {
    let before = scene("OffLattice(discs: 100, width: 20.0, mesh: 10.0, generations: 2)");
    for bad in [
        strings(&["discs=70", "width=45"]),         // invalid result
        strings(&["discs=70", "no_such_field=1"]),  // unknown key after a good one
        strings(&["generations=9", "seed=banana"]), // bad value after a good one
    ] {
        let mut s = before.clone();
        assert!(s.apply_overrides(&bad).is_err(), "{bad:?}");
        assert_eq!(s, before, "{bad:?} left the scene changed");
    }
}
