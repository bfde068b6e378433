//! Synchronization2 barriers from a small resource-state table. Call sites name the state
//! an image must be in next; the image remembers where it is, and the table turns the pair
//! into stage, access and layout. No call site writes a stage or access mask by hand.

use ash::vk;

use super::memory::{Buffer, Image};

#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum State {
    Undefined,
    ColorAttachment,
    DepthAttachment,
    FragmentSampled,
    ComputeSampled,
    /// Sampled by fragment and compute shaders alike: a read-only table uploaded once.
    ShaderSampled,
    ComputeStorageWrite,
    TransferSrc,
    TransferDst,
    Present,
    HostRead,
    /// Any later read by any stage: what a one-time upload hands over.
    AnyRead,
}

struct Usage {
    stage: vk::PipelineStageFlags2,
    access: vk::AccessFlags2,
    layout: vk::ImageLayout,
}

fn usage(state: State) -> Usage {
    use vk::{AccessFlags2 as A, ImageLayout as L, PipelineStageFlags2 as S};
    let (stage, access, layout) = match state {
        State::Undefined => (S::NONE, A::NONE, L::UNDEFINED),
        State::ColorAttachment => {
            (S::COLOR_ATTACHMENT_OUTPUT, A::COLOR_ATTACHMENT_WRITE | A::COLOR_ATTACHMENT_READ, L::COLOR_ATTACHMENT_OPTIMAL)
        }
        State::DepthAttachment => (
            S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
            A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            L::DEPTH_ATTACHMENT_OPTIMAL,
        ),
        State::FragmentSampled => (S::FRAGMENT_SHADER, A::SHADER_SAMPLED_READ, L::SHADER_READ_ONLY_OPTIMAL),
        State::ComputeSampled => (S::COMPUTE_SHADER, A::SHADER_SAMPLED_READ, L::SHADER_READ_ONLY_OPTIMAL),
        State::ShaderSampled => (S::FRAGMENT_SHADER | S::COMPUTE_SHADER, A::SHADER_SAMPLED_READ, L::SHADER_READ_ONLY_OPTIMAL),
        State::ComputeStorageWrite => (S::COMPUTE_SHADER, A::SHADER_STORAGE_WRITE, L::GENERAL),
        State::TransferSrc => (S::COPY, A::TRANSFER_READ, L::TRANSFER_SRC_OPTIMAL),
        State::TransferDst => (S::COPY | S::CLEAR, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL),
        // As a source, the stage chains with the acquire semaphore's wait (colour output);
        // as a destination, the frame's semaphore signal (all commands) orders presenting.
        State::Present => (S::COLOR_ATTACHMENT_OUTPUT, A::NONE, L::PRESENT_SRC_KHR),
        State::HostRead => (S::HOST, A::HOST_READ, L::UNDEFINED),
        State::AnyRead => (S::ALL_COMMANDS, A::MEMORY_READ, L::UNDEFINED),
    };
    Usage { stage, access, layout }
}

/// Barriers collected and issued together in one `vkCmdPipelineBarrier2`.
#[derive(Default)]
pub struct Barriers {
    images: Vec<vk::ImageMemoryBarrier2<'static>>,
    buffers: Vec<vk::BufferMemoryBarrier2<'static>>,
}

impl Barriers {
    pub fn new() -> Barriers {
        Barriers::default()
    }

    /// Every layer of `image` to `to`, keeping its contents.
    pub fn image(&mut self, image: &Image, to: State) -> &mut Self {
        self.layers(image, 0..image.desc.layers, to, false)
    }

    /// Every layer of `image` to `to`; what it held before is not needed.
    pub fn discard(&mut self, image: &Image, to: State) -> &mut Self {
        self.layers(image, 0..image.desc.layers, to, true)
    }

    /// One barrier per layer in `layers`, each naming just its own layer.
    pub fn each_layer(&mut self, image: &Image, layers: std::ops::Range<u32>, to: State, discard: bool) -> &mut Self {
        for layer in layers {
            self.layers(image, layer..layer + 1, to, discard);
        }
        self
    }

    fn layers(&mut self, image: &Image, layers: std::ops::Range<u32>, to: State, discard: bool) -> &mut Self {
        // Consecutive layers in the same state share one barrier.
        let mut start = layers.start;
        while start < layers.end {
            let from = image.state(start);
            let mut end = start + 1;
            while end < layers.end && image.state(end) == from {
                end += 1;
            }
            let (src, dst) = (usage(from), usage(to));
            let read_only =
                |s: State| matches!(s, State::FragmentSampled | State::ComputeSampled | State::ShaderSampled | State::TransferSrc);
            // Read to read in the same layout needs no barrier at all.
            if !(from == to && read_only(from)) {
                self.images.push(
                    vk::ImageMemoryBarrier2::default()
                        .src_stage_mask(src.stage)
                        .src_access_mask(src.access)
                        .dst_stage_mask(dst.stage)
                        .dst_access_mask(dst.access)
                        .old_layout(if discard { vk::ImageLayout::UNDEFINED } else { src.layout })
                        .new_layout(dst.layout)
                        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                        .image(image.raw)
                        .subresource_range(image.range(start, end - start)),
                );
            }
            for layer in start..end {
                image.set_state(layer, to);
            }
            start = end;
        }
        self
    }

    /// A buffer that a copy wrote, made visible to the host (or to `to`).
    pub fn buffer(&mut self, buffer: &Buffer, from: State, to: State) -> &mut Self {
        let (src, dst) = (usage(from), usage(to));
        self.buffers.push(
            vk::BufferMemoryBarrier2::default()
                .src_stage_mask(src.stage)
                .src_access_mask(src.access)
                .dst_stage_mask(dst.stage)
                .dst_access_mask(dst.access)
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .buffer(buffer.raw)
                .offset(0)
                .size(vk::WHOLE_SIZE),
        );
        self
    }

    pub fn record(&mut self, device: &ash::Device, cmd: vk::CommandBuffer) {
        if self.images.is_empty() && self.buffers.is_empty() {
            return;
        }
        let info = vk::DependencyInfo::default().image_memory_barriers(&self.images).buffer_memory_barriers(&self.buffers);
        // SAFETY: cmd is recording; every barrier names a live image or buffer.
        unsafe { device.cmd_pipeline_barrier2(cmd, &info) };
        self.images.clear();
        self.buffers.clear();
    }
}
