//! Normals reconstructed from linear depth, written once (RGBA8, N * 0.5 + 0.5) for the
//! layer passes to share.

use super::Builder;
use crate::error::Result;
use crate::shaders::normals;
use crate::ssao::interleave;
use crate::ssao::params::PassConstants;
use crate::ssao::targets::NORMAL_FORMAT;
use crate::vk::pass::{TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::Image;

pub struct NormalsPass(TwinPass<normals::Program>);

impl NormalsPass {
    pub fn new(b: &Builder) -> Result<Self> {
        Ok(Self(b.twin(NORMAL_FORMAT, &interleave::jitter_constants())?))
    }

    pub fn record(&self, rec: &mut Recorder, units: Units, view_z: &Image, normals: &Image, c: &PassConstants) {
        self.0.run(rec, units, normals::Inputs { view_z_tex: view_z.sampled() }, normals.output(), bytemuck::bytes_of(c));
    }
}
