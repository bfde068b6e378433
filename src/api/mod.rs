//! Deinterleaved SSAO in your own Vulkan renderer.
//!
//! An [`AoContext`] is made once from your device ([`ExternalDevice`]) and a description
//! of what it will be given ([`AoDesc`]: size, MSAA samples, the depth's format and Z
//! convention, whether you give normals, the output format). This module is a thin face
//! over the crate's AO stage (`ssao::stage::AoStage`): [`AoDesc`] and [`AoFrame`] are the
//! stage's own types, so the project's renderer and your application run the same code. Each frame,
//! [`AoContext::record`] records the whole AO stage into your command buffer, from your
//! depth (and normals) to AO in your output image (or one the context owns). It never
//! submits, never waits and creates no Vulkan object and no GPU memory per frame.
//!
//! ```no_run
//! # use deinterleaved_ssao::api::*;
//! # use ash::vk;
//! # fn example(external: &ExternalDevice, cmd: vk::CommandBuffer, depth: (vk::Image, vk::ImageView, ImageInfo),
//! #            ao: (vk::Image, vk::ImageView, ImageInfo)) -> Result<(), deinterleaved_ssao::Error> {
//! let desc = AoDesc { width: 1920, height: 1080, depth: DepthDesc { format: DepthFormat::D24UnormS8Uint, z: ZConvention::Standard },
//!                     ..AoDesc::default() };
//! // SAFETY: `external` names a live device made as `ExternalDevice` documents.
//! let context = unsafe { AoContext::new(external, &desc)? };
//! let frame = AoFrame::new(Projection::Perspective { fov_y: 0.8, near: 0.1, far: 500.0, infinite: false });
//! // ImageInfo::new(&image_create_info, &view_create_info): how each image was made.
//! let inputs = AoInputs { depth: InputImage { image: depth.0, view: depth.1, state: ImageState::DepthAttachment, info: depth.2 },
//!                         normals: None };
//! let output = AoOutput::External(InputImage { image: ao.0, view: ao.1, state: ImageState::ShaderReadOnly, info: ao.2 });
//! context.record(cmd, &inputs, output, &frame)?;
//! // The AO is now in SHADER_READ_ONLY_OPTIMAL, visible to fragment and compute shaders.
//! # Ok(()) }
//! ```
//!
//! # What `record` expects and leaves
//!
//! | image | on entry | on exit |
//! |---|---|---|
//! | depth | the layout and last writer its [`ImageState`] names (a depth attachment: the depth aspect in `DEPTH_ATTACHMENT_OPTIMAL`, written by the fragment tests; a stencil aspect is never touched) | `SHADER_READ_ONLY_OPTIMAL`; last read by the fragment or compute shader stage: a later write must wait for `FRAGMENT_SHADER \| COMPUTE_SHADER` |
//! | normals (optional) | as its [`ImageState`] names | as the depth |
//! | output (yours) | as its [`ImageState`] names; its contents are discarded | `SHADER_READ_ONLY_OPTIMAL`; its writes visible to `FRAGMENT_SHADER \| COMPUTE_SHADER` sampled reads |
//!
//! Every barrier between those states is recorded by `record` (synchronization2), and
//! every intermediate image is the context's own.
//!
//! # What is refused, and how
//!
//! Nothing reaches the GPU that the context can tell is wrong: each refusal is a typed
//! [`Error`](crate::Error) before a single command is recorded (or an object made).
//!
//! `AoContext::new` refuses a description the device cannot run:
//!
//! | what | error |
//! |---|---|
//! | a width or height of 0, past `maxImageDimension2D` (or the framebuffer limits), or images that could not fit the device's memory | `InvalidSize`, with the limit or the memory needed |
//! | a sample count not 1, 2, 4 or 8 | `InvalidParameter` |
//! | a sample count the device cannot render depth at or sample (`framebufferDepthSampleCounts`, `sampledImageDepthSampleCounts`; with given normals the colour ones too) | `DeviceUnsupported`, naming each limit and what it offers |
//! | a depth format the device cannot sample | `DeviceUnsupported` |
//! | an output format not in [`OUTPUT_FORMATS`], or one the device cannot render and sample | `InvalidInput` (`output`, `format`); `DeviceUnsupported` |
//! | a normals format not in [`NORMALS_FORMATS`], or one the device cannot sample | `InvalidInput` (`normals`, `format`); `DeviceUnsupported` |
//! | a compute workgroup past the device's limits, or whose shared-memory tiles do not fit | `InvalidParameter` |
//!
//! `AoContext::record` refuses each image whose [`ImageInfo`] does not match the
//! description, as `Error::InvalidInput { image, field, expected, given }` (`image` is
//! `depth`, `normals` or `output`):
//!
//! | field | what it must be |
//! |---|---|
//! | `presence` | normals given exactly when the description says `Normals::Gbuffer` |
//! | `image handle`, `view handle` | not `VK_NULL_HANDLE` |
//! | `format`, `view format` | the description's depth format, normals format or output format, in the image and in the view |
//! | `size` | the description's width x height (level 0); after `resize`, the new one |
//! | `sample count` | the description's for the depth and the normals, 1 for the output |
//! | `usage` | `SAMPLED`; the output `COLOR_ATTACHMENT` too (the last pass into your image is a draw, whatever the backend) |
//! | `view type` | `TYPE_2D` |
//! | `view aspect` | `DEPTH` alone for a depth format (a D24S8 view with the stencil aspect is refused), `COLOR` otherwise |
//! | `view levels`, `view layers` | level 0 and layer 0 alone (`REMAINING_*` counts resolved from the image's) |
//! | `state` | depth: `DepthAttachment` or `ShaderReadOnly` (linear depth: `ColorAttachment`, `ComputeWrite` or `ShaderReadOnly`); normals as linear depth; output any but `DepthAttachment`; and one its usage allows (`DepthAttachment` needs `DEPTH_STENCIL_ATTACHMENT`, `ColorAttachment` `COLOR_ATTACHMENT`, `ComputeWrite` `STORAGE`) |
//!
//! It also refuses a frame whose backend the device was not made for (`DeviceUnsupported`:
//! compute without `shaderStorageImageExtendedFormats`, `RasterLayered` without
//! `shaderOutputLayer`), parameters out of range and a projection no depth comes from
//! (`InvalidParameter`).
//!
//! # What no description shows: the rules you keep
//!
//! - **The descriptions are true.** Vulkan cannot be asked how an image was made, so
//!   `record` checks the [`ImageInfo`] it is given, not the image; [`ImageInfo::new`] from
//!   the create infos you made the image and view with keeps it true. The contents are
//!   yours too: depth from the [`Projection`] the frame names.
//! - **`cmd` is recording, from a pool of `queue_family_index`**, and is submitted to a
//!   queue of that family. The context's images are exclusive to that family.
//! - **Frames of one context run one at a time**: on one queue, or on several with
//!   semaphores ordering them, since they share the context's intermediate images. Within
//!   that, any order is safe: each frame's first barrier waits for every earlier command on
//!   the queue, so frames may be submitted in another order than recorded, a recorded one
//!   submitted again or never (`tests/misuse.rs` holds this to synchronization
//!   validation). Two contexts share nothing and may run at once.
//! - **`resize` and drop wait for the device to be idle** (`vkDeviceWaitIdle`, so no other
//!   thread may be submitting to any of its queues then); pending frames are finished
//!   before their images go. Inputs of the old size are refused after a resize.
//! - **A lost device** is yours to see at your submit or fence; where the context waits
//!   itself (its creation's upload, `resize`, drop) it returns or keeps a typed
//!   `Error::Vulkan { result: ERROR_DEVICE_LOST, .. }`: drop never panics or hangs after a
//!   loss, and what it could not report is in [`crate::error::unreported_failure`].
//!
//! # Conventions
//!
//! The depth is hardware depth from a [`Projection`] in one of the [`ZConvention`]s, or
//! already-linear view depth ([`DepthFormat::LinearR32Sfloat`]). Given normals are
//! view-space unit normals encoded `n * 0.5 + 0.5` in a four-channel UNORM or float image,
//! in the AO passes' view space: x right, y down, z away from the eye (a right-handed
//! view space with y and z negated). The AO written is in [0, 1], 1 unoccluded, with the
//! parameters' power applied, the average over the MSAA samples.
#![deny(missing_docs)]

