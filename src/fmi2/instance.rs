//! One FMU instance in safe Rust: its lifecycle through the standard's state machine
//! ([`super::state`]), experiment set-up, stepping, and taking and restoring snapshots
//! ([`super::snapshot`]). Value access by reference and status queries are in
//! [`super::access`]; the C boundary is in [`super::exports`].

use super::logging::{status_category, HostLogger, Log};
use super::run_warnings::RunWarnings;
use super::snapshot::{kernel_threads, Experiment, InputDerivativesSet, Snapshot};
use super::state::{allowed, FmiState, Status};
use super::variables::fmu_defaults;
use crate::gait::host::{InputDerivatives, HOST_INPUTS, MAX_INPUT_ORDER};
use crate::gait::{BuiltinWalking, GaitSignal, HostInput, LoadSpec};
use crate::model::{HipModel, ModelError, RunWindow, Violation};
use crate::params::{InputSource, Params, WearLaw};
use crate::surface::DamageFigures;

/// One FMU instance.
pub struct Instance {
    /// The instance name given by the host.
    pub name: String,
    pub(super) log: Log,
    pub(super) current: Snapshot,
    pub(super) damage_cache: Option<(f64, u64, DamageFigures)>,
    /// Whether a host-driven model left initialization with no load set: a dislocation then
    /// gets the hint of docs/coupling.md, "Start the FMU under its first load".
    pub(super) started_unloaded: bool,
    /// The warnings the run logged, for the summary of `results_dir`.
    pub(super) run_warnings: RunWarnings,
    pub(super) strings: Vec<std::ffi::CString>,
    #[cfg(feature = "test-hooks")]
    pub(super) panic_armed: bool,
}

/// The host's input derivatives for the next step: every order of all six (unset ones 0) if
/// any was set, and whether the three angles' first derivatives were all set (then the angle
/// rates are the derivatives of the angles' polynomials).
fn host_derivatives(set: &InputDerivativesSet) -> (Option<InputDerivatives>, bool) {
    let any = set.iter().flatten().any(Option::is_some);
    (
        any.then(|| set.map(|orders| orders.map(|d| d.unwrap_or(0.0)))),
        set[3..].iter().all(|orders| orders[0].is_some()),
    )
}

/// No input derivatives set.
const NO_DERIVATIVES: InputDerivativesSet = [[None; MAX_INPUT_ORDER]; HOST_INPUTS];

/// Tolerance on the communication point: `fmi2DoStep`'s `currentCommunicationPoint` must be
/// the instance's time within this fraction of max(|t|, h), s/s.
const TIME_MATCH: f64 = 1e-9;

/// Logged (category `logEvents`) when a run selects Eq. 33: the outputs take its largest
/// element, where the CLI's summary searches between the element centres.
pub const KANG2009_OUTPUTS_ARE_ELEMENTS: &str = "wear_law = kang2009: wear_depth_max and annual_wear_depth are the largest element's Eq. 33 wear; where that law's largest wear lies on the edge of the always-loaded region they fall short of the surface's maximum, which the CLI's summary and the summary.json of results_dir give (on the 22 mm head at 300 um at the default accuracy by 4.4e-3: docs/accuracy.md, \"Maxima between the element centres\")";

impl Instance {
    /// A new instance, after the GUID has been checked by the caller.
    pub fn new(name: String, logger: Option<Box<dyn HostLogger>>, logging_on: bool) -> Instance {
        Instance {
            name,
            log: Log::new(logger, logging_on),
            current: Snapshot {
                state: FmiState::Instantiated,
                params: fmu_defaults(),
                inputs: [0.0; 6],
                input_derivatives: NO_DERIVATIVES,
                experiment: Experiment {
                    start: 0.0,
                    stop: None,
                    tolerance: None,
                },
                model: None,
                last_successful_time: 0.0,
                run_time: 0.0,
            },
            damage_cache: None,
            started_unloaded: false,
            run_warnings: RunWarnings::default(),
            strings: Vec::new(),
            #[cfg(feature = "test-hooks")]
            panic_armed: false,
        }
    }

    /// The current FMI state.
    pub fn state(&self) -> FmiState {
        self.current.state
    }

    /// The model, once initialization has built it.
    pub fn model(&self) -> Option<&HipModel> {
        self.current.model.as_ref()
    }

    /// The parameters as set so far.
    pub fn params(&self) -> &Params {
        &self.current.params
    }

