//! The AO stage, the engine of this crate: everything after a depth pre-pass, from the
//! hardware depth (and, where given, the scene's normals) to the AO, resolved over the MSAA
//! samples, in an output image. `record` is the one place that lists its passes;
//! `record_ao` the one place that picks, for a mode and a backend, which passes run, in
//! which shape and on which units. No pass decides that for itself. The project's renderer
//! (`crate::renderer`) and the library API (`crate::api`) both hold one.

use std::cell::Cell;
use std::sync::Arc;

use ash::vk;

use super::backend::{Backend, Schedule};
use super::config::{AoDesc, AoFrame, Look, Motion, MsaaAo, Normals, ShaderVariant, Show};
use super::device;
use super::estimator::Estimator;
use super::interface::{PassConstants, FLAG_AO_SAMPLE0, FLAG_LAYER_SHIFT};
use super::interleave::{Interleave, JITTER_SEQUENCE, JITTER_SIZE};
use super::jitter::{Jitter, JitterTable};
use super::mode::{Layout, Mode, Taps};
use super::passes::ao_full::{AoFullPass, FullResInputs};
use super::passes::ao_layers::{AoLayersPass, LayerInputs};
use super::passes::blur::{Axis, BlurInput, BlurPass};
use super::passes::downsample::DownsamplePass;
use super::passes::history::{HistoryInputs, HistoryParts, HistoryPass};
use super::history::{History, HistoryFrame};
use super::passes::indirect_full::IndirectFullPass;
use super::passes::indirect_layers::IndirectLayersPass;
use super::passes::indirect_reinterleave::IndirectReinterleavePass;
use super::passes::normals::NormalsInputs;
use super::passes::radiance_deinterleave::RadianceDeinterleavePass;
use super::passes::{composite, deinterleave, linearize, normals, normals_deinterleave, reinterleave, reinterleave_blur, Builder};
use super::targets::{self, HistoryTargets, LayerTargets, Targets, Uses, JITTER_FORMAT, MIP_LEVELS};
use crate::error::{Error, Result};
use crate::vk::commands::CommandPool;
use crate::vk::memory::Sampler;
use crate::vk::pass::Units;
use crate::vk::record::Recorder;
use crate::vk::shader::{Output, Read};
use crate::vk::sync::{State, Tracked as _};
#[cfg(feature = "app")]
use crate::vk::readback;
use crate::vk::{upload, Gpu, Image, ImageDesc};

/// What a frame of the AO stage reads: the depth (`samples` samples, in `depth`'s format),
/// where the stage was made for one (`AoDesc::far_side`) the far side's depth (as the
/// depth), with given normals, the normals (as many samples, RGBA8 n * 0.5 + 0.5 in the AO
/// passes' view space), with given motion vectors, those (one sample), and where the frame
/// gathers one bounce (`AoDesc::indirect`), the radiance it bounces (rgb, one sample).
#[derive(Clone, Copy)]
pub struct StageInputs<'a> {
    pub depth: &'a Image,
    pub far_depth: Option<&'a Image>,
    pub normals: Option<&'a Image>,
    pub velocity: Option<&'a Image>,
    pub radiance: Option<&'a Image>,
}

/// The timer scope of a mode's AO passes (the "AO stage" of the benchmark).
pub fn ao_stage_scope(mode: Mode) -> String {
    match mode.interleave() {
        None => "ao full-res".into(),
        Some(il) => format!("ao {} layers", il.layers()),
    }
}

/// `ShaderVariant::PASS_WORKGROUPS`'s shapes: normals + deinterleave, the batched layer
/// passes (docs/benchmarks.md, measured on an H100).
const PASS_WORKGROUPS: ((u32, u32), (u32, u32)) = ((8, 8), (32, 8));

/// The timer scope of the linear depth (the first pass of the stage).
pub const LINEAR_DEPTH_SCOPE: &str = "linear depth";
/// The timer scope of the far side's linear depth (`AoDesc::far_side`).
pub const LINEAR_FAR_SIDE_SCOPE: &str = "linear far side";
/// The timer scope of the far side's deinterleave.
pub const DEINTERLEAVE_FAR_SIDE_SCOPE: &str = "deinterleave far side";

/// The passes over one interleave factor's layers.
struct LayeredPasses {
    interleave: Interleave,
    deinterleave: deinterleave::DeinterleavePass,
    normals_deinterleave: normals_deinterleave::NormalsDeinterleavePass,
    /// One per estimator.
    ao_layers: Vec<AoLayersPass>,
    reinterleave: reinterleave::ReinterleavePass,
    reinterleave_blur: reinterleave_blur::ReinterleaveBlurPass,
    /// Where the stage gathers one bounce (`AoDesc::indirect`).
    indirect: Option<LayeredIndirect>,
}

/// The one-bounce gather over one interleave factor's layers: the radiance deinterleaved,
/// the bitmask's layer passes writing AO and indirect light, the indirect re-interleaved.
struct LayeredIndirect {
    deinterleave: RadianceDeinterleavePass,
    layers: IndirectLayersPass,
    reinterleave: IndirectReinterleavePass,
}

impl LayeredPasses {
    fn ao_layers(&self, estimator: Estimator) -> Result<&AoLayersPass> {
        self.ao_layers
            .iter()
            .find(|p| p.estimator == estimator)
            .ok_or_else(|| Error::Internal(format!("no {} layer passes were built for {}", estimator.name(), self.interleave)))
    }

