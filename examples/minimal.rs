//! The library as a dependency of another renderer, with nothing of this project's
//! program: `deinterleaved-ssao` built with `default-features = false`, this crate's own
//! Vulkan instance and device through the re-exported `ash`, its own memory with no
//! allocator at all, and a depth buffer it made itself (a floor, a wall and a sphere,
//! ray-cast on the CPU into reversed-Z D32 depth with an infinite far plane). It records
//! the AO stage into its command buffer, reads the AO back, checks that the sphere's
//! contact with the floor is darker than the open wall, and writes the AO as a PGM image.
//!
//! ```sh
//! cargo run --release --no-default-features --example minimal -- [--validate] [--size 320x240] [--output ao.pgm]
//! ```
//!
//! With `--validate` the Khronos validation layer runs with synchronization validation, and
//! any message it reports fails the run.

use std::ffi::{c_void, CStr};
use std::sync::atomic::{AtomicUsize, Ordering};

use deinterleaved_ssao::api::{
    required_features, AoContext, AoDesc, AoFrame, AoInputs, AoOutput, EnabledFeatures, ExternalDevice, ImageInfo, ImageState, InputImage,
    REQUIRED_DEVICE_EXTENSIONS,
};
use deinterleaved_ssao::ash::{self, vk};

#[path = "shared/mod.rs"]
mod shared;

const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
const AO_FORMAT: vk::Format = vk::Format::R8_UNORM;

static MESSAGES: AtomicUsize = AtomicUsize::new(0);

type Result<T> = std::result::Result<T, String>;

fn main() {
    let result = shared::parse_args("minimal-ao.pgm").and_then(|args| run(&args));
    shared::exit(result, MESSAGES.load(Ordering::SeqCst))
}

unsafe extern "system" fn on_message(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    _user: *mut c_void,
) -> vk::Bool32 {
    if severity.intersects(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
        // SAFETY: the layer passes a valid callback structure, its message a C string.
        let message = unsafe { data.as_ref() }.filter(|d| !d.p_message.is_null()).map(|d| unsafe { CStr::from_ptr(d.p_message) });
        eprintln!("validation: {}", message.map(|m| m.to_string_lossy()).unwrap_or_default());
        MESSAGES.fetch_add(1, Ordering::SeqCst);
    }
    vk::FALSE
}

fn vk_err(call: &'static str) -> impl Fn(vk::Result) -> String {
    move |e| format!("{call} failed: {e}")
}

/// The loader, the instance and its debug messenger.
struct Instance {
    entry: ash::Entry,
    instance: ash::Instance,
    messenger: Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
}

impl Instance {
    fn new(validate: bool) -> Result<Instance> {
        // SAFETY: loading the system's Vulkan loader, as any Vulkan program does.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| format!("cannot load Vulkan: {e}"))?;
        let app = vk::ApplicationInfo::default().api_version(vk::API_VERSION_1_3);
        let layers = [c"VK_LAYER_KHRONOS_validation".as_ptr()];
        let extensions = [ash::ext::debug_utils::NAME.as_ptr()];
        let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
        let mut info = vk::InstanceCreateInfo::default().application_info(&app);
        if validate {
            info = info.enabled_layer_names(&layers).enabled_extension_names(&extensions).push_next(&mut features);
        }
        // SAFETY: a valid create info whose pointers outlive the call.
        let instance = unsafe { entry.create_instance(&info, None) }.map_err(vk_err("vkCreateInstance"))?;
        let mut owned = Instance { entry, instance, messenger: None };
        if validate {
            let debug = ash::ext::debug_utils::Instance::new(&owned.entry, &owned.instance);
            let info = vk::DebugUtilsMessengerCreateInfoEXT::default()
                .message_severity(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR)
                .message_type(vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION | vk::DebugUtilsMessageTypeFlagsEXT::GENERAL)
                .pfn_user_callback(Some(on_message));
            // SAFETY: the instance was created with the debug-utils extension.
            let messenger = unsafe { debug.create_debug_utils_messenger(&info, None) }.map_err(vk_err("vkCreateDebugUtilsMessengerEXT"))?;
            owned.messenger = Some((debug, messenger));
        }
        Ok(owned)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the device made from it is gone (Context drops its device first).
        unsafe {
            if let Some((debug, messenger)) = self.messenger.take() {
                debug.destroy_debug_utils_messenger(messenger, None);
            }
            self.instance.destroy_instance(None);
        }
    }
}

