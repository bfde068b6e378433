//! The lit views' last pass: direct light, plus the sky times the AO on each albedo (the
//! lit view), exposed, tone-mapped and sRGB-encoded into the output (glsl/lit_composite.frag).

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::shaders::{fullscreen_vert, lit_composite_frag};
use crate::vk::memory::Sampler;
use crate::vk::pass::FullscreenPass;
use crate::vk::pipeline::FullscreenDesc;
use crate::vk::record::Recorder;
use crate::vk::shader::Read;
use crate::vk::{Buffer, Image};
use crate::vk::Gpu;

pub struct LitCompositePass {
    pass: FullscreenPass<lit_composite_frag::Program>,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    power: f32,
    view: i32,
}

impl LitCompositePass {
    pub fn new(gpu: &Arc<Gpu>, output_format: vk::Format, sampler: &Arc<Sampler>) -> Result<LitCompositePass> {
        let pass = FullscreenPass::new(
            gpu,
            &FullscreenDesc {
                vertex: &fullscreen_vert::SHADER,
                fragment: &lit_composite_frag::SHADER,
                color_formats: &[output_format],
                samples: vk::SampleCountFlags::TYPE_1,
                constants: &[],
                sampler: Some(sampler),
                layered: false,
            },
        )?;
        Ok(LitCompositePass { pass })
    }

    /// `with_sky_ao`: the lit view (else the direct light alone); `ao` the stage's final
    /// AO, raised to `power`.
    pub fn record(
        &self,
        rec: &mut Recorder,
        (radiance, albedo, ao): (&Image, &Image, Read),
        light: &Buffer,
        output: &Image,
        (power, with_sky_ao): (f32, bool),
    ) {
        let bindings = lit_composite_frag::Bindings {
            radiance_tex: radiance.sampled(),
            albedo_tex: albedo.sampled(),
            ao_tex: ao,
            light: light.storage(),
        };
        let push = Push { power, view: i32::from(with_sky_ao) };
        self.pass.run(rec, bindings, &[output.output()], bytemuck::bytes_of(&push));
    }
}
