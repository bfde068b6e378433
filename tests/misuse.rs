//! The library under misuse. Each case makes the wrong image for real (the wrong format,
//! size, sample count, usage, view aspect, levels or layers, or the wrong state), describes
//! it truthfully from the create infos it was made with, and hands it to
//! `AoContext::record`; the case passes if the error names that image, that property and
//! what was given, and the validation layer (with synchronization validation) said
//! nothing. A correct frame in the same command buffer shows that each case differs from
//! one that runs in that property alone. Then what the context refuses at creation, the
//! frames it cannot run, inputs of the old size after a resize, and the rule it keeps for
//! applications: frames submitted in another order than recorded, or again, run clean.
//! Last, the `embed` example's own error paths, a lost device at each of the library's
//! calls among them.

mod common;

use ash::vk;
use common::*;
use deinterleaved_ssao::api::{
    required_features, AoContext, AoDesc, AoFrame, AoInputs, AoOutput, AoParams, Backend, DepthDesc, DepthFormat, EnabledFeatures,
    Estimator, ImageInfo, ImageState, InputImage, Motion, Normals, Projection, Set, Temporal, ZConvention, NORMALS_FORMATS,
};
use deinterleaved_ssao::vk::commands::CommandPool;
use deinterleaved_ssao::vk::Gpu;
use deinterleaved_ssao::Error;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

const W: u32 = 97;
const H: u32 = 61;

/// The image, the property and the value an error must name.
type Expected = (&'static str, &'static str, &'static str);
/// A misuse: its name, the wrong image, the state it is handed over in, and the error.
type Case<'g> = (&'static str, AppImage<'g>, ImageState, Expected);

/// How one of the "application's" images is made.
#[derive(Clone, Copy)]
struct Spec {
    format: vk::Format,
    size: (u32, u32),
    samples: vk::SampleCountFlags,
    usage: vk::ImageUsageFlags,
    levels: u32,
    layers: u32,
    flags: vk::ImageCreateFlags,
    view_type: vk::ImageViewType,
    view_format: vk::Format,
    range: vk::ImageSubresourceRange,
}

impl Spec {
    /// A W x H image of `format` with one level and layer, viewed whole.
    fn new(format: vk::Format, usage: vk::ImageUsageFlags) -> Spec {
        let aspect = match format {
            vk::Format::D32_SFLOAT | vk::Format::D24_UNORM_S8_UINT | vk::Format::D16_UNORM => vk::ImageAspectFlags::DEPTH,
            _ => vk::ImageAspectFlags::COLOR,
        };
        Spec {
            format,
            size: (W, H),
            samples: vk::SampleCountFlags::TYPE_1,
            usage,
            levels: 1,
            layers: 1,
            flags: vk::ImageCreateFlags::empty(),
            view_type: vk::ImageViewType::TYPE_2D,
            view_format: format,
            range: vk::ImageSubresourceRange {
                aspect_mask: aspect,
                base_mip_level: 0,
                level_count: 1,
                base_array_layer: 0,
                layer_count: 1,
            },
        }
    }

    fn depth() -> Spec {
        use vk::ImageUsageFlags as U;
        Spec::new(vk::Format::D24_UNORM_S8_UINT, U::SAMPLED | U::DEPTH_STENCIL_ATTACHMENT)
    }

    fn colour(format: vk::Format) -> Spec {
        use vk::ImageUsageFlags as U;
        Spec::new(format, U::SAMPLED | U::COLOR_ATTACHMENT)
    }

    fn with_range(self, f: impl FnOnce(&mut vk::ImageSubresourceRange)) -> Spec {
        let mut s = self;
        f(&mut s.range);
        s
    }
}

/// An image and its view made from a `Spec` on the test device, destroyed on drop.
struct AppImage<'g> {
    gpu: &'g Gpu,
    image: vk::Image,
    view: vk::ImageView,
    allocation: Option<Allocation>,
    info: ImageInfo,
}

impl<'g> AppImage<'g> {
    fn new(gpu: &'g Gpu, s: Spec) -> AppImage<'g> {
        let create = vk::ImageCreateInfo::default()
            .flags(s.flags)
            .image_type(vk::ImageType::TYPE_2D)
            .format(s.format)
            .extent(vk::Extent3D { width: s.size.0, height: s.size.1, depth: 1 })
            .mip_levels(s.levels)
            .array_layers(s.layers)
            .samples(s.samples)
            .usage(s.usage);
        // SAFETY: a valid create info on the test device.
        let image = unsafe { gpu.device.create_image(&create, None) }.expect("vkCreateImage");
        // SAFETY: the image was just made.
        let requirements = unsafe { gpu.device.get_image_memory_requirements(image) };
        let allocation = gpu
            .allocator()
            .allocate(&AllocationCreateDesc {
                name: "misuse",
                requirements,
                location: MemoryLocation::GpuOnly,
                linear: false,
                allocation_scheme: AllocationScheme::GpuAllocatorManaged,
            })
            .expect("memory");
        // SAFETY: fresh memory that satisfies the image's requirements, bound once.
        unsafe { gpu.device.bind_image_memory(image, allocation.memory(), allocation.offset()) }.expect("bind");
        let view_info =
            vk::ImageViewCreateInfo::default().image(image).view_type(s.view_type).format(s.view_format).subresource_range(s.range);
        // SAFETY: a view of the image just made, inside its levels and layers.
        let view = unsafe { gpu.device.create_image_view(&view_info, None) }.expect("vkCreateImageView");
        AppImage { gpu, image, view, allocation: Some(allocation), info: ImageInfo::new(&create, &view_info) }
    }

    fn input(&self, state: ImageState) -> InputImage {
        InputImage { image: self.image, view: self.view, state, info: self.info }
    }
}

impl Drop for AppImage<'_> {
    fn drop(&mut self) {
        // SAFETY: every submission that used them has been waited for (run_once waits).
        unsafe {
            self.gpu.device.destroy_image_view(self.view, None);
            self.gpu.device.destroy_image(self.image, None);
        }
        if let Some(a) = self.allocation.take() {
            let _ = self.gpu.allocator().free(a);
        }
    }
}

/// Makes `image` shader-readable in `cmd` after whatever came before it on the queue, as an
/// application's own pass would have left it.
fn to_shader_read(gpu: &Gpu, cmd: impl Commands, image: &AppImage) {
    let barrier = vk::ImageMemoryBarrier2::default()
        .src_stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
        .dst_stage_mask(vk::PipelineStageFlags2::FRAGMENT_SHADER | vk::PipelineStageFlags2::COMPUTE_SHADER)
        .dst_access_mask(vk::AccessFlags2::SHADER_SAMPLED_READ)
        .old_layout(vk::ImageLayout::UNDEFINED)
        .new_layout(vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)
        .image(image.image)
        .subresource_range(image.info.range);
    // SAFETY: `cmd` is recording and the image is live.
    unsafe { gpu.device.cmd_pipeline_barrier2(cmd.raw_commands(), &vk::DependencyInfo::default().image_memory_barriers(&[barrier])) };
}

fn frame() -> AoFrame {
    AoFrame::new(Projection::Perspective { fov_y: 0.8, near: 0.1, far: 200.0, infinite: false })
}

fn d24_desc() -> AoDesc {
    AoDesc { width: W, height: H, depth: DepthDesc { format: DepthFormat::D24UnormS8Uint, z: ZConvention::Standard }, ..AoDesc::default() }
        .with_everything()
}

