//! Synchronization2 barriers from a small resource-state table. Call sites name the state
//! an image must be in next; the image remembers where each of its layers is, and the table
//! turns the pair into stage, access and layout. No call site writes a stage or access mask
//! by hand.

use std::cell::Cell;
use std::ops::Range;

use ash::vk;

use super::commands::Recording;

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
    /// Anything any earlier command on the queue did, its contents not needed: where an
    /// image starts a frame whose command buffer may run after any other's.
    Unknown,
    /// In `SHADER_READ_ONLY_OPTIMAL` after anything any earlier command on the queue did:
    /// where an image whose contents outlive a frame (the history) starts a frame whose
    /// command buffer may run after any other's. Every frame leaves it in that layout.
    SampledAfterAny,
}

impl State {
    fn read_only(self) -> bool {
        matches!(self, State::FragmentSampled | State::ComputeSampled | State::ShaderSampled | State::TransferSrc)
    }
}

/// What to do with an image's contents when it changes state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Contents {
    Keep,
    /// What it held is not needed (it is about to be overwritten).
    Discard,
}

/// A part of an image: some of its mip levels, times some of its array layers.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Part {
    pub levels: Range<u32>,
    pub layers: Range<u32>,
}

/// The state each (mip level, array layer) of an image was last left in.
#[derive(Debug)]
pub struct SubresourceStates {
    layers: u32,
    states: Vec<Cell<State>>,
}

impl SubresourceStates {
    pub fn new(levels: u32, layers: u32) -> SubresourceStates {
        SubresourceStates::all(levels, layers, State::Undefined)
    }

    /// Every subresource last left in `state`.
    pub fn all(levels: u32, layers: u32, state: State) -> SubresourceStates {
        SubresourceStates { layers, states: (0..levels * layers).map(|_| Cell::new(state)).collect() }
    }

    pub fn get(&self, level: u32, layer: u32) -> State {
        self.states[(level * self.layers + layer) as usize].get()
    }

    /// Every subresource now in `state`, whatever it was.
    pub fn reset(&self, state: State) {
        for s in &self.states {
            s.set(state);
        }
    }

    fn set(&self, level: u32, layer: u32, state: State) {
        self.states[(level * self.layers + layer) as usize].set(state);
    }
}

/// An image whose subresources' states are tracked (`vk::Image`).
pub trait Tracked {
    fn raw(&self) -> vk::Image;
    /// All its levels and layers.
    fn whole(&self) -> Part;
    fn subresources(&self, part: &Part) -> vk::ImageSubresourceRange;
    fn states(&self) -> &SubresourceStates;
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
        State::Unknown => (S::ALL_COMMANDS, A::MEMORY_READ | A::MEMORY_WRITE, L::UNDEFINED),
        State::SampledAfterAny => (S::ALL_COMMANDS, A::MEMORY_READ | A::MEMORY_WRITE, L::SHADER_READ_ONLY_OPTIMAL),
    };
    Usage { stage, access, layout }
}

/// Barriers collected and issued together in one `vkCmdPipelineBarrier2`.
#[derive(Default)]
pub struct Barriers {
    memory: Vec<vk::MemoryBarrier2<'static>>,
    images: Vec<vk::ImageMemoryBarrier2<'static>>,
    buffers: Vec<vk::BufferMemoryBarrier2<'static>>,
}

impl Barriers {
    pub fn new() -> Barriers {
        Barriers::default()
    }

    /// All of `image` to `to`, keeping its contents.
    pub fn image(&mut self, image: &impl Tracked, to: State) -> &mut Self {
        self.part(image, &image.whole(), to, Contents::Keep)
    }

    /// All of `image` to `to`; what it held before is not needed.
    pub fn discard(&mut self, image: &impl Tracked, to: State) -> &mut Self {
        self.part(image, &image.whole(), to, Contents::Discard)
    }

    /// `part` of `image` to `to`. Within a level, consecutive layers in the same state share
    /// a barrier.
    pub fn part(&mut self, image: &impl Tracked, part: &Part, to: State, contents: Contents) -> &mut Self {
        for level in part.levels.clone() {
            self.level(image, level, part.layers.clone(), to, contents);
        }
        self
    }

    fn level(&mut self, image: &impl Tracked, level: u32, layers: Range<u32>, to: State, contents: Contents) {
        let states = image.states();
        let mut start = layers.start;
        while start < layers.end {
            let from = states.get(level, start);
            let mut end = start + 1;
            while end < layers.end && states.get(level, end) == from {
                end += 1;
            }
            let (src, dst) = (usage(from), usage(to));
            // A read after a read in the same layout needs no barrier where the earlier
            // state's stages already include the new one's (a table uploaded for every
            // shader stage, sampled by one): the write before it is visible there already.
            // The state stays the wider one.
            if from.read_only() && to.read_only() && src.layout == dst.layout && src.stage.contains(dst.stage) {
                start = end;
                continue;
            }
            self.images.push(
                vk::ImageMemoryBarrier2::default()
                    .src_stage_mask(src.stage)
                    .src_access_mask(src.access)
                    .dst_stage_mask(dst.stage)
                    .dst_access_mask(dst.access)
                    .old_layout(if contents == Contents::Discard { vk::ImageLayout::UNDEFINED } else { src.layout })
                    .new_layout(dst.layout)
                    .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .image(image.raw())
                    .subresource_range(image.subresources(&Part { levels: level..level + 1, layers: start..end })),
            );
            for layer in start..end {
                states.set(level, layer, to);
            }
            start = end;
        }
    }

    /// Every resource's accesses in `from` before every access in `to` after (a global
    /// memory barrier).
    pub fn memory(&mut self, from: State, to: State) -> &mut Self {
        let (src, dst) = (usage(from), usage(to));
        self.memory.push(
            vk::MemoryBarrier2::default()
                .src_stage_mask(src.stage)
                .src_access_mask(src.access)
                .dst_stage_mask(dst.stage)
                .dst_access_mask(dst.access),
        );
        self
    }

    /// A buffer that a copy wrote, made visible to the host (or to `to`).
    pub fn buffer(&mut self, buffer: vk::Buffer, from: State, to: State) -> &mut Self {
        let (src, dst) = (usage(from), usage(to));
        self.buffers.push(
            vk::BufferMemoryBarrier2::default()
                .src_stage_mask(src.stage)
                .src_access_mask(src.access)
                .dst_stage_mask(dst.stage)
                .dst_access_mask(dst.access)
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .buffer(buffer)
                .offset(0)
                .size(vk::WHOLE_SIZE),
        );
        self
    }

    pub fn record(&mut self, device: &ash::Device, cmd: Recording<'_>) {
        if self.memory.is_empty() && self.images.is_empty() && self.buffers.is_empty() {
            return;
        }
        let info = vk::DependencyInfo::default()
            .memory_barriers(&self.memory)
            .image_memory_barriers(&self.images)
            .buffer_memory_barriers(&self.buffers);
        // SAFETY: cmd is recording; every barrier names a live image or buffer.
        unsafe { device.cmd_pipeline_barrier2(cmd.raw(), &info) };
        self.memory.clear();
        self.images.clear();
        self.buffers.clear();
    }
}
