//! HipWear: a dynamic model of polyethylene wear and creep in metal-on-polyethylene hip
//! implants, after Askari & Andersen, Multibody System Dynamics 45 (2019) 403-429.
//!
//! Data flows one way: [`gait`] inputs -> [`dynamics`] (state, [`contact`] law, integrator)
//! -> samples -> [`surface`] accumulators -> [`summary`] -> the outside world.
//! [`model::HipModel`] is the one object a driver steps.
#![deny(unsafe_code)]
#![deny(unsafe_op_in_unsafe_fn)]
#![cfg_attr(test, allow(clippy::disallowed_methods))]
#![warn(missing_docs)]

pub mod contact;
pub mod dynamics;
pub mod fmi2;
pub mod gait;
pub mod math;
pub mod model;
pub mod params;
pub mod report;
pub mod summary;
pub mod surface;
#[cfg(test)]
mod testing;
