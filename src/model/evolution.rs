//! Years of service with the bearing surface updated by its own wear and creep (beyond the
//! paper, whose section 3.3 names the constant geometry as its limitation): docs/multiyear.md.
//!
//! The simulated cycle is repeated in blocks; after each block every element's depth (its
//! accumulated wear plus creep, m) is updated, and the next block's cycle is simulated on the
//! evolved surface, whose contact is the numerical elastic foundation of
//! [`crate::surface::evolved`]. Blocks double from [`FIRST_BLOCK_CYCLES`] up to
//! `geometry_update_cycles` and then stay there: Eq. 34 is a log law of loaded time, so most of
//! the first year's creep appears in its first thousands of cycles, and uniform blocks would
//! put it all into the first update (measured: without the doubling, creep after a year ran
//! from 0.110 to 0.077 mm as the interval fell from 250,000 to 15,625 cycles; with it the
//! result converges, docs/multiyear.md).
//!
//! On the evolved surface the head is placed quasi-statically at each wear sample
//! ([`crate::surface::evolved::equilibrium`]): the contact's natural period (about 1e-4 s)
//! is far below the time over which the walking load changes (0.05 s), so inertia and damping
//! are negligible there; the dynamics' impact transients do not recur in a periodic gait.
//! On the original surface this reproduces the dynamic model's wear, creep and peak pressure
//! within 1% (tested).
//!
//! Each update is an explicit step: the block's wear is that of the pressures on the surface
//! before it. On the elastic foundation an element's pressure falls by `K/Gamma` for each
//! metre of its depth, and its wear over a block of `N` cycles rises by `k_j s_j N` for each
//! pascal (`k_j` its wear factor, `s_j` its sliding in contact per cycle), so an error in one
//! element's depth comes back from the next update multiplied by `1 - g`, with the update
//! gain `g = (K/Gamma) k_j s_j N` (its largest over the elements is `N` times
//! [`BlockAdded::gain_per_cycle`]). Above `g = 1` each update overshoots and the figures
//! oscillate from block to block before they settle; from [`UNSTABLE_GAIN`] on the errors grow with every update, and [`evolve`] stops
//! with [`ModelError::UnstableUpdate`] rather than return them (docs/multiyear.md,
//! "Stability of the updates"). Creep does not enter the gain: under [`CreepForm::Totals`] it
//! never falls, so it cannot oscillate, and under [`CreepForm::TimeHardening`] a block adds
//! the law's small increase over its loaded time.
//!
//! Creep (Eq. 34) comes from each element's loaded time accumulated in service and its
//! time-weighted mean pressure over all of it ([`CreepForm::Totals`], as the issue asks),
//! never decreasing (no recovery, docs/model.md section 6); [`CreepForm::TimeHardening`] is the
//! alternative that integrates the law's rate at the current pressure.

use super::worn_peak::{KeptBlock, PointRules, ServiceRecord, MAX_KEPT_YEAR_SAMPLES, YEARS_RECORD_FULL};
use super::{HipModel, ModelError};
use crate::contact::ContactLaw;
use crate::dynamics::{slip_velocity, HeadBody};
use crate::gait::conventions::resolve;
use crate::gait::{GaitSignal, LoadSpec};
use crate::model::clock::SampleClock;
use crate::params::Params;
use crate::surface::accumulate::{accumulate, flush, flush_while, Batch};
use crate::surface::damage::{element_damage, Activity, DamageSettings, YearFigures};
use crate::surface::evolved::equilibrium;
use crate::surface::peak_search::PeakSample;
use crate::surface::point_sums::SampleLanes;
use crate::surface::wear::creep_strain;
use crate::surface::ElementDamage;
use crate::surface::{Accumulators, ContactSample, CupFrame, CupMesh, KernelThreads};
use nalgebra::Vector3;

/// Cycles in the first block of a run with surface updates: Eq. 34 is 0 below 26 s of loaded
/// time, about 33 walking cycles, so the updates start there.
pub const FIRST_BLOCK_CYCLES: f64 = 32.0;

/// Growth of the blocks until they reach `geometry_update_cycles`.
pub const BLOCK_GROWTH: f64 = 2.0;

/// Update gain from which the explicit updates diverge, 1: an error in an element's depth
/// comes back from the next update multiplied by `1 - g` (module docs), which grows in size
/// from `g = 2` on.
pub const UNSTABLE_GAIN: f64 = 2.0;

/// Update gain above which a run is warned that its updates overshoot, 1: an error in an
/// element's depth then comes back from the next update flipped and more than a tenth of its
/// size.
pub const OVERSHOOT_GAIN: f64 = 1.1;

/// What adding one block of cycles to the surface found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockAdded {
    /// Largest gain of an element per cycle, `(K/Gamma) k_j s_j`, 1/cycle: the block's update
    /// gain over its `N` cycles is `N` times it (module docs).
    pub gain_per_cycle: f64,
}

/// How creep grows under a pressure that changes as the surface conforms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CreepForm {
    /// Eq. 34 of the total loaded time at the time-weighted mean pressure over all of it,
    /// never decreasing (no recovery). The default.
    Totals,
    /// Time hardening: each block adds Eq. 34's increase over its loaded time at its own mean
    /// pressure, `f(t + dt, p) - f(t, p)`; the same as Eq. 34 under a constant pressure.
    TimeHardening,
}

