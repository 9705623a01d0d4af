//! Long work (the optimiser, maps, spreads) as a [`Job`]: inline and deterministic for scripts and tests,
//! on a worker thread for the window, with progress the screens draw.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

/// A computation that runs inline (headless: deterministic) or on a worker thread (the window: the loop
/// never stalls), with progress the screens can show.
pub struct Job<T> {
    progress: Arc<JobProgress>,
    total: usize,
    rx: Option<mpsc::Receiver<T>>,
    pub(super) value: Option<T>,
}

/// A job's progress as its work sees it: units done, and whether the job was dropped (the work stops).
#[derive(Default)]
pub struct JobProgress {
    done: AtomicUsize,
    cancelled: std::sync::atomic::AtomicBool,
}

impl crate::progress::Progress for JobProgress {
    fn done(&self, done: usize, _total: usize) {
        self.done.store(done, Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        self.cancelled.load(Ordering::Relaxed)
    }
}

/// Where a long job runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compute {
    /// Here and now, before the call returns (scripts, `shot`, tests: deterministic).
    Inline,
    /// On a worker thread, the screen drawing its progress meanwhile (the window).
    Background,
}

impl<T> Drop for Job<T> {
    /// A job nobody waits for any more (a new request replaced it) asks its work to stop.
    fn drop(&mut self) {
        self.progress.cancelled.store(true, Ordering::Relaxed);
    }
}

impl<T: Send + 'static> Job<T> {
    /// Starts `work(progress)`: the work reports finished units out of `total` and may look whether it was
    /// cancelled (maps and spreads do, between rows and chunks).
    pub fn start(compute: Compute, total: usize, work: impl FnOnce(&JobProgress) -> T + Send + 'static) -> Job<T> {
        let progress = Arc::new(JobProgress::default());
        if compute == Compute::Background {
            let p = progress.clone();
            let (tx, rx) = mpsc::channel();
            // A large stack (reserved, not touched): an unoptimised build keeps every temporary of the
            // batch flight's inlined lane operations on it.
            let spawned = std::thread::Builder::new().stack_size(crate::batch::WORKER_STACK_BYTES).spawn(move || {
                let v = work(&p);
                let _ = tx.send(v);
            });
            if spawned.is_err() {
                // No thread to be had: nothing will come (the screen shows its progress, and Esc leaves).
                return Job { progress, total, rx: None, value: None };
            }
            Job { progress, total, rx: Some(rx), value: None }
        } else {
            let v = work(&progress);
            progress.done.store(total, Ordering::Relaxed);
            Job { progress, total, rx: None, value: Some(v) }
        }
    }

    /// The result once it is there.
    pub fn poll(&mut self) -> Option<&T> {
        if self.value.is_none()
            && let Some(rx) = &self.rx
            && let Ok(v) = rx.try_recv()
        {
            self.value = Some(v);
            self.progress.done.store(self.total, Ordering::Relaxed);
        }
        self.value.as_ref()
    }

    /// Fraction done, 0 to 1.
    pub fn progress(&self) -> f64 {
        self.progress.done.load(Ordering::Relaxed) as f64 / self.total.max(1) as f64
    }
}
