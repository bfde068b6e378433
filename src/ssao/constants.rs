//! A frame's push constants (`PassConstants`, declared with the shader interface): what
//! every pass of the stage is told, computed once per frame and varied per pass.

use super::estimator::Estimator;
use super::interface::{
    PassConstants, FLAGS_MIP_SHIFT, FLAGS_SAMPLES_SHIFT, FLAGS_TAP_SHIFT, FLAG_FINITE_FAR, FLAG_LAYER_SHIFT, FLAG_LINEAR_DEPTH, FLAG_ORTHO,
    FLAG_RANDOMIZE, FLAG_STANDARD_Z,
};
use super::interleave::Interleave;
use super::params::{AoParams, GpuParameters};
use crate::projection::{DepthDesc, Projection, ZConvention};

impl PassConstants {
    /// The constants of a `width` x `height` frame whose depth `depth` came from
    /// `projection`.
    pub fn new(params: &AoParams, (projection, depth): (&Projection, &DepthDesc), width: u32, height: u32) -> PassConstants {
        let (w, h) = (width as f32, height as f32);
        let tan_y = projection.half_extent_y();
        let flag = |on: bool, f: i32| if on { f } else { 0 };
        let flags = flag(params.randomize, FLAG_RANDOMIZE)
            | flag(projection.is_orthographic(), FLAG_ORTHO)
            | flag(depth.z == ZConvention::Standard, FLAG_STANDARD_Z)
            | flag(projection.finite_far(), FLAG_FINITE_FAR)
            | flag(depth.format.is_linear(), FLAG_LINEAR_DEPTH)
            | flag(params.layer_shift, FLAG_LAYER_SHIFT);
        let r = params.effective_radius();
        let estimator = match params.estimator {
            Estimator::Disk => [-1.0 / (r * r), params.bias, 1.0 / (1.0 - params.bias), 0.0],
            Estimator::Gtao => [-1.0 / (r * params.falloff_range), 1.0 / params.falloff_range, 1.0 + params.thin_occluder, 0.0],
            Estimator::Bitmask => [
                -1.0 / (r * params.falloff_range),
                1.0 / params.falloff_range,
                params.thickness * params.units_per_metre,
                params.far_side_scale,
            ],
        };
        let mut c = PassConstants {
            full_size: [w, h],
            inv_full_size: [1.0 / w, 1.0 / h],
            tan_half: [tan_y * w / h, tan_y],
            layer_size: [w, h],
            jitter: [1.0, 0.0, 1.0, 1.0],
            estimator,
            radius: r,
            radius_to_screen: 0.5 * h / tan_y,
            power: params.power,
            sharpness: params.sharpness / params.units_per_metre,
            near_z: projection.near(),
            far_z: projection.far(),
            layer: 0,
            mode: 0,
            flags,
            sample_index: 0,
            split_x: -1,
            jitter_frame: 0,
            lens: [-1, -1],
            params: GpuParameters::of(params),
        };
        c.set_samples(1);
        c
    }

    /// The constants of the passes over `interleave`'s layers: its layer size, and this
    /// frame's displacement of their taps (computed here once, not per pixel).
    pub fn for_interleave(mut self, interleave: Interleave) -> PassConstants {
        let (lw, lh) = interleave.layer_size(self.full_size[0] as u32, self.full_size[1] as u32);
        self.layer_size = [lw as f32, lh as f32];
        let (dx, dy) = self.layer_shift(interleave);
        let bits = (dx & 3) | ((dy & 3) << 2);
        self.flags = (self.flags & !(15 << FLAGS_TAP_SHIFT)) | (bits << FLAGS_TAP_SHIFT);
        self
    }

    pub fn with_layer(mut self, layer: i32, jitter: [f32; 4]) -> PassConstants {
        self.layer = layer;
        self.jitter = jitter;
        self
    }

    pub fn with_mode(mut self, mode: i32) -> PassConstants {
        self.mode = mode;
        self
    }

    /// The MSAA samples the composite resolves (in `flags`).
    pub fn samples(&self) -> u32 {
        ((self.flags >> FLAGS_SAMPLES_SHIFT) & 15) as u32
    }

    pub fn set_samples(&mut self, samples: u32) {
        self.flags = (self.flags & !(15 << FLAGS_SAMPLES_SHIFT)) | ((samples as i32 & 15) << FLAGS_SAMPLES_SHIFT);
    }

    /// The depth mip chain's last level (in `flags`).
    pub fn max_mip_level(&self) -> i32 {
        (self.flags >> FLAGS_MIP_SHIFT) & 63
    }

    pub fn set_max_mip_level(&mut self, level: i32) {
        self.flags = (self.flags & !(63 << FLAGS_MIP_SHIFT)) | ((level & 63) << FLAGS_MIP_SHIFT);
    }

    pub fn randomize(&self) -> bool {
        self.flags & FLAG_RANDOMIZE != 0
    }

    pub fn orthographic(&self) -> bool {
        self.flags & FLAG_ORTHO != 0
    }

    /// The displacement of the layer passes' taps this frame (`Interleave::shift`), in
    /// pixels: none without `AoParams::layer_shift` or a jitter sequence.
    pub fn layer_shift(&self, interleave: Interleave) -> (i32, i32) {
        if self.flags & FLAG_LAYER_SHIFT != 0 {
            interleave.shift(self.jitter_frame as u32)
        } else {
            (0, 0)
        }
    }

    pub fn flag(&self, flag: i32) -> bool {
        self.flags & flag != 0
    }

    /// The constants of a pass over MSAA sample `index`.
    pub fn for_sample(mut self, index: u32) -> PassConstants {
        self.sample_index = index as i32;
        self
    }
}
