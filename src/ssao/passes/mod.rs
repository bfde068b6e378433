//! One file per pass of the AO stage. A pass owns its pipelines and records itself from
//! what it reads and writes, named once in its program's binding struct (`crate::shaders`).
//! Which passes run, in which shape and on which units, is decided in `stage.rs` alone.

pub mod ao_full;
pub mod ao_layers;
pub mod blur;
pub mod composite;
pub mod deinterleave;
pub mod downsample;
pub mod history;
pub mod indirect_full;
pub mod indirect_layers;
pub mod indirect_reinterleave;
pub mod linearize;
pub mod normals;
pub mod normals_deinterleave;
pub mod radiance_deinterleave;
pub mod reinterleave;
pub mod reinterleave_blur;

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::shaders::{fullscreen_vert, layered_vert};
use crate::vk::memory::Sampler;
use crate::vk::pass::{ComputePass, FullscreenPass, TwinDesc, TwinPass};
use crate::vk::pipeline::{ComputeDesc, Constants, FullscreenDesc};
use crate::vk::shader::{Program, Shader, TwinProgram};
use crate::vk::Gpu;

/// What every pass's pipelines are built with.
pub struct Builder<'a> {
    pub gpu: &'a Arc<Gpu>,
    /// Nearest, clamped: every input is read with texelFetch.
    pub sampler: &'a Arc<Sampler>,
    /// The compute passes' workgroup; None where the device cannot run them.
    pub workgroup: Option<(u32, u32)>,
}

impl Builder<'_> {
    /// A pass function as a full-screen draw into `format` and its compute twin.
    pub fn twin<P: TwinProgram>(&self, format: vk::Format, constants: Constants) -> Result<TwinPass<P>> {
        let desc = TwinDesc { vertex: &fullscreen_vert::SHADER, format, constants, sampler: Some(self.sampler), workgroup: self.workgroup };
        TwinPass::new(self.gpu, &desc)
    }

    /// A compute-only pass, or None where the device runs no compute passes.
    pub fn compute<P: Program>(&self, shader: &'static Shader, constants: Constants) -> Result<Option<ComputePass<P>>> {
        self.workgroup
            .map(|workgroup| ComputePass::new(self.gpu, &ComputeDesc { shader, workgroup, constants, sampler: Some(self.sampler) }))
            .transpose()
    }

    /// A raster-only pass drawing into `formats`.
    pub fn fullscreen<P: Program>(
        &self,
        fragment: &'static Shader,
        formats: &[vk::Format],
        constants: Constants,
    ) -> Result<FullscreenPass<P>> {
        FullscreenPass::new(self.gpu, &self.fullscreen_desc(fragment, formats, constants, false))
    }

    /// A raster-only pass drawing one triangle into every layer of its attachment, or None
    /// where the device cannot write `gl_Layer` from a vertex shader.
    pub fn layered<P: Program>(
        &self,
        fragment: &'static Shader,
        format: vk::Format,
        constants: Constants,
    ) -> Result<Option<FullscreenPass<P>>> {
        if !self.gpu.output_layer {
            return Ok(None);
        }
        FullscreenPass::new(self.gpu, &self.fullscreen_desc(fragment, &[format], constants, true)).map(Some)
    }

    fn fullscreen_desc<'a>(
        &'a self,
        fragment: &'static Shader,
        formats: &'a [vk::Format],
        constants: Constants<'a>,
        layered: bool,
    ) -> FullscreenDesc<'a> {
        FullscreenDesc {
            vertex: if layered { &layered_vert::SHADER } else { &fullscreen_vert::SHADER },
            fragment,
            color_formats: formats,
            samples: vk::SampleCountFlags::TYPE_1,
            constants,
            sampler: Some(self.sampler),
            layered,
        }
    }

    /// Refuses a shared-memory tile of `bytes` for `pass` that this device cannot hold.
    pub fn check_shared_memory(&self, pass: &str, bytes: impl Fn((u32, u32)) -> u32) -> Result<()> {
        match self.workgroup {
            Some(wg) => super::device::check_shared_memory(self.gpu, wg, pass, bytes(wg)),
            None => Ok(()),
        }
    }
}

/// A pass the stage never records where it was not built: it refuses the backends that
/// need it on such a device first (`AoStage::check_backend`).
fn built<T>(pass: &Option<T>) -> &T {
    match pass {
        Some(p) => p,
        None => unreachable!("AoStage::check_backend refuses this backend on this device"),
    }
}