    /// Logs `text` with `status` and returns the status, moving to the error or fatal state
    /// where the status says so.
    pub fn fail(&mut self, status: Status, text: &str) -> Status {
        self.log.message(status, status_category(status), text);
        match status {
            Status::Error => self.current.state = FmiState::Error,
            Status::Fatal => self.current.state = FmiState::Fatal,
            _ => {}
        }
        status
    }

    /// Logs `text` as an error without changing the state: for functions this FMU does not
    /// provide (the instance stays usable).
    pub fn refuse(&self, text: &str) -> Status {
        self.log.message(Status::Error, "logStatusError", text);
        Status::Error
    }

    /// Logs an event message (category `logEvents`).
    pub fn event(&self, text: &str) {
        self.log.message(Status::Ok, "logEvents", text);
    }

    /// Logs a warning (category `logStatusWarning`) and returns `fmi2Warning`.
    pub fn warn(&self, text: &str) -> Status {
        self.log.message(Status::Warning, "logStatusWarning", text);
        Status::Warning
    }

    /// Checks that `function` may be called now; an illegal call is an error.
    pub fn check_state(&mut self, function: &str, states: &[FmiState]) -> Result<(), Status> {
        if states.contains(&self.current.state) {
            Ok(())
        } else {
            let text = format!(
                "{function} may not be called in state {:?} (illegal call sequence)",
                self.current.state
            );
            Err(self.fail(Status::Error, &text))
        }
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[String]) -> Status {
        if let Err(s) = self.check_state("fmi2SetDebugLogging", allowed::ANY_BUT_FATAL) {
            return s;
        }
        let unknown = self.log.set(logging_on, categories);
        if unknown.is_empty() {
            Status::Ok
        } else {
            self.warn(&format!(
                "fmi2SetDebugLogging: unknown log categories {}; they were ignored",
                unknown.join(", ")
            ))
        }
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Status {
        if let Err(s) = self.check_state("fmi2SetupExperiment", allowed::INSTANTIATED) {
            return s;
        }
        if !start.is_finite() {
            return self.fail(
                Status::Error,
                &format!("fmi2SetupExperiment: startTime {start} is not finite"),
            );
        }
        if let Some(stop) = stop {
            if !stop.is_finite() || stop < start {
                return self.fail(
                    Status::Error,
                    &format!("fmi2SetupExperiment: stopTime {stop} is not a finite time after startTime {start}"),
                );
            }
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && (1e-12..=1e-2).contains(&tol)) {
                return self.fail(
                    Status::Error,
                    &format!("fmi2SetupExperiment: tolerance {tol} must be between 1e-12 and 1e-2"),
                );
            }
        }
        self.current.experiment = Experiment { start, stop, tolerance };
        Status::Ok
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check_state("fmi2EnterInitializationMode", allowed::INSTANTIATED) {
            return s;
        }
        // Parameters and inputs may still change in initialization mode: the model is built
        // at `fmi2ExitInitializationMode`, or before, by the first read that needs it.
        self.current.state = FmiState::InitializationMode;
        Status::Ok
    }

