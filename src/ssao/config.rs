//! What an AO stage is built for (`AoDesc`, fixed for its life but the size) and what one
//! of its frames computes (`AoFrame`): the stage's one options type and one frame type,
//! which the library API hands to applications as they are and the project's renderer
//! builds on. A leaf: the targets and passes read it without knowing the stage.

use ash::vk;

use super::backend::Backend;
use super::estimator::Estimator;
use super::interface::{VARIANT_LAYER_POSITION, VARIANT_SELECT_CENTRE, VARIANT_TEXEL_CENTRE};
use super::mode::Mode;
use super::params::AoParams;
use super::preset::Preset;
use crate::error::Error;
use crate::names::{named_enum, Set};
use crate::projection::{DepthDesc, Projection};

/// 16x16 measured fastest on an H100 (docs/benchmarks.md): 8x8 groups starve the small
/// full-screen passes.
pub const DEFAULT_WORKGROUP: (u32, u32) = (16, 16);

/// MSAA sample counts a stage can be built for.
pub const SAMPLE_COUNTS: [u32; 4] = [1, 2, 4, 8];

named_enum! {
    /// Where the AO passes' normals come from.
    pub enum Normals ("kind of normals") {
        /// Reconstructed from the depth (the original sample's way).
        Depth = "depth",
        /// Given with the depth, as a deferred renderer's G-buffer holds them (this project's
        /// renderer: the scene's own, glTF NORMAL or flat face normals, written by the depth
        /// pre-pass).
        Gbuffer = "gbuffer",
    }
}

impl Default for Normals {
    /// Reconstructed from the depth.
    fn default() -> Self {
        Normals::Depth
    }
}

named_enum! {
    /// Which MSAA samples get their own AO.
    pub enum MsaaAo ("MSAA AO choice") {
        /// The whole AO pipeline once per sample, as the original sample does: exact.
        PerSample = "per-sample",
        /// AO from sample 0 only, applied to every sample (HBAO+'s cheaper variant): one AO
        /// pipeline whatever the sample count; edges keep their antialiased shading.
        Sample0 = "sample0",
    }
}

impl Default for MsaaAo {
    /// Every sample its own AO.
    fn default() -> Self {
        MsaaAo::PerSample
    }
}

named_enum! {
    /// What the last pass writes.
    pub enum Show ("view") {
        /// AO only, as the sample shows it.
        Ao = "ao",
        /// AO multiplied into a simple headlight shading of the scene.
        Composite = "composite",
        /// |this mode - another|, scaled 8x so it is visible.
        Diff = "diff",
        /// Linear view depth, mapped to grey.
        Depth = "depth",
        /// The view-space normals the AO passes use (N * 0.5 + 0.5): reconstructed, or the
        /// given ones with G-buffer normals.
        Normals = "normals",
        /// The frames each pixel's history holds, black none and white 32 or more (with the
        /// history on).
        History = "history",
    }
}

impl Show {
    /// The composite shader's mode (glsl/include/pass/composite.glsl).
    pub fn shader_mode(self) -> i32 {
        use super::interface::{SHOW_AO, SHOW_COMPOSITE, SHOW_DEPTH, SHOW_DIFF, SHOW_HISTORY, SHOW_NORMALS};
        match self {
            Show::Ao => SHOW_AO,
            Show::Composite => SHOW_COMPOSITE,
            Show::Diff => SHOW_DIFF,
            Show::Depth => SHOW_DEPTH,
            Show::Normals => SHOW_NORMALS,
            Show::History => SHOW_HISTORY,
        }
    }
}

/// A side-by-side comparison in the last pass: the frame's mode left of `divider`, the
/// compared mode right of it, both computed in the same frame; with a magnifier (`lens`,
/// a pixel) showing both modes' pixels around it at 8x.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Split {
    pub divider: u32,
    pub lens: Option<(u32, u32)>,
}

/// Cheaper arithmetic a stage can be built with, to be measured against the default
/// (`bench --variants`): none by default. Each stays within the reference tests' tolerance
/// of what the default computes (tests/reference.rs runs every one).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(into = "String", try_from = "String"))]
pub struct ShaderVariant(u32);