/// The device, with the queue and what it was created with.
struct Device {
    device: ash::Device,
    physical: vk::PhysicalDevice,
    family: u32,
    queue: vk::Queue,
    enabled: EnabledFeatures,
}

impl Device {
    /// The first Vulkan 1.3 device with a graphics + compute queue, with what the AO stage
    /// needs enabled.
    fn new(instance: &ash::Instance) -> Result<Device> {
        // SAFETY: queries on a live instance.
        let physicals = unsafe { instance.enumerate_physical_devices() }.map_err(vk_err("vkEnumeratePhysicalDevices"))?;
        let chosen = physicals.into_iter().find_map(|p| {
            // SAFETY: p comes from this instance.
            let (props, families) =
                unsafe { (instance.get_physical_device_properties(p), instance.get_physical_device_queue_family_properties(p)) };
            let family = families.iter().position(|f| f.queue_flags.contains(vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE))?;
            (props.api_version >= vk::API_VERSION_1_3).then_some((p, family as u32))
        });
        let (physical, family) = chosen.ok_or("no Vulkan 1.3 device with a graphics and compute queue")?;
        let priorities = [1.0f32];
        let queues = [vk::DeviceQueueCreateInfo::default().queue_family_index(family).queue_priorities(&priorities)];
        let extensions: Vec<*const i8> = REQUIRED_DEVICE_EXTENSIONS.iter().map(|e| e.as_ptr()).collect();
        let (mut f12, mut f13) = required_features();
        // The compute backends' storage images, where the device has the feature.
        // SAFETY: a query on this instance's device.
        let offered = unsafe { instance.get_physical_device_features(physical) };
        let f10 = vk::PhysicalDeviceFeatures::default()
            .shader_storage_image_extended_formats(offered.shader_storage_image_extended_formats == vk::TRUE);
        let info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queues)
            .enabled_extension_names(&extensions)
            .enabled_features(&f10)
            .push_next(&mut f12)
            .push_next(&mut f13);
        // SAFETY: `info` and everything it points to is alive and well formed, as the
        // vkCreateDevice call below needs it to be.
        let enabled = unsafe { EnabledFeatures::of(&info) };
        // SAFETY: the physical device is this instance's (a device that lacks what is asked
        // makes vkCreateDevice fail, which is reported).
        let device = unsafe { instance.create_device(physical, &info, None) }.map_err(vk_err("vkCreateDevice"))?;
        // SAFETY: queue 0 of this family was asked for.
        let queue = unsafe { device.get_device_queue(family, 0) };
        Ok(Device { device, physical, family, queue, enabled })
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: every object made from the device is gone (their owners borrow the
        // context, so they dropped first), and the device is idle after the wait.
        unsafe {
            let _ = self.device.device_wait_idle();
            self.device.destroy_device(None);
        }
    }
}

/// This program's Vulkan: the device drops before the instance (field order).
struct Context {
    device: Device,
    instance: Instance,
}

impl Context {
    fn new(validate: bool) -> Result<Context> {
        let instance = Instance::new(validate)?;
        Ok(Context { device: Device::new(&instance.instance)?, instance })
    }

    fn d(&self) -> &ash::Device {
        &self.device.device
    }

    fn external(&self) -> ExternalDevice<'_> {
        ExternalDevice {
            entry: &self.instance.entry,
            instance: &self.instance.instance,
            api_version: vk::API_VERSION_1_3,
            physical_device: self.device.physical,
            device: &self.device.device,
            queue_family_index: self.device.family,
            queue: self.device.queue,
            enabled: self.device.enabled,
        }
    }

    fn memory_type(&self, bits: u32, flags: vk::MemoryPropertyFlags) -> Result<u32> {
        // SAFETY: a query on this instance's device.
        let props = unsafe { self.instance.instance.get_physical_device_memory_properties(self.device.physical) };
        (0..props.memory_type_count)
            .find(|&i| bits & (1 << i) != 0 && props.memory_types[i as usize].property_flags.contains(flags))
            .ok_or_else(|| format!("no memory type with {flags:?}"))
    }
}

/// An image with its memory and its view of all of it.
struct OwnedImage<'a> {
    context: &'a Context,
    image: vk::Image,
    memory: vk::DeviceMemory,
    view: vk::ImageView,
    info: ImageInfo,
}

