//! Every model parameter, in SI units, with the paper's defaults (docs/interface.md), serde
//! (TOML and JSON) and validation.

mod choices;
mod grid;
mod table;
mod validate;

pub use choices::{
    Choice, CrossShearModel, InitialState, InputSource, LoadConvention, LoadFrame, Side, SlidingModel, WearLaw,
};
pub use grid::{Grid, GridChosenBy, USER_MESH_RESOLUTION, USER_WEAR_SAMPLE_INTERVAL};
pub(crate) use table::edit_distance;
pub use table::{ParamKind, ParamSpec, ParamValue, PARAMETERS};
pub use validate::{ParamError, MAX_MESH_RESOLUTION};

use serde::{Deserialize, Serialize};

/// The parameters of one model run. Field names are the contract of docs/interface.md (the FMU's
/// variable names, `--set name=value`, the `parameters` object of `summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Femoral head diameter `2 R_h`, m.
    pub head_diameter: f64,
    /// Radial clearance `c = R_c - R_h`, m.
    pub radial_clearance: f64,
    /// Liner thickness `Gamma`, m (Eq. 8).
    pub liner_thickness: f64,
    /// Young's modulus `E` of the liner, Pa (Eq. 8).
    pub liner_youngs_modulus: f64,
    /// Poisson ratio `nu` of the liner, 1 (Eq. 8).
    pub liner_poisson_ratio: f64,
    /// Head density, kg/m^3 (head mass for Eq. 35).
    pub head_density: f64,
    /// Coefficient of restitution `c_e`, 1 (Eq. 17: `D = (1 - c_e^2)/c_e`).
    pub restitution_coefficient: f64,
    /// Floor of the captured impact speed `v_imp`, m/s (Eq. 20; docs/model.md section 2).
    pub reference_impact_speed: f64,
    /// Coulomb friction coefficient `mu`, 1 (0 as in the paper's Eq. 35).
    pub friction_coefficient: f64,
    /// Radiographic cup inclination `RI`, rad.
    pub cup_inclination: f64,
    /// Radiographic cup anteversion `RA`, rad.
    pub cup_anteversion: f64,
    /// Polar extent of the bearing surface about the cup pole, rad.
    pub cup_opening_angle: f64,
    /// Which hip is modelled.
    pub side: Side,
    /// Gravitational acceleration along -Y, m/s^2 (0 switches gravity off).
    pub gravity: f64,
    /// Sign convention of the load input.
    pub load_convention: LoadConvention,
    /// Frame of the load input.
    pub load_frame: LoadFrame,
    /// Body mass, kg (scales %BW loads by `BW = body_mass * 9.81 N`).
    pub body_mass: f64,
    /// Where loads and angles come from.
    pub input_source: InputSource,
    /// Relative error target of the summary figures, 1: the grid is chosen from it when
    /// `mesh_resolution` and `wear_sample_interval` are both 0 (docs/accuracy.md).
    pub accuracy: f64,
    /// Mesh resolution `rho`: polar and azimuthal steps of pi/rho, 1 (0: chosen from
    /// `accuracy`).
    pub mesh_resolution: u32,
    /// Wear sample interval `dt_w`, s (docs/model.md section 5; 0: chosen from `accuracy`).
    pub wear_sample_interval: f64,
    /// Relative tolerance of the RK 4(5) error control, 1.
    pub relative_tolerance: f64,
    /// Failure threshold of the step size, s: the error control may not go below it.
    pub min_step: f64,
    /// Largest integration step, s.
    pub max_step: f64,
    /// How the head starts.
    pub initial_state: InitialState,
    /// The selected wear factor law.
    pub wear_law: WearLaw,
    /// Wear factor of the `constant` law, m^3/(N m).
    pub constant_wear_factor: f64,
    /// How sliding distance is attributed to elements.
    pub sliding_model: SlidingModel,
    /// Where the cross-shear ratio is evaluated.
    pub cross_shear_model: CrossShearModel,
    /// Gait cycles per year of service, 1/yr (docs/model.md section 7).
    pub cycles_per_year: f64,
    /// Period of one gait cycle, s (docs/model.md section 7).
    pub cycle_period: f64,
    /// Years of service to predict, yr.
    pub service_years: u32,
    /// Cycles between updates of the cup surface, 1 (0: never, the paper's method).
    pub geometry_update_cycles: u32,
    /// Peak contact pressure above which a warning is logged once per episode, Pa.
    pub contact_pressure_warning: f64,
    /// Peak contact pressure above which a step is discarded, Pa.
    pub contact_pressure_limit: f64,
    /// Largest penetration as a fraction of the liner thickness, 1.
    pub max_penetration_fraction: f64,
    /// Contact force below which a contact centre outside the cup is no dislocation and no
    /// edge loading, N (docs/model.md section 2).
    pub dislocation_force_threshold: f64,
    /// Folder for result files written at the end of an FMU run ("" writes none).
    pub results_dir: String,
}

