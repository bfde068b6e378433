//! The bitmask's layer passes with one bounce gathered beside the AO: pass `i` reads layer
//! `i` of the depth (its taps the tap layer's, as `ao_layers`) and the same texels of the
//! radiance layers, and writes layer `i` of the AO array and of the indirect array (two
//! attachments). Raster, one pass per layer, the paper's shape.

use super::Builder;
use crate::error::Result;
use crate::shaders::ao_layer_indirect_frag as program;
use crate::ssao::estimator::Estimator;
use crate::ssao::interface::{far_side_constant, PassConstants, VARIANT_CONSTANT_ID};
use crate::ssao::interleave::Interleave;
use crate::ssao::jitter::JitterTable;
use crate::ssao::passes::ao_layers::{layer_constants, LayerInputs};
use crate::ssao::targets::{INDIRECT_FORMAT, LAYER_AO_FORMAT};
use crate::ssao::config::ShaderVariant;
use crate::vk::pass::FullscreenPass;
use crate::vk::record::Recorder;
use crate::vk::Image;

pub struct IndirectLayersPass {
    interleave: Interleave,
    pass: FullscreenPass<program::Program>,
}

impl IndirectLayersPass {
    pub fn new(b: &Builder, interleave: Interleave, (variant, far_side): (ShaderVariant, bool)) -> Result<Self> {
        let [factor, jitter_size] = interleave.constants();
        let constants =
            [factor, jitter_size, Estimator::Bitmask.constant(), (VARIANT_CONSTANT_ID, variant.shader_bits()), far_side_constant(far_side)];
        Ok(IndirectLayersPass { interleave, pass: b.fullscreen(&program::SHADER, &[LAYER_AO_FORMAT, INDIRECT_FORMAT], &constants)? })
    }

    /// One pass per layer, into `out` (the AO layers, the indirect layers); `radiance`: the
    /// radiance layers. `table`: the jitter a pass of a one-entry layer gets as a push
    /// constant; `c`: the constants for this pass's interleave.
    pub fn record(
        &self,
        rec: &mut Recorder,
        (i, radiance): (&LayerInputs, &Image),
        (ao, indirect): (&Image, &Image),
        table: &JitterTable,
        c: &PassConstants,
    ) {
        let shift = c.layer_shift(self.interleave);
        let bound: Vec<_> = (0..self.interleave.layers())
            .map(|layer| {
                let tap = self.interleave.tap_layer(layer, shift).0;
                let bindings = program::Bindings {
                    layer_z_tex: i.layer_z.sampled_layer(layer),
                    normal_tex: i.normals.sampled(),
                    jitter_tex: i.jitter.sampled(),
                    tap_z_tex: i.layer_z.sampled_layer(tap),
                    tap_far_tex: i.far_z.sampled_layer(tap),
                    tap_radiance_tex: radiance.sampled_layer(tap),
                };
                self.pass.prepare(rec, bindings, &[ao.output_layer(layer), indirect.output_layer(layer)])
            })
            .collect();
        rec.flush();
        for (layer, (b, constants)) in bound.iter().zip(layer_constants(self.interleave, table, c)).enumerate() {
            rec.detail_scope(&format!("ao layer {layer:02}"), |rec| self.pass.draw(rec, b, bytemuck::bytes_of(&constants)));
        }
    }
}