impl<'a> OwnedImage<'a> {
    fn new(context: &'a Context, format: vk::Format, (w, h): (u32, u32), usage: vk::ImageUsageFlags) -> Result<OwnedImage<'a>> {
        let d = context.d();
        let info = shared::image_2d(format, (w, h), usage);
        // SAFETY: a valid create info on a live device.
        let image = unsafe { d.create_image(&info, None) }.map_err(vk_err("vkCreateImage"))?;
        let mut owned = OwnedImage {
            context,
            image,
            memory: vk::DeviceMemory::null(),
            view: vk::ImageView::null(),
            info: ImageInfo::new(&info, &vk::ImageViewCreateInfo::default()),
        };
        // SAFETY: the image was just made on this device.
        let needs = unsafe { d.get_image_memory_requirements(image) };
        let alloc = vk::MemoryAllocateInfo::default()
            .allocation_size(needs.size)
            .memory_type_index(context.memory_type(needs.memory_type_bits, vk::MemoryPropertyFlags::DEVICE_LOCAL)?);
        // SAFETY: a valid allocation info; the memory is bound once and freed in drop.
        owned.memory = unsafe { d.allocate_memory(&alloc, None) }.map_err(vk_err("vkAllocateMemory"))?;
        // SAFETY: memory of a type the image allows, large enough, bound once.
        unsafe { d.bind_image_memory(image, owned.memory, 0) }.map_err(vk_err("vkBindImageMemory"))?;
        let aspect = if format == DEPTH_FORMAT { vk::ImageAspectFlags::DEPTH } else { vk::ImageAspectFlags::COLOR };
        let view_info = vk::ImageViewCreateInfo::default()
            .image(image)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(format)
            .subresource_range(vk::ImageSubresourceRange::default().aspect_mask(aspect).level_count(1).layer_count(1));
        // SAFETY: a view of this live image, bound to memory.
        owned.view = unsafe { d.create_image_view(&view_info, None) }.map_err(vk_err("vkCreateImageView"))?;
        owned.info = ImageInfo::new(&info, &view_info);
        Ok(owned)
    }

    fn input(&self, state: ImageState) -> InputImage {
        InputImage { image: self.image, view: self.view, state, info: self.info }
    }
}

impl Drop for OwnedImage<'_> {
    fn drop(&mut self) {
        let d = self.context.d();
        // SAFETY: the device is idle (the run waits for its fence before anything drops).
        unsafe {
            d.destroy_image_view(self.view, None);
            d.destroy_image(self.image, None);
            d.free_memory(self.memory, None);
        }
    }
}

/// A host-visible, coherent buffer, mapped.
struct HostBuffer<'a> {
    context: &'a Context,
    buffer: vk::Buffer,
    memory: vk::DeviceMemory,
    size: u64,
}

impl<'a> HostBuffer<'a> {
    fn new(context: &'a Context, size: u64, usage: vk::BufferUsageFlags) -> Result<HostBuffer<'a>> {
        let d = context.d();
        let info = vk::BufferCreateInfo::default().size(size).usage(usage);
        // SAFETY: a valid create info on a live device.
        let buffer = unsafe { d.create_buffer(&info, None) }.map_err(vk_err("vkCreateBuffer"))?;
        let mut owned = HostBuffer { context, buffer, memory: vk::DeviceMemory::null(), size };
        // SAFETY: the buffer was just made on this device.
        let needs = unsafe { d.get_buffer_memory_requirements(buffer) };
        let flags = vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT;
        let alloc = vk::MemoryAllocateInfo::default()
            .allocation_size(needs.size)
            .memory_type_index(context.memory_type(needs.memory_type_bits, flags)?);
        // SAFETY: a valid allocation info; freed in drop.
        owned.memory = unsafe { d.allocate_memory(&alloc, None) }.map_err(vk_err("vkAllocateMemory"))?;
        // SAFETY: host-visible memory of a type the buffer allows, bound once.
        unsafe { d.bind_buffer_memory(buffer, owned.memory, 0) }.map_err(vk_err("vkBindBufferMemory"))?;
        Ok(owned)
    }

    /// Runs `f` over the mapped bytes.
    fn with_mapped<T>(&self, f: impl FnOnce(&mut [u8]) -> T) -> Result<T> {
        let d = self.context.d();
        // SAFETY: host-visible memory, not mapped elsewhere, and not in use by the GPU now.
        let ptr = unsafe { d.map_memory(self.memory, 0, self.size, vk::MemoryMapFlags::empty()) }.map_err(vk_err("vkMapMemory"))?;
        // SAFETY: the mapping covers `size` bytes and lives until unmap below.
        let bytes = unsafe { std::slice::from_raw_parts_mut(ptr.cast::<u8>(), self.size as usize) };
        let value = f(bytes);
        // SAFETY: mapped above; the slice is gone.
        unsafe { d.unmap_memory(self.memory) };
        Ok(value)
    }
}

impl Drop for HostBuffer<'_> {
    fn drop(&mut self) {
        let d = self.context.d();
        // SAFETY: the device is idle (see OwnedImage's drop).
        unsafe {
            d.destroy_buffer(self.buffer, None);
            d.free_memory(self.memory, None);
        }
    }
}

