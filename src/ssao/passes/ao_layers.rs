//! The paper's method: one AO pass per layer at the layer's resolution, pass `i` reading
//! only layer `i` of the deinterleaved depth, with the jitter of the pixels it stands for
//! (with factor 4, the single entry `i`), writing layer `i` of the AO array. Each layer gets
//! its own barrier (naming that layer alone), all issued together before the first pass: the
//! passes touch disjoint layers, so nothing orders them. The raster-layered schedule draws
//! every layer pass as one instanced draw writing `gl_Layer`, and the fused compute schedule
//! runs every layer in one dispatch over z, each workgroup still reading one layer. With the
//! layer shift (`AoParams::layer_shift`) a pass takes its taps from the one layer this
//! frame's displacement names (`Interleave::tap_layer`) instead of its own.

use super::{built, Builder};
use crate::error::Result;
use crate::shaders::{ao_layer, ao_layers_batched_comp, ao_layers_layered_frag};
use crate::ssao::config::ShaderVariant;
use crate::ssao::estimator::Estimator;
use crate::ssao::interface::{far_side_constant, PassConstants, VARIANT_CONSTANT_ID};
use crate::ssao::interleave::{self, Interleave};
use crate::ssao::jitter::JitterTable;
use crate::ssao::targets::LAYER_AO_FORMAT;
use crate::vk::pass::{ComputePass, FullscreenPass, TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::Image;

/// Each layer pass's constants, `c` with its layer and, where a layer is one entry of the
/// table (the paper's case), that entry of this frame's `table` as a push constant.
pub fn layer_constants<'a>(interleave: Interleave, table: &JitterTable, c: &'a PassConstants) -> impl Iterator<Item = PassConstants> + 'a {
    let frame_table = table.for_frame(c.jitter_frame as u32);
    (0..interleave.layers()).map(move |layer| {
        let (ox, oy) = interleave.offset(layer);
        c.with_layer(layer as i32, frame_table.entry(interleave::jitter_index(ox, oy)))
    })
}

pub struct AoLayersPass {
    interleave: Interleave,
    pub estimator: Estimator,
    per_layer: TwinPass<ao_layer::Program>,
    layered: Option<FullscreenPass<ao_layers_layered_frag::Program>>,
    batched: Option<ComputePass<ao_layers_batched_comp::Program>>,
}

/// What the layer passes read: the depth layers, the far side's layers (the depth layers
/// again where the stage has none: unread), the normals (the full-resolution image for the
/// per-layer passes, the normal layers for the batched one) and the jitter texture.
pub struct LayerInputs<'a> {
    pub layer_z: &'a Image,
    pub far_z: &'a Image,
    pub normals: &'a Image,
    pub jitter: &'a Image,
}

impl AoLayersPass {
    /// `far_side`: whether the passes read the far side's layers (`AoDesc::far_side`).
    pub fn new(b: &Builder, interleave: Interleave, estimator: Estimator, (variant, far_side): (ShaderVariant, bool)) -> Result<Self> {
        let [factor, jitter_size] = interleave.constants();
        let constants =
            [factor, jitter_size, estimator.constant(), (VARIANT_CONSTANT_ID, variant.shader_bits()), far_side_constant(far_side)];
        Ok(AoLayersPass {
            interleave,
            estimator,
            per_layer: b.twin(LAYER_AO_FORMAT, &constants)?,
            layered: b.layered(&ao_layers_layered_frag::SHADER, LAYER_AO_FORMAT, &constants)?,
            batched: b.compute(&ao_layers_batched_comp::SHADER, &constants)?,
        })
    }

    /// One pass per layer. `table`: the jitter a pass of a one-entry layer gets as a push
    /// constant. `c`: the constants for this pass's interleave.
    pub fn record_per_layer(&self, rec: &mut Recorder, units: Units, i: &LayerInputs, out: &Image, table: &JitterTable, c: &PassConstants) {
        let shift = c.layer_shift(self.interleave);
        let bound: Vec<_> = (0..self.interleave.layers())
            .map(|layer| {
                let tap = self.interleave.tap_layer(layer, shift).0;
                let inputs = ao_layer::Inputs {
                    layer_z_tex: i.layer_z.sampled_layer(layer),
                    normal_tex: i.normals.sampled(),
                    jitter_tex: i.jitter.sampled(),
                    tap_z_tex: i.layer_z.sampled_layer(tap),
                    tap_far_tex: i.far_z.sampled_layer(tap),
                };
                self.per_layer.prepare(rec, units, inputs, out.output_layer(layer))
            })
            .collect();
        rec.flush();
        for (layer, (b, constants)) in bound.iter().zip(layer_constants(self.interleave, table, c)).enumerate() {
            rec.detail_scope(&format!("ao layer {layer:02}"), |rec| self.per_layer.record(rec, b, bytemuck::bytes_of(&constants)));
        }
    }

    /// Every layer in one instanced draw into the layered AO array (one barrier for it all).
    pub fn record_layered(&self, rec: &mut Recorder, i: &LayerInputs, out: &Image, c: &PassConstants) {
        let bindings = ao_layers_layered_frag::Bindings {
            layer_z_array: i.layer_z.sampled(),
            normal_tex: i.normals.sampled(),
            jitter_tex: i.jitter.sampled(),
            far_z_array: i.far_z.sampled(),
        };
        built(&self.layered).run(rec, bindings, &[out.output()], bytemuck::bytes_of(c));
    }

    /// Every layer in one compute dispatch (z = layer), the normals deinterleaved too.
    pub fn record_batched(&self, rec: &mut Recorder, i: &LayerInputs, out: &Image, c: &PassConstants) {
        let bindings = ao_layers_batched_comp::Bindings {
            layer_z_array: i.layer_z.sampled(),
            layer_normals: i.normals.sampled(),
            jitter_tex: i.jitter.sampled(),
            far_z_array: i.far_z.sampled(),
            out_layers: out.output(),
        };
        built(&self.batched).run(rec, bindings, (out.extent(), self.interleave.layers()), bytemuck::bytes_of(c));
    }
}
