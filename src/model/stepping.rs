//! Stepping a model (docs/model.md sections 3 and 5): the head dynamics advanced step by step, and
//! the wear samples taken inside each step into the batch being filled. [`Stepping`] borrows
//! the parts of a [`super::HipModel`] this touches apart from the surface sums, so that a full
//! batch can be applied to the sums while the next one fills.

use super::{LimitMonitor, ModelError, RunStats, Sample, SampleClock};
use crate::dynamics::{split_state, HeadBody, HeadDynamics};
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
    /// the batch is full: then that sample, not yet taken, is returned. `limit` is the last
    /// step's end for a host-driven signal. On a failure the model's time is set to where the
    /// run is valid.
    pub(super) fn run_until(&mut self, t: f64, limit: Option<f64>) -> Result<Option<Sample>, ModelError> {
        loop {
            let reach = self.dynamics.stepper.t.min(t);
            while let Some(sample) = self.clock.next_until(reach) {
                if self.surface_enabled && self.batch.is_full() {
                    return Ok(Some(sample));
                }
                self.take_sample(sample);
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

    /// Takes the wear sample `sample` into the run figures and the batch, which must not be
    /// full.
    pub(super) fn take_sample(&mut self, sample: Sample) {
        let state = contact_at(
            self.dynamics,
            self.signal,
            self.spec,
            self.body,
            sample.time,
            sample.weight,
        );
        self.stats.add(
            &state,
            &self.body.law,
            self.cup,
            self.params.dislocation_force_threshold,
        );
        if self.surface_enabled {
            debug_assert!(!self.batch.is_full(), "a sample taken into a full batch");
            accumulate(self.batch, self.cup, &self.body.law, self.params.sliding_model, &state);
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
