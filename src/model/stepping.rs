//! Stepping a model (docs/model.md sections 3 and 5): the head dynamics advanced step by step, and
//! the wear samples taken inside each step into the batch being filled. With the interval-mean
//! velocity a sample is opened at its interval's midpoint and closed, with the mean velocity
//! over the interval, once the dynamics have passed the interval's end. [`Stepping`] borrows
//! the parts of a [`super::HipModel`] this touches apart from the surface sums, so that a full
//! batch can be applied to the sums while the next one fills.

use super::{IntervalMean, LimitMonitor, ModelError, OpenSample, RunStats, Sample, SampleClock};
use crate::dynamics::{slip_velocity, split_state, HeadBody, HeadDynamics};
use crate::gait::conventions::resolve;
use crate::gait::{GaitSignal, LoadSpec};
use crate::params::Params;
use crate::surface::accumulate::{accumulate, Batch};
use crate::surface::{ContactSample, CupFrame};

/// The parts of a model that stepping reads and writes.
pub(super) struct Stepping<'a> {
    /// The parameters.
    pub(super) params: &'a Params,
    /// The input signal.
    pub(super) signal: &'a dyn GaitSignal,
    /// How to read the signal's loads.
    pub(super) spec: LoadSpec,
    /// The head body (mass, contact law).
    pub(super) body: &'a HeadBody,
    /// The cup frame.
    pub(super) cup: &'a CupFrame,
    /// The head dynamics, advanced step by step.
    pub(super) dynamics: &'a mut HeadDynamics,
    /// The wear samples' clock.
    pub(super) clock: &'a mut SampleClock,
    /// With the interval-mean velocity: the next interval's start and the open sample.
    pub(super) interval_mean: &'a mut Option<IntervalMean>,
    /// Figures gathered at the samples.
    pub(super) stats: &'a mut RunStats,
    /// The validity limits' monitor.
    pub(super) limits: &'a mut LimitMonitor,
    /// The warnings kept for the driver.
    pub(super) warnings: &'a mut Vec<String>,
    /// The model's time, s: where the run is valid up to after a failure.
    pub(super) time: &'a mut f64,
    /// Whether the samples go into the batch (false: dynamics and run figures only).
    pub(super) surface_enabled: bool,
    /// The batch the samples go into.
    pub(super) batch: &'a mut Batch,
}

