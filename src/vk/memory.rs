//! GPU memory through gpu-allocator, and the owned `Buffer`, `Image` and `Sampler`.

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Arc;

use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

use super::live::Live;
use super::sync::{Part, State, SubresourceStates, Tracked};
use super::Gpu;
use crate::error::{Result, VkContext};

pub struct Buffer {
    _live: Live,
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
        let mut buffer = Buffer { _live: Live::new(), gpu: gpu.clone(), raw, allocation: Allocation::default(), size };
        // Owned by the buffer before it is bound, so that a failed bind frees it too.
        buffer.allocation = gpu.allocator().allocate(&AllocationCreateDesc {
            name,
            requirements,
            location,
            linear: true,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })?;
        // SAFETY: the allocation satisfies the buffer's requirements, is bound once, and its
        // memory outlives the buffer (both go in Drop, the buffer first).
        unsafe { gpu.device.bind_buffer_memory(raw, buffer.allocation.memory(), buffer.allocation.offset()) }.vk("vkBindBufferMemory")?;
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
    /// Mip levels (level k is `max(1, size >> k)`).
    pub levels: u32,
    pub samples: vk::SampleCountFlags,
    pub usage: vk::ImageUsageFlags,
    /// Viewed as an array (with a view per layer) even with one layer, for a shader that
    /// samples it as an array whatever the count (the per-sample images, one sample or more).
    pub force_array: bool,
}

impl ImageDesc {
    pub fn new(name: &str, format: vk::Format, width: u32, height: u32, usage: vk::ImageUsageFlags) -> ImageDesc {
        ImageDesc {
            name: name.into(),
            format,
            width,
            height,
            layers: 1,
            levels: 1,
            samples: vk::SampleCountFlags::TYPE_1,
            usage,
            force_array: false,
        }
    }

    /// `layers` layers, viewed as an array even when there is one.
    pub fn array(mut self, layers: u32) -> ImageDesc {
        self.layers = layers;
        self.force_array = true;
        self
    }

    /// Whether its whole view is an array view.
    pub fn arrayed(&self) -> bool {
        self.layers > 1 || self.force_array
    }

    pub fn layers(mut self, layers: u32) -> ImageDesc {
        self.layers = layers;
        self
    }

    /// `levels` mip levels, at most as many as the size allows.
    pub fn levels(mut self, levels: u32) -> ImageDesc {
        self.levels = Self::levels_for((self.width, self.height), levels);
        self
    }

    /// How many of `levels` mip levels an image of `width` x `height` has: at most as many
    /// as halving it allows.
    pub fn levels_for((width, height): (u32, u32), levels: u32) -> u32 {
        levels.clamp(1, 32 - width.max(height).max(1).leading_zeros())
    }

    pub fn samples(mut self, samples: vk::SampleCountFlags) -> ImageDesc {
        self.samples = samples;
        self
    }

    /// Bytes of its texels, every layer, level and sample.
    pub fn bytes(&self) -> u64 {
        let texel = u64::from(texel_size(self.format));
        let per_layer: u64 = (0..self.levels).map(|k| u64::from((self.width >> k).max(1)) * u64::from((self.height >> k).max(1))).sum();
        per_layer * texel * u64::from(self.layers) * u64::from(self.samples.as_raw())
    }
}

/// Bytes of one texel of `format` (those this renderer uses; 16, the widest, otherwise).
pub fn texel_size(format: vk::Format) -> u32 {
    match format {
        vk::Format::R8G8B8A8_UNORM | vk::Format::B8G8R8A8_UNORM | vk::Format::B8G8R8A8_SRGB | vk::Format::R8G8B8A8_SRGB => 4,
        vk::Format::R32_SFLOAT | vk::Format::D32_SFLOAT | vk::Format::R16G16_SFLOAT | vk::Format::D24_UNORM_S8_UINT => 4,
        vk::Format::R16_SFLOAT | vk::Format::R16_UINT | vk::Format::D16_UNORM => 2,
        vk::Format::R8_UNORM => 1,
        vk::Format::R16G16B16A16_SFLOAT | vk::Format::R32G32_SFLOAT => 8,
        _ => 16,
    }
}

