//! Which recorded command buffers ran. Whoever owns objects that recorded commands refer
//! to can ask, once the device is idle and before destroying them, whether some recorded
//! work never ran: such a command buffer must never be submitted afterwards. Each marked
//! recording writes its serial into a slot of a small host-visible buffer when the GPU
//! reaches it; the last `SLOTS` recordings are answered for.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use super::memory::Buffer;
use super::record::Recorder;
use super::sync::State;
use super::Gpu;
use crate::error::Result;

/// How many of the latest recordings are answered for.
const SLOTS: u64 = 64;

pub struct Marks {
    buffer: Buffer,
    /// The serial of the latest recording (0: none yet).
    recorded: AtomicU64,
}

impl Marks {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Marks> {
        let mut buffer = Buffer::new(gpu, "recording marks", SLOTS * 8, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?;
        buffer.mapped_mut().fill(0);
        Ok(Marks { buffer, recorded: AtomicU64::new(0) })
    }

    /// Marks a new recording at the start of `rec`: the mark is written once everything
    /// before it on the queue is done (a wait the first barriers of a frame that forgot
    /// its states make anyway).
    pub fn record(&self, rec: &mut Recorder) {
        let serial = self.recorded.fetch_add(1, Ordering::Relaxed) + 1;
        rec.barriers.memory(State::Unknown, State::TransferDst);
        rec.flush();
        let gpu = rec.gpu;
        // SAFETY: `rec.cmd` is recording outside any rendering (the recorder's contract), the
        // buffer is live and TRANSFER_DST, and offset and size are multiples of 4 within it.
        unsafe { gpu.device.cmd_update_buffer(rec.cmd.raw(), self.buffer.raw, (serial % SLOTS) * 8, &serial.to_le_bytes()) };
        // Flushed with the next batch: the mark visible to the host after the device idles.
        rec.barriers.buffer(self.buffer.raw, State::TransferDst, State::HostRead);
    }

    /// The serials among the latest `SLOTS` recordings whose mark the GPU never wrote: they
    /// were not submitted (or had not run). Only meaningful while the device is idle.
    pub fn never_ran(&self) -> Vec<u64> {
        let recorded = self.recorded.load(Ordering::Relaxed);
        let bytes = self.buffer.mapped();
        (recorded.saturating_sub(SLOTS - 1).max(1)..=recorded)
            .filter(|serial| {
                let at = ((serial % SLOTS) * 8) as usize;
                let written = bytes.get(at..at + 8).and_then(|b| b.try_into().ok()).map(u64::from_le_bytes);
                written != Some(*serial)
            })
            .collect()
    }
}
