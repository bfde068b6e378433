//! The renderer and `record()`, the one place where a frame's sequence of passes is read.

use std::sync::Arc;

use ash::vk;

use super::jitter::{self, JitterTable};
use super::params::{AoParams, Backend, Mode, PassConstants, Show};
use super::passes::blur::{self, TileSource};
use super::passes::{ao_full, ao_layers, composite, deinterleave, depth, linearize, normals, normals_deinterleave, reinterleave, Recorder};
use super::targets::{Targets, OUTPUT_FORMAT};
use crate::error::Result;
use crate::scene::{Camera, Scene};
use crate::vk::commands::CommandPool;
use crate::vk::memory::Sampler;
use crate::vk::readback;
use crate::vk::sync::{Barriers, State};
use crate::vk::timer::GpuTimer;
use crate::vk::{Gpu, Image};

/// What one frame computes.
#[derive(Clone, Debug)]
pub struct FrameSettings {
    pub mode: Mode,
    pub backend: Backend,
    pub show: Show,
    pub params: AoParams,
    pub camera: Camera,
    /// Fill every intermediate image with NaN (and the output with magenta) first, so a
    /// texel that no pass wrote cannot pass for a correct one.
    pub poison: bool,
}

struct Passes {
    depth: depth::DepthPass,
    linearize: linearize::LinearizePass,
    normals: normals::NormalsPass,
    normals_deinterleave: normals_deinterleave::NormalsDeinterleavePass,
    ao_full: ao_full::AoFullPass,
    deinterleave: deinterleave::DeinterleavePass,
    ao_layers: ao_layers::AoLayersPass,
    reinterleave: reinterleave::ReinterleavePass,
    blur: blur::BlurPass,
    composite: composite::CompositePass,
}

/// Owns the passes and targets for one scene and size. Fields drop in declaration order:
/// everything that uses the device goes before the `Gpu` reference.
pub struct Renderer {
    passes: Passes,
    /// The randomized jitter table, drawn once.
    jitter: JitterTable,
    pub targets: Targets,
    sampler: Sampler,
    pub pool: CommandPool,
    pub gpu: Arc<Gpu>,
}

impl Renderer {
    pub fn new(gpu: &Arc<Gpu>, scene: &Scene, width: u32, height: u32) -> Result<Renderer> {
        Renderer::with_output_format(gpu, scene, width, height, OUTPUT_FORMAT)
    }

    /// A renderer whose last pass writes `output_format` (a swapchain's, in the viewer).
    pub fn with_output_format(gpu: &Arc<Gpu>, scene: &Scene, width: u32, height: u32, output_format: vk::Format) -> Result<Renderer> {
        let targets = Targets::new(gpu, width, height)?;
        let pool = CommandPool::new(gpu)?;
        let jitter = jitter::table(true);
        let passes = Passes {
            depth: depth::DepthPass::new(gpu, &pool, scene)?,
            linearize: linearize::LinearizePass::new(gpu)?,
            normals: normals::NormalsPass::new(gpu)?,
            normals_deinterleave: normals_deinterleave::NormalsDeinterleavePass::new(gpu)?,
            ao_full: ao_full::AoFullPass::new(gpu, &pool, &jitter)?,
            deinterleave: deinterleave::DeinterleavePass::new(gpu)?,
            ao_layers: ao_layers::AoLayersPass::new(gpu)?,
            reinterleave: reinterleave::ReinterleavePass::new(gpu)?,
            blur: blur::BlurPass::new(gpu)?,
            composite: composite::CompositePass::new(gpu, output_format)?,
        };
        Ok(Renderer { passes, jitter, targets, sampler: Sampler::nearest(gpu, false)?, pool, gpu: gpu.clone() })
    }

    pub fn width(&self) -> u32 {
        self.targets.width
    }

    pub fn height(&self) -> u32 {
        self.targets.height
    }

    pub fn constants(&self, settings: &FrameSettings) -> PassConstants {
        PassConstants::new(&settings.params, &settings.camera, self.width(), self.height())
    }

    /// Fails when this device cannot run `backend`.
    pub fn check_backend(&self, backend: Backend) -> Result<()> {
        match (backend.is_compute(), &self.gpu.compute_unsupported) {
            (true, Some(missing)) => Err(crate::Error::DeviceUnsupported {
                name: self.gpu.choice.name.clone(),
                missing: format!("{missing} (for --backend {})", backend.name()),
            }),
            _ => Ok(()),
        }
    }

    /// Renders one frame and waits for it.
    pub fn render(&self, settings: &FrameSettings) -> Result<()> {
        self.check_backend(settings.backend)?;
        self.pool.run_once(|cmd| {
            self.record(cmd, settings, None);
            Ok(())
        })
    }

