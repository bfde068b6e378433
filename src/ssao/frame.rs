//! The renderer and its frame. `record_to` is the one place that lists a frame's passes;
//! `record_ao` is the one place that picks, for a mode and a backend, which passes run, in
//! which shape and on which units. No pass decides that for itself.

use std::sync::Arc;

use ash::vk;

use super::device::{self, DEFAULT_WORKGROUP};
use super::interleave::{Interleave, JITTER_SIZE};
use super::jitter::JitterTable;
use super::params::{AoParams, Backend, Layout, Mode, MsaaAo, Normals, PassConstants, Schedule, Show, Taps, FLAG_AO_SAMPLE0};
use super::passes::ao_full::{AoFullPass, FullResInputs};
use super::passes::ao_layers::{AoLayersPass, LayerInputs};
use super::passes::blur::{Axis, BlurPass};
use super::passes::downsample::DownsamplePass;
use super::passes::normals::NormalsInputs;
use super::passes::{composite, deinterleave, depth, linearize, normals, normals_deinterleave, reinterleave, reinterleave_blur, Builder};
use super::targets::{Targets, JITTER_FORMAT, OUTPUT_FORMAT};
use crate::error::{Error, Result};
use crate::scene::{Camera, Scene};
use crate::vk::commands::CommandPool;
use crate::vk::memory::Sampler;
use crate::vk::pass::Units;
use crate::vk::record::Recorder;
use crate::vk::shader::{Output, Read};
use crate::vk::sync::State;
use crate::vk::timer::GpuTimer;
use crate::vk::{readback, upload, Gpu, Image, ImageDesc};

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
}

impl Default for RendererOptions {
    fn default() -> Self {
        RendererOptions { output_format: OUTPUT_FORMAT, workgroup: DEFAULT_WORKGROUP, samples: 1, normals: Normals::Depth }
    }
}

/// What a recorded frame used.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameFootprint {
    /// GPU memory of every image the frame's passes read or wrote.
    pub memory_bytes: u64,
}

/// The timer scope of a mode's AO passes (the "AO stage" of the benchmark).
pub fn ao_stage_scope(mode: Mode) -> String {
    match mode.interleave() {
        None => "ao full-res".into(),
        Some(il) => format!("ao {} layers", il.layers()),
    }
}

/// The timer scopes before the AO pipeline begins.
pub const BEFORE_AO: [&str; 2] = ["depth pre-pass", "linear depth"];

/// The passes over one interleave factor's layers.
struct LayeredPasses {
    interleave: Interleave,
    deinterleave: deinterleave::DeinterleavePass,
    normals_deinterleave: normals_deinterleave::NormalsDeinterleavePass,
    ao_layers: AoLayersPass,
    reinterleave: reinterleave::ReinterleavePass,
    reinterleave_blur: reinterleave_blur::ReinterleaveBlurPass,
}

struct Passes {
    depth: depth::DepthPass,
    linearize: linearize::LinearizePass,
    normals: normals::NormalsPass,
    downsample: DownsamplePass,
    /// One per full-resolution layout a mode uses.
    full_res: Vec<AoFullPass>,
    blur: BlurPass,
    composite: composite::CompositePass,
    layered: Vec<LayeredPasses>,
}

/// Owns the passes and targets for one scene and size. Fields drop in declaration order:
/// everything that uses the device goes before the `Gpu` reference.
pub struct Renderer {
    options: RendererOptions,
    passes: Passes,
    /// The randomized jitter table, drawn once, and as a texture.
    jitter: JitterTable,
    jitter_texture: Image,
    pub targets: Targets,
    pub pool: CommandPool,
    pub gpu: Arc<Gpu>,
}

impl Renderer {
    pub fn new(gpu: &Arc<Gpu>, scene: &Scene, width: u32, height: u32) -> Result<Renderer> {
        Renderer::with_options(gpu, scene, width, height, &RendererOptions::default())
    }

