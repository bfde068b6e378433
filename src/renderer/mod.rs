//! The project's own renderer: a scene's depth pre-pass (and G-buffer normals) in the
//! format and Z convention its `AoDesc` names, then the AO stage, held directly, as an
//! application embedding `crate::api` holds its context; and, when asked for, the lit
//! views around it (`lighting.rs`). `record_to` is the whole frame.

mod cutout;
pub mod depth;
pub mod far_side;
pub mod light;
pub mod lighting;
mod lit;
mod lit_composite;
mod shadow;

pub use crate::scene::Light;
pub use lighting::LitView;

use std::sync::Arc;

use ash::vk;
use glam::Mat4;

use crate::error::{Error, Result};
use crate::projection::DepthFormat;
use crate::scene::{Animation, Camera, Scene};
use crate::ssao::stage::{AoStage, StageInputs, LINEAR_DEPTH_SCOPE};
use crate::ssao::targets::{self, Targets, Uses, NORMAL_FORMAT, OUTPUT_FORMAT};
use crate::ssao::config::Motion;
use crate::ssao::{device, AoDesc, AoFrame, AoParams, Backend, Look, Mode, MsaaAo, Normals, PassConstants, Show};
use crate::vk::commands::{CommandPool, Recording};
use crate::vk::record::Recorder;
use crate::vk::timer::GpuTimer;
use crate::vk::{readback, Gpu, Image, ImageDesc};

/// What one frame draws: where the scene is seen from, and what the AO stage computes of
/// it. The stage's projection is the one the depth pre-pass draws with.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// World to view space (right-handed, -z forward).
    pub view: Mat4,
    pub ao: AoFrame,
    /// What the last pass shows of it.
    pub look: Look,
    /// The frames since the first: the moving object's clock (`Renderer::with_animation`).
    pub time: u64,
    /// A lit view instead of what `look` shows (the AO stage still runs as `look` says;
    /// needs `Renderer::light`).
    pub lit: Option<LitView>,
    /// The sun and sky of the lit views.
    pub light: Light,
}

impl Frame {
    /// `mode` with `params`, seen by `camera`: AO only, on the raster backend, compared
    /// (in a diff) with the mode's default.
    pub fn new(camera: &Camera, mode: Mode, params: AoParams) -> Frame {
        let mut ao = AoFrame::of(mode, params, camera.projection());
        // The project's tools number their frames themselves (`next`).
        ao.temporal.index = Some(0);
        Frame { view: camera.view(), ao, look: Look::ao(mode), time: 0, lit: None, light: Light::default() }
    }

    /// What the output shows.
    pub fn shown(&self) -> View {
        self.lit.map_or(View::Stage(self.look.show), View::Lit)
    }

    /// Shows `view`: a lit view runs the AO stage with its AO view under it.
    pub fn show(&mut self, view: View) {
        (self.look.show, self.lit) = match view {
            View::Stage(s) => (s, None),
            View::Lit(l) => (Show::Ao, Some(l)),
        };
    }

    /// The same frame seen by `camera`: its view and its projection.
    pub fn look(&mut self, camera: &Camera) {
        self.view = camera.view();
        self.ao.projection = camera.projection();
    }

    /// The next frame, seen by `camera`: the next jitter table of the sequence, and the
    /// camera's motion from this frame's view for the history (forgotten where the
    /// projection changed).
    pub fn next(&mut self, camera: &Camera) {
        let (previous, projection) = (self.view, self.ao.projection);
        self.look(camera);
        self.time += 1;
        let t = &mut self.ao.temporal;
        t.index = Some(t.index.map_or(0, |i| i + 1));
        t.motion = if self.view == previous {
            Motion::Still
        } else {
            Motion::Views { current: self.view.to_cols_array_2d(), previous: previous.to_cols_array_2d() }
        };
        t.reset = self.ao.projection != projection;
    }
}

/// What a frame's output shows: one of the AO stage's views, or a lit view.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    Stage(Show),
    Lit(LitView),
}

impl View {
    /// The AO stage's views, then the lit views.
    pub const ALL: [View; 9] = [
        View::Stage(Show::Ao),
        View::Stage(Show::Composite),
        View::Stage(Show::Diff),
        View::Stage(Show::Depth),
        View::Stage(Show::Normals),
        View::Stage(Show::History),
        View::Lit(LitView::Direct),
        View::Lit(LitView::Lit),
        View::Lit(LitView::Indirect),
    ];

