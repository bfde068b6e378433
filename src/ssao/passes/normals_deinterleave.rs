//! The compute default's deinterleave: normals reconstructed through a shared-memory tile
//! of view z, and depth and normal written straight to their layers (one thread per 4x4
//! block). It replaces the normals and deinterleave passes there; the full-resolution
//! normal image is not written.

use std::sync::Arc;

use super::{Pass, Recorder};
use crate::error::Result;
use crate::ssao::params::PassConstants;
use crate::vk::{shaders, Gpu, Image};

pub struct NormalsDeinterleavePass(Pass);

impl NormalsDeinterleavePass {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Self> {
        // Mirrors glsl/normals_deinterleave.comp: the group's 4x4 blocks of R32F and an apron.
        let (wx, wy) = gpu.workgroup;
        super::check_shared_memory(gpu, "the deinterleave", (wx * 4 + 2) * (wy * 4 + 2) * 4)?;
        Ok(Self(Pass::compute_writing(gpu, "normals + deinterleave", shaders::NORMALS_DEINTERLEAVE_COMP, 1, 2)?))
    }

    pub fn record(&self, rec: &mut Recorder, view_z: &Image, (layer_z, layer_normals): (&Image, &Image), c: &PassConstants) {
        rec.prepare(&[view_z], &[layer_z, layer_normals]);
        self.0.dispatch(rec, &[layer_z.view, layer_normals.view], (layer_z.extent(), 1), &[rec.input(view_z.view)], c);
    }
}
