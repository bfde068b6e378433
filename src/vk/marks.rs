//! Which recorded command buffers finished. A context that records commands into command
//! buffers it does not submit cannot wait on the queue (another thread may be using it);
//! it can only watch its own work. Each marked recording ends by writing its serial into a
//! slot of a small host-visible buffer, once every command before it on the queue is done;
//! the host reads the slot, without waiting, to learn that the recording has run.
//!
//! A serial is pending from its recording until its mark is seen or the owner discards
//! it (the caller vouches that it will never run). Slots are reused round the ring: a
//! recording whose slot still belongs to a pending one is refused, so that no pending
//! recording's answer is ever lost.

use std::collections::BTreeSet;
use std::sync::{Arc, Mutex, MutexGuard};

use ash::vk;
use gpu_allocator::MemoryLocation;

use super::memory::Buffer;
use super::record::Recorder;
use super::sync::State;
use super::Gpu;
use crate::error::{Error, Result};

/// How many recordings may be pending at once.
pub const SLOTS: u64 = 64;

pub struct Marks {
    buffer: Buffer,
    state: Mutex<Ledger>,
}

#[derive(Default)]
struct Ledger {
    /// The serial of the latest recording (0: none yet).
    recorded: u64,
    /// The latest serial seen finished (0: none).
    finished: u64,
    /// Recorded, neither seen finished nor discarded.
    pending: BTreeSet<u64>,
}

impl Marks {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Marks> {
        let mut buffer = Buffer::new(gpu, "recording marks", SLOTS * 8, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?;
        buffer.mapped_mut().fill(0);
        Ok(Marks { buffer, state: Mutex::new(Ledger::default()) })
    }

    /// The serial of a new recording, pending from now; refused while the recording that
    /// last used its slot is still pending.
    pub fn begin(&self) -> Result<u64> {
        let mut ledger = self.ledger();
        let serial = ledger.recorded + 1;
        if ledger.pending.contains(&(serial.saturating_sub(SLOTS))) {
            return Err(Error::FramesPending { frames: ledger.pending.iter().copied().collect() });
        }
        ledger.recorded = serial;
        ledger.pending.insert(serial);
        Ok(serial)
    }

    /// Records the mark of `serial` at the current end of `rec`: written once everything
    /// before it on the queue is done.
    pub fn record_end(&self, rec: &mut Recorder, serial: u64) {
        rec.barriers.memory(State::Unknown, State::TransferDst);
        rec.flush();
        let gpu = rec.gpu;
        // SAFETY: `rec.cmd` is recording outside any rendering (the recorder's contract), the
        // buffer is live and TRANSFER_DST, and offset and size are multiples of 4 within it.
        unsafe { gpu.device.cmd_update_buffer(rec.cmd.raw(), self.buffer.raw, (serial % SLOTS) * 8, &serial.to_le_bytes()) };
        rec.barriers.buffer(self.buffer.raw, State::TransferDst, State::HostRead);
        rec.flush();
    }

    /// The recordings not yet seen finished (and not discarded), oldest first. It waits
    /// for nothing: a recording submitted but still running is pending.
    pub fn pending(&self) -> Vec<u64> {
        self.ledger().pending.iter().copied().collect()
    }

    /// Whether a recording of serial `since` or later has been seen finished.
    pub fn finished_since(&self, since: u64) -> bool {
        self.ledger().finished >= since
    }

    /// The serial the next recording will have.
    pub fn next(&self) -> u64 {
        self.ledger().recorded + 1
    }

    /// Forgets every pending recording, as if it had run: the caller's word that none of
    /// them will.
    pub fn discard(&self) -> Vec<u64> {
        std::mem::take(&mut self.ledger().pending).into_iter().collect()
    }

    /// The ledger, brought up to date with what the GPU has written.
    fn ledger(&self) -> MutexGuard<'_, Ledger> {
        // A panic while the ledger was held leaves it consistent (each update is one step).
        let mut ledger = self.state.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let base = self.buffer.mapped().as_ptr();
        let seen: Vec<u64> = ledger
            .pending
            .iter()
            .copied()
            .filter(|&serial| {
                let at = ((serial % SLOTS) * 8) as usize;
                // SAFETY: the slot is an 8-byte-aligned u64 inside the live mapping (its size
                // is SLOTS * 8, the mapping's start is aligned); the GPU may write it at any
                // moment, so it is read volatile, and memory of this location is coherent.
                let written = unsafe { std::ptr::read_volatile(base.add(at).cast::<u64>()) };
                u64::from_le(written) == serial
            })
            .collect();
        for serial in seen {
            ledger.pending.remove(&serial);
            ledger.finished = ledger.finished.max(serial);
        }
        ledger
    }
}
