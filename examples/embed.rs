//! Deinterleaved SSAO in a renderer of your own: a complete small ash program that makes its
//! own instance, device and gpu-allocator, rasterises the default scene's depth its own
//! way (D24S8, standard Z, a finite far plane: not this project's convention), hands the
//! depth to `deinterleaved_ssao::api::AoContext`, composites the AO over a flat colour and
//! writes a PNG.
//!
//! ```sh
//! cargo run --release --example embed -- --output e.png [--size 1280x720] [--validate] [--ao-only]
//! ```

use std::cell::RefCell;
use std::ffi::{c_void, CStr};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use anyhow::{bail, Context as _, Result};
use ash::vk;
use deinterleaved_ssao::api::{
    self, AoContext, AoDesc, AoFrame, AoInputs, AoOutput, DepthDesc, DepthFormat, ImageInfo, ImageState, InputImage, Projection,
    ZConvention,
};
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme, Allocator, AllocatorCreateDesc};
use gpu_allocator::MemoryLocation;

const DEPTH_FORMAT: vk::Format = vk::Format::D24_UNORM_S8_UINT;
const AO_FORMAT: vk::Format = vk::Format::R8_UNORM;
/// The composite: AO times this colour.
const ALBEDO: [f32; 3] = [0.85, 0.80, 0.72];

static VALIDATION_MESSAGES: AtomicUsize = AtomicUsize::new(0);

struct Args {
    output: std::path::PathBuf,
    size: (u32, u32),
    validate: bool,
    ao_only: bool,
    device: Option<String>,
}

fn parse_args() -> Result<Args> {
    let mut args = Args { output: "embed.png".into(), size: (1280, 720), validate: false, ao_only: false, device: None };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        match a.as_str() {
            "--output" => args.output = it.next().context("--output needs a path")?.into(),
            "--size" => {
                let s = it.next().context("--size needs WxH")?;
                args.size = deinterleaved_ssao::cli::parse_size(&s).map_err(anyhow::Error::msg)?;
            }
            "--device" => args.device = Some(it.next().context("--device needs a name")?),
            "--validate" => args.validate = true,
            "--ao-only" => args.ao_only = true,
            other => bail!("unknown argument {other:?} (--output FILE, --size WxH, --device NAME, --validate, --ao-only)"),
        }
    }
    Ok(args)
}

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

unsafe extern "system" fn on_message(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    _user: *mut c_void,
) -> vk::Bool32 {
    if severity.intersects(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
        // SAFETY: the layer passes a valid callback struct whose message is a C string.
        let message = unsafe { data.as_ref() }.filter(|d| !d.p_message.is_null()).map(|d| unsafe { CStr::from_ptr(d.p_message) });
        eprintln!("validation: {}", message.map(|m| m.to_string_lossy()).unwrap_or_default());
        VALIDATION_MESSAGES.fetch_add(1, Ordering::SeqCst);
    }
    vk::FALSE
}

/// A Vulkan object the engine made, destroyed when the engine goes.
enum Object {
    Image(vk::Image),
    View(vk::ImageView),
    Buffer(vk::Buffer),
    Pipeline(vk::Pipeline),
    Layout(vk::PipelineLayout),
    Pool(vk::CommandPool),
    Fence(vk::Fence),
}

/// One of our images with its view, and how both were made (what the AO library checks).
struct AppImage {
    image: vk::Image,
    view: vk::ImageView,
    info: ImageInfo,
}

impl AppImage {
    fn input(&self, state: ImageState) -> InputImage {
        InputImage { image: self.image, view: self.view, state, info: self.info }
    }
}

/// A buffer and the index of its memory among the engine's allocations.
#[derive(Clone, Copy)]
struct Buffer {
    raw: vk::Buffer,
    memory: usize,
}

/// Everything this "engine" owns: every object it made (destroyed in reverse order of
/// creation, whichever way the program ends) and then the device and instance.
struct Engine {
    entry: ash::Entry,
    instance: ash::Instance,
    debug: Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    physical: vk::PhysicalDevice,
    device: ash::Device,
    family: u32,
    queue: vk::Queue,
    /// What the device was created with, for the AO library.
    enabled: api::EnabledFeatures,
    /// Our own allocator, for our own images (the library allocates its own).
    allocator: Option<Arc<Mutex<Allocator>>>,
    objects: RefCell<Vec<Object>>,
    memory: RefCell<Vec<Allocation>>,
}

