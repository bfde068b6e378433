//! Hardware depth to linear view depth (R32F, full resolution).

use std::sync::Arc;

use super::{Pass, Recorder};
use crate::error::Result;
use crate::ssao::params::PassConstants;
use crate::ssao::targets::VIEW_Z_FORMAT;
use crate::vk::{shaders, Gpu, Image};

pub struct LinearizePass(Pass);

impl LinearizePass {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Self> {
        Ok(Self(Pass::new(gpu, "linearize", (shaders::LINEARIZE_FRAG, shaders::LINEARIZE_COMP), 1, VIEW_Z_FORMAT)?))
    }

    pub fn record(&self, rec: &mut Recorder, depth: &Image, view_z: &Image, c: &PassConstants) {
        rec.prepare(&[depth], &[view_z]);
        self.0.run_into(rec, view_z, &[rec.input(depth.view)], c);
    }
}