/// `result` must be an error that `expected` accepts, and the validation layer must have
/// said nothing so far.
#[track_caller]
fn refused_as(gpu: &Gpu, case: &str, result: Result<(), Error>, expected: impl Fn(&Error) -> bool) {
    match &result {
        Err(e) if expected(e) => println!("{case}: {e}"),
        other => panic!("{case}: not the refusal expected: {other:?}"),
    }
    assert_eq!(gpu.messages().count(), 0, "{case}: the validation layer spoke (see the log)");
}

/// `result` must be the `InvalidInput` error of `image`'s `field`, given `given`, and the
/// validation layer must have said nothing so far.
#[track_caller]
fn refused(gpu: &Gpu, case: &str, result: Result<(), Error>, (image, field, given): Expected) {
    refused_as(
        gpu,
        case,
        result,
        |e| matches!(e, Error::InvalidInput { image: i, field: f, given: g, .. } if *i == image && *f == field && g == given),
    );
}

/// Each wrong depth, given to a D24S8 context (and to a linear-depth and a 4x MSAA one),
/// is refused naming what is wrong; the right one runs in the same command buffer.
#[test]
fn depth_images_that_do_not_match_the_description_are_refused() {
    with_gpu(|gpu| {
        use vk::ImageUsageFlags as U;
        let pool = CommandPool::new(gpu).expect("pool");
        let context = AoContext::on_gpu(gpu, &d24_desc()).expect("context");
        let good = AppImage::new(gpu, Spec::depth());
        let wrong = |spec: Spec| AppImage::new(gpu, spec);
        let depth = |image: &AppImage, state| AoInputs {
            depth: image.input(state),
            far_depth: None,
            normals: None,
            velocity: None,
            radiance: None,
        };
        let cases: Vec<Case> = vec![
            (
                "D32 for D24S8",
                wrong(Spec { format: vk::Format::D32_SFLOAT, view_format: vk::Format::D32_SFLOAT, ..Spec::depth() }),
                ImageState::DepthAttachment,
                ("depth", "format", "D32_SFLOAT"),
            ),
            ("one pixel wider", wrong(Spec { size: (W + 1, H), ..Spec::depth() }), ImageState::DepthAttachment, ("depth", "size", "98x61")),
            ("one pixel lower", wrong(Spec { size: (W, H - 1), ..Spec::depth() }), ImageState::DepthAttachment, ("depth", "size", "97x60")),
            (
                "4x MSAA for 1x",
                wrong(Spec { samples: vk::SampleCountFlags::TYPE_4, ..Spec::depth() }),
                ImageState::DepthAttachment,
                ("depth", "sample count", "4"),
            ),
            (
                "not SAMPLED",
                wrong(Spec { usage: U::DEPTH_STENCIL_ATTACHMENT | U::TRANSFER_SRC, ..Spec::depth() }),
                ImageState::DepthAttachment,
                ("depth", "usage", "TRANSFER_SRC | DEPTH_STENCIL_ATTACHMENT"),
            ),
            (
                "a depth-and-stencil view",
                wrong(Spec::depth().with_range(|r| r.aspect_mask = vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL)),
                ImageState::DepthAttachment,
                ("depth", "view aspect", "DEPTH | STENCIL"),
            ),
            (
                "a stencil view",
                wrong(Spec::depth().with_range(|r| r.aspect_mask = vk::ImageAspectFlags::STENCIL)),
                ImageState::DepthAttachment,
                ("depth", "view aspect", "STENCIL"),
            ),
            (
                "an array view",
                wrong(Spec { layers: 2, view_type: vk::ImageViewType::TYPE_2D_ARRAY, ..Spec::depth() }.with_range(|r| r.layer_count = 2)),
                ImageState::DepthAttachment,
                ("depth", "view type", "TYPE_2D_ARRAY"),
            ),
            (
                "a view of mip 1",
                wrong(Spec { levels: 2, ..Spec::depth() }.with_range(|r| r.base_mip_level = 1)),
                ImageState::DepthAttachment,
                ("depth", "view levels", "1 from level 1"),
            ),
            (
                "a view of two mips",
                wrong(Spec { levels: 2, ..Spec::depth() }.with_range(|r| r.level_count = vk::REMAINING_MIP_LEVELS)),
                ImageState::DepthAttachment,
                ("depth", "view levels", "2 from level 0"),
            ),
            (
                "a view of layer 1",
                wrong(Spec { layers: 2, ..Spec::depth() }.with_range(|r| r.base_array_layer = 1)),
                ImageState::DepthAttachment,
                ("depth", "view layers", "1 from layer 1"),
            ),
            ("a colour attachment's state", wrong(Spec::depth()), ImageState::ColorAttachment, ("depth", "state", "ColorAttachment")),
            ("a compute write's state", wrong(Spec::depth()), ImageState::ComputeWrite, ("depth", "state", "ComputeWrite")),
            ("contents undefined", wrong(Spec::depth()), ImageState::Undefined, ("depth", "state", "Undefined")),
            (
                "a depth attachment never made one",
                wrong(Spec { usage: U::SAMPLED | U::TRANSFER_DST, ..Spec::depth() }),
                ImageState::DepthAttachment,
                ("depth", "state", "DepthAttachment"),
            ),
        ];
        let null_image = InputImage { image: vk::Image::null(), ..good.input(ImageState::DepthAttachment) };
        let null_view = InputImage { view: vk::ImageView::null(), ..good.input(ImageState::DepthAttachment) };

        // Linear view depth (R32F colour), and a 4x MSAA context.
        let linear = AoContext::on_gpu(
            gpu,
            &AoDesc { depth: DepthDesc { format: DepthFormat::LinearR32Sfloat, z: ZConvention::Reversed }, ..d24_desc() },
        )
        .expect("linear context");
        let mutable =
            Spec { flags: vk::ImageCreateFlags::MUTABLE_FORMAT, view_format: vk::Format::R32_UINT, ..Spec::colour(vk::Format::R32_SFLOAT) };
        let linear_cases: Vec<Case> = vec![
            ("an R32_UINT view of R32F", wrong(mutable), ImageState::ColorAttachment, ("depth", "view format", "R32_UINT")),
            (
                "a depth attachment's state for colour",
                wrong(Spec::colour(vk::Format::R32_SFLOAT)),
                ImageState::DepthAttachment,
                ("depth", "state", "DepthAttachment"),
            ),
            (
                "a compute write without STORAGE",
                wrong(Spec::colour(vk::Format::R32_SFLOAT)),
                ImageState::ComputeWrite,
                ("depth", "state", "ComputeWrite"),
            ),
        ];
        let msaa = AoContext::on_gpu(gpu, &AoDesc { samples: 4, ..d24_desc() }).expect("4x context");

        pool.run_once(|cmd| {
            to_shader_read(gpu, cmd, &good);
            record(&context, cmd, &depth(&good, ImageState::ShaderReadOnly), AoOutput::Owned, &frame()).expect("the right depth runs");
            for (case, image, state, error) in &cases {
                refused(gpu, case, record(&context, cmd, &depth(image, *state), AoOutput::Owned, &frame()), *error);
            }
            let null = |i: InputImage| AoInputs { depth: i, far_depth: None, normals: None, velocity: None, radiance: None };
            refused(
                gpu,
                "no image",
                record(&context, cmd, &null(null_image), AoOutput::Owned, &frame()),
                ("depth", "image handle", "VK_NULL_HANDLE"),
            );
            refused(
                gpu,
                "no view",
                record(&context, cmd, &null(null_view), AoOutput::Owned, &frame()),
                ("depth", "view handle", "VK_NULL_HANDLE"),
            );
            for (case, image, state, error) in &linear_cases {
                refused(gpu, case, record(&linear, cmd, &depth(image, *state), AoOutput::Owned, &frame()), *error);
            }
            refused(
                gpu,
                "1x depth for 4x",
                record(&msaa, cmd, &depth(&good, ImageState::ShaderReadOnly), AoOutput::Owned, &frame()),
                ("depth", "sample count", "1"),
            );
            Ok(())
        })
        .expect("the frame");
    });
}

