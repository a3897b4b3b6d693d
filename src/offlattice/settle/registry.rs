//! The registry of settling methods: one line per method — its name in the scene's
//! `settling` field, its settings (none, or the parameter type its file defines), how it is
//! built for a scene, and whether its lanes keep a replica of the deposit. A new method is
//! one file beside this one (the method, and its parameters with their defaults and
//! validation, implementing [`crate::scene::MethodSettings`]) and one line in the
//! `methods!` list below, which puts it in [`METHODS`] and in the scene format; `crumble
//! compare` and the speed–accuracy chart take the list from here. (Rust also needs the
//! file's `mod` line in `settle/mod.rs`.)

use super::kinematic::Settler;
use super::SettlingMethod;
use crate::scene::{OffLatticeScene, SettingsEntry, Settling};

/// A settling method as the registry knows it.
pub struct Method {
    /// Its name: the variant of `settling` in a scene file.
    pub name: &'static str,
    /// The method for a scene whose `settling` names it (with its settings).
    pub build: fn(&OffLatticeScene) -> Box<dyn SettlingMethod>,
    /// When a run settles in lanes, each lane past the first keeps a replica of the deposit: the
    /// methods whose footprint is their searches (`footprint_is_its_searches`), which settle
    /// in the pipelined lanes. Known before the method is built, for the memory estimate.
    pub lane_replicas: bool,
}

impl Method {
    /// The method at its default settings, as a scene's `settling`.
    pub fn default_settling(&self) -> Settling {
        Settling::named(self.name).expect("every method of METHODS is in the scene format (tested)")
    }
}

/// The scene format's entry of a method: a bare name, or a name with parameters of the
/// type in parentheses.
macro_rules! settings_entry {
    ($name:literal, unit) => {
        SettingsEntry::unit($name)
    };
    ($name:literal, ($params:ty)) => {
        SettingsEntry::with_params::<$params>($name)
    };
}

/// One line per method: `name, settings (unit, or the parameter type in parentheses),
/// build, lane replicas`.
macro_rules! methods {
    ($( $name:literal, $settings:tt, $build:expr, $replicas:expr; )*) => {
        /// Every settling method, the paper's rule first.
        pub const METHODS: &[Method] = &[
            $( Method { name: $name, build: $build, lane_replicas: $replicas }, )*
        ];
        $( inventory::submit! { settings_entry!($name, $settings) } )*
    };
}

#[rustfmt::skip]
methods! {
    "Kinematic", unit, |s| Box::new(Settler::new(s.max_pivot_steps).with_own_disc_pivot(s.own_disc_pivot)), true;
    "KinematicParry", unit, |s| Box::new(kinematic_parry(s, false)), false;
    "KinematicParryNonlinearPivot", unit, |s| Box::new(kinematic_parry(s, true)), false;
    "Rolling", unit, |s| Box::new(super::rolling::Roller::new(s.max_pivot_steps)), true;
    "QuasiStatic", unit, |s| Box::new(super::quasi_static::QuasiStatic::new(s.max_pivot_steps)), true;
    "Dynamics", (super::dynamics::DynamicsParams), dynamics, false;
}

fn kinematic_parry(s: &OffLatticeScene, nonlinear: bool) -> super::kinematic_parry::KinematicParry {
    super::kinematic_parry::KinematicParry::new(
        Settler::new(s.max_pivot_steps).with_own_disc_pivot(s.own_disc_pivot),
        nonlinear,
    )
}

#[cfg(feature = "dynamics")]
fn dynamics(s: &OffLatticeScene) -> Box<dyn SettlingMethod> {
    let p = s
        .settling
        .get::<super::dynamics::DynamicsParams>()
        .expect("the registry builds Dynamics for a Dynamics scene only");
    Box::new(super::dynamics::Dynamics::new(p.clone()))
}

#[cfg(not(feature = "dynamics"))]
fn dynamics(_: &OffLatticeScene) -> Box<dyn SettlingMethod> {
    panic!("settling: Dynamics needs crumble built with `--features dynamics` (scene validation reports this)")
}

/// The registry's entry of a scene's `settling` (its method; the settings may differ).
pub fn method(settling: &Settling) -> &'static Method {
    METHODS
        .iter()
        .find(|m| m.name == settling.name())
        .expect("every method of the scene format is in METHODS (tested)")
}

/// The settling method a scene asks for (`settling`).
pub fn method_for(scene: &OffLatticeScene) -> Box<dyn SettlingMethod> {
    (method(&scene.settling).build)(scene)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_method_is_registered_once_under_its_scene_name() {
        for m in METHODS {
            // The name is the variant as a scene file writes it, and reads back.
            let written = ron::to_string(&m.default_settling()).unwrap();
            assert!(
                written.starts_with(m.name),
                "{} written as {written}",
                m.name
            );
            let read: Settling = ron::from_str(&written).unwrap();
            assert_eq!(read, m.default_settling(), "{written}");
            let same = METHODS.iter().filter(|n| n.name == m.name).count();
            assert_eq!(same, 1, "{} registered {same} times", m.name);
            assert_eq!(method(&m.default_settling()).name, m.name);
        }
    }

    #[test]
    fn the_scene_format_knows_exactly_the_registered_methods() {
        let mut registered: Vec<&str> = METHODS.iter().map(|m| m.name).collect();
        let mut known = crate::scene::method_names().to_vec();
        registered.sort_unstable();
        known.sort_unstable();
        assert_eq!(known, registered);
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
            s.settling = m.default_settling();
            assert_eq!(
                (m.build)(&s).footprint_is_its_searches(),
                m.lane_replicas,
                "{}",
                m.name
            );
        }
        let dynamics = Settling::new(crate::offlattice::settle::dynamics::DynamicsParams::DEFAULT);
        assert!(!method(&dynamics).lane_replicas);
    }
}
