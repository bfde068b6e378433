//! The paper's method: 16 quarter-resolution AO passes, pass `i` reading only layer `i` of
//! the deinterleaved depth with the single jitter value `i`, writing layer `i` of the AO
//! array. Each layer gets its own barrier (naming that layer alone), all issued together
//! before the first pass: the passes touch disjoint layers, so nothing orders them.

use std::sync::Arc;

use super::{FullscreenPass, Recorder};
use crate::error::Result;
use crate::ssao::jitter::JitterTable;
use crate::ssao::params::PassConstants;
use crate::ssao::targets::{LAYERS, LAYER_AO_FORMAT};
use crate::vk::sync::State;
use crate::vk::{shaders, Gpu, Image};

pub struct AoLayersPass(FullscreenPass);

impl AoLayersPass {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Self> {
        Ok(Self(FullscreenPass::new(gpu, "ao layer", shaders::AO_LAYER_FRAG, 2, &[LAYER_AO_FORMAT])?))
    }

    pub fn record(&self, rec: &mut Recorder, layer_z: &Image, normals: &Image, layer_ao: &Image, jitter: &JitterTable, c: &PassConstants) {
        rec.barriers.each_layer(layer_z, 0..LAYERS, State::FragmentSampled, false);
        rec.barriers.each_layer(layer_ao, 0..LAYERS, State::ColorAttachment, true);
        rec.prepare(&[normals], &[]);
        for layer in 0..LAYERS {
            let constants = c.with_layer(layer as i32, jitter[layer as usize]);
            let inputs = [rec.input(layer_z.layer_view(layer)), rec.input(normals.view)];
            rec.detail_scope(&format!("ao layer {layer:02}"), |rec| {
                self.0.draw(rec, &[layer_ao.layer_view(layer)], layer_ao.extent(), &inputs, &constants);
            });
        }
    }
}