/// Normals given where none were described, none where they were, and wrong ones.
#[test]
fn normals_that_do_not_match_the_description_are_refused() {
    with_gpu(|gpu| {
        use vk::ImageUsageFlags as U;
        let pool = CommandPool::new(gpu).expect("pool");
        let f16 = vk::Format::R16G16B16A16_SFLOAT;
        let context = AoContext::on_gpu(gpu, &AoDesc { normals: Normals::Gbuffer, normals_format: f16, ..d24_desc() }).expect("context");
        let plain = AoContext::on_gpu(gpu, &d24_desc()).expect("context without normals");
        let depth = AppImage::new(gpu, Spec::depth());
        let good = AppImage::new(gpu, Spec::colour(f16));
        let with = |n: Option<&AppImage>, state| AoInputs {
            depth: depth.input(ImageState::ShaderReadOnly),
            far_depth: None,
            normals: n.map(|n| n.input(state)),
            velocity: None,
            radiance: None,
        };
        let cases: Vec<Case> = vec![
            (
                "RGBA8 for RGBA16F",
                AppImage::new(gpu, Spec::colour(vk::Format::R8G8B8A8_UNORM)),
                ImageState::ColorAttachment,
                ("normals", "format", "R8G8B8A8_UNORM"),
            ),
            (
                "half the size",
                AppImage::new(gpu, Spec { size: (W / 2, H / 2), ..Spec::colour(f16) }),
                ImageState::ColorAttachment,
                ("normals", "size", "48x30"),
            ),
            (
                "not SAMPLED",
                AppImage::new(gpu, Spec { usage: U::COLOR_ATTACHMENT, ..Spec::colour(f16) }),
                ImageState::ColorAttachment,
                ("normals", "usage", "COLOR_ATTACHMENT"),
            ),
            (
                "a depth attachment's state",
                AppImage::new(gpu, Spec::colour(f16)),
                ImageState::DepthAttachment,
                ("normals", "state", "DepthAttachment"),
            ),
        ];
        pool.run_once(|cmd| {
            to_shader_read(gpu, cmd, &depth);
            to_shader_read(gpu, cmd, &good);
            record(&context, cmd, &with(Some(&good), ImageState::ShaderReadOnly), AoOutput::Owned, &frame())
                .expect("the right normals run");
            refused(
                gpu,
                "no normals",
                record(&context, cmd, &with(None, ImageState::ShaderReadOnly), AoOutput::Owned, &frame()),
                ("normals", "presence", "none given"),
            );
            refused(
                gpu,
                "normals not described",
                record(&plain, cmd, &with(Some(&good), ImageState::ShaderReadOnly), AoOutput::Owned, &frame()),
                ("normals", "presence", "given"),
            );
            for (case, image, state, error) in &cases {
                refused(gpu, case, record(&context, cmd, &with(Some(image), *state), AoOutput::Owned, &frame()), *error);
            }
            Ok(())
        })
        .expect("the frame");
    });
}

/// A far-side depth given to a context made without one, none given to one made with one,
/// and far sides that do not match the description (format, size, samples, usage, view
/// aspect, the depth's own image) are refused naming what is wrong; the right one runs, and
/// the context's memory counts the far side's two images.
#[test]
fn far_sides_that_do_not_match_the_description_are_refused() {
    with_gpu(|gpu| {
        use vk::ImageUsageFlags as U;
        let pool = CommandPool::new(gpu).expect("pool");
        let desc = AoDesc { far_side: true, estimators: Set::of(&[Estimator::Bitmask]), ..d24_desc() };
        let context = AoContext::on_gpu(gpu, &desc).expect("context");
        let plain = AoContext::on_gpu(gpu, &AoDesc { estimators: desc.estimators, ..d24_desc() }).expect("context without a far side");
        let names: Vec<String> = context.memory().images.iter().map(|i| i.name.clone()).collect();
        assert!(names.iter().any(|n| n == "far-side z") && names.iter().any(|n| n.starts_with("deinterleaved far-side z")), "{names:?}");
        let plain_names: Vec<String> = plain.memory().images.iter().map(|i| i.name.clone()).collect();
        assert!(!plain_names.iter().any(|n| n.contains("far-side")), "{plain_names:?}");
        let depth = AppImage::new(gpu, Spec::depth());
        let good = AppImage::new(gpu, Spec::depth());
        let with = |f: Option<&AppImage>, state| AoInputs {
            depth: depth.input(ImageState::ShaderReadOnly),
            far_depth: f.map(|f| f.input(state)),
            normals: None,
            velocity: None,
            radiance: None,
        };
        let wrong = |spec: Spec| AppImage::new(gpu, spec);
        let cases: Vec<Case> = vec![
            (
                "D32 for D24S8",
                wrong(Spec { format: vk::Format::D32_SFLOAT, view_format: vk::Format::D32_SFLOAT, ..Spec::depth() }),
                ImageState::DepthAttachment,
                ("far_depth", "format", "D32_SFLOAT"),
            ),
            (
                "one pixel wider",
                wrong(Spec { size: (W + 1, H), ..Spec::depth() }),
                ImageState::DepthAttachment,
                ("far_depth", "size", "98x61"),
            ),
            (
                "4x MSAA for 1x",
                wrong(Spec { samples: vk::SampleCountFlags::TYPE_4, ..Spec::depth() }),
                ImageState::DepthAttachment,
                ("far_depth", "sample count", "4"),
            ),
            (
                "not SAMPLED",
                wrong(Spec { usage: U::DEPTH_STENCIL_ATTACHMENT | U::TRANSFER_SRC, ..Spec::depth() }),
                ImageState::DepthAttachment,
                ("far_depth", "usage", "TRANSFER_SRC | DEPTH_STENCIL_ATTACHMENT"),
            ),
            (
                "a depth-and-stencil view",
                wrong(Spec::depth().with_range(|r| r.aspect_mask = vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL)),
                ImageState::DepthAttachment,
                ("far_depth", "view aspect", "DEPTH | STENCIL"),
            ),
        ];
        pool.run_once(|cmd| {
            to_shader_read(gpu, cmd, &depth);
            to_shader_read(gpu, cmd, &good);
            let bitmask = AoFrame { params: AoParams::preset(Estimator::Bitmask), ..frame() };
            let given = with(Some(&good), ImageState::ShaderReadOnly);
            record(&context, cmd, &given, AoOutput::Owned, &bitmask).expect("the far side is read");
            refused(gpu, "no far side", record(&context, cmd, &with(None, ImageState::ShaderReadOnly), AoOutput::Owned, &bitmask), ("far_depth", "presence", "none given"));
            refused(gpu, "a far side not described", record(&plain, cmd, &given, AoOutput::Owned, &bitmask), ("far_depth", "presence", "given"));
            let depth_as_far = AoInputs { far_depth: Some(depth.input(ImageState::ShaderReadOnly)), ..with(None, ImageState::ShaderReadOnly) };
            refused_as(gpu, "the depth as its far side", record(&context, cmd, &depth_as_far, AoOutput::Owned, &bitmask), |e| {
                matches!(e, Error::InvalidInput { image: "far_depth", field: "image handle", given, .. } if given.starts_with("the depth image"))
            });
            for (case, image, state, error) in &cases {
                refused(gpu, case, record(&context, cmd, &with(Some(image), *state), AoOutput::Owned, &bitmask), *error);
            }
            Ok(())
        })
        .expect("the frame");
    });
}

