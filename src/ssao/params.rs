//! The technique's parameters, with the original sample's defaults and allowed ranges,
//! shared by the command line, the viewer, the GPU passes and the CPU reference.

use bytemuck::{Pod, Zeroable};

use super::interleave::Interleave;
use super::view::{DepthDesc, Projection, ZConvention};
use crate::error::{Error, Result};
use crate::vk::pass::Units;

/// How AO is computed. Every mode runs the same estimator (glsl/include/ao.glsl) with the
/// same jitter per pixel; they differ in where its samples come from in memory, which is
/// what the texture cache sees: the cache strategies the whitepaper names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, clap::ValueEnum)]
pub enum Mode {
    /// One full-resolution pass, per-pixel jitter from the 4x4 table, sectored directions
    /// (the baseline).
    #[serde(rename = "full")]
    Full,
    /// As full, but each table entry visits its 8 directions from another start, so that
    /// neighbouring pixels' n-th samples fall into different sectors (the paper's Figure 3a
    /// against 3b); the same image.
    #[serde(rename = "random")]
    Random,
    /// As full, the centre at full resolution and the taps from a half-resolution depth
    /// (the paper's "previous art").
    #[value(name = "mixed-res")]
    #[serde(rename = "mixed-res")]
    MixedRes,
    /// As full, each tap from the level of SAO's depth mip chain its distance calls for
    /// (McGuire et al. 2012).
    #[serde(rename = "mip")]
    Mip,
    /// Deinterleave into 2x2 half-resolution layers, one pass per layer, re-interleave
    /// (the paper's Figures 4-7).
    #[value(name = "deinterleaved-2x2")]
    #[serde(rename = "deinterleaved-2x2")]
    Deinterleaved2x2,
    /// Deinterleave into 4x4 quarter-resolution layers, one pass per layer, re-interleave
    /// (the paper's method, as its sample).
    #[serde(rename = "deinterleaved")]
    Deinterleaved,
}

/// Where a full-resolution mode's taps come from (glsl/include/strategy.glsl's TAPS).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Taps {
    FullRes = 0,
    HalfRes = 1,
    MipChain = 2,
}

/// In which order a pixel visits its directions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// Direction n of every pixel lies in the same eighth of the circle.
    Sectored,
    /// Each jitter entry starts at its own direction (`jitter::first_direction`).
    Shuffled,
}

/// How a mode lays out its work.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// One full-resolution pass.
    FullRes { taps: Taps, order: Order },
    /// Deinterleaved by this factor: one pass per layer.
    Deinterleaved(Interleave),
}

/// Specialisation constant ids of glsl/include/strategy.glsl.
pub const TAPS_CONSTANT_ID: u32 = 4;
pub const SHUFFLED_CONSTANT_ID: u32 = 5;
/// The composite's split view (glsl/include/pass/composite.glsl).
pub const SPLIT_VIEW_CONSTANT_ID: u32 = 6;

impl Layout {
    /// The specialisation constants of a full-resolution layout's AO pass.
    pub fn constants(self) -> Vec<(u32, u32)> {
        let mut c = crate::ssao::interleave::jitter_constants().to_vec();
        if let Layout::FullRes { taps, order } = self {
            c.push((TAPS_CONSTANT_ID, taps as u32));
            c.push((SHUFFLED_CONSTANT_ID, u32::from(order == Order::Shuffled)));
        }
        c
    }
}

impl Mode {
    pub const ALL: [Mode; 6] = [Mode::Full, Mode::Random, Mode::MixedRes, Mode::Mip, Mode::Deinterleaved2x2, Mode::Deinterleaved];

