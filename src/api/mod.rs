//! Deinterleaved SSAO in your own Vulkan renderer.
//!
//! An [`AoContext`] is made once from your device ([`ExternalDevice`]) and a description
//! of what it will be given ([`AoDesc`]: size, MSAA samples, the depth's format and Z
//! convention, whether you give normals, the output format). Each frame,
//! [`AoContext::record`] records the whole AO stage into your command buffer, from your
//! depth (and normals) to AO in your output image (or one the context owns). It never
//! submits, never waits and creates no Vulkan object and no GPU memory per frame. The
//! context allocates the memory of its own images itself, on your device: whatever you
//! allocate with (gpu-allocator of any version, VMA, your own, nothing) is yours alone.
//!
//! ```no_run
//! # use deinterleaved_ssao::api::*;
//! # use deinterleaved_ssao::ash::vk;
//! # fn example(external: &ExternalDevice, cmd: vk::CommandBuffer, depth: (vk::Image, vk::ImageView, ImageInfo),
//! #            ao: (vk::Image, vk::ImageView, ImageInfo)) -> Result<(), deinterleaved_ssao::Error> {
//! let desc = AoDesc { width: 1920, height: 1080, depth: DepthDesc { format: DepthFormat::D24UnormS8Uint, z: ZConvention::Standard },
//!                     ..AoDesc::default() };
//! // SAFETY: `external` names a live device made as `ExternalDevice` documents.
//! let context = unsafe { AoContext::new(external, &desc)? };
//! let frame = AoFrame::new(Projection::Perspective { fov_y: 0.8, near: 0.1, far: 500.0, infinite: false });
//! // ImageInfo::new(&image_create_info, &view_create_info): how each image was made.
//! let inputs = AoInputs { depth: InputImage { image: depth.0, view: depth.1, state: ImageState::DepthAttachment, info: depth.2 },
//!                         far_depth: None, normals: None, velocity: None, radiance: None };
//! let output = AoOutput::External(InputImage { image: ao.0, view: ao.1, state: ImageState::ShaderReadOnly, info: ao.2 });
//! // SAFETY: `cmd` is recording, the images are live and described truthfully, and the
//! // command buffer is submitted (if at all) while `context` lives.
//! unsafe { context.record(cmd, &inputs, output, &frame)? };
//! // The AO is now in SHADER_READ_ONLY_OPTIMAL, visible to fragment and compute shaders.
//! # Ok(()) }
//! ```
//!
//! # The device
//!
//! Vulkan 1.3 (the instance created for 1.3 or later, too), a queue family with graphics,
//! compute and timestamps, 8 colour attachments per draw, and, enabled at device creation:
//! [`REQUIRED_DEVICE_EXTENSIONS`] and [`required_features`] (synchronization2,
//! dynamicRendering, maintenance4, separateDepthStencilLayouts). Two features are optional:
//! `shaderStorageImageExtendedFormats` (the compute backends) and `shaderOutputLayer`
//! (the raster-layered backend). Vulkan cannot be asked what a device enabled, so you say,
//! in [`ExternalDevice::enabled`] ([`EnabledFeatures::of`] reads your `VkDeviceCreateInfo`);
//! `AoContext::new` checks that and, for each command the library calls beyond Vulkan 1.0,
//! that your device resolves it: a device without push descriptors is a typed
//! `DeviceUnsupported`, never an abort in a missing function.
//!
//! # What `record` expects and leaves
//!
//! | image | on entry | on exit |
//! |---|---|---|
//! | depth, far-side depth (optional) | the layout and last writer its [`ImageState`] names (a depth attachment: the depth aspect in `DEPTH_ATTACHMENT_OPTIMAL`, written by the fragment tests; a stencil aspect is never touched) | `SHADER_READ_ONLY_OPTIMAL`; last read by the fragment or compute shader stage: a later write must wait for `FRAGMENT_SHADER \| COMPUTE_SHADER` |
//! | normals (optional) | as its [`ImageState`] names | as the depth |
//! | motion vectors (optional) | as its [`ImageState`] names | as the depth |
//! | radiance (optional) | as its [`ImageState`] names | as the depth |
//! | indirect light (the context's, [`AoContext::indirect`]; frames that give radiance) | anything | `SHADER_READ_ONLY_OPTIMAL`, as the output |
//! | output (yours) | as its [`ImageState`] names; its contents are discarded | `SHADER_READ_ONLY_OPTIMAL`; its writes visible to `FRAGMENT_SHADER \| COMPUTE_SHADER` sampled reads |
//!
//! Every barrier between those states is recorded by `record` (synchronization2), and
//! every intermediate image is the context's own.
//!
//! # What is refused, and how
//!
//! Nothing reaches the GPU that the context can tell is wrong: each refusal is a typed
//! [`Error`] before a single command is recorded (or an object made). Errors name what you
//! set: a field (`AoParams::radius`, `AoDesc::samples`), an image and its property, a
//! device feature.
//!
//! `AoContext::new` refuses a description the device cannot run:
//!
//! | what | error |
//! |---|---|
//! | a device or instance older than Vulkan 1.3, a required extension or feature not enabled (as [`ExternalDevice::enabled`] says, or as the commands the device resolves show), or not offered; a queue family without graphics, compute or timestamps | `DeviceUnsupported`, naming each |
//! | a width or height of 0, past `maxImageDimension2D` (or the framebuffer limits), or images that could not fit the device's memory | `InvalidSize`, with the limit or the memory needed |
//! | a sample count not 1, 2, 4 or 8 | `InvalidParameter` (`AoDesc::samples`) |
//! | a sample count the device cannot render depth at or sample (`framebufferDepthSampleCounts`, `sampledImageDepthSampleCounts`; with given normals the colour ones too) | `DeviceUnsupported`, naming each limit and what it offers |
//! | a depth format the device cannot sample | `DeviceUnsupported` |
//! | an output format not in [`OUTPUT_FORMATS`], or one the device cannot render and sample | `InvalidInput` (`output`, `format`); `DeviceUnsupported` |
//! | a normals format not in [`NORMALS_FORMATS`], or one the device cannot sample | `InvalidInput` (`normals`, `format`); `DeviceUnsupported` |
//! | motion vectors (`AoDesc::velocity`) without a history (`AoDesc::history`) | `InvalidParameter` (`AoDesc::velocity`) |
//! | one bounce (`AoDesc::indirect`) without the bitmask estimator or the raster backend allowed, or with MSAA | `InvalidParameter` (`AoDesc::indirect`) |
//! | a motion-vector format not in [`VELOCITY_FORMATS`], or one the device cannot sample | `InvalidInput` (`velocity`, `format`); `DeviceUnsupported` |
//! | a compute workgroup past the device's limits, or whose shared-memory tiles do not fit | `InvalidParameter` (`AoDesc::workgroup`) |
//! | no mode, estimator or backend allowed | `InvalidParameter` (`AoDesc::modes`, `estimators`, `backends`) |
//!
//! `AoContext::record` refuses each image whose [`ImageInfo`] does not match the
//! description, as `Error::InvalidInput { image, field, expected, given }` (`image` is
//! `depth`, `far_depth`, `normals`, `velocity`, `radiance` or `output`):
//!
//! | field | what it must be |
//! |---|---|
//! | `presence` | the far-side depth given exactly when the description has `far_side`; normals given exactly when the description says `Normals::Gbuffer`; motion vectors exactly when it has `velocity`; radiance only when it has `indirect` |
//! | `image handle`, `view handle` | not `VK_NULL_HANDLE`; the output not the image of an input (nor one input another's) |
//! | `format`, `view format` | the description's depth (for the far-side depth too), normals, motion-vector or output format, [`RADIANCE_FORMAT`] for the radiance, in the image and in the view |
//! | `size` | the description's width x height (level 0); after `resize`, the new one |
//! | `sample count` | the description's for the depth, the far-side depth and the normals, 1 for the motion vectors, the radiance and the output |
//! | `usage` | `SAMPLED`; the output `COLOR_ATTACHMENT` too (the last pass into your image is a draw, whatever the backend) |
//! | `view type` | `TYPE_2D` |
//! | `view aspect` | `DEPTH` alone for a depth format (a D24S8 view with the stencil aspect is refused), `COLOR` otherwise |
//! | `view levels`, `view layers` | level 0 and layer 0 alone (`REMAINING_*` counts resolved from the image's) |
//! | `state` | depth and far-side depth: `DepthAttachment` or `ShaderReadOnly` (linear depth: `ColorAttachment`, `ComputeWrite` or `ShaderReadOnly`); normals and motion vectors as linear depth; output any but `DepthAttachment`; and one its usage allows (`DepthAttachment` needs `DEPTH_STENCIL_ATTACHMENT`, `ColorAttachment` `COLOR_ATTACHMENT`, `ComputeWrite` `STORAGE`) |
//!
//! It also refuses a frame of a mode, estimator or backend the description does not allow
//! (`InvalidParameter`: `AoFrame::mode`, `AoParams::estimator`, `AoFrame::backend`), a
//! frame that gives radiance with an estimator but the bitmask or a backend but raster
//! (`InvalidParameter`: `AoParams::estimator`, `AoFrame::backend`), an
//! `AoOutput::Owned` without `AoDesc::owned_output` (`InvalidParameter`), more than
//! [`MAX_PENDING_FRAMES`] frames not yet seen finished (`FramesPending`), a frame whose
//! backend the device was not made for (`DeviceUnsupported`:
//! compute without `shaderStorageImageExtendedFormats`, `RasterLayered` without
//! `shaderOutputLayer`), parameters out of range (`InvalidParameter`, naming the
//! `AoParams` field) and a projection no depth comes from (`InvalidParameter`,
//! `AoFrame::projection`).
//!
//! # What no description shows: the rules you keep
//!
//! `AoContext::new` and `AoContext::record` are `unsafe fn`s: they take raw Vulkan handles
//! whose validity the library cannot check, and their `# Safety` sections are the
//! contract. In short:
//!
//! - **The descriptions are true.** Vulkan cannot be asked how an image was made, so
//!   `record` checks the [`ImageInfo`] it is given, not the image; [`ImageInfo::new`] from
//!   the create infos you made the image and view with keeps it true. The contents are
//!   yours too: depth from the [`Projection`] the frame names.
//! - **`cmd` is recording, from a pool of `queue_family_index`**, and is submitted to a
//!   queue of that family. The context's images are exclusive to that family.
//! - **A recorded frame is submitted while its context lives, or never.** The command
//!   buffer refers to the context's pipelines and images; once the context is dropped,
//!   submitting it is undefined behaviour (drivers crash). Dropping the context waits up to
//!   [`DROP_WAIT`] for its recorded frames to finish; where some have not (recorded and not
//!   yet submitted, or never to be), it leaves its objects alive and logs a warning naming
//!   them (`log` crate): reset or free those command buffers, and declare the ones that
//!   will never run first ([`AoContext::discard_pending_frames`]) to have the context's
//!   objects destroyed.
//! - **Frames of one context run one at a time**: on one queue, or on several with
//!   semaphores ordering them, since they share the context's intermediate images. Within
//!   that, any order is safe: each frame's first barrier waits for every earlier command on
//!   the queue, so frames may be submitted in another order than recorded, a recorded one
//!   submitted again or never. Two contexts share nothing and may run at once.
//! - **With the history on** (`AoParams::history`, on a context made with
//!   `AoDesc::history`), each frame reads the history the frame recorded before it wrote:
//!   submit those frames in the order they were recorded, each once. The history's two
//!   images stay in `SHADER_READ_ONLY_OPTIMAL` between frames (from the context's creation
//!   on; after a `resize`, frames clear them from `UNDEFINED` until one of them has been
//!   seen finished), so their contents survive on every driver whatever else runs
//!   between two frames. A still camera needs nothing more: leave `AoFrame::temporal` at its
//!   default. When the camera moves, say how in `temporal.motion` (`Motion::Views`: this
//!   frame's and the previous frame's world-to-view matrices; the projection is taken to be
//!   this frame's in both, so a change of projection wants `reset`), and set
//!   `temporal.reset` on a cut, a jump or another scene. Objects that move on their own
//!   keep their history only with motion vectors (`AoDesc::velocity`, `AoInputs::velocity`,
//!   their convention in `Temporal::velocity_scale`): the history is then looked up where
//!   the vectors say each pixel's surface was, while its depth and normal tests stay the
//!   camera's (an object that moves toward or away from the camera by more than
//!   `history_depth` of its distance in a frame starts again). Without vectors, where an
//!   object moved, those tests reject its history. The occlusion a moving object casts on
//!   what stands still is not tracked: there the history keeps the old shadow for a few
//!   frames, within the neighbourhood clamp (`history_margin`).
//! - **The jitter sequence** (`AoParams::jitter_frames`): frame `temporal.index` samples
//!   with table `index mod jitter_frames`; with the index left `None` (the default) the
//!   context counts the frames it recorded, so that recording one frame after the other is
//!   enough to converge. Give an index only to tie the sequence to your own frame numbers.
//! - **Nothing but creation touches your queue.** `AoContext::new` submits one upload to
//!   `ExternalDevice::queue` and waits for it (its `# Safety` keeps the queue from other
//!   threads then); after it, no call submits, and none waits on a queue or the device.
//!   Each recorded frame ends with a mark the GPU writes once the frame's commands are done
//!   (an 8-byte buffer write after a barrier on everything before it):
//!   [`AoContext::pending_frames`] reads them without waiting. `resize` is refused
//!   (`Error::FramesPending`) while a recorded frame has not finished, so wait for your
//!   fence first; the drop waits at most [`DROP_WAIT`] for them, and leaves the context's
//!   objects alive (a leak, never a use after free) where some are still pending then.
//!   Frames recorded and never to be submitted are yours to declare
//!   ([`AoContext::discard_pending_frames`], `unsafe`). Inputs of the old size are refused
//!   after a resize.
//! - **A lost device** is yours to see at your submit or fence; the context's frames then
//!   never finish: discard them (`discard_pending_frames`) before dropping the context, or
//!   it leaves its objects alive. The context keeps no state beyond itself: two contexts
//!   (or two devices) never see each other's failures.
//!
//! # Over frames
//!
//! AO that converges: [`Preset`]s (low, medium, high, ultra; `AoFrame::preset`) choose
//! GTAO's slices and steps, a sequence of jitter tables (16 patterns a frame, a new 16 each
//! frame; while the camera is still, the layer passes' taps displaced from frame to frame
//! so that they reach every pixel offset, `layer_shift`) and a history that accumulates the
//! AO where the reprojected surface is the same (depth and normal tests, a neighbourhood
//! clamp, at most `history_frames` frames, a young history filtered, `history_filter`).
//! docs/quality.md has the error each reaches against the ray-traced truth after 1, 2, 4,
//! ... frames and its cost.
//!
//! # Conventions
//!
//! The depth is hardware depth from a [`Projection`] in one of the [`ZConvention`]s, or
//! already-linear view depth ([`DepthFormat::LinearR32Sfloat`]). Given normals are
//! view-space unit normals encoded `n * 0.5 + 0.5` in a four-channel UNORM or float image,
//! in the AO passes' view space: x right, y down, z away from the eye (a right-handed
//! view space with y and z negated). The AO written is in [0, 1], 1 unoccluded, with the
//! parameters' power applied, the average over the MSAA samples.
//!
//! The Vulkan types here are `ash` 0.38's; [`crate::ash`] is that crate, re-exported.
#![deny(missing_docs)]

