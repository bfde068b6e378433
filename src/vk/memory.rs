//! GPU memory through gpu-allocator, and the owned `Buffer`, `Image` and `Sampler`.

use std::cell::Cell;
use std::sync::Arc;

use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

use super::sync::State;
use super::Gpu;
use crate::error::{Result, VkContext};

pub struct Buffer {
    gpu: Arc<Gpu>,
    pub raw: vk::Buffer,
    /// Bound at creation; taken (leaving the empty default) only to free it in `drop`.
    allocation: Allocation,
    pub size: u64,
}

impl Buffer {
    pub fn new(gpu: &Arc<Gpu>, name: &str, size: u64, usage: vk::BufferUsageFlags, location: MemoryLocation) -> Result<Buffer> {
        let info = vk::BufferCreateInfo::default().size(size.max(4)).usage(usage).sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: a valid create info on a live device.
        let raw = unsafe { gpu.device.create_buffer(&info, None) }.vk("vkCreateBuffer")?;
        // SAFETY: raw was just created on this device.
        let requirements = unsafe { gpu.device.get_buffer_memory_requirements(raw) };
        let mut buffer = Buffer { gpu: gpu.clone(), raw, allocation: Allocation::default(), size };
        let allocation = gpu.allocator().allocate(&AllocationCreateDesc {
            name,
            requirements,
            location,
            linear: true,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })?;
        // SAFETY: the allocation satisfies the buffer's requirements and is bound once.
        unsafe { gpu.device.bind_buffer_memory(raw, allocation.memory(), allocation.offset()) }.vk("vkBindBufferMemory")?;
        buffer.allocation = allocation;
        gpu.name(raw, name);
        Ok(buffer)
    }

    /// The mapped bytes of a host-visible buffer.
    pub fn mapped(&self) -> &[u8] {
        &self.allocation.mapped_slice().expect("buffer is host-visible")[..self.size as usize]
    }

    pub fn mapped_mut(&mut self) -> &mut [u8] {
        let size = self.size as usize;
        &mut self.allocation.mapped_slice_mut().expect("buffer is host-visible")[..size]
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        let allocation = std::mem::take(&mut self.allocation);
        if !allocation.is_null() {
            if let Err(e) = self.gpu.allocator().free(allocation) {
                log::error!("freeing a buffer's memory failed: {e}");
            }
        }
        // SAFETY: the GPU no longer uses the buffer: owners drop resources only after
        // the frames that used them have completed.
        unsafe { self.gpu.device.destroy_buffer(self.raw, None) };
    }
}

#[derive(Clone, Debug)]
pub struct ImageDesc {
    pub name: String,
    pub format: vk::Format,
    pub width: u32,
    pub height: u32,
    pub layers: u32,
    pub usage: vk::ImageUsageFlags,
}

impl ImageDesc {
    pub fn new(name: &str, format: vk::Format, width: u32, height: u32, usage: vk::ImageUsageFlags) -> ImageDesc {
        ImageDesc { name: name.into(), format, width, height, layers: 1, usage }
    }
    pub fn layers(mut self, layers: u32) -> ImageDesc {
        self.layers = layers;
        self
    }
}

/// A 2D (array) image with a view of all layers and, for arrays, one 2D view per layer.
/// It remembers the state each layer was last left in, so barriers know their source.
pub struct Image {
    gpu: Arc<Gpu>,
    pub raw: vk::Image,
    pub desc: ImageDesc,
    pub aspect: vk::ImageAspectFlags,
    pub view: vk::ImageView,
    pub layer_views: Vec<vk::ImageView>,
    allocation: Option<Allocation>,
    states: Vec<Cell<State>>,
    /// False for images someone else owns (a swapchain's): only the view is ours.
    owned: bool,
}

impl Image {
    /// Wraps an image owned elsewhere (a swapchain image) with a view and state tracking.
    pub fn borrowed(gpu: &Arc<Gpu>, raw: vk::Image, desc: ImageDesc) -> Result<Image> {
        let mut image = Image {
            gpu: gpu.clone(),
            raw,
            aspect: vk::ImageAspectFlags::COLOR,
            view: vk::ImageView::null(),
            layer_views: Vec::new(),
            allocation: None,
            states: vec![Cell::new(State::Undefined)],
            owned: false,
            desc,
        };
        image.view = image.create_view(vk::ImageViewType::TYPE_2D, 0, 1)?;
        Ok(image)
    }

