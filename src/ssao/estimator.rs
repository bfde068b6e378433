//! The AO estimators every mode can run (glsl/include/ao.glsl, mirrored by the CPU
//! reference): the original sample's disk sampling, and the horizon-based slice integral
//! of GTAO. Each AO pass is built once per estimator (a specialisation constant), so a
//! frame picks its estimator as it picks its mode.

use super::interface::{ESTIMATOR_CONSTANT_ID, ESTIMATOR_DISK, ESTIMATOR_GTAO};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Estimator {
    /// 8 directions x 4 steps of disk sampling with bias and a quadratic falloff, as the
    /// original sample (the paper's) computes it.
    #[default]
    Disk,
    /// The horizon-based, cosine-weighted slice integral of Jimenez et al. 2016 (GTAO):
    /// 4 slices, both horizons searched in 4 steps each.
    Gtao,
}

impl Estimator {
    pub const ALL: [Estimator; 2] = [Estimator::Disk, Estimator::Gtao];

    /// As `--estimator` spells it.
    pub fn name(self) -> &'static str {
        match self {
            Estimator::Disk => "disk",
            Estimator::Gtao => "gtao",
        }
    }

    /// The specialisation constant that builds an AO pass for it.
    pub fn constant(self) -> (u32, u32) {
        let value = match self {
            Estimator::Disk => ESTIMATOR_DISK,
            Estimator::Gtao => ESTIMATOR_GTAO,
        };
        (ESTIMATOR_CONSTANT_ID, value as u32)
    }
}