/// When the surface is updated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    /// The first block, cycles.
    pub first: f64,
    /// Factor from one block to the next until `interval`.
    pub growth: f64,
    /// The largest block (`geometry_update_cycles`), cycles.
    pub interval: f64,
}

impl Schedule {
    /// The schedule of `geometry_update_cycles` with the default first block and growth.
    pub fn new(interval: f64) -> Schedule {
        Schedule {
            first: FIRST_BLOCK_CYCLES,
            growth: BLOCK_GROWTH,
            interval,
        }
    }

    /// The block sizes, cycles, from `done` cycles in service to `done + cycles`: each block
    /// is `(growth - 1)` times the cycles done before it, at least `first`, at most
    /// `interval`, and the last one ends the span.
    pub fn blocks(&self, done: f64, cycles: f64) -> Vec<f64> {
        let mut out = Vec::new();
        let (mut at, end) = (done, done + cycles);
        while at < end {
            let size = (at * (self.growth - 1.0))
                .max(self.first)
                .min(self.interval)
                .min(end - at);
            out.push(size);
            at += size;
        }
        out
    }
}

/// One simulated cycle on a surface: its sums and peak pressure.
pub struct SurfaceCycle {
    /// The cycle's per-element sums.
    pub accumulators: Accumulators,
    /// Peak element pressure over the samples, Pa.
    pub peak_pressure: f64,
    /// Time covered by the samples, s.
    pub sampled_time: f64,
}

/// What a cycle on an evolved surface needs.
pub struct Setting<'a> {
    /// The parameters.
    pub params: &'a Params,
    /// The gait.
    pub signal: &'a dyn GaitSignal,
    /// How to read its loads.
    pub spec: LoadSpec,
    /// Start of the cycle, s.
    pub start: f64,
    /// The cup mesh.
    pub mesh: &'a CupMesh,
    /// Threads of the surface kernel.
    pub threads: &'a KernelThreads,
}

/// The head found no equilibrium on the evolved surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacementFailure {
    /// Time in the cycle, s.
    pub time: f64,
    /// The force left unbalanced, N.
    pub residual: f64,
}

/// One cycle `[start, start + cycle_period]` on the surface of depth `depth` (m per element),
/// the head in quasi-static equilibrium at every wear sample. One batch of samples is placed
/// while the one before it is applied to the sums (the kernel's helper thread taking the
/// larger share of its rows); the sums are the same as applying each batch in turn.
pub fn cycle_on_surface(s: &Setting, depth: &[f64]) -> Result<SurfaceCycle, PlacementFailure> {
    cycle_on_surface_keeping(s, depth, None)
}

/// [`cycle_on_surface`], its samples appended to `kept` when given (which should have room
/// for them: [`samples_per_cycle`]).
pub(crate) fn cycle_on_surface_keeping(
    s: &Setting,
    depth: &[f64],
    mut kept: Option<&mut SampleLanes>,
) -> Result<SurfaceCycle, PlacementFailure> {
    let mut acc = Accumulators::new(s.mesh.len());
    let mut placer = Placer::new(s, depth);
    let (mut filling, mut applying) = (Batch::for_mesh(s.mesh), Batch::for_mesh(s.mesh));
    let mut keep = |batch: &Batch| {
        if let Some(k) = kept.as_deref_mut() {
            for t in &batch.terms {
                k.push(&PeakSample::of(t));
            }
        }
    };
    let mut done = placer.fill(&mut filling)?;
    while !done {
        std::mem::swap(&mut filling, &mut applying);
        keep(&applying);
        done = flush_while(&mut applying, &mut acc, s.mesh, s.threads, Some(depth), || {
            placer.fill(&mut filling)
        })?;
    }
    keep(&filling);
    flush(&mut filling, &mut acc, s.mesh, s.threads, Some(depth));
    Ok(SurfaceCycle {
        accumulators: acc,
        peak_pressure: placer.peak,
        sampled_time: placer.sampled,
    })
}

/// Samples one cycle on the surface takes at most: one per wear sample interval of the
/// cycle, and one more for a partial last interval, 1.
pub(crate) fn samples_per_cycle(p: &Params) -> usize {
    (p.cycle_period / p.wear_sample_interval).ceil() as usize + 1
}

/// The quasi-static placement of a cycle's samples on an evolved surface.
struct Placer<'a> {
    setting: &'a Setting<'a>,
    depth: &'a [f64],
    body: HeadBody,
    cup: CupFrame,
    clock: SampleClock,
    /// The last three placements (cup frame), for a start extrapolated quadratically
    /// (3.5 patch sums a sample with a linear start, 2.7 with this one, over the ten years of
    /// `scripts/bench-multiyear.sh`).
    x_cup: Vector3<f64>,
    x_before: Option<Vector3<f64>>,
    x_earlier: Option<Vector3<f64>>,
    /// The last sample's time, s, and head centre (pelvis frame), m.
    previous: Option<(f64, Vector3<f64>)>,
    /// Peak element pressure so far, Pa.
    peak: f64,
    /// Time covered by the samples so far, s.
    sampled: f64,
}