    pub fn new(gpu: &Arc<Gpu>, desc: ImageDesc) -> Result<Image> {
        let aspect = if desc.format == vk::Format::D32_SFLOAT { vk::ImageAspectFlags::DEPTH } else { vk::ImageAspectFlags::COLOR };
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(desc.format)
            .extent(vk::Extent3D { width: desc.width, height: desc.height, depth: 1 })
            .mip_levels(1)
            .array_layers(desc.layers)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: a valid create info on a live device.
        let raw = unsafe { gpu.device.create_image(&info, None) }.vk("vkCreateImage")?;
        let mut image = Image {
            gpu: gpu.clone(),
            raw,
            aspect,
            view: vk::ImageView::null(),
            layer_views: Vec::new(),
            allocation: None,
            states: (0..desc.layers).map(|_| Cell::new(State::Undefined)).collect(),
            owned: true,
            desc,
        };
        // SAFETY: raw was just created on this device.
        let requirements = unsafe { gpu.device.get_image_memory_requirements(raw) };
        let allocation = gpu.allocator().allocate(&AllocationCreateDesc {
            name: &image.desc.name,
            requirements,
            location: MemoryLocation::GpuOnly,
            linear: false,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })?;
        // SAFETY: the allocation satisfies the image's requirements and is bound once.
        unsafe { gpu.device.bind_image_memory(raw, allocation.memory(), allocation.offset()) }.vk("vkBindImageMemory")?;
        image.allocation = Some(allocation);
        gpu.name(raw, &image.desc.name);

        let view_type = if image.desc.layers > 1 { vk::ImageViewType::TYPE_2D_ARRAY } else { vk::ImageViewType::TYPE_2D };
        image.view = image.create_view(view_type, 0, image.desc.layers)?;
        if image.desc.layers > 1 {
            for layer in 0..image.desc.layers {
                let v = image.create_view(vk::ImageViewType::TYPE_2D, layer, 1)?;
                image.layer_views.push(v);
            }
        }
        Ok(image)
    }

    fn create_view(&self, view_type: vk::ImageViewType, base_layer: u32, layers: u32) -> Result<vk::ImageView> {
        let info = vk::ImageViewCreateInfo::default()
            .image(self.raw)
            .view_type(view_type)
            .format(self.desc.format)
            .subresource_range(self.range(base_layer, layers));
        // SAFETY: the image is live and the range lies inside it.
        unsafe { self.gpu.device.create_image_view(&info, None) }.vk("vkCreateImageView")
    }

    pub fn range(&self, base_layer: u32, layers: u32) -> vk::ImageSubresourceRange {
        vk::ImageSubresourceRange {
            aspect_mask: self.aspect,
            base_mip_level: 0,
            level_count: 1,
            base_array_layer: base_layer,
            layer_count: layers,
        }
    }

    pub fn extent(&self) -> vk::Extent2D {
        vk::Extent2D { width: self.desc.width, height: self.desc.height }
    }

    /// The view of one layer (the whole-image view for a single-layer image).
    pub fn layer_view(&self, layer: u32) -> vk::ImageView {
        if self.desc.layers == 1 {
            self.view
        } else {
            self.layer_views[layer as usize]
        }
    }

    pub fn state(&self, layer: u32) -> State {
        self.states[layer as usize].get()
    }

    pub(crate) fn set_state(&self, layer: u32, state: State) {
        self.states[layer as usize].set(state);
    }