/// The aspect a view of `format` shows: depth for depth formats, else colour.
pub fn aspect_of(format: vk::Format) -> vk::ImageAspectFlags {
    match format {
        vk::Format::D16_UNORM | vk::Format::D32_SFLOAT | vk::Format::X8_D24_UNORM_PACK32 => vk::ImageAspectFlags::DEPTH,
        vk::Format::D16_UNORM_S8_UINT | vk::Format::D24_UNORM_S8_UINT | vk::Format::D32_SFLOAT_S8_UINT => vk::ImageAspectFlags::DEPTH,
        _ => vk::ImageAspectFlags::COLOR,
    }
}

/// A 2D (array) image with a view of everything, and where it has several, one 2D view per
/// layer and one view per mip level. It remembers the state each (level, layer) was last
/// left in, so barriers know their source.
pub struct Image {
    _live: Live,
    gpu: Arc<Gpu>,
    pub raw: vk::Image,
    pub desc: ImageDesc,
    pub aspect: vk::ImageAspectFlags,
    pub view: vk::ImageView,
    layer_views: Vec<vk::ImageView>,
    level_views: Vec<vk::ImageView>,
    allocation: Option<Allocation>,
    states: SubresourceStates,
    /// Where it shares its memory with another image (`Image::new_aliased`): which of the
    /// two last used it, and its own number. Using it after the other makes its contents
    /// undefined: its states start again from `State::Unknown`.
    alias: Option<(Arc<AtomicU8>, u8)>,
    /// False for images someone else owns (a swapchain's): only the view is ours.
    owned: bool,
    /// False where the views are someone else's too (an application's input).
    owns_views: bool,
}

impl Image {
    /// Bytes of device memory bound to it (0 for an image owned elsewhere).
    pub fn bound_bytes(&self) -> u64 {
        self.allocation.as_ref().map_or(0, Allocation::size)
    }

    /// Wraps an image owned elsewhere (a swapchain image) with a view and state tracking.
    pub fn borrowed(gpu: &Arc<Gpu>, raw: vk::Image, desc: ImageDesc) -> Result<Image> {
        let mut image = Image {
            _live: Live::new(),
            gpu: gpu.clone(),
            raw,
            aspect: vk::ImageAspectFlags::COLOR,
            view: vk::ImageView::null(),
            layer_views: Vec::new(),
            level_views: Vec::new(),
            allocation: None,
            alias: None,
            states: SubresourceStates::new(1, 1),
            owned: false,
            owns_views: true,
            desc,
        };
        image.view = image.create_view(vk::ImageViewType::TYPE_2D, &image.whole())?;
        Ok(image)
    }

    /// Wraps an application's image and its view of everything (single level and layer),
    /// last left in `state`: nothing is created, and nothing is destroyed on drop.
    ///
    /// # Safety
    /// `raw` and `view` must be an image of `gpu`'s device and a view of all of it, made as
    /// `desc` describes, left in `state`, and alive as long as the wrapper and any command
    /// recorded with it.
    pub unsafe fn external(gpu: &Arc<Gpu>, raw: vk::Image, view: vk::ImageView, desc: ImageDesc, state: State) -> Image {
        Image {
            _live: Live::new(),
            gpu: gpu.clone(),
            raw,
            aspect: aspect_of(desc.format),
            view,
            layer_views: Vec::new(),
            level_views: Vec::new(),
            allocation: None,
            alias: None,
            states: SubresourceStates::all(1, 1, state),
            owned: false,
            owns_views: false,
            desc,
        }
    }

    /// The state its first subresource was last left in (an application's input, after a
    /// frame: what it hands back).
    pub fn state(&self) -> State {
        self.states.get(0, 0)
    }

    pub fn new(gpu: &Arc<Gpu>, desc: ImageDesc) -> Result<Image> {
        let mut image = Image::unbound(gpu, desc)?;
        // SAFETY: raw was just created on this device.
        let requirements = unsafe { gpu.device.get_image_memory_requirements(image.raw) };
        image.bind_new(requirements)?;
        image.make_views()?;
        Ok(image)
    }