    pub fn name(self) -> &'static str {
        match self {
            View::Stage(s) => s.name(),
            View::Lit(l) => l.name(),
        }
    }

    pub fn about(self) -> &'static str {
        match self {
            View::Stage(s) => s.about(),
            View::Lit(LitView::Direct) => "The scene's base colour under the sun, shadowed, and what it emits: the direct light (no sky)",
            View::Lit(LitView::Lit) => {
                "The direct light plus the sky on every surface, times its AO (and the bounce, with --indirect): the frame a renderer would show"
            }
            View::Lit(LitView::Indirect) => "Each surface's albedo times the light one bounce off the screen brings it (needs --indirect)",
        }
    }
}

impl std::fmt::Display for View {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl clap::ValueEnum for View {
    fn value_variants<'a>() -> &'a [Self] {
        &View::ALL
    }
    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.name()).help(self.about()))
    }
}

/// What a recorded frame used.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FrameFootprint {
    /// GPU memory of every image the frame's passes read or wrote.
    pub memory_bytes: u64,
    /// Those images, in first-use order.
    pub images: Vec<vk::Image>,
}

/// The timer scope of the depth pre-pass.
pub const DEPTH_PREPASS_SCOPE: &str = "depth pre-pass";

/// The timer scope of the far side's depth pass (`AoDesc::far_side`).
pub const FAR_SIDE_SCOPE: &str = "far-side depth";

/// The timer scopes before the AO pipeline begins: the renderer's scene draws and the
/// depth's linearization (the far side's linear depth and deinterleave are the AO
/// pipeline's: an engine that gives a far side pays them).
pub const BEFORE_AO: [&str; 3] = [DEPTH_PREPASS_SCOPE, FAR_SIDE_SCOPE, LINEAR_DEPTH_SCOPE];

/// Owns the depth pre-pass, its images and the AO stage for one scene and size. Fields
/// drop in declaration order: everything that uses the device goes before the `Gpu`.
pub struct Renderer {
    /// The lit views, once asked for.
    lighting: Option<lighting::Lighting>,
    depth_pass: depth::DepthPass,
    /// The depth pre-pass's depth (`samples` samples).
    pub depth: Image,
    /// With a far side (`AoDesc::far_side`), the depth of its nearest back faces (as many
    /// samples).
    pub far_depth: Option<Image>,
    /// With G-buffer normals, the depth pre-pass's normals (as many samples).
    pub gbuffer: Option<Image>,
    /// With motion vectors (`AoDesc::velocity`), the depth pre-pass's.
    pub velocity: Option<Image>,
    /// The object that moves on its own, if any.
    animation: Option<Animation>,
    stage: AoStage,
    pub pool: CommandPool,
    pub gpu: Arc<Gpu>,
}

impl Renderer {
    /// What the renderer draws `width` x `height` frames with unless told otherwise: RGBA8
    /// out (a PNG's pixels), one sample, reversed-Z D32 depth, reconstructed normals.
    pub fn default_desc(width: u32, height: u32) -> AoDesc {
        AoDesc { width, height, output_format: OUTPUT_FORMAT, ..AoDesc::default() }.with_everything()
    }

    /// The renderer for `scene` as `desc` describes its frames (the depth pre-pass draws
    /// `desc.depth`, with `desc.samples` and, with G-buffer normals, the scene's normals).
    pub fn new(gpu: &Arc<Gpu>, scene: &Scene, desc: &AoDesc) -> Result<Renderer> {
        Self::with_animation(gpu, scene, desc, None)
    }