impl From<ShaderVariant> for String {
    fn from(v: ShaderVariant) -> String {
        v.name()
    }
}

impl TryFrom<String> for ShaderVariant {
    type Error = String;
    fn try_from(text: String) -> Result<ShaderVariant, String> {
        ShaderVariant::parse(&text)
    }
}

impl ShaderVariant {
    /// None: the arithmetic the reference tests hold exact.
    pub const DEFAULT: ShaderVariant = ShaderVariant(0);
    /// The layer passes test "is this sample the centre" on layer texels.
    pub const TEXEL_CENTRE: ShaderVariant = ShaderVariant(VARIANT_TEXEL_CENTRE as u32);
    /// The layer passes place samples from their layer texels with one multiply-add per axis.
    pub const LAYER_POSITION: ShaderVariant = ShaderVariant(VARIANT_LAYER_POSITION as u32);
    /// The layer passes select each sample's term by the centre test instead of branching
    /// around it (no branch per sample; every term computed).
    pub const SELECT_CENTRE: ShaderVariant = ShaderVariant(VARIANT_SELECT_CENTRE as u32);
    /// Per-pass compute workgroups: 8x8 for normals + deinterleave, 32x8 for the batched
    /// layer passes (each shape measured best for its pass on an H100).
    pub const PASS_WORKGROUPS: ShaderVariant = ShaderVariant(1 << 8);
    /// Each variant alone, with its name.
    pub const EACH: [(ShaderVariant, &'static str); 4] = [
        (ShaderVariant::TEXEL_CENTRE, "texel-centre"),
        (ShaderVariant::LAYER_POSITION, "layer-position"),
        (ShaderVariant::SELECT_CENTRE, "select-centre"),
        (ShaderVariant::PASS_WORKGROUPS, "pass-workgroups"),
    ];

    /// Whether every variant of `other` is among these.
    pub fn contains(self, other: ShaderVariant) -> bool {
        self.0 & other.0 == other.0
    }

    /// These variants and `other`'s.
    pub fn union(self, other: ShaderVariant) -> ShaderVariant {
        ShaderVariant(self.0 | other.0)
    }

    /// The bits the layer passes' GLSL reads (VARIANT_CONSTANT_ID).
    pub(crate) fn shader_bits(self) -> u32 {
        self.0 & (VARIANT_TEXEL_CENTRE | VARIANT_LAYER_POSITION | VARIANT_SELECT_CENTRE) as u32
    }

    /// "default", or its variants' names joined by '+'.
    pub fn name(self) -> String {
        let names: Vec<&str> = Self::EACH.iter().filter(|(v, _)| self.contains(*v)).map(|&(_, n)| n).collect();
        if names.is_empty() {
            "default".into()
        } else {
            names.join("+")
        }
    }

    /// Parses `default`, a variant's name, or names joined by '+'.
    pub fn parse(text: &str) -> Result<ShaderVariant, String> {
        let mut variant = ShaderVariant::DEFAULT;
        for part in text.split('+').map(str::trim) {
            if part == "default" {
                continue;
            }
            let Some(&(v, _)) = Self::EACH.iter().find(|(_, n)| *n == part) else {
                let names: Vec<&str> = Self::EACH.iter().map(|&(_, n)| n).collect();
                return Err(format!("{part:?} is not a variant (default, {})", names.join(", ")));
            };
            variant = variant.union(v);
        }
        Ok(variant)
    }
}

/// The formats given normals may have: four channels (the fourth unused), UNORM or float,
/// read through a float sampler as `n * 0.5 + 0.5`.
pub const NORMALS_FORMATS: [vk::Format; 10] = [
    vk::Format::R8G8B8A8_UNORM,
    vk::Format::B8G8R8A8_UNORM,
    vk::Format::A8B8G8R8_UNORM_PACK32,
    vk::Format::A2B10G10R10_UNORM_PACK32,
    vk::Format::A2R10G10B10_UNORM_PACK32,
    vk::Format::R4G4B4A4_UNORM_PACK16,
    vk::Format::R16G16B16A16_UNORM,
    vk::Format::R16G16B16A16_SFLOAT,
    vk::Format::R32G32B32A32_SFLOAT,
    vk::Format::R64G64B64A64_SFLOAT,
];

/// The formats given motion vectors may have: two float channels, read as they are (then
/// scaled by `Temporal::velocity_scale`).
pub const VELOCITY_FORMATS: [vk::Format; 2] = [vk::Format::R16G16_SFLOAT, vk::Format::R32G32_SFLOAT];

/// What an AO stage is made for. Everything here is fixed for the stage's life but the
/// size (`resize`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AoDesc {
    /// Width of the depth, the normals and the output, in pixels.
    pub width: u32,
    /// Height, in pixels.
    pub height: u32,
    /// MSAA samples of the depth and normals (1, 2, 4 or 8); the AO runs per sample (or
    /// for sample 0 alone, [`MsaaAo`]) and the output is resolved.
    pub samples: u32,
    /// The depth's format and Z convention.
    pub depth: DepthDesc,
    /// Whether each frame gives view-space normals (`Gbuffer`), or they are reconstructed
    /// from the depth.
    pub normals: Normals,
    /// The format of given normals (`Normals::Gbuffer`): one of [`NORMALS_FORMATS`] that the
    /// device samples. The project's own renderer writes `R8G8B8A8_UNORM`.
    pub normals_format: vk::Format,
    /// The format the last pass writes (and the stage's own output image has).
    pub output_format: vk::Format,
    /// The workgroup shape of the compute backends' passes.
    pub workgroup: (u32, u32),
    /// Cheaper arithmetic to measure (`ShaderVariant::DEFAULT`: none).
    pub variant: ShaderVariant,
    /// Keep a history, so that frames may accumulate their AO over time
    /// (`AoParams::history`): two full-resolution R16_UINT images (AO and a frame count a
    /// texel), an R32_SFLOAT copy of the last frame's linear depth and a small buffer: 8
    /// bytes a pixel.
    pub history: bool,
    /// Motion vectors given each frame (`AoInputs::velocity`), one sample, in this format
    /// (one of [`VELOCITY_FORMATS`]): the history reprojects by them, so that what moves on
    /// its own keeps its history. None: by the camera's motion alone. Needs `history`.
    pub velocity: Option<vk::Format>,
    /// Whether each frame gives the far side of what each pixel sees
    /// (`AoInputs::far_depth`): a second depth image in the depth's format, sample count,
    /// convention and projection, holding where the surface each pixel sees ends behind it
    /// (an engine's back-face depth pass, or a second layer peeled behind the first;
    /// cleared to the far plane where nothing is behind). The bitmask's samples then
    /// occupy the sectors from their front to that far side (its depth behind the front
    /// times `AoParams::far_side_scale`), where it lies behind the front by no more than
    /// the radius, and to `AoParams::thickness` behind the front elsewhere; GTAO and the
    /// disk do not read it. It is linearized, deinterleaved and reduced (mixed-res, mip) as
    /// the depth is: an R32F image and the R32F layers of each interleave a mode uses (8
    /// bytes a pixel and sample), and the half-resolution copy or mip chain of the modes
    /// that reduce the depth. Default: no.
    pub far_side: bool,
    /// The modes its frames may use (`AoFrame::mode`): only their images and pipelines are
    /// made, and a frame of another is refused. Default: the paper's method alone.
    pub modes: Set<Mode>,
    /// The estimators its frames may use (`AoParams::estimator`). Default: the disk alone
    /// (the presets use GTAO: [`AoDesc::with_frame`] adds what a frame uses).
    pub estimators: Set<Estimator>,
    /// The backends its frames may use (`AoFrame::backend`); the compute ones make their
    /// images storage images. Default: raster alone.
    pub backends: Set<Backend>,
    /// Whether frames may gather one bounce of indirect light beside the AO (given a
    /// radiance image each frame: `AoInputs::radiance`): the bitmask estimator's samples
    /// bring the radiance of the sectors they are the first to occupy, deinterleaved like
    /// the depth (a layered radiance array) or at full resolution, into an RGBA16F image of
    /// the context's own. Needs the bitmask among the estimators, the raster backend and
    /// one sample; a frame that gives radiance with another estimator or backend is
    /// refused. Three RGBA16F images more: 24 bytes a pixel. Default: no.
    pub indirect: bool,
    /// Whether frames may write the context's own output image (`AoOutput::Owned`);
    /// without, it is not made. Default: no.
    pub owned_output: bool,
}

