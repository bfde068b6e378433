//! The depth pre-pass: the scene's triangles into D32, reversed-Z (cleared to 0).

use std::sync::Arc;

use ash::vk;
use glam::Mat4;

use crate::error::Result;
use crate::scene::Scene;
use crate::shaders::scene_vert;
use crate::ssao::targets::DEPTH_FORMAT;
use crate::vk::commands::CommandPool;
use crate::vk::pass::{DepthOnlyPass, Geometry};
use crate::vk::record::Recorder;
use crate::vk::{upload, Buffer, Gpu, Image};

pub struct DepthPass {
    pass: DepthOnlyPass,
    vertices: Buffer,
    indices: Buffer,
    /// (first index, index count) of every draw.
    draws: Vec<(u32, u32)>,
}

impl DepthPass {
    pub fn new(gpu: &Arc<Gpu>, pool: &CommandPool, scene: &Scene) -> Result<DepthPass> {
        let positions: Vec<[f32; 3]> = scene.positions.iter().map(|p| p.to_array()).collect();
        Ok(DepthPass {
            pass: DepthOnlyPass::new(gpu, &scene_vert::SHADER, DEPTH_FORMAT, vk::SampleCountFlags::TYPE_1)?,
            vertices: upload::buffer(gpu, pool, "vertices", bytemuck::cast_slice(&positions), vk::BufferUsageFlags::VERTEX_BUFFER)?,
            indices: upload::buffer(gpu, pool, "indices", bytemuck::cast_slice(&scene.indices), vk::BufferUsageFlags::INDEX_BUFFER)?,
            // The loader checked every range against the index list.
            draws: scene.draws.iter().map(|d| (d.first_index, d.index_count)).collect(),
        })
    }

    pub fn record(&self, rec: &mut Recorder, depth: &Image, view_proj: Mat4) {
        let geometry = Geometry { vertices: &self.vertices, indices: &self.indices, draws: &self.draws };
        // Reversed-Z: the far plane is 0.
        self.pass.record(rec, depth, 0.0, &geometry, bytemuck::bytes_of(&view_proj.to_cols_array()));
    }
}
