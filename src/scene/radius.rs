//! The disc-size distributions of the off-lattice model and their sampling.

use super::*;

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub enum RadiusDistribution {
    /// Every disc has this radius (monodisperse).
    Fixed(f64),
    /// Uniform in [min, max].
    Uniform { min: f64, max: f64 },
    /// Gaussian of mean `mean` and standard deviation `relative_sd * mean`, truncated to
    /// `mean * (1 ± truncate_sd * relative_sd)` by redrawing.
    Gaussian {
        mean: f64,
        relative_sd: f64,
        #[serde(default = "default_truncate_sd")]
        truncate_sd: f64,
    },
}

pub(super) fn default_truncate_sd() -> f64 {
    2.0
}

impl Default for RadiusDistribution {
    fn default() -> Self {
        RadiusDistribution::Gaussian {
            mean: 1.0,
            relative_sd: 0.1,
            truncate_sd: default_truncate_sd(),
        }
    }
}

impl RadiusDistribution {
    /// Smallest and largest radius the distribution can produce.
    pub fn range(&self) -> (f64, f64) {
        match *self {
            RadiusDistribution::Fixed(r) => (r, r),
            RadiusDistribution::Uniform { min, max } => (min, max),
            RadiusDistribution::Gaussian {
                mean,
                relative_sd,
                truncate_sd,
            } => (
                mean * (1.0 - truncate_sd * relative_sd),
                mean * (1.0 + truncate_sd * relative_sd),
            ),
        }
    }

    /// Mean radius of the distribution (for the Gaussian, of its untruncated form: the
    /// truncation is symmetric).
    pub fn mean(&self) -> f64 {
        match *self {
            RadiusDistribution::Fixed(r) => r,
            RadiusDistribution::Uniform { min, max } => 0.5 * (min + max),
            RadiusDistribution::Gaussian { mean, .. } => mean,
        }
    }

    pub fn sample(&self, rng: &mut crate::core::rng::Rng) -> f64 {
        match *self {
            RadiusDistribution::Fixed(r) => r,
            RadiusDistribution::Uniform { min, max } => min + (max - min) * rng.uniform(),
            RadiusDistribution::Gaussian {
                mean,
                relative_sd,
                truncate_sd,
            } => loop {
                let z = rng.normal();
                if z.abs() <= truncate_sd {
                    return mean * (1.0 + relative_sd * z);
                }
            },
        }
    }
}