impl<'a> Placer<'a> {
    fn new(s: &'a Setting<'a>, depth: &'a [f64]) -> Placer<'a> {
        let p = s.params;
        Placer {
            setting: s,
            depth,
            body: HeadBody::from_params(p),
            cup: CupFrame::from_params(p),
            clock: SampleClock::new(s.start, p.wear_sample_interval, Some(s.start + p.cycle_period)),
            x_cup: Vector3::zeros(),
            x_before: None,
            x_earlier: None,
            previous: None,
            peak: 0.0,
            sampled: 0.0,
        }
    }

    /// Places samples into `batch` until it is full; true when the cycle's samples are done.
    fn fill(&mut self, batch: &mut Batch) -> Result<bool, PlacementFailure> {
        let (s, body, cup) = (self.setting, &self.body, &self.cup);
        let p = s.params;
        while !batch.is_full() {
            let Some(sample) = self.clock.next_until(f64::INFINITY) else {
                return Ok(true);
            };
            let drive = resolve(&s.signal.sample(sample.time), s.spec, p.side);
            let load = cup.to_cup(&(drive.force + body.gravity * body.mass));
            let guess = match (self.x_before, self.x_earlier) {
                (Some(b), Some(c)) => 3.0 * self.x_cup - 3.0 * b + c,
                (Some(b), None) => 2.0 * self.x_cup - b,
                _ => self.x_cup,
            };
            let (x, contact) =
                equilibrium(s.mesh, &body.law, self.depth, &load, &guess).map_err(|e| PlacementFailure {
                    time: sample.time,
                    residual: e.residual,
                })?;
            self.x_earlier = self.x_before;
            self.x_before = Some(self.x_cup).filter(|b| b.norm() > 0.0);
            self.x_cup = x;
            let position = cup.to_pelvis(&x);
            let velocity = self
                .previous
                .map_or(Vector3::zeros(), |(t, xp)| (position - xp) / (sample.time - t));
            self.previous = Some((sample.time, position));
            let e = position.norm();
            let normal = if e > 0.0 { position / e } else { Vector3::zeros() };
            let force = cup.to_pelvis(&contact.force);
            let state = ContactSample {
                time: sample.time,
                weight: sample.weight,
                position,
                velocity,
                omega: drive.omega,
                penetration: e - body.law.clearance,
                normal,
                normal_force: force.norm(),
                slip_velocity: slip_velocity(&drive.omega, &position, &velocity, &(normal * body.law.cup_radius)),
                drive: drive.force,
                force,
                friction_moment: Vector3::zeros(),
            };
            self.peak = self.peak.max(contact.peak_pressure);
            self.sampled += sample.weight;
            accumulate(batch, cup, &body.law, p.sliding_model, &state);
        }
        Ok(false)
    }
}

/// One element's service so far, or one point's between the element centres
/// ([`super::worn_peak`]): what it has worn, crept and been loaded, m, m, s and Pa s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ServicePoint {
    /// Wear, m.
    pub(crate) wear: f64,
    /// Creep, m.
    pub(crate) creep: f64,
    /// Loaded time, s.
    pub(crate) loaded_time: f64,
    /// `sum P dt` over the loaded time, Pa s.
    pub(crate) pressure_time: f64,
}

/// What one cycle left on an element or a point: its damage, with the cycle's `sum dt` in
/// contact (s) and `sum P dt` (Pa s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CycleLoad {
    pub(crate) damage: ElementDamage,
    pub(crate) contact_time: f64,
    pub(crate) pressure_time: f64,
}

/// How a block of cycles is added: its cycles, the year factor of one cycle, the parameters
/// and the creep form.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BlockRule<'a> {
    pub(crate) cycles: f64,
    pub(crate) per_cycle: f64,
    pub(crate) params: &'a Params,
    pub(crate) form: CreepForm,
}

impl ServicePoint {
    /// How far the surface lies outside the original sphere here, wear plus creep, m.
    pub(crate) fn depth(&self) -> f64 {
        self.wear + self.creep
    }

    /// Adds a block of `rule.cycles` repetitions of a cycle that loaded the point with `load`
    /// (`None` where it never touched it): Eq. 32 or 33 wear times the cycles, and creep by
    /// Eq. 34 in the rule's form.
    pub(crate) fn add(&mut self, load: Option<&CycleLoad>, rule: &BlockRule) {
        let p = rule.params;
        if let Some(l) = load {
            let d = &l.damage;
            self.wear += d.wear * rule.cycles;
            let dt = l.contact_time * rule.per_cycle * rule.cycles;
            if rule.form == CreepForm::TimeHardening {
                let t = self.loaded_time;
                let increase = creep_strain(t + dt, d.mean_pressure) - creep_strain(t, d.mean_pressure);
                self.creep += increase.max(0.0) * p.liner_thickness;
            }
            self.loaded_time += dt;
            self.pressure_time += l.pressure_time * rule.per_cycle * rule.cycles;
        }
        if rule.form == CreepForm::Totals && self.loaded_time > 0.0 {
            // No recovery (docs/model.md section 6): as pressures fall on the conforming
            // surface the log law's value may drop, the deformation does not.
            let mean = self.pressure_time / self.loaded_time;
            let c = creep_strain(self.loaded_time, mean) * p.liner_thickness;
            self.creep = self.creep.max(c);
        }
    }
}