/// Radiance given to a context that gathers no bounce, wrong radiance, and frames that
/// cannot gather (another estimator, another backend) are refused; the right one runs and
/// leaves the context's bounce image, which the context gives only from then on (before, it
/// is in no layout a read may name). A description that cannot gather is refused too.
#[test]
fn radiance_that_cannot_be_gathered_is_refused() {
    with_gpu(|gpu| {
        use vk::ImageUsageFlags as U;
        let pool = CommandPool::new(gpu).expect("pool");
        let rgba16 = vk::Format::R16G16B16A16_SFLOAT;
        let context = AoContext::on_gpu(gpu, &AoDesc { indirect: true, ..d24_desc() }).expect("context");
        assert!(context.indirect().is_none(), "no bounce image before a frame gathered one");
        let plain = AoContext::on_gpu(gpu, &d24_desc()).expect("context without the bounce");
        assert!(plain.indirect().is_none());
        let no_bitmask = AoDesc { indirect: true, estimators: Set::of(&[Estimator::Gtao]), ..d24_desc() };
        let e = AoContext::on_gpu(gpu, &no_bitmask).err().expect("a bounce without the bitmask");
        assert!(matches!(&e, Error::InvalidParameter { field: "AoDesc::indirect", .. }), "{e:?}");
        let msaa = AoDesc { indirect: true, samples: 4, ..d24_desc() };
        assert!(AoContext::on_gpu(gpu, &msaa).is_err(), "a bounce with MSAA");
        let depth = AppImage::new(gpu, Spec::depth());
        let good = AppImage::new(gpu, Spec::colour(rgba16));
        let with = |r: Option<&AppImage>, state| AoInputs {
            depth: depth.input(ImageState::ShaderReadOnly),
            far_depth: None,
            normals: None,
            velocity: None,
            radiance: r.map(|r| r.input(state)),
        };
        let cases: Vec<Case> = vec![
            (
                "RGBA8 for RGBA16F",
                AppImage::new(gpu, Spec::colour(vk::Format::R8G8B8A8_UNORM)),
                ImageState::ColorAttachment,
                ("radiance", "format", "R8G8B8A8_UNORM"),
            ),
            (
                "half the size",
                AppImage::new(gpu, Spec { size: (W / 2, H / 2), ..Spec::colour(rgba16) }),
                ImageState::ColorAttachment,
                ("radiance", "size", "48x30"),
            ),
            (
                "not SAMPLED",
                AppImage::new(gpu, Spec { usage: U::COLOR_ATTACHMENT, ..Spec::colour(rgba16) }),
                ImageState::ColorAttachment,
                ("radiance", "usage", "COLOR_ATTACHMENT"),
            ),
        ];
        pool.run_once(|cmd| {
            to_shader_read(gpu, cmd, &depth);
            to_shader_read(gpu, cmd, &good);
            let bitmask = AoFrame { params: AoParams::preset(Estimator::Bitmask), ..frame() };
            let given = with(Some(&good), ImageState::ShaderReadOnly);
            record(&context, cmd, &given, AoOutput::Owned, &bitmask).expect("the bitmask gathers");
            record(&context, cmd, &with(None, ImageState::ShaderReadOnly), AoOutput::Owned, &bitmask).expect("no radiance: no bounce");
            refused(gpu, "radiance not described", record(&plain, cmd, &given, AoOutput::Owned, &bitmask), ("radiance", "presence", "given"));
            let gtao = AoFrame { params: AoParams::preset(Estimator::Gtao), ..frame() };
            refused_as(gpu, "GTAO with radiance", record(&context, cmd, &given, AoOutput::Owned, &gtao), |e| {
                matches!(e, Error::InvalidParameter { field: "AoParams::estimator", .. })
            });
            let compute = AoFrame { backend: Backend::FusedCompute, ..bitmask.clone() };
            refused_as(gpu, "compute with radiance", record(&context, cmd, &given, AoOutput::Owned, &compute), |e| {
                matches!(e, Error::InvalidParameter { field: "AoFrame::backend", .. })
            });
            let depth_as_radiance = AoInputs { radiance: Some(depth.input(ImageState::ShaderReadOnly)), ..with(None, ImageState::ShaderReadOnly) };
            refused_as(gpu, "the depth as radiance", record(&context, cmd, &depth_as_radiance, AoOutput::Owned, &bitmask), |e| {
                matches!(e, Error::InvalidInput { image: "radiance", field: "image handle", given, .. } if given.starts_with("the depth image"))
            });
            for (case, image, state, error) in &cases {
                refused(gpu, case, record(&context, cmd, &with(Some(image), *state), AoOutput::Owned, &bitmask), *error);
            }
            Ok(())
        })
        .expect("the frame");
        assert!(context.indirect().is_some(), "a context that gathered has its bounce image");
    });
}

