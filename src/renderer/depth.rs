//! The depth pre-pass: the scene's triangles into the renderer's depth format and Z
//! convention (cleared to the far end), with as many samples as the renderer's MSAA; with
//! G-buffer normals, their view-space normals into an RGBA8 target too. RGBA8 (n * 0.5 +
//! 0.5) is what the reconstructed normals are stored as, so every AO pass reads one format:
//! 4 bytes a pixel, and 1/255 per component (about half a degree) is well under what the
//! estimator's 8 directions resolve; RGBA16F would double the bytes every normal fetch moves
//! for no visible change.
//!
//! As glTF defines them, a single-sided material's back faces are culled (its `doubleSided`
//! draws both faces), and an alpha-masked material's surface is cut out where its alpha is
//! under its cutoff (`cutout.rs`; its draws come after the opaque ones, by pipelines of
//! their own). The far side's pass culls every front face instead, and cuts out the same.

use std::sync::Arc;

use ash::vk;

use glam::Mat4;

use crate::error::Result;
use crate::projection::{DepthDesc, ZConvention};
use crate::scene::Scene;
use crate::scene::Animation;
use super::cutout::{self, Cutouts, SURFACE_VEC3S};
use crate::shaders::{
    scene_gbuffer_frag, scene_gbuffer_masked_frag, scene_gbuffer_masked_vert, scene_gbuffer_vert, scene_masked_frag, scene_masked_vert,
    scene_velocity_frag, scene_velocity_masked_frag, scene_velocity_masked_vert, scene_velocity_vert, scene_vert,
};
use crate::ssao::config::Normals;
use crate::ssao::targets::NORMAL_FORMAT;
use crate::vk::commands::CommandPool;
use crate::vk::memory::Sampler;
use crate::vk::pass::{Geometry, SceneColor, ScenePass};
use crate::vk::pipeline::SceneDesc;
use crate::vk::record::Recorder;
use crate::vk::{upload, Buffer, Gpu, Image};

/// A pass's vertex and fragment shader.
type Shaders = (&'static crate::vk::shader::Shader, Option<&'static crate::vk::shader::Shader>);

/// Where nothing was drawn: the normal that faces the eye, encoded.
const BACKGROUND_NORMAL: [f32; 4] = [0.5, 0.5, 0.0, 1.0];

/// What the pass writes beside the depth.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Writes {
    Depth,
    /// G-buffer normals (`NORMAL_FORMAT`).
    Normals,
    /// Motion vectors (UV units, the previous frame's position minus this one's).
    Velocity,
}

