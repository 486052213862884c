//! The FMU's variable table: the single source of truth for value references, names,
//! causality, variability, initial, types, units and display units (docs/interface.md). The model
//! description XML and the GUID are produced from it.

use crate::params::{ParamKind, ParamSpec, Params, PARAMETERS};
use std::sync::OnceLock;

/// FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VarType {
    /// `fmi2Real`.
    Real,
    /// `fmi2Integer`.
    Integer,
    /// `fmi2Boolean`.
    Boolean,
    /// `fmi2String`.
    String,
    /// An enumeration (accessed as `fmi2Integer`, items numbered from 1), with its type name.
    Enumeration(&'static str),
}

/// FMI causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// A parameter.
    Parameter,
    /// An input.
    Input,
    /// An output.
    Output,
}

/// FMI variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialization.
    Fixed,
    /// Changeable during stepping.
    Tunable,
    /// Continuous in time.
    Continuous,
    /// Changes at communication points only.
    Discrete,
}

/// The model outputs: of the present instant, or of the damage so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Output {
    /// A figure of the present instant: the contact, the head, the patch.
    Now(NowOutput),
    /// A damage figure over the run so far (the surface's sums).
    Damage(DamageOutput),
}

/// The outputs of the present instant, in table order (docs/interface.md): cheap to read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum NowOutput {
    ContactForceX,
    ContactForceY,
    ContactForceZ,
    ContactForce,
    Penetration,
    EccentricityX,
    EccentricityY,
    EccentricityZ,
    ContactPressureMax,
    ContactRadius,
    ContactHalfAngle,
    SlidingSpeed,
    FrictionMomentX,
    FrictionMomentY,
    FrictionMomentZ,
    SlidingDistance,
    InContact,
    EdgeLoading,
}

/// The damage outputs, in table order (docs/interface.md): a read applies the pending samples
/// and evaluates the damage over the mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum DamageOutput {
    WearDepthMax,
    WearVolume,
    AnnualWearDepth,
    AnnualWearVolume,
    AnnualCreepDepth,
    AnnualTotalPenetration,
    CrossShearRatio,
    PmoAngle,
    WearFactor,
    MeanPressureMax,
}

