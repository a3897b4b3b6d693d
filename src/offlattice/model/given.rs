//! The discs a scene gives instead of a sedimentation: listed in the scene, read from a
//! `File`, or an `Import` of another program's packing brought into the scene's frame;
//! each read and checked (inside the container, above the floor, sizes against the mesh
//! and width, overlaps), its memory admitted before the checks allocate.

use crate::core::memory::refuse_if_too_big;
use crate::offlattice::model::memory::estimate_offlattice;
use crate::scene::{
    check_listed_discs, check_mean_radius, InitialPacking, OffLatticeScene, SceneError,
};

/// The last packing [`OffLatticeScene::imported_packing`] accepted: the scene it was read
/// for (its `Debug` form: every field, f64 exactly) with the [`fingerprint`] of the file's
/// text, and the result. A hit needs both equal, so a file changed on disk is parsed anew;
/// only accepted packings are kept (an error is recomputed, and says the same).
type LastLoaded = (
    (String, (u64, u64, usize)),
    crate::offlattice::model::import_frame::Loaded,
);
static LAST_LOADED: std::sync::Mutex<Option<LastLoaded>> = std::sync::Mutex::new(None);

/// Two 64-bit SipHashes under different fixed keys and the length of a text: an
/// accidental match of all three is far below any other failure rate, and the cache need
/// not keep a copy of a file of up to a quarter of the memory.
fn fingerprint(text: &str) -> (u64, u64, usize) {
    use std::hash::{Hash, Hasher};
    let sip = |k0: u64, k1: u64| {
        #[allow(deprecated)]
        let mut h = std::hash::SipHasher::new_with_keys(k0, k1);
        text.hash(&mut h);
        h.finish()
    };
    (
        sip(0x6372_756d_626c_6521, 0x7061_636b_696e_6773),
        sip(0x9e37_79b9_7f4a_7c15, 0xbf58_476d_1ce4_e5b9),
        text.len(),
    )
}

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
        refuse_if_too_big(estimate_offlattice(self, Some(&discs), 1, 0))?;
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
            refuse_if_too_big(estimate_offlattice(&sized, Some(discs), 1, 0)).map(|_| ())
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
        let text = spec.text()?;
        // The same scene and the same bytes give the same packing: a run asks for it from
        // its load, its overrides, its checks and its start, and at 10^6 discs each parse
        // and check costs about a second.
        let key = (format!("{self:?}"), fingerprint(&text));
        if let Some(hit) = LAST_LOADED
            .lock()
            .ok()
            .and_then(|c| c.as_ref().filter(|c| c.0 == key).map(|c| c.1.clone()))
        {
            return Ok(Some(hit));
        }
        let loaded = crate::offlattice::model::import_frame::apply(
            &spec,
            spec.parse_admitting(&text, &admit)?,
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
        if let Ok(mut c) = LAST_LOADED.lock() {
            *c = Some((key, loaded.clone()));
        }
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

#[cfg(test)]
mod tests {
    use crate::scene::Scene;

    fn scene(path: &std::path::Path) -> crate::scene::OffLatticeScene {
        let text = format!(
            "OffLattice(width: 20.0, mesh: 10.0, generations: 1, radius: Fixed(1.0), initial: File({:?}))",
            path.display().to_string()
        );
        match Scene::from_ron(&text).unwrap() {
            Scene::OffLattice(s) => s,
            _ => unreachable!(),
        }
    }

    #[test]
    fn a_packing_file_rewritten_between_two_reads_is_read_anew() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("p.csv");
        let s = scene(&p);
        std::fs::write(&p, "x,y,r\n5,1,1\n").unwrap();
        let first = s.given_discs().unwrap().unwrap();
        assert_eq!(first, vec![(5.0, 1.0, 1.0)]);
        // The same again: the same packing (whether parsed or remembered).
        assert_eq!(s.given_discs().unwrap().unwrap(), first);
        // Same length, other bytes, same scene: the new content, never the remembered one.
        std::fs::write(&p, "x,y,r\n7,1,1\n").unwrap();
        assert_eq!(s.given_discs().unwrap().unwrap(), vec![(7.0, 1.0, 1.0)]);
        // A file that became invalid is refused, not answered from memory.
        std::fs::write(&p, "x,y,r\n7,1,q\n").unwrap();
        assert!(s.given_discs().is_err());
    }
}