    fn indirect(&self) -> Result<&LayeredIndirect> {
        self.indirect.as_ref().ok_or_else(|| Error::Internal(format!("no one-bounce passes were built for {}", self.interleave)))
    }
}

/// Every pass a stage for one description can record, in the modes, on the backends and
/// with the estimators it allows: all its pipelines, and nothing else (no image, no memory).
pub struct Passes {
    linearize: linearize::LinearizePass,
    normals: normals::NormalsPass,
    /// Where a mode's taps read a half-resolution depth or a mip chain.
    downsample: Option<DownsamplePass>,
    /// One per full-resolution layout a mode uses and estimator.
    full_res: Vec<AoFullPass>,
    blur: BlurPass,
    /// Where the stage keeps a history.
    history: Option<HistoryPass>,
    composite: composite::CompositePass,
    layered: Vec<LayeredPasses>,
    /// The one-bounce gather of each full-resolution layout a mode uses, where the stage
    /// gathers one (`AoDesc::indirect`).
    indirect_full: Vec<IndirectFullPass>,
}

/// Which linear depth of the frame: the depth's, or the far side's.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Linear {
    Depth,
    FarSide,
}

/// The images one frame's passes use beside the stage's targets.
#[derive(Clone, Copy)]
struct FrameImages<'a> {
    /// The normals the AO passes read (the stage's own target, or given ones).
    normals: &'a Image,
    /// Given multisampled normals, of which the normals pass copies one sample a time.
    gbuffer: Option<&'a Image>,
    /// Given motion vectors, which the history reprojects by.
    velocity: Option<&'a Image>,
    /// The radiance this frame's mode gathers one bounce of (none for a compared mode).
    radiance: Option<&'a Image>,
}

/// Owns the passes and targets for one size. Fields drop in declaration order: everything
/// that uses the device goes before the `Gpu` reference.
pub struct AoStage {
    desc: AoDesc,
    passes: Passes,
    /// The randomized jitter table, drawn once, and as a texture.
    jitter: JitterTable,
    jitter_texture: Image,
    /// Where the stage keeps a history (`AoDesc::history`): its images, state and data.
    history: Option<History>,
    /// Frames recorded so far: the index of a frame that names none (`Temporal::index`).
    recorded: Cell<u64>,
    /// Whether frames may compute a second mode for comparison (the program's views).
    compare: bool,
    targets: Targets,
    pub gpu: Arc<Gpu>,
}

