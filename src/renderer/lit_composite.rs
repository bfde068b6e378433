//! The lit views' last pass: direct light, plus the sky times the AO and the gathered bounce
//! on each albedo (the lit view), or the bounce alone (the indirect view), exposed,
//! tone-mapped and sRGB-encoded into the output (glsl/lit_composite.frag).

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

/// What a lit view shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LitView {
    /// The sun (shadowed) and what surfaces emit: the light a bounce would gather.
    Direct,
    /// The direct light plus the sky on every surface, darkened by its AO, plus the bounce
    /// the AO stage gathered (where the renderer gathers one: `AoDesc::indirect`).
    Lit,
    /// The bounce alone: each surface's albedo times the light one bounce brings it.
    Indirect,
}

impl LitView {
    pub const ALL: [LitView; 3] = [LitView::Direct, LitView::Lit, LitView::Indirect];

    pub fn name(self) -> &'static str {
        match self {
            LitView::Direct => "direct",
            LitView::Lit => "lit",
            LitView::Indirect => "indirect",
        }
    }

    /// Whether the view shows the bounce (where the AO stage gathers one).
    pub fn gathers(self) -> bool {
        matches!(self, LitView::Lit | LitView::Indirect)
    }
}

pub struct LitCompositePass {
    pass: FullscreenPass<lit_composite_frag::Program>,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    power: f32,
    view: i32,
    gathered: i32,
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

    /// `view`: what it shows; `ao` the stage's final AO, raised to `power`; `indirect` the
    /// bounce the stage gathered this frame, if it did.
    pub fn record(
        &self,
        rec: &mut Recorder,
        (radiance, albedo, ao, indirect): (&Image, &Image, Read, Option<&Image>),
        light: &Buffer,
        output: &Image,
        (power, view): (f32, LitView),
    ) {
        let bindings = lit_composite_frag::Bindings {
            radiance_tex: radiance.sampled(),
            albedo_tex: albedo.sampled(),
            ao_tex: ao,
            light: light.uniform(),
            // Unread where nothing was gathered: any image this frame samples.
            indirect_tex: indirect.unwrap_or(radiance).sampled(),
        };
        let view_index = match view {
            LitView::Direct => 0,
            LitView::Lit => 1,
            LitView::Indirect => 2,
        };
        let push = Push { power, view: view_index, gathered: i32::from(indirect.is_some()) };
        self.pass.run(rec, bindings, &[output.output()], bytemuck::bytes_of(&push));
    }
}
