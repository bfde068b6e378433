//! The sun's shadow map: the scene's depth seen from the sun (orthographic, standard Z,
//! D32), drawn from the lit views' vertices (their positions alone). Alpha-blended surfaces
//! (glass) cast no shadow: the sun comes in through a window; alpha-masked ones cast the
//! shadow of what is left of them (`cutout.rs`).

use std::sync::Arc;

use ash::vk;
use glam::Mat4;

use super::cutout::{Cutouts, SURFACE_VEC3S};
use crate::error::Result;
use crate::shaders::{scene_masked_frag, scene_masked_vert, scene_vert};
use crate::vk::memory::Sampler;
use crate::vk::pass::{Geometry, ScenePass};
use crate::vk::pipeline::SceneDesc;
use crate::vk::record::Recorder;
use crate::vk::{Gpu, Image, ImageDesc};

/// Texels along each side of the shadow map.
pub const SHADOW_MAP_SIZE: u32 = 2048;

pub const SHADOW_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

pub struct ShadowPass {
    pass: ScenePass,
    /// The alpha-masked draws' pipeline, where the scene has any.
    masked: Option<ScenePass>,
    pub map: Image,
}

impl ShadowPass {
    /// The pass over the surface vertices (`SURFACE_VEC3S`), with a pipeline for masked
    /// draws where `masked` says so.
    pub fn new(gpu: &Arc<Gpu>, masked: bool) -> Result<ShadowPass> {
        let sampler = Arc::new(Sampler::trilinear_repeat(gpu)?);
        let desc = |vertex, fragment, vertex_attributes| SceneDesc {
            vertex,
            fragment,
            vertex_attributes,
            stride_vec3s: SURFACE_VEC3S,
            depth_format: SHADOW_FORMAT,
            depth_compare: vk::CompareOp::LESS,
            depth_write: true,
            depth_bias: None,
            color_formats: &[],
            samples: vk::SampleCountFlags::TYPE_1,
            sampler: Some(&sampler),
            cull: vk::CullModeFlags::NONE,
            sampler_overrides: &[],
        };
        let pass = ScenePass::new(gpu, &desc(&scene_vert::SHADER, None, &[0]))?;
        let masked =
            masked.then(|| ScenePass::new(gpu, &desc(&scene_masked_vert::SHADER, Some(&scene_masked_frag::SHADER), &[0, 2]))).transpose()?;
        use vk::ImageUsageFlags as U;
        let map = Image::new(
            gpu,
            ImageDesc::new("shadow map", SHADOW_FORMAT, SHADOW_MAP_SIZE, SHADOW_MAP_SIZE, U::DEPTH_STENCIL_ATTACHMENT | U::SAMPLED),
        )?;
        Ok(ShadowPass { pass, masked, map })
    }

    /// Clears the map to the far end and draws `geometry` (key 0 the still scene, 1 the
    /// moving object) seen by `sun_clip`, the moving object placed by `object`, then the
    /// masked draws of `cutouts` over the same vertices.
    pub fn record(&self, rec: &mut Recorder, geometry: &Geometry, cutouts: Option<&Cutouts>, (sun_clip, object): (Mat4, Mat4)) {
        let still = sun_clip.to_cols_array();
        let moving = (sun_clip * object).to_cols_array();
        let (still, moving) = (bytemuck::bytes_of(&still), bytemuck::bytes_of(&moving));
        super::cutout::record(rec, ((&self.map, 1.0), None), (&self.pass, geometry, [still, moving]), (self.masked.as_ref().zip(cutouts), false));
    }
}
