//! Years of service with the bearing surface updated by its own wear and creep (issue 9),
//! **experimental and not reachable from the CLI or the FMU** (`geometry_update_cycles > 0`
//! is refused by the parameter validation): the block update below does not yet converge in
//! the update interval. Measured at rho 90, dt_w 7e-4 s, builtin cycle: creep after the first
//! year 0.110, 0.102, 0.094 and 0.077 mm for updates every 250,000, 125,000, 62,500 and 15,625
//! cycles, while the first year's linear wear stays near 0.045 mm. Lee-Pienkowski's law is for
//! a constant stress; with the mean pressure falling as the surface conforms, its value from
//! the totals depends on when it is evaluated, and a time- or strain-hardening form is needed.
//! The placement also lost contact on a strongly worn surface at 31,250. What is established
//! and tested: on the original surface the quasi-static cycle reproduces the dynamic model's
//! figures.
//!
//! How it works: the simulated cycle is repeated in blocks of `geometry_update_cycles` cycles; after each
//! block every element's depth (accumulated wear plus creep) is updated and the next block's
//! cycle is simulated on the evolved surface.
//!
//! On the evolved surface the head is placed quasi-statically at each wear sample
//! ([`crate::surface::evolved::equilibrium`]): the contact's natural period (about 1e-4 s)
//! is far below the time over which the walking load changes (0.05 s), so inertia and damping
//! are negligible there; the dynamics' impact transients do not recur in a periodic gait.
//! Creep is computed from the loaded time accumulated in service and the time-weighted mean
//! pressure over all of it (Lee-Pienkowski's log law), never by multiplication.

use crate::dynamics::{slip_velocity, HeadBody};
use crate::gait::conventions::resolve;
use crate::gait::{GaitSignal, LoadSpec};
use crate::model::clock::SampleClock;
use crate::params::Params;
use crate::surface::accumulate::{accumulate, flush, Batch};
use crate::surface::damage::{element_damage, Activity, DamageSettings, YearFigures};
use crate::surface::evolved::equilibrium;
use crate::surface::wear::creep_strain;
use crate::surface::{Accumulators, ContactSample, CupFrame, CupMesh};
use nalgebra::Vector3;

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
    /// The cup mesh.
    pub mesh: &'a CupMesh,
    /// Threads of the surface kernel.
    pub threads: usize,
}

/// One cycle `[0, cycle_period]` on the surface of depth `depth` (m per element), the head in
/// quasi-static equilibrium at every wear sample.
pub fn cycle_on_surface(s: &Setting, depth: &[f64]) -> SurfaceCycle {
    let p = s.params;
    let body = HeadBody::from_params(p);
    let cup = CupFrame::from_params(p);
    let to_pelvis = |v: &Vector3<f64>| cup.e1 * v.x + cup.e2 * v.y + cup.pole * v.z;
    let mut acc = Accumulators::new(s.mesh.len());
    let mut batch = Batch::default();
    let mut clock = SampleClock::new(0.0, p.wear_sample_interval, Some(p.cycle_period));
    let (mut x_cup, mut previous): (Vector3<f64>, Option<(f64, Vector3<f64>)>) = (Vector3::zeros(), None);
    let (mut peak, mut sampled) = (0.0f64, 0.0);
    while let Some(sample) = clock.next_until(f64::INFINITY) {
        let drive = resolve(&s.signal.sample(sample.time), s.spec, p.side);
        let load = cup.to_cup(&(drive.force + body.gravity * body.mass));
        let (x, contact) = equilibrium(s.mesh, &body.law, depth, &load, &x_cup);
        x_cup = x;
        let position = to_pelvis(&x);
        let velocity = previous.map_or(Vector3::zeros(), |(t, xp)| (position - xp) / (sample.time - t));
        previous = Some((sample.time, position));
        let e = position.norm();
        let normal = if e > 0.0 { position / e } else { Vector3::zeros() };
        let force = to_pelvis(&contact.force);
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
        peak = peak.max(contact.peak_pressure);
        sampled += sample.weight;
        if batch.is_full() {
            flush(&mut batch, &mut acc, s.mesh, s.threads, Some(depth));
        }
        accumulate(&mut batch, &mut acc, s.mesh, &cup, &body.law, p.sliding_model, &state);
    }
    flush(&mut batch, &mut acc, s.mesh, s.threads, Some(depth));
    SurfaceCycle {
        accumulators: acc,
        peak_pressure: peak,
        sampled_time: sampled,
    }
}

