//! The depth pre-pass: the scene's triangles into D32, reversed-Z (cleared to 0).

use std::sync::Arc;

use ash::vk;
use glam::Mat4;

use super::{set_viewport, Recorder};
use crate::error::Result;
use crate::scene::{DrawRange, Scene};
use crate::vk::commands::CommandPool;
use crate::vk::memory::upload;
use crate::vk::pipeline::Pipeline;
use crate::vk::sync::State;
use crate::vk::{Buffer, Gpu, Image};

pub struct DepthPass {
    pipeline: Pipeline,
    vertices: Buffer,
    indices: Buffer,
    draws: Vec<DrawRange>,
}

impl DepthPass {
    pub fn new(gpu: &Arc<Gpu>, pool: &CommandPool, scene: &Scene) -> Result<DepthPass> {
        let positions: Vec<[f32; 3]> = scene.positions.iter().map(|p| p.to_array()).collect();
        Ok(DepthPass {
            pipeline: Pipeline::scene_depth(gpu)?,
            vertices: upload::buffer(gpu, pool, "vertices", bytemuck::cast_slice(&positions), vk::BufferUsageFlags::VERTEX_BUFFER)?,
            indices: upload::buffer(gpu, pool, "indices", bytemuck::cast_slice(&scene.indices), vk::BufferUsageFlags::INDEX_BUFFER)?,
            draws: scene.draws.clone(),
        })
    }

    pub fn record(&self, rec: &mut Recorder, depth: &Image, view_proj: Mat4) {
        rec.barriers.discard(depth, State::DepthAttachment);
        rec.barriers.record(&rec.gpu.device, rec.cmd);
        let attachment = vk::RenderingAttachmentInfo::default()
            .image_view(depth.view)
            .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 0.0, stencil: 0 } });
        let extent = depth.extent();
        let info = vk::RenderingInfo::default()
            .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
            .layer_count(1)
            .depth_attachment(&attachment);
        let d = &rec.gpu.device;
        // SAFETY: cmd is recording; the depth image is in DEPTH_ATTACHMENT_OPTIMAL; the
        // buffers are live and every draw range lies inside the index buffer.
        unsafe {
            d.cmd_begin_rendering(rec.cmd, &info);
            set_viewport(d, rec.cmd, extent);
            self.pipeline.bind(rec.cmd);
            self.pipeline.push_constants(rec.cmd, bytemuck::bytes_of(&view_proj.to_cols_array()));
            d.cmd_bind_vertex_buffers(rec.cmd, 0, &[self.vertices.raw], &[0]);
            d.cmd_bind_index_buffer(rec.cmd, self.indices.raw, 0, vk::IndexType::UINT32);
            for draw in &self.draws {
                d.cmd_draw_indexed(rec.cmd, draw.index_count, 1, draw.first_index, 0, 0);
            }
            d.cmd_end_rendering(rec.cmd);
        }
    }
}
