//! egui's triangles drawn into an image that already holds a frame (the viewer's panel over
//! the swapchain image), through `egui-ash-renderer` on this device's allocator.
//!
//! Texture frees are deferred per frame slot: egui frees a texture once the frame that
//! last drew it has been built, but the GPU may still be reading it until that slot's
//! fence signals.

use std::sync::Arc;

use ash::vk;
use egui_ash_renderer::{DynamicRendering, Options, Renderer};

use super::commands::CommandPool;
use super::record::Recorder;
use super::sync::Contents;
use super::{Gpu, Image};
use crate::error::{Error, Result};

/// What one egui frame asks to draw: its tessellated shapes and texture changes.
pub struct UiFrame {
    pub primitives: Vec<egui::ClippedPrimitive>,
    pub textures: egui::TexturesDelta,
    pub pixels_per_point: f32,
}

pub struct EguiPass {
    /// Dropped first: it frees its buffers and textures through the allocator and device
    /// that `gpu` keeps alive.
    renderer: Renderer,
    /// Texture uploads (egui-ash-renderer submits and waits for them itself).
    pool: CommandPool,
    /// Per frame slot, the textures to free once that slot's previous frame has finished.
    pending_free: Vec<Vec<egui::TextureId>>,
    gpu: Arc<Gpu>,
}

fn panel_error(what: &str, e: impl std::fmt::Display) -> Error {
    Error::Window(format!("the panel's renderer: {what}: {e}"))
}

impl EguiPass {
    pub fn new(gpu: &Arc<Gpu>, format: vk::Format, frames_in_flight: usize) -> Result<EguiPass> {
        let srgb = matches!(format, vk::Format::B8G8R8A8_SRGB | vk::Format::R8G8B8A8_SRGB);
        let options = Options { in_flight_frames: frames_in_flight, srgb_framebuffer: srgb, ..Options::default() };
        let rendering = DynamicRendering { color_attachment_format: format, depth_attachment_format: None };
        let renderer = Renderer::with_gpu_allocator(gpu.shared_allocator(), gpu.device.clone(), rendering, options)
            .map_err(|e| panel_error("creating it", e))?;
        Ok(EguiPass { renderer, pool: CommandPool::new(gpu)?, pending_free: vec![Vec::new(); frames_in_flight], gpu: gpu.clone() })
    }

    /// Draws `frame` over `target` (which holds the finished picture) in slot `slot`, whose
    /// previous frame has completed.
    pub fn record(&mut self, rec: &mut Recorder, slot: usize, target: &Image, frame: UiFrame) -> Result<()> {
        let freed = std::mem::take(&mut self.pending_free[slot]);
        self.renderer.free_textures(&freed).map_err(|e| panel_error("freeing textures", e))?;
        self.renderer.set_textures(self.gpu.queue, self.pool.raw, &frame.textures.set).map_err(|e| panel_error("uploading textures", e))?;
        self.pending_free[slot] = frame.textures.free;
        if frame.primitives.is_empty() {
            return Ok(()); // a hidden panel: nothing to draw, the frame left as it is
        }
        let view = rec.declare_attachments(&[target.output()], Contents::Keep)[0];
        rec.flush();
        let extent = target.extent();
        let color = [vk::RenderingAttachmentInfo::default()
            .image_view(view)
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::LOAD)
            .store_op(vk::AttachmentStoreOp::STORE)];
        let info = vk::RenderingInfo::default()
            .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
            .layer_count(1)
            .color_attachments(&color);
        // SAFETY: cmd is recording outside any rendering; the target is in
        // COLOR_ATTACHMENT_OPTIMAL (the barrier flushed above).
        unsafe { self.gpu.device.cmd_begin_rendering(rec.cmd.raw(), &info) };
        let drawn = self.renderer.cmd_draw(rec.cmd.raw(), extent, frame.pixels_per_point, &frame.primitives);
        // SAFETY: ends the rendering begun above, on the same command buffer.
        unsafe { self.gpu.device.cmd_end_rendering(rec.cmd.raw()) };
        drawn.map_err(|e| panel_error("drawing", e))
    }
}

impl Drop for EguiPass {
    fn drop(&mut self) {
        // The renderer's buffers and textures may be in use by a frame still in flight.
        if let Err(e) = self.gpu.wait_idle() {
            self.gpu.log_teardown("waiting before the panel's renderer goes", &e);
        }
    }
}
