//! Device-local copies of host data, through a staging buffer and a one-shot submit.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use super::commands::CommandPool;
use super::memory::{Buffer, Image};
use super::sync::{Barriers, State};
use super::Gpu;
use crate::error::Result;

pub fn buffer(gpu: &Arc<Gpu>, pool: &CommandPool, name: &str, data: &[u8], usage: vk::BufferUsageFlags) -> Result<Buffer> {
    let mut staging = Buffer::new(gpu, "staging", data.len() as u64, vk::BufferUsageFlags::TRANSFER_SRC, MemoryLocation::CpuToGpu)?;
    staging.mapped_mut().copy_from_slice(data);
    let buffer = Buffer::new(gpu, name, data.len() as u64, usage | vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuOnly)?;
    pool.run_once(|cmd| {
        let region = vk::BufferCopy { src_offset: 0, dst_offset: 0, size: data.len() as u64 };
        // SAFETY: cmd is recording; both buffers are live and large enough.
        unsafe { gpu.device.cmd_copy_buffer(cmd.raw(), staging.raw, buffer.raw, &[region]) };
        // A fence orders the host, not device memory: later submissions need the
        // copy made visible to them explicitly.
        Barriers::new().buffer(buffer.raw, State::TransferDst, State::AnyRead).record(&gpu.device, cmd);
        Ok(())
    })?;
    Ok(buffer)
}

/// Fills layer 0 of `image` with `data` (tightly packed texels); leaves it `to`.
pub fn image(gpu: &Arc<Gpu>, pool: &CommandPool, image: &Image, data: &[u8], to: State) -> Result<()> {
    image_levels(gpu, pool, image, &[data], to)
}

/// Fills the first `levels.len()` mip levels of layer 0 of `image`, level k from
/// `levels[k]` (tightly packed texels of that level's size); leaves it `to`.
pub fn image_levels(gpu: &Arc<Gpu>, pool: &CommandPool, image: &Image, levels: &[&[u8]], to: State) -> Result<()> {
    let total: usize = levels.iter().map(|l| l.len()).sum();
    let mut staging = Buffer::new(gpu, "staging", total as u64, vk::BufferUsageFlags::TRANSFER_SRC, MemoryLocation::CpuToGpu)?;
    let mut regions = Vec::with_capacity(levels.len());
    let mut offset = 0;
    for (k, data) in levels.iter().enumerate() {
        staging.mapped_mut()[offset..offset + data.len()].copy_from_slice(data);
        let extent = image.level_extent(k as u32);
        regions.push(
            vk::BufferImageCopy::default()
                .buffer_offset(offset as u64)
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: image.aspect,
                    mip_level: k as u32,
                    base_array_layer: 0,
                    layer_count: 1,
                })
                .image_extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 }),
        );
        offset += data.len();
    }
    pool.run_once(|cmd| {
        Barriers::new().discard(image, State::TransferDst).record(&gpu.device, cmd);
        // SAFETY: cmd is recording; the image is in TRANSFER_DST_OPTIMAL and the staging
        // buffer holds each level tightly packed at its region's offset.
        unsafe {
            gpu.device.cmd_copy_buffer_to_image(cmd.raw(), staging.raw, image.raw, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &regions);
        }
        Barriers::new().image(image, to).record(&gpu.device, cmd);
        Ok(())
    })
}
