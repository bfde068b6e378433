//! The library inside a wgpu application, on wgpu's Vulkan backend: wgpu draws the depth
//! (the floor, wall and sphere `minimal` ray-casts, written by a fragment shader as
//! `frag_depth` into a `Depth32Float` attachment), then hands its device, its textures and
//! a command encoder to the AO stage through wgpu's hal interop, and copies the AO out
//! with wgpu again. The AO matches `minimal`'s (the same depth, the same library) byte for
//! byte.
//!
//! ```sh
//! cargo run --release --example wgpu_app -- [--validate] [--size 320x240] [--output ao.pgm]
//! ```
//!
//! What wgpu must be told, since the library's device needs more than wgpu enables: wgpu
//! 31 (`wgpu-hal` 31, on ash 0.38 like the library; wgpu 22 to 31 are on ash 0.38, 0.21 and
//! older on ash 0.37) creates its device with its own feature structures, and
//! `open_with_callback` cannot turn on `maintenance4`, which wgpu chains switched off.
//! So the device is made here, with wgpu's extensions and feature chain
//! (`required_device_extensions`, `physical_device_features`) plus `VK_KHR_push_descriptor`,
//! `synchronization2`, `dynamicRendering` and `separateDepthStencilLayouts`, `maintenance4`
//! switched on in wgpu's own structure, then given to wgpu (`device_from_raw`,
//! `create_device_from_hal`). wgpu owns it; the AO context goes first.
//!
//! wgpu tracks each texture's layout itself and never sees what the library records: the
//! raw command buffer puts every texture back into the layout wgpu last left it in
//! (`DEPTH_STENCIL_ATTACHMENT_OPTIMAL`, `COLOR_ATTACHMENT_OPTIMAL`), and the raw commands
//! go in an encoder of their own, since wgpu refuses raw and wgpu commands in one.
//!
//! With `--validate` the Khronos validation layer runs with synchronization validation
//! (wgpu's `InstanceFlags::VALIDATION` asks for both), and any message it reports fails
//! the run.

#[path = "shared/mod.rs"]
mod shared;

use std::sync::atomic::{AtomicUsize, Ordering};

use deinterleaved_ssao::api::{
    AoContext, AoDesc, AoFrame, AoInputs, AoOutput, EnabledFeatures, ExternalDevice, ImageInfo, ImageState, InputImage,
    REQUIRED_DEVICE_EXTENSIONS,
};
use deinterleaved_ssao::ash::{self, vk};
use wgpu::hal::api::Vulkan;

type Result<T> = std::result::Result<T, String>;

/// Validation messages seen (wgpu logs the layer's at warn and error level).
static MESSAGES: AtomicUsize = AtomicUsize::new(0);

/// Counts (and prints) what the validation layer says through wgpu's log.
struct Counter;

impl log::Log for Counter {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Warn
    }

    fn log(&self, r: &log::Record) {
        if r.level() <= log::Level::Warn && r.target().starts_with("wgpu_hal::vulkan") {
            let text = r.args().to_string();
            eprintln!("validation: {text}");
            // wgpu logs a message's objects and labels as records of their own.
            if !text.starts_with('\t') {
                MESSAGES.fetch_add(1, Ordering::SeqCst);
            }
        }
    }

    fn flush(&self) {}
}

fn main() {
    let _ = log::set_logger(&Counter).map(|()| log::set_max_level(log::LevelFilter::Warn));
    let result = shared::parse_args("wgpu-ao.pgm").and_then(|args| run(&args));
    shared::exit(result, MESSAGES.load(Ordering::SeqCst))
}

/// wgpu's device, made with what the library needs besides what wgpu does, and what it
/// was made with.
struct Gpu {
    adapter: wgpu::Adapter,
    device: wgpu::Device,
    queue: wgpu::Queue,
    /// The same device's handle and commands, for the raw barriers and the library.
    raw: ash::Device,
    family: u32,
    enabled: EnabledFeatures,
}

