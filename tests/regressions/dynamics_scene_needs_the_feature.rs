//! A scene asking for `settling: Dynamics(..)` from a crumble built without the `dynamics`
//! feature fails before anything runs, with an error naming the field and the way out
//! (`--features dynamics`); built with it, the scene loads with every parameter, and the
//! resolved scene (as written to a run directory) loads again.

use crumble::scene::{Scene, Settling};

use crumble::offlattice::settle::dynamics::DynamicsParams;

const TEXT: &str = "OffLattice(discs: 100, width: 40.0, mesh: 10.0, generations: 1, \
    settling: Dynamics(dt: 0.005, solver_iterations: 6, friction: 0.3, restitution: 0.1, ccd: false, \
    sleep_linear: 0.04, sleep_angular: 0.4, time_until_sleep: 0.6, max_steps: 5000, contact_tol: 0.01, \
    contact_frequency: 120.0))";

#[test]
fn dynamics_scene_loads_only_with_the_feature() {
    let r = Scene::from_ron(TEXT);
    if cfg!(feature = "dynamics") {
        let s = r.expect("loads with the feature");
        let Scene::OffLattice(o) = &s else { panic!() };
        assert_eq!(
            o.settling,
            Settling::new(DynamicsParams {
                dt: 0.005,
                solver_iterations: 6,
                friction: 0.3,
                restitution: 0.1,
                ccd: false,
                sleep_linear: 0.04,
                sleep_angular: 0.4,
                time_until_sleep: 0.6,
                max_steps: 5000,
                contact_tol: 0.01,
                contact_frequency: 120.0,
                parallel: false,
                contact_recycling: false,
                // Left out of the text: rapier's defaults.
                pgs_iterations: 1,
                contact_damping: 10.0,
                prediction_distance: 0.02,
                sleep_speed: crumble::offlattice::settle::dynamics::SleepSpeed::CentreOfMass,
                batch: 0,
            })
        );
        assert_eq!(Scene::from_ron(&s.to_ron()).unwrap(), s);
        // Defaults for every parameter left out.
        let d = Scene::from_ron(
            "OffLattice(discs: 10, width: 40.0, mesh: 10.0, generations: 1, settling: Dynamics())",
        )
        .unwrap();
        let Scene::OffLattice(o) = d else { panic!() };
        assert_eq!(o.settling, Settling::new(DynamicsParams::DEFAULT));
    } else {
        let e = r.expect_err("refused without the feature").to_string();
        assert!(e.contains("settling"), "{e}");
        assert!(e.contains("--features dynamics"), "{e}");
    }
}

#[test]
fn compare_and_speed_accuracy_need_the_feature() {
    if !cfg!(feature = "dynamics") {
        let e =
            crumble::studies::speed_accuracy::run(std::path::Path::new("/nonexistent"), true, true)
                .expect_err("refused");
        assert!(e.contains("--features dynamics"), "{e}");
    }
}

#[test]
fn the_shipped_dynamics_scene_needs_the_feature_too() {
    // `scenes/dynamics_small.ron`, the README's dynamics command: refused by name without
    // the feature, loaded with it.
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/dynamics_small.ron");
    let r = Scene::load(&path);
    if cfg!(feature = "dynamics") {
        let s = r.expect("loads with the feature");
        let Scene::OffLattice(o) = &s else { panic!() };
        assert_eq!(
            o.settling.get::<DynamicsParams>().map(|p| p.friction),
            Some(0.5)
        );
    } else {
        let e = r.expect_err("refused without the feature").to_string();
        assert!(
            e.contains("settling") && e.contains("--features dynamics"),
            "{e}"
        );
    }
}
