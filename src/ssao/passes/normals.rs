//! Normals reconstructed from linear depth, written once (RGBA8, N * 0.5 + 0.5) for the
//! 16 layer passes to share.

use std::sync::Arc;

use super::{Pass, Recorder};
use crate::error::Result;
use crate::ssao::params::PassConstants;
use crate::ssao::targets::NORMAL_FORMAT;
use crate::vk::{shaders, Gpu, Image};

pub struct NormalsPass(Pass);

impl NormalsPass {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Self> {
        Ok(Self(Pass::new(gpu, "normals", (shaders::NORMALS_FRAG, shaders::NORMALS_COMP), 1, NORMAL_FORMAT)?))
    }

    pub fn record(&self, rec: &mut Recorder, view_z: &Image, normals: &Image, c: &PassConstants) {
        rec.prepare(&[view_z], &[normals]);
        self.0.run_into(rec, normals, &[rec.input(view_z.view)], c);
    }
}