    /// New targets for another size (waits for the GPU first).
    pub fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.gpu.wait_idle()?;
        self.targets = Targets::new(&self.gpu, width, height)?;
        Ok(())
    }

    /// Records one frame into `cmd`; the result lands in `targets.output`.
    pub fn record(&self, cmd: vk::CommandBuffer, settings: &FrameSettings, timer: Option<&mut GpuTimer>) {
        self.record_to(cmd, settings, timer, &self.targets.output);
    }

    /// Records one frame whose last pass writes `output` (the targets' size, the format
    /// the renderer was made for), leaving it a colour attachment.
    pub fn record_to(&self, cmd: vk::CommandBuffer, settings: &FrameSettings, timer: Option<&mut GpuTimer>, output: &Image) {
        let t = &self.targets;
        let c = self.constants(settings);
        let jitter = if settings.params.randomize { &self.jitter } else { &jitter::UNRANDOMIZED };
        let aspect = t.width as f32 / t.height as f32;
        let mut rec =
            Recorder { gpu: &self.gpu, cmd, barriers: Barriers::new(), timer, sampler: self.sampler.raw, backend: settings.backend };
        if let Some(timer) = rec.timer.as_deref_mut() {
            timer.reset(cmd);
        }
        if settings.poison {
            self.poison(&mut rec);
        }
        let p = &self.passes;
        // The frame, pass by pass.
        rec.scope("depth pre-pass", |rec| p.depth.record(rec, &t.depth, settings.camera.view_proj(aspect)));
        rec.scope("linear depth", |rec| p.linearize.record(rec, &t.depth, &t.view_z, &c));
        if settings.show == Show::Normals {
            rec.scope("normals", |rec| p.normals.record(rec, &t.view_z, &t.normals, &c));
            return;
        }
        self.record_ao(&mut rec, settings.mode, &t.ao[0], jitter, settings.params.blur, &c);
        let ao_b = if settings.show == Show::Diff {
            self.record_ao(&mut rec, settings.mode.other(), &t.ao[1], jitter, settings.params.blur, &c);
            Some(&t.ao[1])
        } else {
            None
        };
        rec.scope("composite", |rec| p.composite.record(rec, (&t.ao[0], ao_b), &t.view_z, output, settings.show, &c));
    }

    /// The AO stage of one mode, from linear depth to blurred AO in `out`.
    fn record_ao(&self, rec: &mut Recorder, mode: Mode, out: &Image, jitter: &JitterTable, blur_on: bool, c: &PassConstants) {
        let (t, p) = (&self.targets, &self.passes);
        // The compute default blurs both axes in one dispatch through shared memory; the
        // other backends keep one pass per axis.
        let tiled_blur = blur_on && rec.backend == Backend::Compute;
        let unblurred = if tiled_blur { &t.ao_tmp } else { out };
        match mode {
            Mode::Full => {
                rec.scope("ao full-res", |rec| p.ao_full.record(rec, &t.view_z, unblurred, c));
            }
            Mode::Deinterleaved => {
                // The compute default reconstructs the normals while it deinterleaves,
                // into layers of their own.
                let normals = if rec.backend == Backend::Compute {
                    let layers = (&t.layer_z, &t.layer_normals);
                    rec.scope("normals + deinterleave", |rec| p.normals_deinterleave.record(rec, &t.view_z, layers, c));
                    &t.layer_normals
                } else {
                    rec.scope("normals", |rec| p.normals.record(rec, &t.view_z, &t.normals, c));
                    rec.scope("deinterleave", |rec| p.deinterleave.record(rec, &t.view_z, &t.layer_z, c));
                    &t.normals
                };
                rec.scope("ao 16 layers", |rec| {
                    p.ao_layers.record(rec, (&t.layer_z, normals), &t.layer_ao, (jitter, p.ao_full.jitter_texture()), c)
                });
                if tiled_blur {
                    let source = TileSource::Layers { layer_ao: &t.layer_ao, view_z: &t.view_z };
                    rec.scope("reinterleave + blur", |rec| p.blur.record_tiled(rec, source, out, c));
                    return;
                }
                rec.scope("reinterleave", |rec| p.reinterleave.record(rec, &t.layer_ao, &t.view_z, out, c));
            }
        }
        if tiled_blur {
            rec.scope("blur", |rec| p.blur.record_tiled(rec, TileSource::AoZ(unblurred), out, c));
        } else if blur_on {
            rec.scope("blur x", |rec| p.blur.record(rec, out, &t.ao_tmp, blur::AXIS_X, c));
            rec.scope("blur y", |rec| p.blur.record(rec, &t.ao_tmp, out, blur::AXIS_Y, c));
        }
    }

    fn poison(&self, rec: &mut Recorder) {
        let images = self.targets.color_images();
        for image in images {
            rec.barriers.discard(image, State::TransferDst);
        }
        rec.barriers.record(&self.gpu.device, rec.cmd);
        for image in images {
            let value = if std::ptr::eq(image, &self.targets.output) {
                vk::ClearColorValue { float32: [1.0, 0.0, 1.0, 0.0] }
            } else {
                vk::ClearColorValue { float32: [f32::NAN; 4] }
            };
            let range = image.range(0, image.desc.layers);
            // SAFETY: cmd is recording; the image is in TRANSFER_DST_OPTIMAL (above).
            unsafe { self.gpu.device.cmd_clear_color_image(rec.cmd, image.raw, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &value, &[range]) };
        }
    }

    /// The final AO (power applied) of result `which` (0: the frame's mode, 1: the other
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
            log::error!("{e}");
        }
    }
}
