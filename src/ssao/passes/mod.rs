//! One file per pass. A pass owns its pipeline, moves its inputs and outputs into the
//! states it needs (through the barrier table) and records its draws; `frame.rs` calls
//! the passes in order.

pub mod ao_full;
pub mod ao_layers;
pub mod blur;
pub mod composite;
pub mod deinterleave;
pub mod depth;
pub mod linearize;
pub mod normals;
pub mod normals_deinterleave;
pub mod reinterleave;

use std::sync::Arc;

use ash::vk;

use super::params::{Backend, PassConstants};
use crate::error::{Error, Result};
use crate::vk::pipeline::{Descriptor, FullscreenDesc, Pipeline};
use crate::vk::sync::{Barriers, State};
use crate::vk::timer::GpuTimer;
use crate::vk::{Gpu, Image};

/// What every pass records with: the command buffer, the barrier batch, the timer.
pub struct Recorder<'a> {
    pub gpu: &'a Arc<Gpu>,
    pub cmd: vk::CommandBuffer,
    pub barriers: Barriers,
    pub timer: Option<&'a mut GpuTimer>,
    /// Nearest, clamp to edge: every texelFetch input.
    pub sampler: vk::Sampler,
    pub backend: Backend,
}

impl Recorder<'_> {
    /// Runs `f` inside a named timer scope (when timing).
    pub fn scope<T>(&mut self, name: &str, f: impl FnOnce(&mut Self) -> T) -> T {
        if let Some(t) = self.timer.as_deref_mut() {
            t.begin(self.cmd, name);
        }
        let value = f(self);
        if let Some(t) = self.timer.as_deref_mut() {
            t.end(self.cmd);
        }
        value
    }

    /// A fine-grained scope: timed only when the timer asks for detail, since every
    /// timestamp waits for the work before it.
    pub fn detail_scope<T>(&mut self, name: &str, f: impl FnOnce(&mut Self) -> T) -> T {
        if self.timer.as_ref().is_some_and(|t| t.detail) {
            self.scope(name, f)
        } else {
            f(self)
        }
    }

    /// The state a pass's inputs are read in, on this backend.
    pub fn read_state(&self) -> State {
        if self.backend.is_compute() {
            State::ComputeSampled
        } else {
            State::FragmentSampled
        }
    }

    /// The state a pass's outputs are written in, on this backend.
    pub fn write_state(&self) -> State {
        if self.backend.is_compute() {
            State::ComputeStorageWrite
        } else {
            State::ColorAttachment
        }
    }

    /// Moves `reads` to their read state and `writes` to their write state (discarding
    /// what they held), in one barrier.
    pub fn prepare(&mut self, reads: &[&Image], writes: &[&Image]) {
        let (r, w) = (self.read_state(), self.write_state());
        for image in reads {
            self.barriers.image(image, r);
        }
        for image in writes {
            self.barriers.discard(image, w);
        }
        self.barriers.record(&self.gpu.device, self.cmd);
    }

    /// A sampled input (nearest, clamped) of a pass.
    pub fn input(&self, view: vk::ImageView) -> Descriptor {
        Descriptor::Image(view, self.sampler, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)
    }
}

/// Refuses a workgroup shape for which `pass`'s shared-memory tile (`bytes`) would not
/// fit the device.
pub fn check_shared_memory(gpu: &Gpu, pass: &str, bytes: u32) -> Result<()> {
    let limit = gpu.properties.limits.max_compute_shared_memory_size;
    if gpu.compute_unsupported.is_none() && bytes > limit {
        let (wx, wy) = gpu.workgroup;
        return Err(Error::InvalidParameter(format!(
            "--workgroup {wx}x{wy}: {pass} would need {bytes} bytes of shared memory, the device has {limit}"
        )));
    }
    Ok(())
}

/// A pass with both backends: a full-screen draw and its compute twin (same GLSL
/// function, glsl/NAME.frag and glsl/NAME.comp), picked per frame by `Recorder::backend`.
pub struct Pass {
    raster: Option<FullscreenPass>,
    /// None where the device cannot run the compute backend.
    compute: Option<Pipeline>,
}

impl Pass {
    /// `samplers` sampled inputs at bindings 0..n; the compute twin writes binding n.
    pub fn new(gpu: &Arc<Gpu>, name: &str, (fragment, compute): (&[u32], &[u32]), samplers: usize, format: vk::Format) -> Result<Pass> {
        let raster = Some(FullscreenPass::new(gpu, name, fragment, samplers, &[format])?);
        Ok(Pass { raster, compute: Pass::compute_pipeline(gpu, name, compute, samplers, 1)? })
    }

    /// A pass whose raster form is drawn differently (the 8-attachment deinterleave), or
    /// that has none.
    pub fn compute_only(gpu: &Arc<Gpu>, name: &str, compute: &[u32], samplers: usize) -> Result<Pass> {
        Pass::compute_writing(gpu, name, compute, samplers, 1)
    }

    /// A compute-only pass writing `outputs` storage images, at bindings after its inputs.
    pub fn compute_writing(gpu: &Arc<Gpu>, name: &str, compute: &[u32], samplers: usize, outputs: usize) -> Result<Pass> {
        Ok(Pass { raster: None, compute: Pass::compute_pipeline(gpu, name, compute, samplers, outputs)? })
    }

