//! The paper's method: 16 quarter-resolution AO passes, pass `i` reading only layer `i` of
//! the deinterleaved depth with the single jitter value `i`, writing layer `i` of the AO
//! array. Each layer gets its own barrier (naming that layer alone), all issued together
//! before the first pass: the passes touch disjoint layers, so nothing orders them.

use std::sync::Arc;

use super::{Pass, Recorder};
use crate::error::Result;
use crate::ssao::jitter::JitterTable;
use crate::ssao::params::{Backend, PassConstants};
use crate::ssao::targets::{LAYERS, LAYER_AO_FORMAT};
use crate::vk::pipeline::Descriptor;
use crate::vk::{shaders, Gpu, Image};

pub struct AoLayersPass {
    per_layer: Pass,
    /// The compute default: every layer in one dispatch (z = layer), each workgroup still
    /// reading one layer with one jitter (and the layer's normals).
    batched: Pass,
}

impl AoLayersPass {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Self> {
        Ok(AoLayersPass {
            per_layer: Pass::new(gpu, "ao layer", (shaders::AO_LAYER_FRAG, shaders::AO_LAYER_COMP), 2, LAYER_AO_FORMAT)?,
            batched: Pass::compute_only(gpu, "ao layers batched", shaders::AO_LAYERS_BATCHED_COMP, 3)?,
        })
    }

    /// `normals`: the full-resolution normal image, or on the compute default (batched)
    /// the normal layers. `jitter_texture`: the 4x4 table as a texture, read by the
    /// batched dispatch.
    pub fn record(
        &self,
        rec: &mut Recorder,
        (layer_z, normals): (&Image, &Image),
        layer_ao: &Image,
        (jitter, jitter_texture): (&JitterTable, Descriptor),
        c: &PassConstants,
    ) {
        let (r, w) = (rec.read_state(), rec.write_state());
        rec.barriers.each_layer(layer_z, 0..LAYERS, r, false);
        rec.barriers.each_layer(layer_ao, 0..LAYERS, w, true);
        rec.prepare(&[normals], &[]);
        if rec.backend == Backend::Compute {
            let inputs = [rec.input(layer_z.view), rec.input(normals.view), jitter_texture];
            self.batched.dispatch(rec, &[layer_ao.view], (layer_ao.extent(), LAYERS), &inputs, c);
            return;
        }
        for layer in 0..LAYERS {
            let constants = c.with_layer(layer as i32, jitter[layer as usize]);
            let inputs = [rec.input(layer_z.layer_view(layer)), rec.input(normals.view)];
            let out = layer_ao.layer_view(layer);
            rec.detail_scope(&format!("ao layer {layer:02}"), |rec| {
                self.per_layer.run(rec, (&[out], out), layer_ao.extent(), &inputs, &constants);
            });
        }
    }
}
