//! GPU timing with timestamp query pools: one pool per frame in flight, a pair of
//! timestamps around every named scope, read back only after that frame's fence, so the
//! queue never stalls on a query.
//!
//! A scope that begins (or a parent that ends) right after a scope ended shares that
//! timestamp, so consecutive passes tile the frame with no gaps: their times add up to
//! the frame exactly, and a command recorded between two scopes counts toward the next.

use std::sync::Arc;

use ash::vk;

use super::commands::Recording;
use super::live::Live;
use super::Gpu;
use crate::error::{Error, Result, VkContext};

/// The name of the whole-frame entry of `results()`.
pub const FRAME: &str = "frame";

/// A finished scope: name, depth of nesting, and GPU time in milliseconds.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ScopeTime {
    pub name: String,
    pub depth: u32,
    pub ms: f64,
}

pub struct GpuTimer {
    _live: Live,
    gpu: Arc<Gpu>,
    pool: vk::QueryPool,
    capacity: u32,
    next: u32,
    scopes: Vec<(String, u32, u32, u32)>, // name, depth, begin query, end query
    open: Vec<usize>,
    /// The last timestamp written, when it closed a scope.
    last_end: Option<u32>,
    period_ns: f64,
    valid_mask: u64,
    /// Whether fine-grained scopes (each of the 16 layer passes) are stamped too.
    pub detail: bool,
}

impl GpuTimer {
    pub fn new(gpu: &Arc<Gpu>, capacity: u32) -> Result<GpuTimer> {
        if gpu.timestamp_valid_bits == 0 {
            return Err(Error::unsupported(&gpu.choice.name, ["timestamp queries"]));
        }
        let info = vk::QueryPoolCreateInfo::default().query_type(vk::QueryType::TIMESTAMP).query_count(capacity);
        // SAFETY: a valid create info on a live device.
        let pool = unsafe { gpu.device.create_query_pool(&info, None) }.vk("vkCreateQueryPool")?;
        let bits = gpu.timestamp_valid_bits;
        Ok(GpuTimer {
            _live: Live::new(),
            gpu: gpu.clone(),
            pool,
            capacity,
            next: 0,
            scopes: Vec::new(),
            open: Vec::new(),
            last_end: None,
            period_ns: f64::from(gpu.properties.limits.timestamp_period),
            valid_mask: if bits >= 64 { u64::MAX } else { (1u64 << bits) - 1 },
            detail: true,
        })
    }

    /// Starts a frame's recording: resets the pool inside the command buffer.
    pub fn reset(&mut self, cmd: Recording<'_>) {
        // SAFETY: cmd is recording; the previous results of this pool were read already.
        unsafe { self.gpu.device.cmd_reset_query_pool(cmd.raw(), self.pool, 0, self.capacity) };
        self.next = 0;
        self.scopes.clear();
        self.open.clear();
        self.last_end = None;
    }

    fn stamp(&mut self, cmd: Recording<'_>) -> u32 {
        let q = self.next;
        assert!(q < self.capacity, "more timestamps than the pool holds");
        // ALL_COMMANDS: the stamp is taken once everything recorded before it is done,
        // so consecutive scopes do not overlap and their times add up.
        // SAFETY: cmd is recording; q was reset by reset() in this command buffer.
        unsafe { self.gpu.device.cmd_write_timestamp2(cmd.raw(), vk::PipelineStageFlags2::ALL_COMMANDS, self.pool, q) };
        self.next += 1;
        q
    }

    pub fn begin(&mut self, cmd: Recording<'_>, name: impl Into<String>) {
        let q = match self.last_end.take() {
            Some(q) => q,
            None => self.stamp(cmd),
        };
        self.scopes.push((name.into(), self.open.len() as u32 + 1, q, u32::MAX));
        self.open.push(self.scopes.len() - 1);
    }

    pub fn end(&mut self, cmd: Recording<'_>) {
        let q = match self.last_end {
            Some(q) => q,
            None => self.stamp(cmd),
        };
        self.last_end = Some(q);
        let i = self.open.pop().expect("end() without begin()");
        self.scopes[i].3 = q;
    }

    /// The scopes of the frame recorded last; call only after its fence signalled.
    pub fn results(&self) -> Result<Vec<ScopeTime>> {
        if self.next == 0 {
            return Ok(Vec::new());
        }
        let mut ticks = vec![0u64; self.next as usize];
        // SAFETY: the frame that wrote these queries has completed (caller's contract), so
        // the results are available without WAIT.
        unsafe { self.gpu.device.get_query_pool_results(self.pool, 0, &mut ticks, vk::QueryResultFlags::TYPE_64) }
            .vk("vkGetQueryPoolResults")?;
        let ms = |b: u32, e: u32| {
            let delta = (ticks[e as usize] & self.valid_mask).wrapping_sub(ticks[b as usize] & self.valid_mask) & self.valid_mask;
            delta as f64 * self.period_ns * 1e-6
        };
        // The whole frame, first stamp to last, at depth 0; scopes from depth 1.
        let frame = ScopeTime { name: FRAME.into(), depth: 0, ms: ms(0, self.next - 1) };
        Ok(std::iter::once(frame)
            .chain(self.scopes.iter().map(|(name, depth, b, e)| ScopeTime { name: name.clone(), depth: *depth, ms: ms(*b, *e) }))
            .collect())
    }
}

impl Drop for GpuTimer {
    fn drop(&mut self) {
        // SAFETY: no pending frame writes into the pool (owners wait first).
        unsafe { self.gpu.device.destroy_query_pool(self.pool, None) };
    }
}
