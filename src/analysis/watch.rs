//! Progress and interruption of long work: a caller's [`Watch`] over a
//! chart's cells or a branch's points.
//!
//! The work calls [`Watch::progress`] from its worker threads and asks
//! [`Watch::interrupted`] between cells and between points; an interrupted
//! chart is [`AnalysisError::Interrupted`](super::AnalysisError::Interrupted),
//! an interrupted continuation stops with
//! [`Stop::Interrupted`](crate::numeric::continuation::Stop::Interrupted)
//! and keeps the points it has. A host (a notebook, a progress bar) keeps its
//! own counters: both calls must be cheap and must not block.

/// What a caller is told of long work, and how it stops it.
pub trait Watch: Sync {
    /// `done` units of `total`: cells of a chart, or points of a branch (whose
    /// total is its point limit).
    fn progress(&self, _done: usize, _total: usize) {}
    /// Whether the caller asks the work to stop.
    fn interrupted(&self) -> bool {
        false
    }
}

/// No progress shown, never interrupted: what [`chart`](super::chart()) and
/// [`continuation`](super::continuation()) use.
#[derive(Clone, Copy, Debug, Default)]
pub struct Unwatched;

impl Watch for Unwatched {}
