//! The `airship` command-line front end as a library, so the benchmarks can drive the same code
//! paths (CSV recording, scenario loading) as the binary.

pub mod commands;
pub mod error;
pub mod files;
pub mod input;
pub mod output;
pub mod plot;
pub mod scenario;
pub mod units;
