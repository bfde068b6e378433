//! The lit views' scene pass: the scene drawn again over the depth pre-pass's depth (the
//! nearest surface passes an equal-or-nearer test), writing each visible surface's direct
//! light (sun through the shadow map, emission) and its albedo (glsl/lit_scene.*).

use std::sync::Arc;

use ash::vk;

use super::cutout::SURFACE_VEC3S;
use crate::error::Result;
use crate::projection::{DepthDesc, ZConvention};
use crate::shaders::{lit_scene_frag, lit_scene_vert};
use crate::vk::memory::Sampler;
use crate::vk::pass::{Geometry, SceneColor, ScenePass};
use crate::vk::pipeline::{Descriptor, SceneDesc};
use crate::vk::record::Recorder;
use crate::vk::shader::{ShaderBindings, ShaderStage};
use crate::vk::{Gpu, Image};

/// The direct light: HDR, 8 bytes a pixel.
pub const RADIANCE_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// The albedo, sRGB-encoded by the attachment (alpha 0 where nothing was drawn).
pub const ALBEDO_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;


pub struct LitScenePass {
    pass: ScenePass,
}

/// What one draw of the scene pass binds.
pub struct DrawInputs<'a> {
    pub base: &'a Image,
    pub emissive: &'a Image,
}

impl LitScenePass {
    /// Textures are sampled with `sampler`, the shadow map fetched through `nearest`.
    pub fn new(gpu: &Arc<Gpu>, depth: DepthDesc, (sampler, nearest): (&Arc<Sampler>, &Arc<Sampler>)) -> Result<LitScenePass> {
        // Towards the eye: up in reversed Z, down in standard Z.
        let (depth_compare, towards) = if depth.z == ZConvention::Reversed {
            (vk::CompareOp::GREATER_OR_EQUAL, 1.0)
        } else {
            (vk::CompareOp::LESS_OR_EQUAL, -1.0)
        };
        let pass = ScenePass::new(
            gpu,
            &SceneDesc {
                vertex: &lit_scene_vert::SHADER,
                fragment: Some(&lit_scene_frag::SHADER),
                vertex_attributes: &[0, 1, 2],
                stride_vec3s: SURFACE_VEC3S,
                depth_format: depth.format.vk(),
                depth_compare,
                depth_write: false,
                depth_bias: Some((4.0 * towards, 1.0 * towards)),
                color_formats: &[RADIANCE_FORMAT, ALBEDO_FORMAT],
                samples: vk::SampleCountFlags::TYPE_1,
                sampler: Some(sampler),
                cull: vk::CullModeFlags::NONE,
                sampler_overrides: &[("shadow_tex", nearest)],
            },
        )?;
        Ok(LitScenePass { pass })
    }

    /// Draws `geometry` over `depth` into `radiance` and `albedo`; draw key k binds
    /// `keys[k]`'s textures and pushes `pushes[k]` (its clip and object transforms).
    pub fn record(
        &self,
        rec: &mut Recorder,
        depth: &Image,
        (radiance, albedo): (&Image, &Image),
        geometry: &Geometry,
        (keys, pushes): (&[DrawInputs], &[[[f32; 16]; 2]]),
        (shadow, light, materials): (&Image, &crate::vk::Buffer, &crate::vk::Buffer),
    ) {
        let descriptors: Vec<Vec<Descriptor>> = keys
            .iter()
            .map(|d| {
                let bindings = lit_scene_frag::Bindings {
                    base_tex: d.base.sampled(),
                    emissive_tex: d.emissive.sampled(),
                    shadow_tex: shadow.sampled(),
                    light: light.uniform(),
                    materials: materials.storage(),
                };
                rec.declare(ShaderStage::Fragment, &bindings.uses())
            })
            .collect();
        let pushes: Vec<&[u8]> = pushes.iter().map(bytemuck::bytes_of).collect();
        let colors = [SceneColor { image: radiance, clear: [0.0; 4] }, SceneColor { image: albedo, clear: [0.0; 4] }];
        self.pass.record_over(rec, depth, &colors, geometry, (&pushes, &descriptors));
    }
}
