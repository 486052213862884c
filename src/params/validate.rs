//! Validation of a parameter set: each impossible or non-finite value is rejected with one
//! sentence naming the parameter, the value and the allowed range.

use super::Params;
use std::f64::consts::PI;
use std::fmt;

/// A parameter outside its allowed range.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    /// The parameter's name (docs/interface.md).
    pub name: &'static str,
    /// The offending value as text, with its unit.
    pub value: String,
    /// The allowed range, in words.
    pub allowed: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "parameter `{}` = {} is out of range: it must be {}",
            self.name, self.value, self.allowed
        )
    }
}

impl std::error::Error for ParamError {}

fn check(name: &'static str, value: f64, unit: &str, ok: bool, allowed: String) -> Result<(), ParamError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ParamError {
            name,
            value: format!("{value:e} {unit}").trim_end().to_string(),
            allowed,
        })
    }
}

/// A bound computed from other parameters, to six significant digits in the `e` notation of
/// the values (`0.1 * 14e-3` prints as `1.4e-3`, not `1.4000000000000002e-3`).
fn bound(x: f64) -> String {
    let text = format!("{x:.5e}");
    match text.split_once('e') {
        Some((mantissa, exponent)) if mantissa.contains('.') => {
            format!("{}e{exponent}", mantissa.trim_end_matches('0').trim_end_matches('.'))
        }
        _ => text,
    }
}

fn positive(name: &'static str, value: f64, unit: &str) -> Result<(), ParamError> {
    check(
        name,
        value,
        unit,
        value > 0.0,
        format!("a finite number > 0 {unit}").trim_end().to_string(),
    )
}

fn non_negative(name: &'static str, value: f64, unit: &str) -> Result<(), ParamError> {
    check(
        name,
        value,
        unit,
        value >= 0.0,
        format!("a finite number >= 0 {unit}").trim_end().to_string(),
    )
}

fn within(name: &'static str, value: f64, unit: &str, lo: f64, hi: f64) -> Result<(), ParamError> {
    check(
        name,
        value,
        unit,
        (lo..=hi).contains(&value),
        format!("between {lo:e} and {hi:e} {unit}").trim_end().to_string(),
    )
}

fn degrees(name: &'static str, value: f64, ok: bool, allowed: &str) -> Result<(), ParamError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ParamError {
            name,
            value: format!("{value:e} rad ({} deg)", value.to_degrees()),
            allowed: allowed.to_string(),
        })
    }
}

/// Largest accepted mesh resolution `rho` (a hemisphere then has 2 rho^2 = 8.3e6 elements).
pub const MAX_MESH_RESOLUTION: u32 = 2048;

/// Fewest cycles between updates of the cup surface (0 aside: never), 1.
pub const MIN_UPDATE_CYCLES: u32 = 1000;

/// Most cycles between updates of the cup surface, 1.
pub const MAX_UPDATE_CYCLES: u32 = 10_000_000;

