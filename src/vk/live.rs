//! How many objects owning Vulkan handles are alive, for soak runs: after any number of
//! frames, resizes and reloads the count must come back to where it was. Each owner holds a
//! `Live`, counted while it exists.

use std::sync::atomic::{AtomicUsize, Ordering};

static LIVE: AtomicUsize = AtomicUsize::new(0);

/// Counted while it lives; a field of every owner of Vulkan handles.
#[derive(Debug)]
pub struct Live(());

impl Live {
    pub fn new() -> Live {
        LIVE.fetch_add(1, Ordering::Relaxed);
        Live(())
    }
}

impl Default for Live {
    fn default() -> Self {
        Live::new()
    }
}

impl Drop for Live {
    fn drop(&mut self) {
        LIVE.fetch_sub(1, Ordering::Relaxed);
    }
}

/// Owners of Vulkan handles alive in this process.
pub fn count() -> usize {
    LIVE.load(Ordering::Relaxed)
}

/// The process's resident memory in KiB (Linux; 0 where it cannot be read).
pub fn resident_kib() -> u64 {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1).and_then(|p| p.parse::<u64>().ok()))
        .map_or(0, |pages| pages * 4)
}
