//! Atomic file replacement for every output file of the harness: the workspace's
//! one writer, [`skfacl_io`], re-exported under its historical path.
//!
//! A temporary file in the target's own folder is written, given mode `0o644`,
//! fsynced and renamed over the target; then the folder is fsynced (Unix). A
//! reader sees the old file or the complete new one, never a prefix, and the
//! replacement survives a power loss once the call returns.
//!
//! ```
//! # fn main() -> std::io::Result<()> {
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("summary.json");
//! skfacl_bench_harness::atomic::write_atomic(&path, b"{\"ok\": true}")?;
//! assert_eq!(std::fs::read(&path)?, b"{\"ok\": true}");
//! # Ok(())
//! # }
//! ```

pub use skfacl_io::{
    AtomicWrite, AtomicWriteError, DEFAULT_MODE, WriteStep, write_atomic, write_atomic_with,
};
