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
//! # fn example(external: &ExternalDevice, cmd: vk::CommandBuffer, depth: (vk::Image, vk::ImageView),
//! #            ao: (vk::Image, vk::ImageView)) -> Result<(), deinterleaved_ssao::Error> {
//! let desc = AoDesc { width: 1920, height: 1080, depth: DepthDesc { format: DepthFormat::D24UnormS8Uint, z: ZConvention::Standard },
//!                     ..AoDesc::default() };
//! // SAFETY: `external` names a live device made as `ExternalDevice` documents.
//! let context = unsafe { AoContext::new(external, &desc)? };
//! let frame = AoFrame::new(Projection::Perspective { fov_y: 0.8, near: 0.1, far: 500.0, infinite: false });
//! let inputs = AoInputs { depth: InputImage { image: depth.0, view: depth.1, state: ImageState::DepthAttachment }, normals: None };
//! let output = AoOutput::External(InputImage { image: ao.0, view: ao.1, state: ImageState::ShaderReadOnly });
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
//! every intermediate image is the context's own. The depth view must show the depth
//! aspect only; the images must have `SAMPLED` usage (the output `COLOR_ATTACHMENT` too),
//! one mip level and one layer, the description's size and sample count.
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

use ash::vk;

use crate::error::{Error, Result};
use crate::ssao::stage::{AoStage, StageInputs};
use crate::vk::commands::CommandPool;
use crate::vk::record::Recorder;
use crate::vk::sync::State;
use crate::vk::{Gpu, Image, ImageDesc};

pub use crate::projection::{DepthDesc, DepthFormat, Projection, ZConvention};
pub use crate::ssao::config::{AoDesc, AoFrame, MsaaAo, Normals, Show, Split, DEFAULT_WORKGROUP};
pub use crate::ssao::{AoParams, Backend, Mode, PassConstants};
pub use crate::vk::context::ExternalDevice;
pub use crate::vk::device::{required_features, REQUIRED_DEVICE_EXTENSIONS};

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
    /// A view of its one level and layer (the depth aspect of a depth format).
    pub view: vk::ImageView,
    /// What it was last used as.
    pub state: ImageState,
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
            return Err(Error::InvalidParameter(format!(
                "the output format {:?} is not one the AO is written in (R8_UNORM or R16_SFLOAT)",
                desc.output_format
            )));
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

    /// New intermediate images (and own output) for another size. You make sure no
    /// submitted frame that uses this context is still pending.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.stage.resize(width, height)
    }

    /// Records one frame's AO into `cmd` (recording, from a pool of the device's queue
    /// family): every barrier from the inputs' states on, the AO stage, and the output left
    /// as the module's table says. Refused before anything is recorded: a frame whose
    /// backend the device cannot run, parameters out of range, a projection no depth comes
    /// from, normals given where none were described (or none where they were).
    pub fn record(&self, cmd: vk::CommandBuffer, inputs: &AoInputs, output: AoOutput, frame: &AoFrame) -> Result<()> {
        let d = self.stage.desc();
        let normals_given = d.normals == Normals::Gbuffer;
        if inputs.normals.is_some() != normals_given {
            let what = if normals_given {
                "gives no normals, but the context was made for them"
            } else {
                "gives normals the context was not made for"
            };
            return Err(Error::InvalidParameter(format!("the frame {what}")));
        }
        self.stage.check_frame(frame)?;
        let samples = vk::SampleCountFlags::from_raw(d.samples);
        let wrap = |name: &str, i: &InputImage, format: vk::Format, usage: vk::ImageUsageFlags, samples: vk::SampleCountFlags| {
            let desc = ImageDesc::new(name, format, d.width, d.height, usage).samples(samples);
            Image::external(&self.stage.gpu, i.image, i.view, desc, i.state.state())
        };
        let sampled = vk::ImageUsageFlags::SAMPLED;
        let depth = wrap("depth (application's)", &inputs.depth, d.depth.format.vk(), sampled, samples);
        // Normals are read through a float sampler: their exact format does not matter.
        let normals = inputs.normals.map(|n| wrap("normals (application's)", &n, vk::Format::R8G8B8A8_UNORM, sampled, samples));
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
