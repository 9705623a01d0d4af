//! Progress of long work (maps, spreads), and asking it to stop: the work reports what it has done and
//! looks, between units, whether whoever waits for it still wants it. A plain closure `|done, total|` is a
//! progress that is never cancelled; a screen's job cancels its work when it is dropped
//! (a new request replaces it).

/// What long work reports to, and asks whether to go on.
pub trait Progress: Sync {
    /// `done` units of `total` are finished.
    fn done(&self, done: usize, total: usize);
    /// The result is no longer wanted: stop at the next unit.
    fn cancelled(&self) -> bool {
        false
    }
}

impl<F: Fn(usize, usize) + Sync> Progress for F {
    fn done(&self, done: usize, total: usize) {
        self(done, total)
    }
}