mod check;

use std::cell::Cell;
use std::mem::ManuallyDrop;

use ash::vk;

use crate::ssao::stage::{AoStage, StageInputs};
use crate::ssao::Look;
use crate::vk::commands::{CommandPool, Recording};
use crate::vk::marks::Marks;
use crate::vk::record::Recorder;
use crate::vk::sync::{Contents, State};
use crate::vk::{Gpu, Image, ImageDesc};

pub use crate::error::{Error, Result};
pub use crate::names::{Named, Set};
pub use crate::projection::{DepthDesc, DepthFormat, Projection, ZConvention};
pub use crate::ssao::config::{AoDesc, AoFrame, Motion, MsaaAo, Normals, Temporal, NORMALS_FORMATS, SAMPLE_COUNTS, VELOCITY_FORMATS};

/// What the description's `variant` and `workgroup` choose: cheaper arithmetic and compute
/// workgroup shapes the benchmark measures against the defaults. Leave them at their
/// defaults unless a measurement on your GPU says otherwise; they may change in any
/// release.
pub mod experimental {
    pub use crate::ssao::config::{ShaderVariant, DEFAULT_WORKGROUP};
}
pub use crate::ssao::{AoParams, Backend, Estimator, Mode, Preset};
pub use crate::vk::context::ExternalDevice;
pub use crate::vk::device::{required_features, EnabledFeatures, REQUIRED_DEVICE_EXTENSIONS};
pub use check::ImageInfo;