/// What a variable stands for.
#[derive(Clone, Copy)]
pub enum Role {
    /// A model parameter (row of [`PARAMETERS`]).
    Parameter(&'static ParamSpec),
    /// Host input number `k` (0..6).
    Input(usize),
    /// An output.
    Output(Output),
}

/// One row of the variable table.
#[derive(Clone)]
pub struct Variable {
    /// Value reference.
    pub value_reference: u32,
    /// Name (docs/interface.md).
    pub name: &'static str,
    /// Base type.
    pub ty: VarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// SI unit ("" for none).
    pub unit: &'static str,
    /// Display unit, if any.
    pub display_unit: Option<&'static str>,
    /// One-line description.
    pub description: &'static str,
    /// What it stands for.
    pub role: Role,
}

/// Value reference of the first input; inputs are numbered from here.
pub const INPUT_BASE: u32 = 0;
/// Value reference of the first output.
pub const OUTPUT_BASE: u32 = 100;
/// Value reference of the first parameter (in the order of [`PARAMETERS`]).
pub const PARAMETER_BASE: u32 = 1000;

const INPUTS: [(&str, &str, Option<&str>, &str); 6] = [
    (
        "hip_force_x",
        "N",
        None,
        "hip load, X component, in the frame and convention of load_frame and load_convention",
    ),
    ("hip_force_y", "N", None, "hip load, Y component"),
    ("hip_force_z", "N", None, "hip load, Z component"),
    (
        "hip_flexion",
        "rad",
        Some("deg"),
        "OpenSim hip_flexion, about pelvis Z (body-fixed Z-X-Y)",
    ),
    (
        "hip_adduction",
        "rad",
        Some("deg"),
        "OpenSim hip_adduction, about the new X",
    ),
    (
        "hip_rotation",
        "rad",
        Some("deg"),
        "OpenSim hip_rotation, about the new Y",
    ),
];

type OutputRow = (
    Output,
    &'static str,
    VarType,
    &'static str,
    Option<&'static str>,
    &'static str,
);

const OUTPUTS: [OutputRow; 28] = [
    (
        Output::Now(NowOutput::ContactForceX),
        "contact_force_x",
        VarType::Real,
        "N",
        None,
        "force of the cup on the head, X",
    ),
    (
        Output::Now(NowOutput::ContactForceY),
        "contact_force_y",
        VarType::Real,
        "N",
        None,
        "force of the cup on the head, Y",
    ),
    (
        Output::Now(NowOutput::ContactForceZ),
        "contact_force_z",
        VarType::Real,
        "N",
        None,
        "force of the cup on the head, Z",
    ),
    (
        Output::Now(NowOutput::ContactForce),
        "contact_force",
        VarType::Real,
        "N",
        None,
        "magnitude of the contact force",
    ),
    (
        Output::Now(NowOutput::Penetration),
        "penetration",
        VarType::Real,
        "m",
        Some("mm"),
        "delta = e - c (negative when apart)",
    ),
    (
        Output::Now(NowOutput::EccentricityX),
        "eccentricity_x",
        VarType::Real,
        "m",
        Some("mm"),
        "head centre relative to cup centre, X",
    ),
    (
        Output::Now(NowOutput::EccentricityY),
        "eccentricity_y",
        VarType::Real,
        "m",
        Some("mm"),
        "head centre relative to cup centre, Y",
    ),
    (
        Output::Now(NowOutput::EccentricityZ),
        "eccentricity_z",
        VarType::Real,
        "m",
        Some("mm"),
        "head centre relative to cup centre, Z",
    ),
    (
        Output::Now(NowOutput::ContactPressureMax),
        "contact_pressure_max",
        VarType::Real,
        "Pa",
        Some("MPa"),
        "peak contact pressure now",
    ),
    (
        Output::Now(NowOutput::ContactRadius),
        "contact_radius",
        VarType::Real,
        "m",
        Some("mm"),
        "contact patch radius now (Eq. 26)",
    ),
    (
        Output::Now(NowOutput::ContactHalfAngle),
        "contact_half_angle",
        VarType::Real,
        "rad",
        Some("deg"),
        "contact half-angle now (Eq. 10)",
    ),
    (
        Output::Now(NowOutput::SlidingSpeed),
        "sliding_speed",
        VarType::Real,
        "m/s",
        None,
        "slip speed at the contact centre now",
    ),
    (
        Output::Now(NowOutput::FrictionMomentX),
        "friction_moment_x",
        VarType::Real,
        "N.m",
        None,
        "friction moment on the head, X",
    ),
    (
        Output::Now(NowOutput::FrictionMomentY),
        "friction_moment_y",
        VarType::Real,
        "N.m",
        None,
        "friction moment on the head, Y",
    ),
    (
        Output::Now(NowOutput::FrictionMomentZ),
        "friction_moment_z",
        VarType::Real,
        "N.m",
        None,
        "friction moment on the head, Z",
    ),
    (
        Output::Now(NowOutput::SlidingDistance),
        "sliding_distance",
        VarType::Real,
        "m",
        Some("mm"),
        "contact-path length so far, sum |v_c| dt",
    ),
    (
        Output::Damage(DamageOutput::WearDepthMax),
        "wear_depth_max",
        VarType::Real,
        "m",
        Some("mm"),
        "largest linear wear so far (selected law)",
    ),
    (
        Output::Damage(DamageOutput::WearVolume),
        "wear_volume",
        VarType::Real,
        "m3",
        None,
        "volumetric wear so far (selected law)",
    ),
    (
        Output::Damage(DamageOutput::AnnualWearDepth),
        "annual_wear_depth",
        VarType::Real,
        "m/yr",
        None,
        "largest linear wear per year of service",
    ),
    (
        Output::Damage(DamageOutput::AnnualWearVolume),
        "annual_wear_volume",
        VarType::Real,
        "m3/yr",
        None,
        "volumetric wear per year of service",
    ),
    (
        Output::Damage(DamageOutput::AnnualCreepDepth),
        "annual_creep_depth",
        VarType::Real,
        "m",
        Some("mm"),
        "largest creep after one year",
    ),
    (
        Output::Damage(DamageOutput::AnnualTotalPenetration),
        "annual_total_penetration",
        VarType::Real,
        "m",
        Some("mm"),
        "largest wear plus creep after one year",
    ),
    (
        Output::Damage(DamageOutput::CrossShearRatio),
        "cross_shear_ratio",
        VarType::Real,
        "",
        None,
        "global cross-shear ratio so far",
    ),
    (
        Output::Damage(DamageOutput::PmoAngle),
        "pmo_angle",
        VarType::Real,
        "rad",
        Some("deg"),
        "principal molecular orientation in the cup frame",
    ),
    (
        Output::Damage(DamageOutput::WearFactor),
        "wear_factor",
        VarType::Real,
        "m3/(N.m)",
        None,
        "reported wear factor so far (selected law)",
    ),
    (
        Output::Damage(DamageOutput::MeanPressureMax),
        "mean_pressure_max",
        VarType::Real,
        "Pa",
        Some("MPa"),
        "largest in-contact mean element pressure",
    ),
    (
        Output::Now(NowOutput::InContact),
        "in_contact",
        VarType::Boolean,
        "",
        None,
        "head in contact now",
    ),
    (
        Output::Now(NowOutput::EdgeLoading),
        "edge_loading",
        VarType::Boolean,
        "",
        None,
        "the patch crossed the cup rim at any time",
    ),
];

fn build() -> Vec<Variable> {
    let mut table = Vec::new();
    for (k, (name, unit, display, description)) in INPUTS.iter().enumerate() {
        table.push(Variable {
            value_reference: INPUT_BASE + k as u32,
            name,
            ty: VarType::Real,
            causality: Causality::Input,
            variability: Variability::Continuous,
            unit,
            display_unit: *display,
            description,
            role: Role::Input(k),
        });
    }
    for (k, (output, name, ty, unit, display, description)) in OUTPUTS.iter().enumerate() {
        table.push(Variable {
            value_reference: OUTPUT_BASE + k as u32,
            name,
            ty: *ty,
            causality: Causality::Output,
            variability: if *ty == VarType::Boolean {
                Variability::Discrete
            } else {
                Variability::Continuous
            },
            unit,
            display_unit: *display,
            description,
            role: Role::Output(*output),
        });
    }
    for (k, spec) in PARAMETERS.iter().enumerate() {
        table.push(Variable {
            value_reference: PARAMETER_BASE + k as u32,
            name: spec.name,
            ty: match spec.kind {
                ParamKind::Real => VarType::Real,
                ParamKind::Integer => VarType::Integer,
                ParamKind::Enumeration { type_name, .. } => VarType::Enumeration(type_name),
                ParamKind::Text => VarType::String,
            },
            causality: Causality::Parameter,
            variability: if spec.tunable {
                Variability::Tunable
            } else {
                Variability::Fixed
            },
            unit: spec.unit,
            display_unit: spec.display_unit,
            description: spec.description,
            role: Role::Parameter(spec),
        });
    }
    table
}

/// The table, in model-description order (inputs, outputs, parameters).
pub fn variables() -> &'static [Variable] {
    static TABLE: OnceLock<Vec<Variable>> = OnceLock::new();
    TABLE.get_or_init(build)
}

/// The variable with value reference `vr`, if any.
pub fn by_reference(vr: u32) -> Option<&'static Variable> {
    let table = variables();
    let index = match vr {
        v if v < OUTPUT_BASE => (v - INPUT_BASE) as usize,
        v if v < PARAMETER_BASE => INPUTS.len() + (v - OUTPUT_BASE) as usize,
        v => INPUTS.len() + OUTPUTS.len() + (v - PARAMETER_BASE) as usize,
    };
    table.get(index).filter(|var| var.value_reference == vr)
}

/// The FMU's defaults: the library defaults with `input_source = host`.
pub fn fmu_defaults() -> Params {
    Params {
        input_source: crate::params::InputSource::Host,
        ..Params::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_are_unique_and_found() {
        let table = variables();
        for var in table {
            assert_eq!(by_reference(var.value_reference).map(|v| v.name), Some(var.name));
        }
        let mut names: Vec<&str> = table.iter().map(|v| v.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), table.len());
        assert!(by_reference(6).is_none() && by_reference(99).is_none() && by_reference(5000).is_none());
    }
}
