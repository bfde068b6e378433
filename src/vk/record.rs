//! Recording a frame: the command buffer, the batch of barriers not yet issued, the timer,
//! and the one step that turns what a pass uses into both its barriers and its descriptors.

use std::sync::Arc;

use ash::vk;

use super::commands::Recording;
use super::memory::Image;
use super::pipeline::Descriptor;
use super::shader::{Output, ShaderStage, Use};
use super::sync::{Barriers, Contents, Part, State};
use super::timer::GpuTimer;
use super::Gpu;

pub struct Recorder<'a> {
    pub gpu: &'a Arc<Gpu>,
    pub cmd: Recording<'a>,
    /// Barriers declared and not yet issued (`flush`).
    pub barriers: Barriers,
    pub timer: Option<&'a mut GpuTimer>,
    /// Every image a pass used so far, with its memory: what the frame needs resident.
    touched: Vec<(vk::Image, u64)>,
}

impl<'a> Recorder<'a> {
    /// A recorder of commands into `cmd`, a command buffer of `gpu`'s device (one its pools
    /// began, or one vouched for by `Recording::from_raw`).
    pub fn new(gpu: &'a Arc<Gpu>, cmd: Recording<'a>, timer: Option<&'a mut GpuTimer>) -> Recorder<'a> {
        Recorder { gpu, cmd, barriers: Barriers::new(), timer, touched: Vec::new() }
    }

    /// Runs `f` inside a named timer scope (when timing).
    pub fn scope<T>(&mut self, name: &str, f: impl FnOnce(&mut Self) -> T) -> T {
        if let Some(t) = self.timer.as_deref_mut() {
            t.begin(self.cmd, name);
        }
        let value = f(self);
        if let Some(t) = self.timer.as_deref_mut() {
            t.end(self.cmd);
        }
        value
    }

    /// A fine-grained scope: timed only when the timer asks for detail, since every
    /// timestamp waits for the work before it.
    pub fn detail_scope<T>(&mut self, name: &str, f: impl FnOnce(&mut Self) -> T) -> T {
        if self.timer.as_ref().is_some_and(|t| t.detail) {
            self.scope(name, f)
        } else {
            f(self)
        }
    }

    /// Moves every resource in `uses` into the state a `stage` shader needs for it (batched,
    /// issued by `flush`), and returns the descriptors that bind them, in the same order.
    /// Written images are discarded: a pass writes all of what it names.
    pub fn declare(&mut self, stage: ShaderStage, uses: &[Use]) -> Vec<Descriptor> {
        let read = match stage {
            ShaderStage::Compute => State::ComputeSampled,
            _ => State::FragmentSampled,
        };
        uses.iter()
            .map(|u| match *u {
                Use::Read(r) => {
                    self.transition(r.image, &r.part.part(r.image), read, Contents::Keep);
                    Descriptor::Image(r.part.view(r.image), vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)
                }
                Use::Write(o) => {
                    self.transition(o.image, &o.part.part(o.image), State::ComputeStorageWrite, Contents::Discard);
                    Descriptor::StorageImage(o.part.view(o.image))
                }
                // Written by the host before the submission, which makes the writes visible.
                Use::Buffer(b) => Descriptor::Buffer(b.buffer.raw),
                Use::Uniform(b) => Descriptor::Uniform(b.buffer.raw),
            })
            .collect()
    }

    /// Moves `outputs` into the colour-attachment state (keeping or discarding what they
    /// hold) and returns their views, in order.
    pub fn declare_attachments(&mut self, outputs: &[Output], contents: Contents) -> Vec<vk::ImageView> {
        outputs
            .iter()
            .map(|o| {
                self.transition(o.image, &o.part.part(o.image), State::ColorAttachment, contents);
                o.part.view(o.image)
            })
            .collect()
    }

    /// Moves `part` of `image` to `to` (batched), counting the image as used.
    pub fn transition(&mut self, image: &Image, part: &Part, to: State, contents: Contents) {
        if !self.touched.iter().any(|&(raw, _)| raw == image.raw) {
            self.touched.push((image.raw, image.memory_size()));
        }
        self.barriers.part(image, part, to, contents);
    }

    /// Fills every layer of `image` with `value` (what it held is discarded).
    pub fn clear(&mut self, image: &Image, value: vk::ClearColorValue) {
        self.barriers.discard(image, State::TransferDst);
        self.flush();
        let range = image.range(&image.whole());
        // SAFETY: cmd is recording; the image is in TRANSFER_DST_OPTIMAL (barrier above).
        unsafe { self.gpu.device.cmd_clear_color_image(self.cmd.raw(), image.raw, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &value, &[range]) };
    }

    /// Writes `bytes` (at most 65536, a multiple of 4) to the start of `buffer`, after every
    /// earlier read of it on the queue and before every later one.
    pub fn update_buffer(&mut self, buffer: &super::Buffer, bytes: &[u8]) {
        self.barriers.buffer(buffer.raw, State::AnyRead, State::TransferDst);
        self.flush();
        // SAFETY: cmd is recording outside any rendering (a recorder's contract); the buffer
        // is live with TRANSFER_DST usage, and the callers' data is small and 4-byte sized.
        unsafe { self.gpu.device.cmd_update_buffer(self.cmd.raw(), buffer.raw, 0, bytes) };
        // Issued with the next batch, before the first pass that reads it.
        self.barriers.buffer(buffer.raw, State::TransferDst, State::AnyRead);
    }

    /// Copies level 0 of layer `src_layer` of `src` into level `level` of single-layer `dst`
    /// (the same size and format), replacing what that level held.
    pub fn copy_to_level(&mut self, (src, src_layer): (&Image, u32), dst: &Image, level: u32) {
        self.transition(src, &Part { levels: 0..1, layers: src_layer..src_layer + 1 }, State::TransferSrc, Contents::Keep);
        self.transition(dst, &Part { levels: level..level + 1, layers: 0..1 }, State::TransferDst, Contents::Discard);
        self.flush();
        let layer = |aspect_mask, mip_level, base_array_layer| vk::ImageSubresourceLayers {
            aspect_mask,
            mip_level,
            base_array_layer,
            layer_count: 1,
        };
        let e = dst.level_extent(level);
        let region = vk::ImageCopy::default()
            .src_subresource(layer(src.aspect, 0, src_layer))
            .dst_subresource(layer(dst.aspect, level, 0))
            .extent(vk::Extent3D { width: e.width, height: e.height, depth: 1 });
        // SAFETY: cmd is recording; both images are in their transfer layouts (above) and the
        // region lies inside both (the caller's contract: equal sizes).
        unsafe {
            self.gpu.device.cmd_copy_image(
                self.cmd.raw(),
                src.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                dst.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[region],
            )
        };
    }

    /// Issues every barrier declared since the last flush, in one command.
    pub fn flush(&mut self) {
        self.barriers.record(&self.gpu.device, self.cmd);
    }

    /// Bytes of GPU memory of every image used so far.
    pub fn memory_used(&self) -> u64 {
        self.touched.iter().map(|&(_, bytes)| bytes).sum()
    }

    /// Every image used so far, in first-use order.
    pub fn touched(&self) -> Vec<vk::Image> {
        self.touched.iter().map(|&(raw, _)| raw).collect()
    }
}