/// Motion vectors given where none were described, none where they were, and wrong ones.
#[test]
fn motion_vectors_that_do_not_match_the_description_are_refused() {
    with_gpu(|gpu| {
        use vk::ImageUsageFlags as U;
        let pool = CommandPool::new(gpu).expect("pool");
        let rg16 = vk::Format::R16G16_SFLOAT;
        let with_history = AoDesc { history: true, ..d24_desc() };
        let context = AoContext::on_gpu(gpu, &AoDesc { velocity: Some(rg16), ..with_history }).expect("context");
        let plain = AoContext::on_gpu(gpu, &with_history).expect("context without motion vectors");
        let depth = AppImage::new(gpu, Spec::depth());
        let good = AppImage::new(gpu, Spec::colour(rg16));
        let with = |v: Option<&AppImage>, state| AoInputs {
            depth: depth.input(ImageState::ShaderReadOnly),
            far_depth: None,
            normals: None,
            velocity: v.map(|v| v.input(state)),
            radiance: None,
        };
        let cases: Vec<Case> = vec![
            (
                "RG32F for RG16F",
                AppImage::new(gpu, Spec::colour(vk::Format::R32G32_SFLOAT)),
                ImageState::ColorAttachment,
                ("velocity", "format", "R32G32_SFLOAT"),
            ),
            (
                "half the size",
                AppImage::new(gpu, Spec { size: (W / 2, H / 2), ..Spec::colour(rg16) }),
                ImageState::ColorAttachment,
                ("velocity", "size", "48x30"),
            ),
            (
                "4 samples",
                AppImage::new(gpu, Spec { samples: vk::SampleCountFlags::TYPE_4, ..Spec::colour(rg16) }),
                ImageState::ColorAttachment,
                ("velocity", "sample count", "4"),
            ),
            (
                "not SAMPLED",
                AppImage::new(gpu, Spec { usage: U::COLOR_ATTACHMENT, ..Spec::colour(rg16) }),
                ImageState::ColorAttachment,
                ("velocity", "usage", "COLOR_ATTACHMENT"),
            ),
        ];
        pool.run_once(|cmd| {
            to_shader_read(gpu, cmd, &depth);
            to_shader_read(gpu, cmd, &good);
            let history = AoFrame { params: AoParams { history: true, ..AoParams::default() }, ..frame() };
            record(&context, cmd, &with(Some(&good), ImageState::ShaderReadOnly), AoOutput::Owned, &history).expect("the right vectors run");
            refused(gpu, "no motion vectors", record(&context, cmd, &with(None, ImageState::ShaderReadOnly), AoOutput::Owned, &history), ("velocity", "presence", "none given"));
            refused(gpu, "vectors not described", record(&plain, cmd, &with(Some(&good), ImageState::ShaderReadOnly), AoOutput::Owned, &history), ("velocity", "presence", "given"));
            let depth_as_velocity = AoInputs { velocity: Some(depth.input(ImageState::ShaderReadOnly)), ..with(None, ImageState::ShaderReadOnly) };
            refused_as(gpu, "the depth as motion vectors", record(&context, cmd, &depth_as_velocity, AoOutput::Owned, &history), |e| {
                matches!(e, Error::InvalidInput { image: "velocity", field: "image handle", given, .. } if given.starts_with("the depth image"))
            });
            for (case, image, state, error) in &cases {
                refused(gpu, case, record(&context, cmd, &with(Some(image), *state), AoOutput::Owned, &history), *error);
            }
            // What would leave the history without a word: an index that stands still (the
            // same jitter table every frame), or a scale or view that reprojects nowhere.
            let given = with(Some(&good), ImageState::ShaderReadOnly);
            let at = |index| AoFrame { temporal: Temporal { index: Some(index), ..Temporal::default() }, ..history.clone() };
            record(&context, cmd, &given, AoOutput::Owned, &at(7)).expect("frame 7");
            refused_as(gpu, "frame 7 again", record(&context, cmd, &given, AoOutput::Owned, &at(7)), |e| {
                matches!(e, Error::InvalidParameter { field: "Temporal::index", .. })
            });
            let restart = AoFrame { temporal: Temporal { reset: true, ..at(7).temporal }, ..history.clone() };
            record(&context, cmd, &given, AoOutput::Owned, &restart).expect("frame 7 again, the history reset");
            record(&context, cmd, &given, AoOutput::Owned, &at(8)).expect("frame 8");
            let nan_scale = AoFrame { temporal: Temporal { velocity_scale: [f32::NAN, 1.0], ..Temporal::default() }, ..history.clone() };
            refused_as(gpu, "a NaN scale of the motion vectors", record(&context, cmd, &given, AoOutput::Owned, &nan_scale), |e| {
                matches!(e, Error::InvalidParameter { field: "Temporal::velocity_scale", .. })
            });
            let mut current = [[0.0; 4]; 4];
            current[3][3] = f32::INFINITY;
            let views = Temporal { motion: Motion::Views { current, previous: [[0.0; 4]; 4] }, ..Temporal::default() };
            let infinite_view = AoFrame { temporal: views, ..history.clone() };
            refused_as(gpu, "an infinite view matrix", record(&context, cmd, &given, AoOutput::Owned, &infinite_view), |e| {
                matches!(e, Error::InvalidParameter { field: "Temporal::motion", .. })
            });
            Ok(())
        })
        .expect("the frame");
        let check =
            |case: &str, desc: AoDesc, ok: &dyn Fn(&Error) -> bool| refused_as(gpu, case, AoContext::on_gpu(gpu, &desc).map(drop), ok);
        check("motion vectors without a history", AoDesc { velocity: Some(rg16), ..d24_desc() }, &|e| {
            matches!(e, Error::InvalidParameter { field: "AoDesc::velocity", .. })
        });
        check(
            "one-channel motion vectors",
            AoDesc { velocity: Some(vk::Format::R16_SFLOAT), ..with_history },
            &|e| matches!(e, Error::InvalidInput { image: "velocity", field: "format", given, .. } if given == "R16_SFLOAT"),
        );
    });
}

/// Outputs of the wrong format, size, sample count, usage or state.
#[test]
fn outputs_that_do_not_match_the_description_are_refused() {
    with_gpu(|gpu| {
        use vk::ImageUsageFlags as U;
        let pool = CommandPool::new(gpu).expect("pool");
        let context = AoContext::on_gpu(gpu, &d24_desc()).expect("context");
        let depth = AppImage::new(gpu, Spec::depth());
        let inputs =
            AoInputs { depth: depth.input(ImageState::ShaderReadOnly), far_depth: None, normals: None, velocity: None, radiance: None };
        let r8 = vk::Format::R8_UNORM;
        let good = AppImage::new(gpu, Spec::colour(r8));
        let cases: Vec<Case> = vec![
            (
                "R16F for R8",
                AppImage::new(gpu, Spec::colour(vk::Format::R16_SFLOAT)),
                ImageState::Undefined,
                ("output", "format", "R16_SFLOAT"),
            ),
            (
                "twice the size",
                AppImage::new(gpu, Spec { size: (2 * W, 2 * H), ..Spec::colour(r8) }),
                ImageState::Undefined,
                ("output", "size", "194x122"),
            ),
            (
                "multisampled",
                AppImage::new(gpu, Spec { samples: vk::SampleCountFlags::TYPE_4, ..Spec::colour(r8) }),
                ImageState::Undefined,
                ("output", "sample count", "4"),
            ),
            (
                "no COLOR_ATTACHMENT",
                AppImage::new(gpu, Spec { usage: U::SAMPLED | U::TRANSFER_DST, ..Spec::colour(r8) }),
                ImageState::Undefined,
                ("output", "usage", "TRANSFER_DST | SAMPLED"),
            ),
            (
                "not SAMPLED",
                AppImage::new(gpu, Spec { usage: U::COLOR_ATTACHMENT, ..Spec::colour(r8) }),
                ImageState::Undefined,
                ("output", "usage", "COLOR_ATTACHMENT"),
            ),
            (
                "a depth attachment's state",
                AppImage::new(gpu, Spec::colour(r8)),
                ImageState::DepthAttachment,
                ("output", "state", "DepthAttachment"),
            ),
            (
                "a 2D array view",
                AppImage::new(gpu, Spec { view_type: vk::ImageViewType::TYPE_2D_ARRAY, ..Spec::colour(r8) }),
                ImageState::Undefined,
                ("output", "view type", "TYPE_2D_ARRAY"),
            ),
        ];
        pool.run_once(|cmd| {
            to_shader_read(gpu, cmd, &depth);
            record(&context, cmd, &inputs, AoOutput::External(good.input(ImageState::Undefined)), &frame()).expect("the right output runs");
            for (case, image, state, error) in &cases {
                refused(gpu, case, record(&context, cmd, &inputs, AoOutput::External(image.input(*state)), &frame()), *error);
            }
            Ok(())
        })
        .expect("the frame");
    });
}