    /// Builds the model from the parameters, the experiment and the inputs set so far. The
    /// model built before is dropped first, so that an instance never holds two (each is
    /// 7.4 MB at rho = 360: `cargo bench --bench memory`); it stays dropped if the build fails.
    pub(super) fn build_model(&mut self) -> Result<(), String> {
        self.current.model = None;
        self.damage_cache = None;
        self.run_warnings.clear();
        let c = &self.current;
        let mut params = c.params.clone();
        let mut replaced = None;
        if let Some(tol) = c.experiment.tolerance {
            if tol != params.relative_tolerance {
                replaced = Some(format!(
                    "the tolerance {tol} of fmi2SetupExperiment replaces relative_tolerance = {} for this run (docs/interface.md); the CLI's figures match at the same tolerance",
                    params.relative_tolerance
                ));
            }
            params.relative_tolerance = tol;
        }
        if let Some(text) = replaced {
            self.event(&text);
        }
        if params.wear_law == WearLaw::Kang2009 {
            self.event(KANG2009_OUTPUTS_ARE_ELEMENTS);
        }
        let c = &self.current;
        if params.geometry_update_cycles != 0 {
            return Err(format!(
                "geometry_update_cycles = {} asks for the multi-year run on an updated cup surface, which repeats a whole gait cycle that an FMU stepped by its host does not have; keep it 0 here and run `hipwear simulate --set service_years=N --set geometry_update_cycles=M`",
                params.geometry_update_cycles
            ));
        }
        let window = RunWindow {
            start: c.experiment.start,
            end: c.experiment.stop,
        };
        let signal: Box<dyn GaitSignal> = match params.input_source {
            InputSource::BuiltinWalking => Box::new(BuiltinWalking {
                body_weight: params.body_weight(),
                side: params.side,
            }),
            InputSource::Host => {
                let spec = LoadSpec {
                    convention: params.load_convention,
                    frame: params.load_frame,
                };
                let mut host = HostInput::new(window.start, spec);
                let (derivatives, angle_rates) = host_derivatives(&c.input_derivatives);
                host.advance(window.start, c.inputs, derivatives, angle_rates);
                Box::new(host)
            }
        };
        // The samples are kept only for a summary, and only where the run's end reserves
        // their room at once (no allocation while stepping).
        let keeps_samples = !params.results_dir.is_empty() && window.end.is_some();
        let mut model = HipModel::new(params, signal, window).map_err(|e| e.to_string())?;
        model.set_kernel_threads(kernel_threads());
        // Without `results_dir` the FMU gives no summary, so the samples are not kept; with it
        // and a stop time, they are, so that the summary it writes at fmi2Terminate finds its
        // maxima between the element centres as the CLI's does (else it says it could not).
        if !keeps_samples {
            model.stop_recording_samples();
        }
        self.current.last_successful_time = model.time();
        self.current.model = Some(model);
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: the initial state is solved from the inputs set so far.
    pub fn exit_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check_state("fmi2ExitInitializationMode", allowed::INITIALIZATION) {
            return s;
        }
        if let Err(text) = self.build_model() {
            return self.fail(Status::Error, &format!("fmi2ExitInitializationMode: {text}"));
        }
        let host_driven = self.current.model.as_ref().is_some_and(|m| m.host_input().is_some());
        self.started_unloaded = host_driven && self.current.inputs[..3].iter().all(|f| *f == 0.0);
        self.current.input_derivatives = NO_DERIVATIVES;
        self.current.state = FmiState::StepComplete;
        Status::Ok
    }