/// The format of the radiance a frame gathers one bounce of ([`AoInputs::radiance`]).
pub const RADIANCE_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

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
    /// The depth of each pixel's far side, where the description says it is given
    /// (`AoDesc::far_side`): as the depth (format, sample count, convention, the frame's
    /// projection), where the surface each pixel sees ends behind it: the depth of the
    /// nearest back face (a pass that culls front faces), or of a second layer peeled
    /// behind the first. Where it lies at the front itself, further behind than the radius
    /// or at the far plane, the bitmask takes `AoParams::thickness` instead.
    pub far_depth: Option<InputImage>,
    /// The normals, where the description says they are given.
    pub normals: Option<InputImage>,
    /// The motion vectors, where the description says they are given (`AoDesc::velocity`;
    /// their convention: `Temporal::velocity_scale`).
    pub velocity: Option<InputImage>,
    /// The radiance to gather one bounce of (where the description has `indirect`):
    /// [`RADIANCE_FORMAT`], one sample, linear rgb, what each visible surface sends toward
    /// the eye (a diffuse renderer's direct light, this frame's or the last one's
    /// reprojected). Given, the frame writes the incident light of one bounce into
    /// [`AoContext::indirect`]; none, it gathers nothing.
    pub radiance: Option<InputImage>,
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
/// used) an output image of its own.
///
/// It never waits on your queues. Each frame it records ends by marking itself finished
/// (a small write the GPU makes once the frame's commands are done), and what needs the
/// GPU to be done with the context's objects looks at those marks: [`resize`] refuses
/// while a recorded frame has not finished, and dropping the context waits (up to
/// [`DROP_WAIT`]) for them; a frame that is still pending after that (recorded and never
/// submitted, or the device lost) makes the drop leave every object of the context alive
/// rather than destroy what the GPU may still use. [`pending_frames`] says, without
/// waiting, which frames have not finished, and [`discard_pending_frames`] is your word
/// that they never will run.
///
/// [`resize`]: AoContext::resize
/// [`pending_frames`]: AoContext::pending_frames
/// [`discard_pending_frames`]: AoContext::discard_pending_frames
pub struct AoContext {
    /// Which recorded frames finished: dropped before the stage, with the device.
    marks: ManuallyDrop<Marks>,
    stage: ManuallyDrop<AoStage>,
    /// The serial of the first frame recorded since creation or the latest resize: once
    /// one such frame has finished, the history's images are at rest.
    since_resize: Cell<u64>,
    /// Whether a frame recorded since creation or the latest resize gathered the bounce
    /// (before one, the indirect image holds nothing and is in no layout to read).
    gathered: Cell<bool>,
    /// The `Temporal::index` the latest frame recorded with (None: it gave none).
    last_index: Cell<Option<u64>>,
}

