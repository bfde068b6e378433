//! The history that lets AO converge over frames, as one thing: the two full-resolution
//! texel images a stage writes in turn (each frame reads the one the frame before wrote;
//! a texel is AO and a frame count in 16 bits, `HistoryTexel`) and the previous frame's
//! linear depth beside them, which of the pair holds a history, the per-frame data its
//! pass reads (`TemporalData`, declared with the shader interface and written into the
//! frame's command buffer), and the rule that keeps its contents from one frame to the
//! next on every driver: between frames its images rest in `SHADER_READ_ONLY_OPTIMAL`, from
//! their creation on (they are cleared to "no history" then), so no frame ever moves
//! history contents out of `UNDEFINED`, whatever order its command buffer runs in. Images
//! made for a new size without a submission of their own are "unsettled": until the owner
//! has seen a frame since then finish (`settle`), every frame clears them from `UNDEFINED`
//! before anything reads them, which is valid in any order the frames run.
//! glsl/include/pass/history.glsl is the pass.

use std::cell::Cell;
use std::sync::Arc;

use ash::vk;
use glam::Mat4;
use gpu_allocator::MemoryLocation;

use super::config::{Motion, Temporal};
use super::interface::{HISTORY_AO_LEVELS, HISTORY_FRAME_BITS, HISTORY_MAX_FRAMES};
use super::params::AoParams;
use super::targets::HistoryTargets;
use crate::error::Result;
use crate::vk::commands::CommandPool;
use crate::vk::record::Recorder;
use crate::vk::sync::{Contents, State, Tracked as _};
use crate::vk::{Buffer, Gpu, Image, ImageDesc};

pub use super::interface::TemporalData;

impl TemporalData {
    /// What a frame with `params` at `temporal` gives the pass; `forget`: no history to read
    /// (the first frame, or a reset); `velocity`: the frame gives motion vectors.
    pub fn new(params: &AoParams, temporal: &Temporal, forget: bool, velocity: bool) -> TemporalData {
        TemporalData {
            reproject: reprojection(&temporal.motion).to_cols_array_2d(),
            limits: [params.history_frames as f32, params.history_margin, params.history_depth, params.history_normal],
            state: [i32::from(forget || temporal.reset), i32::from(velocity), 0, 0],
            motion: [params.history_motion, params.history_variance, params.history_filter as f32, if params.history_sharp { 1.0 } else { 0.0 }],
            velocity: [temporal.velocity_scale[0], temporal.velocity_scale[1], 0.0, 0.0],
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

/// One texel of the history (glsl/include/history_texel.glsl): the accumulated AO, in
/// 1 / `HISTORY_AO_LEVELS` steps from 0 to 1, and the frames it holds, at most
/// `HISTORY_MAX_FRAMES`, in the low `HISTORY_FRAME_BITS` bits of an R16_UINT.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HistoryTexel {
    /// The accumulated AO, 0 to 1.
    pub ao: f32,
    /// 0: no history (cleared, or not written by a frame that should have).
    pub frames: u32,
}

impl HistoryTexel {
    const FRAMES_MASK: u16 = (1 << HISTORY_FRAME_BITS) - 1;

    /// `history_pack`: AO clamped to 0..1 and frames rounded, at most `HISTORY_MAX_FRAMES`.
    pub fn pack(ao: f32, frames: f32) -> u16 {
        let a = (ao.clamp(0.0, 1.0) * HISTORY_AO_LEVELS as f32 + 0.5) as u16;
        let f = ((frames + 0.5) as u16).min(HISTORY_MAX_FRAMES as u16);
        (a << HISTORY_FRAME_BITS) | f
    }

    /// `held_ao` and `held_frames` of the texel `bits`.
    pub fn unpack(bits: u16) -> HistoryTexel {
        let ao = f32::from(bits >> HISTORY_FRAME_BITS) * (1.0 / HISTORY_AO_LEVELS as f32);
        HistoryTexel { ao, frames: u32::from(bits & Self::FRAMES_MASK) }
    }
}

const _: () = assert!(HISTORY_AO_LEVELS == (1 << (16 - HISTORY_FRAME_BITS)) - 1 && HISTORY_MAX_FRAMES == (1 << HISTORY_FRAME_BITS) - 1);

/// What one frame that keeps the history reads and writes.
#[derive(Clone, Copy)]
pub struct HistoryFrame<'a> {
    /// What the frame before wrote (cleared to "no history" where none did).
    pub previous: &'a Image,
    /// What this frame writes, every texel.
    pub next: &'a Image,
    /// The linear depth of the frame before, which this frame replaces with its own once
    /// its history pass has read it.
    pub z: &'a Image,
    /// This frame's `TemporalData`, written before any pass reads it.
    pub data: &'a Buffer,
}

/// A stage's history: its images, which of the pair holds a history, and its data buffer.
pub struct History {
    images: HistoryTargets,
    data: Buffer,
    /// The image the next frame writes (0 or 1); it reads the other.
    next: Cell<usize>,
    /// Whether the other holds a frame's history.
    filled: Cell<bool>,
    /// Whether both images are known to be at rest (cleared, or left so by a frame that
    /// has finished); until then each frame clears them first (`prepare`).
    settled: Cell<bool>,
}

impl History {
    /// The pair `plan` declares, made and cleared (one submission through `pool`, waited for).
    pub fn new(gpu: &Arc<Gpu>, pool: &CommandPool, plan: HistoryTargets<ImageDesc>) -> Result<History> {
        let usage = vk::BufferUsageFlags::UNIFORM_BUFFER | vk::BufferUsageFlags::TRANSFER_DST;
        let data = Buffer::new(gpu, "history data", std::mem::size_of::<TemporalData>() as u64, usage, MemoryLocation::GpuOnly)?;
        let history = History { images: plan.make(gpu)?, data, next: Cell::new(0), filled: Cell::new(false), settled: Cell::new(false) };
        history.clear(pool)?;
        Ok(history)
    }

