//! The worker threads of the commands that run in parallel (`--threads`).

use crate::output::Failure;

/// Runs `work` on a pool of `threads` worker threads, or on rayon's global pool (one
/// thread per core) without a count. Results never depend on the count: the
/// parallel work collects its results in a fixed order.
pub(crate) fn on_threads<R: Send>(
    threads: Option<u64>,
    work: impl FnOnce() -> R + Send,
) -> Result<R, Failure> {
    match threads {
        Some(t) => Ok(rayon::ThreadPoolBuilder::new()
            .num_threads(usize::try_from(t)?)
            .build()?
            .install(work)),
        None => Ok(work()),
    }
}
