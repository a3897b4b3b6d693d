//! Where the fragmentation mesh is anchored in each cycle, for both models: fixed, or drawn
//! at random per cycle from its own seeded stream.

use super::*;

/// Where the fragmentation mesh is anchored: the cells of a cycle are
/// `[x + i·l, x + (i + 1)·l) × [y + (j − 1)·l, y + j·l)`, x wrapping round the periodic
/// side and the bottom row of cells starting at `y − l` (partial when y > 0, since
/// nothing lies below the floor). `T` is `f64` for the off-lattice model (mean radii),
/// `u32` for the lattice (sites).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub enum MeshOffset<T> {
    /// The same offset `(x, y)` in every cycle, each in `[0, l)`.
    Fixed(T, T),
    /// A new offset in each cycle, x and y independent and uniform in `[0, l)`, drawn from
    /// a stream of the seed of its own ([`crate::core::rng::Rng::mesh_offset`]), so that
    /// the release positions and angles are those of a run without it.
    Random,
}

impl Default for MeshOffset<f64> {
    fn default() -> Self {
        MeshOffset::Fixed(0.0, 0.0)
    }
}

/// The lattice's default is the random offset: with the mesh anchored at the origin in every
/// cycle, the dense start's aligned cuts leave compact pieces that the next aligned cut finds
/// again, and the lattice's relaxation time does not grow with l (z < 0 of the bulk density
/// at the paper's sizes); with a random offset h_n and the number of fragments relax with
/// n0 ∝ l^z, z ≈ 0.9–1 (the paper says n0 ∝ l), and the static exponents are those of the
/// fixed mesh (`results/paper_offset.md`). docs/settling-rule.md, "Where the mesh lies".
impl Default for MeshOffset<u32> {
    fn default() -> Self {
        MeshOffset::Random
    }
}

impl<T: Default + PartialEq> MeshOffset<T> {
    /// The mesh anchored at the origin in every cycle, the off-lattice default: left out of a
    /// written off-lattice scene, so that a scene without the field and one with it have the
    /// same text and checkpoint hash.
    pub fn is_origin(&self) -> bool {
        matches!(self, MeshOffset::Fixed(x, y) if *x == T::default() && *y == T::default())
    }
}

impl MeshOffset<f64> {
    /// The offset of the cut that builds generation `g` of a run of `seed`, mesh `l`.
    pub fn at(&self, seed: u64, g: u32, l: f64) -> (f64, f64) {
        match *self {
            MeshOffset::Fixed(x, y) => (x, y),
            MeshOffset::Random => {
                let mut rng = crate::core::rng::Rng::mesh_offset(seed, g);
                // u < 1, but u * l may round up to l: that is the offset 0 of the next cell.
                let mut draw = || {
                    let v = rng.uniform() * l;
                    if v < l {
                        v
                    } else {
                        0.0
                    }
                };
                let x = draw();
                (x, draw())
            }
        }
    }

    pub(super) fn validate(&self, l: f64) -> Result<(), SceneError> {
        if let MeshOffset::Fixed(x, y) = *self {
            for (name, v) in [("mesh_offset.x", x), ("mesh_offset.y", y)] {
                if !(v.is_finite() && v >= 0.0 && v < l) {
                    return Err(SceneError::field(
                        name,
                        v,
                        format!("0 <= offset < mesh ({l}), or mesh_offset: Random"),
                    ));
                }
            }
        }
        Ok(())
    }
}

impl MeshOffset<u32> {
    /// The offset of the cut that builds generation `g` of a run of `seed`, mesh `l`.
    pub fn at(&self, seed: u64, g: u32, l: u32) -> (u32, u32) {
        match *self {
            MeshOffset::Fixed(x, y) => (x, y),
            MeshOffset::Random => {
                let mut rng = crate::core::rng::Rng::mesh_offset(seed, g);
                let x = rng.below(l as u64) as u32;
                (x, rng.below(l as u64) as u32)
            }
        }
    }

    pub(super) fn validate(&self, l: u32) -> Result<(), SceneError> {
        if let MeshOffset::Fixed(x, y) = *self {
            for (name, v) in [("mesh_offset.x", x), ("mesh_offset.y", y)] {
                if v >= l {
                    return Err(SceneError::field(
                        name,
                        v,
                        format!("0 ..= mesh - 1 ({}), or mesh_offset: Random", l - 1),
                    ));
                }
            }
        }
        Ok(())
    }
}