    /// Two images in one allocation, for images no frame uses at the same time (the first
    /// is read for the last time before the second is first written): whichever of them is
    /// used starts from `State::Unknown` where the other was used since, so its barrier
    /// waits for every earlier command and discards what the memory held. Where the device
    /// cannot place both in one kind of memory, each gets its own.
    pub fn new_aliased(gpu: &Arc<Gpu>, first: ImageDesc, second: ImageDesc) -> Result<(Image, Image)> {
        let (mut a, mut b) = (Image::unbound(gpu, first)?, Image::unbound(gpu, second)?);
        // SAFETY: both were just created on this device.
        let (ra, rb) = unsafe { (gpu.device.get_image_memory_requirements(a.raw), gpu.device.get_image_memory_requirements(b.raw)) };
        let memory_type_bits = ra.memory_type_bits & rb.memory_type_bits;
        if memory_type_bits == 0 {
            a.bind_new(ra)?;
            b.bind_new(rb)?;
        } else {
            let both = vk::MemoryRequirements { size: ra.size.max(rb.size), alignment: ra.alignment.max(rb.alignment), memory_type_bits };
            let (memory, offset) = a.bind_new(both)?;
            // SAFETY: the allocation satisfies both images' requirements (the larger size and
            // alignment, a memory type both allow); `a` owns it, and frees it only when it
            // goes, with `b` beside it in the same set of images.
            unsafe { gpu.device.bind_image_memory(b.raw, memory, offset) }.vk("vkBindImageMemory")?;
            let owner = Arc::new(AtomicU8::new(0));
            a.alias = Some((owner.clone(), 0));
            b.alias = Some((owner, 1));
        }
        a.make_views()?;
        b.make_views()?;
        Ok((a, b))
    }

    /// The image, created and not yet bound to memory.
    fn unbound(gpu: &Arc<Gpu>, desc: ImageDesc) -> Result<Image> {
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(desc.format)
            .extent(vk::Extent3D { width: desc.width, height: desc.height, depth: 1 })
            .mip_levels(desc.levels)
            .array_layers(desc.layers)
            .samples(desc.samples)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: a valid create info on a live device.
        let raw = unsafe { gpu.device.create_image(&info, None) }.vk("vkCreateImage")?;
        gpu.name(raw, &desc.name);
        Ok(Image {
            _live: Live::new(),
            gpu: gpu.clone(),
            raw,
            aspect: aspect_of(desc.format),
            view: vk::ImageView::null(),
            layer_views: Vec::new(),
            level_views: Vec::new(),
            allocation: None,
            alias: None,
            states: SubresourceStates::new(desc.levels, desc.layers),
            owned: true,
            owns_views: true,
            desc,
        })
    }

    /// Memory of `requirements` of its own, bound: its memory and offset.
    fn bind_new(&mut self, requirements: vk::MemoryRequirements) -> Result<(vk::DeviceMemory, u64)> {
        // Owned by the image before it is bound, so that a failed bind frees it too.
        let allocation = self.allocation.insert(self.gpu.allocator().allocate(&AllocationCreateDesc {
            name: &self.desc.name,
            requirements,
            location: MemoryLocation::GpuOnly,
            linear: false,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })?);
        // SAFETY: the allocation's memory handle is live while the allocation is.
        let (memory, offset) = (unsafe { allocation.memory() }, allocation.offset());
        // SAFETY: the allocation satisfies the image's requirements, is bound once, and its
        // memory outlives the image (see Drop).
        unsafe { self.gpu.device.bind_image_memory(self.raw, memory, offset) }.vk("vkBindImageMemory")?;
        Ok((memory, offset))
    }

    /// Its view of everything, and of each layer and each level where it has several.
    fn make_views(&mut self) -> Result<()> {
        let (layers, levels) = (self.desc.layers, self.desc.levels);
        let array = if self.desc.arrayed() { vk::ImageViewType::TYPE_2D_ARRAY } else { vk::ImageViewType::TYPE_2D };
        self.view = self.create_view(array, &self.whole())?;
        if self.desc.arrayed() {
            for layer in 0..layers {
                let v = self.create_view(vk::ImageViewType::TYPE_2D, &Part { levels: 0..levels, layers: layer..layer + 1 })?;
                self.layer_views.push(v);
            }
        }
        if levels > 1 {
            for level in 0..levels {
                let v = self.create_view(array, &Part { levels: level..level + 1, layers: 0..layers })?;
                self.level_views.push(v);
            }
        }
        Ok(())
    }

    /// Whether it shares its memory with another image.
    pub fn aliased(&self) -> bool {
        self.alias.is_some()
    }

    fn create_view(&self, view_type: vk::ImageViewType, part: &Part) -> Result<vk::ImageView> {
        let info = vk::ImageViewCreateInfo::default()
            .image(self.raw)
            .view_type(view_type)
            .format(self.desc.format)
            .subresource_range(self.range(part));
        // SAFETY: the image is live and the range lies inside it.
        unsafe { self.gpu.device.create_image_view(&info, None) }.vk("vkCreateImageView")
    }

