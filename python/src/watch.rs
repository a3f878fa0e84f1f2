//! Long numeric work under Python: run on another thread with the GIL
//! released, while the calling thread checks for Ctrl-C (a pending
//! `KeyboardInterrupt`) and calls the progress callback every 50 ms.

use pendula::analysis::Watch;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

/// The counters the work writes and the calling thread reads.
#[derive(Default)]
pub(crate) struct Shared {
    done: AtomicUsize,
    total: AtomicUsize,
    stop: AtomicBool,
}

impl Watch for Shared {
    fn progress(&self, done: usize, total: usize) {
        self.done.fetch_max(done, Ordering::Relaxed);
        self.total.store(total, Ordering::Relaxed);
    }

    fn interrupted(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// Run `work` (no Symbolica call in it) on a worker thread; every 50 ms
/// check the interpreter's signals and call `progress(done, total)` when
/// given. A Ctrl-C (or an exception from `progress`) asks the work to stop,
/// waits for it (the library stops within a cell or a point) and is raised.
pub(crate) fn watched<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&Shared) -> T + Send,
) -> PyResult<T> {
    let shared = Shared::default();
    let mut raised: Option<PyErr> = None;
    let mut last = (usize::MAX, 0);
    let result = std::thread::scope(|scope| {
        let handle = scope.spawn(|| work(&shared));
        loop {
            let finished = py.allow_threads(|| {
                for _ in 0..10 {
                    if handle.is_finished() {
                        return true;
                    }
                    std::thread::sleep(Duration::from_millis(5));
                }
                false
            });
            if raised.is_none() {
                let now = (
                    shared.done.load(Ordering::Relaxed),
                    shared.total.load(Ordering::Relaxed),
                );
                let step = match (progress, now != last) {
                    (Some(cb), true) => cb.call1(now).map(|_| ()),
                    _ => Ok(()),
                };
                last = now;
                if let Err(e) = step.and_then(|_| py.check_signals()) {
                    shared.stop.store(true, Ordering::Relaxed);
                    raised = Some(e);
                }
            }
            if finished {
                break;
            }
        }
        py.allow_threads(|| handle.join())
    });
    if let Some(e) = raised {
        return Err(e);
    }
    result.map_err(|_| {
        pyo3::exceptions::PyRuntimeError::new_err("pendula: the worker thread panicked")
    })
}