mod check;

use ash::vk;

use crate::error::{Error, Result};
use crate::ssao::stage::{AoStage, StageInputs};
use crate::vk::commands::CommandPool;
use crate::vk::record::Recorder;
use crate::vk::sync::State;
use crate::vk::{Gpu, Image, ImageDesc};

pub use crate::projection::{DepthDesc, DepthFormat, Projection, ZConvention};
pub use crate::ssao::config::{AoDesc, AoFrame, MsaaAo, Normals, Show, Split, DEFAULT_WORKGROUP, NORMALS_FORMATS};
pub use crate::ssao::{AoParams, Backend, Mode, PassConstants};
pub use crate::vk::context::ExternalDevice;
pub use crate::vk::device::{required_features, REQUIRED_DEVICE_EXTENSIONS};
pub use check::ImageInfo;

/// The output formats an [`AoContext`] writes.
pub const OUTPUT_FORMATS: [vk::Format; 2] = [vk::Format::R8_UNORM, vk::Format::R16_SFLOAT];

/// What an input image was last used as, before `record`: the state its barrier starts
/// from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageState {
    /// Written as a depth attachment, its depth aspect in `DEPTH_ATTACHMENT_OPTIMAL`
    /// (separate depth and stencil layouts, as Vulkan 1.2 has them: a D24S8 image's stencil
    /// aspect keeps whatever layout it is in, untouched by `record`).
    DepthAttachment,
    /// Written as a colour attachment (`COLOR_ATTACHMENT_OPTIMAL`).
    ColorAttachment,
    /// Written by a compute shader as a storage image (`GENERAL`).
    ComputeWrite,
    /// In `SHADER_READ_ONLY_OPTIMAL` with its writes visible to fragment and compute
    /// shaders (or, for the output, last sampled there).
    ShaderReadOnly,
    /// Never used, or its contents are not needed (the output only).
    Undefined,
}