fn run(args: &shared::Args) -> Result<()> {
    let (w, h) = args.size;
    let context = Context::new(args.validate)?;
    let desc = AoDesc { width: w, height: h, ..AoDesc::default() };
    // SAFETY: the context's handles are live, made as ExternalDevice says, and outlive the
    // AO context (it drops first, being declared later).
    let ao = unsafe { AoContext::new(&context.external(), &desc) }.map_err(|e| e.to_string())?;
    use vk::ImageUsageFlags as U;
    let depth = OwnedImage::new(&context, DEPTH_FORMAT, (w, h), U::SAMPLED | U::TRANSFER_DST)?;
    let output = OwnedImage::new(&context, AO_FORMAT, (w, h), U::SAMPLED | U::COLOR_ATTACHMENT | U::TRANSFER_SRC)?;
    let pixels = u64::from(w) * u64::from(h);
    let staging = HostBuffer::new(&context, pixels * 4, vk::BufferUsageFlags::TRANSFER_SRC)?;
    let readback = HostBuffer::new(&context, pixels, vk::BufferUsageFlags::TRANSFER_DST)?;
    let depth_texels = shared::reversed_depth((w, h));
    staging.with_mapped(|bytes| {
        for (texel, d) in bytes.chunks_exact_mut(4).zip(&depth_texels) {
            texel.copy_from_slice(&d.to_le_bytes());
        }
    })?;

    let d = context.d();
    let pool_info = vk::CommandPoolCreateInfo::default().queue_family_index(context.device.family);
    // SAFETY: a valid create info; the pool is destroyed below, after the fence wait.
    let pool = unsafe { d.create_command_pool(&pool_info, None) }.map_err(vk_err("vkCreateCommandPool"))?;
    let recorded = record_and_run(&context, pool, &ao, (&depth, &output), (&staging, &readback));
    // SAFETY: the submission finished (or never started) before record_and_run returned.
    unsafe { d.destroy_command_pool(pool, None) };
    recorded?;
    drop(ao);

    let ao_bytes = readback.with_mapped(|bytes| bytes.to_vec())?;
    shared::write_pgm(&args.output, (w, h), &ao_bytes)?;
    println!("wrote {}", args.output);
    shared::check(&ao_bytes, (w, h))
}