/// The longest dropping an [`AoContext`] waits for frames it recorded to finish on the GPU.
pub const DROP_WAIT: std::time::Duration = std::time::Duration::from_secs(5);

impl AoContext {
    /// A context on your device.
    ///
    /// # Safety
    /// Every handle of `device` must be valid and stay valid until the context is dropped;
    /// the device must have been created from `device.instance` and
    /// `device.physical_device` with a queue of `device.queue_family_index`, on an instance
    /// created for `device.api_version`, and with the extensions and features
    /// `device.enabled` says (what it says is checked against what the device offers and the
    /// commands it resolves, but cannot be checked against its creation). Creation submits
    /// one upload to `device.queue` and waits for it: no other thread may use that queue
    /// meanwhile.
    pub unsafe fn new(device: &ExternalDevice, desc: &AoDesc) -> Result<AoContext> {
        // SAFETY: the caller's contract, passed on.
        let gpu = unsafe { Gpu::from_external(device, &crate::ssao::device::requirements()) }?;
        AoContext::make(&gpu, desc)
    }

    /// A context on a device this crate made (`vk::Gpu::new`): the program's and the tests'.
    #[cfg(feature = "app")]
    #[doc(hidden)]
    pub fn on_gpu(gpu: &std::sync::Arc<Gpu>, desc: &AoDesc) -> Result<AoContext> {
        Self::make(gpu, desc)
    }