    fn compute_pipeline(gpu: &Arc<Gpu>, name: &str, code: &[u32], samplers: usize, outputs: usize) -> Result<Option<Pipeline>> {
        if gpu.compute_unsupported.is_some() {
            return Ok(None);
        }
        let mut bindings = vec![vk::DescriptorType::COMBINED_IMAGE_SAMPLER; samplers];
        bindings.extend(std::iter::repeat(vk::DescriptorType::STORAGE_IMAGE).take(outputs));
        Pipeline::compute(gpu, name, code, &bindings).map(Some)
    }

    /// Writes `out` from `inputs`: `out` is the views the raster draw renders to and the
    /// storage view the compute dispatch writes.
    pub fn run(
        &self,
        rec: &Recorder,
        out: (&[vk::ImageView], vk::ImageView),
        extent: vk::Extent2D,
        inputs: &[Descriptor],
        c: &PassConstants,
    ) {
        match (rec.backend.is_compute(), &self.raster) {
            (true, _) => self.dispatch(rec, &[out.1], (extent, 1), inputs, c),
            (false, Some(raster)) => raster.draw(rec, out.0, extent, inputs, c),
            (false, None) => unreachable!("a compute-only pass has its own raster form"),
        }
    }

    /// The compute form: threads over `extent` x `depth`, writing the storage views `outputs`.
    pub fn dispatch(
        &self,
        rec: &Recorder,
        outputs: &[vk::ImageView],
        (extent, depth): (vk::Extent2D, u32),
        inputs: &[Descriptor],
        c: &PassConstants,
    ) {
        let Some(pipeline) = &self.compute else { unreachable!("Renderer::check_backend refuses compute on this device") };
        let mut descriptors = inputs.to_vec();
        descriptors.extend(outputs.iter().map(|&view| Descriptor::StorageImage(view)));
        pipeline.bind(rec.cmd);
        pipeline.push_descriptors(rec.cmd, &descriptors);
        pipeline.push_constants(rec.cmd, bytemuck::bytes_of(c));
        let (wx, wy) = rec.gpu.workgroup;
        pipeline.dispatch(rec.cmd, (extent.width.div_ceil(wx), extent.height.div_ceil(wy), depth));
    }

    /// The common case: one output image, the same view for both backends.
    pub fn run_into(&self, rec: &Recorder, out: &Image, inputs: &[Descriptor], c: &PassConstants) {
        self.run(rec, (&[out.view], out.view), out.extent(), inputs, c);
    }
}

/// A pipeline that draws one triangle over its colour attachments.
pub struct FullscreenPass {
    pipeline: Pipeline,
    /// Keep what the attachment holds (blending passes draw over it).
    load: bool,
}

impl FullscreenPass {
    /// A pass whose bindings are all sampled images.
    pub fn new(gpu: &Arc<Gpu>, name: &str, fragment: &[u32], samplers: usize, color_formats: &[vk::Format]) -> Result<Self> {
        let bindings = vec![vk::DescriptorType::COMBINED_IMAGE_SAMPLER; samplers];
        FullscreenPass::with_desc(gpu, &FullscreenDesc { name, fragment, bindings: &bindings, color_formats, blend: false })
    }

    pub fn with_desc(gpu: &Arc<Gpu>, desc: &FullscreenDesc) -> Result<Self> {
        Ok(FullscreenPass { pipeline: Pipeline::fullscreen(gpu, desc)?, load: desc.blend })
    }

    /// One draw into `attachments` (all of `extent`), reading `inputs`.
    pub fn draw(
        &self,
        rec: &Recorder,
        attachments: &[vk::ImageView],
        extent: vk::Extent2D,
        inputs: &[Descriptor],
        constants: &PassConstants,
    ) {
        let colors: Vec<_> = attachments
            .iter()
            .map(|&view| {
                vk::RenderingAttachmentInfo::default()
                    .image_view(view)
                    .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
                    // Every texel is written by the full-screen triangle, unless it blends.
                    .load_op(if self.load { vk::AttachmentLoadOp::LOAD } else { vk::AttachmentLoadOp::DONT_CARE })
                    .store_op(vk::AttachmentStoreOp::STORE)
            })
            .collect();
        let area = vk::Rect2D { offset: vk::Offset2D::default(), extent };
        let info = vk::RenderingInfo::default().render_area(area).layer_count(1).color_attachments(&colors);
        let d = &rec.gpu.device;
        // SAFETY: cmd is recording; the attachments are in COLOR_ATTACHMENT_OPTIMAL and
        // the inputs in SHADER_READ_ONLY_OPTIMAL (the pass's `prepare` saw to both).
        unsafe {
            d.cmd_begin_rendering(rec.cmd, &info);
            set_viewport(d, rec.cmd, extent);
            self.pipeline.bind(rec.cmd);
            self.pipeline.push_descriptors(rec.cmd, inputs);
            self.pipeline.push_constants(rec.cmd, bytemuck::bytes_of(constants));
            d.cmd_draw(rec.cmd, 3, 1, 0, 0);
            d.cmd_end_rendering(rec.cmd);
        }
    }
}

pub fn set_viewport(device: &ash::Device, cmd: vk::CommandBuffer, extent: vk::Extent2D) {
    let viewport =
        vk::Viewport { x: 0.0, y: 0.0, width: extent.width as f32, height: extent.height as f32, min_depth: 0.0, max_depth: 1.0 };
    let scissor = vk::Rect2D { offset: vk::Offset2D::default(), extent };
    // SAFETY: cmd is recording and the pipeline declares both states dynamic.
    unsafe {
        device.cmd_set_viewport(cmd, 0, &[viewport]);
        device.cmd_set_scissor(cmd, 0, &[scissor]);
    }
}
