//! Linear depth into 16 quarter-resolution layers: two draws of 8 colour attachments, each
//! attachment a single-layer view of the array (draw 0: layers 0-7, draw 1: 8-15).

use std::sync::Arc;

use super::{FullscreenPass, Recorder};
use crate::error::Result;
use crate::ssao::params::PassConstants;
use crate::ssao::targets::LAYER_Z_FORMAT;
use crate::vk::{shaders, Gpu, Image};

pub struct DeinterleavePass(FullscreenPass);

impl DeinterleavePass {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Self> {
        Ok(Self(FullscreenPass::new(gpu, "deinterleave", shaders::DEINTERLEAVE_FRAG, 1, &[LAYER_Z_FORMAT; 8])?))
    }

    pub fn record(&self, rec: &mut Recorder, view_z: &Image, layers: &Image, c: &PassConstants) {
        rec.prepare(&[view_z], &[layers]);
        for first in [0u32, 8] {
            let views: Vec<_> = (first..first + 8).map(|l| layers.layer_view(l)).collect();
            self.0.draw(rec, &views, layers.extent(), &[rec.input(view_z.view)], &c.with_layer(first as i32, c.jitter));
        }
    }
}
