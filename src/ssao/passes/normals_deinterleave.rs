//! The fused compute schedule's deinterleave: normals reconstructed through a shared-memory
//! tile of view z, and depth and normal written straight to their layers (one thread per
//! n x n block of pixels). It replaces the normals and deinterleave passes there; the
//! full-resolution normal image is not written.

use super::{built, Builder};
use crate::error::Result;
use crate::shaders::normals_deinterleave_comp;
use crate::ssao::interleave::Interleave;
use crate::ssao::params::PassConstants;
use crate::vk::pass::ComputePass;
use crate::vk::record::Recorder;
use crate::vk::Image;

pub struct NormalsDeinterleavePass(Option<ComputePass<normals_deinterleave_comp::Program>>);

impl NormalsDeinterleavePass {
    pub fn new(b: &Builder, interleave: Interleave) -> Result<Self> {
        // Mirrors glsl/normals_deinterleave.comp: the group's blocks of R32F and an apron.
        let n = interleave.factor();
        b.check_shared_memory("the deinterleave", |(wx, wy)| (wx * n + 2) * (wy * n + 2) * 4)?;
        Ok(Self(b.compute(&normals_deinterleave_comp::SHADER, &interleave.constants())?))
    }

    pub fn record(&self, rec: &mut Recorder, view_z: &Image, (layer_z, layer_normals): (&Image, &Image), c: &PassConstants) {
        let bindings = normals_deinterleave_comp::Bindings {
            view_z_tex: view_z.sampled(),
            out_layer_z: layer_z.output(),
            out_layer_normals: layer_normals.output(),
        };
        built(&self.0).run(rec, bindings, (layer_z.extent(), 1), bytemuck::bytes_of(c));
    }
}
