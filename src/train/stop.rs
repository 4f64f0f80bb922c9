//! A request to stop runs after their current update: set by a signal handler (the command
//! line's SIGINT/SIGTERM), read by every run it was given to, also runs on other threads.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::rollout::Task;

use super::Observer;

/// Whether, and by which signal, runs were asked to stop: 0 while none was, else the signal's
/// number (e.g. 15 for SIGTERM). Clones share the request.
#[derive(Clone, Debug, Default)]
pub struct StopRequest(Arc<AtomicUsize>);

impl StopRequest {
    /// No stop requested yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks every run holding this request to stop, naming `signal` (a positive number).
    pub fn request(&self, signal: i32) {
        self.0.store(signal.max(1) as usize, Ordering::SeqCst);
    }

    /// The signal that asked for the stop, if one did.
    pub fn signal(&self) -> Option<i32> {
        match self.0.load(Ordering::SeqCst) {
            0 => None,
            s => Some(s as i32),
        }
    }

    /// The shared counter, for `signal_hook::flag::register_usize`.
    pub fn counter(&self) -> Arc<AtomicUsize> {
        self.0.clone()
    }
}

impl<T: Task> Observer<T> for StopRequest {
    fn stop_requested(&self) -> bool {
        self.signal().is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_request_is_seen_by_every_clone() {
        let request = StopRequest::new();
        let seen = request.clone();
        assert_eq!(seen.signal(), None);
        request.request(15);
        assert_eq!(seen.signal(), Some(15));
    }
}