/// The per-cycle damage settings of a cycle that sampled `sampled_time` s: the year factor of
/// one cycle.
pub(crate) fn per_cycle_settings(p: &Params, sampled_time: f64) -> DamageSettings {
    DamageSettings::new(
        &Params {
            cycles_per_year: 1.0,
            ..p.clone()
        },
        sampled_time,
    )
}

/// The state of the surface in service: per element, its [`ServicePoint`] and its depth
/// (contiguous, for the kernel), m; and the largest in-contact mean pressure of the cycles
/// added since [`SurfaceState::start_year`], Pa (0 where none loads the element).
struct SurfaceState {
    points: Vec<ServicePoint>,
    depth: Vec<f64>,
    year_mean_pressure: Vec<f64>,
}

impl SurfaceState {
    fn new(n: usize) -> SurfaceState {
        SurfaceState {
            points: vec![ServicePoint::default(); n],
            depth: vec![0.0; n],
            year_mean_pressure: vec![0.0; n],
        }
    }

    /// Starts a year: no cycle of it has loaded an element yet.
    fn start_year(&mut self) {
        self.year_mean_pressure.fill(0.0);
    }

    /// Adds `cycles` repetitions of `cycle`, whose per-cycle damage settings are `settings`
    /// ([`per_cycle_settings`]); returns its largest update gain per cycle.
    fn add(
        &mut self,
        cycle: &SurfaceCycle,
        cycles: f64,
        settings: DamageSettings,
        p: &Params,
        form: CreepForm,
    ) -> BlockAdded {
        let acc = &cycle.accumulators;
        let activity = [Activity::new(acc, settings)];
        let rule = BlockRule {
            cycles,
            per_cycle: settings.year_factor,
            params: p,
            form,
        };
        let stiffness = ContactLaw::from_params(p).stiffness;
        let mut rate_max = 0.0f64;
        for (j, point) in self.points.iter_mut().enumerate() {
            let load = (acc.contact_time[j] > 0.0).then(|| CycleLoad {
                damage: element_damage(&activity, j),
                contact_time: acc.contact_time[j],
                pressure_time: acc.pressure_time[j],
            });
            if let Some(l) = &load {
                let d = &l.damage;
                self.year_mean_pressure[j] = self.year_mean_pressure[j].max(d.mean_pressure);
                // The wear per cycle of a pascal more on the element, m/Pa, times K/Gamma.
                rate_max = rate_max.max(stiffness * d.wear_factor * d.distance);
            }
            point.add(load.as_ref(), &rule);
            self.depth[j] = point.depth();
        }
        BlockAdded {
            gain_per_cycle: rate_max,
        }
    }
}

/// The cup surface at the end of a multi-year run, per element in the mesh's order.
#[derive(Debug, Clone, PartialEq)]
pub struct WornSurface {
    /// Wear accumulated over the whole service, m (Eq. 32 or 33 of each block's cycle times
    /// its cycles).
    pub wear: Vec<f64>,
    /// Wear of the last year of service, m.
    pub last_year_wear: Vec<f64>,
    /// Creep at the end of service, m (Eq. 34 of the loaded time and mean pressure over all of
    /// it, never decreasing).
    pub creep: Vec<f64>,
    /// Depth at the end of service, wear plus creep, m: how far the surface lies outside the
    /// original sphere.
    pub depth: Vec<f64>,
    /// Loaded time accumulated over the whole service, s.
    pub loaded_time: Vec<f64>,
    /// The largest in-contact mean element pressure `sum(P dt)/sum(dt)` of the last year's
    /// cycles, Pa (one cycle a surface update); 0 where none loads the element.
    pub mean_pressure: Vec<f64>,
}

/// A multi-year run: each year's figures and the surface it leaves.
#[derive(Debug, Clone, PartialEq)]
pub struct Service {
    /// The years of service, from the first.
    pub years: Vec<YearFigures>,
    /// The cup surface at the end of the last year.
    pub surface: WornSurface,
    /// Why the years' largest mean pressures are the largest elements' instead of the
    /// surface's ([`YEARS_RECORD_FULL`]); `None` when the surface's were found.
    pub mean_pressure_note: Option<&'static str>,
}

/// Where a multi-year run stands: the update just done, of all the run's updates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UpdateDone {
    /// Year of service, from 1.
    pub year: u32,
    /// Updates done so far, over all years, 1.
    pub done: usize,
    /// Updates of the whole run, 1 (each simulates one cycle).
    pub total: usize,
}

/// Year by year with the surface updated on `schedule`, creep in `form`; `service_years`,
/// `cycles_per_year` and the gait from `s`. `report` hears of every update as it is done.
/// Returns the years and the surface they leave. Each year's largest mean pressure is the
/// surface's, found between the element centres from the kept samples of every block
/// ([`super::worn_peak`]), where they fit in [`MAX_KEPT_YEAR_SAMPLES`]; else the largest
/// element's, and [`Service::mean_pressure_note`] says so.
/// Stops with [`ModelError::UnstableUpdate`] at a block whose update gain reaches
/// [`UNSTABLE_GAIN`] (module docs).
pub fn evolve(
    s: &Setting,
    schedule: &Schedule,
    form: CreepForm,
    report: &mut dyn FnMut(UpdateDone),
) -> Result<Service, ModelError> {
    evolve_keeping(s, schedule, form, report).map(|(service, _)| service)
}

