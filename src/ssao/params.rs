//! The technique's parameters, with each estimator's preset and the allowed ranges, shared
//! by the command line, the viewer, the GPU passes and the CPU reference.

use super::estimator::Estimator;
use crate::error::{Error, Result};

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AoParams {
    /// Which estimator computes the AO.
    pub estimator: Estimator,
    /// AO radius in metres.
    pub radius: f32,
    /// Scene units per metre (100 for a centimetre scene).
    pub units_per_metre: f32,
    /// The estimator's radius is the AO radius times this.
    pub radius_multiplier: f32,
    /// Disk: a sample counts only where it rises more than this (sine) above the tangent
    /// plane.
    pub bias: f32,
    /// GTAO: the share of the radius over which a sample's weight fades out, up to it.
    pub falloff_range: f32,
    /// GTAO: how much sooner a sample behind the centre fades than one beside it (0: as
    /// soon), against the horizons that thin occluders would otherwise cast.
    pub thin_occluder: f32,
    /// The exponent applied to the AO last.
    pub power: f32,
    /// The cross-bilateral blur after the AO passes.
    pub blur: bool,
    /// Cross-bilateral blur sharpness, per metre of depth difference.
    pub sharpness: f32,
    /// Per-pixel jitter from the 4x4 table; without, every pixel samples the same way.
    pub randomize: bool,
}

impl AoParams {
    /// `estimator` with its defaults. Disk: the original sample's (bias 0.2, power 2), which
    /// this project reproduces. GTAO: fitted to the ray-traced truth (`quality --tune`,
    /// docs/quality.md has the command and the views).
    pub fn preset(estimator: Estimator) -> AoParams {
        let sample = AoParams {
            estimator,
            radius: 2.0,
            units_per_metre: 1.0,
            radius_multiplier: 1.0,
            bias: 0.2,
            falloff_range: 0.6,
            thin_occluder: 0.0,
            power: 2.0,
            blur: true,
            sharpness: 8.0,
            randomize: true,
        };
        match estimator {
            Estimator::Disk => sample,
            // `quality --tune --estimators gtao --size 640x360 --spp 256` (the nine training
            // views of quality::tune::VIEWS); a second start (x1.5, 0.8, 0.3, 1.2) ended in the
            // same shallow valley at a slightly higher error (x1.265, 0.589, 0, 1.500).
            Estimator::Gtao => AoParams { radius_multiplier: 1.055, falloff_range: 0.372, thin_occluder: 0.0, power: 1.419, ..sample },
        }
    }

    /// These parameters for `estimator`: its preset's own (bias, falloff, power, ...), this
    /// set's radius, scale, blur and jitter.
    pub fn with_estimator(&self, estimator: Estimator) -> AoParams {
        AoParams {
            radius: self.radius,
            units_per_metre: self.units_per_metre,
            blur: self.blur,
            sharpness: self.sharpness,
            randomize: self.randomize,
            ..AoParams::preset(estimator)
        }
    }

    /// The radius the estimator uses, in scene units.
    pub fn effective_radius(&self) -> f32 {
        self.radius * self.units_per_metre * self.radius_multiplier
    }
}

impl Default for AoParams {
    /// The original sample's disk estimator and parameters.
    fn default() -> Self {
        AoParams::preset(Estimator::Disk)
    }
}

pub const RADIUS_RANGE: (f32, f32) = (0.01, 100.0);
pub const UNITS_PER_METRE_RANGE: (f32, f32) = (1e-4, 1e4);
pub const RADIUS_MULTIPLIER_RANGE: (f32, f32) = (0.1, 10.0);
pub const BIAS_RANGE: (f32, f32) = (0.0, 0.5);
pub const FALLOFF_RANGE_RANGE: (f32, f32) = (0.01, 1.0);
pub const THIN_OCCLUDER_RANGE: (f32, f32) = (0.0, 1.0);
pub const POWER_RANGE: (f32, f32) = (0.0, 4.0);
pub const SHARPNESS_RANGE: (f32, f32) = (0.0, 16.0);

fn check(name: &str, value: f32, (lo, hi): (f32, f32)) -> Result<()> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(Error::InvalidParameter(format!("--{name} {value} is out of range: allowed {lo} to {hi}")))
    }
}

impl AoParams {
    pub fn validate(&self) -> Result<()> {
        check("radius", self.radius, RADIUS_RANGE)?;
        check("units-per-metre", self.units_per_metre, UNITS_PER_METRE_RANGE)?;
        check("radius-multiplier", self.radius_multiplier, RADIUS_MULTIPLIER_RANGE)?;
        check("bias", self.bias, BIAS_RANGE)?;
        check("falloff-range", self.falloff_range, FALLOFF_RANGE_RANGE)?;
        check("thin-occluder", self.thin_occluder, THIN_OCCLUDER_RANGE)?;
        check("power", self.power, POWER_RANGE)?;
        check("sharpness", self.sharpness, SHARPNESS_RANGE)
    }
}
