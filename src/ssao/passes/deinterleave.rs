//! Linear depth into 16 quarter-resolution layers, in the paper's shape: two draws of 8
//! colour attachments, each a single-layer view of the array (draw 0: layers 0-7, draw 1:
//! 8-15), or in compute two dispatches of one thread per quarter-resolution texel writing
//! 8 layers each. (The compute default deinterleaves in `normals_deinterleave` instead.)

use std::sync::Arc;

use super::{Pass, Recorder};
use crate::error::Result;
use crate::ssao::params::PassConstants;
use crate::ssao::targets::LAYER_Z_FORMAT;
use crate::vk::{shaders, Gpu, Image};

pub struct DeinterleavePass {
    raster: super::FullscreenPass,
    compute: Pass,
}

impl DeinterleavePass {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Self> {
        Ok(DeinterleavePass {
            raster: super::FullscreenPass::new(gpu, "deinterleave", shaders::DEINTERLEAVE_FRAG, 1, &[LAYER_Z_FORMAT; 8])?,
            compute: Pass::compute_only(gpu, "deinterleave 8 layers", shaders::DEINTERLEAVE_8_COMP, 1)?,
        })
    }

    pub fn record(&self, rec: &mut Recorder, view_z: &Image, layers: &Image, c: &PassConstants) {
        rec.prepare(&[view_z], &[layers]);
        let input = [rec.input(view_z.view)];
        for first in [0u32, 8] {
            let constants = c.with_layer(first as i32, c.jitter);
            if rec.backend.is_compute() {
                self.compute.dispatch(rec, &[layers.view], (layers.extent(), 1), &input, &constants);
            } else {
                let views: Vec<_> = (first..first + 8).map(|l| layers.layer_view(l)).collect();
                self.raster.draw(rec, &views, layers.extent(), &input, &constants);
            }
        }
    }
}
