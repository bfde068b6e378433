//! Linear depth into the layers, in the paper's shape: draws of up to 8 colour attachments,
//! each a single-layer view of the array (factor 4: draw 0 writes layers 0-7, draw 1 layers
//! 8-15), or in compute one dispatch per draw, one thread per layer texel writing that
//! draw's layers. (The fused compute schedule deinterleaves in `normals_deinterleave`.)

use super::{built, Builder};
use crate::error::{Error, Result};
use crate::shaders::{deinterleave_comp, deinterleave_frag};
use crate::ssao::interface::PassConstants;
use crate::ssao::interleave::Interleave;
use crate::ssao::targets::LAYER_Z_FORMAT;
use crate::vk::pass::{ComputePass, FullscreenPass, Units};
use crate::vk::record::Recorder;
use crate::vk::shader::{Read, Shader};
use crate::vk::Image;

pub struct DeinterleavePass {
    interleave: Interleave,
    raster: FullscreenPass<deinterleave_frag::Program>,
    compute: Option<ComputePass<deinterleave_comp::Program>>,
}

/// The variant of a program built for `attachments` layers per draw.
fn variant(shader: Option<&'static Shader>, attachments: u32) -> Result<&'static Shader> {
    shader.ok_or_else(|| Error::Internal(format!("build.rs made no deinterleave variant for {attachments} attachments")))
}

impl DeinterleavePass {
    pub fn new(b: &Builder, interleave: Interleave) -> Result<Self> {
        let (per_draw, _) = interleave.draws();
        let constants = interleave.constants();
        let formats = vec![LAYER_Z_FORMAT; per_draw as usize];
        Ok(DeinterleavePass {
            interleave,
            raster: b.fullscreen(variant(deinterleave_frag::variant(per_draw), per_draw)?, &formats, &constants)?,
            compute: b.compute(variant(deinterleave_comp::variant(per_draw), per_draw)?, &constants)?,
        })
    }

    /// `c`: the constants for this pass's interleave.
    pub fn record(&self, rec: &mut Recorder, units: Units, view_z: Read, layers: &Image, c: &PassConstants) {
        let (per_draw, draws) = self.interleave.draws();
        let firsts = (0..draws).map(|d| d * per_draw);
        match units {
            Units::Raster => {
                // Every draw's barriers at once, then the draws.
                let bound: Vec<_> = firsts
                    .clone()
                    .map(|first| {
                        let outputs: Vec<_> = (first..first + per_draw).map(|l| layers.output_layer(l)).collect();
                        (first, self.raster.prepare(rec, deinterleave_frag::Bindings { view_z_tex: view_z }, &outputs))
                    })
                    .collect();
                rec.flush();
                for (first, b) in &bound {
                    self.raster.draw(rec, b, bytemuck::bytes_of(&c.with_layer(*first as i32, c.jitter)));
                }
            }
            Units::Compute => {
                // Each dispatch writes its own layers of the one array view: declared once.
                let compute = built(&self.compute);
                let bindings = deinterleave_comp::Bindings { view_z_tex: view_z, out_layers: layers.output() };
                let bound = compute.prepare(rec, bindings, layers.extent());
                rec.flush();
                for first in firsts {
                    compute.dispatch(rec, &bound, 1, bytemuck::bytes_of(&c.with_layer(first as i32, c.jitter)));
                }
            }
        }
    }
}
