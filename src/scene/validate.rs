//! Validation of each model's scene: every field against its allowed range, with errors
//! that name the field, the value and the range.

use super::*;

impl OffLatticeScene {
    pub fn validate(&self) -> Result<(), SceneError> {
        match self.radius {
            RadiusDistribution::Fixed(r) => check_positive_finite("radius", r)?,
            RadiusDistribution::Uniform { min, max } => {
                check_positive_finite("radius.min", min)?;
                if !(max.is_finite() && max >= min) {
                    return Err(SceneError::field(
                        "radius.max",
                        max,
                        format!(">= radius.min ({min})"),
                    ));
                }
            }
            RadiusDistribution::Gaussian {
                mean,
                relative_sd,
                truncate_sd,
            } => {
                check_positive_finite("radius.mean", mean)?;
                if !(relative_sd.is_finite() && (0.0..0.5).contains(&relative_sd)) {
                    return Err(SceneError::field(
                        "radius.relative_sd",
                        relative_sd,
                        "0 <= relative_sd < 0.5",
                    ));
                }
                if !(truncate_sd.is_finite()
                    && truncate_sd > 0.0
                    && truncate_sd * relative_sd < 0.9)
                {
                    return Err(SceneError::field(
                        "radius.truncate_sd",
                        truncate_sd,
                        "> 0, with truncate_sd * relative_sd < 0.9 (radii stay positive)",
                    ));
                }
            }
        }
        check_mean_radius("radius", self.radius.mean())?;
        // A width taken from an imported file's box is filled in when the file is read.
        let width_from_file = matches!(&self.initial, InitialPacking::Import(i)
            if i.width == crate::io::import::WidthFrom::FromBox && self.width == 0.0);
        if !width_from_file {
            check_positive_finite("width", self.width)?;
        }
        check_positive_finite("mesh", self.mesh)?;
        // The largest radius: of the listed discs when the scene lists them; a packing
        // file's own radii are checked when it is read ([`OffLatticeScene::given_discs`]),
        // not against the scene's `radius` distribution.
        let rmax = match &self.initial {
            InitialPacking::Discs(list) if !list.is_empty() => {
                Some(list.iter().fold(0.0f64, |m, d| m.max(d.2)))
            }
            InitialPacking::File(_) | InitialPacking::Import(_) => None,
            _ => Some(self.radius.range().1),
        };
        if let Some(rmax) = rmax {
            self.check_sizes(rmax)?;
        }
        match &self.initial {
            InitialPacking::Sedimentation => match self.discs {
                None => {
                    return Err(SceneError::field(
                        "discs",
                        "(missing)",
                        format!("1 ..= {MAX_DISCS}; required for Sedimentation"),
                    ))
                }
                Some(n) if n == 0 || n > MAX_DISCS => {
                    return Err(SceneError::field("discs", n, format!("1 ..= {MAX_DISCS}")))
                }
                _ => {}
            },
            InitialPacking::Discs(list) => {
                check_listed_discs("initial", list, self.width)?;
                let mean = list.iter().map(|d| d.2).sum::<f64>() / list.len() as f64;
                check_mean_radius("initial (mean radius of the given discs)", mean)?;
                if let Some(n) = self.discs {
                    if n != list.len() {
                        return Err(SceneError::field(
                            "discs",
                            n,
                            format!("the number of discs listed in `initial` ({})", list.len()),
                        ));
                    }
                }
            }
            InitialPacking::File(_) => {}
            InitialPacking::Import(i) => i.validate()?,
        }
        self.mesh_offset.validate(self.mesh)?;
        if self.max_pivot_steps == 0 {
            return Err(SceneError::field("max_pivot_steps", 0, ">= 1"));
        }
        self.settling.settings().validate()?;
        self.output.validate(self.generations)
    }

    /// The smallest radius a sedimentation draws, against what f64 coordinates in a
    /// container this wide resolve ([`crate::core::tolerances::min_radius`]). Checked
    /// after the memory estimate: a container too wide for the memory is refused as such.
    pub fn check_radius_floor(&self) -> Result<(), SceneError> {
        if !matches!(self.initial, InitialPacking::Sedimentation) {
            return Ok(());
        }
        let rmin = self.radius.range().0;
        if rmin > crate::core::tolerances::min_radius(self.width) {
            return Ok(());
        }
        let field = match self.radius {
            RadiusDistribution::Fixed(_) => "radius",
            RadiusDistribution::Uniform { .. } => "radius.min",
            RadiusDistribution::Gaussian { .. } => {
                "radius (its smallest, mean * (1 - truncate_sd * relative_sd))"
            }
        };
        Err(SceneError::field(
            field,
            crate::core::tolerances::short(rmin),
            crate::core::tolerances::min_radius_allowed(self.width),
        ))
    }

