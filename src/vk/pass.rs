//! Passes over whole images, typed by their program (`crate::shaders`): a full-screen
//! triangle into colour attachments, a compute dispatch over a grid, and a full-screen pass
//! with its compute twin. Each binds what it is given through its program's generated
//! binding struct, so its barriers and descriptors come from one declaration.
//!
//! Recording is two steps, `prepare` (declare: barriers batched, descriptors returned) and
//! `draw`/`dispatch`, so that several passes' barriers can be issued as one (the layer
//! passes); `run` does both for a single pass.

use std::marker::PhantomData;
use std::sync::Arc;

use ash::vk;

use super::commands::Recording;
use super::pipeline::{ComputeDesc, Descriptor, FullscreenDesc, Pipeline, SceneDesc};
use super::record::Recorder;
use super::shader::{Output, Program, Shader, ShaderBindings, ShaderStage, TwinProgram, Use};
use super::sync::Contents;
use super::Gpu;
use crate::error::{Error, Result};

/// Which units run a pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Units {
    /// A full-screen triangle into colour attachments.
    Raster,
    /// A compute dispatch writing storage images.
    Compute,
}

/// A prepared pass: its descriptors, its attachments (raster) and the extent it covers.
pub struct Bound {
    descriptors: Vec<Descriptor>,
    attachments: Vec<vk::ImageView>,
    extent: vk::Extent2D,
    /// Layers a layered draw renders (1 otherwise).
    layers: u32,
    units: Units,
}

/// Checks `uses` against the shader's reflected bindings. A mismatch is a bug in a pass
/// (the generated structs rule out most), found by the first test that records it.
fn check(shader: &Shader, uses: &[Use]) {
    assert_eq!(uses.len(), shader.bindings.len(), "{}: {} resources for {} bindings", shader.name, uses.len(), shader.bindings.len());
    for (u, b) in uses.iter().zip(shader.bindings) {
        if let Err(e) = u.check(b) {
            panic!("{}: {e}", shader.name);
        }
    }
}

fn extent_of(outputs: &[Output]) -> vk::Extent2D {
    outputs.first().map_or(vk::Extent2D::default(), |o| o.part.extent(o.image))
}

fn member<P: Program>(shader: &'static Shader) -> Result<()> {
    if P::SHADERS.iter().any(|s| s.name == shader.name) {
        Ok(())
    } else {
        Err(Error::Internal(format!("shader {} is not a variant of this pass's program", shader.name)))
    }
}

/// A full-screen triangle over its colour attachments.
struct Fullscreen {
    pipeline: Pipeline,
    layered: bool,
}

impl Fullscreen {
    fn new(gpu: &Arc<Gpu>, desc: &FullscreenDesc) -> Result<Fullscreen> {
        Ok(Fullscreen { pipeline: Pipeline::fullscreen(gpu, desc)?, layered: desc.layered })
    }

    fn prepare(&self, rec: &mut Recorder, uses: &[Use], outputs: &[Output]) -> Bound {
        check(self.pipeline.shader, uses);
        let layers = outputs.first().map_or(1, |o| o.part.layer_count(o.image));
        assert!(self.layered || layers == 1, "{}: a draw of one triangle into {layers} layers", self.pipeline.shader.name);
        let descriptors = rec.declare(ShaderStage::Fragment, uses);
        // Every texel is written by the full-screen triangle: what the attachments held goes.
        let attachments = rec.declare_attachments(outputs, Contents::Discard);
        Bound { descriptors, attachments, extent: extent_of(outputs), layers, units: Units::Raster }
    }

    fn draw(&self, rec: &Recorder, bound: &Bound, push: &[u8]) {
        let colors: Vec<_> = bound
            .attachments
            .iter()
            .map(|&view| {
                vk::RenderingAttachmentInfo::default()
                    .image_view(view)
                    .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
                    .load_op(vk::AttachmentLoadOp::DONT_CARE)
                    .store_op(vk::AttachmentStoreOp::STORE)
            })
            .collect();
        let area = vk::Rect2D { offset: vk::Offset2D::default(), extent: bound.extent };
        let info = vk::RenderingInfo::default().render_area(area).layer_count(bound.layers).color_attachments(&colors);
        let d = &rec.gpu.device;
        // SAFETY: cmd is recording; the attachments are in COLOR_ATTACHMENT_OPTIMAL and the
        // inputs in SHADER_READ_ONLY_OPTIMAL (declared in `prepare`, flushed since).
        unsafe { d.cmd_begin_rendering(rec.cmd.raw(), &info) };
        set_viewport(d, rec.cmd, bound.extent);
        self.pipeline.bind(rec.cmd);
        self.pipeline.push_descriptors(rec.cmd, &bound.descriptors);
        self.pipeline.push_constants(rec.cmd, push);
        // SAFETY: inside the rendering begun above, with a complete pipeline bound; a layered
        // pipeline's instance i writes layer i, inside the rendering's layer count.
        unsafe {
            d.cmd_draw(rec.cmd.raw(), 3, bound.layers, 0, 0);
            d.cmd_end_rendering(rec.cmd.raw());
        }
    }
}