    pub fn name(self) -> &'static str {
        match self {
            Mode::Full => "full",
            Mode::Random => "random",
            Mode::MixedRes => "mixed-res",
            Mode::Mip => "mip",
            Mode::Deinterleaved2x2 => "deinterleaved-2x2",
            Mode::Deinterleaved => "deinterleaved",
        }
    }

    pub fn layout(self) -> Layout {
        let full = |taps, order| Layout::FullRes { taps, order };
        match self {
            Mode::Full => full(Taps::FullRes, Order::Sectored),
            Mode::Random => full(Taps::FullRes, Order::Shuffled),
            Mode::MixedRes => full(Taps::HalfRes, Order::Sectored),
            Mode::Mip => full(Taps::MipChain, Order::Sectored),
            Mode::Deinterleaved2x2 => Layout::Deinterleaved(Interleave::coarsest()),
            Mode::Deinterleaved => Layout::Deinterleaved(Interleave::finest()),
        }
    }

    /// The interleave geometry of a deinterleaved mode (None: full resolution).
    pub fn interleave(self) -> Option<Interleave> {
        match self.layout() {
            Layout::Deinterleaved(il) => Some(il),
            Layout::FullRes { .. } => None,
        }
    }

    /// The mode a `--show diff` of this mode compares with when none is named: the
    /// baseline, or for the baseline itself the paper's method.
    pub fn default_against(self) -> Mode {
        if self == Mode::Full {
            Mode::Deinterleaved
        } else {
            Mode::Full
        }
    }
}

/// How the passes after the depth pre-pass are cut: the same work in every shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Schedule {
    /// The paper's shape, pass for pass: normals, deinterleave in draws of up to 8
    /// attachments, one pass per layer, re-interleave, blur X, blur Y.
    PerPass,
    /// As per pass, but every layer pass in one instanced draw that writes `gl_Layer`
    /// (raster only; Vulkan 1.2's shaderOutputLayer): gl_ssao's single-pass variant.
    LayeredDraw,
    /// Fused through shared memory (compute only), in the shapes measured fastest: normals
    /// reconstructed while deinterleaving, every layer pass in one dispatch over z,
    /// re-interleave and both blur axes in one dispatch.
    FusedCompute,
}

/// What runs the passes after the depth pre-pass, and in which shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, clap::ValueEnum)]
pub enum Backend {
    /// Full-screen triangles and colour attachments, per pass (the paper's method).
    #[serde(rename = "raster")]
    Raster,
    /// As raster, but a deinterleaved mode's layer passes as one instanced draw into the
    /// layered AO array (needs shaderOutputLayer).
    #[value(name = "raster-layered")]
    #[serde(rename = "raster-layered")]
    RasterLayered,
    /// Compute dispatches running the same functions, fused where shared memory saves
    /// fetches (the fastest shapes measured).
    #[value(name = "compute")]
    #[serde(rename = "compute")]
    FusedCompute,
    /// Compute dispatches in the paper's shape, pass for pass (the raster path's passes one
    /// for one).
    #[value(name = "compute-per-layer")]
    #[serde(rename = "compute-per-layer")]
    ComputePerPass,
}

impl Backend {
    pub fn name(self) -> &'static str {
        match self {
            Backend::Raster => "raster",
            Backend::RasterLayered => "raster-layered",
            Backend::FusedCompute => "compute",
            Backend::ComputePerPass => "compute-per-layer",
        }
    }

    pub fn units(self) -> Units {
        match self {
            Backend::Raster | Backend::RasterLayered => Units::Raster,
            Backend::FusedCompute | Backend::ComputePerPass => Units::Compute,
        }
    }

    pub fn schedule(self) -> Schedule {
        match self {
            Backend::Raster | Backend::ComputePerPass => Schedule::PerPass,
            Backend::RasterLayered => Schedule::LayeredDraw,
            Backend::FusedCompute => Schedule::FusedCompute,
        }
    }
}

/// Where the AO passes' normals come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Normals {
    /// Reconstructed from the linear depth (the original sample's way).
    #[default]
    Depth,
    /// The scene's own (glTF NORMAL, or flat face normals where a primitive has none),
    /// written by the depth pre-pass, as a deferred renderer's G-buffer holds them.
    Gbuffer,
}

impl Normals {
    pub fn name(self) -> &'static str {
        match self {
            Normals::Depth => "depth",
            Normals::Gbuffer => "gbuffer",
        }
    }
}

/// Which MSAA samples get their own AO.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, clap::ValueEnum)]
pub enum MsaaAo {
    /// The whole AO pipeline once per sample, as the original sample does: exact.
    #[default]
    #[value(name = "per-sample")]
    #[serde(rename = "per-sample")]
    PerSample,
    /// AO from sample 0 only, applied to every sample (HBAO+'s cheaper variant): one AO
    /// pipeline whatever the sample count; edges keep their antialiased shading.
    #[value(name = "sample0")]
    #[serde(rename = "sample0")]
    Sample0,
}

