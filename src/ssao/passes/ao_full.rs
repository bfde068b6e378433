//! The baseline: AO in one full-resolution pass, jitter per pixel from a 4x4 texture.

use std::sync::Arc;

use ash::vk;

use super::{Pass, Recorder};
use crate::error::Result;
use crate::ssao::jitter::JitterTable;
use crate::ssao::params::PassConstants;
use crate::ssao::targets::AO_Z_FORMAT;
use crate::vk::commands::CommandPool;
use crate::vk::memory::{upload, Sampler};
use crate::vk::pipeline::Descriptor;
use crate::vk::sync::State;
use crate::vk::{shaders, Gpu, Image, ImageDesc};

pub struct AoFullPass {
    pass: Pass,
    jitter: Image,
    wrap: Sampler,
}

impl AoFullPass {
    /// `table`: the randomized jitter table, uploaded as the 4x4 texture.
    pub fn new(gpu: &Arc<Gpu>, pool: &CommandPool, table: &JitterTable) -> Result<Self> {
        let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
        let jitter_image = Image::new(gpu, ImageDesc::new("jitter 4x4", vk::Format::R32G32B32A32_SFLOAT, 4, 4, usage))?;
        // Read by the full-res pass (either backend) and by the batched layer dispatch.
        upload::image(gpu, pool, &jitter_image, bytemuck::cast_slice(table), State::ShaderSampled)?;
        Ok(AoFullPass {
            pass: Pass::new(gpu, "ao full", (shaders::AO_FULL_FRAG, shaders::AO_FULL_COMP), 2, AO_Z_FORMAT)?,
            jitter: jitter_image,
            wrap: Sampler::nearest(gpu, true)?,
        })
    }

    /// The 4x4 jitter table as a texture (point sampling, wrap); it stays read-only.
    pub fn jitter_texture(&self) -> Descriptor {
        Descriptor::Image(self.jitter.view, self.wrap.raw, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)
    }

    pub fn record(&self, rec: &mut Recorder, view_z: &Image, out: &Image, c: &PassConstants) {
        rec.prepare(&[view_z], &[out]);
        self.pass.run_into(rec, out, &[rec.input(view_z.view), self.jitter_texture()], c);
    }
}