impl Passes {
    /// The passes of a stage for `desc`: those of its modes, estimators and backends.
    pub fn new(gpu: &Arc<Gpu>, desc: &AoDesc) -> Result<Passes> {
        let compute = targets::storage(gpu, Uses { desc, compare: false });
        let sampler = Arc::new(Sampler::nearest(gpu)?);
        let b = Builder { gpu, sampler: &sampler, workgroup: compute.then_some(desc.workgroup) };
        // The per-pass shapes, where the variant asks for them.
        let per_pass = |shape| Builder { workgroup: compute.then_some(shape), ..b };
        let pass_workgroups = desc.variant.contains(ShaderVariant::PASS_WORKGROUPS);
        let deinterleaving = if pass_workgroups { per_pass(PASS_WORKGROUPS.0) } else { per_pass(desc.workgroup) };
        let layers = if pass_workgroups { per_pass(PASS_WORKGROUPS.1) } else { per_pass(desc.workgroup) };
        let layered = targets::interleaves(desc)
            .into_iter()
            .map(|il| {
                Ok(LayeredPasses {
                    interleave: il,
                    deinterleave: deinterleave::DeinterleavePass::new(&b, il)?,
                    normals_deinterleave: normals_deinterleave::NormalsDeinterleavePass::new(&deinterleaving, il, desc.normals)?,
                    ao_layers: desc.estimators.iter().map(|e| AoLayersPass::new(&layers, il, e, (desc.variant, desc.far_side))).collect::<Result<_>>()?,
                    reinterleave: reinterleave::ReinterleavePass::new(&b, il)?,
                    reinterleave_blur: reinterleave_blur::ReinterleaveBlurPass::new(&b, il)?,
                    indirect: desc
                        .indirect
                        .then(|| {
                            Ok::<_, Error>(LayeredIndirect {
                                deinterleave: RadianceDeinterleavePass::new(&b, il)?,
                                layers: IndirectLayersPass::new(&b, il, (desc.variant, desc.far_side))?,
                                reinterleave: IndirectReinterleavePass::new(&b, il)?,
                            })
                        })
                        .transpose()?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let mut full_res_layouts: Vec<Layout> = Vec::new();
        for layout in desc.modes.iter().map(Mode::layout) {
            if matches!(layout, Layout::FullRes { .. }) && !full_res_layouts.contains(&layout) {
                full_res_layouts.push(layout);
            }
        }
        let indirect_full = if desc.indirect {
            full_res_layouts.iter().map(|&l| IndirectFullPass::new(&b, l, (desc.normals, desc.far_side))).collect::<Result<_>>()?
        } else {
            Vec::new()
        };
        Ok(Passes {
            indirect_full,
            linearize: linearize::LinearizePass::new(&b, desc.samples)?,
            normals: normals::NormalsPass::new(&b, desc.normals, desc.samples)?,
            downsample: desc.modes.iter().any(|m| matches!(m.taps(), Some(Taps::HalfRes | Taps::MipChain))).then(|| DownsamplePass::new(&b)).transpose()?,
            full_res: full_res_layouts
                .into_iter()
                .flat_map(|l| desc.estimators.iter().map(move |e| (l, e)))
                .map(|shape| AoFullPass::new(&b, shape, (desc.normals, desc.far_side)))
                .collect::<Result<_>>()?,
            blur: BlurPass::new(&b, desc.history)?,
            history: desc.history.then(|| HistoryPass::new(&b, desc.output_format)).transpose()?,
            composite: composite::CompositePass::new(&b, desc.output_format)?,
            layered,
        })
    }
}

impl Passes {
    fn downsample(&self) -> &DownsamplePass {
        match &self.downsample {
            Some(pass) => pass,
            None => unreachable!("a frame of a mode whose taps are downsampled is refused on a stage without one (AoStage::check_frame)"),
        }
    }

    fn history(&self) -> &HistoryPass {
        match &self.history {
            Some(pass) => pass,
            None => unreachable!("a frame that keeps the history is refused on a stage without one (AoStage::check_frame)"),
        }
    }
}

impl AoStage {
    /// The stage `desc` describes (`compare`: its frames may compute a second mode beside
    /// theirs, the program's views); `pool` uploads the jitter table and clears the history
    /// (one submission each, waited for). Refused before anything is made: what the device
    /// cannot run, and images that could not fit its memory.
    pub fn new(gpu: &Arc<Gpu>, pool: &CommandPool, desc: &AoDesc, compare: bool) -> Result<AoStage> {
        Self::check_device(gpu, desc)?;
        let (targets, history_plan) = Self::make_targets(gpu, Uses { desc, compare })?;
        let jitter = JitterTable::randomized();
        // The temporal sequence's tables one under the other.
        let height = JITTER_SIZE * JITTER_SEQUENCE;
        let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
        let jitter_texture = Image::new(gpu, ImageDesc::new("jitter", JITTER_FORMAT, JITTER_SIZE, height, usage))?;
        let tables: Vec<Jitter> = jitter.sequence().iter().flat_map(|t| t.0).collect();
        // Read by the full-res pass and by the layer passes, on either units.
        upload::image(gpu, pool, &jitter_texture, bytemuck::cast_slice(&tables), State::ShaderSampled)?;
        let passes = Passes::new(gpu, desc)?;
        let history = history_plan.map(|plan| History::new(gpu, pool, plan)).transpose()?;
        Ok(AoStage { desc: *desc, passes, jitter, jitter_texture, history, recorded: Cell::new(0), compare, targets, gpu: gpu.clone() })
    }

    /// Refuses what `desc` asks and the device cannot run: a workgroup shape (where it runs
    /// compute passes), a sample count, the normals', output's and depth's formats.
    pub fn check_device(gpu: &Gpu, desc: &AoDesc) -> Result<()> {
        check_allowed(desc)?;
        if targets::storage(gpu, Uses { desc, compare: false }) {
            device::check_workgroup(gpu, desc.workgroup)?;
            if desc.variant.contains(ShaderVariant::PASS_WORKGROUPS) {
                device::check_workgroup(gpu, PASS_WORKGROUPS.0)?;
                device::check_workgroup(gpu, PASS_WORKGROUPS.1)?;
            }
        }
        device::check_samples(gpu, desc.samples, desc.normals)?;
        device::check_normals(gpu, desc.normals, desc.normals_format)?;
        device::check_velocity(gpu, desc)?;
        device::check_output(gpu, desc.output_format)?;
        device::check_depth(gpu, desc.depth)
    }

    /// Bytes of every image a stage for `uses` would make on `gpu`, the history's among
    /// them.
    pub fn memory_estimate(gpu: &Gpu, uses: Uses) -> u64 {
        let storage = targets::storage(gpu, uses);
        Targets::plan(uses, storage).memory_estimate() + HistoryTargets::for_desc(uses.desc, storage).map_or(0, |h| h.bytes())
    }

    /// The targets for `uses`, refused up front where they and the history's pair (planned
    /// here, made by `History`) could not fit the device's memory.
    fn make_targets(gpu: &Arc<Gpu>, uses: Uses) -> Result<(Targets, Option<HistoryTargets<ImageDesc>>)> {
        let history = HistoryTargets::for_desc(uses.desc, targets::storage(gpu, uses));
        let targets = Targets::new(gpu, uses, history.as_ref().map_or(0, HistoryTargets::bytes))?;
        Ok((targets, history))
    }

    /// Every image the stage made, with the bytes bound to it: the targets, the jitter
    /// sequence's tables, then the history's pair.
    pub fn images(&self) -> impl Iterator<Item = &Image> {
        self.targets.iter().chain(std::iter::once(&self.jitter_texture)).chain(self.history.iter().flat_map(History::images))
    }

    /// What the stage was made for (and resized to).
    pub fn desc(&self) -> &AoDesc {
        &self.desc
    }

    /// MSAA samples per pixel.
    pub fn samples(&self) -> u32 {
        self.desc.samples
    }

    /// Samples that get their own AO pipeline under `msaa_ao`.
    pub fn ao_samples(&self, msaa_ao: MsaaAo) -> u32 {
        self.desc.ao_samples(msaa_ao)
    }

    /// The stage's images.
    pub fn targets(&self) -> &Targets {
        &self.targets
    }

    /// The history image the last frame that kept the history wrote (what the next reads).
    pub fn history_written(&self) -> Option<&Image> {
        self.history.as_ref()?.written()
    }

    /// The index `frame` samples with: its own, or the count of frames recorded before it.
    fn frame_index(&self, frame: &AoFrame) -> u64 {
        frame.temporal.index.unwrap_or(self.recorded.get())
    }

    pub fn width(&self) -> u32 {
        self.targets.width
    }

    pub fn height(&self) -> u32 {
        self.targets.height
    }

    /// The constants every pass of `frame` is given, seen as `look` says (what the CPU
    /// reference, `ssao::reference`, takes to check a frame).
    pub fn constants(&self, frame: &AoFrame, look: &Look) -> PassConstants {
        let mut c = PassConstants::new(&frame.params, (&frame.projection, &self.desc.depth), self.width(), self.height());
        // The mip chain's levels, whether or not this stage made it (the shaders read it
        // only in the mip mode).
        c.set_max_mip_level(ImageDesc::levels_for((self.width(), self.height()), MIP_LEVELS) as i32 - 1);
        c.set_samples(self.desc.samples);
        if let Some(split) = look.shown_split() {
            c.split_x = split.divider.min(self.width() - 1) as i32;
            c.lens = split.lens.map_or([-1, -1], |(x, y)| [x.min(self.width() - 1) as i32, y.min(self.height() - 1) as i32]);
        }
        if frame.msaa_ao == MsaaAo::Sample0 {
            c.flags |= FLAG_AO_SAMPLE0;
        }
        if frame.params.randomize {
            c.jitter_frame = (self.frame_index(frame) % u64::from(frame.params.jitter_frames.max(1))) as i32;
        }
        // A moving camera carries each surface across the layers by itself; the shift then
        // only adds a pattern that changes from frame to frame (measured: docs/quality.md).
        if frame.temporal.motion != Motion::Still {
            c.flags &= !FLAG_LAYER_SHIFT;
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
            Some(missing) => Err(Error::unsupported(&self.gpu.choice.name, [format!("{missing} (for the {} backend)", backend.name())])),
            None => Ok(()),
        }
    }

    /// Refuses a frame that gives radiance (`gathers`) where it cannot gather one bounce: a
    /// stage made without `AoDesc::indirect`, an estimator but the bitmask, a backend but
    /// raster. (A frame that gives none gathers nothing.)
    pub fn check_indirect(&self, frame: &AoFrame, gathers: bool) -> Result<()> {
        let refused = |field: &'static str, value: &str, why: &str| Err(Error::InvalidParameter { field, value: value.into(), why: why.into() });
        match (gathers, self.desc.indirect) {
            (false, _) => Ok(()),
            (true, _) if self.gathers(frame) => Ok(()),
            (true, false) => refused("AoInputs::radiance", "given", "needs a context made to gather one bounce (AoDesc::indirect)"),
            (true, true) if frame.params.estimator != Estimator::Bitmask => refused(
                "AoParams::estimator",
                frame.params.estimator.name(),
                "gathers no indirect light: the bitmask does (give no radiance with the others)",
            ),
            (true, true) => refused("AoFrame::backend", frame.backend.name(), "gathers no indirect light: the raster backend does"),
        }
    }

    /// Whether `frame`, given radiance, gathers one bounce on this stage (else
    /// `check_indirect` says why not).
    pub fn gathers(&self, frame: &AoFrame) -> bool {
        self.desc.indirect && frame.params.estimator == Estimator::Bitmask && frame.backend == Backend::Raster
    }

    /// The stage's one-bounce light (incident radiance, RGBA16F), written by the latest
    /// frame that gave radiance, where the stage gathers one (`AoDesc::indirect`).
    pub fn indirect(&self) -> Option<&Image> {
        self.targets.full.indirect.as_ref()
    }

    /// Refuses a frame this stage cannot compute, before anything is recorded: one of a
    /// mode, estimator or backend it was not made for among them.
    pub fn check_frame(&self, frame: &AoFrame) -> Result<()> {
        let d = &self.desc;
        let not_made_for = |field: &'static str, value: &str, set: &str, list: String| Error::InvalidParameter {
            field,
            value: value.to_string(),
            why: format!("is not among what the context was made for ({set}: {list}): add it there"),
        };
        if !d.modes.contains(frame.mode) {
            return Err(not_made_for("AoFrame::mode", frame.mode.name(), "AoDesc::modes", d.modes.to_string()));
        }
        if !d.estimators.contains(frame.params.estimator) {
            return Err(not_made_for("AoParams::estimator", frame.params.estimator.name(), "AoDesc::estimators", d.estimators.to_string()));
        }
        if !d.backends.contains(frame.backend) {
            return Err(not_made_for("AoFrame::backend", frame.backend.name(), "AoDesc::backends", d.backends.to_string()));
        }
        self.check_backend(frame.backend)?;
        frame.params.validate()?;
        frame.temporal.validate()?;
        if frame.params.history && self.history.is_none() {
            return Err(Error::InvalidParameter {
                field: "AoParams::history",
                value: "on".into(),
                why: "needs a stage that keeps a history (AoDesc::history)".into(),
            });
        }
        if frame.params.history && self.ao_samples(frame.msaa_ao) > 1 {
            return Err(Error::InvalidParameter {
                field: "AoFrame::msaa_ao",
                value: frame.msaa_ao.name().into(),
                why: "keeps no history (each sample's AO would need its own): use sample0 with the history".into(),
            });
        }
        frame.projection.validate().map_err(|why| Error::InvalidParameter {
            field: "AoFrame::projection",
            value: format!("{:?}", frame.projection),
            why: format!("is impossible: {why}"),
        })
    }

    /// Every target in [`State::Unknown`], the history's pair at rest after anything: the
    /// next frame's first barriers then wait for every command before them on the queue,
    /// whichever frame those came from, and keep what the history holds.
    pub fn forget_states(&self) {
        for image in self.targets.iter() {
            image.states().reset(State::Unknown);
        }
        if let Some(h) = &self.history {
            h.forget_states();
        }
    }

    /// New targets for another size, and a history with nothing to read, unsettled (frames
    /// clear it until `settle_history`, or `clear_history` clears it now); where either
    /// cannot be made, the stage stays as it was. It submits nothing. The caller makes sure
    /// no recorded frame that uses the old ones is still pending.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        let desc = AoDesc { width, height, ..self.desc };
        let (targets, history_plan) = Self::make_targets(&self.gpu, Uses { desc: &desc, compare: self.compare })?;
        let history_images = history_plan.map(|plan| plan.make(&self.gpu)).transpose()?;
        if let (Some(h), Some(images)) = (&mut self.history, history_images) {
            h.replace_images(images);
        }
        self.targets = targets;
        self.desc = desc;
        Ok(())
    }

    /// A frame recorded since the latest resize has finished: the history's images are at
    /// rest from now on.
    pub fn settle_history(&self) {
        if let Some(h) = &self.history {
            h.settle();
        }
    }

    /// The history cleared and at rest now (one submission through `pool`, waited for).
    pub fn clear_history(&self, pool: &CommandPool) -> Result<()> {
        self.history.as_ref().map_or(Ok(()), |h| h.clear(pool))
    }

    /// Records one frame into `rec`: from `inputs` to `output` (the targets' size, the
    /// format the stage was made for), left a colour attachment or storage image.
    /// `look` says what the last pass writes: the AO, or what the project's tools show.
    pub fn record(&self, rec: &mut Recorder, inputs: StageInputs, output: &Image, frame: &AoFrame, look: &Look) -> Result<()> {
        if look.compares() && !(self.compare && self.desc.modes.contains(look.against)) {
            return Err(Error::InvalidParameter {
                field: "Look::against",
                value: look.against.name().into(),
                why: format!("is not a mode this stage compares with (it was made for {})", self.desc.modes),
            });
        }
        self.check_indirect(frame, inputs.radiance.is_some())?;
        if inputs.far_depth.is_some() != self.desc.far_side {
            return Err(Error::InvalidParameter {
                field: "AoInputs::far_depth",
                value: if inputs.far_depth.is_some() { "given" } else { "none" }.into(),
                why: "is given exactly when the stage was made for a far side (AoDesc::far_side)".into(),
            });
        }
        let t = &self.targets;
        let c = self.constants(frame, look);
        let units = frame.backend.units();
        if let Some(h) = &self.history {
            h.prepare(rec);
        }
        // The history this frame keeps (its data written before any pass reads it).
        let keep = match &self.history {
            Some(h) if frame.params.history && !matches!(look.show, Show::Depth | Show::Normals) => {
                Some(h.begin(rec, &frame.params, &frame.temporal, inputs.velocity.is_some()))
            }
            _ => None,
        };
        if look.poison {
            self.poison(rec, keep.map(|k| k.next));
        }
        let p = &self.passes;
        // With one sample, given normals are read where they are; with MSAA, a pass copies
        // each sample's into the stage's own image.
        let images = match (inputs.normals, self.samples()) {
            (Some(given), 1) => FrameImages { normals: given, gbuffer: None, velocity: inputs.velocity, radiance: inputs.radiance },
            // Not made where no pass writes them (full-resolution passes and the fused
            // deinterleaved schedule reconstruct their own, reading none): the linear depth
            // stands in, unread.
            (given, _) => {
                let normals = t.full.normals.as_ref().unwrap_or(t.full.view_z());
                FrameImages { normals, gbuffer: given, velocity: inputs.velocity, radiance: inputs.radiance }
            }
        };
        // The frame, pass by pass; with MSAA, everything runs once per sample (each
        // sample's linear depth, normals and AO into its own layer), and the composite
        // resolves.
        rec.scope(LINEAR_DEPTH_SCOPE, |rec| {
            for s in 0..self.samples() {
                p.linearize.record(rec, units, inputs.depth, t.full.view_z().output_layer(s), &c.for_sample(s));
            }
        });
        if let Some(far) = inputs.far_depth {
            rec.scope(LINEAR_FAR_SIDE_SCOPE, |rec| {
                for s in 0..self.samples() {
                    p.linearize.record(rec, units, far, t.full.far_z().output_layer(s), &c.for_sample(s));
                }
            });
        }
        let compares = look.compares();
        // The depth and normals views need no AO.
        let ao_samples = match look.show {
            Show::Depth => 0,
            Show::Normals => {
                self.record_normals(rec, units, images, &c);
                0
            }
            _ => self.ao_samples(frame.msaa_ao),
        };
        for s in 0..ao_samples {
            let c = c.for_sample(s);
            if compares {
                // Each mode's share of the frame, timed apart.
                for (k, mode) in [frame.mode, look.against].into_iter().enumerate() {
                    // The history and the bounce are the frame's mode's.
                    let keep = keep.filter(|_| k == 0);
                    let images = FrameImages { radiance: images.radiance.filter(|_| k == 0), ..images };
                    rec.scope(mode.name(), |rec| self.record_ao(rec, mode, (frame, images, keep), t.result(k).output_layer(s), &c))?;
                }
            } else {
                self.record_ao(rec, frame.mode, (frame, images, keep), t.full.ao().output_layer(s), &c)?;
            }
        }
        let compared = compares.then(|| t.full.compared_ao().sampled());
        // A swapchain image is no storage image: into one, the last pass draws.
        let composite_units = if output.desc.usage.contains(vk::ImageUsageFlags::STORAGE) { units } else { Units::Raster };
        // What the normals view shows; elsewhere unread, so bound to an image every frame
        // writes (the normals are not written in every mode).
        let shown = match look.show {
            Show::Normals => images.normals.sampled(),
            _ => t.full.view_z().sampled_layer(0),
        };
        let composite_inputs = (t.full.ao().sampled(), compared, t.full.view_z().sampled(), shown);
        match (look.show, keep) {
            (Show::History, Some(keep)) => {
                rec.scope("history view", |rec| p.history().record_view(rec, composite_units, keep.next.sampled(), output.output(), &c))
            }
            _ => rec.scope("composite", |rec| p.composite.record(rec, composite_units, composite_inputs, output.output(), look.show, &c)),
        }
        if let Some(h) = &self.history {
            h.end(rec, keep.is_some());
        }
        self.recorded.set(self.recorded.get() + 1);
        Ok(())
    }

    /// The full-resolution normals of sample `c.sample_index` into `targets.full.normals()`,
    /// where a pass writes them.
    fn record_normals(&self, rec: &mut Recorder, units: Units, images: FrameImages, c: &PassConstants) {
        let (t, normals) = (&self.targets, &self.passes.normals);
        let inputs = NormalsInputs { view_z: t.full.view_z().sampled_layer(c.sample_index as u32), gbuffer: images.gbuffer };
        // Not made where no frame the stage allows reads them (a look at the normals of a
        // full-resolution mode then shows the stand-in).
        if let (Some(scope), Some(out)) = (normals.scope(), t.full.normals.as_ref()) {
            rec.scope(scope, |rec| normals.record(rec, units, inputs, out, c));
        }
    }

    /// The AO stage of `mode` (with the frame's backend and parameters) for sample
    /// `c.sample_index`, from its linear depth to blurred AO in `out`.
    fn record_ao(
        &self,
        rec: &mut Recorder,
        mode: Mode,
        (frame, images, keep): (&AoFrame, FrameImages, Option<HistoryFrame>),
        out: Output,
        c: &PassConstants,
    ) -> Result<()> {
        let (t, p) = (&self.targets, &self.passes);
        let backend = frame.backend;
        let units = backend.units();
        // With a history, the AO goes into `out` unblurred, and the blur follows the
        // history pass (below).
        let (blur, estimator) = (frame.params.blur && keep.is_none(), frame.params.estimator);
        let stage = ao_stage_scope(mode);
        let view_z = t.full.view_z().sampled_layer(c.sample_index as u32);
        let far_side = self.desc.far_side;
        // Where the stage has no far side, its bindings read the depth, unread.
        let far_z = if far_side { t.full.far_z().sampled_layer(c.sample_index as u32) } else { view_z };
        let gbuffer = self.desc.normals == Normals::Gbuffer;
        match (mode.layout(), backend.schedule()) {
            (layout @ Layout::FullRes { taps, .. }, schedule) => {
                if gbuffer {
                    self.record_normals(rec, units, images, c);
                }
                // The far side reduced as the depth is: the taps read both at one texel.
                let far_z = if far_side { self.record_taps(rec, units, taps, Linear::FarSide, c) } else { view_z };
                let taps = self.record_taps(rec, units, taps, Linear::Depth, c);
                let inputs = FullResInputs { view_z, jitter: &self.jitter_texture, taps, far_z, normals: images.normals.sampled() };
                let fused = schedule == Schedule::FusedCompute;
                let unblurred = if blur && fused { t.full.ao_tmp().output() } else { out };
                match images.radiance {
                    Some(radiance) => {
                        let pass = self.indirect_full(layout)?;
                        let outputs = [unblurred, t.full.indirect().output()];
                        rec.scope(&stage, |rec| pass.record(rec, (&inputs, radiance.sampled()), outputs, c));
                    }
                    None => {
                        let pass = self.full_res(layout, estimator)?;
                        rec.scope(&stage, |rec| pass.record(rec, units, &inputs, unblurred, c));
                    }
                }
                match (blur, fused) {
                    (true, true) => rec.scope("blur", |rec| p.blur.record_tiled(rec, BlurInput::AoZ(t.full.ao_tmp().sampled()), out, c)),
                    (true, false) => self.record_blur_axes(rec, units, (BlurInput::AoZ(out.read()), out), c),
                    (false, _) => {}
                }
            }
            (Layout::Deinterleaved(il), schedule @ (Schedule::PerPass | Schedule::LayeredDraw)) => {
                let (l, lp, lc) = (t.layers(il)?, self.layered(il)?, c.for_interleave(il));
                let ao_layers = lp.ao_layers(estimator)?;
                self.record_normals(rec, units, images, c);
                rec.scope("deinterleave", |rec| lp.deinterleave.record(rec, units, view_z, l.z(), &lc));
                let far_layers = self.record_far_layers(rec, units, (far_z, l, lp), &lc);
                let inputs = LayerInputs { layer_z: l.z(), far_z: far_layers, normals: images.normals, jitter: &self.jitter_texture };
                let jitter = if c.randomize() { self.jitter } else { JitterTable::uniform() };
                match (images.radiance, schedule) {
                    (Some(radiance), _) => {
                        let indirect = lp.indirect()?;
                        rec.scope("deinterleave radiance", |rec| indirect.deinterleave.record(rec, radiance.sampled(), l.radiance(), &lc));
                        let (read, write) = ((&inputs, l.radiance()), (l.ao(), l.indirect()));
                        rec.scope(&stage, |rec| indirect.layers.record(rec, read, write, &jitter, &lc));
                        rec.scope("reinterleave indirect", |rec| indirect.reinterleave.record(rec, l.indirect(), t.full.indirect(), &lc));
                    }
                    (None, Schedule::LayeredDraw) => rec.scope(&stage, |rec| ao_layers.record_layered(rec, &inputs, l.ao(), &lc)),
                    (None, _) => rec.scope(&stage, |rec| ao_layers.record_per_layer(rec, units, &inputs, l.ao(), &jitter, &lc)),
                }
                rec.scope("reinterleave", |rec| lp.reinterleave.record(rec, units, (l.ao(), view_z), out, &lc));
                if blur {
                    self.record_blur_axes(rec, units, (BlurInput::AoZ(out.read()), out), c);
                }
            }
            (Layout::Deinterleaved(il), Schedule::FusedCompute) => {
                let (l, lp, lc) = (t.layers(il)?, self.layered(il)?, c.for_interleave(il));
                if gbuffer {
                    self.record_normals(rec, units, images, c);
                }
                let nd = &lp.normals_deinterleave;
                rec.scope(nd.scope(), |rec| nd.record(rec, (view_z, images.normals.sampled()), (l.z(), l.normals()), &lc));
                let far_layers = self.record_far_layers(rec, Units::Compute, (far_z, l, lp), &lc);
                let inputs = LayerInputs { layer_z: l.z(), far_z: far_layers, normals: l.normals(), jitter: &self.jitter_texture };
                let ao_layers = lp.ao_layers(estimator)?;
                rec.scope(&stage, |rec| ao_layers.record_batched(rec, &inputs, l.ao(), &lc));
                if blur {
                    rec.scope("reinterleave + blur", |rec| lp.reinterleave_blur.record(rec, (l.ao(), view_z), out, &lc));
                } else {
                    rec.scope("reinterleave", |rec| lp.reinterleave.record(rec, units, (l.ao(), view_z), out, &lc));
                }
            }
        }
        if let Some(keep) = keep {
            let how = (HistoryParts::of(&frame.params), frame.params.blur, backend.schedule() == Schedule::FusedCompute);
            self.record_history(rec, units, (keep, how), (out, view_z, images.velocity), c);
        }
        Ok(())
    }

    /// The history pass over this frame's unblurred AO in `out` (and `view_z`, the given
    /// motion vectors), into the next history image, and this frame's linear depth into the
    /// history's for the next; then the blur (or, without, the history's result pass) from
    /// there back into `out`.
    fn record_history(
        &self,
        rec: &mut Recorder,
        units: Units,
        (keep, (parts, blur, fused)): (HistoryFrame, (HistoryParts, bool, bool)),
        (out, view_z, velocity): (Output, Read, Option<&Image>),
        c: &PassConstants,
    ) {
        let p = &self.passes;
        // Without motion vectors the binding is never read: any image this frame samples.
        let velocity = velocity.map_or(view_z, Image::sampled);
        let inputs =
            HistoryInputs { ao_z: out.read(), view_z, previous: keep.previous.sampled(), previous_z: keep.z.sampled(), velocity, data: keep.data };
        rec.scope("history", |rec| {
            p.history().record(rec, (units, parts), inputs, keep.next.output(), c);
            rec.copy_to_level((self.targets.full.view_z(), c.sample_index as u32), keep.z, 0);
        });
        let history = BlurInput::History { history: keep.next.sampled(), view_z };
        match (blur, fused) {
            (true, true) => rec.scope("blur", |rec| p.blur.record_tiled(rec, history, out, c)),
            (true, false) => self.record_blur_axes(rec, units, (history, out), c),
            (false, _) => rec.scope("history ao", |rec| p.history().record_result(rec, units, (keep.next.sampled(), view_z, keep.data), out, c)),
        }
    }

    /// The far side's layers the layer passes read, deinterleaved from `far_z` on `units`
    /// first where the stage has a far side (elsewhere the depth's layers, unread).
    fn record_far_layers<'a>(
        &self,
        rec: &mut Recorder,
        units: Units,
        (far_z, l, lp): (Read, &'a LayerTargets, &LayeredPasses),
        lc: &PassConstants,
    ) -> &'a Image {
        if !self.desc.far_side {
            return l.z();
        }
        rec.scope(DEINTERLEAVE_FAR_SIDE_SCOPE, |rec| lp.deinterleave.record(rec, units, far_z, l.far_z(), lc));
        l.far_z()
    }

    /// What a full-resolution mode's taps read of `linear` (the depth, or the far side:
    /// sample `c.sample_index`), built first where it is not that image itself: the
    /// half-resolution copy (one pass), or the mip chain (level 0 a copy of the linear
    /// image, then one pass per level: each level is a subsample of the one above, and a
    /// level is a render target of its own size on the raster units).
    fn record_taps(&self, rec: &mut Recorder, units: Units, taps: Taps, linear: Linear, c: &PassConstants) -> Read<'_> {
        let full = &self.targets.full;
        let far = linear == Linear::FarSide;
        let (source, suffix) = if far { (full.far_z(), " (far side)") } else { (full.view_z(), "") };
        match taps {
            Taps::FullRes => source.sampled_layer(c.sample_index as u32),
            Taps::HalfRes => {
                let half = if far { full.half_far_z() } else { full.half_z() };
                let scope = format!("half-res depth{suffix}");
                rec.scope(&scope, |rec| self.passes.downsample().record(rec, units, source.sampled_layer(c.sample_index as u32), half.output(), c));
                half.sampled()
            }
            Taps::MipChain => {
                let mips = if far { full.far_z_mips() } else { full.z_mips() };
                rec.scope(&format!("depth mips{suffix}"), |rec| {
                    rec.copy_to_level((source, c.sample_index as u32), mips, 0);
                    for level in 1..mips.desc.levels {
                        self.passes.downsample().record(rec, units, mips.sampled_level(level - 1), mips.output_level(level), c);
                    }
                });
                mips.sampled()
            }
        }
    }

