//! Command pools, per-frame command buffers with their fence, and one-shot submissions.

use std::sync::Arc;

use ash::vk;

use super::live::Live;
use super::Gpu;
use crate::error::{Result, VkContext};

/// A command buffer in the recording state, borrowed for as long as it records: this
/// crate's pools hand them out (`CommandPool::run_once`, `FrameSlot::begin`); a raw one of
/// an application's is vouched for by whoever wraps it (`Recording::from_raw`).
#[derive(Clone, Copy, Debug)]
pub struct Recording<'a> {
    raw: vk::CommandBuffer,
    _recording: std::marker::PhantomData<&'a mut vk::CommandBuffer>,
}

impl Recording<'_> {
    /// An application's command buffer, as one this crate records into.
    ///
    /// # Safety
    /// `raw` must be a primary command buffer of the device the crate records for, in the
    /// recording state, outside any render pass or rendering, from a pool of the queue
    /// family the crate was given, and recorded by no other thread while this lives.
    pub unsafe fn from_raw(raw: vk::CommandBuffer) -> Self {
        Recording { raw, _recording: std::marker::PhantomData }
    }

    /// The handle, for a Vulkan call.
    pub fn raw(self) -> vk::CommandBuffer {
        self.raw
    }
}

pub struct CommandPool {
    _live: Live,
    gpu: Arc<Gpu>,
    pub raw: vk::CommandPool,
}

impl CommandPool {
    pub fn new(gpu: &Arc<Gpu>) -> Result<CommandPool> {
        let info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(gpu.queue_family)
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: a valid create info on a live device.
        let raw = unsafe { gpu.device.create_command_pool(&info, None) }.vk("vkCreateCommandPool")?;
        Ok(CommandPool { _live: Live::new(), gpu: gpu.clone(), raw })
    }

    pub fn allocate(&self) -> Result<vk::CommandBuffer> {
        let info =
            vk::CommandBufferAllocateInfo::default().command_pool(self.raw).level(vk::CommandBufferLevel::PRIMARY).command_buffer_count(1);
        // SAFETY: the pool is live and used from this thread only.
        let buffers = unsafe { self.gpu.device.allocate_command_buffers(&info) }.vk("vkAllocateCommandBuffers")?;
        Ok(buffers[0])
    }

    /// Records `f` into a fresh command buffer, submits it and waits for it.
    /// The device it allocates on.
    pub fn gpu(&self) -> &Arc<Gpu> {
        &self.gpu
    }

    pub fn run_once<T>(&self, f: impl FnOnce(Recording<'_>) -> Result<T>) -> Result<T> {
        let mut slot = FrameSlot::new(self)?;
        let cmd = slot.begin()?;
        let value = f(cmd)?;
        slot.submit(&[], &[])?;
        slot.wait()?;
        Ok(value)
    }
}

impl Drop for CommandPool {
    fn drop(&mut self) {
        // SAFETY: every command buffer of the pool has completed (owners wait first);
        // destroying the pool frees them.
        unsafe { self.gpu.device.destroy_command_pool(self.raw, None) };
    }
}

/// The longest a frame may take before the GPU is taken to have hung (a 4K frame on a
/// 2-core CPU rasterizer takes a few seconds).
pub const FENCE_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(120);

/// One command buffer and the fence that says when the GPU is done with it.
pub struct FrameSlot {
    _live: Live,
    gpu: Arc<Gpu>,
    pub cmd: vk::CommandBuffer,
    pub fence: vk::Fence,
    submitted: bool,
}

impl FrameSlot {
    /// The device it records for.
    pub fn gpu(&self) -> &Arc<Gpu> {
        &self.gpu
    }

    pub fn new(pool: &CommandPool) -> Result<FrameSlot> {
        let gpu = pool.gpu.clone();
        let cmd = pool.allocate()?;
        // SAFETY: a valid create info on a live device.
        let fence = unsafe { gpu.device.create_fence(&vk::FenceCreateInfo::default(), None) }.vk("vkCreateFence")?;
        Ok(FrameSlot { _live: Live::new(), gpu, cmd, fence, submitted: false })
    }

    /// Waits for the previous use of this slot, then starts recording.
    pub fn begin(&mut self) -> Result<Recording<'_>> {
        self.wait()?;
        let info = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: the fence wait above means the GPU is done with this buffer.
        unsafe {
            self.gpu.device.reset_command_buffer(self.cmd, vk::CommandBufferResetFlags::empty()).vk("vkResetCommandBuffer")?;
            self.gpu.device.begin_command_buffer(self.cmd, &info).vk("vkBeginCommandBuffer")?;
        }
        Ok(Recording { raw: self.cmd, _recording: std::marker::PhantomData })
    }

    pub fn submit(&mut self, wait: &[vk::SemaphoreSubmitInfo], signal: &[vk::SemaphoreSubmitInfo]) -> Result<()> {
        let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(self.cmd)];
        let submit = vk::SubmitInfo2::default().command_buffer_infos(&cmds).wait_semaphore_infos(wait).signal_semaphore_infos(signal);
        // SAFETY: the buffer is fully recorded; the fence is unsignalled (reset in wait()).
        unsafe { self.gpu.device.end_command_buffer(self.cmd) }.vk("vkEndCommandBuffer")?;
        self.gpu.note_submitted();
        // SAFETY: as above.
        if let Err(e) = unsafe { self.gpu.device.queue_submit2(self.gpu.queue, &[submit], self.fence) }.vk("vkQueueSubmit2") {
            // Whether any of it reached the GPU is unknown: let the queue drain before the
            // caller frees what the commands use.
            let _ = self.gpu.wait_idle();
            return Err(e);
        }
        self.submitted = true;
        Ok(())
    }

    /// Blocks until the last submission of this slot has finished (no-op if none), at most
    /// `FENCE_TIMEOUT`: a GPU that hangs ends the run with an error instead of hanging it.
    pub fn wait(&mut self) -> Result<()> {
        // Whatever the wait answers, the submission is not waited for twice: after an error
        // the fence's state is unknown, and waiting again could block for ever.
        if std::mem::take(&mut self.submitted) {
            // SAFETY: the fence belongs to this device and was submitted once.
            unsafe {
                self.gpu.device.wait_for_fences(&[self.fence], true, FENCE_TIMEOUT.as_nanos() as u64).vk("vkWaitForFences")?;
                self.gpu.device.reset_fences(&[self.fence]).vk("vkResetFences")?;
            }
        }
        Ok(())
    }
}

impl Drop for FrameSlot {
    fn drop(&mut self) {
        if let Err(e) = self.wait() {
            self.gpu.log_teardown("waiting for a frame at teardown", &e);
        }
        // SAFETY: the fence is no longer in use after the wait.
        unsafe { self.gpu.device.destroy_fence(self.fence, None) };
    }
}

/// A binary semaphore (a swapchain image's acquisition, say).
pub struct Semaphore {
    _live: Live,
    gpu: Arc<Gpu>,
    pub raw: vk::Semaphore,
}

impl Semaphore {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Semaphore> {
        // SAFETY: a valid create info on a live device.
        let raw = unsafe { gpu.device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }.vk("vkCreateSemaphore")?;
        Ok(Semaphore { _live: Live::new(), gpu: gpu.clone(), raw })
    }
}

impl Drop for Semaphore {
    fn drop(&mut self) {
        // SAFETY: owners drop a semaphore only after the submissions that wait on it completed.
        unsafe { self.gpu.device.destroy_semaphore(self.raw, None) };
    }
}
