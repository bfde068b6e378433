//! The on-screen text: mode, parameters and smoothed per-pass GPU times, drawn by the
//! renderer itself (an 8x8 bitmap font) over the frame, after the timed passes.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::error::Result;
use crate::shaders::overlay_frag;
use crate::vk::commands::CommandPool;
use crate::vk::pass::FullscreenPass;
use crate::vk::pipeline::FullscreenDesc;
use crate::vk::record::Recorder;
use crate::vk::{upload, Buffer, Gpu, Image};

/// The text grid of glsl/overlay.frag.
pub const COLS: usize = 100;
pub const ROWS: usize = 32;

pub struct Overlay {
    pass: FullscreenPass<overlay_frag::Program>,
    font: Buffer,
    /// One text buffer per frame in flight: a frame's text is never rewritten while the
    /// GPU may still read it.
    texts: Vec<Buffer>,
}

impl Overlay {
    pub fn new(gpu: &Arc<Gpu>, pool: &CommandPool, format: vk::Format, frames_in_flight: usize) -> Result<Overlay> {
        let desc = FullscreenDesc {
            fragment: &overlay_frag::SHADER,
            color_formats: &[format],
            blend: true,
            samples: vk::SampleCountFlags::TYPE_1,
            constants: &[],
            sampler: None,
            layered: false,
        };
        let glyphs: Vec<u8> = font8x8::legacy::BASIC_LEGACY.iter().flatten().copied().collect();
        let font = upload::buffer(gpu, pool, "font 8x8", &glyphs, vk::BufferUsageFlags::STORAGE_BUFFER)?;
        let texts = (0..frames_in_flight)
            .map(|_| {
                Buffer::new(gpu, "overlay text", (COLS * ROWS * 4) as u64, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::CpuToGpu)
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Overlay { pass: FullscreenPass::new(gpu, &desc)?, font, texts })
    }

    /// Lays `lines` out in frame slot `slot`'s grid (call once that slot's fence signalled).
    pub fn set_text(&mut self, slot: usize, lines: &[String]) {
        let mut grid = vec![0u32; COLS * ROWS];
        for (row, line) in lines.iter().take(ROWS).enumerate() {
            for (col, ch) in line.chars().take(COLS).enumerate() {
                grid[row * COLS + col] = if ch.is_ascii() { ch as u32 } else { u32::from(b'?') };
            }
        }
        self.texts[slot].mapped_mut().copy_from_slice(bytemuck::cast_slice(&grid));
    }

    /// Draws slot `slot`'s text over `target` (which holds the finished frame).
    pub fn record(&self, rec: &mut Recorder, slot: usize, target: &Image, scale: i32) {
        let bindings = overlay_frag::Bindings { font: self.font.storage(), text: self.texts[slot].storage() };
        self.pass.run(rec, bindings, &[target.output()], bytemuck::bytes_of(&scale));
    }
}
