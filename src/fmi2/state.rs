//! The standard's statuses and the co-simulation slave's state machine (FMI 2.0 section
//! 4.2.4, figure 9): which states each function may be called in.

/// `fmi2Status`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    /// `fmi2OK`.
    Ok = 0,
    /// `fmi2Warning`.
    Warning = 1,
    /// `fmi2Discard`.
    Discard = 2,
    /// `fmi2Error`.
    Error = 3,
    /// `fmi2Fatal`.
    Fatal = 4,
    /// `fmi2Pending` (never returned: the FMU steps synchronously).
    Pending = 5,
}

/// The states of a co-simulation slave (FMI 2.0 figure 9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum FmiState {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for `fmi2DoStep`.
    StepComplete,
    /// The last `fmi2DoStep` returned `fmi2Discard`.
    StepFailed,
    /// After `fmi2Terminate`.
    Terminated,
    /// A call returned `fmi2Error`.
    Error,
    /// A call returned `fmi2Fatal`.
    Fatal,
}

/// Sets of states a function may be called in.
pub mod allowed {
    use super::FmiState::{self, *};
    /// `fmi2SetupExperiment`, `fmi2EnterInitializationMode`.
    pub const INSTANTIATED: &[FmiState] = &[Instantiated];
    /// `fmi2ExitInitializationMode`.
    pub const INITIALIZATION: &[FmiState] = &[InitializationMode];
    /// `fmi2DoStep`.
    pub const STEPPING: &[FmiState] = &[StepComplete];
    /// `fmi2Terminate`.
    pub const TERMINATE: &[FmiState] = &[StepComplete, StepFailed];
    /// `fmi2GetXXX` and the output-side queries.
    pub const GET: &[FmiState] = &[InitializationMode, StepComplete, StepFailed, Terminated, Error];
    /// `fmi2GetStatus` and its typed variants.
    pub const STATUS: &[FmiState] = &[StepComplete, StepFailed, Terminated];
    /// `fmi2SetXXX` (which variables may be set is checked per variable).
    pub const SET: &[FmiState] = &[Instantiated, InitializationMode, StepComplete];
    /// State snapshots, `fmi2Reset`, `fmi2SetDebugLogging`.
    pub const ANY_BUT_FATAL: &[FmiState] = &[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ];
}
