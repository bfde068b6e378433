//! The radiance the one-bounce gather reads, into the layers as the depth goes (draws of up
//! to 8 colour attachments, each a single-layer view of the array): the layer passes'
//! taps then read their radiance from the same texels of the same layer as their depth.

use super::Builder;
use crate::error::{Error, Result};
use crate::shaders::deinterleave_radiance_frag;
use crate::ssao::interface::PassConstants;
use crate::ssao::interleave::Interleave;
use crate::ssao::targets::INDIRECT_FORMAT;
use crate::vk::pass::FullscreenPass;
use crate::vk::record::Recorder;
use crate::vk::shader::Read;
use crate::vk::Image;

pub struct RadianceDeinterleavePass {
    interleave: Interleave,
    raster: FullscreenPass<deinterleave_radiance_frag::Program>,
}

impl RadianceDeinterleavePass {
    pub fn new(b: &Builder, interleave: Interleave) -> Result<Self> {
        let (per_draw, _) = interleave.draws();
        let shader = deinterleave_radiance_frag::variant(per_draw)
            .ok_or_else(|| Error::Internal(format!("build.rs made no radiance deinterleave for {per_draw} attachments")))?;
        let formats = vec![INDIRECT_FORMAT; per_draw as usize];
        Ok(RadianceDeinterleavePass { interleave, raster: b.fullscreen(shader, &formats, &interleave.constants())? })
    }

    /// `c`: the constants for this pass's interleave.
    pub fn record(&self, rec: &mut Recorder, radiance: Read, layers: &Image, c: &PassConstants) {
        let (per_draw, draws) = self.interleave.draws();
        // Every draw's barriers at once, then the draws.
        let bound: Vec<_> = (0..draws)
            .map(|d| {
                let first = d * per_draw;
                let outputs: Vec<_> = (first..first + per_draw).map(|l| layers.output_layer(l)).collect();
                (first, self.raster.prepare(rec, deinterleave_radiance_frag::Bindings { radiance_tex: radiance }, &outputs))
            })
            .collect();
        rec.flush();
        for (first, b) in &bound {
            self.raster.draw(rec, b, bytemuck::bytes_of(&c.with_layer(*first as i32, c.jitter)));
        }
    }
}