    /// As `new`, with `animation`'s object moving from frame to frame (`Frame::time`); with
    /// `desc.velocity`, the depth pre-pass draws motion vectors, which the history
    /// reprojects by.
    pub fn with_animation(gpu: &Arc<Gpu>, scene: &Scene, desc: &AoDesc, animation: Option<Animation>) -> Result<Renderer> {
        if desc.depth.format == DepthFormat::LinearR32Sfloat {
            return Err(Error::Usage(
                "the depth pre-pass writes hardware depth: linear-r32f is an input of the library API".into(),
            ));
        }
        if desc.velocity.is_some() && (desc.samples > 1 || desc.normals == Normals::Gbuffer) {
            return Err(Error::Usage(
                "the renderer draws motion vectors with one sample and reconstructed normals (the library takes them with either)"
                    .into(),
            ));
        }
        device::check_depth_attachment(gpu, desc.depth.format)?;
        AoStage::check_device(gpu, desc)?;
        let EngineImages { depth: depth_desc, far: far_desc, colour: colour_desc } = engine_images(desc);
        let own = depth_desc.bytes() + [&far_desc, &colour_desc].into_iter().flatten().map(ImageDesc::bytes).sum::<u64>();
        // Every image of the frame must fit before any is made.
        // The renderer writes into the stage's own output; with two modes or more, its views
        // compare them.
        let desc = &AoDesc { owned_output: true, ..*desc };
        let uses = Uses { desc, compare: desc.modes.len() > 1 };
        targets::check_memory(gpu, desc, AoStage::memory_estimate(gpu, uses) + own)?;
        let pool = CommandPool::new(gpu)?;
        let stage = AoStage::new(gpu, &pool, desc, uses.compare)?;
        let depth = Image::new(gpu, depth_desc)?;
        let far_depth = far_desc.map(|d| Image::new(gpu, d)).transpose()?;
        let colour = colour_desc.map(|d| Image::new(gpu, d)).transpose()?;
        let (gbuffer, velocity) = if desc.velocity.is_some() { (None, colour) } else { (colour, None) };
        let samples = vk::SampleCountFlags::from_raw(desc.samples);
        let depth_pass = depth::DepthPass::new(
            gpu,
            &pool,
            (scene, animation.as_ref()),
            (desc.normals, desc.velocity, samples),
            (desc.depth, desc.far_side),
        )?;
        Ok(Renderer { lighting: None, depth_pass, depth, far_depth, gbuffer, velocity, animation, stage, pool, gpu: gpu.clone() })
    }

    /// Makes the lit views of `scene` (the one the renderer draws; its textures as loaded):
    /// its textures and materials uploaded, a shadow map, radiance and albedo images. One
    /// sample only: the lit views shade the depth pre-pass's single sample.
    pub fn light(&mut self, scene: &Scene) -> Result<()> {
        if self.samples() > 1 {
            return Err(Error::Usage(format!("the lit views draw one sample, not {} (--msaa 1)", self.samples())));
        }
        let desc = *self.desc();
        let lighting = lighting::Lighting::new(
            &self.gpu,
            &self.pool,
            (scene, self.animation.as_ref()),
            desc.depth,
            (desc.width, desc.height),
            desc.output_format,
        )?;
        log::info!("lit views: {:.1} MiB of textures, shadow map and targets", lighting.memory_bytes() as f64 / (1u64 << 20) as f64);
        self.lighting = Some(lighting);
        Ok(())
    }

    /// Whether the lit views were made (`light`).
    pub fn has_lighting(&self) -> bool {
        self.lighting.is_some()
    }

    /// Whether `frame` can gather one bounce: a renderer made to (`AoDesc::indirect`) with
    /// its lit views, the bitmask estimator on the raster backend.
    pub fn gathers(&self, frame: &Frame) -> bool {
        self.has_lighting() && self.stage.gathers(&frame.ao)
    }

    /// The lit scene's direct light (what the AO stage's bounce gathers), where it has the
    /// lit views.
    pub fn radiance(&self) -> Option<&Image> {
        self.lighting.as_ref().map(lighting::Lighting::radiance)
    }

    /// The bounce the AO stage gathered in the latest frame that showed a lit view, where
    /// it gathers one (`AoDesc::indirect`).
    pub fn indirect(&self) -> Option<&Image> {
        self.stage.indirect()
    }

    /// The object that moves on its own, if any.
    pub fn animation(&self) -> Option<&Animation> {
        self.animation.as_ref()
    }

    /// What the renderer draws (and was resized to).
    pub fn desc(&self) -> &AoDesc {
        self.stage.desc()
    }

    /// The AO stage it runs after the depth pre-pass.
    pub fn stage(&self) -> &AoStage {
        &self.stage
    }

    /// MSAA samples per pixel.
    pub fn samples(&self) -> u32 {
        self.desc().samples
    }

    /// Samples that get their own AO pipeline under `msaa_ao`.
    pub fn ao_samples(&self, msaa_ao: MsaaAo) -> u32 {
        self.desc().ao_samples(msaa_ao)
    }

    pub fn width(&self) -> u32 {
        self.desc().width
    }

    pub fn height(&self) -> u32 {
        self.desc().height
    }

    /// The AO stage's images.
    pub fn targets(&self) -> &Targets {
        self.stage.targets()
    }

