//! The technique's parameters, with the original sample's defaults and allowed ranges,
//! shared by the command line, the viewer, the GPU passes and the CPU reference.

use crate::error::{Error, Result};

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AoParams {
    /// AO radius in metres.
    pub radius: f32,
    /// Scene units per metre (100 for a centimetre scene).
    pub units_per_metre: f32,
    /// Angle bias: a sample counts only where it rises more than this (sine) above the
    /// tangent plane.
    pub bias: f32,
    /// The exponent applied to the AO last.
    pub power: f32,
    /// The cross-bilateral blur after the AO passes.
    pub blur: bool,
    /// Cross-bilateral blur sharpness, per metre of depth difference.
    pub sharpness: f32,
    /// Per-pixel jitter from the 4x4 table; without, every pixel samples the same way.
    pub randomize: bool,
}

impl Default for AoParams {
    fn default() -> Self {
        AoParams { radius: 2.0, units_per_metre: 1.0, bias: 0.2, power: 2.0, blur: true, sharpness: 8.0, randomize: true }
    }
}

pub const RADIUS_RANGE: (f32, f32) = (0.01, 100.0);
pub const UNITS_PER_METRE_RANGE: (f32, f32) = (1e-4, 1e4);
pub const BIAS_RANGE: (f32, f32) = (0.0, 0.5);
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
        check("bias", self.bias, BIAS_RANGE)?;
        check("power", self.power, POWER_RANGE)?;
        check("sharpness", self.sharpness, SHARPNESS_RANGE)
    }
}
