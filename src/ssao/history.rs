//! The history that lets AO converge over frames: two full-resolution images the stage
//! writes in turn (each frame reads the one the frame before wrote), and the per-frame data
//! its pass reads from a small buffer (`TemporalData`, written into the frame's command
//! buffer): the camera's motion as a transform between the frames' view spaces, and the
//! parameters' limits. glsl/include/pass/history.glsl is the pass.

use std::cell::Cell;
use std::sync::Arc;

use ash::vk;
use glam::Mat4;
use gpu_allocator::MemoryLocation;

use super::config::{Motion, Temporal};
use super::params::AoParams;
use crate::error::Result;
use crate::vk::{Buffer, Gpu};

/// (AO, view depth, frames accumulated, the normal's code).
pub const HISTORY_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

/// The history pass's buffer, as glsl/include/pass/history.glsl declares it (std430).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct TemporalData {
    /// This frame's view space (the AO passes': x right, y down, z forward) to the previous
    /// frame's, column-major.
    pub reproject: [[f32; 4]; 4],
    /// (most frames, margin, relative depth tolerance, least normal cosine).
    pub limits: [f32; 4],
    /// (1: forget the history, 0, 0, 0).
    pub state: [i32; 4],
    /// (how much faster a moving surface forgets, 0, 0, 0).
    pub motion: [f32; 4],
}

impl TemporalData {
    /// What a frame with `params` at `temporal` gives the pass; `forget`: no history to read
    /// (the first frame, or a reset).
    pub fn new(params: &AoParams, temporal: &Temporal, forget: bool) -> TemporalData {
        TemporalData {
            reproject: reprojection(&temporal.motion).to_cols_array_2d(),
            limits: [params.history_frames as f32, params.history_margin, params.history_depth, params.history_normal],
            state: [i32::from(forget || temporal.reset), 0, 0, 0],
            motion: [params.history_motion, 0.0, 0.0, 0.0],
        }
    }
}

/// The transform from this frame's AO view space to the previous frame's: the AO passes'
/// view space is the right-handed one with y and z negated.
pub fn reprojection(motion: &Motion) -> Mat4 {
    match motion {
        Motion::Still => Mat4::IDENTITY,
        Motion::Views { current, previous } => {
            let flip = Mat4::from_diagonal(glam::Vec4::new(1.0, -1.0, -1.0, 1.0));
            let (current, previous) = (Mat4::from_cols_array_2d(current), Mat4::from_cols_array_2d(previous));
            flip * previous * current.inverse() * flip
        }
    }
}

/// Which history image a frame reads and which it writes, whether there is one to read,
/// and the buffer of its data.
pub struct History {
    /// Written by each frame that keeps the history, before its history pass.
    pub data: Buffer,
    /// The image the next frame writes (0 or 1); it reads the other.
    next: Cell<usize>,
    /// Whether the other holds a frame's history.
    filled: Cell<bool>,
}

impl History {
    pub fn new(gpu: &Arc<Gpu>) -> Result<History> {
        let usage = vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_DST;
        let data = Buffer::new(gpu, "history data", std::mem::size_of::<TemporalData>() as u64, usage, MemoryLocation::GpuOnly)?;
        Ok(History { data, next: Cell::new(0), filled: Cell::new(false) })
    }

    /// (the image this frame reads, the one it writes), and whether the one it reads holds
    /// a history.
    pub fn images(&self) -> ((usize, usize), bool) {
        let next = self.next.get();
        ((1 - next, next), self.filled.get())
    }

    /// A frame that kept the history was recorded: the next reads what it wrote.
    pub fn advance(&self) {
        self.next.set(1 - self.next.get());
        self.filled.set(true);
    }

    /// The images were made anew (a resize): nothing to read.
    pub fn forget(&self) {
        self.filled.set(false);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_camera_that_moved_right_sees_a_point_further_left_in_the_previous_frame() {
        // This frame's camera is 1 unit to the right of the previous frame's (+x world).
        let previous = Mat4::IDENTITY;
        let current = Mat4::from_translation(glam::Vec3::new(-1.0, 0.0, 0.0));
        let m = reprojection(&Motion::Views { current: current.to_cols_array_2d(), previous: previous.to_cols_array_2d() });
        // A point straight ahead now (AO view space: z forward) was 1 unit to the right then.
        let then = m.transform_point3(glam::Vec3::new(0.0, 0.0, 5.0));
        assert!((then - glam::Vec3::new(1.0, 0.0, 5.0)).length() < 1e-5, "{then}");
        assert_eq!(reprojection(&Motion::Still), Mat4::IDENTITY);
    }
}
