//! The discs a scene gives instead of a sedimentation: listed in the scene, read from a
//! `File`, or an `Import` of another program's packing brought into the scene's frame;
//! each read and checked (inside the container, above the floor, sizes against the mesh
//! and width, overlaps), its memory admitted before the checks allocate.

use crate::core::memory::refuse_if_too_big;
use crate::offlattice::model::memory::estimate_offlattice;
use crate::scene::{
    check_listed_discs, check_mean_radius, InitialPacking, OffLatticeScene, SceneError,
};

impl OffLatticeScene {
    /// The discs the scene gives (a packing file or a list), read and checked (inside the
    /// container, above the floor, sizes against the mesh and width, no overlaps), or None
    /// for sedimentation.
    pub fn given_discs(&self) -> Result<Option<Vec<(f64, f64, f64)>>, SceneError> {
        let discs = match &self.initial {
            InitialPacking::Sedimentation => return Ok(None),
            InitialPacking::Discs(list) => list.clone(),
            InitialPacking::File(_) | InitialPacking::Import(_) => {
                return Ok(self.imported_packing()?.map(|l| l.discs))
            }
        };
        check_listed_discs("initial", &discs, self.width)?;
        let mean = discs.iter().map(|d| d.2).sum::<f64>() / discs.len() as f64;
        check_mean_radius("initial (mean radius of the given discs)", mean)?;
        let rmax = discs.iter().fold(0.0f64, |m, d| m.max(d.2));
        self.check_sizes(rmax)?;
        refuse_if_too_big(estimate_offlattice(self, Some(&discs), 1))?;
        crate::offlattice::model::overlaps::check_no_overlaps(&discs, self.width, rmax)?;
        self.check_disc_count(discs.len())?;
        Ok(Some(discs))
    }

    /// A `File` or `Import` packing read, brought into the scene's frame and checked
    /// (tolerated overlaps and floor contacts, sizes of its own radii against the mesh and
    /// width, the number of discs), with what was applied; None for other packings.
    pub fn imported_packing(
        &self,
    ) -> Result<Option<crate::offlattice::model::import_frame::Loaded>, SceneError> {
        let Some(spec) = self.import_spec() else {
            return Ok(None);
        };
        spec.validate()?;
        let guard = |discs: &[(f64, f64, f64)], width: f64| {
            let mean = discs.iter().map(|d| d.2).sum::<f64>() / discs.len() as f64;
            check_mean_radius("initial (mean radius of the given discs)", mean)?;
            let mut sized = self.clone();
            sized.width = width;
            refuse_if_too_big(estimate_offlattice(&sized, Some(discs), 1)).map(|_| ())
        };
        // A declared count (a dump's NUMBER OF ATOMS) against the memory its discs alone
        // need, before the reader allocates for them.
        let admit = |n: usize| {
            refuse_if_too_big(crate::offlattice::model::memory::estimate_declared_discs(n))
                .map(|_| ())
                .map_err(|e| match e {
                    SceneError::Resources(m) => SceneError::Resources(format!(
                        "{}: `ITEM: NUMBER OF ATOMS` declares {n} atoms: {m}",
                        spec.path.display()
                    )),
                    other => other,
                })
        };
        let loaded = crate::offlattice::model::import_frame::apply(
            &spec,
            spec.read_admitting(&admit)?,
            self.width,
            guard,
        )?;
        let rmax = loaded.discs.iter().fold(0.0f64, |m, d| m.max(d.2));
        let mut sized = self.clone();
        sized.width = loaded.width;
        sized.check_sizes(rmax).map_err(|e| match e {
            SceneError::Field {
                field,
                value,
                allowed,
            } if field == "width" && loaded.width != self.width => SceneError::Field {
                field: "width (from the file's box)".into(),
                value,
                allowed: {
                    let k = (loaded.width / self.mesh).round().max(1.0);
                    format!("{allowed}; choose a mesh that divides it, e.g. mesh: {} ({k} cells), or a scale that makes the box a round number", loaded.width / k)
                },
            },
            other => other,
        })?;
        self.check_disc_count(loaded.discs.len())?;
        Ok(Some(loaded))
    }

    /// Read a `File` or `Import` packing (as [`Self::imported_packing`]) and fill in the
    /// width when it comes from the file's box.
    pub fn resolve_packing(
        &mut self,
    ) -> Result<Option<crate::offlattice::model::import_frame::Loaded>, SceneError> {
        let loaded = self.imported_packing()?;
        if let Some(l) = &loaded {
            self.width = l.width;
        }
        Ok(loaded)
    }
}