    /// The normals the AO passes of the last frame's last sample read: the G-buffer's
    /// themselves with one sample, else the stage's image.
    pub fn normals(&self) -> &Image {
        match (&self.gbuffer, self.samples()) {
            (Some(g), 1) => g,
            _ => self.targets().full.normals(),
        }
    }

    /// The constants every AO pass of `frame` is given.
    pub fn constants(&self, frame: &Frame) -> PassConstants {
        self.stage.constants(&frame.ao, &frame.look)
    }

    /// Fails when this device cannot run `backend`.
    pub fn check_backend(&self, backend: Backend) -> Result<()> {
        self.stage.check_backend(backend)
    }

    /// Renders one frame and waits for it.
    pub fn render(&self, frame: &Frame) -> Result<()> {
        self.stage.check_frame(&frame.ao)?;
        self.pool.run_once(|cmd| self.record(cmd, frame, None).map(|_| ()))
    }

    /// New images for another size (waits for the GPU first).
    pub fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.gpu.wait_idle()?;
        self.stage.resize(width, height)?;
        self.stage.clear_history(&self.pool)?;
        let EngineImages { depth, far, colour } = engine_images(self.desc());
        self.far_depth = far.map(|d| Image::new(&self.gpu, d)).transpose()?;
        self.depth = Image::new(&self.gpu, depth)?;
        let colour = colour.map(|d| Image::new(&self.gpu, d)).transpose()?;
        (self.gbuffer, self.velocity) = if self.desc().velocity.is_some() { (None, colour) } else { (colour, None) };
        if let Some(l) = &mut self.lighting {
            l.resize(&self.gpu, width, height)?;
        }
        Ok(())
    }

    /// Every image the stage made (its targets, the jitter tables, then the history's pair).
    pub fn stage_images(&self) -> impl Iterator<Item = &Image> {
        self.stage.images()
    }

    /// The stage's own output, where the renderer's frames land.
    pub fn output(&self) -> &Image {
        match self.stage.targets().output() {
            Some(output) => output,
            None => unreachable!("Renderer::with_animation makes its stage with an output of its own"),
        }
    }

    /// Records one frame into `cmd`; the result lands in `output()`.
    pub fn record(&self, cmd: Recording<'_>, frame: &Frame, timer: Option<&mut GpuTimer>) -> Result<FrameFootprint> {
        self.record_to(cmd, frame, timer, self.output())
    }

    /// Records one frame whose last pass writes `output` (the targets' size, the format the
    /// renderer was made for), leaving it a colour attachment or storage image: the depth
    /// pre-pass, then the AO stage.
    pub fn record_to(&self, cmd: Recording<'_>, frame: &Frame, timer: Option<&mut GpuTimer>, output: &Image) -> Result<FrameFootprint> {
        let lit = match (frame.lit, &self.lighting) {
            (Some(view), Some(lighting)) => Some((view, lighting)),
            (Some(view), None) => {
                return Err(Error::Usage(format!("the {} view needs the renderer's lit views (Renderer::light)", view.name())))
            }
            (None, _) => None,
        };
        if lit.is_some() {
            frame.light.check().map_err(Error::Usage)?;
        }
        // The lit view adds the bounce where the frame can gather one; the indirect view
        // needs it.
        let gathers = self.gathers(frame);
        if frame.lit == Some(LitView::Indirect) && !gathers {
            return Err(Error::Usage(
                "the indirect view needs a renderer that gathers one bounce (--indirect) and a frame of the bitmask estimator on the raster backend".into(),
            ));
        }
        let mut rec = Recorder::new(&self.gpu, cmd, timer);
        if let Some(timer) = rec.timer.as_deref_mut() {
            timer.reset(cmd);
        }
        let views = self.views(frame);
        let colour = self.gbuffer.as_ref().or(self.velocity.as_ref());
        rec.scope(DEPTH_PREPASS_SCOPE, |rec| self.depth_pass.record(rec, (&self.depth, colour), &views));
        if let Some(far) = &self.far_depth {
            rec.scope(FAR_SIDE_SCOPE, |rec| self.depth_pass.record_far(rec, far, &views));
        }
        if let Some((_, lighting)) = lit {
            let orthographic = matches!(frame.ao.projection, crate::projection::Projection::Orthographic { .. });
            let f = lighting::LitFrame { light: &frame.light, view: views.view, view_proj: views.view_proj, object: views.object, orthographic };
            lighting.record_scene(&mut rec, (&self.depth, self.depth_pass.indices(), self.depth_pass.cutouts()), &f);
        }
        let radiance = lit.filter(|(view, _)| view.gathers() && gathers).map(|(_, l)| l.radiance());
        let inputs = StageInputs {
            depth: &self.depth,
            far_depth: self.far_depth.as_ref(),
            normals: self.gbuffer.as_ref(),
            velocity: self.velocity.as_ref(),
            radiance,
        };
        // The depth pre-pass draws motion vectors in UV units.
        let mut ao = frame.ao.clone();
        ao.temporal.velocity_scale = [self.width() as f32, self.height() as f32];
        self.stage.record(&mut rec, inputs, output, &ao, &frame.look)?;
        if let Some((view, lighting)) = lit {
            let indirect = radiance.and(self.stage.indirect());
            lighting.record_composite(&mut rec, (self.targets().result(0).sampled(), indirect), output, (view, frame.ao.params.power));
        }
        Ok(FrameFootprint { memory_bytes: rec.memory_used(), images: rec.touched() })
    }

    /// Where `frame` is seen from, and was the frame before (its camera's motion), and where
    /// the moving object stands then and now.
    fn views(&self, frame: &Frame) -> depth::Views {
        let projection = frame.ao.projection.matrix(self.width() as f32 / self.height() as f32, self.desc().depth.z);
        let previous_view = match frame.ao.temporal.motion {
            Motion::Views { previous, .. } => Mat4::from_cols_array_2d(&previous),
            Motion::Still => frame.view,
        };
        let object = |k: u64| self.animation.as_ref().map_or(Mat4::IDENTITY, |a| a.transform(k));
        depth::Views {
            view_proj: projection * frame.view,
            view: frame.view,
            previous_view_proj: projection * previous_view,
            object: object(frame.time),
            previous_object: object(frame.time.saturating_sub(1)),
        }
    }

    /// The final AO (power applied) of result `which` (0: the frame's mode, 1: the compared
    /// mode in a diff), from its RG16F image.
    pub fn read_final_ao(&self, which: usize, power: f32) -> Result<Vec<f32>> {
        self.stage.read_final_ao(&self.pool, which, power)
    }

    /// As `read_final_ao`, of MSAA sample `sample`.
    pub fn read_final_ao_sample(&self, which: usize, sample: u32, power: f32) -> Result<Vec<f32>> {
        self.stage.read_final_ao_sample(&self.pool, which, sample, power)
    }

    /// The output as RGBA8, row by row.
    pub fn read_output(&self) -> Result<Vec<u8>> {
        readback::read_layer(&self.gpu, &self.pool, self.output(), 0)
    }
}