    /// The import spec of a `File` or `Import` packing (None otherwise).
    pub fn import_spec(&self) -> Option<crate::io::import::Import> {
        match &self.initial {
            InitialPacking::File(p) => Some(crate::io::import::Import::legacy_file(p)),
            InitialPacking::Import(i) => Some(i.clone()),
            _ => None,
        }
    }

    pub(crate) fn check_disc_count(&self, len: usize) -> Result<(), SceneError> {
        if let Some(n) = self.discs {
            if n != len {
                return Err(SceneError::field(
                    "discs",
                    n,
                    format!("the number of discs in the packing ({len})"),
                ));
            }
        }
        Ok(())
    }

    /// The mesh and the width against the largest disc radius `rmax`.
    pub fn check_sizes(&self, rmax: f64) -> Result<(), SceneError> {
        if self.mesh < 2.0 * rmax {
            return Err(SceneError::field(
                "mesh",
                self.mesh,
                format!(">= one largest disc diameter ({})", 2.0 * rmax),
            ));
        }
        let cells = self.width / self.mesh;
        if (cells - cells.round()).abs() > MESH_MULTIPLE_TOL * cells.max(1.0) || cells.round() < 1.0
        {
            return Err(SceneError::field(
                "width",
                self.width,
                format!(
                    "a whole multiple of mesh ({}); width / mesh = {cells}",
                    self.mesh
                ),
            ));
        }
        // A fragment spans at most a mesh cell's diagonal plus a disc diameter; turned any
        // way it must not meet its own periodic image.
        let min_width = self.mesh * std::f64::consts::SQRT_2 + 4.0 * rmax;
        if self.width < min_width {
            return Err(SceneError::field(
                "width",
                self.width,
                format!(">= mesh * sqrt(2) + 2 largest diameters ({min_width:.3}), so that a fragment never meets its own periodic image"),
            ));
        }
        Ok(())
    }

    /// Smallest and largest radius in this scene (listed or file discs included).
    pub fn radius_range(&self, discs: &[(f64, f64, f64)]) -> (f64, f64) {
        if discs.is_empty() {
            return self.radius.range();
        }
        discs.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), d| {
            (lo.min(d.2), hi.max(d.2))
        })
    }
}

/// Check discs given by the user (scene list or packing file): finite, radius > 0,
/// centre at or above its radius (above the floor), x inside [0, width).
pub fn check_listed_discs(
    field: &str,
    discs: &[(f64, f64, f64)],
    width: f64,
) -> Result<(), SceneError> {
    if discs.is_empty() {
        return Err(SceneError::field(
            field,
            "[] (no discs)",
            "at least one disc",
        ));
    }
    for (i, &(x, y, r)) in discs.iter().enumerate() {
        let name = format!("{field}[{i}]");
        if !(r.is_finite() && r > 0.0) {
            return Err(SceneError::field(
                &format!("{name}.r"),
                r,
                "a finite radius > 0",
            ));
        }
        if r <= crate::core::tolerances::min_radius(width) {
            return Err(SceneError::field(
                &format!("{name}.r"),
                crate::core::tolerances::short(r),
                crate::core::tolerances::min_radius_allowed(width),
            ));
        }
        if !(x.is_finite() && (0.0..width).contains(&x)) {
            return Err(SceneError::field(
                &format!("{name}.x"),
                x,
                format!("0 <= x < width ({width})"),
            ));
        }
        // Contact tolerance: a disc resting on the floor has y = r up to rounding.
        if !(y.is_finite() && y >= r - crate::core::tolerances::CONTACT_TOL) {
            return Err(SceneError::field(
                &format!("{name}.y"),
                y,
                format!(">= its radius ({r}): above the floor"),
            ));
        }
    }
    Ok(())
}

impl LatticeScene {
    pub fn validate(&self) -> Result<(), SceneError> {
        if self.particles == 0 || self.particles > MAX_PARTICLES {
            return Err(SceneError::field(
                "particles",
                self.particles,
                format!("1 ..= {MAX_PARTICLES}"),
            ));
        }
        // The lattice model stores fragment sites as 16-bit offsets inside their cell.
        if self.mesh == 0 || self.mesh > u16::MAX as u32 {
            return Err(SceneError::field(
                "mesh",
                self.mesh,
                format!("1 ..= {}", u16::MAX),
            ));
        }
        if self.width == 0 || !self.width.is_multiple_of(self.mesh) {
            return Err(SceneError::field(
                "width",
                self.width,
                format!("a whole multiple of mesh ({}), >= mesh", self.mesh),
            ));
        }
        self.mesh_offset.validate(self.mesh)?;
        self.output.validate(self.generations)
    }
}
