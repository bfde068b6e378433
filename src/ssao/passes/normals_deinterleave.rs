//! The compute default's deinterleave: normals reconstructed through a shared-memory tile
//! of view z, and depth and normal written straight to their layers (one dispatch over
//! the full-resolution pixels, rounded up to whole 4x4 blocks). It replaces the normals
//! and deinterleave passes there; the full-resolution normal image is not written.

use std::sync::Arc;

use ash::vk;

use super::{Pass, Recorder};
use crate::error::Result;
use crate::ssao::params::PassConstants;
use crate::vk::{shaders, Gpu, Image};

pub struct NormalsDeinterleavePass(Pass);

impl NormalsDeinterleavePass {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Self> {
        Ok(Self(Pass::compute_writing(gpu, "normals + deinterleave", shaders::NORMALS_DEINTERLEAVE_COMP, 1, 2)?))
    }

    pub fn record(&self, rec: &mut Recorder, view_z: &Image, (layer_z, layer_normals): (&Image, &Image), c: &PassConstants) {
        rec.prepare(&[view_z], &[layer_z, layer_normals]);
        let blocks = layer_z.extent();
        let extent = vk::Extent2D { width: blocks.width * 4, height: blocks.height * 4 };
        self.0.dispatch(rec, &[layer_z.view, layer_normals.view], (extent, 1), &[rec.input(view_z.view)], c);
    }
}
