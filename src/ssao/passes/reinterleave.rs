//! The 16 AO layers back to full resolution, paired with view depth for the blur.

use std::sync::Arc;

use super::{Pass, Recorder};
use crate::error::Result;
use crate::ssao::params::PassConstants;
use crate::ssao::targets::AO_Z_FORMAT;
use crate::vk::{shaders, Gpu, Image};

pub struct ReinterleavePass(Pass);

impl ReinterleavePass {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Self> {
        Ok(Self(Pass::new(gpu, "reinterleave", (shaders::REINTERLEAVE_FRAG, shaders::REINTERLEAVE_COMP), 2, AO_Z_FORMAT)?))
    }

    pub fn record(&self, rec: &mut Recorder, layer_ao: &Image, view_z: &Image, out: &Image, c: &PassConstants) {
        rec.prepare(&[layer_ao, view_z], &[out]);
        self.0.run_into(rec, out, &[rec.input(layer_ao.view), rec.input(view_z.view)], c);
    }
}
