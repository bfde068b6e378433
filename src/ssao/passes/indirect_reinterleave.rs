//! The indirect layers back to full resolution (raster): pixel p takes its texel of its
//! layer, as the AO's re-interleave does.

use super::Builder;
use crate::error::Result;
use crate::shaders::reinterleave_indirect_frag as program;
use crate::ssao::interface::PassConstants;
use crate::ssao::interleave::Interleave;
use crate::ssao::targets::INDIRECT_FORMAT;
use crate::vk::pass::FullscreenPass;
use crate::vk::record::Recorder;
use crate::vk::Image;

pub struct IndirectReinterleavePass(FullscreenPass<program::Program>);

impl IndirectReinterleavePass {
    pub fn new(b: &Builder, interleave: Interleave) -> Result<Self> {
        Ok(Self(b.fullscreen(&program::SHADER, &[INDIRECT_FORMAT], &interleave.constants())?))
    }

    pub fn record(&self, rec: &mut Recorder, layers: &Image, out: &Image, c: &PassConstants) {
        self.0.run(rec, program::Bindings { indirect_array: layers.sampled() }, &[out.output()], bytemuck::bytes_of(c));
    }
}
