//! Stage 5: numbers in time. Integrators of y' = f(t, y) ([`integrate`]: the
//! paper's RK4 and DOP853 with dense output), sampled trajectories
//! (`simulate`), and T-periodic orbits by shooting with their Floquet
//! multipliers, the eigenvalues of the monodromy matrix ([`floquet`]). Every
//! right-hand side is a [`crate::compile::system::System`]; no Symbolica call.

pub mod branching;
pub mod continuation;
pub mod curve;
pub mod dop853;
pub mod floquet;
pub mod free_period;
pub mod homotopy;
pub mod hopf;
pub mod integrate;
pub mod simulate;

use crate::compile::evaluate::EvaluateError;

/// Why numeric work failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NumericError {
    /// An integration failed.
    #[error(transparent)]
    Integrate(#[from] integrate::IntegrateError),
    /// Shooting found no periodic orbit.
    #[error(transparent)]
    Shooting(#[from] floquet::ShootingError),
    /// The right-hand side could not be built.
    #[error(transparent)]
    Evaluate(#[from] EvaluateError),
    /// A result that must be finite is not: what, and its value.
    #[error("{0}")]
    NotFinite(String),
}

/// The thread pool of numeric work (tables, stability grids): one thread per
/// core, owned by pendula. Rayon's global pool is not used, since a
/// dependency may size it for its own work; the closures run here call
/// generated code only, never Symbolica.
pub fn pool() -> &'static rayon::ThreadPool {
    static POOL: std::sync::OnceLock<rayon::ThreadPool> = std::sync::OnceLock::new();
    POOL.get_or_init(|| {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("pendula-numeric-{i}"))
            .build()
            .expect("a thread pool of one thread per core")
    })
}

/// `f` over `items` on [`pool`], results in the order of the items (so the
/// output does not depend on the number of threads). `f` must not call
/// Symbolica.
pub fn parallel_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    use rayon::prelude::*;
    pool().install(|| items.par_iter().map(f).collect())
}