/// What no context can be made for: sizes, sample counts and formats, each a typed error
/// naming it, with nothing left behind.
#[test]
fn descriptions_the_device_cannot_run_are_refused() {
    with_gpu(|gpu| {
        let l = gpu.properties.limits;
        let check = |case: &str, desc: AoDesc, ok: &dyn Fn(&Error) -> bool| {
            refused_as(gpu, case, AoContext::on_gpu(gpu, &desc).map(drop), ok);
        };
        check("zero width", AoDesc { width: 0, ..d24_desc() }, &|e| matches!(e, Error::InvalidSize { width: 0, .. }));
        let max = l.max_image_dimension2_d;
        check(
            "past maxImageDimension2D",
            AoDesc { height: max + 1, ..d24_desc() },
            &|e| matches!(e, Error::InvalidSize { height, .. } if *height == max + 1),
        );
        check(
            "3 samples",
            AoDesc { samples: 3, ..d24_desc() },
            &|e| matches!(e, Error::InvalidParameter { field: "AoDesc::samples", value, .. } if value == "3"),
        );
        let unsampled = [2u32, 8].into_iter().find(|&n| !l.sampled_image_depth_sample_counts.contains(vk::SampleCountFlags::from_raw(n)));
        match unsampled {
            Some(n) => check(
                "a sample count the device cannot sample",
                AoDesc { samples: n, ..d24_desc() },
                &|e| matches!(e, Error::DeviceUnsupported { missing, .. } if missing.iter().any(|m| m.contains(&format!("{n}x MSAA")))),
            ),
            None => println!("NOT RUN: a sample count the device cannot sample (it samples 1, 2, 4 and 8)"),
        }
        check(
            "an R32F output",
            AoDesc { output_format: vk::Format::R32_SFLOAT, ..d24_desc() },
            &|e| matches!(e, Error::InvalidInput { image: "output", field: "format", given, .. } if given == "R32_SFLOAT"),
        );
        let gbuffer = |format| AoDesc { normals: Normals::Gbuffer, normals_format: format, ..d24_desc() };
        check(
            "two-channel normals",
            gbuffer(vk::Format::R8G8_UNORM),
            &|e| matches!(e, Error::InvalidInput { image: "normals", field: "format", given, .. } if given == "R8G8_UNORM"),
        );
        let unsampleable = NORMALS_FORMATS
            .into_iter()
            .find(|&f| !gpu.format_properties(f).optimal_tiling_features.contains(vk::FormatFeatureFlags::SAMPLED_IMAGE));
        match unsampleable {
            Some(f) => check(
                "normals the device cannot sample",
                gbuffer(f),
                &|e| matches!(e, Error::DeviceUnsupported { missing, .. } if missing.iter().any(|m| m.contains(&format!("{f:?}")))),
            ),
            None => println!("NOT RUN: normals the device cannot sample (it samples every normals format)"),
        }
        let too_wide = l.max_compute_work_group_invocations + 1;
        check(
            "a workgroup past the device's",
            AoDesc { workgroup: (too_wide, 1), ..d24_desc() },
            &|e| matches!(e, Error::InvalidParameter { field: "AoDesc::workgroup", why, .. } if why.contains("does not fit the device")),
        );
    });
}

/// Frames the context cannot compute: backends its device was not made for, a projection
/// no depth comes from, parameters out of range.
#[test]
fn frames_the_context_cannot_run_are_refused() {
    with_gpu(|gpu| {
        let pool = CommandPool::new(gpu).expect("pool");
        let depth = AppImage::new(gpu, Spec::depth());
        let inputs =
            AoInputs { depth: depth.input(ImageState::ShaderReadOnly), far_depth: None, normals: None, velocity: None, radiance: None };
        let enabled = EnabledFeatures { shader_storage_image_extended_formats: false, shader_output_layer: false, ..EnabledFeatures::ALL };
        let bare = deinterleaved_ssao::api::ExternalDevice { enabled, ..external(gpu) };
        // SAFETY: the test device's handles, which outlive the context.
        let context = unsafe { AoContext::new(&bare, &d24_desc()) }.expect("context");
        let unsupported = |case: &str, r: Result<(), Error>, needle: &str| {
            refused_as(
                gpu,
                case,
                r,
                |e| matches!(e, Error::DeviceUnsupported { missing, .. } if missing.iter().any(|m| m.contains(needle))),
            );
        };
        let invalid = |case: &str, r: Result<(), Error>, named: &str| {
            refused_as(gpu, case, r, |e| matches!(e, Error::InvalidParameter { field, .. } if *field == named));
        };
        pool.run_once(|cmd| {
            let with = |f: AoFrame| record(&context, cmd, &inputs, AoOutput::Owned, &f);
            unsupported(
                "compute without extended storage formats",
                with(AoFrame { backend: Backend::FusedCompute, ..frame() }),
                "the compute backend",
            );
            unsupported(
                "one layered draw without shaderOutputLayer",
                with(AoFrame { backend: Backend::RasterLayered, ..frame() }),
                "shaderOutputLayer",
            );
            let at_eye = AoFrame::new(Projection::Perspective { fov_y: 0.8, near: 0.0, far: 10.0, infinite: true });
            invalid("a near plane at the eye", with(at_eye), "AoFrame::projection");
            invalid(
                "a negative radius",
                with(AoFrame { params: AoParams { radius: -1.0, ..AoParams::default() }, ..frame() }),
                "AoParams::radius",
            );
            let steps = AoParams { steps: 0, ..AoParams::preset(Estimator::Gtao) };
            invalid("no horizon steps", with(AoFrame { params: steps, ..frame() }), "AoParams::steps");
            Ok(())
        })
        .expect("an empty submission");
    });
}

/// A depth image with a mip chain, given through a view of its level 0, runs as one of a
/// single level does, whether its description says every level (as it was made) or one:
/// the context reads, and moves between states, level 0 alone. (An outside client saw such
/// a frame never complete on one GPU driver, without a validation message.)
#[test]
fn a_depth_image_with_a_mip_chain_is_read_through_its_level_0() {
    with_gpu(|gpu| {
        let pool = CommandPool::new(gpu).expect("pool");
        let context = AoContext::on_gpu(gpu, &d24_desc()).expect("context");
        let chain = AppImage::new(gpu, Spec { levels: 4, ..Spec::depth() }.with_range(|r| r.level_count = 1));
        let as_made =
            AoInputs { depth: chain.input(ImageState::ShaderReadOnly), far_depth: None, normals: None, velocity: None, radiance: None };
        let one_level = InputImage { info: ImageInfo { mip_levels: 1, ..chain.info }, ..as_made.depth };
        let as_one_level = AoInputs { depth: one_level, ..as_made };
        for (case, inputs) in [("described with its 4 levels", &as_made), ("described as one level", &as_one_level)] {
            for backend in [Backend::Raster, Backend::FusedCompute] {
                let f = AoFrame { backend, ..frame() };
                let ran = pool.run_once(|cmd| {
                    to_shader_read(gpu, cmd, &chain);
                    record(&context, cmd, inputs, AoOutput::Owned, &f)
                });
                match ran {
                    Ok(()) => println!("{case}, {}: ran", backend.name()),
                    Err(Error::DeviceUnsupported { .. }) => println!("NOT RUN: {case}, {}: the device lacks the backend", backend.name()),
                    Err(e) => panic!("{case}, {}: {e}", backend.name()),
                }
                assert_eq!(gpu.messages().count(), 0, "{case}: the validation layer spoke (see the log)");
            }
        }
    });
}

