//! The fused compute schedule's re-interleave and blur, one dispatch: the blur's
//! shared-memory tile is loaded straight from the AO layers (and view z), so the
//! re-interleaved image is never written.

use super::{blur, built, Builder};
use crate::error::Result;
use crate::shaders::reinterleave_blur_comp;
use crate::ssao::interface::PassConstants;
use crate::ssao::interleave::Interleave;
use crate::vk::pass::ComputePass;
use crate::vk::record::Recorder;
use crate::vk::shader::{Output, Read};
use crate::vk::Image;

pub struct ReinterleaveBlurPass(Option<ComputePass<reinterleave_blur_comp::Program>>);

impl ReinterleaveBlurPass {
    pub fn new(b: &Builder, interleave: Interleave) -> Result<Self> {
        b.check_shared_memory("the tiled blur", blur::tile_bytes)?;
        Ok(Self(b.compute(&reinterleave_blur_comp::SHADER, &interleave.constants())?))
    }

    pub fn record(&self, rec: &mut Recorder, (layer_ao, view_z): (&Image, Read), out: Output, c: &PassConstants) {
        let extent = out.part.extent(out.image);
        let bindings = reinterleave_blur_comp::Bindings { ao_array: layer_ao.sampled(), view_z_tex: view_z, out_image: out };
        built(&self.0).run(rec, bindings, (extent, 1), bytemuck::bytes_of(c));
    }
}
