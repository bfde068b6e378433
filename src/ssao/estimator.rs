//! The AO estimators every mode can run (glsl/include/ao.glsl, mirrored by the CPU
//! reference): the original sample's disk sampling, and the horizon-based slice integral
//! of GTAO. Each AO pass is built once per estimator (a specialisation constant), so a
//! frame picks its estimator as it picks its mode.

use crate::names::named_enum;

named_enum! {
    /// How a pixel's AO is estimated from its neighbours' depth.
    pub enum Estimator ("estimator") {
        /// 8 directions x 4 steps of disk sampling with bias and a quadratic falloff, as the
        /// original sample (the paper's) computes it.
        Disk = "disk",
        /// The horizon-based, cosine-weighted slice integral of Jimenez et al. 2016 (GTAO):
        /// 4 slices, both horizons searched in steps on each side.
        Gtao = "gtao",
    }
}

impl Default for Estimator {
    /// The original sample's.
    fn default() -> Self {
        Estimator::Disk
    }
}