impl Stepping<'_> {
    /// Steps until time `t` (s), taking the wear samples due, or until a sample is due while
    /// the batch is full: then that sample, not yet taken, is returned ([`Stepping::take_sample`]
    /// takes it). `limit` is the last step's end for a host-driven signal. On a failure the
    /// model's time is set to where the run is valid.
    pub(super) fn run_until(&mut self, t: f64, limit: Option<f64>) -> Result<Option<Sample>, ModelError> {
        loop {
            let reach = self.dynamics.stepper.t.min(t);
            if let Some(due) = self.take_due(reach) {
                return Ok(Some(due));
            }
            if self.dynamics.stepper.t >= t {
                return Ok(None);
            }
            if let Err(e) = self.dynamics.step(self.body, self.signal, self.spec, limit) {
                // The run is valid up to the last accepted step: outputs are read there.
                *self.time = self.dynamics.stepper.t.clamp(*self.time, t);
                return Err(e.into());
            }
            if let Err(v) = self.check_limits() {
                // The run is valid up to the start of this step.
                *self.time = self.dynamics.stepper.last_step().t0.clamp(*self.time, t);
                return Err(ModelError::Limit(v));
            }
        }
    }

    /// Takes the samples due by `reach` (s), which lies in the last accepted step: with the
    /// midpoint velocity those whose midpoint it has passed; with the interval mean, each is
    /// opened once its midpoint is passed and closed once its interval's end is. Returns the
    /// first sample that finds the batch full, not yet taken.
    fn take_due(&mut self, reach: f64) -> Option<Sample> {
        loop {
            if let Some(open) = self.interval_mean.as_ref().and_then(|m| m.open) {
                if open.end > reach {
                    return None;
                }
                if self.batch_full() {
                    return Some(open.sample());
                }
                self.close_open_sample();
                continue;
            }
            let sample = self.clock.next_until(reach)?;
            if self.interval_mean.is_some() {
                self.open_sample(sample);
            } else if self.batch_full() {
                return Some(sample);
            } else {
                self.take_sample(sample);
            }
        }
    }

    /// Whether the batch cannot take another sample.
    fn batch_full(&self) -> bool {
        self.surface_enabled && self.batch.is_full()
    }

    /// Takes the wear sample `sample` into the run figures and the batch, which must not be
    /// full: the open sample with the interval mean (the one [`Stepping::run_until`] returned),
    /// else the sample at its midpoint.
    pub(super) fn take_sample(&mut self, sample: Sample) {
        if self.interval_mean.as_ref().is_some_and(|m| m.open.is_some()) {
            self.close_open_sample();
            return;
        }
        let state = contact_at(
            self.dynamics,
            self.signal,
            self.spec,
            self.body,
            sample.time,
            sample.weight,
        );
        self.record(&state);
    }

    /// Opens `sample` with the interval mean: its contact state at the midpoint, which lies in
    /// the last accepted step.
    fn open_sample(&mut self, sample: Sample) {
        let state = contact_at(
            self.dynamics,
            self.signal,
            self.spec,
            self.body,
            sample.time,
            sample.weight,
        );
        if let Some(mean) = self.interval_mean.as_mut() {
            debug_assert!(mean.open.is_none(), "a sample opened while another is open");
            mean.open = Some(OpenSample {
                state,
                start: sample.start,
                end: sample.end,
            });
        }
    }

    /// Closes the open sample, whose interval ends in the last accepted step: its velocity
    /// becomes the head's mean velocity over the interval, `(x(end) - x(start)) / dt_w`, and
    /// its slip the slip with that velocity (docs/model.md section 5); then it is taken.
    fn close_open_sample(&mut self) {
        let Some(mean) = self.interval_mean.as_mut() else {
            return;
        };
        let Some(open) = mean.open.take() else {
            return;
        };
        let end_position = position_at(self.dynamics, open.end);
        let start_position = std::mem::replace(&mut mean.start_position, end_position);
        let mut state = open.state;
        state.velocity = (end_position - start_position) / (open.end - open.start);
        if state.penetration > 0.0 {
            let contact_point = state.normal * self.body.law.cup_radius;
            state.slip_velocity = slip_velocity(&state.omega, &state.position, &state.velocity, &contact_point);
        }
        self.record(&state);
    }

    /// Adds a sample's contact state to the run figures and the batch, which must not be full.
    fn record(&mut self, state: &ContactSample) {
        self.stats
            .add(state, &self.body.law, self.cup, self.params.dislocation_force_threshold);
        if self.surface_enabled {
            debug_assert!(!self.batch.is_full(), "a sample taken into a full batch");
            accumulate(self.batch, self.cup, &self.body.law, self.params.sliding_model, state);
        }
    }

    /// Checks the validity limits at the end of the last accepted step; a warning episode's
    /// first sentence is kept (up to 100).
    fn check_limits(&mut self) -> Result<(), super::Violation> {
        let stepper = &self.dynamics.stepper;
        let (x, v) = split_state(&stepper.y);
        let forces = self.body.contact(&x, &v, None, self.dynamics.impact_speed);
        let peak = self.body.law.peak_pressure(forces.penetration);
        if let Some(w) = self.limits.check(
            stepper.t,
            peak,
            forces.penetration,
            &forces.normal,
            forces.normal_force,
            self.cup,
        )? {
            if self.warnings.len() < 100 {
                self.warnings.push(w);
            }
        }
        Ok(())
    }
}

/// The head centre at time `t` (s) inside the last accepted step of `dynamics` (or at its end),
/// m.
fn position_at(dynamics: &HeadDynamics, t: f64) -> nalgebra::Vector3<f64> {
    let stepper = &dynamics.stepper;
    debug_assert!(
        t >= stepper.last_step().t0 && t <= stepper.t,
        "{t} outside the last step"
    );
    let y = if t == stepper.t {
        stepper.y
    } else {
        stepper.last_step().eval(t)
    };
    split_state(&y).0
}

/// The contact state at time `t` (s) inside the last accepted step of `dynamics` (or at its
/// end), as a wear sample of weight `weight` (s).
pub(super) fn contact_at(
    dynamics: &HeadDynamics,
    signal: &dyn GaitSignal,
    spec: LoadSpec,
    body: &HeadBody,
    t: f64,
    weight: f64,
) -> ContactSample {
    let stepper = &dynamics.stepper;
    let y = if t == stepper.t {
        stepper.y
    } else {
        stepper.last_step().eval(t)
    };
    let (x, v) = split_state(&y);
    let drive = resolve(&signal.sample(t), spec, body.side);
    let forces = body.contact(&x, &v, Some(&drive.omega), dynamics.impact_speed);
    ContactSample {
        time: t,
        weight,
        position: x,
        velocity: v,
        omega: drive.omega,
        penetration: forces.penetration,
        normal: forces.normal,
        normal_force: forces.normal_force,
        slip_velocity: forces.slip_velocity,
        drive: drive.force,
        force: forces.force,
        friction_moment: forces.friction_moment,
    }
}
