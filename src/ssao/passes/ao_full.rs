//! The baseline: AO in one full-resolution pass, jitter per pixel from the 4x4 table.

use super::Builder;
use crate::error::Result;
use crate::shaders::ao_full;
use crate::ssao::interleave;
use crate::ssao::params::PassConstants;
use crate::ssao::targets::AO_Z_FORMAT;
use crate::vk::pass::{TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::Image;

pub struct AoFullPass(TwinPass<ao_full::Program>);

impl AoFullPass {
    pub fn new(b: &Builder) -> Result<Self> {
        Ok(Self(b.twin(AO_Z_FORMAT, &interleave::jitter_constants())?))
    }

    /// `jitter`: the jitter table as a texture.
    pub fn record(&self, rec: &mut Recorder, units: Units, (view_z, jitter): (&Image, &Image), out: &Image, c: &PassConstants) {
        let inputs = ao_full::Inputs { view_z_tex: view_z.sampled(), jitter_tex: jitter.sampled() };
        self.0.run(rec, units, inputs, out.output(), bytemuck::bytes_of(c));
    }
}