/// [`evolve`], with the samples of every block it kept for the years' largest mean pressures
/// (`None` where they were too many, [`MAX_KEPT_YEAR_SAMPLES`]).
pub(crate) fn evolve_keeping(
    s: &Setting,
    schedule: &Schedule,
    form: CreepForm,
    report: &mut dyn FnMut(UpdateDone),
) -> Result<(Service, Option<ServiceRecord>), ModelError> {
    let p = s.params;
    let mut state = SurfaceState::new(s.mesh.len());
    let mut last_year_wear = vec![0.0; s.mesh.len()];
    let mut years = Vec::new();
    let mut plan = Vec::new();
    let mut planned = 0.0;
    for _ in 1..=p.service_years {
        let blocks = schedule.blocks(planned, p.cycles_per_year);
        for cycles in &blocks {
            planned += cycles; // in the order the run adds them, so the plan is the run's
        }
        plan.push(blocks);
    }
    let total = plan.iter().map(Vec::len).sum();
    let cycle_samples = samples_per_cycle(p);
    // The samples of every block, for the years' largest mean pressures between the centres
    // (`super::worn_peak`), where they fit.
    let mut record = (total * cycle_samples <= MAX_KEPT_YEAR_SAMPLES).then(ServiceRecord::default);
    let rules = PointRules {
        params: p,
        law: ContactLaw::from_params(p),
        form,
        cos_opening: s.mesh.cos_opening(),
    };
    let mut updates = 0;
    for (year, blocks) in (1..=p.service_years).zip(plan) {
        let wear_at_start: Vec<f64> = state.points.iter().map(|q| q.wear).collect();
        let (mut peak, mut gain, mut year_rate) = (0.0f64, 0.0f64, 0.0f64);
        state.start_year();
        for cycles in blocks {
            let mut kept = record.as_ref().map(|_| SampleLanes::with_capacity(cycle_samples));
            let cycle =
                cycle_on_surface_keeping(s, &state.depth, kept.as_mut()).map_err(|f| ModelError::NoEquilibrium {
                    year,
                    time: f.time,
                    residual: f.residual,
                })?;
            let settings = per_cycle_settings(p, cycle.sampled_time);
            if let (Some(r), Some(samples)) = (record.as_mut(), kept) {
                debug_assert!(
                    samples.len() <= cycle_samples,
                    "the room kept for a cycle's samples holds them"
                );
                r.blocks.push(KeptBlock {
                    samples,
                    cycles,
                    settings,
                    path_tensor: cycle.accumulators.path_tensor,
                });
            }
            let added = state.add(&cycle, cycles, settings, p, form);
            let block_gain = added.gain_per_cycle * cycles;
            year_rate = year_rate.max(added.gain_per_cycle);
            if block_gain >= UNSTABLE_GAIN {
                // The interval named keeps every block so far at a gain of at most 1.
                let rate = years
                    .iter()
                    .map(|y: &YearFigures| y.gain_per_cycle)
                    .fold(year_rate, f64::max);
                return Err(ModelError::UnstableUpdate {
                    year,
                    cycles,
                    gain: block_gain,
                    steady_cycles: largest_steady_block(rate),
                });
            }
            gain = gain.max(block_gain);
            peak = peak.max(cycle.peak_pressure);
            updates += 1;
            report(UpdateDone {
                year,
                done: updates,
                total,
            });
        }
        for (last, (q, b)) in last_year_wear.iter_mut().zip(state.points.iter().zip(&wear_at_start)) {
            *last = q.wear - b;
        }
        let element_max = state.year_mean_pressure.iter().copied().fold(0.0, f64::max);
        let mean_max = match record.as_mut() {
            Some(r) => {
                r.year_ends.push(r.blocks.len());
                r.largest_mean_pressure(&rules, s.mesh, year as usize, &state.year_mean_pressure, s.threads)
                    .0
                    .max(element_max)
            }
            None => element_max,
        };
        let increments = last_year_wear.iter().copied();
        years.push(YearFigures {
            year,
            linear_wear: increments.clone().fold(0.0, f64::max),
            volumetric_wear: increments.enumerate().map(|(j, h)| h * s.mesh.area(j)).sum(),
            creep: state.points.iter().map(|q| q.creep).fold(0.0, f64::max),
            total_penetration: state.depth.iter().copied().fold(0.0, f64::max),
            peak_pressure: peak,
            mean_pressure_max: mean_max,
            update_gain: gain,
            gain_per_cycle: year_rate,
        });
    }
    let note = record.is_none().then_some(YEARS_RECORD_FULL);
    let service = Service {
        years,
        surface: WornSurface {
            wear: state.points.iter().map(|q| q.wear).collect(),
            last_year_wear,
            creep: state.points.iter().map(|q| q.creep).collect(),
            depth: state.depth,
            loaded_time: state.points.iter().map(|q| q.loaded_time).collect(),
            mean_pressure: state.year_mean_pressure,
        },
        mean_pressure_note: note,
    };
    Ok((service, record))
}

/// The most cycles a block may hold without its update overshooting (gain at most 1), at a
/// gain of `gain_per_cycle` per cycle, 1 (rounded down to a thousand, the fewest
/// `geometry_update_cycles` takes).
pub fn largest_steady_block(gain_per_cycle: f64) -> f64 {
    ((1.0 / gain_per_cycle) / 1000.0).floor().max(1.0) * 1000.0
}