    fn indirect_full(&self, layout: Layout) -> Result<&IndirectFullPass> {
        self.passes
            .indirect_full
            .iter()
            .find(|p| p.layout == layout)
            .ok_or_else(|| Error::Internal(format!("no one-bounce pass was built for the layout {layout:?}")))
    }

    fn full_res(&self, layout: Layout, estimator: Estimator) -> Result<&AoFullPass> {
        self.passes
            .full_res
            .iter()
            .find(|p| p.layout == layout && p.estimator == estimator)
            .ok_or_else(|| Error::Internal(format!("no {} pass was built for the layout {layout:?}", estimator.name())))
    }

    /// The blur in the paper's shape: X from `input` into the temporary, Y into `ao`.
    fn record_blur_axes(&self, rec: &mut Recorder, units: Units, (input, ao): (BlurInput, Output), c: &PassConstants) {
        let (tmp, blur) = (self.targets.full.ao_tmp(), &self.passes.blur);
        rec.scope("blur x", |rec| blur.record_axis(rec, units, input, tmp.output(), Axis::X, c));
        rec.scope("blur y", |rec| blur.record_axis(rec, units, BlurInput::AoZ(tmp.sampled()), ao, Axis::Y, c));
    }

    fn layered(&self, interleave: Interleave) -> Result<&LayeredPasses> {
        self.passes
            .layered
            .iter()
            .find(|l| l.interleave == interleave)
            .ok_or_else(|| Error::Internal(format!("no {interleave} passes were built for this renderer")))
    }

