//! `HipModel`: the one object a driver (the CLI, the FMU, a Rust user) steps with
//! [`HipModel::advance_to`] and reads outputs from. It knows nothing of FMI.

pub mod clock;
pub mod evolution;
pub mod limits;
pub mod outputs;
pub mod stats;
mod stepping;
pub mod worn_peak;

pub use clock::{Sample, SampleClock};
pub use limits::{LimitMonitor, Violation};
pub use outputs::Outputs;
pub use stats::RunStats;

use crate::dynamics::stepper::StepError;
use crate::dynamics::{HeadBody, HeadDynamics};
use crate::gait::conventions::resolve;
use crate::gait::host::InputDerivatives;
use crate::gait::{BuiltinWalking, GaitSignal, HostInput, LoadSpec};
use crate::params::{GridChosenBy, InputSource, ParamError, Params};
use crate::surface::{
    Accumulators, ContactSample, CupFrame, CupMesh, DamageFigures, DamageSettings, KernelThreads, Surface,
};
use stepping::{contact_at, Stepping};

/// Why a model could not be built or advanced.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    /// A parameter is out of range.
    Parameter(ParamError),
    /// The integrator failed.
    Integration(StepError),
    /// A time before the model's current time was requested.
    TimeBackwards {
        /// The model's time, s.
        now: f64,
        /// The requested time, s.
        requested: f64,
    },
    /// The requested time is not a finite number.
    NonFiniteTime,
    /// A saved state could not be read back.
    BadSnapshot(String),
    /// Host inputs were given to a model not driven by a host.
    NotHostDriven,
    /// A validity limit was passed; the run is valid up to the step before.
    Limit(Violation),
    /// The head found no quasi-static equilibrium on the evolved cup surface.
    NoEquilibrium {
        /// Year of service, from 1.
        year: u32,
        /// Time in the gait cycle, s.
        time: f64,
        /// Force left unbalanced, N.
        residual: f64,
    },
    /// A surface update would diverge: its gain reached [`evolution::UNSTABLE_GAIN`]
    /// (docs/multiyear.md, "Stability of the updates").
    UnstableUpdate {
        /// Year of service, from 1.
        year: u32,
        /// Cycles of the block, 1.
        cycles: f64,
        /// The block's update gain, 1.
        gain: f64,
        /// The most cycles a block may hold with a gain of at most 1, 1.
        steady_cycles: f64,
    },
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelError::Parameter(e) => e.fmt(f),
            ModelError::Integration(e) => e.fmt(f),
            ModelError::TimeBackwards { now, requested } => {
                write!(f, "cannot advance the model from t = {now} s back to t = {requested} s")
            }
            ModelError::NonFiniteTime => f.write_str("the requested time is not a finite number"),
            ModelError::NoEquilibrium { year, time, residual } => write!(
                f,
                "in year {year} of service the head found no equilibrium on the worn cup surface at t = {time:.4} s of the cycle ({residual:.3e} N unbalanced)"
            ),
            ModelError::UnstableUpdate {
                year,
                cycles,
                gain,
                steady_cycles,
            } => write!(
                f,
                "in year {year} of service a surface update of {cycles:.0} cycles would diverge: an error in an element's depth would come back from each update {:.2} times over (update gain {gain:.2}, unstable from {}); set geometry_update_cycles to at most {steady_cycles:.0}, which keeps the gain at or below 1 (docs/multiyear.md, \"Stability of the updates\")",
                gain - 1.0,
                evolution::UNSTABLE_GAIN
            ),
            ModelError::BadSnapshot(why) => write!(f, "the saved model state cannot be read: {why}"),
            ModelError::NotHostDriven => {
                f.write_str("the model's input is not set by a host (input_source is not host)")
            }
            ModelError::Limit(v) => v.fmt(f),
        }
    }
}

impl std::error::Error for ModelError {}

impl ModelError {
    /// Whether a validity limit stopped the run (the CLI's exit status 3): a limit passed, or
    /// surface updates that would diverge.
    pub fn is_validity_limit(&self) -> bool {
        matches!(self, ModelError::Limit(_) | ModelError::UnstableUpdate { .. })
    }
}

