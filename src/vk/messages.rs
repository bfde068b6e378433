//! The count of validation messages (and of failures found outside the layer, such as a
//! leaked allocation) that a run's exit status answers to.

use std::sync::atomic::{AtomicUsize, Ordering};

/// Counts validation messages; shared with the debug callback through a raw pointer.
#[derive(Debug, Default)]
pub struct MessageCounter {
    count: AtomicUsize,
}

impl MessageCounter {
    pub fn count(&self) -> usize {
        self.count.load(Ordering::SeqCst)
    }

    /// Counts a failure found outside the layer (a leaked allocation) as a message.
    pub fn bump(&self) {
        self.count.fetch_add(1, Ordering::SeqCst);
    }
}