    /// Every intermediate image to NaN (the output to magenta), and the history image the
    /// frame writes (`next`): never the one it reads.
    fn poison(&self, rec: &mut Recorder, next: Option<&Image>) {
        for image in self.targets.iter() {
            let own_output = self.targets.output().is_some_and(|o| std::ptr::eq(image, o));
            let value = if own_output { [1.0, 0.0, 1.0, 0.0] } else { [f32::NAN; 4] };
            rec.clear(image, vk::ClearColorValue { float32: value });
        }
        // A history texel of no frames: what reads it as this frame's takes NaN for its AO.
        if let Some(next) = next {
            rec.clear(next, vk::ClearColorValue { uint32: [0; 4] });
        }
    }

    #[cfg(feature = "app")]
    /// The final AO (power applied) of result `which` (0: the frame's mode, 1: the compared
    /// mode in a diff), from its RG16F image.
    pub fn read_final_ao(&self, pool: &CommandPool, which: usize, power: f32) -> Result<Vec<f32>> {
        self.read_final_ao_sample(pool, which, 0, power)
    }

    #[cfg(feature = "app")]
    /// As `read_final_ao`, of MSAA sample `sample`.
    pub fn read_final_ao_sample(&self, pool: &CommandPool, which: usize, sample: u32, power: f32) -> Result<Vec<f32>> {
        let ao_z = readback::read_rg16f(&self.gpu, pool, self.targets.result(which), sample)?;
        Ok(ao_z.iter().map(|v| v[0].powf(power)).collect())
    }
}

/// Refuses a description that allows no frame: no mode, estimator or backend.
fn check_allowed(desc: &AoDesc) -> Result<()> {
    let empty = |field: &'static str| Error::InvalidParameter { field, value: "{}".into(), why: "allows no frame: name one at least".into() };
    if desc.modes.is_empty() {
        return Err(empty("AoDesc::modes"));
    }
    if desc.estimators.is_empty() {
        return Err(empty("AoDesc::estimators"));
    }
    if desc.backends.is_empty() {
        return Err(empty("AoDesc::backends"));
    }
    if desc.indirect {
        let needs = |why: &str| Error::InvalidParameter { field: "AoDesc::indirect", value: "true".into(), why: why.into() };
        if !desc.estimators.contains(Estimator::Bitmask) {
            return Err(needs("needs the bitmask among the estimators (AoDesc::estimators): it gathers the bounce"));
        }
        if !desc.backends.contains(Backend::Raster) {
            return Err(needs("needs the raster backend among the backends (AoDesc::backends): it gathers the bounce"));
        }
        if desc.samples != 1 {
            return Err(needs("gathers with one sample only (AoDesc::samples 1)"));
        }
    }
    Ok(())
}
