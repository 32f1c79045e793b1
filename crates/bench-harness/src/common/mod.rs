//! Helpers that several experiments share: a leaf below every experiment, which
//! imports none of them (so that no experiment imports another).
//!
//! - [`output`]: where a sweep's files and figures go;
//! - [`figures`]: the tracks of a trajectory figure;
//! - [`stats`]: means and ranges over seeds;
//! - [`markdown`]: the pieces of the summaries' tables;
//! - [`configs`]: random learning configurations and the names of rewards;
//! - [`scenarios`]: the scenarios that more than one experiment runs.

pub(crate) mod configs;
pub(crate) mod figures;
pub(crate) mod markdown;
pub(crate) mod output;
pub(crate) mod scenarios;
pub(crate) mod stats;