/// Year by year with the surface updated every `geometry_update_cycles` cycles.
pub fn evolve(s: &Setting) -> Vec<YearFigures> {
    let p = s.params;
    let n = s.mesh.len();
    let block = f64::from(p.geometry_update_cycles.max(1));
    let (mut depth, mut wear, mut loaded, mut pressure_time) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut creep: Vec<f64> = vec![0.0; n];
    let mut years = Vec::new();
    for year in 1..=p.service_years {
        let wear_at_start = wear.clone();
        let (mut remaining, mut peak, mut mean_max) = (p.cycles_per_year, 0.0f64, 0.0f64);
        while remaining > 0.0 {
            let cycles = block.min(remaining);
            let cycle = cycle_on_surface(s, &depth);
            // Per-cycle damage: the year factor of one cycle.
            let settings = DamageSettings::new(
                &Params {
                    cycles_per_year: 1.0,
                    ..p.clone()
                },
                cycle.sampled_time,
            );
            let acc = &cycle.accumulators;
            let activity = [Activity::new(acc, settings)];
            let per_cycle = settings.year_factor;
            for j in 0..n {
                if acc.contact_time[j] <= 0.0 {
                    continue;
                }
                let d = element_damage(&activity, j);
                mean_max = mean_max.max(d.mean_pressure);
                wear[j] += d.wear * cycles;
                loaded[j] += acc.contact_time[j] * per_cycle * cycles;
                pressure_time[j] += acc.pressure_time[j] * per_cycle * cycles;
            }
            for j in 0..n {
                if loaded[j] > 0.0 {
                    // No recovery (MODEL.md section 6): as pressures fall on the conforming
                    // surface the log law's value may drop, the deformation does not.
                    let c = creep_strain(loaded[j], pressure_time[j] / loaded[j]) * p.liner_thickness;
                    creep[j] = creep[j].max(c);
                }
                depth[j] = wear[j] + creep[j];
            }
            peak = peak.max(cycle.peak_pressure);
            remaining -= cycles;
        }
        let increments = wear.iter().zip(&wear_at_start).map(|(a, b)| a - b);
        years.push(YearFigures {
            year,
            linear_wear: increments.clone().fold(0.0, f64::max),
            volumetric_wear: increments.enumerate().map(|(j, h)| h * s.mesh.area(j)).sum(),
            creep: creep.iter().copied().fold(0.0, f64::max),
            total_penetration: depth.iter().copied().fold(0.0, f64::max),
            peak_pressure: peak,
            mean_pressure_max: mean_max,
        });
    }
    years
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{builtin_signal, HipModel};

    /// On the original surface the quasi-static cycle gives the dynamic model's damage.
    #[test]
    fn the_quasi_static_cycle_reproduces_the_dynamic_model_on_the_original_surface() {
        let p = Params {
            mesh_resolution: 90,
            wear_sample_interval: 7e-4,
            ..Params::default()
        };
        let mut dynamic = HipModel::builtin_walking(p.clone(), 1.0).unwrap();
        dynamic.advance_to(1.1).unwrap();
        let signal = builtin_signal(&p).unwrap();
        let setting = Setting {
            params: &p,
            signal: signal.as_ref(),
            spec: signal.load_spec(),
            mesh: dynamic.mesh(),
            threads: 1,
        };
        let cycle = cycle_on_surface(&setting, &vec![0.0; dynamic.mesh().len()]);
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
}