    fn make(gpu: &std::sync::Arc<Gpu>, desc: &AoDesc) -> Result<AoContext> {
        if !OUTPUT_FORMATS.contains(&desc.output_format) {
            return Err(Error::InvalidInput {
                image: "output",
                field: "format",
                expected: "R8_UNORM or R16_SFLOAT (api::OUTPUT_FORMATS)".into(),
                given: format!("{:?}", desc.output_format),
            });
        }
        let pool = CommandPool::new(gpu)?;
        let stage = AoStage::new(gpu, &pool, desc, false)?;
        Ok(AoContext {
            marks: ManuallyDrop::new(Marks::new(gpu)?),
            stage: ManuallyDrop::new(stage),
            since_resize: Cell::new(1),
            gathered: Cell::new(false),
            last_index: Cell::new(None),
        })
    }

    /// The description it was made with (and resized to).
    pub fn desc(&self) -> &AoDesc {
        self.stage.desc()
    }

    /// The context's own output image and its view (what [`AoOutput::Owned`] writes),
    /// where it was made with one (`AoDesc::owned_output`). They live until the context is
    /// resized or dropped: commands of yours that read them must have finished by then.
    pub fn output(&self) -> Option<(vk::Image, vk::ImageView)> {
        self.stage.targets().output().map(|o| (o.raw, o.view))
    }

