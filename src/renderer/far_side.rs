//! What the far-side pass found behind each pixel: the AO stage takes it where it lies
//! behind the front within the radius, and its thickness elsewhere. How often each
//! case occurs says how much of a scene the measured thickness reaches.

use crate::error::Result;
use crate::vk::readback;

use super::Renderer;

/// The covered pixels of one frame by what lies behind their front.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct FarSideCases {
    /// A back face within the limit (the radius): the thickness measured.
    pub measured: usize,
    /// The back face at the front itself: an open surface seen from behind, or a single
    /// plane (both faces one triangle).
    pub at_front: usize,
    /// Past the limit: another surface's back (a wall behind a panel standing free), or
    /// nothing (the far plane).
    pub beyond: usize,
}

impl FarSideCases {
    /// The cases of `view_z` against `far_z` (linear, the same pixels), the pixels at
    /// `background` (nothing drawn) left out; `limit` in view units.
    pub fn of(view_z: &[f32], far_z: &[f32], background: f32, limit: f32) -> FarSideCases {
        let mut cases = FarSideCases::default();
        for (&z, &far) in view_z.iter().zip(far_z).filter(|(&z, _)| z < background) {
            match far - z {
                d if d <= 0.0 => cases.at_front += 1,
                d if d <= limit => cases.measured += 1,
                _ => cases.beyond += 1,
            }
        }
        cases
    }

    /// The covered pixels.
    pub fn covered(&self) -> usize {
        self.measured + self.at_front + self.beyond
    }

    /// Each case's share of the covered pixels, in percent.
    pub fn shares(&self) -> [f64; 3] {
        let n = self.covered().max(1) as f64;
        [self.measured, self.at_front, self.beyond].map(|c| 100.0 * c as f64 / n)
    }
}

impl std::fmt::Display for FarSideCases {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [measured, at_front, beyond] = self.shares();
        write!(f, "{measured:.1}% measured, {at_front:.1}% at the front (open surfaces), {beyond:.1}% past the limit or none")
    }
}

impl Renderer {
    /// The last frame's far-side cases (sample 0), with the limit `limit` in view units
    /// (the frame's radius, `AoParams::effective_radius`) and `background` the linear depth where nothing was drawn; None where the
    /// renderer draws no far side.
    pub fn far_side_cases(&self, background: f32, limit: f32) -> Result<Option<FarSideCases>> {
        let Some(far_z) = self.targets().full.far_z.as_ref() else { return Ok(None) };
        let view_z = readback::read_f32(&self.gpu, &self.pool, self.targets().full.view_z(), 0)?;
        let far_z = readback::read_f32(&self.gpu, &self.pool, far_z, 0)?;
        Ok(Some(FarSideCases::of(&view_z, &far_z, background, limit)))
    }
}
