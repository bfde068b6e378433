//! The depth pre-pass: the scene's triangles into D32, reversed-Z (cleared to 0), with as
//! many samples as the renderer's MSAA; with G-buffer normals, their view-space normals
//! into an RGBA8 target too. RGBA8 (n * 0.5 + 0.5) is what the reconstructed normals are
//! stored as, so every AO pass reads one format: 4 bytes a pixel, and 1/255 per component
//! (about half a degree) is well under what the estimator's 8 directions resolve; RGBA16F
//! would double the bytes every normal fetch moves for no visible change.

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::scene::{Camera, Scene};
use crate::shaders::{scene_gbuffer_frag, scene_gbuffer_vert, scene_vert};
use crate::ssao::params::Normals;
use crate::ssao::targets::{DEPTH_FORMAT, NORMAL_FORMAT};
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
    vertices: Buffer,
    indices: Buffer,
    /// (first index, index count) of every draw.
    draws: Vec<(u32, u32)>,
}

impl DepthPass {
    pub fn new(gpu: &Arc<Gpu>, pool: &CommandPool, scene: &Scene, normals: Normals, samples: vk::SampleCountFlags) -> Result<DepthPass> {
        let (desc, vertices): (SceneDesc, Vec<[f32; 3]>) = match normals {
            Normals::Depth => (
                SceneDesc {
                    vertex: &scene_vert::SHADER,
                    fragment: None,
                    vertex_vec3s: 1,
                    depth_format: DEPTH_FORMAT,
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
                    depth_format: DEPTH_FORMAT,
                    color_formats: &[NORMAL_FORMAT],
                    samples,
                },
                scene.positions.iter().zip(&scene.normals).flat_map(|(p, n)| [p.to_array(), n.unwrap_or_default().to_array()]).collect(),
            ),
        };
        Ok(DepthPass {
            pass: ScenePass::new(gpu, &desc)?,
            normals,
            vertices: upload::buffer(gpu, pool, "vertices", bytemuck::cast_slice(&vertices), vk::BufferUsageFlags::VERTEX_BUFFER)?,
            indices: upload::buffer(gpu, pool, "indices", bytemuck::cast_slice(&scene.indices), vk::BufferUsageFlags::INDEX_BUFFER)?,
            // The loader checked every range against the index list.
            draws: scene.draws.iter().map(|d| (d.first_index, d.index_count)).collect(),
        })
    }

    /// `normals`: the G-buffer normal target, where the pass was built for one.
    pub fn record(&self, rec: &mut Recorder, depth: &Image, normals: Option<&Image>, camera: &Camera, aspect: f32) {
        let geometry = Geometry { vertices: &self.vertices, indices: &self.indices, draws: &self.draws };
        let view_proj = camera.view_proj(aspect).to_cols_array();
        let color = normals.map(|image| SceneColor { image, clear: BACKGROUND_NORMAL });
        // Reversed-Z: the far plane is 0.
        match self.normals {
            Normals::Depth => self.pass.record(rec, (depth, 0.0), None, &geometry, bytemuck::bytes_of(&view_proj)),
            Normals::Gbuffer => {
                let push: [[f32; 16]; 2] = [view_proj, camera.view().to_cols_array()];
                self.pass.record(rec, (depth, 0.0), color, &geometry, bytemuck::bytes_of(&push));
            }
        }
    }
}