/// The warning of a run whose updates overshot (gain above [`OVERSHOOT_GAIN`] in some year of
/// `years`, made with `geometry_update_cycles`), naming the largest gain and the interval that
/// keeps every year's gain at most 1; `None` when none did.
pub fn overshoot_warning(years: &[YearFigures], geometry_update_cycles: u32) -> Option<String> {
    let worst = years.iter().max_by(|a, b| a.update_gain.total_cmp(&b.update_gain))?;
    let rate = years.iter().map(|y| y.gain_per_cycle).fold(0.0, f64::max);
    (worst.update_gain > OVERSHOOT_GAIN).then(|| {
        format!(
            "the surface updates of geometry_update_cycles = {geometry_update_cycles} overshoot: an error in an element's depth comes back from the next update {:.2} times over with its sign flipped (update gain {:.2} in year {}, above {OVERSHOOT_GAIN}), so the year-by-year figures oscillate before they settle; at most {:.0} cycles keep the gain at or below 1 (docs/multiyear.md, \"Stability of the updates\")",
            worst.update_gain - 1.0,
            worst.update_gain,
            worst.year,
            largest_steady_block(rate)
        )
    })
}

impl HipModel {
    /// Year by year over `service_years` with the cup surface updated by its wear and creep
    /// every `geometry_update_cycles` cycles (log-spaced blocks first), repeating the gait
    /// cycle this model was built with from its start over `cycle_period`; an interval too long
    /// for the design stops it with [`ModelError::UnstableUpdate`] (module docs), and
    /// [`overshoot_warning`] tells of one that overshot. Returns the years and the surface
    /// they leave.
    pub fn evolve_service(&self, form: CreepForm) -> Result<Service, ModelError> {
        self.evolve_service_reporting(form, &mut |_| {})
    }

    /// [`HipModel::evolve_service`], telling `report` of every surface update as it is done
    /// (the CLI's progress bar).
    pub fn evolve_service_reporting(
        &self,
        form: CreepForm,
        report: &mut dyn FnMut(UpdateDone),
    ) -> Result<Service, ModelError> {
        let p = self.params();
        let (signal, spec) = self.signal();
        let setting = Setting {
            params: p,
            signal,
            spec,
            start: self.start_time(),
            mesh: self.mesh(),
            threads: self.threads(),
        };
        evolve(
            &setting,
            &Schedule::new(f64::from(p.geometry_update_cycles.max(1))),
            form,
            report,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::builtin_signal;

    /// The coarse grid of these tests, the dynamic model walked through a cycle on it, and
    /// its gait.
    fn walked_coarse() -> (Params, HipModel, Box<dyn GaitSignal>) {
        let p = Params {
            mesh_resolution: 90,
            wear_sample_interval: 7e-4,
            ..Params::default()
        };
        let mut model = HipModel::builtin_walking(p.clone(), 1.0).unwrap();
        model.advance_to(1.1).unwrap();
        let signal = builtin_signal(&p).unwrap();
        (p, model, signal)
    }

    /// A cycle on `model`'s mesh from its start, on `threads`.
    fn setting_of<'a>(
        p: &'a Params,
        model: &'a HipModel,
        signal: &'a dyn GaitSignal,
        threads: &'a KernelThreads,
    ) -> Setting<'a> {
        Setting {
            params: p,
            signal,
            spec: signal.load_spec(),
            start: 0.0,
            mesh: model.mesh(),
            threads,
        }
    }

    /// On the original surface the quasi-static cycle gives the dynamic model's damage.
    #[test]
    fn the_quasi_static_cycle_reproduces_the_dynamic_model_on_the_original_surface() {
        let (p, dynamic, signal) = walked_coarse();
        let one = KernelThreads::single();
        let setting = setting_of(&p, &dynamic, signal.as_ref(), &one);
        let cycle = cycle_on_surface(&setting, &vec![0.0; dynamic.mesh().len()]).unwrap();
        let settings = DamageSettings::new(&p, cycle.sampled_time);
        let quasi = crate::surface::damage::damage_figures(&cycle.accumulators, dynamic.mesh(), &settings);
        let exact = dynamic.damage();
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(
            rel(quasi.volumetric_wear[0], exact.volumetric_wear[0]) < 0.01,
            "{} vs {}",
            quasi.volumetric_wear[0],
            exact.volumetric_wear[0]
        );
        assert!(rel(quasi.linear_wear[0], exact.linear_wear[0]) < 0.01);
        assert!(rel(quasi.creep_max, exact.creep_max) < 0.01);
        assert!(rel(cycle.peak_pressure, dynamic.stats().peak_pressure) < 0.01);
    }

