//! The AO layers back to full resolution, paired with view depth for the blur.

use super::Builder;
use crate::error::Result;
use crate::shaders::reinterleave;
use crate::ssao::interface::PassConstants;
use crate::ssao::interleave::Interleave;
use crate::ssao::targets::AO_Z_FORMAT;
use crate::vk::pass::{TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::shader::{Output, Read};
use crate::vk::Image;

pub struct ReinterleavePass(TwinPass<reinterleave::Program>);

impl ReinterleavePass {
    pub fn new(b: &Builder, interleave: Interleave) -> Result<Self> {
        Ok(Self(b.twin(AO_Z_FORMAT, &interleave.constants())?))
    }

    /// `layer_ao`: the AO layers (any single-channel array of the interleave's layers).
    pub fn record(&self, rec: &mut Recorder, units: Units, (layer_ao, view_z): (&Image, Read), out: Output, c: &PassConstants) {
        let inputs = reinterleave::Inputs { ao_array: layer_ao.sampled(), view_z_tex: view_z };
        self.0.run(rec, units, inputs, out, bytemuck::bytes_of(c));
    }
}
