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

/// A count of units done on several threads, told to a progress in order: each total is told under a lock,
/// so that the progress never hears a smaller total after a larger one, and the last it hears is the whole
/// (units that finish on different threads would otherwise report out of order).
pub(crate) struct Tally(std::sync::Mutex<usize>);

impl Tally {
    /// None done.
    pub(crate) fn new() -> Tally {
        Tally(std::sync::Mutex::new(0))
    }

    /// `n` more units done of `total`: the new total told to `progress`.
    pub(crate) fn add(&self, n: usize, total: usize, progress: &dyn Progress) {
        let mut done = self.0.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        *done += n;
        progress.done(*done, total);
    }
}