/// A dispatch of one thread per grid cell.
struct Compute {
    pipeline: Pipeline,
    workgroup: (u32, u32),
}

impl Compute {
    fn new(gpu: &Arc<Gpu>, desc: &ComputeDesc) -> Result<Compute> {
        Ok(Compute { pipeline: Pipeline::compute(gpu, desc)?, workgroup: desc.workgroup })
    }

    fn prepare(&self, rec: &mut Recorder, uses: &[Use], extent: vk::Extent2D) -> Bound {
        check(self.pipeline.shader, uses);
        let descriptors = rec.declare(ShaderStage::Compute, uses);
        Bound { descriptors, attachments: Vec::new(), extent, layers: 1, units: Units::Compute }
    }

    /// Threads over the bound extent x `depth`.
    fn dispatch(&self, rec: &Recorder, bound: &Bound, depth: u32, push: &[u8]) {
        self.pipeline.bind(rec.cmd);
        self.pipeline.push_descriptors(rec.cmd, &bound.descriptors);
        self.pipeline.push_constants(rec.cmd, push);
        let (wx, wy) = self.workgroup;
        self.pipeline.dispatch(rec.cmd, (bound.extent.width.div_ceil(wx), bound.extent.height.div_ceil(wy), depth));
    }
}

/// A full-screen pass of program `P`.
pub struct FullscreenPass<P: Program> {
    inner: Fullscreen,
    _program: PhantomData<P>,
}

impl<P: Program> FullscreenPass<P> {
    /// `desc.fragment` must be one of `P`'s shaders (its variant).
    pub fn new(gpu: &Arc<Gpu>, desc: &FullscreenDesc) -> Result<Self> {
        member::<P>(desc.fragment)?;
        Ok(FullscreenPass { inner: Fullscreen::new(gpu, desc)?, _program: PhantomData })
    }

    pub fn prepare<'a>(&self, rec: &mut Recorder, bindings: P::Bindings<'a>, outputs: &[Output<'a>]) -> Bound {
        self.inner.prepare(rec, &bindings.uses(), outputs)
    }

    pub fn draw(&self, rec: &Recorder, bound: &Bound, push: &[u8]) {
        self.inner.draw(rec, bound, push);
    }

    /// Declares, issues the barriers and draws.
    pub fn run<'a>(&self, rec: &mut Recorder, bindings: P::Bindings<'a>, outputs: &[Output<'a>], push: &[u8]) {
        let bound = self.prepare(rec, bindings, outputs);
        rec.flush();
        self.draw(rec, &bound, push);
    }
}

/// A compute pass of program `P`.
pub struct ComputePass<P: Program> {
    inner: Compute,
    _program: PhantomData<P>,
}

impl<P: Program> ComputePass<P> {
    /// `desc.shader` must be one of `P`'s shaders (its variant).
    pub fn new(gpu: &Arc<Gpu>, desc: &ComputeDesc) -> Result<Self> {
        member::<P>(desc.shader)?;
        Ok(ComputePass { inner: Compute::new(gpu, desc)?, _program: PhantomData })
    }

    /// Declares the pass over `extent` (barriers batched, not yet issued).
    pub fn prepare<'a>(&self, rec: &mut Recorder, bindings: P::Bindings<'a>, extent: vk::Extent2D) -> Bound {
        self.inner.prepare(rec, &bindings.uses(), extent)
    }

    /// One thread per texel of the prepared extent x `depth`.
    pub fn dispatch(&self, rec: &Recorder, bound: &Bound, depth: u32, push: &[u8]) {
        self.inner.dispatch(rec, bound, depth, push);
    }

    /// Declares, issues the barriers and dispatches one thread per texel of `extent` x `depth`.
    pub fn run<'a>(&self, rec: &mut Recorder, bindings: P::Bindings<'a>, (extent, depth): (vk::Extent2D, u32), push: &[u8]) {
        let bound = self.prepare(rec, bindings, extent);
        rec.flush();
        self.dispatch(rec, &bound, depth, push);
    }
}

/// How a twin pass is built: its output's format and what both forms share.
pub struct TwinDesc<'a> {
    /// The draw's full-screen vertex shader.
    pub vertex: &'static Shader,
    pub format: vk::Format,
    pub constants: super::pipeline::Constants<'a>,
    pub sampler: Option<&'a Arc<super::memory::Sampler>>,
    /// The compute form's workgroup; None where the device cannot run compute passes.
    pub workgroup: Option<(u32, u32)>,
}