impl From<StepError> for ModelError {
    fn from(e: StepError) -> Self {
        ModelError::Integration(e)
    }
}

/// Where and how a run starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunWindow {
    /// Start time, s.
    pub start: f64,
    /// End time, if known ahead (shortens the last wear sample), s.
    pub end: Option<f64>,
}

/// The hip model: parameters, input, head dynamics, and the figures gathered at the samples.
/// Cloning copies the whole state (an FMU state snapshot).
pub struct HipModel {
    params: Params,
    signal: Box<dyn GaitSignal>,
    spec: LoadSpec,
    body: HeadBody,
    cup: CupFrame,
    dynamics: HeadDynamics,
    surface: Surface,
    clock: SampleClock,
    stats: RunStats,
    time: f64,
    limits: LimitMonitor,
    warnings: Vec<String>,
    grid_chosen_by: GridChosenBy,
}

/// The input signal a parameter set asks for when it names a builtin one.
pub fn builtin_signal(p: &Params) -> Option<Box<dyn GaitSignal>> {
    match p.input_source {
        InputSource::BuiltinWalking => Some(Box::new(BuiltinWalking {
            body_weight: p.body_weight(),
            side: p.side,
        })),
        InputSource::Host => None,
    }
}

impl HipModel {
    /// A model of `params` driven by `signal`, starting as `params.initial_state` says.
    /// A grid left to `accuracy` is chosen here ([`Params::grid`]); [`HipModel::params`] holds
    /// the values used.
    pub fn new(params: Params, signal: Box<dyn GaitSignal>, window: RunWindow) -> Result<HipModel, ModelError> {
        params.validate().map_err(ModelError::Parameter)?;
        let mut warnings: Vec<String> = params.grid_shortfall().into_iter().collect();
        let (params, grid_chosen_by) = params.with_grid();
        if !window.start.is_finite() || window.end.is_some_and(|e| !e.is_finite()) {
            return Err(ModelError::NonFiniteTime);
        }
        let spec = signal.load_spec();
        let body = HeadBody::from_params(&params);
        let dynamics = HeadDynamics::start(&params, &body, signal.as_ref(), spec, window.start);
        let mut surface = Surface::new(&params);
        if let Some(end) = window.end {
            surface.expect_samples(((end - window.start) / params.wear_sample_interval).ceil().max(0.0) as usize + 2);
            if *surface.sample_record() == crate::surface::SampleRecord::Full {
                warnings.push(crate::surface::peak_search::RECORD_FULL.to_string());
            }
        }
        Ok(HipModel {
            surface,
            cup: CupFrame::from_params(&params),
            clock: SampleClock::new(window.start, params.wear_sample_interval, window.end),
            stats: RunStats::default(),
            time: window.start,
            limits: LimitMonitor::new(&params),
            warnings,
            grid_chosen_by,
            params,
            signal,
            spec,
            body,
            dynamics,
        })
    }

    /// The builtin walking cycle with `params`, over `cycles` cycles from t = 0.
    pub fn builtin_walking(mut params: Params, cycles: f64) -> Result<HipModel, ModelError> {
        params.input_source = InputSource::BuiltinWalking;
        let signal = builtin_signal(&params).expect("builtin source");
        let end = cycles * signal.period().unwrap_or(params.cycle_period);
        HipModel::new(
            params,
            signal,
            RunWindow {
                start: 0.0,
                end: Some(end),
            },
        )
    }

    /// The parameters, with the grid the run uses written in.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Whether the grid was chosen from `accuracy` or set by the user.
    pub fn grid_chosen_by(&self) -> GridChosenBy {
        self.grid_chosen_by
    }

    /// The model's current time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Figures gathered at the samples so far.
    pub fn stats(&self) -> &RunStats {
        &self.stats
    }

    /// The head dynamics (integrator state, impact speed).
    pub fn dynamics(&self) -> &HeadDynamics {
        &self.dynamics
    }

    /// The head body (mass, contact law).
    pub fn body(&self) -> &HeadBody {
        &self.body
    }

    /// The cup frame.
    pub fn cup(&self) -> &CupFrame {
        &self.cup
    }