/// A form of the pre-pass's shaders: the opaque draws' and the masked draws', each with
/// the `vec3`s of the vertex it reads.
struct Programs {
    opaque: (Shaders, &'static [u32]),
    masked: (Shaders, &'static [u32]),
}

impl Writes {
    fn programs(self) -> Programs {
        // Position; (u, v, material); with G-buffer normals the normal between them.
        let (position, cut) = (&[0][..], &[0, 2][..]);
        match self {
            Writes::Depth => Programs {
                opaque: ((&scene_vert::SHADER, None), position),
                masked: ((&scene_masked_vert::SHADER, Some(&scene_masked_frag::SHADER)), cut),
            },
            Writes::Velocity => Programs {
                opaque: ((&scene_velocity_vert::SHADER, Some(&scene_velocity_frag::SHADER)), position),
                masked: ((&scene_velocity_masked_vert::SHADER, Some(&scene_velocity_masked_frag::SHADER)), cut),
            },
            Writes::Normals => Programs {
                opaque: ((&scene_gbuffer_vert::SHADER, Some(&scene_gbuffer_frag::SHADER)), &[0, 1]),
                masked: ((&scene_gbuffer_masked_vert::SHADER, Some(&scene_gbuffer_masked_frag::SHADER)), &[0, 1, 2]),
            },
        }
    }
}

/// Where the scene is seen from this frame and was the frame before, and where the
/// moving object stands in each (world to world).
#[derive(Clone, Copy, Debug)]
pub struct Views {
    pub view_proj: Mat4,
    pub view: Mat4,
    pub previous_view_proj: Mat4,
    pub object: Mat4,
    pub previous_object: Mat4,
}

pub struct DepthPass {
    pass: ScenePass,
    /// Where the renderer gives the AO stage a far side (`AoDesc::far_side`): the scene
    /// with its front faces culled.
    far: Option<ScenePass>,
    writes: Writes,
    clear: f32,
    /// The scene's alpha-masked draws, where it has any.
    masked: Option<Masked>,
    vertices: Buffer,
    indices: Buffer,
    /// (first index, index count, 1 for the moving object's draws) of every opaque draw.
    draws: Vec<(u32, u32, usize)>,
}

/// The alpha-masked draws: their cut-outs and the pipelines that draw them (`cutout.rs`).
struct Masked {
    cutouts: Cutouts,
    pass: ScenePass,
    far: Option<ScenePass>,
}

impl DepthPass {
    /// The pass for `samples` samples of `depth`'s format and Z convention, with G-buffer
    /// normals where `normals` says so, or motion vectors in `velocity`'s format, and a far
    /// side's pass where `far_side` says so; the draws `animation` moves get its transform.
    pub fn new(
        gpu: &Arc<Gpu>,
        pool: &CommandPool,
        (scene, animation): (&Scene, Option<&Animation>),
        (normals, velocity, samples): (Normals, Option<vk::Format>, vk::SampleCountFlags),
        (depth, far_side): (DepthDesc, bool),
    ) -> Result<DepthPass> {
        let reversed = depth.z == ZConvention::Reversed;
        let depth_compare = if reversed { vk::CompareOp::GREATER } else { vk::CompareOp::LESS };
        let writes = match (normals, velocity) {
            (Normals::Gbuffer, _) => Writes::Normals,
            (Normals::Depth, Some(_)) => Writes::Velocity,
            (Normals::Depth, None) => Writes::Depth,
        };
        let moves = |d: usize| animation.is_some_and(|a| a.moves(d));
        let sampler = Arc::new(Sampler::trilinear_repeat(gpu)?);
        let cutouts = Cutouts::new(gpu, pool, scene, &moves)?;
        // With masked draws every pipeline reads the longer vertex the cut-out needs.
        let stride_vec3s = match (&cutouts, writes) {
            (Some(_), _) => SURFACE_VEC3S,
            (None, Writes::Normals) => 2,
            (None, _) => 1,
        };
        let scene_desc = |(vertex, fragment): Shaders, vertex_attributes, color_formats, cull| SceneDesc {
            vertex,
            fragment,
            vertex_attributes,
            stride_vec3s,
            depth_format: depth.format.vk(),
            depth_compare,
            depth_write: true,
            depth_bias: None,
            color_formats,
            samples,
            sampler: Some(&sampler),
            sampler_overrides: &[],
            cull,
        };
        let velocity_formats = [velocity.unwrap_or(vk::Format::R16G16_SFLOAT)];
        let color_formats: &[vk::Format] = match writes {
            Writes::Depth => &[],
            Writes::Velocity => &velocity_formats,
            Writes::Normals => &[NORMAL_FORMAT],
        };
        let Programs { opaque: (opaque, attributes), masked: (masked_shaders, masked_attributes) } = writes.programs();
        // The far side's are the depth-only ones.
        let Programs { opaque: (depth_only, position), masked: (masked_depth, cut) } = Writes::Depth.programs();
        let vertices: Vec<[f32; 3]> = match stride_vec3s {
            SURFACE_VEC3S => cutout::surface_vertices(scene),
            // Position and normal interleaved; zero where the primitive has no normals.
            2 => scene.positions.iter().zip(&scene.normals).flat_map(|(p, n)| [p.to_array(), n.unwrap_or_default().to_array()]).collect(),
            _ => scene.positions.iter().map(|p| p.to_array()).collect(),
        };
        let (none, front) = (vk::CullModeFlags::NONE, vk::CullModeFlags::FRONT);
        // The far side: the nearest back face, the depth-only shaders over the same vertices.
        let masked = match cutouts {
            Some(cutouts) => Some(Masked {
                pass: ScenePass::new(gpu, &scene_desc(masked_shaders, masked_attributes, color_formats, none))?,
                far: far_side.then(|| ScenePass::new(gpu, &scene_desc(masked_depth, cut, &[], front))).transpose()?,
                cutouts,
            }),
            None => None,
        };
        let opaque_draws = scene.draws.iter().enumerate().filter(|&(d, _)| !cutout::masked(scene, d));
        Ok(DepthPass {
            far: far_side.then(|| ScenePass::new(gpu, &scene_desc(depth_only, position, &[], front))).transpose()?,
            pass: ScenePass::new(gpu, &scene_desc(opaque, attributes, color_formats, none))?,
            masked,
            writes,
            // The far end of the depth range.
            clear: if reversed { 0.0 } else { 1.0 },
            vertices: upload::buffer(gpu, pool, "vertices", bytemuck::cast_slice(&vertices), vk::BufferUsageFlags::VERTEX_BUFFER)?,
            indices: upload::buffer(gpu, pool, "indices", bytemuck::cast_slice(&scene.indices), vk::BufferUsageFlags::INDEX_BUFFER)?,
            // The loader checked every range against the index list.
            draws: opaque_draws
                .map(|(i, d)| (d.first_index, d.index_count, cutout::draw_key(moves(i), scene.materials[scene.draw_material(i)].double_sided)))
                .collect(),
        })
    }

    /// The cut-outs of the scene's alpha-masked draws, where it has any (the shadow map
    /// cuts them out too).
    pub fn cutouts(&self) -> Option<&Cutouts> {
        self.masked.as_ref().map(|m| &m.cutouts)
    }

    /// The scene's index list on the GPU (the lit views draw with it too).
    pub fn indices(&self) -> &Buffer {
        &self.indices
    }

    /// Draws as `views` say; `color`: the G-buffer normal or motion-vector target, where
    /// the pass was built for one.
    pub fn record(&self, rec: &mut Recorder, (depth, color): (&Image, Option<&Image>), views: &Views) {
        let geometry = Geometry { vertices: &self.vertices, indices: &self.indices, draws: &self.draws };
        let target = |clear| color.map(|image| SceneColor { image, clear });
        let pass = (depth, self.clear);
        // The still scene's push constants, then the moving object's.
        let (first, second): ([[f32; 16]; 2], [[f32; 16]; 2]) = match self.writes {
            Writes::Depth => ([views.view_proj.to_cols_array(), [0.0; 16]], [(views.view_proj * views.object).to_cols_array(), [0.0; 16]]),
            Writes::Normals => (
                [views.view_proj.to_cols_array(), views.view.to_cols_array()],
                [(views.view_proj * views.object).to_cols_array(), (views.view * views.object).to_cols_array()],
            ),
            Writes::Velocity => (
                [views.view_proj.to_cols_array(), views.previous_view_proj.to_cols_array()],
                [(views.view_proj * views.object).to_cols_array(), (views.previous_view_proj * views.previous_object).to_cols_array()],
            ),
        };
        // The depth-only shader reads the first matrix alone (the pipeline pushes what its
        // shader declares).
        let (first, second) = (bytemuck::bytes_of(&first), bytemuck::bytes_of(&second));
        let clear = if self.writes == Writes::Normals { BACKGROUND_NORMAL } else { [0.0; 4] };
        let masked = self.masked.as_ref().map(|m| (&m.pass, &m.cutouts));
        cutout::record(rec, (pass, target(clear)), (&self.pass, &geometry, [first, second]), (masked, true));
    }

    /// The far side of what each pixel sees into `far` (cleared to the far end): the depth
    /// of the nearest back face. Behind a closed surface's front that is its own back;
    /// where the front is an open surface seen from behind or a single plane it is the
    /// front itself (and the AO stage takes its thickness there), and behind a panel
    /// standing free it is whatever lies behind (the AO stage takes its thickness where
    /// that is further than the radius).
    pub fn record_far(&self, rec: &mut Recorder, far: &Image, views: &Views) {
        let Some(pass) = &self.far else { return };
        let geometry = Geometry { vertices: &self.vertices, indices: &self.indices, draws: &self.draws };
        let (still, moving) = ([views.view_proj.to_cols_array()], [(views.view_proj * views.object).to_cols_array()]);
        let masked = self.masked.as_ref().and_then(|m| Some((m.far.as_ref()?, &m.cutouts)));
        let pushes = [bytemuck::bytes_of(&still), bytemuck::bytes_of(&moving)];
        cutout::record(rec, ((far, self.clear), None), (pass, &geometry, pushes), (masked, false));
    }
}
