//! The last pass: power, then AO only, AO times shading, or two modes' difference, into the
//! output image (offscreen, or a swapchain image).

use ash::vk;

use super::Builder;
use crate::error::Result;
use crate::shaders::composite;
use crate::ssao::interleave;
use crate::ssao::params::{PassConstants, Show};
use crate::vk::pass::{TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::Image;

pub struct CompositePass(TwinPass<composite::Program>);

impl CompositePass {
    pub fn new(b: &Builder, output_format: vk::Format) -> Result<Self> {
        Ok(Self(b.twin(output_format, &interleave::jitter_constants())?))
    }

    /// `ao_b` (the compared mode's result) is read only for `Show::Diff`.
    pub fn record(
        &self,
        rec: &mut Recorder,
        units: Units,
        (ao_a, ao_b, view_z): (&Image, Option<&Image>, &Image),
        out: &Image,
        show: Show,
        c: &PassConstants,
    ) {
        let inputs = composite::Inputs { ao_a_tex: ao_a.sampled(), ao_b_tex: ao_b.unwrap_or(ao_a).sampled(), view_z_tex: view_z.sampled() };
        self.0.run(rec, units, inputs, out.output(), bytemuck::bytes_of(&c.with_mode(show.shader_mode())));
    }
}