fn open(instance: &wgpu::Instance) -> Result<Gpu> {
    let adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::VULKAN));
    let adapter = adapters.into_iter().next().ok_or("no Vulkan adapter (is a Vulkan driver such as mesa-vulkan-drivers installed?)")?;
    let limits = adapter.limits();
    let features = wgpu::Features::empty();
    // SAFETY: the adapter is on the Vulkan backend (the only one asked for); the guard is
    // dropped before the adapter is used again.
    let hal = unsafe { adapter.as_hal::<Vulkan>() }.ok_or("the adapter is not on wgpu's Vulkan backend")?;
    let shared = hal.shared_instance();
    let (instance_raw, physical) = (shared.raw_instance(), hal.raw_physical_device());
    // SAFETY: a query on the adapter's own physical device.
    let families = unsafe { instance_raw.get_physical_device_queue_family_properties(physical) };
    let wanted = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
    let family = families.iter().position(|f| f.queue_flags.contains(wanted)).ok_or("no graphics and compute queue")? as u32;
    let mut extensions = hal.required_device_extensions(features);
    for e in REQUIRED_DEVICE_EXTENSIONS {
        if !extensions.contains(&e) {
            extensions.push(e);
        }
    }
    let mut phd = hal.physical_device_features(&extensions, features);
    let names: Vec<*const std::ffi::c_char> = extensions.iter().map(|e| e.as_ptr()).collect();
    let priorities = [1.0f32];
    let queues = [vk::DeviceQueueCreateInfo::default().queue_family_index(family).queue_priorities(&priorities)];
    let mut sync2 = vk::PhysicalDeviceSynchronization2Features::default().synchronization2(true);
    let mut dynamic = vk::PhysicalDeviceDynamicRenderingFeatures::default().dynamic_rendering(true);
    let mut separate = vk::PhysicalDeviceSeparateDepthStencilLayoutsFeatures::default().separate_depth_stencil_layouts(true);
    let mut maintenance4 = vk::PhysicalDeviceMaintenance4Features::default().maintenance4(true);
    let info = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queues)
        .enabled_extension_names(&names)
        .push_next(&mut sync2)
        .push_next(&mut dynamic)
        .push_next(&mut separate);
    let mut info = phd.add_to_device_create(info);
    // SAFETY: the chain is the structures just pushed, each live and of its true sType.
    if !unsafe { switch_on_maintenance4(&info) } {
        info = info.push_next(&mut maintenance4);
    }
    // SAFETY: `info` is complete and every pointer in it valid (built just above).
    let enabled = unsafe { EnabledFeatures::of(&info) };
    // SAFETY: the extensions and features are the adapter's (wgpu's choice for it, and the
    // library's, which `AoContext::new` checks against what the device offers).
    let raw = unsafe { instance_raw.create_device(physical, &info, None) }.map_err(|e| format!("vkCreateDevice: {e}"))?;
    let memory_hints = wgpu::MemoryHints::default();
    // SAFETY: the device was made from this adapter with `extensions` (a superset of wgpu's
    // required ones) and wgpu's own feature chain; wgpu takes it over (no drop callback).
    let open = unsafe { hal.device_from_raw(raw.clone(), None, &extensions, features, &limits, &memory_hints, family, 0) }
        .map_err(|e| format!("wgpu cannot use the device: {e}"))?;
    drop(hal);
    let desc = wgpu::DeviceDescriptor { required_features: features, required_limits: limits, ..Default::default() };
    // SAFETY: `open` came from this adapter's hal adapter.
    let (device, queue) = unsafe { adapter.create_device_from_hal(open, &desc) }.map_err(|e| format!("wgpu device: {e}"))?;
    Ok(Gpu { adapter, device, queue, raw, family, enabled })
}

