//! What runs the passes after the depth pre-pass, and in which shape: the same work on
//! raster or compute units, per pass as the paper has it or fused.

use crate::vk::pass::Units;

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
    pub const ALL: [Backend; 4] = [Backend::Raster, Backend::RasterLayered, Backend::FusedCompute, Backend::ComputePerPass];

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