/// After `resize`, the old size's inputs are refused, the new size's run.
#[test]
fn inputs_of_the_old_size_after_a_resize_are_refused() {
    with_gpu(|gpu| {
        let pool = CommandPool::new(gpu).expect("pool");
        let mut context = AoContext::on_gpu(gpu, &d24_desc()).expect("context");
        let old = AppImage::new(gpu, Spec::depth());
        let new = AppImage::new(gpu, Spec { size: (W + 8, H + 4), ..Spec::depth() });
        pool.run_once(|cmd| {
            to_shader_read(gpu, cmd, &old);
            record(
                &context,
                cmd,
                &AoInputs { depth: old.input(ImageState::ShaderReadOnly), far_depth: None, normals: None, velocity: None, radiance: None },
                AoOutput::Owned,
                &frame(),
            )
        })
        .expect("a frame at the old size");
        context.resize(W + 8, H + 4).expect("resize");
        pool.run_once(|cmd| {
            let stale =
                AoInputs { depth: old.input(ImageState::ShaderReadOnly), far_depth: None, normals: None, velocity: None, radiance: None };
            refused(gpu, "the old size's depth", record(&context, cmd, &stale, AoOutput::Owned, &frame()), ("depth", "size", "97x61"));
            to_shader_read(gpu, cmd, &new);
            record(
                &context,
                cmd,
                &AoInputs { depth: new.input(ImageState::ShaderReadOnly), far_depth: None, normals: None, velocity: None, radiance: None },
                AoOutput::Owned,
                &frame(),
            )
        })
        .expect("a frame at the new size");
    });
}

/// With a history, a resize makes images no submission cleared: the frames recorded
/// before one of them is seen finished clear them from UNDEFINED (two in one command
/// buffer here), the frames after read them at rest; synchronization validation, the
/// oracle, finds no layout mismatch either way.
#[test]
fn the_history_after_a_resize_is_cleared_by_the_frames_themselves() {
    with_gpu(|gpu| {
        let pool = CommandPool::new(gpu).expect("pool");
        let mut context = AoContext::on_gpu(gpu, &AoDesc { history: true, ..d24_desc() }).expect("context");
        let projection = Projection::Perspective { fov_y: 0.8, near: 0.1, far: 200.0, infinite: false };
        let with_history = AoFrame::preset(deinterleaved_ssao::api::Preset::High, projection);
        let run = |depth: &AppImage, frames: usize, context: &AoContext| {
            pool.run_once(|cmd| {
                to_shader_read(gpu, cmd, depth);
                for _ in 0..frames {
                    let inputs = AoInputs {
                        depth: depth.input(ImageState::ShaderReadOnly),
                        far_depth: None,
                        normals: None,
                        velocity: None,
                        radiance: None,
                    };
                    record(context, cmd, &inputs, AoOutput::Owned, &with_history)?;
                }
                Ok(())
            })
        };
        run(&AppImage::new(gpu, Spec::depth()), 1, &context).expect("a frame before the resize");
        context.resize(W + 8, H + 4).expect("resize");
        let new = AppImage::new(gpu, Spec { size: (W + 8, H + 4), ..Spec::depth() });
        run(&new, 2, &context).expect("two frames before any since the resize finished");
        run(&new, 2, &context).expect("two frames after");
        assert_eq!(context.pending_frames(), Vec::<u64>::new());
    });
}

/// Two frames recorded A then B, submitted B then A in one batch, then A again: each
/// frame's first barrier waits for whatever ran before it on the queue, so synchronization
/// validation finds no hazard and no layout mismatch.
#[test]
fn frames_submitted_in_another_order_or_again_run_clean() {
    with_gpu(|gpu| {
        let d = &gpu.device;
        let context = AoContext::on_gpu(gpu, &d24_desc()).expect("context");
        let depth = AppImage::new(gpu, Spec::depth());
        let info = vk::CommandPoolCreateInfo::default().queue_family_index(gpu.queue_family);
        // SAFETY: plain object creation on the test device; destroyed below after the waits.
        let pool = unsafe { d.create_command_pool(&info, None) }.expect("pool");
        let alloc =
            vk::CommandBufferAllocateInfo::default().command_pool(pool).level(vk::CommandBufferLevel::PRIMARY).command_buffer_count(2);
        // SAFETY: as above.
        let cmds = unsafe { d.allocate_command_buffers(&alloc) }.expect("command buffers");
        for (&cmd, mode) in cmds.iter().zip([deinterleaved_ssao::ssao::Mode::Deinterleaved, deinterleaved_ssao::ssao::Mode::Full]) {
            // SAFETY: a fresh command buffer of this device, recorded once.
            unsafe { d.begin_command_buffer(cmd, &vk::CommandBufferBeginInfo::default()) }.expect("begin");
            to_shader_read(gpu, cmd, &depth);
            let f = AoFrame { mode, ..frame() };
            record(
                &context,
                cmd,
                &AoInputs {
                    depth: depth.input(ImageState::ShaderReadOnly),
                    far_depth: None,
                    normals: None,
                    velocity: None,
                    radiance: None,
                },
                AoOutput::Owned,
                &f,
            )
            .expect("record");
            // SAFETY: recording.
            unsafe { d.end_command_buffer(cmd) }.expect("end");
        }
        let submit = |order: &[vk::CommandBuffer]| {
            let infos: Vec<vk::SubmitInfo> =
                order.iter().map(|c| vk::SubmitInfo::default().command_buffers(std::slice::from_ref(c))).collect();
            // SAFETY: the command buffers are executable and not pending (each batch is waited for).
            unsafe {
                d.queue_submit(gpu.queue, &infos, vk::Fence::null()).expect("submit");
                d.queue_wait_idle(gpu.queue).expect("wait");
            }
        };
        submit(&[cmds[1], cmds[0]]);
        submit(&[cmds[0]]);
        assert_eq!(gpu.messages().count(), 0, "the validation layer spoke (see the log)");
        // SAFETY: the queue is idle; the pool's command buffers go with it.
        unsafe { d.destroy_command_pool(pool, None) };
        drop(depth);
        drop(context);
    });
}

