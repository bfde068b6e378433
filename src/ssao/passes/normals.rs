//! The full-resolution normals of one sample, written once (RGBA8, N * 0.5 + 0.5) for the
//! layer passes to share: reconstructed from linear depth, or, with G-buffer normals and
//! MSAA, that sample of the multisampled G-buffer. With G-buffer normals and one sample the
//! depth pre-pass has written them already, and there is no pass.

use super::Builder;
use crate::error::Result;
use crate::shaders::{gbuffer_sample, normals};
use crate::ssao::config::Normals;
use crate::ssao::interface::PassConstants;
use crate::ssao::interleave;
use crate::ssao::targets::NORMAL_FORMAT;
use crate::vk::pass::{TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::shader::Read;
use crate::vk::Image;

pub enum NormalsPass {
    FromDepth(TwinPass<normals::Program>),
    FromGbufferSample(TwinPass<gbuffer_sample::Program>),
    /// The depth pre-pass writes them.
    None,
}

/// Where a frame's normals come from: its linear depth (that sample's) and, with G-buffer
/// normals and MSAA, the multisampled G-buffer.
#[derive(Clone, Copy)]
pub struct NormalsInputs<'a> {
    pub view_z: Read<'a>,
    pub gbuffer: Option<&'a Image>,
}

impl NormalsPass {
    pub fn new(b: &Builder, normals: Normals, samples: u32) -> Result<Self> {
        let constants = interleave::jitter_constants();
        Ok(match (normals, samples) {
            (Normals::Depth, _) => NormalsPass::FromDepth(b.twin(NORMAL_FORMAT, &constants)?),
            (Normals::Gbuffer, 1) => NormalsPass::None,
            (Normals::Gbuffer, _) => NormalsPass::FromGbufferSample(b.twin(NORMAL_FORMAT, &constants)?),
        })
    }

    /// The timer scope of the pass; None where there is none.
    pub fn scope(&self) -> Option<&'static str> {
        match self {
            NormalsPass::FromDepth(_) => Some("normals"),
            NormalsPass::FromGbufferSample(_) => Some("g-buffer sample"),
            NormalsPass::None => None,
        }
    }

    /// Writes `normals` for sample `c.sample_index`.
    pub fn record(&self, rec: &mut Recorder, units: Units, inputs: NormalsInputs, normals: &Image, c: &PassConstants) {
        let push = bytemuck::bytes_of(c);
        match (self, inputs.gbuffer) {
            (NormalsPass::FromDepth(p), _) => p.run(rec, units, normals::Inputs { view_z_tex: inputs.view_z }, normals.output(), push),
            (NormalsPass::FromGbufferSample(p), Some(g)) => {
                p.run(rec, units, gbuffer_sample::Inputs { normals_tex: g.sampled() }, normals.output(), push)
            }
            (NormalsPass::FromGbufferSample(_), None) => unreachable!("the renderer makes a multisampled G-buffer with this pass"),
            (NormalsPass::None, _) => {}
        }
    }
}
