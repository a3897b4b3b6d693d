//! The registry of settling methods: one line per method — its name in the scene's
//! `settling` field, its default settings, and how it is built for a scene. A new method
//! is one file beside this one, one variant of `scene::Settling` (the scene format), and
//! one line in [`METHODS`]; `crumble compare` and the speed–accuracy chart take the list
//! from here.

use super::kinematic::Settler;
use super::SettlingMethod;
use crate::scene::{DynamicsParams, OffLatticeScene, Settling};

/// A settling method as the registry knows it.
pub struct Method {
    /// Its name: the variant of `settling` in a scene file.
    pub name: &'static str,
    /// The method with its default settings.
    pub default: Settling,
    /// The method for a scene whose `settling` is this variant (with its settings).
    pub build: fn(&OffLatticeScene) -> Box<dyn SettlingMethod>,
    /// When a run settles in lanes, each lane past the first keeps a replica of the deposit: the
    /// methods whose footprint is their searches (`footprint_is_its_searches`), which settle
    /// in the pipelined lanes. Known before the method is built, for the memory estimate.
    pub lane_replicas: bool,
}

/// Every settling method, the paper's rule first.
pub const METHODS: &[Method] = &[
    Method {
        name: "Kinematic",
        default: Settling::Kinematic,
        build: |s| Box::new(Settler::new(s.max_pivot_steps).with_own_disc_pivot(s.own_disc_pivot)),
        lane_replicas: true,
    },
    Method {
        name: "KinematicParry",
        default: Settling::KinematicParry,
        build: |s| Box::new(kinematic_parry(s, false)),
        lane_replicas: false,
    },
    Method {
        name: "KinematicParryNonlinearPivot",
        default: Settling::KinematicParryNonlinearPivot,
        build: |s| Box::new(kinematic_parry(s, true)),
        lane_replicas: false,
    },
    Method {
        name: "Rolling",
        default: Settling::Rolling,
        build: |s| Box::new(super::rolling::Roller::new(s.max_pivot_steps)),
        lane_replicas: true,
    },
    Method {
        name: "QuasiStatic",
        default: Settling::QuasiStatic,
        build: |s| Box::new(super::quasi_static::QuasiStatic::new(s.max_pivot_steps)),
        lane_replicas: true,
    },
    Method {
        name: "Dynamics",
        default: Settling::Dynamics(DynamicsParams::DEFAULT),
        build: dynamics,
        lane_replicas: false,
    },
];

fn kinematic_parry(s: &OffLatticeScene, nonlinear: bool) -> super::kinematic_parry::KinematicParry {
    super::kinematic_parry::KinematicParry::new(
        Settler::new(s.max_pivot_steps).with_own_disc_pivot(s.own_disc_pivot),
        nonlinear,
    )
}

#[cfg(feature = "dynamics")]
fn dynamics(s: &OffLatticeScene) -> Box<dyn SettlingMethod> {
    match &s.settling {
        Settling::Dynamics(p) => Box::new(super::dynamics::Dynamics::new(p.clone())),
        _ => unreachable!("the registry builds Dynamics for a Dynamics scene only"),
    }
}

#[cfg(not(feature = "dynamics"))]
fn dynamics(_: &OffLatticeScene) -> Box<dyn SettlingMethod> {
    panic!("settling: Dynamics needs crumble built with `--features dynamics` (scene validation reports this)")
}

/// The registry's entry of a scene's `settling` (its variant; the settings may differ).
pub fn method(settling: &Settling) -> &'static Method {
    METHODS
        .iter()
        .find(|m| std::mem::discriminant(&m.default) == std::mem::discriminant(settling))
        .expect("every variant of Settling is in METHODS (tested)")
}

/// The settling method a scene asks for (`settling`).
pub fn method_for(scene: &OffLatticeScene) -> Box<dyn SettlingMethod> {
    (method(&scene.settling).build)(scene)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_variant_is_registered_once_under_its_scene_name() {
        for m in METHODS {
            // The name is the variant as a scene file writes it.
            let ron = ron::to_string(&m.default).unwrap();
            assert!(ron.starts_with(m.name), "{} written as {ron}", m.name);
            let same = METHODS
                .iter()
                .filter(|n| {
                    std::mem::discriminant(&n.default) == std::mem::discriminant(&m.default)
                })
                .count();
            assert_eq!(same, 1, "{} registered {same} times", m.name);
            assert_eq!(method(&m.default).name, m.name);
        }
    }

    /// Every variant of `Settling`: this match stops compiling when a variant is added,
    /// which is the reminder to add its line to [`METHODS`] (checked below).
    fn variant_name(s: &Settling) -> &'static str {
        match s {
            Settling::Kinematic => "Kinematic",
            Settling::KinematicParry => "KinematicParry",
            Settling::KinematicParryNonlinearPivot => "KinematicParryNonlinearPivot",
            Settling::Rolling => "Rolling",
            Settling::QuasiStatic => "QuasiStatic",
            Settling::Dynamics(_) => "Dynamics",
        }
    }

    #[test]
    fn a_methods_lane_replicas_are_those_its_built_method_keeps() {
        // Consistency of the registry with the methods themselves (the dynamics needs its
        // feature to be built; it settles in rounds on the shared deposit).
        let scene = match crate::scene::Scene::from_ron(
            "OffLattice(discs: 100, width: 20.0, mesh: 10.0, generations: 1)",
        ) {
            Ok(crate::scene::Scene::OffLattice(s)) => s,
            other => panic!("{other:?}"),
        };
        for m in METHODS.iter().filter(|m| m.name != "Dynamics") {
            let mut s = scene.clone();
            s.settling = m.default.clone();
            assert_eq!(
                (m.build)(&s).footprint_is_its_searches(),
                m.lane_replicas,
                "{}",
                m.name
            );
        }
        assert!(!method(&Settling::Dynamics(DynamicsParams::DEFAULT)).lane_replicas);
    }

    #[test]
    fn every_variant_of_the_scene_format_is_registered() {
        assert_eq!(
            METHODS.len(),
            6,
            "a variant of Settling without a registry line?"
        );
        for m in METHODS {
            assert_eq!(variant_name(&m.default), m.name);
        }
    }
}