    /// The pair made for another size (`HistoryTargets::make`) in place of this one (the
    /// caller makes sure no pending frame uses the old): nothing to read, and unsettled.
    pub fn replace_images(&mut self, images: HistoryTargets) {
        self.images = images;
        self.filled.set(false);
        self.settled.set(false);
    }

    /// Every image zero (no frame accumulated: every texel fails the history's test) and at
    /// rest, now: one submission through `pool`, waited for.
    pub fn clear(&self, pool: &CommandPool) -> Result<()> {
        pool.run_once(|cmd| {
            let mut rec = Recorder::new(pool.gpu(), cmd, None);
            self.clear_images(&mut rec);
            rec.flush();
            Ok(())
        })?;
        self.settle();
        Ok(())
    }

    /// A frame since the images were made has finished: they are at rest from now on.
    pub fn settle(&self) {
        self.settled.set(true);
    }

    /// The start of every frame: where the images may still be unwritten, all cleared from
    /// `UNDEFINED` and put to rest.
    pub fn prepare(&self, rec: &mut Recorder) {
        if !self.settled.get() {
            self.clear_images(rec);
        }
    }

    fn clear_images(&self, rec: &mut Recorder) {
        for image in self.images.iter() {
            // Zero as a float and as a whole number alike.
            rec.clear(image, vk::ClearColorValue { uint32: [0; 4] });
        }
        Self::rest_images(&self.images, rec);
    }

    /// The images of frame `frame`, and its data recorded into `rec`; the images to read and
    /// write swap once the frame is recorded (`end`).
    pub fn begin(&self, rec: &mut Recorder, params: &AoParams, temporal: &Temporal, velocity: bool) -> HistoryFrame<'_> {
        let (read, write) = (1 - self.next.get(), self.next.get());
        let data = TemporalData::new(params, temporal, !self.filled.get(), velocity);
        rec.update_buffer(&self.data, bytemuck::bytes_of(&data));
        HistoryFrame { previous: self.images.get(read), next: self.images.get(write), z: self.images.z(), data: &self.data }
    }

    /// The frame is recorded: its images back at rest, and, where it kept the history
    /// (`begin` was called), the next frame reads what it wrote.
    pub fn end(&self, rec: &mut Recorder, kept: bool) {
        Self::rest_images(&self.images, rec);
        // Recorded now: the depth copy left its image in a transfer layout, and nothing
        // later in the frame need flush the batch.
        rec.flush();
        if kept {
            self.next.set(1 - self.next.get());
            self.filled.set(true);
        }
    }

    fn rest_images(images: &HistoryTargets, rec: &mut Recorder) {
        for image in images.iter() {
            rec.transition(image, &image.whole(), State::ShaderSampled, Contents::Keep);
        }
    }

    /// Its images.
    pub fn images(&self) -> impl Iterator<Item = &Image> {
        self.images.iter()
    }

    /// The image the last frame that kept the history wrote (what the next reads), if any.
    pub fn written(&self) -> Option<&Image> {
        self.filled.get().then(|| self.images.get(1 - self.next.get()))
    }

    /// Its images at rest after whatever ran before on the queue: the next frame's first
    /// barriers wait for every earlier command, keeping the contents (or, unsettled,
    /// discarding them).
    pub fn forget_states(&self) {
        let state = if self.settled.get() { State::SampledAfterAny } else { State::Unknown };
        for image in self.images.iter() {
            image.states().reset(state);
        }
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

    #[test]
    fn a_texel_keeps_its_frames_and_its_ao_to_half_a_step() {
        for frames in 1..=HISTORY_MAX_FRAMES as u32 {
            for i in 0..=1000 {
                let ao = i as f32 / 1000.0;
                let t = HistoryTexel::unpack(HistoryTexel::pack(ao, frames as f32));
                assert_eq!(t.frames, frames);
                assert!((t.ao - ao).abs() <= 0.5 / HISTORY_AO_LEVELS as f32 + 1e-6, "{ao} -> {}", t.ao);
            }
        }
        assert_eq!(HistoryTexel::unpack(HistoryTexel::pack(2.0, 99.0)), HistoryTexel { ao: 1.0, frames: HISTORY_MAX_FRAMES as u32 });
        assert_eq!(HistoryTexel::unpack(0).frames, 0, "a cleared texel holds no history");
    }
}
