//! The depth pre-pass: the scene's triangles into the renderer's depth format and Z
//! convention (cleared to the far end), with as many samples as the renderer's MSAA; with
//! G-buffer normals, their view-space normals into an RGBA8 target too. RGBA8 (n * 0.5 + 0.5) is what the reconstructed normals are
//! stored as, so every AO pass reads one format: 4 bytes a pixel, and 1/255 per component
//! (about half a degree) is well under what the estimator's 8 directions resolve; RGBA16F
//! would double the bytes every normal fetch moves for no visible change.

use std::sync::Arc;

use ash::vk;

use glam::Mat4;

use crate::error::Result;
use crate::projection::{DepthDesc, ZConvention};
use crate::scene::Scene;
use crate::shaders::{scene_gbuffer_frag, scene_gbuffer_vert, scene_vert};
use crate::ssao::config::Normals;
use crate::ssao::targets::NORMAL_FORMAT;
use crate::vk::commands::CommandPool;
use crate::vk::pass::{Geometry, SceneColor, ScenePass};
use crate::vk::pipeline::SceneDesc;
use crate::vk::record::Recorder;
use crate::vk::{upload, Buffer, Gpu, Image};

/// Where nothing was drawn: the normal that faces the eye, encoded.
const BACKGROUND_NORMAL: [f32; 4] = [0.5, 0.5, 0.0, 1.0];

pub struct DepthPass {
    pass: ScenePass,
    normals: Normals,
    clear: f32,
    vertices: Buffer,
    indices: Buffer,
    /// (first index, index count) of every draw.
    draws: Vec<(u32, u32)>,
}

impl DepthPass {
    /// The pass for `samples` samples of `depth`'s format and Z convention, with G-buffer
    /// normals where `normals` says so.
    pub fn new(
        gpu: &Arc<Gpu>,
        pool: &CommandPool,
        scene: &Scene,
        (normals, samples): (Normals, vk::SampleCountFlags),
        depth: DepthDesc,
    ) -> Result<DepthPass> {
        let reversed = depth.z == ZConvention::Reversed;
        let depth_compare = if reversed { vk::CompareOp::GREATER } else { vk::CompareOp::LESS };
        let (desc, vertices): (SceneDesc, Vec<[f32; 3]>) = match normals {
            Normals::Depth => (
                SceneDesc {
                    vertex: &scene_vert::SHADER,
                    fragment: None,
                    vertex_vec3s: 1,
                    depth_format: depth.format.vk(),
                    depth_compare,
                    color_formats: &[],
                    samples,
                },
                scene.positions.iter().map(|p| p.to_array()).collect(),
            ),
            // Position and normal interleaved; zero where the primitive has no normals.
            Normals::Gbuffer => (
                SceneDesc {
                    vertex: &scene_gbuffer_vert::SHADER,
                    fragment: Some(&scene_gbuffer_frag::SHADER),
                    vertex_vec3s: 2,
                    depth_format: depth.format.vk(),
                    depth_compare,
                    color_formats: &[NORMAL_FORMAT],
                    samples,
                },
                scene.positions.iter().zip(&scene.normals).flat_map(|(p, n)| [p.to_array(), n.unwrap_or_default().to_array()]).collect(),
            ),
        };
        Ok(DepthPass {
            pass: ScenePass::new(gpu, &desc)?,
            normals,
            // The far end of the depth range.
            clear: if reversed { 0.0 } else { 1.0 },
            vertices: upload::buffer(gpu, pool, "vertices", bytemuck::cast_slice(&vertices), vk::BufferUsageFlags::VERTEX_BUFFER)?,
            indices: upload::buffer(gpu, pool, "indices", bytemuck::cast_slice(&scene.indices), vk::BufferUsageFlags::INDEX_BUFFER)?,
            // The loader checked every range against the index list.
            draws: scene.draws.iter().map(|d| (d.first_index, d.index_count)).collect(),
        })
    }

    /// Draws with `view_proj` (`view` alone turns the normals); `normals`: the G-buffer
    /// normal target, where the pass was built for one.
    pub fn record(&self, rec: &mut Recorder, (depth, normals): (&Image, Option<&Image>), view_proj: Mat4, view: Mat4) {
        let geometry = Geometry { vertices: &self.vertices, indices: &self.indices, draws: &self.draws };
        let view_proj = view_proj.to_cols_array();
        let color = normals.map(|image| SceneColor { image, clear: BACKGROUND_NORMAL });
        match self.normals {
            Normals::Depth => self.pass.record(rec, (depth, self.clear), None, &geometry, bytemuck::bytes_of(&view_proj)),
            Normals::Gbuffer => {
                let push: [[f32; 16]; 2] = [view_proj, view.to_cols_array()];
                self.pass.record(rec, (depth, self.clear), color, &geometry, bytemuck::bytes_of(&push));
            }
        }
    }
}