impl Default for AoDesc {
    /// 1280x720, one sample, reversed-Z D32 depth, reconstructed normals, R8 output.
    fn default() -> Self {
        AoDesc {
            width: 1280,
            height: 720,
            samples: 1,
            depth: DepthDesc::default(),
            normals: Normals::Depth,
            normals_format: vk::Format::R8G8B8A8_UNORM,
            output_format: vk::Format::R8_UNORM,
            workgroup: DEFAULT_WORKGROUP,
            variant: ShaderVariant::DEFAULT,
            history: false,
            velocity: None,
            far_side: false,
            modes: Set::of(&[Mode::Deinterleaved]),
            estimators: Set::of(&[Estimator::Disk]),
            backends: Set::of(&[Backend::Raster]),
            indirect: false,
            owned_output: false,
        }
    }
}

impl AoDesc {
    /// This description, with what `frame` uses among what its frames may: its mode,
    /// estimator and backend, and a history where it keeps one.
    pub fn with_frame(self, frame: &AoFrame) -> AoDesc {
        AoDesc {
            modes: self.modes.with(frame.mode),
            estimators: self.estimators.with(frame.params.estimator),
            backends: self.backends.with(frame.backend),
            history: self.history || frame.params.history,
            ..self
        }
    }

    /// This description, for frames of every mode, estimator and backend (and with the
    /// context's own output): what a tool that switches between them needs.
    pub fn with_everything(self) -> AoDesc {
        AoDesc { modes: Set::all(), estimators: Set::all(), backends: Set::all(), owned_output: true, ..self }
    }

