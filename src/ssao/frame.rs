//! The renderer: this project's own "engine" side of the AO stage. It draws a scene's
//! depth pre-pass (and G-buffer normals) in the convention it is built for, then hands
//! them to the AO stage through the same `AoContext` an application uses
//! (`crate::api`). `record_to` is the whole frame.

use std::sync::Arc;

use ash::vk;

use super::device::DEFAULT_WORKGROUP;
use super::params::{AoParams, Backend, Mode, MsaaAo, Normals, PassConstants, Show, Split};
use super::passes::depth;
use super::stage::{StageFrame, StageInputs, StageOptions, LINEAR_DEPTH_SCOPE};
use super::targets::{Targets, NORMAL_FORMAT, OUTPUT_FORMAT};
use super::view::{DepthDesc, DepthFormat, Projection};
use crate::api::{AoContext, AoDesc};
use crate::error::{Error, Result};
use crate::scene::{Camera, Scene};
use crate::vk::commands::CommandPool;
use crate::vk::record::Recorder;
use crate::vk::timer::GpuTimer;
use crate::vk::{readback, Gpu, Image, ImageDesc};

pub use super::stage::ao_stage_scope;

/// What one frame computes.
#[derive(Clone, Debug)]
pub struct FrameSettings {
    pub mode: Mode,
    /// The mode that `Show::Diff` compares `mode` with.
    pub against: Mode,
    pub backend: Backend,
    pub show: Show,
    pub params: AoParams,
    pub camera: Camera,
    /// Fill every intermediate image with NaN (and the output with magenta) first, so a
    /// texel that no pass wrote cannot pass for a correct one.
    pub poison: bool,
    /// With MSAA: AO for every sample, or sample 0's for all.
    pub msaa_ao: MsaaAo,
    /// Both modes side by side (the viewer's comparison), in `Show::Ao` or `Composite`.
    pub split: Option<Split>,
}

impl FrameSettings {
    /// `mode` as AO only, on the raster backend, compared (in a diff) with its default.
    pub fn new(mode: Mode, params: AoParams, camera: Camera) -> FrameSettings {
        FrameSettings {
            mode,
            against: mode.default_against(),
            backend: Backend::Raster,
            show: Show::Ao,
            params,
            camera,
            poison: false,
            msaa_ao: MsaaAo::PerSample,
            split: None,
        }
    }
}

/// How a renderer is built.
#[derive(Clone, Copy, Debug)]
pub struct RendererOptions {
    /// The format the last pass writes (a swapchain's, in the viewer).
    pub output_format: vk::Format,
    /// The compute passes' workgroup shape.
    pub workgroup: (u32, u32),
    /// MSAA samples of the depth pre-pass (1, 2, 4 or 8); the AO pipeline runs per sample.
    pub samples: u32,
    /// Where the AO passes' normals come from.
    pub normals: Normals,
    /// The depth pre-pass's format and Z convention (hardware depth: not the linear input).
    pub depth: DepthDesc,
    /// A perspective camera's projection has a far plane (at its `far`) rather than none.
    pub finite_far: bool,
}

impl Default for RendererOptions {
    fn default() -> Self {
        RendererOptions {
            output_format: OUTPUT_FORMAT,
            workgroup: DEFAULT_WORKGROUP,
            samples: 1,
            normals: Normals::Depth,
            depth: DepthDesc::default(),
            finite_far: false,
        }
    }
}

/// What a recorded frame used.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameFootprint {
    /// GPU memory of every image the frame's passes read or wrote.
    pub memory_bytes: u64,
}

/// The timer scope of the depth pre-pass.
pub const DEPTH_PREPASS_SCOPE: &str = "depth pre-pass";

/// The timer scopes before the AO pipeline begins.
pub const BEFORE_AO: [&str; 2] = [DEPTH_PREPASS_SCOPE, LINEAR_DEPTH_SCOPE];

/// Owns the depth pre-pass, its images and the AO context for one scene and size. Fields
/// drop in declaration order: everything that uses the device goes before the `Gpu`.
pub struct Renderer {
    options: RendererOptions,
    depth_pass: depth::DepthPass,
    /// The depth pre-pass's depth (`options.samples` samples).
    pub depth: Image,
    /// With G-buffer normals, the depth pre-pass's normals (as many samples).
    pub gbuffer: Option<Image>,
    ao: AoContext,
    pub pool: CommandPool,
    pub gpu: Arc<Gpu>,
}

