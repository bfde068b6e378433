//! The fused compute schedule's deinterleave: depth and normal written straight to their
//! layers (one thread per n x n block of pixels), the normals reconstructed through a
//! shared-memory tile of view z or read from the G-buffer. It replaces the normals and
//! deinterleave passes there; with reconstructed normals the full-resolution normal image
//! is not written.

use super::{built, Builder};
use crate::error::Result;
use crate::shaders::{gbuffer_deinterleave_comp, normals_deinterleave_comp};
use crate::ssao::config::Normals;
use crate::ssao::interface::PassConstants;
use crate::ssao::interleave::Interleave;
use crate::vk::pass::ComputePass;
use crate::vk::record::Recorder;
use crate::vk::shader::Read;
use crate::vk::Image;

pub enum NormalsDeinterleavePass {
    Reconstructed(Option<ComputePass<normals_deinterleave_comp::Program>>),
    Gbuffer(Option<ComputePass<gbuffer_deinterleave_comp::Program>>),
}

impl NormalsDeinterleavePass {
    pub fn new(b: &Builder, interleave: Interleave, normals: Normals) -> Result<Self> {
        let constants = interleave.constants();
        Ok(match normals {
            Normals::Depth => {
                // Mirrors glsl/normals_deinterleave.comp: the group's blocks of R32F and an apron.
                let n = interleave.factor();
                b.check_shared_memory("the deinterleave", |(wx, wy)| (wx * n + 2) * (wy * n + 2) * 4)?;
                Self::Reconstructed(b.compute(&normals_deinterleave_comp::SHADER, &constants)?)
            }
            Normals::Gbuffer => Self::Gbuffer(b.compute(&gbuffer_deinterleave_comp::SHADER, &constants)?),
        })
    }

    /// The timer scope of the pass.
    pub fn scope(&self) -> &'static str {
        match self {
            Self::Reconstructed(_) => "normals + deinterleave",
            Self::Gbuffer(_) => "deinterleave z + normals",
        }
    }

    /// `normals`: the full-resolution G-buffer normals (read where the pass was built for
    /// them).
    pub fn record(
        &self,
        rec: &mut Recorder,
        (view_z, normals): (Read, Read),
        (layer_z, layer_normals): (&Image, &Image),
        c: &PassConstants,
    ) {
        let (groups, push) = ((layer_z.extent(), 1), bytemuck::bytes_of(c));
        match self {
            Self::Reconstructed(p) => {
                let bindings = normals_deinterleave_comp::Bindings {
                    view_z_tex: view_z,
                    out_layer_z: layer_z.output(),
                    out_layer_normals: layer_normals.output(),
                };
                built(p).run(rec, bindings, groups, push);
            }
            Self::Gbuffer(p) => {
                let bindings = gbuffer_deinterleave_comp::Bindings {
                    view_z_tex: view_z,
                    normals_tex: normals,
                    out_layer_z: layer_z.output(),
                    out_layer_normals: layer_normals.output(),
                };
                built(p).run(rec, bindings, groups, push);
            }
        }
    }
}