    /// Samples that get their own AO pipeline under `msaa_ao`.
    pub fn ao_samples(&self, msaa_ao: MsaaAo) -> u32 {
        match msaa_ao {
            MsaaAo::PerSample => self.samples,
            MsaaAo::Sample0 => 1,
        }
    }
}

/// How the camera moved since the frame before: what the history reprojects by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion {
    /// It did not.
    Still,
    /// The world-to-view matrices of this frame and of the one before (right-handed, -z
    /// forward, y up; column-major, `m[column][row]`). Both frames are taken to have this
    /// frame's projection: reset the history where it changed.
    Views {
        /// This frame's world-to-view matrix.
        current: [[f32; 4]; 4],
        /// The previous frame's.
        previous: [[f32; 4]; 4],
    },
}

/// A frame's place in time, for AO that converges over frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Temporal {
    /// The frame's number: it samples with jitter table `index mod AoParams::jitter_frames`
    /// (index 0, 1, 2, ... from one frame to the next). None: the count of frames the stage
    /// (the `AoContext`) recorded before this one, so that a caller who only records a frame
    /// after the other gets the sequence. With the history, a given index must move from
    /// one frame to the next: the frame before's again is refused (unless `reset`), as every
    /// frame would sample one jitter table and the history average one pattern.
    pub index: Option<u64>,
    /// How the camera moved since the frame before.
    pub motion: Motion,
    /// Forget the history: a cut, another scene, a jump of the camera or of its projection.
    pub reset: bool,
    /// What the given motion vectors (`AoInputs::velocity`) are multiplied by to give, in
    /// pixels of the full-resolution image (x right, y down), where each pixel's surface was
    /// in the previous frame minus where it is now: `[1.0, 1.0]` for vectors in that
    /// convention, `[-width, -height]` for UV-space vectors that point from the previous
    /// position to this one (this minus previous), `[-width / 2, height / 2]` for the same
    /// in NDC with y up. The program's renderer writes previous minus this in UV units, and
    /// passes `[width, height]`. Finite (a NaN or an infinity is refused).
    pub velocity_scale: [f32; 2],
}