/// One command buffer: upload the depth, the AO stage, copy the AO out; submitted and
/// waited for.
fn record_and_run(
    context: &Context,
    pool: vk::CommandPool,
    ao: &AoContext,
    (depth, output): (&OwnedImage, &OwnedImage),
    (staging, readback): (&HostBuffer, &HostBuffer),
) -> Result<()> {
    use vk::{AccessFlags2 as A, ImageLayout as L, PipelineStageFlags2 as S};
    let d = context.d();
    let (w, h) = (depth.info.width, depth.info.height);
    let alloc = vk::CommandBufferAllocateInfo::default().command_pool(pool).level(vk::CommandBufferLevel::PRIMARY).command_buffer_count(1);
    // SAFETY: a live pool of this device, used by this thread only.
    let cmd = unsafe { d.allocate_command_buffers(&alloc) }.map_err(vk_err("vkAllocateCommandBuffers"))?[0];
    let begin = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
    let region = |aspect| {
        vk::BufferImageCopy::default()
            .image_subresource(vk::ImageSubresourceLayers::default().aspect_mask(aspect).layer_count(1))
            .image_extent(vk::Extent3D { width: w, height: h, depth: 1 })
    };
    let barrier = |barriers: &[vk::ImageMemoryBarrier2]| {
        let info = vk::DependencyInfo::default().image_memory_barriers(barriers);
        // SAFETY: cmd is recording; each barrier names a live image of this device.
        unsafe { d.cmd_pipeline_barrier2(cmd, &info) };
    };
    // SAFETY: a fresh command buffer of this device.
    unsafe { d.begin_command_buffer(cmd, &begin) }.map_err(vk_err("vkBeginCommandBuffer"))?;
    let depth_aspect = vk::ImageAspectFlags::DEPTH;
    barrier(&[shared::image_barrier(
        depth.image,
        depth_aspect,
        (S::NONE, A::NONE, L::UNDEFINED),
        (S::COPY, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL),
    )]);
    // SAFETY: cmd is recording; the staging buffer holds w * h depth texels; the image is in
    // TRANSFER_DST_OPTIMAL.
    unsafe { d.cmd_copy_buffer_to_image(cmd, staging.buffer, depth.image, L::TRANSFER_DST_OPTIMAL, &[region(depth_aspect)]) };
    let shaders = S::FRAGMENT_SHADER | S::COMPUTE_SHADER;
    barrier(&[shared::image_barrier(
        depth.image,
        depth_aspect,
        (S::COPY, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL),
        (shaders, A::SHADER_SAMPLED_READ, L::SHADER_READ_ONLY_OPTIMAL),
    )]);
    let inputs =
        AoInputs { depth: depth.input(ImageState::ShaderReadOnly), far_depth: None, normals: None, velocity: None, radiance: None };
    let frame = AoFrame::new(shared::projection());
    // SAFETY: cmd is recording outside any rendering, from a pool of the context's family;
    // the images are live, described by the create infos they were made with, and outlive
    // the submission, which is waited for before the AO context drops.
    unsafe { ao.record(cmd, &inputs, AoOutput::External(output.input(ImageState::Undefined)), &frame) }.map_err(|e| e.to_string())?;
    // The AO is shader-readable now; a copy waits for those stages, then reads it.
    let color = vk::ImageAspectFlags::COLOR;
    barrier(&[shared::image_barrier(
        output.image,
        color,
        (shaders, A::SHADER_SAMPLED_READ, L::SHADER_READ_ONLY_OPTIMAL),
        (S::COPY, A::TRANSFER_READ, L::TRANSFER_SRC_OPTIMAL),
    )]);
    // SAFETY: cmd is recording; the image is in TRANSFER_SRC_OPTIMAL, the buffer holds w * h bytes.
    unsafe { d.cmd_copy_image_to_buffer(cmd, output.image, L::TRANSFER_SRC_OPTIMAL, readback.buffer, &[region(color)]) };
    let to_host = [vk::BufferMemoryBarrier2::default()
        .src_stage_mask(S::COPY)
        .src_access_mask(A::TRANSFER_WRITE)
        .dst_stage_mask(S::HOST)
        .dst_access_mask(A::HOST_READ)
        .buffer(readback.buffer)
        .size(vk::WHOLE_SIZE)];
    // SAFETY: cmd is recording; the buffer is live.
    unsafe { d.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().buffer_memory_barriers(&to_host)) };
    // SAFETY: cmd was begun above.
    unsafe { d.end_command_buffer(cmd) }.map_err(vk_err("vkEndCommandBuffer"))?;
    // SAFETY: a valid create info.
    let fence = unsafe { d.create_fence(&vk::FenceCreateInfo::default(), None) }.map_err(vk_err("vkCreateFence"))?;
    let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
    let submit = [vk::SubmitInfo2::default().command_buffer_infos(&cmds)];
    // SAFETY: the command buffer is fully recorded; the queue is this device's.
    let result = unsafe { d.queue_submit2(context.device.queue, &submit, fence) }
        .map_err(vk_err("vkQueueSubmit2"))
        // SAFETY: the fence was just submitted.
        .and_then(|_| unsafe { d.wait_for_fences(&[fence], true, 60_000_000_000) }.map_err(vk_err("vkWaitForFences")));
    // SAFETY: the fence is signalled, or the submission failed: nothing uses it now. A
    // failed submission may still run, so the device drains before its objects go.
    unsafe {
        if result.is_err() {
            let _ = d.device_wait_idle();
        }
        d.destroy_fence(fence, None);
    }
    result
}