impl MsaaAo {
    pub fn name(self) -> &'static str {
        match self {
            MsaaAo::PerSample => "per-sample",
            MsaaAo::Sample0 => "sample0",
        }
    }
}

/// MSAA sample counts a renderer can be built for.
pub const SAMPLE_COUNTS: [u32; 4] = [1, 2, 4, 8];

/// What the last pass writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Show {
    /// AO only, as the sample shows it.
    Ao,
    /// AO multiplied into a simple headlight shading of the scene.
    Composite,
    /// |this mode - another|, scaled 8x so it is visible.
    Diff,
    /// Linear view depth, mapped to grey.
    Depth,
    /// The view-space normals the AO passes use (N * 0.5 + 0.5): reconstructed, or the
    /// G-buffer's with `--normals gbuffer`.
    Normals,
}

/// A side-by-side comparison in the last pass: the frame's mode left of `divider`, the
/// compared mode right of it, both computed in the same frame; with a magnifier (`lens`,
/// a pixel) showing both modes' pixels around it at 8x.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Split {
    pub divider: u32,
    pub lens: Option<(u32, u32)>,
}

impl Show {
    /// As `--show` spells it.
    pub fn name(self) -> &'static str {
        match self {
            Show::Ao => "ao",
            Show::Composite => "composite",
            Show::Diff => "diff",
            Show::Depth => "depth",
            Show::Normals => "normals",
        }
    }

    /// The composite shader's mode (glsl/composite.frag).
    pub fn shader_mode(self) -> i32 {
        match self {
            Show::Ao => 0,
            Show::Composite => 1,
            Show::Diff => 2,
            Show::Depth => 3,
            Show::Normals => 4,
        }
    }
}

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AoParams {
    /// AO radius in metres.
    pub radius: f32,
    /// Scene units per metre (100 for a centimetre scene).
    pub units_per_metre: f32,
    /// Angle bias: a sample counts only where it rises more than this (sine) above the
    /// tangent plane.
    pub bias: f32,
    /// The exponent applied to the AO last.
    pub power: f32,
    /// The cross-bilateral blur after the AO passes.
    pub blur: bool,
    /// Cross-bilateral blur sharpness, per metre of depth difference.
    pub sharpness: f32,
    /// Per-pixel jitter from the 4x4 table; without, every pixel samples the same way.
    pub randomize: bool,
}

impl Default for AoParams {
    fn default() -> Self {
        AoParams { radius: 2.0, units_per_metre: 1.0, bias: 0.2, power: 2.0, blur: true, sharpness: 8.0, randomize: true }
    }
}

pub const RADIUS_RANGE: (f32, f32) = (0.01, 100.0);
pub const UNITS_PER_METRE_RANGE: (f32, f32) = (1e-4, 1e4);
pub const BIAS_RANGE: (f32, f32) = (0.0, 0.5);
pub const POWER_RANGE: (f32, f32) = (0.0, 4.0);
pub const SHARPNESS_RANGE: (f32, f32) = (0.0, 16.0);

fn check(name: &str, value: f32, (lo, hi): (f32, f32)) -> Result<()> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(Error::InvalidParameter(format!("--{name} {value} is out of range: allowed {lo} to {hi}")))
    }
}

impl AoParams {
    pub fn validate(&self) -> Result<()> {
        check("radius", self.radius, RADIUS_RANGE)?;
        check("units-per-metre", self.units_per_metre, UNITS_PER_METRE_RANGE)?;
        check("bias", self.bias, BIAS_RANGE)?;
        check("power", self.power, POWER_RANGE)?;
        check("sharpness", self.sharpness, SHARPNESS_RANGE)
    }
}

/// The push constants of every full-screen and compute pass; mirrors `Push` in
/// glsl/include/common.glsl (a test holds every shader's block to its size).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct PassConstants {
    pub full_size: [f32; 2],
    pub inv_full_size: [f32; 2],
    pub tan_half: [f32; 2],
    /// The layer size of a layer pass's interleave (`for_interleave`).
    pub layer_size: [f32; 2],
    pub jitter: [f32; 4],
    pub radius: f32,
    pub neg_inv_r2: f32,
    pub radius_to_screen: f32,
    pub bias: f32,
    pub ao_scale: f32,
    pub power: f32,
    pub sharpness: f32,
    pub near_z: f32,
    pub far_z: f32,
    pub layer: i32,
    pub mode: i32,
    pub flags: i32,
    /// The last level of the depth mip chain.
    pub max_mip_level: i32,
    /// The MSAA sample a per-sample pass works on.
    pub sample_index: i32,
    /// MSAA samples the composite resolves.
    pub samples: i32,
    /// The composite shows the compared mode right of this column (-1: not split).
    pub split_x: i32,
    /// The composite's magnifier centre, in pixels (-1: none).
    pub lens: [i32; 2],
}