impl Engine {
    fn new(args: &Args) -> Result<Engine> {
        // SAFETY: loading the system's Vulkan loader.
        let entry = unsafe { ash::Entry::load() }.context("no Vulkan loader")?;
        let app = vk::ApplicationInfo::default().application_name(c"embed").api_version(vk::API_VERSION_1_3);
        let layers = [c"VK_LAYER_KHRONOS_validation".as_ptr()];
        let extensions = [ash::ext::debug_utils::NAME.as_ptr()];
        let sync_validation = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&sync_validation);
        let mut info = vk::InstanceCreateInfo::default().application_info(&app);
        if args.validate {
            info = info.enabled_layer_names(&layers).enabled_extension_names(&extensions).push_next(&mut features);
        }
        // SAFETY: the create info points at locals that outlive the call.
        let instance = unsafe { entry.create_instance(&info, None) }.context("vkCreateInstance")?;
        let debug = if args.validate {
            let loader = ash::ext::debug_utils::Instance::new(&entry, &instance);
            let info = vk::DebugUtilsMessengerCreateInfoEXT::default()
                .message_severity(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING)
                .message_type(vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION | vk::DebugUtilsMessageTypeFlagsEXT::GENERAL)
                .pfn_user_callback(Some(on_message));
            // SAFETY: a live instance; the callback is a plain function.
            Some((loader.clone(), unsafe { loader.create_debug_utils_messenger(&info, None) }.context("debug messenger")?))
        } else {
            None
        };
        // SAFETY: enumeration on a live instance.
        let physicals = unsafe { instance.enumerate_physical_devices() }?;
        let wanted = args.device.as_deref().map(str::to_lowercase);
        let (physical, family) = physicals
            .iter()
            .find_map(|&p| {
                // SAFETY: queries on a physical device of this instance.
                let props = unsafe { instance.get_physical_device_properties(p) };
                let name = props.device_name_as_c_str().map(|n| n.to_string_lossy().to_lowercase()).unwrap_or_default();
                if wanted.as_ref().is_some_and(|w| !name.contains(w.as_str())) {
                    return None;
                }
                // SAFETY: as above.
                let families = unsafe { instance.get_physical_device_queue_family_properties(p) };
                let flags = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
                families.iter().position(|f| f.queue_flags.contains(flags)).map(|i| (p, i as u32))
            })
            .with_context(|| match &args.device {
                Some(name) => format!("no Vulkan device named like {name:?} has a graphics and compute queue"),
                None => "no Vulkan device has a graphics and compute queue".into(),
            })?;
        // SAFETY: as above.
        let supported = unsafe { instance.get_physical_device_features(physical) };
        let storage_formats = supported.shader_storage_image_extended_formats == vk::TRUE;
        // What the AO library needs, chained into our own device's creation.
        let (mut f12, mut f13) = api::required_features();
        let features = vk::PhysicalDeviceFeatures::default().shader_storage_image_extended_formats(storage_formats);
        let extensions: Vec<*const i8> = api::REQUIRED_DEVICE_EXTENSIONS.iter().map(|e| e.as_ptr()).collect();
        let priorities = [1.0];
        let queues = [vk::DeviceQueueCreateInfo::default().queue_family_index(family).queue_priorities(&priorities)];
        let info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queues)
            .enabled_extension_names(&extensions)
            .enabled_features(&features)
            .push_next(&mut f12)
            .push_next(&mut f13);
        // SAFETY: the info and what it points at are alive and well formed.
        let enabled = unsafe { api::EnabledFeatures::of(&info) };
        // SAFETY: a physical device of this instance; the info points at live locals.
        let device = unsafe { instance.create_device(physical, &info, None) }.context("vkCreateDevice")?;
        // SAFETY: the queue was requested above.
        let queue = unsafe { device.get_device_queue(family, 0) };
        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: instance.clone(),
            device: device.clone(),
            physical_device: physical,
            debug_settings: Default::default(),
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        })?;
        Ok(Engine {
            entry,
            instance,
            debug,
            physical,
            device,
            family,
            queue,
            enabled,
            allocator: Some(Arc::new(Mutex::new(allocator))),
            objects: RefCell::default(),
            memory: RefCell::default(),
        })
    }

    /// Keeps `object` for destruction with the engine.
    fn own(&self, object: Object) {
        self.objects.borrow_mut().push(object);
    }

    /// Allocates memory for `requirements`, kept (and freed) by the engine.
    fn allocate(&self, requirements: vk::MemoryRequirements, location: MemoryLocation, linear: bool) -> Result<usize> {
        let allocation = self.allocator().allocate(&AllocationCreateDesc {
            name: "embed",
            requirements,
            location,
            linear,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })?;
        let mut memory = self.memory.borrow_mut();
        memory.push(allocation);
        Ok(memory.len() - 1)
    }

    /// The mapped bytes of a host-visible buffer.
    fn mapped<T>(&self, buffer: Buffer, f: impl FnOnce(&mut [u8]) -> T) -> Result<T> {
        let mut memory = self.memory.borrow_mut();
        Ok(f(memory[buffer.memory].mapped_slice_mut().context("a host-visible buffer")?))
    }

    fn allocator(&self) -> std::sync::MutexGuard<'_, Allocator> {
        self.allocator.as_ref().expect("the allocator lives until drop").lock().unwrap_or_else(|p| p.into_inner())
    }

    fn buffer(&self, size: u64, usage: vk::BufferUsageFlags, location: MemoryLocation) -> Result<Buffer> {
        let info = vk::BufferCreateInfo::default().size(size).usage(usage);
        // SAFETY: a valid create info on our device.
        let raw = unsafe { self.device.create_buffer(&info, None) }?;
        self.own(Object::Buffer(raw));
        // SAFETY: the buffer was just created.
        let requirements = unsafe { self.device.get_buffer_memory_requirements(raw) };
        let memory = self.allocate(requirements, location, true)?;
        let a = &self.memory.borrow()[memory];
        // SAFETY: fresh memory that satisfies the requirements.
        unsafe { self.device.bind_buffer_memory(raw, a.memory(), a.offset()) }?;
        Ok(Buffer { raw, memory })
    }

    fn image(&self, format: vk::Format, (w, h): (u32, u32), usage: vk::ImageUsageFlags, aspect: vk::ImageAspectFlags) -> Result<AppImage> {
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D { width: w, height: h, depth: 1 })
            .mip_levels(1)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .usage(usage);
        // SAFETY: a valid create info on our device.
        let image = unsafe { self.device.create_image(&info, None) }?;
        self.own(Object::Image(image));
        // SAFETY: the image was just created.
        let requirements = unsafe { self.device.get_image_memory_requirements(image) };
        let memory = self.allocate(requirements, MemoryLocation::GpuOnly, false)?;
        let a = &self.memory.borrow()[memory];
        // SAFETY: fresh memory that satisfies the requirements.
        unsafe { self.device.bind_image_memory(image, a.memory(), a.offset()) }?;
        let range =
            vk::ImageSubresourceRange { aspect_mask: aspect, base_mip_level: 0, level_count: 1, base_array_layer: 0, layer_count: 1 };
        let view_info =
            vk::ImageViewCreateInfo::default().image(image).view_type(vk::ImageViewType::TYPE_2D).format(format).subresource_range(range);
        // SAFETY: a view of the image just made.
        let view = unsafe { self.device.create_image_view(&view_info, None) }?;
        self.own(Object::View(view));
        Ok(AppImage { image, view, info: ImageInfo::new(&info, &view_info) })
    }
}