    /// The context's one-bounce light and its view, where it was made to gather one
    /// (`AoDesc::indirect`): RGBA16F, rgb the radiance reaching each pixel's surface after
    /// one bounce off what the screen shows, averaged with the cosine (the irradiance over
    /// pi: a diffuse surface of albedo a returns a times it), written by each frame that
    /// gives radiance, and left in `SHADER_READ_ONLY_OPTIMAL`. None until a frame recorded
    /// since the context's creation or its latest resize gave radiance: before, the image
    /// holds nothing and is in no layout a read may name. Alive until the context is resized
    /// or dropped.
    pub fn indirect(&self) -> Option<(vk::Image, vk::ImageView)> {
        self.stage.indirect().filter(|_| self.gathered.get()).map(|o| (o.raw, o.view))
    }

    /// New intermediate images (and own output) for another size; frames after it must give
    /// inputs of the new size (others are refused). It waits for nothing and submits
    /// nothing: while a frame the context recorded has not finished on the GPU (wait for
    /// your submission's fence first), it is refused as `Error::FramesPending`, and the
    /// context stays as it was. The history starts again.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        let frames = self.marks.pending();
        if !frames.is_empty() {
            return Err(Error::FramesPending { frames });
        }
        self.stage.resize(width, height)?;
        self.since_resize.set(self.marks.next());
        self.gathered.set(false);
        Ok(())
    }

    /// Records one frame's AO into `cmd`: every barrier from the inputs' states on, the AO
    /// stage, and the output left as the module's table says. Refused before anything is
    /// recorded: images that do not match the description (or alias each other), a frame
    /// whose backend the device cannot run, parameters out of range, a projection no depth
    /// comes from.
    ///
    /// # Safety
    /// - `cmd` is a primary command buffer of the context's device, in the recording state,
    ///   outside any render pass or rendering, allocated from a pool of the context's queue
    ///   family, and recorded by no other thread during the call.
    /// - Every handle in `inputs` and `output` is a live image or view of that device, made
    ///   as its [`ImageInfo`] says and last used as its [`ImageState`] says, and stays alive
    ///   until the recorded commands have run.
    /// - `cmd` is submitted, if at all, before the context is dropped, to a queue of its
    ///   family, and the context's frames run one at a time (the module's rules). Once the
    ///   context is dropped, never submit a frame it recorded (the drop leaves its objects
    ///   alive while one is pending, and destroys them once none is).
    pub unsafe fn record(&self, cmd: vk::CommandBuffer, inputs: &AoInputs, output: AoOutput, frame: &AoFrame) -> Result<()> {
        let d = self.stage.desc();
        check::frame_images(d, inputs, &output)?;
        if matches!(output, AoOutput::Owned) && self.stage.targets().output().is_none() {
            return Err(Error::InvalidParameter {
                field: "AoDesc::owned_output",
                value: "false".into(),
                why: "means the context has no output of its own: give AoOutput::External, or make it with owned_output".into(),
            });
        }
        self.stage.check_frame(frame)?;
        self.stage.check_indirect(frame, inputs.radiance.is_some())?;
        let index = frame.temporal.index;
        if frame.params.history && !frame.temporal.reset && index.is_some() && index == self.last_index.get() {
            return Err(Error::InvalidParameter {
                field: "Temporal::index",
                value: format!("{index:?}"),
                why: "is the frame before's: with the history each frame's index must advance (or be None, the context's own count), or \
                      every frame samples the same jitter table and the history averages one pattern; set reset to start again"
                    .into(),
            });
        }
        if self.marks.finished_since(self.since_resize.get()) {
            self.stage.settle_history();
        }
        let serial = self.marks.begin()?;
        let samples = vk::SampleCountFlags::from_raw(d.samples);
        let gpu = &self.stage.gpu;
        let wrap = |name: &str, i: &InputImage, format: vk::Format, usage: vk::ImageUsageFlags, samples: vk::SampleCountFlags| {
            let desc = ImageDesc::new(name, format, d.width, d.height, usage).samples(samples);
            // SAFETY: the caller's contract: a live image and view, made as described (and
            // checked against the description above), alive until the commands ran.
            unsafe { Image::external(gpu, i.image, i.view, desc, i.state.state()) }
        };
        let sampled = vk::ImageUsageFlags::SAMPLED;
        let depth = wrap("depth (application's)", &inputs.depth, d.depth.format.vk(), sampled, samples);
        let far_depth = inputs.far_depth.map(|f| wrap("far-side depth (application's)", &f, d.depth.format.vk(), sampled, samples));
        let normals = inputs.normals.map(|n| wrap("normals (application's)", &n, d.normals_format, sampled, samples));
        let velocity = inputs
            .velocity
            .zip(d.velocity)
            .map(|(v, format)| wrap("velocity (application's)", &v, format, sampled, vk::SampleCountFlags::TYPE_1));
        let radiance =
            inputs.radiance.map(|r| wrap("radiance (application's)", &r, RADIANCE_FORMAT, sampled, vk::SampleCountFlags::TYPE_1));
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
        let out = match (&external, self.stage.targets().output()) {
            (Some(external), _) => external,
            (None, Some(own)) => own,
            (None, None) => unreachable!("an owned output without one was refused above"),
        };
        // Frames may run in another order than they were recorded in, or a recorded one
        // not at all: each starts from whatever came before it on the queue.
        self.stage.forget_states();
        // SAFETY: the caller's contract on `cmd`.
        let cmd = unsafe { Recording::from_raw(cmd) };
        let mut rec = Recorder::new(gpu, cmd, None);
        self.stage.record(
            &mut rec,
            StageInputs {
                depth: &depth,
                far_depth: far_depth.as_ref(),
                normals: normals.as_ref(),
                velocity: velocity.as_ref(),
                radiance: radiance.as_ref(),
            },
            out,
            frame,
            &Look::ao(frame.mode),
        )?;
        rec.transition(out, &out.whole(), State::ShaderSampled, Contents::Keep);
        // A frame without the history never reads the vectors: they leave as documented.
        if let Some(v) = &velocity {
            rec.transition(v, &v.whole(), State::ShaderSampled, Contents::Keep);
        }
        if let (Some(_), Some(indirect)) = (&radiance, self.stage.indirect()) {
            rec.transition(indirect, &indirect.whole(), State::ShaderSampled, Contents::Keep);
            self.gathered.set(true);
        }
        rec.flush();
        self.marks.record_end(&mut rec, serial);
        self.last_index.set(index);
        Ok(())
    }

    /// Every image the context made (only those the frames its description allows touch:
    /// its modes, backends, normals, history and own output) and the memory bound to each.
    pub fn memory(&self) -> MemoryReport {
        MemoryReport { images: self.stage.images().map(image_memory).collect() }
    }

    /// The frames this context recorded that have not been seen finished on the GPU, by
    /// their order of recording (from 1): recorded and not submitted, or submitted and still
    /// running. It waits for nothing. At most [`MAX_PENDING_FRAMES`] may be pending at once:
    /// `record` refuses another (`Error::FramesPending`).
    pub fn pending_frames(&self) -> Vec<u64> {
        self.marks.pending()
    }

    /// Forgets the pending frames (returned, as `pending_frames` names them), so that a
    /// resize or the drop need not wait for them: for frames recorded and never to be
    /// submitted, or after the device was lost.
    ///
    /// # Safety
    /// None of those frames' command buffers is pending on the GPU, or is submitted after
    /// this call (reset or free them).
    pub unsafe fn discard_pending_frames(&self) -> Vec<u64> {
        self.marks.discard()
    }

    /// The history image the latest frame that kept the history wrote: the tests'. Reading
    /// it back leaves it in another layout than the one frames expect: only before the
    /// context goes.
    #[cfg(feature = "app")]
    #[doc(hidden)]
    pub fn history_written(&self) -> Option<&Image> {
        self.stage.history_written()
    }

    /// The constants every pass of `frame` is given (what the CPU reference takes to check
    /// a frame): the tests'.
    #[cfg(feature = "app")]
    #[doc(hidden)]
    pub fn constants(&self, frame: &AoFrame) -> crate::ssao::PassConstants {
        self.stage.constants(frame, &Look::ao(frame.mode))
    }
}