    /// Advances the model to time `t`, s, and applies every sample taken to the surface sums.
    /// With a signal known ahead the step sequence does not depend on `t` (outputs come from
    /// the dense output); a host-driven signal makes the last step land on `t`.
    pub fn advance_to(&mut self, t: f64) -> Result<(), ModelError> {
        let result = self.advance_to_deferred(t);
        self.apply_pending_samples();
        result
    }

    /// [`HipModel::advance_to`] that leaves the last samples taken (fewer than a batch) to be
    /// added to the surface sums later, so that a host stepping in small steps still fills
    /// whole batches. The sums are the same bits either way; call
    /// [`HipModel::apply_pending_samples`] before reading them ([`HipModel::accumulators`],
    /// [`HipModel::damage`]). Copies ([`Clone`], [`HipModel::to_bytes`]) keep the pending
    /// samples.
    pub fn advance_to_deferred(&mut self, t: f64) -> Result<(), ModelError> {
        if !t.is_finite() {
            return Err(ModelError::NonFiniteTime);
        }
        if t < self.time {
            return Err(ModelError::TimeBackwards {
                now: self.time,
                requested: t,
            });
        }
        let limit = self.signal.is_host_driven().then_some(t);
        let HipModel {
            params,
            signal,
            spec,
            body,
            cup,
            dynamics,
            surface,
            clock,
            stats,
            time,
            limits,
            warnings,
            grid_chosen_by: _,
        } = self;
        let enabled = surface.enabled();
        let (filling, mut applier) = surface.parts();
        let mut stepping = Stepping {
            params,
            signal: signal.as_ref(),
            spec: *spec,
            body,
            cup,
            dynamics,
            clock,
            stats,
            limits,
            warnings,
            time,
            surface_enabled: enabled,
            batch: filling,
        };
        let mut due = stepping.run_until(t, limit)?;
        while let Some(sample) = due {
            // The batch is full and a sample is due: the full batch is applied while the
            // stepping fills the other one.
            applier.take(stepping.batch);
            stepping.take_sample(sample);
            due = applier.apply_while(|| stepping.run_until(t, limit))?;
        }
        self.time = t;
        Ok(())
    }

    /// Adds the samples taken but not yet applied to the surface sums (see
    /// [`HipModel::advance_to_deferred`]).
    pub fn apply_pending_samples(&mut self) {
        self.surface.flush();
    }

    /// Whether samples wait to be added to the surface sums.
    pub fn has_pending_samples(&self) -> bool {
        self.surface.has_pending()
    }

    /// The warnings since the last call (the first sentence of each episode above
    /// `contact_pressure_warning`), emptied.
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    /// The contact state at time `t` inside the last accepted step (or at its end).
    fn contact_at(&self, t: f64, weight: f64) -> ContactSample {
        contact_at(&self.dynamics, self.signal.as_ref(), self.spec, &self.body, t, weight)
    }

    /// The same model without the surface: dynamics and run figures only (wear and creep
    /// stay zero). For studies of the dynamics and its benchmark.
    pub fn without_surface(mut self) -> HipModel {
        self.surface.disable();
        self
    }

    /// Threads the surface kernel may use (1 by default; results are bit-identical for any
    /// number). More than one keeps a helper thread (parked between batches, started at the
    /// first batch) until the model is dropped; the work is split between at most two.
    pub fn set_kernel_threads(&mut self, threads: usize) {
        self.surface.set_threads(threads);
    }

    /// Start of the run window, s.
    pub fn start_time(&self) -> f64 {
        self.clock.start()
    }

    /// The gait signal and how its loads are read.
    pub fn signal(&self) -> (&dyn GaitSignal, LoadSpec) {
        (self.signal.as_ref(), self.spec)
    }

    /// Threads the surface kernel and the damage evaluation use.
    pub fn kernel_threads(&self) -> usize {
        self.surface.threads().count()
    }

    /// The threads themselves, for work on this model's surface.
    pub fn threads(&self) -> &KernelThreads {
        self.surface.threads()
    }

    /// The cup mesh.
    pub fn mesh(&self) -> &CupMesh {
        self.surface.mesh()
    }

