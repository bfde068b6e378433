//! The AO estimators every mode can run (glsl/include/ao.glsl, mirrored by the CPU
//! reference): the original sample's disk sampling, the horizon-based slice integral of
//! GTAO, and GTAO's slices with a visibility bitmask that knows thickness. Each AO pass is built once per estimator (a specialisation constant), so a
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
        /// GTAO's slices and steps, each slice's visibility a mask of 32 sectors (Therrien,
        /// Levesque and Gilet 2023): a sample occupies only the sectors between its front face
        /// and a thickness behind it, so a thin occluder hides what is behind it alone.
        Bitmask = "bitmask",
    }
}

impl Default for Estimator {
    /// The original sample's.
    fn default() -> Self {
        Estimator::Disk
    }
}