    /// The update gain's linearisation, against the model itself: deepening one element by a
    /// tenth of a micrometre lowers its wear per cycle by `(K/Gamma) k_j s_j` times that,
    /// the element's gain per cycle that [`SurfaceState::add`] reports.
    #[test]
    fn a_deeper_element_wears_less_by_its_gain_per_cycle() {
        let (p, model, signal) = walked_coarse();
        let one = KernelThreads::single();
        let setting = setting_of(&p, &model, signal.as_ref(), &one);
        let n = model.mesh().len();
        let wear_of = |depth: &[f64]| {
            let cycle = cycle_on_surface(&setting, depth).unwrap();
            let mut state = SurfaceState::new(n);
            let added = state.add(
                &cycle,
                1.0,
                per_cycle_settings(&p, cycle.sampled_time),
                &p,
                CreepForm::Totals,
            );
            let wear: Vec<f64> = state.points.iter().map(|q| q.wear).collect();
            (wear, added, cycle)
        };
        let (before, added, cycle) = wear_of(&vec![0.0; n]);
        // The element of the largest gain: its wear per cycle of a pascal, times K/Gamma.
        let stiffness = ContactLaw::from_params(&p).stiffness;
        let settings = per_cycle_settings(&p, cycle.sampled_time);
        let activity = [Activity::new(&cycle.accumulators, settings)];
        let gain_of = |j: usize| {
            let d = element_damage(&activity, j);
            stiffness * d.wear_factor * d.distance
        };
        let j = (0..n)
            .filter(|&j| cycle.accumulators.contact_time[j] > 0.0)
            .max_by(|&a, &b| gain_of(a).total_cmp(&gain_of(b)))
            .unwrap();
        assert_eq!(gain_of(j), added.gain_per_cycle);
        let step = 1e-7;
        let mut deeper = vec![0.0; n];
        deeper[j] = step;
        let (after, _, _) = wear_of(&deeper);
        let slope = (before[j] - after[j]) / step;
        assert!(
            (slope - added.gain_per_cycle).abs() < 0.05 * added.gain_per_cycle,
            "wear falls by {slope:e} per metre of depth, the gain per cycle is {:e}",
            added.gain_per_cycle
        );
    }

    /// How a test varies the default parameters, and the creep form it takes.
    type Variant = (fn(&mut Params), CreepForm);

    /// Two years on the coarse grid with its samples kept, the parameters edited by `edit`
    /// and creep in `form`: the parameters, the model, the service and the record.
    fn two_kept_years(edit: fn(&mut Params), form: CreepForm) -> (Params, HipModel, Service, ServiceRecord) {
        let mut p = Params {
            service_years: 2,
            geometry_update_cycles: 500_000,
            ..walked_coarse().0
        };
        edit(&mut p);
        let mut model = HipModel::builtin_walking(p.clone(), 1.0).unwrap();
        model.advance_to(1.1).unwrap();
        let signal = builtin_signal(&p).unwrap();
        let one = KernelThreads::single();
        let setting = setting_of(&p, &model, signal.as_ref(), &one);
        let (service, record) = evolve_keeping(&setting, &Schedule::new(500_000.0), form, &mut |_| {}).unwrap();
        (p, model, service, record.expect("two years' samples are kept"))
    }