/// One image an [`AoContext`] made, and the device memory bound to it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ImageMemory {
    /// What it holds (`deinterleaved z 4x4`, `history a`).
    pub name: String,
    /// Its format.
    pub format: vk::Format,
    /// Its size, in texels of level 0.
    pub extent: (u32, u32),
    /// Array layers (a layer per interleave layer or per MSAA sample).
    pub layers: u32,
    /// Bytes bound to it, the device's alignment and padding included; 0 for an image in
    /// the memory of the one listed before it (`shared`).
    pub bytes: u64,
    /// Whether it shares its memory with another image of the context, one a frame never
    /// uses at the same time (the blur's temporary in the normals' memory).
    pub shared: bool,
}

/// The device memory an [`AoContext`]'s images take ([`AoContext::memory`]). Its buffers
/// (the history's per-frame data and the frames' marks) take under 1 KiB besides, and
/// its pipelines whatever the driver keeps for them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MemoryReport {
    /// Every image, the intermediate ones first, then the history's.
    pub images: Vec<ImageMemory>,
}

impl MemoryReport {
    /// Bytes bound to all of them.
    pub fn total(&self) -> u64 {
        self.images.iter().map(|i| i.bytes).sum()
    }
}

fn image_memory(i: &Image) -> ImageMemory {
    let d = &i.desc;
    ImageMemory {
        name: d.name.clone(),
        format: d.format,
        extent: (d.width, d.height),
        layers: d.layers,
        bytes: i.bound_bytes(),
        shared: i.aliased(),
    }
}