impl Drop for Engine {
    fn drop(&mut self) {
        // SAFETY: after the wait nothing uses our objects; each is destroyed once, in
        // reverse order of creation, then its memory, then the device.
        unsafe {
            let _ = self.device.device_wait_idle();
            for object in self.objects.take().into_iter().rev() {
                match object {
                    Object::Image(o) => self.device.destroy_image(o, None),
                    Object::View(o) => self.device.destroy_image_view(o, None),
                    Object::Buffer(o) => self.device.destroy_buffer(o, None),
                    Object::Pipeline(o) => self.device.destroy_pipeline(o, None),
                    Object::Layout(o) => self.device.destroy_pipeline_layout(o, None),
                    Object::Pool(o) => self.device.destroy_command_pool(o, None),
                    Object::Fence(o) => self.device.destroy_fence(o, None),
                }
            }
            for allocation in self.memory.take() {
                let _ = self.allocator().free(allocation);
            }
            drop(self.allocator.take());
            self.device.destroy_device(None);
            if let Some((loader, messenger)) = self.debug.take() {
                loader.destroy_debug_utils_messenger(messenger, None);
            }
            self.instance.destroy_instance(None);
        }
    }
}

fn run() -> Result<()> {
    let args = parse_args()?;
    let (w, h) = args.size;
    let engine = Engine::new(&args)?;
    let scene = deinterleaved_ssao::scene::load(&deinterleaved_ssao::scene::default_scene_path())?;
    let camera = scene.default_camera();
    let d = &engine.device;

    // The AO context on our device (it allocates its own memory, beside our allocator's):
    // made first, so that a size it refuses is refused before we make images of that size
    // ourselves.
    let external = api::ExternalDevice {
        entry: &engine.entry,
        instance: &engine.instance,
        physical_device: engine.physical,
        device: &engine.device,
        queue_family_index: engine.family,
        queue: engine.queue,
        api_version: vk::API_VERSION_1_3,
        enabled: engine.enabled,
    };
    let desc = AoDesc {
        width: w,
        height: h,
        depth: DepthDesc { format: DepthFormat::D24UnormS8Uint, z: ZConvention::Standard },
        output_format: AO_FORMAT,
        ..AoDesc::default()
    };
    // SAFETY: our handles stay alive until the context is dropped (it is declared after
    // the engine, so it goes first); the device was made with the library's required
    // extensions and features.
    let context = unsafe { AoContext::new(&external, &desc) }?;

    // Our depth pre-pass: D24S8, standard Z (cleared to 1, LESS passes), far plane at the
    // camera's far distance.
    let projection = Projection::Perspective { fov_y: camera.fov_y_deg.to_radians(), near: camera.near, far: camera.far, infinite: false };
    let view_proj = glam::Mat4::from_cols_array_2d(&projection.columns(w as f32 / h as f32, ZConvention::Standard)) * camera.view();
    let usage = vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::SAMPLED;
    let depth = engine.image(DEPTH_FORMAT, (w, h), usage, vk::ImageAspectFlags::DEPTH)?;
    let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_SRC;
    let ao = engine.image(AO_FORMAT, (w, h), usage, vk::ImageAspectFlags::COLOR)?;
    let positions: Vec<f32> = scene.positions.iter().flat_map(|p| p.to_array()).collect();
    let positions: &[u8] = bytemuck::cast_slice(&positions);
    let indices: &[u8] = bytemuck::cast_slice(&scene.indices);
    let vertex_buffer = engine.buffer(positions.len() as u64, vk::BufferUsageFlags::VERTEX_BUFFER, MemoryLocation::CpuToGpu)?;
    let index_buffer = engine.buffer(indices.len() as u64, vk::BufferUsageFlags::INDEX_BUFFER, MemoryLocation::CpuToGpu)?;
    engine.mapped(vertex_buffer, |m| m[..positions.len()].copy_from_slice(positions))?;
    engine.mapped(index_buffer, |m| m[..indices.len()].copy_from_slice(indices))?;
    let readback_size = u64::from(w) * u64::from(h);
    let readback = engine.buffer(readback_size, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?;
    let (pipeline, layout) = depth_pipeline(&engine)?;

    let pool_info = vk::CommandPoolCreateInfo::default().queue_family_index(engine.family);
    // SAFETY: plain object creation on our device.
    let pool = unsafe { d.create_command_pool(&pool_info, None) }?;
    engine.own(Object::Pool(pool));
    let alloc = vk::CommandBufferAllocateInfo::default().command_pool(pool).level(vk::CommandBufferLevel::PRIMARY).command_buffer_count(1);
    // SAFETY: as above.
    let cmd = unsafe { d.allocate_command_buffers(&alloc) }?[0];
    // SAFETY: recording a fresh command buffer; every handle used is live.
    unsafe {
        d.begin_command_buffer(cmd, &vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT))?;
        let depth_range =
            vk::ImageSubresourceRange { aspect_mask: vk::ImageAspectFlags::DEPTH, level_count: 1, layer_count: 1, ..Default::default() };
        let to_attachment = vk::ImageMemoryBarrier2::default()
            .dst_stage_mask(vk::PipelineStageFlags2::EARLY_FRAGMENT_TESTS | vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS)
            .dst_access_mask(vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_READ)
            .old_layout(vk::ImageLayout::UNDEFINED)
            .new_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
            .image(depth.image)
            .subresource_range(depth_range);
        d.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&[to_attachment]));
        let attachment = vk::RenderingAttachmentInfo::default()
            .image_view(depth.view)
            .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 } });
        let area = vk::Rect2D { offset: vk::Offset2D::default(), extent: vk::Extent2D { width: w, height: h } };
        d.cmd_begin_rendering(cmd, &vk::RenderingInfo::default().render_area(area).layer_count(1).depth_attachment(&attachment));
        d.cmd_set_viewport(cmd, 0, &[vk::Viewport { x: 0.0, y: 0.0, width: w as f32, height: h as f32, min_depth: 0.0, max_depth: 1.0 }]);
        d.cmd_set_scissor(cmd, 0, &[area]);
        d.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline);
        d.cmd_push_constants(cmd, layout, vk::ShaderStageFlags::VERTEX, 0, bytemuck::bytes_of(&view_proj.to_cols_array()));
        d.cmd_bind_vertex_buffers(cmd, 0, &[vertex_buffer.raw], &[0]);
        d.cmd_bind_index_buffer(cmd, index_buffer.raw, 0, vk::IndexType::UINT32);
        d.cmd_draw_indexed(cmd, scene.indices.len() as u32, 1, 0, 0, 0);
        d.cmd_end_rendering(cmd);
    }

    // The AO: from our depth, just written, into our R8 image. The library checks both
    // images' descriptions against the context's before it records anything.
    let inputs =
        AoInputs { depth: depth.input(ImageState::DepthAttachment), far_depth: None, normals: None, velocity: None, radiance: None };
    let output = AoOutput::External(ao.input(ImageState::Undefined));
    // SAFETY: `cmd` is recording outside any rendering, from a pool of our queue family;
    // the images are ours, described by the create infos we made them with, and alive
    // until the submission below is waited for, before the context drops.
    unsafe { context.record(cmd, &inputs, output, &AoFrame::new(projection)) }?;

    // SAFETY: still recording; the AO is in SHADER_READ_ONLY_OPTIMAL after its writes (the
    // library's contract), copied out after a barrier from there.
    unsafe {
        let color_range =
            vk::ImageSubresourceRange { aspect_mask: vk::ImageAspectFlags::COLOR, level_count: 1, layer_count: 1, ..Default::default() };
        let to_copy = vk::ImageMemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::FRAGMENT_SHADER | vk::PipelineStageFlags2::COMPUTE_SHADER)
            .dst_stage_mask(vk::PipelineStageFlags2::COPY)
            .dst_access_mask(vk::AccessFlags2::TRANSFER_READ)
            .old_layout(vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)
            .new_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL)
            .image(ao.image)
            .subresource_range(color_range);
        d.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&[to_copy]));
        let region = vk::BufferImageCopy::default()
            .image_subresource(vk::ImageSubresourceLayers {
                aspect_mask: vk::ImageAspectFlags::COLOR,
                mip_level: 0,
                base_array_layer: 0,
                layer_count: 1,
            })
            .image_extent(vk::Extent3D { width: w, height: h, depth: 1 });
        d.cmd_copy_image_to_buffer(cmd, ao.image, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, readback.raw, &[region]);
        let to_host = vk::BufferMemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::COPY)
            .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags2::HOST)
            .dst_access_mask(vk::AccessFlags2::HOST_READ)
            .buffer(readback.raw)
            .size(vk::WHOLE_SIZE);
        d.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().buffer_memory_barriers(&[to_host]));
        d.end_command_buffer(cmd)?;
        let fence = d.create_fence(&vk::FenceCreateInfo::default(), None)?;
        engine.own(Object::Fence(fence));
        let cmds = [cmd];
        d.queue_submit(engine.queue, &[vk::SubmitInfo::default().command_buffers(&cmds)], fence)?;
        d.wait_for_fences(&[fence], true, u64::MAX)?;
    }

    // The composite, on the host: AO times a flat colour (or the AO alone).
    let ao_bytes = engine.mapped(readback, |m| m[..readback_size as usize].to_vec())?;
    let rgba: Vec<u8> = ao_bytes
        .iter()
        .flat_map(|&a| {
            let shade = |c: f32| if args.ao_only { a } else { (c * f32::from(a)).round() as u8 };
            [shade(ALBEDO[0]), shade(ALBEDO[1]), shade(ALBEDO[2]), 255]
        })
        .collect();
    let png = image::RgbaImage::from_raw(w, h, rgba).context("image size")?;
    png.save(&args.output).with_context(|| format!("cannot write {}", args.output.display()))?;
    println!("wrote {} ({w}x{h}, AO of the default scene from D24S8 standard-Z depth)", args.output.display());

    // Teardown: the context first (our fence said its frame finished, so nothing of it is
    // pending), then the engine with our own objects.
    let pending = context.pending_frames();
    if !pending.is_empty() {
        bail!("frames {pending:?} of the AO context never finished");
    }
    drop(context);
    drop(engine);
    let messages = VALIDATION_MESSAGES.load(Ordering::SeqCst);
    if messages > 0 {
        bail!("{messages} validation message(s)");
    }
    Ok(())
}