/// The depth pre-pass's images.
struct EngineImages {
    depth: ImageDesc,
    /// With a far side (`AoDesc::far_side`), the depth of its back faces, as the depth.
    far: Option<ImageDesc>,
    /// With G-buffer normals their target (or with motion vectors, theirs).
    colour: Option<ImageDesc>,
}

fn engine_images(desc: &AoDesc) -> EngineImages {
    use vk::ImageUsageFlags as U;
    let (width, height) = (desc.width, desc.height);
    let samples = vk::SampleCountFlags::from_raw(desc.samples);
    // Copies read one-sample images back for the tests.
    let readable = if desc.samples == 1 { U::TRANSFER_SRC } else { U::empty() };
    let format = desc.depth.format.vk();
    let depth = ImageDesc::new("depth", format, width, height, U::DEPTH_STENCIL_ATTACHMENT | U::SAMPLED | readable).samples(samples);
    let far = desc.far_side.then(|| ImageDesc { name: "far-side depth".into(), ..depth.clone() });
    let colour = match (desc.normals, desc.velocity) {
        (Normals::Gbuffer, _) => Some(("g-buffer normals", NORMAL_FORMAT)),
        (Normals::Depth, Some(format)) => Some(("motion vectors", format)),
        (Normals::Depth, None) => None,
    };
    let colour = colour.map(|(name, format)| {
        ImageDesc::new(name, format, width, height, U::COLOR_ATTACHMENT | U::SAMPLED | readable).samples(samples)
    });
    EngineImages { depth, far, colour }
}

impl Drop for Renderer {
    fn drop(&mut self) {
        // Owned objects may still be in use by the last submitted frame.
        if let Err(e) = self.gpu.wait_idle() {
            self.gpu.log_teardown("waiting before the renderer goes", &e);
        }
    }
}