    /// `fmi2DoStep`: advances from `t` by `h`, sub-stepping with the model's own stepper.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if let Err(s) = self.check_state("fmi2DoStep", allowed::STEPPING) {
            return s;
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                Status::Error,
                &format!("fmi2DoStep: communicationStepSize {h} must be a finite number > 0"),
            );
        }
        let Some(model) = self.current.model.as_mut() else {
            return self.fail(Status::Error, "fmi2DoStep: the model was not initialized");
        };
        let now = model.time();
        if !t.is_finite() || (t - now).abs() > TIME_MATCH * t.abs().max(h).max(1.0) {
            let text = format!("fmi2DoStep: currentCommunicationPoint {t} s is not the instance's time {now} s");
            return self.fail(Status::Error, &text);
        }
        if model.host_input().is_some() {
            let (derivatives, angle_rates) = host_derivatives(&self.current.input_derivatives);
            if let Err(e) = model.set_host_input(self.current.inputs, derivatives, angle_rates) {
                return self.fail(Status::Error, &format!("fmi2DoStep: {e}"));
            }
        }
        self.current.input_derivatives = NO_DERIVATIVES;
        let started = std::time::Instant::now();
        let target = now + h;
        let (impacts, edge) = (model.dynamics().impacts, model.stats().edge_loading);
        // The last samples of the step wait for a full batch (or a read of the damage outputs,
        // fmi2Terminate): a host stepping at 1 ms then costs what one long run costs.
        let result = model.advance_to_deferred(target);
        let warnings = model.take_warnings();
        let events = (model.dynamics().impacts - impacts, !edge && model.stats().edge_loading);
        self.current.run_time += started.elapsed().as_secs_f64();
        self.current.last_successful_time = model.time();
        self.damage_cache = None;
        if events.0 > 0 {
            self.event(&format!(
                "{} impact(s) of the head on the cup between {t} s and {target} s",
                events.0
            ));
        }
        if events.1 {
            self.event(&format!(
                "edge loading: the contact patch crossed the cup rim between {t} s and {target} s"
            ));
        }
        for w in &warnings {
            self.log.message(Status::Warning, "logStatusWarning", w);
            self.run_warnings.push(w);
        }
        match result {
            Ok(()) if warnings.is_empty() => Status::Ok,
            Ok(()) => Status::Warning,
            Err(e) => {
                self.current.state = FmiState::StepFailed;
                let hint = match e {
                    ModelError::Limit(Violation::Dislocation { .. }) if self.started_unloaded => {
                        "; the FMU left initialization with no load, so the first step threw the head at the cup: set the first inputs in initialization mode (docs/coupling.md, \"Start the FMU under its first load\")"
                    }
                    _ => "",
                };
                let text = format!(
                    "fmi2DoStep from {t} s to {target} s was discarded at {} s: {e}{hint}",
                    self.current.last_successful_time
                );
                self.log.message(Status::Discard, "logStatusDiscard", &text);
                Status::Discard
            }
        }
    }

    /// `fmi2Terminate`: writes the result files when `results_dir` is set.
    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.check_state("fmi2Terminate", allowed::TERMINATE) {
            return s;
        }
        self.current.state = FmiState::Terminated;
        let swing = self.current.model.as_ref().and_then(|m| {
            m.stats()
                .swing_warning(m.params(), m.host_input().and_then(|h| h.held_share()))
        });
        let done = match &swing {
            Some(w) => {
                self.log
                    .message(Status::Warning, "logStatusWarning", &format!("fmi2Terminate: {w}"));
                self.run_warnings.push(w);
                Status::Warning
            }
            None => Status::Ok,
        };
        let dir = self.current.params.results_dir.clone();
        if dir.is_empty() {
            return done;
        }
        let Some(model) = self.current.model.as_mut() else {
            return done;
        };
        model.apply_pending_samples();
        let model = &*model;
        let warnings = self.run_warnings.sentences();
        match crate::report::write_results(std::path::Path::new(&dir), model, self.current.run_time, &warnings) {
            Ok(()) => {
                self.event(&format!("results written to {dir}"));
                done
            }
            Err(e) => {
                let text = format!("fmi2Terminate: could not write the results to {dir}: {e}");
                self.log.message(Status::Error, "logStatusError", &text);
                // The outputs stay readable: the state is Terminated, not Error.
                Status::Error
            }
        }
    }

    /// `fmi2Reset`: back to the state right after instantiation.
    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.check_state("fmi2Reset", allowed::ANY_BUT_FATAL) {
            return s;
        }
        let fresh = Instance::new(String::new(), None, false);
        self.current = fresh.current;
        self.damage_cache = None;
        self.run_warnings.clear();
        Status::Ok
    }

    /// `fmi2CancelStep`: the FMU steps synchronously, so there is never a step to cancel.
    pub fn cancel_step(&mut self) -> Status {
        self.refuse("fmi2CancelStep: this FMU runs fmi2DoStep synchronously and never returns fmi2Pending, so there is no step to cancel")
    }

    /// The time outputs refer to: the model's time, or the start time before there is a model.
    pub fn time(&self) -> f64 {
        self.model().map_or(self.current.experiment.start, HipModel::time)
    }

    /// `fmi2LastSuccessfulTime` of `fmi2GetRealStatus`, s.
    pub fn last_successful_time(&self) -> f64 {
        self.current.last_successful_time
    }

    /// A copy of the state (`fmi2GetFMUstate`).
    pub fn snapshot(&self) -> Snapshot {
        self.current.clone()
    }

    /// The current state written over `snapshot` in place, reusing its buffers
    /// (`fmi2GetFMUstate` with a state of ours: the standard's "typically reuses the memory").
    pub fn snapshot_into(&self, snapshot: &mut Snapshot) {
        snapshot.clone_from(&self.current);
    }

    /// Restores a state (`fmi2SetFMUstate`).
    pub fn restore(&mut self, snapshot: &Snapshot) {
        self.current.clone_from(snapshot);
        self.damage_cache = None;
    }

    /// Arms a panic inside the next exported call that reaches the instance: the test of
    /// the panic guard (cargo feature `test-hooks`). Not part of the FMI interface.
    #[cfg(feature = "test-hooks")]
    pub fn arm_panic_for_test(&mut self) {
        self.panic_armed = true;
    }

    /// Panics if armed (see [`Instance::arm_panic_for_test`]).
    #[cfg(feature = "test-hooks")]
    pub(super) fn maybe_panic(&mut self) {
        if std::mem::take(&mut self.panic_armed) {
            panic!("forced panic for the test of the panic guard");
        }
    }
}