/// Our depth pipeline: positions only, the library's own `scene.vert` SPIR-V (a
/// `view_proj * position` vertex shader; any would do), standard Z.
fn depth_pipeline(engine: &Engine) -> Result<(vk::Pipeline, vk::PipelineLayout)> {
    let d = &engine.device;
    let code = deinterleaved_ssao::shaders::scene_vert::SHADER.code;
    let ranges = [vk::PushConstantRange { stage_flags: vk::ShaderStageFlags::VERTEX, offset: 0, size: 64 }];
    // SAFETY: plain object creation; every info points at live locals.
    unsafe {
        let layout = d.create_pipeline_layout(&vk::PipelineLayoutCreateInfo::default().push_constant_ranges(&ranges), None)?;
        engine.own(Object::Layout(layout));
        let module = d.create_shader_module(&vk::ShaderModuleCreateInfo::default().code(code), None)?;
        let stages = [vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::VERTEX).module(module).name(c"main")];
        let bindings = [vk::VertexInputBindingDescription { binding: 0, stride: 12, input_rate: vk::VertexInputRate::VERTEX }];
        let attributes = [vk::VertexInputAttributeDescription { location: 0, binding: 0, format: vk::Format::R32G32B32_SFLOAT, offset: 0 }];
        let vertex = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(&bindings)
            .vertex_attribute_descriptions(&attributes);
        let assembly = vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::TRIANGLE_LIST);
        let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(vk::CullModeFlags::NONE)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(vk::SampleCountFlags::TYPE_1);
        let depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(true)
            .depth_write_enable(true)
            .depth_compare_op(vk::CompareOp::LESS);
        let blend = vk::PipelineColorBlendStateCreateInfo::default();
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let mut rendering = vk::PipelineRenderingCreateInfo::default().depth_attachment_format(DEPTH_FORMAT);
        let info = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex)
            .input_assembly_state(&assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(layout)
            .push_next(&mut rendering);
        let pipelines = d.create_graphics_pipelines(vk::PipelineCache::null(), &[info], None).map_err(|(_, e)| e);
        d.destroy_shader_module(module, None);
        let pipeline = pipelines?[0];
        engine.own(Object::Pipeline(pipeline));
        Ok((pipeline, layout))
    }
}