/// Sets `maintenance4` in the `VkPhysicalDeviceMaintenance4Features` of `info`'s chain, if
/// there is one (wgpu chains it switched off unless it draws mesh shaders).
///
/// # Safety
/// `info.p_next` is a well-formed chain of live, mutable structures, each of its true sType.
unsafe fn switch_on_maintenance4(info: &vk::DeviceCreateInfo) -> bool {
    let mut next = info.p_next.cast_mut().cast::<vk::BaseOutStructure>();
    while !next.is_null() {
        // SAFETY: the caller's: every structure in the chain is live and starts with sType.
        let base = unsafe { &mut *next };
        if base.s_type == vk::StructureType::PHYSICAL_DEVICE_MAINTENANCE_4_FEATURES {
            // SAFETY: its sType says what it is.
            unsafe { (*next.cast::<vk::PhysicalDeviceMaintenance4Features>()).maintenance4 = vk::TRUE };
            return true;
        }
        next = base.p_next;
    }
    false
}

fn run(args: &shared::Args) -> Result<()> {
    let (w, h) = args.size;
    // `VALIDATION` turns on synchronization validation too, where the layer offers
    // VK_EXT_validation_features. Not `InstanceFlags::DEBUG`: its shader debug information names WGSL as the source
    // language, which Debian 12's validation layer (1.3.239) takes for invalid SPIR-V.
    let flags = if args.validate { wgpu::InstanceFlags::VALIDATION } else { wgpu::InstanceFlags::empty() };
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::VULKAN,
        flags,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let gpu = open(&instance)?;
    println!("wgpu on {}", gpu.adapter.get_info().name);

    // The AO context on wgpu's device, made for the library's defaults (the paper's method),
    // first: it refuses a size it cannot run before wgpu is asked for textures of it.
    let desc = AoDesc { width: w, height: h, ..AoDesc::default() };
    // SAFETY: the instance is on the Vulkan backend; the guard lives for the rest of the run.
    let hal_instance = unsafe { instance.as_hal::<Vulkan>() }.ok_or("the instance is not on wgpu's Vulkan backend")?;
    let shared = hal_instance.shared_instance();
    // SAFETY: the adapter is on the Vulkan backend; only its handle is kept.
    let physical = unsafe { gpu.adapter.as_hal::<Vulkan>() }.ok_or("not a Vulkan adapter")?.raw_physical_device();
    // SAFETY: the queue is this device's, of `family`.
    let queue = unsafe { gpu.raw.get_device_queue(gpu.family, 0) };
    let external = ExternalDevice {
        entry: shared.entry(),
        instance: shared.raw_instance(),
        // wgpu creates its instance for Vulkan 1.3 wherever the loader offers 1.1 or later.
        api_version: if shared.instance_api_version() >= vk::API_VERSION_1_1 { vk::API_VERSION_1_3 } else { vk::API_VERSION_1_0 },
        physical_device: physical,
        device: &gpu.raw,
        queue_family_index: gpu.family,
        queue,
        enabled: gpu.enabled,
    };
    // SAFETY: wgpu's handles, which outlive the context (it drops at the end of this
    // function, before `gpu` and `instance`); the device was made with what `enabled`
    // says. Creation submits one upload to wgpu's queue, which no other thread uses now.
    let context = unsafe { AoContext::new(&external, &desc) }.map_err(|e| e.to_string())?;

    // The textures wgpu makes, as the library is told they were made.
    let extent = wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 };
    let texture = |label, format, usage| {
        gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
            texture_binding_view_dimension: None,
        })
    };
    use wgpu::TextureUsages as T;
    let depth = texture("depth", wgpu::TextureFormat::Depth32Float, T::RENDER_ATTACHMENT | T::TEXTURE_BINDING);
    let ao = texture("ao", wgpu::TextureFormat::R8Unorm, T::RENDER_ATTACHMENT | T::TEXTURE_BINDING | T::COPY_SRC);
    let depth_view = depth.create_view(&wgpu::TextureViewDescriptor { aspect: wgpu::TextureAspect::DepthOnly, ..Default::default() });
    let ao_view = ao.create_view(&wgpu::TextureViewDescriptor::default());

    let depth_bytes: Vec<u8> = shared::reversed_depth((w, h)).iter().flat_map(|d| d.to_le_bytes()).collect();
    let first = draw_depth(&gpu, (w, &depth_bytes), &depth_view, &ao_view)?;
    let second = record_ao(&gpu, &context, (&depth, &depth_view), (&ao, &ao_view), (w, h))?;
    let padded = w.div_ceil(256) * 256;
    let readback = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("ao readback"),
        size: u64::from(padded * h),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut copy = gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("copy out") });
    copy.copy_texture_to_buffer(
        ao.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(padded), rows_per_image: Some(h) },
        },
        extent,
    );
    gpu.queue.submit([first, second, copy.finish()]);
    readback.slice(..).map_async(wgpu::MapMode::Read, |_| {});
    gpu.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| format!("waiting for the GPU: {e}"))?;
    let pending = context.pending_frames();
    if !pending.is_empty() {
        return Err(format!("frames {pending:?} of the AO context never finished"));
    }
    let ao_bytes: Vec<u8> = {
        let mapped = readback.slice(..).get_mapped_range().map_err(|e| format!("reading the AO back: {e}"))?;
        mapped.chunks(padded as usize).flat_map(|row| &row[..w as usize]).copied().collect()
    };
    readback.unmap();
    drop(context);
    shared::write_pgm(&args.output, (w, h), &ao_bytes)?;
    println!("wrote {}", args.output);
    shared::check(&ao_bytes, (w, h))
}