impl Default for Params {
    fn default() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Params {
            head_diameter: 0.028,
            radial_clearance: 80e-6,
            liner_thickness: 0.008,
            liner_youngs_modulus: 0.5e9,
            liner_poisson_ratio: 0.4,
            head_density: 8330.0,
            restitution_coefficient: 0.7,
            reference_impact_speed: 1.0,
            friction_coefficient: 0.0,
            cup_inclination: 45.0 * deg,
            cup_anteversion: 15.0 * deg,
            cup_opening_angle: 90.0 * deg,
            side: Side::Right,
            gravity: 9.81,
            load_convention: LoadConvention::Drive,
            load_frame: LoadFrame::Pelvis,
            body_mass: 85.0,
            input_source: InputSource::BuiltinWalking,
            accuracy: 1e-3,
            mesh_resolution: 0,
            wear_sample_interval: 0.0,
            relative_tolerance: 1e-6,
            min_step: 1e-8,
            max_step: 1e-3,
            initial_state: InitialState::Equilibrium,
            wear_law: WearLaw::Kang2008,
            constant_wear_factor: 1.15e-15,
            sliding_model: SlidingModel::Kinematic,
            cross_shear_model: CrossShearModel::Element,
            cycles_per_year: 1e6,
            cycle_period: 1.1,
            service_years: 1,
            geometry_update_cycles: 0,
            contact_pressure_warning: 25e6,
            contact_pressure_limit: 60e6,
            max_penetration_fraction: 0.25,
            dislocation_force_threshold: 100.0,
            results_dir: String::new(),
        }
    }
}

/// Standard gravity used to convert %BW loads, m/s^2 (independent of the `gravity` parameter).
pub const BODY_WEIGHT_GRAVITY: f64 = 9.81;

impl Params {
    /// Head radius `R_h`, m.
    pub fn head_radius(&self) -> f64 {
        0.5 * self.head_diameter
    }

    /// Cup (bearing surface) radius `R_c = R_h + c`, m.
    pub fn cup_radius(&self) -> f64 {
        self.head_radius() + self.radial_clearance
    }

    /// Head mass `m = density * 4/3 pi R_h^3`, kg (Eq. 35).
    pub fn head_mass(&self) -> f64 {
        self.head_density * 4.0 / 3.0 * std::f64::consts::PI * self.head_radius().powi(3)
    }

    /// Body weight `body_mass * 9.81`, N (for %BW loads).
    pub fn body_weight(&self) -> f64 {
        self.body_mass * BODY_WEIGHT_GRAVITY
    }