    /// The samples kept of the run so far ([`crate::surface::Surface::sample_record`]).
    pub fn sample_record(&self) -> &crate::surface::SampleRecord {
        self.surface.sample_record()
    }

    /// Stops keeping the samples for the summary's largest sliding distance (a model whose
    /// summary is never taken): see [`crate::surface::Surface::stop_recording`].
    pub fn stop_recording_samples(&mut self) {
        self.surface.stop_recording();
    }

    /// The per-element sums so far (of the samples applied: see
    /// [`HipModel::advance_to_deferred`]).
    pub fn accumulators(&self) -> &Accumulators {
        debug_assert!(
            !self.has_pending_samples(),
            "the surface sums are read with samples pending"
        );
        self.surface.accumulators()
    }

    /// The settings that turn the sums into one year's damage (year factor of docs/model.md
    /// section 7 from the time sampled so far).
    pub fn damage_settings(&self) -> DamageSettings {
        DamageSettings::new(&self.params, self.stats.sampled_time)
    }

    /// The surface figures after one year of service, from the samples so far (all applied:
    /// see [`HipModel::advance_to_deferred`]).
    pub fn damage(&self) -> DamageFigures {
        self.surface.damage(&self.damage_settings())
    }

    /// [`HipModel::damage`] for the selected wear law only (what the FMU's outputs need): the
    /// other laws' `linear_wear` and `volumetric_wear` are NaN, the rest the same numbers.
    pub fn selected_law_damage(&self) -> DamageFigures {
        self.surface.selected_law_damage(&self.damage_settings())
    }

    /// Changes `cycles_per_year` (a tunable parameter), 1/yr.
    pub fn set_cycles_per_year(&mut self, cycles_per_year: f64) -> Result<(), ModelError> {
        let mut p = self.params.clone();
        p.cycles_per_year = cycles_per_year;
        p.validate().map_err(ModelError::Parameter)?;
        self.params = p;
        Ok(())
    }

    /// The input at the current time: the raw sample and the drive and angular velocity in
    /// the model's frame.
    pub fn input_now(&self) -> (crate::gait::GaitSample, crate::gait::HipDrive) {
        let sample = self.signal.sample(self.time);
        (sample, resolve(&sample, self.spec, self.body.side))
    }

    /// The outputs at the current time.
    pub fn outputs(&self) -> Outputs {
        let state = self.contact_at(self.time, 0.0);
        Outputs::new(&state, &self.body, &self.stats)
    }
}

impl Clone for HipModel {
    fn clone(&self) -> HipModel {
        HipModel {
            params: self.params.clone(),
            signal: self.signal.clone_box(),
            spec: self.spec,
            body: self.body,
            cup: self.cup,
            dynamics: self.dynamics,
            surface: self.surface.clone(),
            clock: self.clock,
            stats: self.stats,
            time: self.time,
            limits: self.limits,
            warnings: self.warnings.clone(),
            grid_chosen_by: self.grid_chosen_by,
        }
    }

    /// The whole state of `source` in this model's buffers, which are reused where they are
    /// large enough, and its kernel threads kept where the count is the same: an FMU state
    /// overwritten in place (`fmi2GetFMUstate`) or restored (`fmi2SetFMUstate`) copies the
    /// sums without allocating them again or starting a thread.
    fn clone_from(&mut self, source: &HipModel) {
        let HipModel {
            params,
            signal,
            spec,
            body,
            cup,
            dynamics,
            surface,
            clock,
            stats,
            time,
            limits,
            warnings,
            grid_chosen_by,
        } = source;
        self.params.clone_from(params);
        self.signal = signal.clone_box();
        self.spec = *spec;
        self.body = *body;
        self.cup = *cup;
        self.dynamics = *dynamics;
        self.surface.clone_from(surface);
        self.clock = *clock;
        self.stats = *stats;
        self.time = *time;
        self.limits = *limits;
        self.warnings.clone_from(warnings);
        self.grid_chosen_by = *grid_chosen_by;
    }
}

/// The serialisable part of a model: everything but what is rebuilt from the parameters.
#[derive(serde::Serialize, serde::Deserialize)]
struct Snapshot {
    params: Params,
    host: Option<HostInput>,
    dynamics: HeadDynamics,
    accumulators: Accumulators,
    clock: SampleClock,
    stats: RunStats,
    time: f64,
    surface_enabled: bool,
    limits: LimitMonitor,
    grid_chosen_by: GridChosenBy,
}

