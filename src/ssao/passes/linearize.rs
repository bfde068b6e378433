//! Hardware depth to linear view depth (R32F, full resolution), one MSAA sample at a time
//! into that sample's layer (a program of its own for the multisampled depth).

use super::Builder;
use crate::error::Result;
use crate::shaders::{linearize, linearize_ms};
use crate::ssao::interface::PassConstants;
use crate::ssao::interleave;
use crate::ssao::targets::VIEW_Z_FORMAT;
use crate::vk::pass::{TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::shader::Output;
use crate::vk::Image;

pub enum LinearizePass {
    Single(TwinPass<linearize::Program>),
    Multisampled(TwinPass<linearize_ms::Program>),
}

impl LinearizePass {
    pub fn new(b: &Builder, samples: u32) -> Result<Self> {
        let constants = interleave::jitter_constants();
        Ok(if samples > 1 {
            Self::Multisampled(b.twin(VIEW_Z_FORMAT, &constants)?)
        } else {
            Self::Single(b.twin(VIEW_Z_FORMAT, &constants)?)
        })
    }

    /// Sample `c.sample_index` of `depth` into `view_z`.
    pub fn record(&self, rec: &mut Recorder, units: Units, depth: &Image, view_z: Output, c: &PassConstants) {
        let push = bytemuck::bytes_of(c);
        match self {
            Self::Single(p) => p.run(rec, units, linearize::Inputs { depth_tex: depth.sampled() }, view_z, push),
            Self::Multisampled(p) => p.run(rec, units, linearize_ms::Inputs { depth_tex: depth.sampled() }, view_z, push),
        }
    }
}