    /// Reads parameters from TOML text; absent fields keep their defaults. Each value is read
    /// as `--set` reads it ([`Params::set_from_str`]: SI numbers, unit suffixes in a string such
    /// as `"28mm"`, item names), and the result is validated.
    pub fn from_toml_str(text: &str) -> Result<Params, String> {
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| e.message().to_string())?;
        Params::from_entries(table.iter().map(|(name, value)| {
            let text = match value {
                toml::Value::String(s) => Some(s.clone()),
                toml::Value::Integer(i) => Some(i.to_string()),
                toml::Value::Float(x) => Some(x.to_string()),
                _ => None,
            };
            (name.as_str(), text)
        }))
    }

    /// Reads parameters from a JSON object; absent fields keep their defaults. Each value is
    /// read as `--set` reads it ([`Params::set_from_str`]), and the result is validated.
    pub fn from_json_str(text: &str) -> Result<Params, String> {
        let object: serde_json::Map<String, serde_json::Value> =
            serde_json::from_str(text).map_err(|e| e.to_string())?;
        Params::from_entries(object.iter().map(|(name, value)| {
            let text = match value {
                serde_json::Value::String(s) => Some(s.clone()),
                serde_json::Value::Number(n) => Some(n.to_string()),
                _ => None,
            };
            (name.as_str(), text)
        }))
    }

    /// The defaults with each `(name, text)` set by [`Params::set_from_str`] (`None`: a value
    /// that is neither a number nor a text), validated.
    fn from_entries<'a>(entries: impl Iterator<Item = (&'a str, Option<String>)>) -> Result<Params, String> {
        let mut params = Params::default();
        for (name, text) in entries {
            let spec = ParamSpec::find(name).ok_or_else(|| ParamSpec::unknown_name_message(name))?;
            let text = text.ok_or_else(|| format!("parameter `{name}` must be a number or a text"))?;
            spec.set(&mut params, spec.parse(&text)?)?;
        }
        params.validate().map_err(|e| e.to_string())?;
        Ok(params)
    }

    /// Sets the parameter `name` from user text (`45deg`, `28mm`, `80um`, `0.5GPa`, item
    /// names for enumerations); the whole set is validated afterwards by the caller.
    pub fn set_from_str(&mut self, name: &str, text: &str) -> Result<(), String> {
        let spec = ParamSpec::find(name).ok_or_else(|| ParamSpec::unknown_name_message(name))?;
        let value = spec.parse(text)?;
        spec.set(self, value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_the_papers_example() {
        let p = Params::default();
        p.validate().unwrap();
        assert_eq!(p.head_radius(), 0.014);
        assert!((p.cup_radius() - 0.01408).abs() < 1e-15);
        assert!((p.head_mass() - 8330.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.014f64.powi(3)).abs() < 1e-15);
    }

    #[test]
    fn toml_and_json_round_trip() {
        let p = Params {
            side: Side::Left,
            wear_law: WearLaw::Kang2009,
            mesh_resolution: 90,
            ..Params::default()
        };
        let toml_text = toml::to_string(&p).unwrap();
        assert_eq!(Params::from_toml_str(&toml_text).unwrap(), p);
        let json_text = serde_json::to_string(&p).unwrap();
        assert_eq!(Params::from_json_str(&json_text).unwrap(), p);
    }

    #[test]
    fn partial_files_keep_defaults_and_unknown_fields_are_rejected() {
        let p = Params::from_toml_str("head_diameter = 0.032\nwear_law = \"kang2009\"").unwrap();
        assert_eq!(p.head_diameter, 0.032);
        assert_eq!(p.wear_law, WearLaw::Kang2009);
        assert_eq!(p.radial_clearance, 80e-6);
        let err = Params::from_toml_str("head_diamter = 0.032").unwrap_err();
        assert!(err.contains("head_diamter") && err.contains("head_diameter"), "{err}");
        let err = Params::from_json_str("{\"mesh_resolution\": 45.5}").unwrap_err();
        assert!(err.contains("`mesh_resolution`"), "{err}");
        let err = Params::from_toml_str("head_diameter = [0.028]").unwrap_err();
        assert!(
            err.contains("parameter `head_diameter` must be a number or a text"),
            "{err}"
        );
        assert!(Params::from_toml_str("head_diameter = 0.028\nhead_diameter = 0.032").is_err());
        let err = Params::from_json_str("{\"radial_clearance\": -1e-5}").unwrap_err();
        assert!(err.contains("radial_clearance"), "{err}");
    }

    #[test]
    fn files_take_the_units_and_item_names_of_set() {
        let toml = Params::from_toml_str("head_diameter = \"32mm\"\nradial_clearance = \"40um\"\nmesh_resolution = 90")
            .unwrap();
        let json =
            Params::from_json_str("{\"head_diameter\": \"32mm\", \"radial_clearance\": 4e-5, \"mesh_resolution\": 90}")
                .unwrap();
        let set = {
            let mut p = Params::default();
            p.set_from_str("head_diameter", "32mm").unwrap();
            p.set_from_str("radial_clearance", "40um").unwrap();
            p.set_from_str("mesh_resolution", "90").unwrap();
            p
        };
        assert_eq!(toml, set);
        assert_eq!(json, set);
    }

    #[test]
    fn set_from_str_takes_units_and_item_names() {
        let mut p = Params::default();
        p.set_from_str("cup_inclination", "50deg").unwrap();
        assert!((p.cup_inclination - 50f64.to_radians()).abs() < 1e-15);
        p.set_from_str("head_diameter", "32mm").unwrap();
        assert!((p.head_diameter - 0.032).abs() < 1e-15);
        p.set_from_str("radial_clearance", "40um").unwrap();
        assert!((p.radial_clearance - 40e-6).abs() < 1e-18);
        p.set_from_str("liner_youngs_modulus", "0.6GPa").unwrap();
        assert!((p.liner_youngs_modulus - 0.6e9).abs() < 1e-3);
        p.set_from_str("side", "left").unwrap();
        assert_eq!(p.side, Side::Left);
        p.set_from_str("mesh_resolution", "180").unwrap();
        assert_eq!(p.mesh_resolution, 180);
        let err = p.set_from_str("side", "middle").unwrap_err();
        assert!(err.contains("right, left"), "{err}");
        let err = p.set_from_str("head_diamter", "28mm").unwrap_err();
        assert!(err.contains("head_diameter"), "{err}");
        let err = p.set_from_str("mesh_resolution", "12.5").unwrap_err();
        assert!(err.contains("mesh_resolution"), "{err}");
    }
}