impl ImageState {
    fn state(self) -> State {
        match self {
            ImageState::DepthAttachment => State::DepthAttachment,
            ImageState::ColorAttachment => State::ColorAttachment,
            ImageState::ComputeWrite => State::ComputeStorageWrite,
            ImageState::ShaderReadOnly => State::ShaderSampled,
            ImageState::Undefined => State::Undefined,
        }
    }
}

/// One of your images, as `record` is given it.
#[derive(Clone, Copy, Debug)]
pub struct InputImage {
    /// The image.
    pub image: vk::Image,
    /// A 2D view of its level 0 and layer 0 (the depth aspect alone of a depth format).
    pub view: vk::ImageView,
    /// What it was last used as.
    pub state: ImageState,
    /// How the image and its view were made: what `record` checks it against.
    pub info: ImageInfo,
}

/// What one frame reads.
#[derive(Clone, Copy, Debug)]
pub struct AoInputs {
    /// The depth, in the description's format and sample count.
    pub depth: InputImage,
    /// The normals, where the description says they are given.
    pub normals: Option<InputImage>,
}

/// Where one frame's AO goes.
#[derive(Clone, Copy, Debug)]
pub enum AoOutput {
    /// The context's own image ([`AoContext::output`]).
    Owned,
    /// Your image, of the description's output format and size.
    External(InputImage),
}

/// The AO stage on your device: its pipelines, its intermediate images and (optionally
/// used) an output image of its own. Dropping it waits for the device to be idle, since
/// its objects may still be in use by a submitted frame.
pub struct AoContext {
    stage: AoStage,
}

impl AoContext {
    /// A context on your device.
    ///
    /// # Safety
    /// As [`Gpu::from_external`]: every handle of `device` must be valid, stay valid until
    /// the context is dropped, and the device must have been created with
    /// [`REQUIRED_DEVICE_EXTENSIONS`] and [`required_features`]. Creation submits one
    /// upload to `device.queue` and waits for it; nothing else in the context submits.
    pub unsafe fn new(device: &ExternalDevice, desc: &AoDesc) -> Result<AoContext> {
        // SAFETY: the caller's contract, passed on.
        let gpu = unsafe { Gpu::from_external(device, &crate::ssao::device::requirements()) }?;
        AoContext::on_gpu(&gpu, desc)
    }