/// A pass function of program `P` as a full-screen draw and as its compute twin, recorded
/// by whichever `Units` the caller names.
pub struct TwinPass<P: TwinProgram> {
    raster: Fullscreen,
    compute: Option<Compute>,
    _program: PhantomData<P>,
}

impl<P: TwinProgram> TwinPass<P> {
    pub fn new(gpu: &Arc<Gpu>, desc: &TwinDesc) -> Result<Self> {
        let raster = Fullscreen::new(
            gpu,
            &FullscreenDesc {
                vertex: desc.vertex,
                fragment: P::FRAGMENT,
                color_formats: &[desc.format],
                samples: vk::SampleCountFlags::TYPE_1,
                constants: desc.constants,
                sampler: desc.sampler,
                layered: false,
            },
        )?;
        let compute = desc
            .workgroup
            .map(|workgroup| {
                Compute::new(gpu, &ComputeDesc { shader: P::COMPUTE, workgroup, constants: desc.constants, sampler: desc.sampler })
            })
            .transpose()?;
        Ok(TwinPass { raster, compute, _program: PhantomData })
    }

    /// Declares the pass on `units`: the output is the draw's attachment, or the twin's
    /// storage image after the inputs.
    pub fn prepare<'a>(&self, rec: &mut Recorder, units: Units, inputs: P::Inputs<'a>, output: Output<'a>) -> Bound {
        let mut uses = inputs.uses();
        match (units, &self.compute) {
            (Units::Raster, _) => self.raster.prepare(rec, &uses, &[output]),
            (Units::Compute, Some(compute)) => {
                uses.push(output.into());
                compute.prepare(rec, &uses, output.part.extent(output.image))
            }
            (Units::Compute, None) => unreachable!("the renderer refuses compute units on a device without them"),
        }
    }

    pub fn record(&self, rec: &Recorder, bound: &Bound, push: &[u8]) {
        match (bound.units, &self.compute) {
            (Units::Compute, Some(compute)) => compute.dispatch(rec, bound, 1, push),
            _ => self.raster.draw(rec, bound, push),
        }
    }

    /// Declares, issues the barriers and records.
    pub fn run<'a>(&self, rec: &mut Recorder, units: Units, inputs: P::Inputs<'a>, output: Output<'a>, push: &[u8]) {
        let bound = self.prepare(rec, units, inputs, output);
        rec.flush();
        self.record(rec, &bound, push);
    }
}

/// Indexed triangles of one vertex buffer into a depth attachment and, where the pass has
/// a fragment shader, a colour attachment, both cleared first: a scene's depth pre-pass.
pub struct ScenePass {
    pipeline: Pipeline,
    /// The faces it culls unless a batch says otherwise per draw key.
    cull: vk::CullModeFlags,
}

/// The geometry a scene pass draws: 32-bit indices, and (first index, index count, which
/// push constants) per draw, every range inside the index buffer.
#[derive(Clone, Copy)]
pub struct Geometry<'a> {
    pub vertices: &'a super::Buffer,
    pub indices: &'a super::Buffer,
    pub draws: &'a [(u32, u32, usize)],
}

/// More draws inside a scene pass's rendering, by a pipeline of their own (over the same
/// attachments): the alpha-masked draws after the opaque ones.
pub struct Batch<'a> {
    pub pass: &'a ScenePass,
    pub geometry: Geometry<'a>,
    /// Per draw key, its push constants, its bindings (none where the pipeline binds
    /// nothing) and the faces it culls (none given: the pass's own).
    pub pushes: &'a [&'a [u8]],
    pub descriptors: &'a [Vec<Descriptor>],
    pub culls: &'a [vk::CullModeFlags],
}

/// A colour target of a scene pass and the value it is cleared to.
pub struct SceneColor<'a> {
    pub image: &'a super::Image,
    pub clear: [f32; 4],
}

impl ScenePass {
    pub fn new(gpu: &Arc<Gpu>, desc: &SceneDesc) -> Result<Self> {
        Ok(ScenePass { pipeline: Pipeline::scene(gpu, desc)?, cull: desc.cull })
    }

