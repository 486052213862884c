//! Shared test support.
pub mod alone;
/// Only in the test targets, where cargo names the binary.
#[cfg(test)]
pub mod cli;
pub mod counting;
pub mod fmu;
pub mod fuzz;
