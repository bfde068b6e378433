//! The last pass: power, then AO only, AO times shading, or two modes' difference, into the
//! output image (offscreen, or a swapchain image), each MSAA sample's and then their
//! average: the resolve. The viewer's split view (two modes side by side, a magnifier) is
//! a pipeline of its own, so the plain composite costs what it did without it.

use ash::vk;

use super::Builder;
use crate::error::Result;
use crate::shaders::composite;
use crate::ssao::config::Show;
use crate::ssao::interface::{PassConstants, SPLIT_VIEW_CONSTANT_ID};
use crate::ssao::interleave;
use crate::vk::pass::{TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::shader::{Output, Read};

pub struct CompositePass {
    plain: TwinPass<composite::Program>,
    split: TwinPass<composite::Program>,
}

impl CompositePass {
    pub fn new(b: &Builder, output_format: vk::Format) -> Result<Self> {
        let [jitter] = interleave::jitter_constants();
        Ok(Self { plain: b.twin(output_format, &[jitter])?, split: b.twin(output_format, &[jitter, (SPLIT_VIEW_CONSTANT_ID, 1)])? })
    }

    /// Every input but `shown` has a layer per sample; `ao_b` (the compared mode's result)
    /// is read only for `Show::Diff` and the split view, `shown` only for `Show::Normals`
    /// (the normals) and `Show::History` (the history).
    pub fn record(
        &self,
        rec: &mut Recorder,
        units: Units,
        (ao_a, ao_b, view_z, shown): (Read, Option<Read>, Read, Read),
        out: Output,
        show: Show,
        c: &PassConstants,
    ) {
        let inputs = composite::Inputs { ao_a_tex: ao_a, ao_b_tex: ao_b.unwrap_or(ao_a), view_z_tex: view_z, shown_tex: shown };
        let pass = if c.split_x >= 0 { &self.split } else { &self.plain };
        pass.run(rec, units, inputs, out, bytemuck::bytes_of(&c.with_mode(show.shader_mode())));
    }
}
