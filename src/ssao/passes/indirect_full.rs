//! The full-resolution twin of the one-bounce gather: the bitmask's full-resolution pass
//! (`ao_full`, the mode's layout by its specialisation constants) reading each tap's
//! radiance at its pixel, writing (AO, z) and the indirect light (two attachments). Raster.

use super::Builder;
use crate::error::Result;
use crate::shaders::{ao_full_gbuffer_indirect_frag as gbuffer, ao_full_indirect_frag as reconstructed};
use crate::ssao::config::Normals;
use crate::ssao::estimator::Estimator;
use crate::ssao::interface::{far_side_constant, PassConstants};
use crate::ssao::mode::Layout;
use crate::ssao::passes::ao_full::FullResInputs;
use crate::ssao::targets::{AO_Z_FORMAT, INDIRECT_FORMAT};
use crate::vk::pass::FullscreenPass;
use crate::vk::record::Recorder;
use crate::vk::shader::{Output, Read};

enum Program {
    Reconstructed(FullscreenPass<reconstructed::Program>),
    Gbuffer(FullscreenPass<gbuffer::Program>),
}

pub struct IndirectFullPass {
    pub layout: Layout,
    pass: Program,
}

impl IndirectFullPass {
    /// `layout`: a full-resolution layout; `far_side`: whether it reads the far side.
    pub fn new(b: &Builder, layout: Layout, (normals, far_side): (Normals, bool)) -> Result<Self> {
        let mut constants = layout.constants();
        constants.extend([Estimator::Bitmask.constant(), far_side_constant(far_side)]);
        let formats = [AO_Z_FORMAT, INDIRECT_FORMAT];
        let pass = match normals {
            Normals::Depth => Program::Reconstructed(b.fullscreen(&reconstructed::SHADER, &formats, &constants)?),
            Normals::Gbuffer => Program::Gbuffer(b.fullscreen(&gbuffer::SHADER, &formats, &constants)?),
        };
        Ok(IndirectFullPass { layout, pass })
    }

    /// Into `out` ((AO, z), indirect), the taps' radiance from `radiance`.
    pub fn record(&self, rec: &mut Recorder, (i, radiance): (&FullResInputs, Read), out: [Output; 2], c: &PassConstants) {
        let push = bytemuck::bytes_of(c);
        let (view_z_tex, jitter_tex, tap_z_tex, far_z_tex) = (i.view_z, i.jitter.sampled(), i.taps, i.far_z);
        match &self.pass {
            Program::Reconstructed(p) => {
                p.run(rec, reconstructed::Bindings { view_z_tex, jitter_tex, tap_z_tex, far_z_tex, radiance_tex: radiance }, &out, push)
            }
            Program::Gbuffer(p) => {
                let bindings =
                    gbuffer::Bindings { view_z_tex, jitter_tex, tap_z_tex, far_z_tex, normals_tex: i.normals, radiance_tex: radiance };
                p.run(rec, bindings, &out, push);
            }
        }
    }
}
