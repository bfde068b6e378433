//! Hardware depth to linear view depth (R32F, full resolution).

use super::Builder;
use crate::error::Result;
use crate::shaders::linearize;
use crate::ssao::interleave;
use crate::ssao::params::PassConstants;
use crate::ssao::targets::VIEW_Z_FORMAT;
use crate::vk::pass::{TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::Image;

pub struct LinearizePass(TwinPass<linearize::Program>);

impl LinearizePass {
    pub fn new(b: &Builder) -> Result<Self> {
        Ok(Self(b.twin(VIEW_Z_FORMAT, &interleave::jitter_constants())?))
    }

    pub fn record(&self, rec: &mut Recorder, units: Units, depth: &Image, view_z: &Image, c: &PassConstants) {
        self.0.run(rec, units, linearize::Inputs { depth_tex: depth.sampled() }, view_z.output(), bytemuck::bytes_of(c));
    }
}