impl Temporal {
    /// Refuses what would change the AO without a word: a motion vectors' scale or a
    /// camera matrix that is not finite (the history would reproject nowhere and start
    /// again at every pixel, every frame).
    pub fn validate(&self) -> crate::error::Result<()> {
        let invalid = |field, value: String| Error::InvalidParameter {
            field,
            value,
            why: "is not finite: the history would reproject nowhere".into(),
        };
        if !self.velocity_scale.iter().all(|v| v.is_finite()) {
            return Err(invalid("Temporal::velocity_scale", format!("{:?}", self.velocity_scale)));
        }
        if let Motion::Views { current, previous } = self.motion {
            if !current.iter().chain(previous.iter()).flatten().all(|v| v.is_finite()) {
                return Err(invalid("Temporal::motion", format!("{:?}", self.motion)));
            }
        }
        Ok(())
    }
}

impl Default for Temporal {
    /// The stage's own frame count, a still camera.
    fn default() -> Self {
        Temporal { index: None, motion: Motion::Still, reset: false, velocity_scale: [1.0, 1.0] }
    }
}

/// What one frame computes.
#[derive(Clone, Debug, PartialEq)]
pub struct AoFrame {
    /// The cache strategy.
    pub mode: Mode,
    /// Raster passes or compute dispatches.
    pub backend: Backend,
    /// The technique's parameters.
    pub params: AoParams,
    /// The projection the depth came from this frame.
    pub projection: Projection,
    /// With MSAA: AO for every sample, or sample 0's for all.
    pub msaa_ao: MsaaAo,
    /// Its place in time: the jitter table of the sequence, the camera's motion for the
    /// history.
    pub temporal: Temporal,
}

impl AoFrame {
    /// The paper's method (deinterleaved, raster) with the original sample's parameters.
    pub fn new(projection: Projection) -> AoFrame {
        AoFrame::of(Mode::Deinterleaved, AoParams::default(), projection)
    }

    /// `preset`'s mode and parameters, on the raster backend.
    pub fn preset(preset: Preset, projection: Projection) -> AoFrame {
        AoFrame::of(preset.mode(), preset.params(), projection)
    }

    /// `mode` with `params`, on the raster backend.
    pub fn of(mode: Mode, params: AoParams, projection: Projection) -> AoFrame {
        AoFrame { mode, backend: Backend::Raster, params, projection, msaa_ao: MsaaAo::PerSample, temporal: Temporal::default() }
    }
}

/// What the project's own tools look at beside the AO, which the last pass writes instead
/// of (or beside) it: a shading, a difference, the depth, the normals, two modes side by
/// side. The library API's frames show the AO alone ([`Look::ao`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Look {
    /// What the output holds: the AO, or for a look at the technique the AO over a
    /// shading, the difference from `against`, the linear depth or the normals.
    pub show: Show,
    /// The mode `Show::Diff` and the split view compare the frame's mode with.
    pub against: Mode,
    /// The frame's mode and `against` side by side, in `Show::Ao` or `Composite`.
    pub split: Option<Split>,
    /// Fill every intermediate image with NaN (and the stage's own output with magenta)
    /// first, so that a texel no pass wrote cannot pass for a correct one.
    pub poison: bool,
}

impl Look {
    /// The AO alone; a diff of `mode` would compare it with the mode's default.
    pub fn ao(mode: Mode) -> Look {
        Look { show: Show::Ao, against: mode.default_against(), split: None, poison: false }
    }

    /// The split view, where this look has one (AO or composite).
    pub fn shown_split(&self) -> Option<Split> {
        self.split.filter(|_| matches!(self.show, Show::Ao | Show::Composite))
    }

    /// Whether the frame computes `against` too (each mode then in a timer scope of its
    /// name).
    pub fn compares(&self) -> bool {
        self.show == Show::Diff || self.shown_split().is_some()
    }
}