pub const FLAG_RANDOMIZE: i32 = 1;
/// MSAA: every sample takes sample 0's AO (`AoSamples::First`).
pub const FLAG_AO_SAMPLE0: i32 = 2;
pub const FLAG_ORTHO: i32 = 4;
/// Depth is 0 at near and 1 at far.
pub const FLAG_STANDARD_Z: i32 = 8;
/// The projection has a far plane, where depth reaches its far end.
pub const FLAG_FINITE_FAR: i32 = 16;
/// The depth input is linear view depth already.
pub const FLAG_LINEAR_DEPTH: i32 = 32;

impl PassConstants {
    /// The constants of a `width` x `height` frame whose depth `depth` came from
    /// `projection`.
    pub fn new(params: &AoParams, (projection, depth): (&Projection, &DepthDesc), width: u32, height: u32) -> PassConstants {
        let (w, h) = (width as f32, height as f32);
        let tan_y = projection.half_extent_y();
        let flag = |on: bool, f: i32| if on { f } else { 0 };
        let flags = flag(params.randomize, FLAG_RANDOMIZE)
            | flag(projection.is_orthographic(), FLAG_ORTHO)
            | flag(depth.z == ZConvention::Standard, FLAG_STANDARD_Z)
            | flag(projection.finite_far(), FLAG_FINITE_FAR)
            | flag(depth.format.is_linear(), FLAG_LINEAR_DEPTH);
        let r = params.radius * params.units_per_metre;
        PassConstants {
            full_size: [w, h],
            inv_full_size: [1.0 / w, 1.0 / h],
            tan_half: [tan_y * w / h, tan_y],
            layer_size: [w, h],
            jitter: [1.0, 0.0, 1.0, 1.0],
            radius: r,
            neg_inv_r2: -1.0 / (r * r),
            radius_to_screen: 0.5 * h / tan_y,
            bias: params.bias,
            ao_scale: 1.0 / (1.0 - params.bias),
            power: params.power,
            sharpness: params.sharpness / params.units_per_metre,
            near_z: projection.near(),
            far_z: projection.far(),
            layer: 0,
            mode: 0,
            flags,
            max_mip_level: 0,
            sample_index: 0,
            samples: 1,
            split_x: -1,
            lens: [-1, -1],
        }
    }

    /// The constants of the passes over `interleave`'s layers.
    pub fn for_interleave(mut self, interleave: Interleave) -> PassConstants {
        let (lw, lh) = interleave.layer_size(self.full_size[0] as u32, self.full_size[1] as u32);
        self.layer_size = [lw as f32, lh as f32];
        self
    }

    pub fn with_layer(mut self, layer: i32, jitter: [f32; 4]) -> PassConstants {
        self.layer = layer;
        self.jitter = jitter;
        self
    }

    pub fn with_mode(mut self, mode: i32) -> PassConstants {
        self.mode = mode;
        self
    }

    pub fn randomize(&self) -> bool {
        self.flags & FLAG_RANDOMIZE != 0
    }

    pub fn orthographic(&self) -> bool {
        self.flags & FLAG_ORTHO != 0
    }

    pub fn flag(&self, flag: i32) -> bool {
        self.flags & flag != 0
    }

    /// The constants of a pass over MSAA sample `index`.
    pub fn for_sample(mut self, index: u32) -> PassConstants {
        self.sample_index = index as i32;
        self
    }
}

/// Parses `WxH`, rejecting zero.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("{s:?} is not WIDTHxHEIGHT"))?;
    let w: u32 = w.trim().parse().map_err(|_| format!("{s:?}: width {w:?} is not a whole number"))?;
    let h: u32 = h.trim().parse().map_err(|_| format!("{s:?}: height {h:?} is not a whole number"))?;
    if w == 0 || h == 0 {
        return Err(format!("{s:?}: width and height must be at least 1"));
    }
    Ok((w, h))
}
