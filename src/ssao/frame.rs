//! The renderer and its frame. `record_to` is the one place that lists a frame's passes;
//! `record_ao` is the one place that picks, for a mode and a backend, which passes run, in
//! which shape and on which units. No pass decides that for itself.

use std::sync::Arc;

use ash::vk;

use super::device::{self, DEFAULT_WORKGROUP};
use super::interleave::{Interleave, JITTER_SIZE};
use super::jitter::JitterTable;
use super::params::{AoParams, Backend, Layout, Mode, PassConstants, Schedule, Show, Taps};
use super::passes::ao_full::{AoFullPass, FullResInputs};
use super::passes::ao_layers::{AoLayersPass, LayerInputs};
use super::passes::blur::{Axis, BlurPass};
use super::passes::downsample::DownsamplePass;
use super::passes::{composite, deinterleave, depth, linearize, normals, normals_deinterleave, reinterleave, reinterleave_blur, Builder};
use super::targets::{Targets, JITTER_FORMAT, OUTPUT_FORMAT};
use crate::error::{Error, Result};
use crate::scene::{Camera, Scene};
use crate::vk::commands::CommandPool;
use crate::vk::memory::Sampler;
use crate::vk::pass::Units;
use crate::vk::record::Recorder;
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
}

/// How a renderer is built.
#[derive(Clone, Copy, Debug)]
pub struct RendererOptions {
    /// The format the last pass writes (a swapchain's, in the viewer).
    pub output_format: vk::Format,
    /// The compute passes' workgroup shape.
    pub workgroup: (u32, u32),
}

