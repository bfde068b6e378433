//! What runs the passes after the depth pre-pass, and in which shape: the same work on
//! raster or compute units, per pass as the paper has it or fused.

use crate::names::named_enum;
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

named_enum! {
    /// What runs the passes after the depth pre-pass, and in which shape.
    pub enum Backend ("backend") {
        /// Full-screen triangles and colour attachments, per pass (the paper's method).
        Raster = "raster",
        /// As raster, but a deinterleaved mode's layer passes as one instanced draw into the
        /// layered AO array (needs shaderOutputLayer).
        RasterLayered = "raster-layered",
        /// Compute dispatches running the same functions, fused where shared memory saves
        /// fetches (the fastest shapes measured).
        FusedCompute = "compute",
        /// Compute dispatches in the paper's shape, pass for pass (the raster path's passes one
        /// for one).
        ComputePerPass = "compute-per-layer",
    }
}

impl Backend {
    pub(crate) fn units(self) -> Units {
        match self {
            Backend::Raster | Backend::RasterLayered => Units::Raster,
            Backend::FusedCompute | Backend::ComputePerPass => Units::Compute,
        }
    }

    pub(crate) fn schedule(self) -> Schedule {
        match self {
            Backend::Raster | Backend::ComputePerPass => Schedule::PerPass,
            Backend::RasterLayered => Schedule::LayeredDraw,
            Backend::FusedCompute => Schedule::FusedCompute,
        }
    }
}