impl Params {
    /// Checks every parameter; the first one out of range is reported.
    pub fn validate(&self) -> Result<(), ParamError> {
        within("head_diameter", self.head_diameter, "m", 1e-3, 0.2)?;
        let r_h = self.head_radius();
        check(
            "radial_clearance",
            self.radial_clearance,
            "m",
            self.radial_clearance > 0.0 && self.radial_clearance < 0.1 * r_h,
            format!("> 0 m and below a tenth of the head radius ({} m)", bound(0.1 * r_h)),
        )?;
        check(
            "liner_thickness",
            self.liner_thickness,
            "m",
            self.liner_thickness > 0.0 && self.liner_thickness < r_h,
            format!("> 0 m and thinner than the head radius ({} m)", bound(r_h)),
        )?;
        positive("liner_youngs_modulus", self.liner_youngs_modulus, "Pa")?;
        check(
            "liner_poisson_ratio",
            self.liner_poisson_ratio,
            "",
            (0.0..0.5).contains(&self.liner_poisson_ratio),
            "at least 0 and below 0.5".into(),
        )?;
        positive("head_density", self.head_density, "kg/m^3")?;
        check(
            "restitution_coefficient",
            self.restitution_coefficient,
            "",
            self.restitution_coefficient > 0.0 && self.restitution_coefficient <= 1.0,
            "> 0 and at most 1".into(),
        )?;
        positive("reference_impact_speed", self.reference_impact_speed, "m/s")?;
        within("friction_coefficient", self.friction_coefficient, "", 0.0, 1.0)?;
        degrees(
            "cup_inclination",
            self.cup_inclination,
            (0.0..=PI / 2.0).contains(&self.cup_inclination),
            "between 0 and 90 deg",
        )?;
        degrees(
            "cup_anteversion",
            self.cup_anteversion,
            (-PI / 2.0..=PI / 2.0).contains(&self.cup_anteversion),
            "between -90 and 90 deg",
        )?;
        degrees(
            "cup_opening_angle",
            self.cup_opening_angle,
            self.cup_opening_angle > 0.0 && self.cup_opening_angle < PI,
            "> 0 and below 180 deg",
        )?;
        within("gravity", self.gravity, "m/s^2", 0.0, 100.0)?;
        positive("body_mass", self.body_mass, "kg")?;
        let rho = self.mesh_resolution;
        if rho != 0 && !(8..=MAX_MESH_RESOLUTION).contains(&rho) {
            return Err(ParamError {
                name: "mesh_resolution",
                value: rho.to_string(),
                allowed: format!("0 (chosen from accuracy) or an integer from 8 to {MAX_MESH_RESOLUTION}"),
            });
        }
        within("accuracy", self.accuracy, "", 1e-5, 0.1)?;
        let dt = self.wear_sample_interval;
        check(
            "wear_sample_interval",
            dt,
            "s",
            dt == 0.0 || (1e-7..=0.1).contains(&dt),
            "0 (chosen from accuracy) or between 1e-7 and 1e-1 s".to_string(),
        )?;
        within("relative_tolerance", self.relative_tolerance, "", 1e-12, 1e-2)?;
        within("min_step", self.min_step, "s", 1e-15, 1e-3)?;
        check(
            "max_step",
            self.max_step,
            "s",
            self.max_step > self.min_step && self.max_step <= 1.0,
            format!("above min_step ({:e} s) and at most 1 s", self.min_step),
        )?;
        non_negative("constant_wear_factor", self.constant_wear_factor, "m^3/(N m)")?;
        positive("cycles_per_year", self.cycles_per_year, "1/yr")?;
        positive("cycle_period", self.cycle_period, "s")?;
        if self.service_years == 0 || self.service_years > 100 {
            return Err(ParamError {
                name: "service_years",
                value: self.service_years.to_string(),
                allowed: "an integer from 1 to 100".into(),
            });
        }
        if self.geometry_update_cycles != 0
            && !(MIN_UPDATE_CYCLES..=MAX_UPDATE_CYCLES).contains(&self.geometry_update_cycles)
        {
            // Each update simulates a cycle on the new surface: below a thousand cycles a year
            // takes over a thousand of them.
            return Err(ParamError {
                name: "geometry_update_cycles",
                value: self.geometry_update_cycles.to_string(),
                allowed: format!(
                    "0 (the paper's constant geometry) or {MIN_UPDATE_CYCLES} to {MAX_UPDATE_CYCLES} cycles"
                ),
            });
        }
        positive("contact_pressure_warning", self.contact_pressure_warning, "Pa")?;
        positive("contact_pressure_limit", self.contact_pressure_limit, "Pa")?;
        check(
            "max_penetration_fraction",
            self.max_penetration_fraction,
            "",
            self.max_penetration_fraction > 0.0 && self.max_penetration_fraction <= 1.0,
            "> 0 and at most 1".into(),
        )?;
        non_negative("dislocation_force_threshold", self.dislocation_force_threshold, "N")?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rejects(edit: impl FnOnce(&mut Params), name: &str) -> String {
        let mut p = Params::default();
        edit(&mut p);
        let err = p.validate().expect_err("must be rejected");
        assert_eq!(err.name, name);
        err.to_string()
    }

    #[test]
    fn impossible_values_are_rejected_with_name_value_and_range() {
        let msg = rejects(|p| p.radial_clearance = 0.0, "radial_clearance");
        assert!(msg.contains("0e0 m") && msg.contains("> 0 m"), "{msg}");
        rejects(|p| p.radial_clearance = -1e-5, "radial_clearance");
        let msg = rejects(|p| p.liner_poisson_ratio = 0.5, "liner_poisson_ratio");
        assert!(msg.contains("below 0.5"), "{msg}");
        let msg = rejects(|p| p.liner_thickness = 0.015, "liner_thickness");
        assert!(msg.contains("head radius (1.4e-2 m)"), "{msg}");
        // A bound computed from another parameter prints without its round-off.
        let msg = rejects(|p| p.radial_clearance = 5e-3, "radial_clearance");
        assert!(msg.contains("tenth of the head radius (1.4e-3 m)"), "{msg}");
        assert_eq!(
            (bound(1.0), bound(-2.5e-7), bound(123456.7)),
            ("1e0".into(), "-2.5e-7".into(), "1.23457e5".into())
        );
        let msg = rejects(|p| p.mesh_resolution = 7, "mesh_resolution");
        assert!(msg.contains("from 8"), "{msg}");
        rejects(|p| p.relative_tolerance = 0.0, "relative_tolerance");
        rejects(|p| p.relative_tolerance = -1e-6, "relative_tolerance");
        rejects(|p| p.min_step = 0.0, "min_step");
        rejects(|p| p.max_step = 1e-9, "max_step");
        rejects(|p| p.head_diameter = f64::NAN, "head_diameter");
        rejects(|p| p.liner_youngs_modulus = f64::INFINITY, "liner_youngs_modulus");
        rejects(|p| p.restitution_coefficient = 0.0, "restitution_coefficient");
        let msg = rejects(|p| p.cup_inclination = 2.0, "cup_inclination");
        assert!(msg.contains("deg"), "{msg}");
        let msg = rejects(|p| p.wear_sample_interval = -1e-4, "wear_sample_interval");
        assert!(msg.contains("0 (chosen from accuracy)"), "{msg}");
        rejects(|p| p.wear_sample_interval = f64::NAN, "wear_sample_interval");
        rejects(|p| p.wear_sample_interval = 0.2, "wear_sample_interval");
        let msg = rejects(|p| p.accuracy = 0.0, "accuracy");
        assert!(msg.contains("between 1e-5 and 1e-1"), "{msg}");
        rejects(|p| p.accuracy = f64::NAN, "accuracy");
        rejects(|p| p.service_years = 0, "service_years");
        let msg = rejects(|p| p.geometry_update_cycles = 999, "geometry_update_cycles");
        assert!(msg.contains("1000 to 10000000"), "{msg}");
        rejects(|p| p.geometry_update_cycles = 10_000_001, "geometry_update_cycles");
        assert!(Params {
            geometry_update_cycles: 250_000,
            ..Params::default()
        }
        .validate()
        .is_ok());
        rejects(|p| p.cycles_per_year = -1.0, "cycles_per_year");
    }
}