    pub fn range(&self, part: &Part) -> vk::ImageSubresourceRange {
        vk::ImageSubresourceRange {
            aspect_mask: self.aspect,
            base_mip_level: part.levels.start,
            level_count: part.levels.end - part.levels.start,
            base_array_layer: part.layers.start,
            layer_count: part.layers.end - part.layers.start,
        }
    }

    /// All levels and layers.
    pub fn whole(&self) -> Part {
        Part { levels: 0..self.desc.levels, layers: 0..self.desc.layers }
    }

    pub fn extent(&self) -> vk::Extent2D {
        vk::Extent2D { width: self.desc.width, height: self.desc.height }
    }

    /// The size of mip level `level`.
    pub fn level_extent(&self, level: u32) -> vk::Extent2D {
        vk::Extent2D { width: (self.desc.width >> level).max(1), height: (self.desc.height >> level).max(1) }
    }

    /// The view of one layer, all its levels (the whole-image view for a single-layer image).
    pub fn layer_view(&self, layer: u32) -> vk::ImageView {
        if self.layer_views.is_empty() {
            self.view
        } else {
            self.layer_views[layer as usize]
        }
    }

    /// The view of one mip level, all its layers (the whole-image view for one level).
    pub fn level_view(&self, level: u32) -> vk::ImageView {
        if self.desc.levels == 1 {
            self.view
        } else {
            self.level_views[level as usize]
        }
    }

    pub fn memory_size(&self) -> u64 {
        self.allocation.as_ref().map_or(0, |a| a.size())
    }
}

impl Tracked for Image {
    fn raw(&self) -> vk::Image {
        self.raw
    }

    fn whole(&self) -> Part {
        Image::whole(self)
    }

    fn subresources(&self, part: &Part) -> vk::ImageSubresourceRange {
        self.range(part)
    }

    fn states(&self) -> &SubresourceStates {
        // Asked for its states is about to be used: where the other image of its memory was
        // used since, nothing of what this one held or how it was laid out survives.
        if let Some((owner, me)) = &self.alias {
            if owner.swap(*me, Ordering::AcqRel) != *me {
                self.states.reset(State::Unknown);
            }
        }
        &self.states
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        // SAFETY: the GPU no longer uses the image or its views (see Buffer's drop).
        unsafe {
            for &v in self.layer_views.iter().chain(&self.level_views).chain(std::iter::once(&self.view)) {
                if v != vk::ImageView::null() && self.owns_views {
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
    _live: Live,
    gpu: Arc<Gpu>,
    pub raw: vk::Sampler,
}

impl Sampler {
    /// Nearest filtering, clamped to the edge: what every texelFetch input is bound with.
    pub fn nearest(gpu: &Arc<Gpu>) -> Result<Sampler> {
        Self::new(gpu, (vk::Filter::NEAREST, vk::SamplerMipmapMode::NEAREST), vk::SamplerAddressMode::CLAMP_TO_EDGE, 0.0)
    }

    /// Trilinear filtering, repeating: what a scene's textures are sampled with (glTF's
    /// default sampler), over every mip level.
    pub fn trilinear_repeat(gpu: &Arc<Gpu>) -> Result<Sampler> {
        Self::new(gpu, (vk::Filter::LINEAR, vk::SamplerMipmapMode::LINEAR), vk::SamplerAddressMode::REPEAT, vk::LOD_CLAMP_NONE)
    }

    fn new(gpu: &Arc<Gpu>, (filter, mipmap): (vk::Filter, vk::SamplerMipmapMode), mode: vk::SamplerAddressMode, max_lod: f32) -> Result<Sampler> {
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(filter)
            .min_filter(filter)
            .mipmap_mode(mipmap)
            .address_mode_u(mode)
            .address_mode_v(mode)
            .address_mode_w(mode)
            .max_lod(max_lod);
        // SAFETY: a valid create info on a live device.
        let raw = unsafe { gpu.device.create_sampler(&info, None) }.vk("vkCreateSampler")?;
        Ok(Sampler { _live: Live::new(), gpu: gpu.clone(), raw })
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        // SAFETY: no recorded work that uses the sampler is pending.
        unsafe { self.gpu.device.destroy_sampler(self.raw, None) };
    }
}