impl Renderer {
    pub fn new(gpu: &Arc<Gpu>, scene: &Scene, width: u32, height: u32) -> Result<Renderer> {
        Renderer::with_options(gpu, scene, width, height, &RendererOptions::default())
    }

    pub fn with_options(gpu: &Arc<Gpu>, scene: &Scene, width: u32, height: u32, options: &RendererOptions) -> Result<Renderer> {
        if options.depth.format == DepthFormat::LinearR32Sfloat {
            return Err(Error::InvalidParameter(
                "the depth pre-pass writes hardware depth: linear-r32f is an input of the library API".into(),
            ));
        }
        super::device::check_depth_attachment(gpu, options.depth.format)?;
        let pool = CommandPool::new(gpu)?;
        let (depth_desc, gbuffer_desc) = engine_images(width, height, options);
        let stage = StageOptions {
            output_format: options.output_format,
            owned_output_format: OUTPUT_FORMAT,
            workgroup: options.workgroup,
            samples: options.samples,
            normals: options.normals,
            depth: options.depth,
            reserved_bytes: depth_desc.bytes() + gbuffer_desc.as_ref().map_or(0, ImageDesc::bytes),
        };
        let desc = AoDesc {
            width,
            height,
            samples: options.samples,
            depth: options.depth,
            normals_given: options.normals == Normals::Gbuffer,
            output_format: options.output_format,
            workgroup: options.workgroup,
        };
        // The context checks that every image fits before any is made.
        let ao = AoContext::with_options(gpu, (width, height), &stage, desc)?;
        let depth = Image::new(gpu, depth_desc)?;
        let gbuffer = gbuffer_desc.map(|d| Image::new(gpu, d)).transpose()?;
        let samples = vk::SampleCountFlags::from_raw(options.samples);
        let depth_pass = depth::DepthPass::new(gpu, &pool, scene, (options.normals, samples), options.depth)?;
        Ok(Renderer { options: *options, depth_pass, depth, gbuffer, ao, pool, gpu: gpu.clone() })
    }

    /// The format the last pass writes.
    pub fn output_format(&self) -> vk::Format {
        self.options.output_format
    }

    pub fn options(&self) -> &RendererOptions {
        &self.options
    }

    pub fn workgroup(&self) -> (u32, u32) {
        self.options.workgroup
    }

    /// MSAA samples per pixel.
    pub fn samples(&self) -> u32 {
        self.options.samples
    }

    /// Samples that get their own AO pipeline under `msaa_ao`.
    pub fn ao_samples(&self, msaa_ao: MsaaAo) -> u32 {
        self.ao.stage().ao_samples(msaa_ao)
    }

    pub fn width(&self) -> u32 {
        self.targets().width
    }

    pub fn height(&self) -> u32 {
        self.targets().height
    }

    /// The AO stage's images.
    pub fn targets(&self) -> &Targets {
        &self.ao.stage().targets
    }

    /// The normals the AO passes of the last frame's last sample read: the G-buffer's
    /// themselves with one sample, else the stage's image.
    pub fn normals(&self) -> &Image {
        match (&self.gbuffer, self.samples()) {
            (Some(g), 1) => g,
            _ => &self.targets().normals,
        }
    }

    /// The projection the depth pre-pass draws `camera` with.
    pub fn projection(&self, camera: &Camera) -> Projection {
        camera.projection_desc(self.options.finite_far)
    }

    /// What the AO stage computes for `settings`.
    fn stage_frame(&self, settings: &FrameSettings) -> StageFrame {
        StageFrame {
            mode: settings.mode,
            against: settings.against,
            backend: settings.backend,
            show: settings.show,
            params: settings.params.clone(),
            projection: self.projection(&settings.camera),
            msaa_ao: settings.msaa_ao,
            poison: settings.poison,
            split: settings.split,
        }
    }

    pub fn constants(&self, settings: &FrameSettings) -> PassConstants {
        self.ao.stage().constants(&self.stage_frame(settings))
    }

    /// Fails when this device cannot run `backend`.
    pub fn check_backend(&self, backend: Backend) -> Result<()> {
        self.ao.stage().check_backend(backend)
    }