    fn rules_of<'a>(p: &'a Params, mesh: &CupMesh, form: CreepForm) -> PointRules<'a> {
        PointRules {
            params: p,
            law: ContactLaw::from_params(p),
            form,
            cos_opening: mesh.cos_opening(),
        }
    }

    /// An element's service is its own: served from the kept samples, a point at an
    /// element's centre wears, creeps and is loaded as the element did, whatever part of the
    /// cycle loads it, under either sliding model, cross-shear model and creep form.
    #[test]
    fn a_point_at_an_element_centre_serves_as_the_element() {
        use crate::params::{CrossShearModel, SlidingModel, WearLaw};
        let variants: [Variant; 3] = [
            (|_| {}, CreepForm::Totals),
            (
                |p| {
                    (p.sliding_model, p.wear_law) = (SlidingModel::ContactPath, WearLaw::Kang2009);
                },
                CreepForm::TimeHardening,
            ),
            (
                |p| {
                    (p.cross_shear_model, p.wear_law) = (CrossShearModel::Global, WearLaw::Kang2009);
                },
                CreepForm::Totals,
            ),
        ];
        for (edit, form) in variants {
            let (p, model, service, record) = two_kept_years(edit, form);
            let mesh = model.mesh();
            let rules = rules_of(&p, mesh, form);
            let w = &service.surface;
            let cycle_samples = samples_per_cycle(&p);
            assert!(record
                .blocks
                .iter()
                .all(|b| b.samples.len() <= cycle_samples && b.samples.len() > 0));
            let argmax = |v: &[f64]| (0..v.len()).max_by(|&a, &b| v[a].total_cmp(&v[b])).unwrap();
            let full = w.loaded_time.iter().copied().fold(0.0, f64::max);
            // Loaded for part of the service: about half the longest loaded time.
            let part = (0..mesh.len())
                .min_by(|&a, &b| {
                    (w.loaded_time[a] - 0.5 * full)
                        .abs()
                        .total_cmp(&(w.loaded_time[b] - 0.5 * full).abs())
                })
                .unwrap();
            let never = (0..mesh.len()).find(|&j| w.loaded_time[j] == 0.0).unwrap();
            let mut scratch = Accumulators::new(1);
            for j in [argmax(&w.mean_pressure), argmax(&w.depth), part, never] {
                let u = mesh.direction(j / mesh.cols(), j % mesh.cols());
                let (point, mean) = record.serve_point(&rules, &u, 2, &mut scratch);
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
                let case = format!("{:?} {form:?}, element {j}", (p.sliding_model, p.cross_shear_model));
                assert!(
                    close(point.depth(), w.depth[j]),
                    "{case}: {} vs {}",
                    point.depth(),
                    w.depth[j]
                );
                assert!(close(point.creep, w.creep[j]), "{case}");
                assert!(close(point.loaded_time, w.loaded_time[j]), "{case}");
                assert!(
                    close(mean, w.mean_pressure[j]),
                    "{case}: mean pressure {mean} vs {}",
                    w.mean_pressure[j]
                );
            }
        }
    }

    /// The search's highest point is the year's: it lies above the largest element, and no
    /// point of a scan ten times finer than the mesh over every element within 2% of the
    /// largest lies higher.
    #[test]
    fn the_years_largest_mean_pressure_is_the_highest_point_of_the_surface() {
        let (p, model, service, record) = two_kept_years(|p| p.wear_sample_interval = 1e-3, CreepForm::Totals);
        let mesh = model.mesh();
        let rules = rules_of(&p, mesh, CreepForm::Totals);
        let map = &service.surface.mean_pressure;
        let (found, at) = record.largest_mean_pressure(&rules, mesh, 2, map, &KernelThreads::new(2));
        assert_eq!(found, service.years[1].mean_pressure_max);
        assert_eq!(
            record.largest_mean_pressure(&rules, mesh, 2, map, &KernelThreads::single()),
            (found, at),
            "one thread finds what two do"
        );
        let mut scratch = Accumulators::new(1);
        assert_eq!(record.serve_point(&rules, &at, 2, &mut scratch).1, found);
        let largest = map.iter().copied().fold(0.0, f64::max);
        assert!(found > largest * (1.0 + 1e-6), "{found} vs {largest}");
        let spacing = mesh.polar_step / 10.0;
        let mut scanned = 0.0f64;
        for j in (0..mesh.len()).filter(|&j| map[j] >= 0.98 * largest) {
            let centre = mesh.direction(j / mesh.cols(), j % mesh.cols());
            let (e_theta, e_phi) = crate::surface::point_sums::tangent_frame(&centre);
            for a in -5..5 {
                for b in -5..5 {
                    let (a, b) = (f64::from(a) + 0.5, f64::from(b) + 0.5);
                    let u = (centre + (e_theta * a + e_phi * b) * spacing).normalize();
                    scanned = scanned.max(record.serve_point(&rules, &u, 2, &mut scratch).1);
                }
            }
        }
        assert!(found >= scanned, "the scan found {scanned}, the search {found}");
    }

    /// The search starts from the local maxima of the elements near the largest, highest first.
    #[test]
    fn the_search_starts_from_each_local_maximum_near_the_largest() {
        let mesh = CupMesh::new(24, 0.014, std::f64::consts::FRAC_PI_2);
        let mut map = vec![0.0; mesh.len()];
        let cols = mesh.cols();
        // The largest, with a lower neighbour across the azimuth's seam (no peak); a peak
        // 0.5% lower on the seam, one 2% lower (below the share) and a plateau of two equal
        // elements 0.3% lower.
        map[3 * cols] = 10.0;
        map[3 * cols + cols - 1] = 9.0;
        map[6 * cols + cols - 1] = 9.95;
        map[8 * cols + 5] = 9.8;
        map[10 * cols + 2] = 9.97;
        map[10 * cols + 3] = 9.97;
        assert_eq!(
            super::super::worn_peak::search_starts(&mesh, &map),
            vec![3 * cols, 10 * cols + 2, 10 * cols + 3, 6 * cols + cols - 1]
        );
        assert!(super::super::worn_peak::search_starts(&mesh, &vec![0.0; mesh.len()]).is_empty());
    }

    #[test]
    fn every_surface_update_is_reported_once_in_order() {
        let p = Params {
            mesh_resolution: 24,
            wear_sample_interval: 2e-3,
            service_years: 2,
            geometry_update_cycles: 500_000,
            ..Params::default()
        };
        let mut model = HipModel::builtin_walking(p, 1.0).unwrap();
        model.advance_to(1.1).unwrap();
        let mut heard = Vec::new();
        let service = model
            .evolve_service_reporting(CreepForm::Totals, &mut |u| heard.push(u))
            .unwrap();
        let years = &service.years;
        assert_eq!(years.len(), 2);
        let total = heard[0].total;
        assert_eq!(heard.len(), total, "{heard:?}");
        assert!(heard
            .iter()
            .enumerate()
            .all(|(k, u)| u.done == k + 1 && u.total == total));
        assert_eq!((heard[0].year, heard[total - 1].year), (1, 2));
        // The reporting run is the silent one.
        assert_eq!(model.evolve_service(CreepForm::Totals).unwrap(), service);
    }

    #[test]
    fn blocks_double_to_the_interval_and_fill_the_year() {
        let s = Schedule::new(250_000.0);
        let year = s.blocks(0.0, 1e6);
        assert_eq!(&year[..4], &[32.0, 32.0, 64.0, 128.0]);
        assert!(year.windows(2).all(|w| w[1] >= w[0] || w[1] < 250_000.0));
        assert_eq!(year.iter().sum::<f64>(), 1e6);
        assert!(year.iter().all(|&b| b <= 250_000.0));
        // The second year: uniform blocks.
        assert_eq!(s.blocks(1e6, 1e6), vec![250_000.0; 4]);
    }
}
