//! Shared test support.
pub mod fmu;
