//! What a run writes besides its tables: snapshots, pictures, checkpoints, VTK.

use super::*;

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputOptions {
    /// Generations to snapshot, besides generation 0 and the last, which always are.
    #[serde(default)]
    pub snapshots: Vec<u32>,
    /// Also snapshot every this many generations (0: none).
    #[serde(default)]
    pub snapshot_every: u32,
    /// Write a PNG picture of each snapshot.
    #[serde(default = "yes")]
    pub pictures: bool,
    /// Write a checkpoint (`checkpoint.bin`, for `crumble run --resume`) every this many
    /// generations; left out: after the first generation that ends at least 60 s after the
    /// last checkpoint. A checkpoint is also written on SIGINT/SIGTERM.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint_every: Option<u32>,
    /// Also write each snapshot as VTK PolyData for ParaView (`packing_NNNN.vtp`,
    /// `lattice_NNNN.vtp`; `run/vtk.rs`).
    #[serde(default, skip_serializing_if = "is_false")]
    pub vtk: bool,
}

pub(super) fn is_false(b: &bool) -> bool {
    !*b
}

pub(super) fn yes() -> bool {
    true
}

impl Default for OutputOptions {
    fn default() -> Self {
        OutputOptions {
            snapshots: Vec::new(),
            snapshot_every: 0,
            pictures: true,
            checkpoint_every: None,
            vtk: false,
        }
    }
}

impl OutputOptions {
    /// Is generation `g` of a run of `last` generations snapshotted?
    pub fn is_snapshot(&self, g: u32, last: u32) -> bool {
        g == 0
            || g == last
            || self.snapshots.contains(&g)
            || (self.snapshot_every > 0 && g.is_multiple_of(self.snapshot_every))
    }

    pub(super) fn validate(&self, generations: u32) -> Result<(), SceneError> {
        if self.checkpoint_every == Some(0) {
            return Err(SceneError::field(
                "output.checkpoint_every",
                0,
                ">= 1 (leave it out for a checkpoint every 60 s)",
            ));
        }
        for &g in &self.snapshots {
            if g > generations {
                return Err(SceneError::field(
                    "output.snapshots",
                    g,
                    format!("0 ..= generations ({generations}); to change both, give them together, e.g. --set generations={generations} --set 'output.snapshots=[..]'"),
                ));
            }
        }
        Ok(())
    }
}