    /// A context on a device this library made (`vk::Gpu::new`).
    pub fn on_gpu(gpu: &std::sync::Arc<Gpu>, desc: &AoDesc) -> Result<AoContext> {
        if !OUTPUT_FORMATS.contains(&desc.output_format) {
            return Err(Error::InvalidInput {
                image: "output",
                field: "format",
                expected: "R8_UNORM or R16_SFLOAT (api::OUTPUT_FORMATS)".into(),
                given: format!("{:?}", desc.output_format),
            });
        }
        let pool = CommandPool::new(gpu)?;
        Ok(AoContext { stage: AoStage::new(gpu, &pool, desc)? })
    }

    /// The description it was made with (and resized to).
    pub fn desc(&self) -> &AoDesc {
        self.stage.desc()
    }

    /// The context's own output image and its view (what [`AoOutput::Owned`] writes).
    pub fn output(&self) -> (vk::Image, vk::ImageView) {
        let o = &self.stage.targets().output;
        (o.raw, o.view)
    }

    /// New intermediate images (and own output) for another size. It waits for the device
    /// to be idle first, since a submitted frame may still use the old ones; frames after it
    /// must give inputs of the new size (others are refused).
    pub fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.stage.gpu.wait_idle()?;
        self.stage.resize(width, height)
    }

    /// Records one frame's AO into `cmd` (recording, from a pool of the device's queue
    /// family): every barrier from the inputs' states on, the AO stage, and the output left
    /// as the module's table says. Refused before anything is recorded: a frame whose
    /// backend the device cannot run, parameters out of range, a projection no depth comes
    /// from, normals given where none were described (or none where they were).
    pub fn record(&self, cmd: vk::CommandBuffer, inputs: &AoInputs, output: AoOutput, frame: &AoFrame) -> Result<()> {
        let d = self.stage.desc();
        check::frame_images(d, inputs, &output)?;
        self.stage.check_frame(frame)?;
        let samples = vk::SampleCountFlags::from_raw(d.samples);
        let wrap = |name: &str, i: &InputImage, format: vk::Format, usage: vk::ImageUsageFlags, samples: vk::SampleCountFlags| {
            let desc = ImageDesc::new(name, format, d.width, d.height, usage).samples(samples);
            Image::external(&self.stage.gpu, i.image, i.view, desc, i.state.state())
        };
        let sampled = vk::ImageUsageFlags::SAMPLED;
        let depth = wrap("depth (application's)", &inputs.depth, d.depth.format.vk(), sampled, samples);
        let normals = inputs.normals.map(|n| wrap("normals (application's)", &n, d.normals_format, sampled, samples));
        let external = match output {
            AoOutput::Owned => None,
            AoOutput::External(o) => Some(wrap(
                "ao (application's)",
                &o,
                d.output_format,
                sampled | vk::ImageUsageFlags::COLOR_ATTACHMENT,
                vk::SampleCountFlags::TYPE_1,
            )),
        };
        let out = external.as_ref().unwrap_or(&self.stage.targets().output);
        // Frames may run in another order than they were recorded in, or a recorded one
        // not at all: each starts from whatever came before it on the queue.
        self.stage.forget_states();
        let mut rec = Recorder::new(&self.stage.gpu, cmd, None);
        self.stage.record(&mut rec, StageInputs { depth: &depth, normals: normals.as_ref() }, out, frame)?;
        rec.transition(out, &out.whole(), State::ShaderSampled, crate::vk::sync::Contents::Keep);
        rec.flush();
        Ok(())
    }

    /// The constants every pass of `frame` is given (what the CPU reference,
    /// `ssao::reference`, takes to check a frame).
    pub fn constants(&self, frame: &AoFrame) -> PassConstants {
        self.stage.constants(frame)
    }
}

impl Drop for AoContext {
    fn drop(&mut self) {
        if let Err(e) = self.stage.gpu.wait_idle() {
            crate::error::log_teardown("waiting before the AO context goes", &e);
        }
    }
}
