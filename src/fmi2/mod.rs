//! The FMI 2.0 Co-Simulation interface (FMI 2.0.4 standard, sections 2 and 4). The physics
//! knows nothing of FMI: this module maps value references, statuses and the standard's
//! state machine onto [`crate::model::HipModel`]. Only [`exports`] holds `unsafe` code.

pub mod access;
pub mod docs;
pub mod instance;
pub mod logging;
pub mod run_warnings;
pub mod snapshot;
pub mod state;
pub mod variables;
pub mod xml;

#[allow(unsafe_code)]
pub mod exports;

pub use instance::Instance;
pub use snapshot::Snapshot;
pub use state::{FmiState, Status};