/// wgpu's own commands: the AO texture cleared (so that wgpu takes it as written), then
/// the depth drawn, each pixel's from a storage buffer.
fn draw_depth(
    gpu: &Gpu,
    (w, depth): (u32, &[u8]),
    depth_view: &wgpu::TextureView,
    ao_view: &wgpu::TextureView,
) -> Result<wgpu::CommandBuffer> {
    let d = &gpu.device;
    let buffer = |label, usage, contents: &[u8]| {
        let b =
            d.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size: contents.len() as u64, usage, mapped_at_creation: true });
        b.slice(..).get_mapped_range_mut().map_err(|e| format!("filling {label}: {e}"))?.copy_from_slice(contents);
        b.unmap();
        Ok::<_, String>(b)
    };
    let texels = buffer("depth texels", wgpu::BufferUsages::STORAGE, depth)?;
    let width = buffer("width", wgpu::BufferUsages::UNIFORM, &[w, 0, 0, 0].map(u32::to_le_bytes).concat())?;
    let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("depth from texels"),
        source: wgpu::ShaderSource::Wgsl(DEPTH_WGSL.into()),
    });
    let pipeline = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("depth"),
        layout: None,
        vertex: wgpu::VertexState { module: &module, entry_point: Some("vs"), compilation_options: Default::default(), buffers: &[] },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[],
        }),
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: Some(wgpu::DepthStencilState {
            format: wgpu::TextureFormat::Depth32Float,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Always),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState::default(),
        multiview_mask: None,
        cache: None,
    });
    let bind = d.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("depth texels"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: texels.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: width.as_entire_binding() },
        ],
    });
    let mut encoder = d.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("depth pre-pass") });
    drop(encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("ao cleared"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: ao_view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::BLACK), store: wgpu::StoreOp::Store },
        })],
        ..Default::default()
    }));
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("depth"),
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth_view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(0.0), store: wgpu::StoreOp::Store }),
                stencil_ops: None,
            }),
            ..Default::default()
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.draw(0..3, 0..1);
    }
    Ok(encoder.finish())
}