    pub fn with_options(gpu: &Arc<Gpu>, scene: &Scene, width: u32, height: u32, options: &RendererOptions) -> Result<Renderer> {
        let compute = gpu.storage_unsupported.is_none();
        if compute {
            device::check_workgroup(gpu, options.workgroup)?;
        }
        device::check_samples(gpu, options.samples, options.normals)?;
        let msaa = (options.samples, options.normals);
        let mut interleaves: Vec<Interleave> = Mode::ALL.iter().filter_map(|m| m.interleave()).collect();
        interleaves.sort();
        interleaves.dedup();
        let mut full_res_layouts: Vec<Layout> = Vec::new();
        for layout in Mode::ALL.map(Mode::layout) {
            if matches!(layout, Layout::FullRes { .. }) && !full_res_layouts.contains(&layout) {
                full_res_layouts.push(layout);
            }
        }
        let targets = Targets::new(gpu, width, height, &interleaves, msaa)?;
        let pool = CommandPool::new(gpu)?;
        let jitter = JitterTable::randomized();
        let jitter_texture = Image::new(
            gpu,
            ImageDesc::new(
                "jitter",
                JITTER_FORMAT,
                JITTER_SIZE,
                JITTER_SIZE,
                vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
            ),
        )?;
        // Read by the full-res pass and by the layer passes, on either units.
        upload::image(gpu, &pool, &jitter_texture, bytemuck::cast_slice(&jitter.0), State::ShaderSampled)?;
        let sampler = Arc::new(Sampler::nearest(gpu)?);
        let b = Builder { gpu, sampler: &sampler, workgroup: compute.then_some(options.workgroup) };
        let layered = interleaves
            .iter()
            .map(|&il| {
                Ok(LayeredPasses {
                    interleave: il,
                    deinterleave: deinterleave::DeinterleavePass::new(&b, il)?,
                    normals_deinterleave: normals_deinterleave::NormalsDeinterleavePass::new(&b, il, options.normals)?,
                    ao_layers: AoLayersPass::new(&b, il)?,
                    reinterleave: reinterleave::ReinterleavePass::new(&b, il)?,
                    reinterleave_blur: reinterleave_blur::ReinterleaveBlurPass::new(&b, il)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let passes = Passes {
            depth: depth::DepthPass::new(gpu, &pool, scene, options.normals, vk::SampleCountFlags::from_raw(options.samples))?,
            linearize: linearize::LinearizePass::new(&b, options.samples)?,
            normals: normals::NormalsPass::new(&b, options.normals, options.samples)?,
            downsample: DownsamplePass::new(&b)?,
            full_res: full_res_layouts.into_iter().map(|l| AoFullPass::new(&b, l, options.normals)).collect::<Result<_>>()?,
            blur: BlurPass::new(&b)?,
            composite: composite::CompositePass::new(&b, options.output_format)?,
            layered,
        };
        Ok(Renderer { options: *options, passes, jitter, jitter_texture, targets, pool, gpu: gpu.clone() })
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
        match msaa_ao {
            MsaaAo::PerSample => self.options.samples,
            MsaaAo::Sample0 => 1,
        }
    }

    pub fn width(&self) -> u32 {
        self.targets.width
    }

    pub fn height(&self) -> u32 {
        self.targets.height
    }

    pub fn constants(&self, settings: &FrameSettings) -> PassConstants {
        let mut c = PassConstants::new(&settings.params, &settings.camera, self.width(), self.height());
        c.max_mip_level = self.targets.z_mips.desc.levels as i32 - 1;
        c.samples = self.options.samples as i32;
        if settings.msaa_ao == MsaaAo::Sample0 {
            c.flags |= FLAG_AO_SAMPLE0;
        }
        c
    }

    /// Fails when this device cannot run `backend`.
    pub fn check_backend(&self, backend: Backend) -> Result<()> {
        let missing = match (backend.units(), backend.schedule()) {
            (Units::Compute, _) => self.gpu.storage_unsupported.clone(),
            (_, Schedule::LayeredDraw) => (!self.gpu.output_layer).then(|| "the shaderOutputLayer feature".to_string()),
            _ => None,
        };
        match missing {
            Some(missing) => Err(Error::DeviceUnsupported {
                name: self.gpu.choice.name.clone(),
                missing: format!("{missing} (for --backend {})", backend.name()),
            }),
            None => Ok(()),
        }
    }

    /// Renders one frame and waits for it.
    pub fn render(&self, settings: &FrameSettings) -> Result<()> {
        self.check_backend(settings.backend)?;
        self.pool.run_once(|cmd| self.record(cmd, settings, None).map(|_| ()))
    }

    /// New targets for another size (waits for the GPU first).
    pub fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.gpu.wait_idle()?;
        let interleaves: Vec<Interleave> = self.passes.layered.iter().map(|l| l.interleave).collect();
        self.targets = Targets::new(&self.gpu, width, height, &interleaves, (self.options.samples, self.options.normals))?;
        Ok(())
    }

    /// Records one frame into `cmd`; the result lands in `targets.output`.
    pub fn record(&self, cmd: vk::CommandBuffer, settings: &FrameSettings, timer: Option<&mut GpuTimer>) -> Result<FrameFootprint> {
        self.record_to(cmd, settings, timer, &self.targets.output)
    }

    /// Records one frame whose last pass writes `output` (the targets' size, the format the
    /// renderer was made for), leaving it a colour attachment or storage image.
    pub fn record_to(
        &self,
        cmd: vk::CommandBuffer,
        settings: &FrameSettings,
        timer: Option<&mut GpuTimer>,
        output: &Image,
    ) -> Result<FrameFootprint> {
        let t = &self.targets;
        let c = self.constants(settings);
        let units = settings.backend.units();
        let aspect = t.width as f32 / t.height as f32;
        let mut rec = Recorder::new(&self.gpu, cmd, timer);
        if let Some(timer) = rec.timer.as_deref_mut() {
            timer.reset(cmd);
        }
        if settings.poison {
            self.poison(&mut rec);
        }
        let p = &self.passes;
        // The frame, pass by pass; with MSAA, everything after the depth pre-pass runs once
        // per sample (each sample's linear depth, normals and AO into its own layer), and
        // the composite resolves.
        let gbuffer_target = match self.options.normals {
            Normals::Depth => None,
            Normals::Gbuffer => Some(t.gbuffer.as_ref().unwrap_or(&t.normals)),
        };
        rec.scope(BEFORE_AO[0], |rec| p.depth.record(rec, &t.depth, gbuffer_target, &settings.camera, aspect));
        rec.scope(BEFORE_AO[1], |rec| {
            for s in 0..self.samples() {
                p.linearize.record(rec, units, &t.depth, t.view_z.output_layer(s), &c.for_sample(s));
            }
        });
        if settings.show == Show::Normals {
            self.record_normals(&mut rec, units, &c);
            return Ok(FrameFootprint { memory_bytes: rec.memory_used() });
        }
        for s in 0..self.ao_samples(settings.msaa_ao) {
            let c = c.for_sample(s);
            self.record_ao(&mut rec, settings.mode, settings, t.ao[0].output_layer(s), &c)?;
            if settings.show == Show::Diff {
                self.record_ao(&mut rec, settings.against, settings, t.ao[1].output_layer(s), &c)?;
            }
        }
        let compared = (settings.show == Show::Diff).then(|| t.ao[1].sampled());
        // A swapchain image is no storage image: into one, the last pass draws.
        let composite_units = if output.desc.usage.contains(vk::ImageUsageFlags::STORAGE) { units } else { Units::Raster };
        let inputs = (t.ao[0].sampled(), compared, t.view_z.sampled());
        rec.scope("composite", |rec| p.composite.record(rec, composite_units, inputs, output.output(), settings.show, &c));
        Ok(FrameFootprint { memory_bytes: rec.memory_used() })
    }

    /// The full-resolution normals of sample `c.sample_index` into `targets.normals`, where a
    /// pass writes them.
    fn record_normals(&self, rec: &mut Recorder, units: Units, c: &PassConstants) {
        let (t, normals) = (&self.targets, &self.passes.normals);
        let inputs = NormalsInputs { view_z: t.view_z.sampled_layer(c.sample_index as u32), gbuffer: t.gbuffer.as_ref() };
        if let Some(scope) = normals.scope() {
            rec.scope(scope, |rec| normals.record(rec, units, inputs, &t.normals, c));
        }
    }

    /// The AO stage of `mode` (with the settings' backend and parameters) for sample
    /// `c.sample_index`, from its linear depth to blurred AO in `out`.
    fn record_ao(&self, rec: &mut Recorder, mode: Mode, settings: &FrameSettings, out: Output, c: &PassConstants) -> Result<()> {
        let (t, p) = (&self.targets, &self.passes);
        let backend = settings.backend;
        let units = backend.units();
        let blur = settings.params.blur;
        let stage = ao_stage_scope(mode);
        let view_z = t.view_z.sampled_layer(c.sample_index as u32);
        let gbuffer = self.options.normals == Normals::Gbuffer;
        match (mode.layout(), backend.schedule()) {
            (layout @ Layout::FullRes { taps, .. }, schedule) => {
                if gbuffer {
                    self.record_normals(rec, units, c);
                }
                let taps = self.record_taps(rec, units, taps, view_z, c);
                let inputs = FullResInputs { view_z, jitter: &self.jitter_texture, taps, normals: t.normals.sampled() };
                let fused = schedule == Schedule::FusedCompute;
                let unblurred = if blur && fused { t.ao_tmp.output() } else { out };
                let pass = self.full_res(layout)?;
                rec.scope(&stage, |rec| pass.record(rec, units, &inputs, unblurred, c));
                match (blur, fused) {
                    (true, true) => rec.scope("blur", |rec| p.blur.record_tiled(rec, t.ao_tmp.sampled(), out, c)),
                    (true, false) => self.record_blur_axes(rec, units, out, c),
                    (false, _) => {}
                }
            }
            (Layout::Deinterleaved(il), schedule @ (Schedule::PerPass | Schedule::LayeredDraw)) => {
                let (l, lp, lc) = (t.layers(il)?, self.layered(il)?, c.for_interleave(il));
                self.record_normals(rec, units, c);
                rec.scope("deinterleave", |rec| lp.deinterleave.record(rec, units, view_z, &l.z, &lc));
                let inputs = LayerInputs { layer_z: &l.z, normals: &t.normals, jitter: &self.jitter_texture };
                if schedule == Schedule::LayeredDraw {
                    rec.scope(&stage, |rec| lp.ao_layers.record_layered(rec, &inputs, &l.ao, &lc));
                } else {
                    let jitter = if c.randomize() { self.jitter } else { JitterTable::uniform() };
                    rec.scope(&stage, |rec| lp.ao_layers.record_per_layer(rec, units, &inputs, &l.ao, &jitter, &lc));
                }
                rec.scope("reinterleave", |rec| lp.reinterleave.record(rec, units, (&l.ao, view_z), out, &lc));
                if blur {
                    self.record_blur_axes(rec, units, out, c);
                }
            }
            (Layout::Deinterleaved(il), Schedule::FusedCompute) => {
                let (l, lp, lc) = (t.layers(il)?, self.layered(il)?, c.for_interleave(il));
                if gbuffer {
                    self.record_normals(rec, units, c);
                }
                let nd = &lp.normals_deinterleave;
                rec.scope(nd.scope(), |rec| nd.record(rec, (view_z, t.normals.sampled()), (&l.z, &l.normals), &lc));
                let inputs = LayerInputs { layer_z: &l.z, normals: &l.normals, jitter: &self.jitter_texture };
                rec.scope(&stage, |rec| lp.ao_layers.record_batched(rec, &inputs, &l.ao, &lc));
                if blur {
                    rec.scope("reinterleave + blur", |rec| lp.reinterleave_blur.record(rec, (&l.ao, view_z), out, &lc));
                } else {
                    rec.scope("reinterleave", |rec| lp.reinterleave.record(rec, units, (&l.ao, view_z), out, &lc));
                }
            }
        }
        Ok(())
    }

    /// What a full-resolution mode's taps read, built first where it is not the linear
    /// depth itself: the half-resolution depth (one pass), or the mip chain (level 0 a copy
    /// of the linear depth, then one pass per level: each level is a subsample of the one
    /// above, and a level is a render target of its own size on the raster units).
    fn record_taps<'a>(&'a self, rec: &mut Recorder, units: Units, taps: Taps, view_z: Read<'a>, c: &PassConstants) -> Read<'a> {
        let (t, down) = (&self.targets, &self.passes.downsample);
        match taps {
            Taps::FullRes => view_z,
            Taps::HalfRes => {
                rec.scope("half-res depth", |rec| down.record(rec, units, view_z, t.half_z.output(), c));
                t.half_z.sampled()
            }
            Taps::MipChain => {
                rec.scope("depth mips", |rec| {
                    rec.copy_to_level((&t.view_z, c.sample_index as u32), &t.z_mips, 0);
                    for level in 1..t.z_mips.desc.levels {
                        down.record(rec, units, t.z_mips.sampled_level(level - 1), t.z_mips.output_level(level), c);
                    }
                });
                t.z_mips.sampled()
            }
        }
    }

    fn full_res(&self, layout: Layout) -> Result<&AoFullPass> {
        self.passes
            .full_res
            .iter()
            .find(|p| p.layout == layout)
            .ok_or_else(|| Error::Internal(format!("no pass was built for the layout {layout:?}")))
    }

    /// The blur in the paper's shape: X from `ao` into the temporary, Y back into `ao`.
    fn record_blur_axes(&self, rec: &mut Recorder, units: Units, ao: Output, c: &PassConstants) {
        let (tmp, blur) = (&self.targets.ao_tmp, &self.passes.blur);
        rec.scope("blur x", |rec| blur.record_axis(rec, units, ao.read(), tmp.output(), Axis::X, c));
        rec.scope("blur y", |rec| blur.record_axis(rec, units, tmp.sampled(), ao, Axis::Y, c));
    }

    fn layered(&self, interleave: Interleave) -> Result<&LayeredPasses> {
        self.passes
            .layered
            .iter()
            .find(|l| l.interleave == interleave)
            .ok_or_else(|| Error::Internal(format!("no {interleave} passes were built for this renderer")))
    }

    fn poison(&self, rec: &mut Recorder) {
        for image in self.targets.color_images() {
            let value = if std::ptr::eq(image, &self.targets.output) { [1.0, 0.0, 1.0, 0.0] } else { [f32::NAN; 4] };
            rec.clear(image, vk::ClearColorValue { float32: value });
        }
    }

    /// The final AO (power applied) of result `which` (0: the frame's mode, 1: the compared
    /// mode in a diff), from its RG16F image.
    pub fn read_final_ao(&self, which: usize, power: f32) -> Result<Vec<f32>> {
        self.read_final_ao_sample(which, 0, power)
    }

    /// As `read_final_ao`, of MSAA sample `sample`.
    pub fn read_final_ao_sample(&self, which: usize, sample: u32, power: f32) -> Result<Vec<f32>> {
        let ao_z = readback::read_rg16f(&self.gpu, &self.pool, &self.targets.ao[which], sample)?;
        Ok(ao_z.iter().map(|v| v[0].powf(power)).collect())
    }

    /// The output as RGBA8, row by row.
    pub fn read_output(&self) -> Result<Vec<u8>> {
        readback::read_layer(&self.gpu, &self.pool, &self.targets.output, 0)
    }
}

impl Drop for Renderer {
    fn drop(&mut self) {
        // Owned objects may still be in use by the last submitted frame.
        if let Err(e) = self.gpu.wait_idle() {
            crate::error::log_teardown("waiting before the renderer goes", &e);
        }
    }
}