    /// Clears `depth` to `clear` (and `color` to its value) and draws `geometry`, each draw
    /// with the push constants it names in `pushes`, then each of `then`.
    pub fn record(
        &self,
        rec: &mut Recorder,
        (depth, clear): (&super::Image, f32),
        color: Option<SceneColor>,
        (geometry, pushes, culls): (&Geometry, &[&[u8]], &[vk::CullModeFlags]),
        then: &[Batch],
    ) {
        rec.transition(depth, &depth.whole(), super::sync::State::DepthAttachment, Contents::Discard);
        let depth_attachment = vk::RenderingAttachmentInfo::default()
            .image_view(depth.view)
            .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: clear, stencil: 0 } });
        let colors: Vec<SceneColor> = color.into_iter().collect();
        let first = Batch { pass: self, geometry: *geometry, pushes, descriptors: &[], culls };
        let batches: Vec<&Batch> = std::iter::once(&first).chain(then).collect();
        Self::draw(rec, (depth, depth_attachment), &colors, &batches);
    }

    /// Draws `geometry` over the depth `depth` holds (tested, as the pipeline says), into
    /// `colors` (cleared first); the key of each draw names its push constants in `pushes`
    /// and its bindings in `descriptors`.
    pub fn record_over(
        &self,
        rec: &mut Recorder,
        depth: &super::Image,
        colors: &[SceneColor],
        geometry: &Geometry,
        (pushes, descriptors): (&[&[u8]], &[Vec<Descriptor>]),
    ) {
        rec.transition(depth, &depth.whole(), super::sync::State::DepthAttachment, Contents::Keep);
        let depth_attachment = vk::RenderingAttachmentInfo::default()
            .image_view(depth.view)
            .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::LOAD)
            .store_op(vk::AttachmentStoreOp::STORE);
        let batch = Batch { pass: self, geometry: *geometry, pushes, descriptors, culls: &[] };
        Self::draw(rec, (depth, depth_attachment), colors, &[&batch]);
    }

    /// The rendering itself, `batches` one after the other; the depth is in its transition
    /// (batched), the colours not yet.
    fn draw(
        rec: &mut Recorder,
        (depth, depth_attachment): (&super::Image, vk::RenderingAttachmentInfo),
        colors: &[SceneColor],
        batches: &[&Batch],
    ) {
        for c in colors {
            rec.transition(c.image, &c.image.whole(), super::sync::State::ColorAttachment, Contents::Discard);
        }
        rec.flush();
        let color_attachments: Vec<_> = colors
            .iter()
            .map(|c| {
                vk::RenderingAttachmentInfo::default()
                    .image_view(c.image.view)
                    .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
                    .load_op(vk::AttachmentLoadOp::CLEAR)
                    .store_op(vk::AttachmentStoreOp::STORE)
                    .clear_value(vk::ClearValue { color: vk::ClearColorValue { float32: c.clear } })
            })
            .collect();
        let extent = depth.extent();
        let info = vk::RenderingInfo::default()
            .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
            .layer_count(1)
            .color_attachments(&color_attachments)
            .depth_attachment(&depth_attachment);
        let d = &rec.gpu.device;
        // SAFETY: cmd is recording; the attachments are in their attachment layouts (above).
        unsafe { d.cmd_begin_rendering(rec.cmd.raw(), &info) };
        set_viewport(d, rec.cmd, extent);
        for batch in batches {
            let (pipeline, geometry) = (&batch.pass.pipeline, &batch.geometry);
            pipeline.bind(rec.cmd);
            // SAFETY: inside the rendering begun above; the buffers are live.
            unsafe {
                d.cmd_bind_vertex_buffers(rec.cmd.raw(), 0, &[geometry.vertices.raw], &[0]);
                d.cmd_bind_index_buffer(rec.cmd.raw(), geometry.indices.raw, 0, vk::IndexType::UINT32);
            }
            let mut pushed = None;
            for &(first, count, key) in geometry.draws {
                if pushed != Some(key) {
                    pipeline.push_constants(rec.cmd, batch.pushes[key]);
                    if let Some(bound) = batch.descriptors.get(key) {
                        pipeline.push_descriptors(rec.cmd, bound);
                    }
                    let cull = batch.culls.get(key).copied().unwrap_or(batch.pass.cull);
                    // SAFETY: inside the rendering begun above; every scene pipeline's cull
                    // mode is dynamic state.
                    unsafe { d.cmd_set_cull_mode(rec.cmd.raw(), cull) };
                    pushed = Some(key);
                }
                // SAFETY: inside the rendering begun above; by `Geometry`'s contract every
                // draw range lies inside the index buffer.
                unsafe { d.cmd_draw_indexed(rec.cmd.raw(), count, 1, first, 0, 0) };
            }
        }
        // SAFETY: the rendering begun above.
        unsafe { d.cmd_end_rendering(rec.cmd.raw()) };
    }
}

pub fn set_viewport(device: &ash::Device, cmd: Recording<'_>, extent: vk::Extent2D) {
    let viewport =
        vk::Viewport { x: 0.0, y: 0.0, width: extent.width as f32, height: extent.height as f32, min_depth: 0.0, max_depth: 1.0 };
    let scissor = vk::Rect2D { offset: vk::Offset2D::default(), extent };
    // SAFETY: cmd is recording and the pipeline declares both states dynamic.
    unsafe {
        device.cmd_set_viewport(cmd.raw(), 0, &[viewport]);
        device.cmd_set_scissor(cmd.raw(), 0, &[scissor]);
    }
}