/// The raw commands: the depth from wgpu's attachment layout to shader reads, the AO
/// stage, and both textures back in the layouts wgpu last left them in.
fn record_ao(
    gpu: &Gpu,
    context: &AoContext,
    (depth, depth_view): (&wgpu::Texture, &wgpu::TextureView),
    (ao, ao_view): (&wgpu::Texture, &wgpu::TextureView),
    (w, h): (u32, u32),
) -> Result<wgpu::CommandBuffer> {
    // SAFETY: the textures and views are on the Vulkan backend and alive until the
    // submission finished; their raw handles are neither destroyed nor kept past it.
    let raw = |t: &wgpu::Texture| unsafe { t.as_hal::<Vulkan>().map(|t| t.raw_handle()) };
    // SAFETY: as above.
    let raw_view = |v: &wgpu::TextureView| unsafe { v.as_hal::<Vulkan>().map(|v| v.raw_handle()) };
    let (depth_image, depth_view, ao_image, ao_view) =
        (raw(depth).ok_or("depth")?, raw_view(depth_view).ok_or("depth view")?, raw(ao).ok_or("ao")?, raw_view(ao_view).ok_or("ao view")?);
    // How wgpu made them (its usages as Vulkan's; wgpu may add transfer usages).
    let info = |format, usage, aspect| {
        let image = shared::image_2d(format, (w, h), usage);
        let range = vk::ImageSubresourceRange::default().aspect_mask(aspect).level_count(1).layer_count(1);
        let view = vk::ImageViewCreateInfo::default().view_type(vk::ImageViewType::TYPE_2D).format(format).subresource_range(range);
        ImageInfo::new(&image, &view)
    };
    use vk::ImageUsageFlags as U;
    let depth_info = info(vk::Format::D32_SFLOAT, U::SAMPLED | U::DEPTH_STENCIL_ATTACHMENT, vk::ImageAspectFlags::DEPTH);
    let ao_info = info(vk::Format::R8_UNORM, U::SAMPLED | U::COLOR_ATTACHMENT | U::TRANSFER_SRC, vk::ImageAspectFlags::COLOR);
    let inputs = AoInputs {
        depth: InputImage { image: depth_image, view: depth_view, state: ImageState::ShaderReadOnly, info: depth_info },
        far_depth: None,
        normals: None,
        velocity: None,
        radiance: None,
    };
    let output = AoOutput::External(InputImage { image: ao_image, view: ao_view, state: ImageState::ColorAttachment, info: ao_info });
    let frame = AoFrame::new(shared::projection());
    let mut encoder = gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("ao stage") });
    let barrier = |cmd, barriers: &[vk::ImageMemoryBarrier2]| {
        // SAFETY: `cmd` is the encoder's raw command buffer, recording outside any render
        // pass; the images are live.
        unsafe { gpu.raw.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(barriers)) };
    };
    // SAFETY: the raw command buffer is recording (wgpu opened it) and is neither ended nor
    // destroyed here; nothing else uses the encoder meanwhile.
    let recorded = unsafe {
        encoder.as_hal_mut::<Vulkan, _, _>(|hal| {
            let cmd = hal.ok_or("the encoder is not on wgpu's Vulkan backend")?.raw_handle();
            let (depth_aspect, colour) = (vk::ImageAspectFlags::DEPTH, vk::ImageAspectFlags::COLOR);
            use vk::{AccessFlags2 as A, ImageLayout as L, PipelineStageFlags2 as S};
            let (all, any) = (S::ALL_COMMANDS, A::MEMORY_READ | A::MEMORY_WRITE);
            let (attachment, sampled) = ((all, any, L::DEPTH_STENCIL_ATTACHMENT_OPTIMAL), (all, any, L::SHADER_READ_ONLY_OPTIMAL));
            barrier(cmd, &[shared::image_barrier(depth_image, depth_aspect, attachment, sampled)]);
            context.record(cmd, &inputs, output, &frame).map_err(|e| e.to_string())?;
            barrier(
                cmd,
                &[
                    shared::image_barrier(depth_image, depth_aspect, sampled, attachment),
                    shared::image_barrier(ao_image, colour, sampled, (all, any, L::COLOR_ATTACHMENT_OPTIMAL)),
                ],
            );
            Ok::<(), String>(())
        })
    };
    recorded?;
    Ok(encoder.finish())
}

/// The depth pre-pass's shaders: a full-screen triangle whose fragments write the texel
/// of their pixel as their depth.
const DEPTH_WGSL: &str = r#"
@group(0) @binding(0) var<storage, read> texels: array<f32>;
@group(0) @binding(1) var<uniform> width: vec4<u32>;

@vertex
fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs(@builtin(position) p: vec4<f32>) -> @builtin(frag_depth) f32 {
    return texels[u32(p.y) * width.x + u32(p.x)];
}
"#;
