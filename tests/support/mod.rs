//! Shared test support.
pub mod fmu;
pub mod fuzz;