/// How many frames may be pending (recorded, not seen finished) at once.
pub const MAX_PENDING_FRAMES: u64 = crate::vk::marks::SLOTS;

impl Drop for AoContext {
    fn drop(&mut self) {
        let start = std::time::Instant::now();
        let mut pending = self.marks.pending();
        while !pending.is_empty() && start.elapsed() < DROP_WAIT {
            std::thread::sleep(std::time::Duration::from_millis(1));
            pending = self.marks.pending();
        }
        if !pending.is_empty() {
            // A drop has no caller to hand an error to; `pending_frames` told it before.
            let list: Vec<String> = pending.iter().map(u64::to_string).collect();
            log::warn!(
                "an AoContext is dropped with {} recorded frame(s) that have not finished on the GPU after {:?} (recorded as \
                 frame(s) {}): its objects are left alive, since the GPU may still use them (discard_pending_frames before the \
                 drop, for frames that will never be submitted)",
                pending.len(),
                DROP_WAIT,
                list.join(", ")
            );
            return;
        }
        // SAFETY: dropped once, here, and never used after; every frame that used them has
        // finished (or was discarded on the caller's word). The marks go before the stage,
        // which holds the device's last reference.
        unsafe {
            ManuallyDrop::drop(&mut self.marks);
            ManuallyDrop::drop(&mut self.stage);
        }
    }
}