    pub fn memory_size(&self) -> u64 {
        self.allocation.as_ref().map_or(0, |a| a.size())
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        // SAFETY: the GPU no longer uses the image or its views (see Buffer's drop).
        unsafe {
            for &v in self.layer_views.iter().chain(std::iter::once(&self.view)) {
                if v != vk::ImageView::null() {
                    self.gpu.device.destroy_image_view(v, None);
                }
            }
        }
        if let Some(a) = self.allocation.take() {
            if let Err(e) = self.gpu.allocator().free(a) {
                log::error!("freeing an image's memory failed: {e}");
            }
        }
        if self.owned {
            // SAFETY: as above.
            unsafe { self.gpu.device.destroy_image(self.raw, None) };
        }
    }
}

pub struct Sampler {
    gpu: Arc<Gpu>,
    pub raw: vk::Sampler,
}

impl Sampler {
    /// Nearest filtering; `repeat` wraps (the 4x4 jitter texture), otherwise clamps.
    pub fn nearest(gpu: &Arc<Gpu>, repeat: bool) -> Result<Sampler> {
        let mode = if repeat { vk::SamplerAddressMode::REPEAT } else { vk::SamplerAddressMode::CLAMP_TO_EDGE };
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(vk::Filter::NEAREST)
            .min_filter(vk::Filter::NEAREST)
            .mipmap_mode(vk::SamplerMipmapMode::NEAREST)
            .address_mode_u(mode)
            .address_mode_v(mode)
            .address_mode_w(mode)
            .max_lod(0.0);
        // SAFETY: a valid create info on a live device.
        let raw = unsafe { gpu.device.create_sampler(&info, None) }.vk("vkCreateSampler")?;
        Ok(Sampler { gpu: gpu.clone(), raw })
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        // SAFETY: no recorded work that uses the sampler is pending.
        unsafe { self.gpu.device.destroy_sampler(self.raw, None) };
    }
}

/// Device-local copies of host data, through a staging buffer and a one-shot submit.
pub mod upload {
    use super::*;
    use crate::vk::commands::CommandPool;
    use crate::vk::sync::Barriers;

    pub fn buffer(gpu: &Arc<Gpu>, pool: &CommandPool, name: &str, data: &[u8], usage: vk::BufferUsageFlags) -> Result<Buffer> {
        let mut staging = Buffer::new(gpu, "staging", data.len() as u64, vk::BufferUsageFlags::TRANSFER_SRC, MemoryLocation::CpuToGpu)?;
        staging.mapped_mut().copy_from_slice(data);
        let buffer = Buffer::new(gpu, name, data.len() as u64, usage | vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuOnly)?;
        pool.run_once(|cmd| {
            let region = vk::BufferCopy { src_offset: 0, dst_offset: 0, size: data.len() as u64 };
            // SAFETY: cmd is recording; both buffers are live and large enough.
            unsafe { gpu.device.cmd_copy_buffer(cmd, staging.raw, buffer.raw, &[region]) };
            // A fence orders the host, not device memory: later submissions need the
            // copy made visible to them explicitly.
            Barriers::new().buffer(&buffer, State::TransferDst, State::AnyRead).record(&gpu.device, cmd);
            Ok(())
        })?;
        Ok(buffer)
    }

    /// Fills layer 0 of `image` with `data` (tightly packed texels); leaves it `to`.
    pub fn image(gpu: &Arc<Gpu>, pool: &CommandPool, image: &Image, data: &[u8], to: State) -> Result<()> {
        let mut staging = Buffer::new(gpu, "staging", data.len() as u64, vk::BufferUsageFlags::TRANSFER_SRC, MemoryLocation::CpuToGpu)?;
        staging.mapped_mut().copy_from_slice(data);
        pool.run_once(|cmd| {
            Barriers::new().discard(image, State::TransferDst).record(&gpu.device, cmd);
            let region = vk::BufferImageCopy::default()
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: image.aspect,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: 1,
                })
                .image_extent(vk::Extent3D { width: image.desc.width, height: image.desc.height, depth: 1 });
            // SAFETY: cmd is recording; the image is in TRANSFER_DST_OPTIMAL and the
            // staging buffer holds one tightly packed layer.
            unsafe {
                gpu.device.cmd_copy_buffer_to_image(cmd, staging.raw, image.raw, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &[region]);
            }
            Barriers::new().image(image, to).record(&gpu.device, cmd);
            Ok(())
        })
    }
}
