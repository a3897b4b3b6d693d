//! The registry of settling methods: the scene's `settling` field to the method that
//! settles its fragments. A new method is one file beside this one plus one arm here.

use super::kinematic::Settler;
use super::SettlingMethod;

/// The settling method a scene asks for (`settling`).
pub fn method_for(scene: &crate::scene::OffLatticeScene) -> Box<dyn SettlingMethod> {
    match scene.settling {
        crate::scene::Settling::Kinematic => {
            Box::new(Settler::new(scene.max_pivot_steps).with_own_disc_pivot(scene.own_disc_pivot))
        }
        crate::scene::Settling::KinematicParry => Box::new(
            crate::offlattice::settle::kinematic_parry::KinematicParry::new(
                Settler::new(scene.max_pivot_steps).with_own_disc_pivot(scene.own_disc_pivot),
                false,
            ),
        ),
        crate::scene::Settling::KinematicParryNonlinearPivot => Box::new(
            crate::offlattice::settle::kinematic_parry::KinematicParry::new(
                Settler::new(scene.max_pivot_steps).with_own_disc_pivot(scene.own_disc_pivot),
                true,
            ),
        ),
        crate::scene::Settling::Rolling => Box::new(
            crate::offlattice::settle::rolling::Roller::new(scene.max_pivot_steps),
        ),
        crate::scene::Settling::QuasiStatic => Box::new(
            crate::offlattice::settle::quasi_static::QuasiStatic::new(scene.max_pivot_steps),
        ),
        #[cfg(feature = "dynamics")]
        crate::scene::Settling::Dynamics(ref p) => Box::new(
            crate::offlattice::settle::dynamics::Dynamics::new(p.clone()),
        ),
        #[cfg(not(feature = "dynamics"))]
        crate::scene::Settling::Dynamics(_) => {
            panic!("settling: Dynamics needs crumble built with `--features dynamics` (scene validation reports this)")
        }
    }
}
