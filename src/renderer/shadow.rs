//! The sun's shadow map: the scene's depth seen from the sun (orthographic, standard Z,
//! D32), drawn from the lit views' vertices (their positions alone). Alpha-blended surfaces
//! (glass) cast no shadow: the sun comes in through a window.

use std::sync::Arc;

use ash::vk;
use glam::Mat4;

use crate::error::Result;
use crate::shaders::scene_vert;
use crate::vk::pass::{Geometry, ScenePass};
use crate::vk::pipeline::SceneDesc;
use crate::vk::record::Recorder;
use crate::vk::{Gpu, Image, ImageDesc};

/// Texels along each side of the shadow map.
pub const SHADOW_MAP_SIZE: u32 = 2048;

pub const SHADOW_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

pub struct ShadowPass {
    pass: ScenePass,
    pub map: Image,
}

impl ShadowPass {
    /// The pass over vertices `stride_vec3s` vec3s long, positions first.
    pub fn new(gpu: &Arc<Gpu>, stride_vec3s: u32) -> Result<ShadowPass> {
        let pass = ScenePass::new(
            gpu,
            &SceneDesc {
                vertex: &scene_vert::SHADER,
                fragment: None,
                vertex_vec3s: 1,
                stride_vec3s,
                depth_format: SHADOW_FORMAT,
                depth_compare: vk::CompareOp::LESS,
                depth_write: true,
            depth_bias: None,
                color_formats: &[],
                samples: vk::SampleCountFlags::TYPE_1,
                sampler: None,
                cull: vk::CullModeFlags::NONE,
                sampler_overrides: &[],
            },
        )?;
        use vk::ImageUsageFlags as U;
        let map = Image::new(
            gpu,
            ImageDesc::new("shadow map", SHADOW_FORMAT, SHADOW_MAP_SIZE, SHADOW_MAP_SIZE, U::DEPTH_STENCIL_ATTACHMENT | U::SAMPLED),
        )?;
        Ok(ShadowPass { pass, map })
    }

    /// Clears the map to the far end and draws `geometry` (key 0 the still scene, 1 the
    /// moving object) seen by `sun_clip`, the moving object placed by `object`.
    pub fn record(&self, rec: &mut Recorder, geometry: &Geometry, sun_clip: Mat4, object: Mat4) {
        let still = sun_clip.to_cols_array();
        let moving = (sun_clip * object).to_cols_array();
        self.pass.record(rec, (&self.map, 1.0), None, geometry, &[bytemuck::bytes_of(&still), bytemuck::bytes_of(&moving)]);
    }
}
