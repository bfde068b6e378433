//! The count of validation messages (and of failures found outside the layer, such as a
//! leaked allocation) that a run's exit status answers to.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Counts validation messages; shared with the debug callback through a raw pointer.
#[derive(Debug, Default)]
pub struct MessageCounter {
    count: AtomicUsize,
    /// The best-practices checks' message names, in order (where they are on): advice, not
    /// failures, which a test may hold a run to.
    advice: Mutex<Vec<String>>,
}

impl MessageCounter {
    pub fn count(&self) -> usize {
        self.count.load(Ordering::SeqCst)
    }

    /// Counts a failure found outside the layer (a leaked allocation) as a message.
    pub fn bump(&self) {
        self.count.fetch_add(1, Ordering::SeqCst);
    }

    /// Keeps a best-practices message's name.
    pub fn advise(&self, name: &str) {
        if let Ok(mut advice) = self.advice.lock() {
            advice.push(name.to_string());
        }
    }

    /// The best-practices messages so far, by name (`UNASSIGNED-BestPractices-...`).
    pub fn advice(&self) -> Vec<String> {
        self.advice.lock().map(|a| a.clone()).unwrap_or_default()
    }
}