/// The `embed` example (an application of its own) under validation: a size or device it
/// cannot have, and a lost device at each call of the library's that creates nothing
/// (creation, the upload's submit and wait, the context's teardown), end it with one
/// `error:` line, a non-zero exit, no validation message, no panic and no hang.
#[test]
fn the_embed_example_reports_each_failure_in_one_line() {
    if !cfg!(feature = "fault-injection") {
        panic!("this test injects Vulkan failures: run the tests with --features fault-injection (scripts/test.sh does)");
    }
    let embed = example("embed");
    let device = test_device();
    let png = temp_path("misuse-embed.png");
    let run = |args: &[&str], fail: Option<u32>| {
        let mut c = std::process::Command::new(&embed);
        c.args(["--validate", "--device", &device, "--output"]).arg(&png).args(args);
        if let Some(n) = fail {
            c.env("DSSAO_FAIL_VULKAN_CALL", format!("{n}:device-lost"));
        }
        let out = c.output().expect("the example runs");
        (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    let one_error = |case: &str, (ok, stderr): (bool, String), needle: &str| {
        assert!(!ok, "{case}: the example succeeded");
        assert_eq!(stderr.lines().count(), 1, "{case}: one line expected, got {stderr:?}");
        assert!(stderr.starts_with("error: ") && stderr.contains(needle), "{case}: {stderr:?}");
        println!("{case}: {}", stderr.trim());
    };
    one_error("an empty size", run(&["--size", "0x5"], None), "at least 1");
    one_error("a size past the device's", run(&["--size", "20000x20000"], None), "allows at most 16384x16384");
    let (ok, stderr) = {
        let mut c = std::process::Command::new(&embed);
        let out = c.args(["--validate", "--device", "no-such-device"]).output().expect("the example runs");
        (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    one_error("no such device", (ok, stderr), "no-such-device");
    let mut n = 1;
    loop {
        let (ok, stderr) = run(&["--size", "33x17"], Some(n));
        if ok {
            assert!(stderr.trim().is_empty(), "call {n}: {stderr}");
            break;
        }
        one_error(&format!("device lost at call {n}"), (ok, stderr), "the GPU was lost");
        n += 1;
        assert!(n < 500, "the example never got past an injected failure");
    }
    assert!(n > 10, "only {} of the library's calls failed by injection", n - 1);
}

/// A device created without `VK_KHR_push_descriptor`: said truthfully, said falsely (the
/// device does not resolve the extension's command), or on an instance of Vulkan 1.0, the
/// context is a typed `DeviceUnsupported` naming what is missing, never an abort.
#[test]
fn a_device_without_push_descriptors_is_refused() {
    with_gpu(|gpu| {
        let priorities = [1.0f32];
        let queues = [vk::DeviceQueueCreateInfo::default().queue_family_index(gpu.queue_family).queue_priorities(&priorities)];
        let (mut f12, mut f13) = required_features();
        let info = vk::DeviceCreateInfo::default().queue_create_infos(&queues).push_next(&mut f12).push_next(&mut f13);
        // SAFETY: the info and its chain are live locals.
        let enabled = unsafe { EnabledFeatures::of(&info) };
        let expected = EnabledFeatures {
            push_descriptor: false,
            shader_storage_image_extended_formats: false,
            shader_output_layer: false,
            ..EnabledFeatures::ALL
        };
        assert_eq!(enabled, expected, "what the create info enabled");
        // SAFETY: a device of the test's own physical device, destroyed below.
        let device = unsafe { gpu.instance.create_device(gpu.physical, &info, None) }.expect("a device without push descriptors");
        // SAFETY: queue 0 of the family was asked for.
        let queue = unsafe { device.get_device_queue(gpu.queue_family, 0) };
        let plain = deinterleaved_ssao::api::ExternalDevice { device: &device, queue, enabled, ..external(gpu) };
        let refusal = |case: &str, external: &deinterleaved_ssao::api::ExternalDevice, needle: &str| {
            // SAFETY: live handles of the test's instance; the context is never made.
            let made = unsafe { AoContext::new(external, &d24_desc()) }.map(drop);
            refused_as(
                gpu,
                case,
                made,
                |e| matches!(e, Error::DeviceUnsupported { missing, .. } if missing.iter().any(|m| m.contains(needle))),
            );
        };
        refusal("push descriptors not enabled, as said", &plain, "VK_KHR_push_descriptor");
        let lying = deinterleaved_ssao::api::ExternalDevice { enabled: EnabledFeatures::ALL, ..plain };
        refusal("push descriptors said enabled, but not", &lying, "vkCmdPushDescriptorSetKHR");
        let old = deinterleaved_ssao::api::ExternalDevice { api_version: vk::API_VERSION_1_0, ..external(gpu) };
        refusal("an instance of Vulkan 1.0", &old, "an instance of Vulkan 1.3");
        // SAFETY: nothing was made on the device.
        unsafe { device.destroy_device(None) };
    });
}

/// The output is the depth's own image, or the normals are: refused before anything is
/// recorded, naming both.
#[test]
fn an_output_that_is_an_input_is_refused() {
    with_gpu(|gpu| {
        let pool = CommandPool::new(gpu).expect("pool");
        let context = AoContext::on_gpu(gpu, &d24_desc()).expect("context");
        let depth = AppImage::new(gpu, Spec::depth());
        let inputs =
            AoInputs { depth: depth.input(ImageState::ShaderReadOnly), far_depth: None, normals: None, velocity: None, radiance: None };
        let aliased = AoOutput::External(InputImage {
            info: ImageInfo { format: vk::Format::R8_UNORM, ..depth.info },
            ..depth.input(ImageState::Undefined)
        });
        pool.run_once(|cmd| {
            let given = format!("the depth image, {:?}", depth.image);
            let r = record(&context, cmd, &inputs, aliased, &frame());
            refused_as(
                gpu,
                "the depth as the output",
                r,
                |e| matches!(e, Error::InvalidInput { image: "output", field: "image handle", given: g, .. } if *g == given),
            );
            Ok(())
        })
        .expect("an empty submission");
        let gbuffer = AoContext::on_gpu(gpu, &AoDesc { normals: Normals::Gbuffer, ..d24_desc() }).expect("context");
        let same = AoInputs {
            depth: depth.input(ImageState::ShaderReadOnly),
            far_depth: None,
            normals: Some(depth.input(ImageState::ShaderReadOnly)),
            velocity: None,
            radiance: None,
        };
        pool.run_once(|cmd| {
            let r = record(&gbuffer, cmd, &same, AoOutput::Owned, &frame());
            refused_as(gpu, "the depth as the normals", r, |e| {
                matches!(e, Error::InvalidInput { image: "normals", field: "image handle", .. })
            });
            Ok(())
        })
        .expect("an empty submission");
    });
}

/// A frame recorded and never submitted stays pending (no wait: it is read from the
/// context's own marks), a resize is refused while it is, and once the caller discards it
/// the resize and the drop go ahead; frames that ran are not pending.
#[test]
fn a_recorded_frame_that_never_ran_is_pending_until_discarded() {
    with_gpu(|gpu| {
        let pool = CommandPool::new(gpu).expect("pool");
        let mut context = AoContext::on_gpu(gpu, &d24_desc()).expect("context");
        let depth = AppImage::new(gpu, Spec::depth());
        let inputs =
            AoInputs { depth: depth.input(ImageState::ShaderReadOnly), far_depth: None, normals: None, velocity: None, radiance: None };
        pool.run_once(|cmd| {
            to_shader_read(gpu, cmd, &depth);
            record(&context, cmd, &inputs, AoOutput::Owned, &frame())
        })
        .expect("a frame that runs");
        assert_eq!(context.pending_frames(), Vec::<u64>::new());
        let info = vk::CommandPoolCreateInfo::default().queue_family_index(gpu.queue_family);
        // SAFETY: plain object creation on the test device; destroyed below.
        let raw_pool = unsafe { gpu.device.create_command_pool(&info, None) }.expect("pool");
        let alloc = vk::CommandBufferAllocateInfo::default().command_pool(raw_pool).command_buffer_count(1);
        // SAFETY: as above.
        let cmd = unsafe { gpu.device.allocate_command_buffers(&alloc) }.expect("a command buffer")[0];
        // SAFETY: a fresh command buffer of this device.
        unsafe { gpu.device.begin_command_buffer(cmd, &vk::CommandBufferBeginInfo::default()) }.expect("begin");
        record(&context, cmd, &inputs, AoOutput::Owned, &frame()).expect("a frame never submitted");
        // SAFETY: recording.
        unsafe { gpu.device.end_command_buffer(cmd) }.expect("end");
        assert_eq!(context.pending_frames(), vec![2], "the second frame never ran");
        match context.resize(W + 4, H) {
            Err(Error::FramesPending { frames }) => assert_eq!(frames, vec![2]),
            other => panic!("a resize with a pending frame: {other:?}"),
        }
        // SAFETY: the command buffer is never submitted; its pool is destroyed below.
        assert_eq!(unsafe { context.discard_pending_frames() }, vec![2]);
        assert_eq!(context.pending_frames(), Vec::<u64>::new());
        context.resize(W + 4, H).expect("a resize with nothing pending");
        let started = std::time::Instant::now();
        drop(context);
        assert!(started.elapsed() < std::time::Duration::from_secs(1), "the drop waited for a discarded frame");
        // SAFETY: the command buffer was never submitted; destroying the pool frees it.
        unsafe { gpu.device.destroy_command_pool(raw_pool, None) };
    });
}