impl Default for RendererOptions {
    fn default() -> Self {
        RendererOptions { output_format: OUTPUT_FORMAT, workgroup: DEFAULT_WORKGROUP }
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
        let mut interleaves: Vec<Interleave> = Mode::ALL.iter().filter_map(|m| m.interleave()).collect();
        interleaves.sort();
        interleaves.dedup();
        let mut full_res_layouts: Vec<Layout> = Vec::new();
        for layout in Mode::ALL.map(Mode::layout) {
            if matches!(layout, Layout::FullRes { .. }) && !full_res_layouts.contains(&layout) {
                full_res_layouts.push(layout);
            }
        }
        let targets = Targets::new(gpu, width, height, &interleaves)?;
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
                    normals_deinterleave: normals_deinterleave::NormalsDeinterleavePass::new(&b, il)?,
                    ao_layers: AoLayersPass::new(&b, il)?,
                    reinterleave: reinterleave::ReinterleavePass::new(&b, il)?,
                    reinterleave_blur: reinterleave_blur::ReinterleaveBlurPass::new(&b, il)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let passes = Passes {
            depth: depth::DepthPass::new(gpu, &pool, scene)?,
            linearize: linearize::LinearizePass::new(&b)?,
            normals: normals::NormalsPass::new(&b)?,
            downsample: DownsamplePass::new(&b)?,
            full_res: full_res_layouts.into_iter().map(|l| AoFullPass::new(&b, l)).collect::<Result<_>>()?,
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

    pub fn workgroup(&self) -> (u32, u32) {
        self.options.workgroup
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
        self.targets = Targets::new(&self.gpu, width, height, &interleaves)?;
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
        // The frame, pass by pass.
        rec.scope(BEFORE_AO[0], |rec| p.depth.record(rec, &t.depth, settings.camera.view_proj(aspect)));
        rec.scope(BEFORE_AO[1], |rec| p.linearize.record(rec, units, &t.depth, &t.view_z, &c));
        if settings.show == Show::Normals {
            rec.scope("normals", |rec| p.normals.record(rec, units, &t.view_z, &t.normals, &c));
            return Ok(FrameFootprint { memory_bytes: rec.memory_used() });
        }
        self.record_ao(&mut rec, settings.mode, settings, &t.ao[0], &c)?;
        let compared = if settings.show == Show::Diff {
            self.record_ao(&mut rec, settings.against, settings, &t.ao[1], &c)?;
            Some(&t.ao[1])
        } else {
            None
        };
        // A swapchain image is no storage image: into one, the last pass draws.
        let composite_units = if output.desc.usage.contains(vk::ImageUsageFlags::STORAGE) { units } else { Units::Raster };
        let inputs = (&t.ao[0], compared, &t.view_z);
        rec.scope("composite", |rec| p.composite.record(rec, composite_units, inputs, output, settings.show, &c));
        Ok(FrameFootprint { memory_bytes: rec.memory_used() })
    }

    /// The AO stage of `mode` (with the settings' backend and parameters), from linear depth
    /// to blurred AO in `out`.
    fn record_ao(&self, rec: &mut Recorder, mode: Mode, settings: &FrameSettings, out: &Image, c: &PassConstants) -> Result<()> {
        let (t, p) = (&self.targets, &self.passes);
        let backend = settings.backend;
        let units = backend.units();
        let blur = settings.params.blur;
        let stage = ao_stage_scope(mode);
        match (mode.layout(), backend.schedule()) {
            (layout @ Layout::FullRes { taps, .. }, schedule) => {
                let taps = self.record_taps(rec, units, taps, c);
                let inputs = FullResInputs { view_z: &t.view_z, jitter: &self.jitter_texture, taps };
                let fused = schedule == Schedule::FusedCompute;
                let unblurred = if blur && fused { &t.ao_tmp } else { out };
                let pass = self.full_res(layout)?;
                rec.scope(&stage, |rec| pass.record(rec, units, &inputs, unblurred, c));
                match (blur, fused) {
                    (true, true) => rec.scope("blur", |rec| p.blur.record_tiled(rec, unblurred, out, c)),
                    (true, false) => self.record_blur_axes(rec, units, out, c),
                    (false, _) => {}
                }
            }
            (Layout::Deinterleaved(il), schedule @ (Schedule::PerPass | Schedule::LayeredDraw)) => {
                let (l, lp, lc) = (t.layers(il)?, self.layered(il)?, c.for_interleave(il));
                rec.scope("normals", |rec| p.normals.record(rec, units, &t.view_z, &t.normals, c));
                rec.scope("deinterleave", |rec| lp.deinterleave.record(rec, units, &t.view_z, &l.z, &lc));
                let inputs = LayerInputs { layer_z: &l.z, normals: &t.normals, jitter: &self.jitter_texture };
                if schedule == Schedule::LayeredDraw {
                    rec.scope(&stage, |rec| lp.ao_layers.record_layered(rec, &inputs, &l.ao, &lc));
                } else {
                    let jitter = if c.randomize() { self.jitter } else { JitterTable::uniform() };
                    rec.scope(&stage, |rec| lp.ao_layers.record_per_layer(rec, units, &inputs, &l.ao, &jitter, &lc));
                }
                rec.scope("reinterleave", |rec| lp.reinterleave.record(rec, units, (&l.ao, &t.view_z), out, &lc));
                if blur {
                    self.record_blur_axes(rec, units, out, c);
                }
            }
            (Layout::Deinterleaved(il), Schedule::FusedCompute) => {
                let (l, lp, lc) = (t.layers(il)?, self.layered(il)?, c.for_interleave(il));
                rec.scope("normals + deinterleave", |rec| lp.normals_deinterleave.record(rec, &t.view_z, (&l.z, &l.normals), &lc));
                let inputs = LayerInputs { layer_z: &l.z, normals: &l.normals, jitter: &self.jitter_texture };
                rec.scope(&stage, |rec| lp.ao_layers.record_batched(rec, &inputs, &l.ao, &lc));
                if blur {
                    rec.scope("reinterleave + blur", |rec| lp.reinterleave_blur.record(rec, (&l.ao, &t.view_z), out, &lc));
                } else {
                    rec.scope("reinterleave", |rec| lp.reinterleave.record(rec, units, (&l.ao, &t.view_z), out, &lc));
                }
            }
        }
        Ok(())
    }

    /// What a full-resolution mode's taps read, built first where it is not the linear
    /// depth itself: the half-resolution depth (one pass), or the mip chain (level 0 a copy
    /// of the linear depth, then one pass per level: each level is a subsample of the one
    /// above, and a level is a render target of its own size on the raster units).
    fn record_taps(&self, rec: &mut Recorder, units: Units, taps: Taps, c: &PassConstants) -> &Image {
        let (t, down) = (&self.targets, &self.passes.downsample);
        match taps {
            Taps::FullRes => &t.view_z,
            Taps::HalfRes => {
                rec.scope("half-res depth", |rec| down.record(rec, units, t.view_z.sampled(), t.half_z.output(), c));
                &t.half_z
            }
            Taps::MipChain => {
                rec.scope("depth mips", |rec| {
                    rec.copy_to_level(&t.view_z, &t.z_mips, 0);
                    for level in 1..t.z_mips.desc.levels {
                        down.record(rec, units, t.z_mips.sampled_level(level - 1), t.z_mips.output_level(level), c);
                    }
                });
                &t.z_mips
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
    fn record_blur_axes(&self, rec: &mut Recorder, units: Units, ao: &Image, c: &PassConstants) {
        let (tmp, blur) = (&self.targets.ao_tmp, &self.passes.blur);
        rec.scope("blur x", |rec| blur.record_axis(rec, units, ao, tmp, Axis::X, c));
        rec.scope("blur y", |rec| blur.record_axis(rec, units, tmp, ao, Axis::Y, c));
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
        let ao_z = readback::read_rg16f(&self.gpu, &self.pool, &self.targets.ao[which], 0)?;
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
