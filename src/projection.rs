//! What the AO stage is told about its depth input: the format, the Z convention and the
//! projection that produced it. One place holds each convention's projection matrix (what
//! a depth pre-pass draws with) and, in `glsl/include/common.glsl`'s `linear_depth` and
//! `reference::linear_depth`, its inverse.

use ash::vk;
use glam::{Mat4, Vec4};

use crate::names::named_enum;

named_enum! {
    /// The format of the depth the AO stage reads.
    pub enum DepthFormat ("depth format") {
        /// `VK_FORMAT_D32_SFLOAT` hardware depth.
        D32Sfloat = "d32",
        /// `VK_FORMAT_D24_UNORM_S8_UINT` hardware depth (the depth aspect is read).
        D24UnormS8Uint = "d24s8",
        /// `VK_FORMAT_D16_UNORM` hardware depth.
        D16Unorm = "d16",
        /// `VK_FORMAT_R32_SFLOAT` linear view depth, already positive distance along the view
        /// axis (the Z convention does not apply); the background holds the far distance or
        /// more.
        LinearR32Sfloat = "linear-r32f",
    }
}

impl Default for DepthFormat {
    /// 32-bit float hardware depth.
    fn default() -> Self {
        DepthFormat::D32Sfloat
    }
}

impl DepthFormat {
    /// The Vulkan format.
    pub fn vk(self) -> vk::Format {
        match self {
            DepthFormat::D32Sfloat => vk::Format::D32_SFLOAT,
            DepthFormat::D24UnormS8Uint => vk::Format::D24_UNORM_S8_UINT,
            DepthFormat::D16Unorm => vk::Format::D16_UNORM,
            DepthFormat::LinearR32Sfloat => vk::Format::R32_SFLOAT,
        }
    }

    /// Whether it holds view depth already, rather than hardware depth.
    pub fn is_linear(self) -> bool {
        self == DepthFormat::LinearR32Sfloat
    }
}

named_enum! {
    /// Which end of the depth range is near.
    pub enum ZConvention ("Z convention") {
        /// Near is 1, far is 0 (cleared to 0, `GREATER` passes): the precise choice for
        /// floating-point depth, and this project's own.
        Reversed = "reversed",
        /// Near is 0, far is 1 (cleared to 1, `LESS` passes).
        Standard = "standard",
    }
}

impl Default for ZConvention {
    /// Reversed: near is 1.
    fn default() -> Self {
        ZConvention::Reversed
    }
}

/// How the depth the AO stage reads was laid out.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DepthDesc {
    /// The image format.
    pub format: DepthFormat,
    /// Which end of the range is near (ignored for linear depth).
    pub z: ZConvention,
}

/// The projection that produced the depth (Vulkan clip space: y down, depth 0 to 1).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum Projection {
    /// A pinhole camera.
    Perspective {
        /// Vertical field of view, radians.
        fov_y: f32,
        /// The near plane's view depth.
        near: f32,
        /// The far plane; with `infinite`, the view depth the background is given (and
        /// beyond which nothing occludes).
        far: f32,
        /// No far plane: depth tends to the far end as view depth grows without bound.
        infinite: bool,
    },
    /// Parallel projection along the view axis.
    Orthographic {
        /// Half the view's height in view units (glTF's ymag); the width follows the
        /// image's aspect.
        half_height: f32,
        /// The near plane's view depth.
        near: f32,
        /// The far plane's view depth (the background's).
        far: f32,
    },
}

impl Projection {
    /// The near plane's view depth.
    pub fn near(&self) -> f32 {
        match *self {
            Projection::Perspective { near, .. } | Projection::Orthographic { near, .. } => near,
        }
    }

    /// The far plane's view depth (an infinite perspective: the background's).
    pub fn far(&self) -> f32 {
        match *self {
            Projection::Perspective { far, .. } | Projection::Orthographic { far, .. } => far,
        }
    }

    /// Whether it is parallel.
    pub fn is_orthographic(&self) -> bool {
        matches!(self, Projection::Orthographic { .. })
    }

    /// Whether depth reaches its far end at the far plane (every projection but an
    /// infinite perspective).
    pub fn finite_far(&self) -> bool {
        !matches!(self, Projection::Perspective { infinite: true, .. })
    }

    /// The view's vertical half extent at view depth 1 (perspective: tan(fov / 2)) or
    /// everywhere (orthographic).
    pub fn half_extent_y(&self) -> f32 {
        match *self {
            Projection::Perspective { fov_y, .. } => (fov_y * 0.5).tan(),
            Projection::Orthographic { half_height, .. } => half_height,
        }
    }

    /// Refuses a projection no depth can come from.
    pub fn validate(&self) -> Result<(), String> {
        let (near, far) = (self.near(), self.far());
        if !(near.is_finite() && near > 0.0 && far.is_finite() && far > near) {
            return Err(format!("near {near} and far {far} must be finite with 0 < near < far"));
        }
        match *self {
            Projection::Perspective { fov_y, .. } if !(fov_y.is_finite() && fov_y > 0.0 && fov_y < std::f32::consts::PI) => {
                Err(format!("the field of view {fov_y} rad must lie between 0 and pi"))
            }
            Projection::Orthographic { half_height, .. } if !(half_height.is_finite() && half_height > 0.0) => {
                Err(format!("the orthographic half height {half_height} must be positive"))
            }
            _ => Ok(()),
        }
    }

    /// The projection matrix from right-handed view space (-z forward, y up) to Vulkan clip
    /// space (y down) with depth in `z`'s convention, column by column: what a depth
    /// pre-pass draws with so that its depth is what the AO stage expects of this
    /// projection (`aspect` is width / height).
    pub fn columns(&self, aspect: f32, z: ZConvention) -> [[f32; 4]; 4] {
        self.matrix(aspect, z).to_cols_array_2d()
    }

    /// As [`Projection::columns`], as glam's matrix.
    pub(crate) fn matrix(&self, aspect: f32, z: ZConvention) -> Mat4 {
        let reversed = z == ZConvention::Reversed;
        let mut p = match *self {
            Projection::Orthographic { half_height, near, far } => {
                // Depth is affine in view z: d = a * z_view + b.
                let range = far - near;
                let (a, b) = if reversed { (1.0 / range, far / range) } else { (-1.0 / range, -near / range) };
                Mat4::from_cols(
                    Vec4::new(1.0 / (half_height * aspect), 0.0, 0.0, 0.0),
                    Vec4::new(0.0, 1.0 / half_height, 0.0, 0.0),
                    Vec4::new(0.0, 0.0, a, 0.0),
                    Vec4::new(0.0, 0.0, b, 1.0),
                )
            }
            Projection::Perspective { fov_y, near, far, infinite } => match (infinite, reversed) {
                (true, true) => Mat4::perspective_infinite_reverse_rh(fov_y, aspect, near),
                (true, false) => Mat4::perspective_infinite_rh(fov_y, aspect, near),
                // glam maps its near argument to 0 and its far argument to 1.
                (false, true) => Mat4::perspective_rh(fov_y, aspect, far, near),
                (false, false) => Mat4::perspective_rh(fov_y, aspect, near, far),
            },
        };
        p.y_axis.y = -p.y_axis.y;
        p
    }
}