    /// Renders one frame and waits for it.
    pub fn render(&self, settings: &FrameSettings) -> Result<()> {
        self.ao.stage().check_frame(&self.stage_frame(settings))?;
        self.pool.run_once(|cmd| self.record(cmd, settings, None).map(|_| ()))
    }

    /// New images for another size (waits for the GPU first).
    pub fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.gpu.wait_idle()?;
        self.ao.resize(width, height)?;
        let (depth, gbuffer) = engine_images(width, height, &self.options);
        self.depth = Image::new(&self.gpu, depth)?;
        self.gbuffer = gbuffer.map(|d| Image::new(&self.gpu, d)).transpose()?;
        Ok(())
    }

    /// Records one frame into `cmd`; the result lands in `targets().output`.
    pub fn record(&self, cmd: vk::CommandBuffer, settings: &FrameSettings, timer: Option<&mut GpuTimer>) -> Result<FrameFootprint> {
        self.record_to(cmd, settings, timer, &self.targets().output)
    }

    /// Records one frame whose last pass writes `output` (the targets' size, the format the
    /// renderer was made for), leaving it a colour attachment or storage image: the depth
    /// pre-pass, then the AO stage.
    pub fn record_to(
        &self,
        cmd: vk::CommandBuffer,
        settings: &FrameSettings,
        timer: Option<&mut GpuTimer>,
        output: &Image,
    ) -> Result<FrameFootprint> {
        let mut rec = Recorder::new(&self.gpu, cmd, timer);
        if let Some(timer) = rec.timer.as_deref_mut() {
            timer.reset(cmd);
        }
        let aspect = self.width() as f32 / self.height() as f32;
        let view_proj = self.projection(&settings.camera).matrix(aspect, self.options.depth.z) * settings.camera.view();
        let view = settings.camera.view();
        rec.scope(DEPTH_PREPASS_SCOPE, |rec| self.depth_pass.record(rec, (&self.depth, self.gbuffer.as_ref()), view_proj, view));
        let inputs = StageInputs { depth: &self.depth, normals: self.gbuffer.as_ref() };
        self.ao.stage().record(&mut rec, inputs, output, &self.stage_frame(settings))?;
        Ok(FrameFootprint { memory_bytes: rec.memory_used() })
    }

    /// The final AO (power applied) of result `which` (0: the frame's mode, 1: the compared
    /// mode in a diff), from its RG16F image.
    pub fn read_final_ao(&self, which: usize, power: f32) -> Result<Vec<f32>> {
        self.ao.stage().read_final_ao(&self.pool, which, power)
    }

    /// As `read_final_ao`, of MSAA sample `sample`.
    pub fn read_final_ao_sample(&self, which: usize, sample: u32, power: f32) -> Result<Vec<f32>> {
        self.ao.stage().read_final_ao_sample(&self.pool, which, sample, power)
    }

    /// The output as RGBA8, row by row.
    pub fn read_output(&self) -> Result<Vec<u8>> {
        readback::read_layer(&self.gpu, &self.pool, &self.targets().output, 0)
    }
}

/// The depth pre-pass's images: the depth, and with G-buffer normals their target.
fn engine_images(width: u32, height: u32, options: &RendererOptions) -> (ImageDesc, Option<ImageDesc>) {
    use vk::ImageUsageFlags as U;
    let samples = vk::SampleCountFlags::from_raw(options.samples);
    // Copies read one-sample images back for the tests.
    let readable = if options.samples == 1 { U::TRANSFER_SRC } else { U::empty() };
    let format = options.depth.format.vk();
    let depth = ImageDesc::new("depth", format, width, height, U::DEPTH_STENCIL_ATTACHMENT | U::SAMPLED | readable).samples(samples);
    let gbuffer = (options.normals == Normals::Gbuffer).then(|| {
        ImageDesc::new("g-buffer normals", NORMAL_FORMAT, width, height, U::COLOR_ATTACHMENT | U::SAMPLED | readable).samples(samples)
    });
    (depth, gbuffer)
}

impl Drop for Renderer {
    fn drop(&mut self) {
        // Owned objects may still be in use by the last submitted frame.
        if let Err(e) = self.gpu.wait_idle() {
            crate::error::log_teardown("waiting before the renderer goes", &e);
        }
    }
}
