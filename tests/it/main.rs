//! The integration tests, one binary: the CLI, the FMU's exported C functions, the physics
//! against closed forms, determinism, robustness and the readers. Each module holds one
//! area. `tests/no_allocation.rs` and `tests/memory.rs` are binaries of their own, because
//! each installs a counting global allocator whose process-wide counters the other tests'
//! threads would disturb (they run without libtest's harness, tests/support/alone.rs).
#![allow(unsafe_code)]
#![allow(clippy::disallowed_methods)] // references computed with the standard library

#[path = "../support/mod.rs"]
mod support;

mod accuracy;
mod cli;
mod cli_activity;
mod cli_studies;
mod cli_trials;
mod contact_quadrature;
mod determinism;
mod dynamics;
mod fmi_exports;
mod fmi_fuzz;
mod kernel_reference;
mod model_description;
mod multiyear;
mod reader_fuzz;
mod robustness;
mod surface;
mod yearly;
