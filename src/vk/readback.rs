//! Image to host memory, for tests, PNGs and screenshots.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use super::commands::CommandPool;
use super::memory::{texel_size, Buffer, Image};
use super::record::Recorder;
use super::sync::{Contents, Part, State};
use super::Gpu;
use crate::error::Result;

/// Records a copy of one layer of `image` into a new host-visible buffer, tightly packed,
/// row by row, readable by the host once the submission has completed. The image is left
/// in `TransferSrc`.
pub fn record_copy(rec: &mut Recorder, image: &Image, layer: u32) -> Result<Buffer> {
    let texel = texel_size(image.desc.format);
    let size = u64::from(image.desc.width) * u64::from(image.desc.height) * u64::from(texel);
    let buffer = Buffer::new(rec.gpu, "readback", size, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?;
    rec.transition(image, &Part { levels: 0..1, layers: layer..layer + 1 }, State::TransferSrc, Contents::Keep);
    rec.flush();
    let region = vk::BufferImageCopy::default()
        .image_subresource(vk::ImageSubresourceLayers { aspect_mask: image.aspect, mip_level: 0, base_array_layer: layer, layer_count: 1 })
        .image_extent(vk::Extent3D { width: image.desc.width, height: image.desc.height, depth: 1 });
    // SAFETY: cmd is recording; the image is in TRANSFER_SRC_OPTIMAL (barrier above) and the
    // buffer holds exactly one tightly packed layer.
    unsafe { rec.gpu.device.cmd_copy_image_to_buffer(rec.cmd.raw(), image.raw, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, buffer.raw, &[region]) };
    rec.barriers.buffer(buffer.raw, State::TransferDst, State::HostRead);
    Ok(buffer)
}

/// Copies one layer of `image` into host memory (see `record_copy`) and waits for it.
pub fn read_layer(gpu: &Arc<Gpu>, pool: &CommandPool, image: &Image, layer: u32) -> Result<Vec<u8>> {
    let buffer = pool.run_once(|cmd| {
        let mut rec = Recorder::new(gpu, cmd, None);
        let buffer = record_copy(&mut rec, image, layer)?;
        rec.flush();
        Ok(buffer)
    })?;
    Ok(buffer.mapped().to_vec())
}

/// `read_layer` as f32 values (R32F or D32 images).
pub fn read_f32(gpu: &Arc<Gpu>, pool: &CommandPool, image: &Image, layer: u32) -> Result<Vec<f32>> {
    let bytes = read_layer(gpu, pool, image, layer)?;
    Ok(bytemuck::pod_collect_to_vec(&bytes))
}

/// `read_layer` of an RG16F image as (r, g) pairs.
pub fn read_rg16f(gpu: &Arc<Gpu>, pool: &CommandPool, image: &Image, layer: u32) -> Result<Vec<[f32; 2]>> {
    let bytes = read_layer(gpu, pool, image, layer)?;
    let half = |b: &[u8]| half::f16::from_le_bytes([b[0], b[1]]).to_f32();
    Ok(bytes.chunks_exact(4).map(|c| [half(&c[0..2]), half(&c[2..4])]).collect())
}

/// `read_layer` of an RGBA16F image as its texels.
pub fn read_rgba16f(gpu: &Arc<Gpu>, pool: &CommandPool, image: &Image, layer: u32) -> Result<Vec<[f32; 4]>> {
    let bytes = read_layer(gpu, pool, image, layer)?;
    let half = |b: &[u8]| half::f16::from_le_bytes([b[0], b[1]]).to_f32();
    Ok(bytes.chunks_exact(8).map(|c| [half(&c[0..2]), half(&c[2..4]), half(&c[4..6]), half(&c[6..8])]).collect())
}

/// `read_layer` of a 16-bit single-channel image (R16_UINT) as its texels.
pub fn read_u16(gpu: &Arc<Gpu>, pool: &CommandPool, image: &Image, layer: u32) -> Result<Vec<u16>> {
    let bytes = read_layer(gpu, pool, image, layer)?;
    Ok(bytes.chunks_exact(2).map(|c| u16::from_le_bytes([c[0], c[1]])).collect())
}

/// `read_layer` of a depth image's depth aspect (or an R32F image) as values in [0, 1]:
/// D32 and R32F as they are, D24 (the low 24 bits of each 32-bit texel) and D16 scaled
/// from their integers.
pub fn read_depth(gpu: &Arc<Gpu>, pool: &CommandPool, image: &Image, layer: u32) -> Result<Vec<f32>> {
    let bytes = read_layer(gpu, pool, image, layer)?;
    Ok(match image.desc.format {
        vk::Format::D24_UNORM_S8_UINT => {
            bytes.chunks_exact(4).map(|c| (u32::from_le_bytes([c[0], c[1], c[2], c[3]]) & 0xFF_FFFF) as f32 / 16_777_215.0).collect()
        }
        vk::Format::D16_UNORM => bytes.chunks_exact(2).map(|c| f32::from(u16::from_le_bytes([c[0], c[1]])) / 65_535.0).collect(),
        _ => bytemuck::pod_collect_to_vec(&bytes),
    })
}