/// Magic bytes and format version at the head of a serialized model.
const SNAPSHOT_MAGIC: &[u8; 8] = b"HIPWEAR5";

impl HipModel {
    /// The host input, if the model is driven by a host.
    pub fn host_input(&self) -> Option<&HostInput> {
        (self.signal.as_ref() as &dyn std::any::Any).downcast_ref::<HostInput>()
    }

    /// Sets the host's inputs at the current time (a communication point): the values, and
    /// optionally their time derivatives of orders 1 to 3 (`angle_rates_given` when the first
    /// derivatives of the angles were given). The integrator's derivative is re-evaluated with
    /// them.
    pub fn set_host_input(
        &mut self,
        values: [f64; 6],
        derivatives: Option<InputDerivatives>,
        angle_rates_given: bool,
    ) -> Result<(), ModelError> {
        let time = self.time;
        let host = (self.signal.as_mut() as &mut dyn std::any::Any)
            .downcast_mut::<HostInput>()
            .ok_or(ModelError::NotHostDriven)?;
        host.advance(time, values, derivatives, angle_rates_given);
        let implausible = host.implausible_values(self.params.body_weight());
        self.warnings.extend(implausible);
        let system = self.dynamics.system(&self.body, self.signal.as_ref(), self.spec);
        self.dynamics.stepper.refresh(&system);
        Ok(())
    }

    /// Changes `cycle_period` (a tunable parameter), s.
    pub fn set_cycle_period(&mut self, cycle_period: f64) -> Result<(), ModelError> {
        let mut p = self.params.clone();
        p.cycle_period = cycle_period;
        p.validate().map_err(ModelError::Parameter)?;
        self.params = p;
        Ok(())
    }

    /// The whole state as bytes (a versioned binary format).
    pub fn to_bytes(&self) -> Vec<u8> {
        // The pending samples go into the copy: the same bits as applying them here, on any
        // number of threads (an FMU state being serialized starts no helper for itself).
        let accumulators = self.surface.sums_with_pending();
        let snapshot = Snapshot {
            params: self.params.clone(),
            host: self.host_input().copied(),
            dynamics: self.dynamics,
            accumulators,
            clock: self.clock,
            stats: self.stats,
            time: self.time,
            surface_enabled: self.surface.enabled(),
            limits: self.limits,
            grid_chosen_by: self.grid_chosen_by,
        };
        let mut bytes = SNAPSHOT_MAGIC.to_vec();
        bincode::serialize_into(&mut bytes, &snapshot).expect("serialising to memory cannot fail");
        bytes
    }

    /// A model from bytes written by [`HipModel::to_bytes`].
    pub fn from_bytes(bytes: &[u8]) -> Result<HipModel, ModelError> {
        let body = bytes
            .strip_prefix(SNAPSHOT_MAGIC.as_slice())
            .ok_or_else(|| ModelError::BadSnapshot("it does not start with the HipWear state header".into()))?;
        let s: Snapshot = bincode::deserialize(body).map_err(|e| ModelError::BadSnapshot(e.to_string()))?;
        s.params.validate().map_err(ModelError::Parameter)?;
        let signal: Box<dyn GaitSignal> = match s.host {
            Some(host) => Box::new(host),
            None => {
                builtin_signal(&s.params).ok_or_else(|| ModelError::BadSnapshot("it names no input signal".into()))?
            }
        };
        let surface =
            Surface::from_sums(&s.params, s.accumulators, s.surface_enabled).map_err(ModelError::BadSnapshot)?;
        Ok(HipModel {
            spec: signal.load_spec(),
            body: HeadBody::from_params(&s.params),
            cup: CupFrame::from_params(&s.params),
            surface,
            signal,
            params: s.params,
            dynamics: s.dynamics,
            clock: s.clock,
            stats: s.stats,
            time: s.time,
            limits: s.limits,
            warnings: Vec::new(),
            grid_chosen_by: s.grid_chosen_by,
        })
    }
}
