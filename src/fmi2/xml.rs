//! The model description (`modelDescription.xml`, FMI 2.0 section 2.2), produced from the
//! variable table; the GUID is a hash of everything else in it.
//!
//! Written by hand rather than with an XML crate: the file is write-only here (never parsed),
//! about 60 lines of fixed element order that the FMI schema prescribes, and its bytes are
//! compared with the committed copy (`tests/it/model_description.rs`); `fmi-schema`, the one
//! crate that models FMI 2 descriptions, writes element orders and empty lists that fail the
//! schema. Every attribute value goes through `escape`.

use super::variables::{variables, Causality, Role, VarType, Variability};
use crate::params::{ParamKind, ParamValue, PARAMETERS};
use std::fmt::Write;

/// The FMU's model identifier (the shared library's name).
pub const MODEL_IDENTIFIER: &str = "hipwear";

/// Display units: (unit, display unit, factor), `display = factor * value`.
const DISPLAY_UNITS: &[(&str, &str, f64)] = &[
    ("rad", "deg", 180.0 / std::f64::consts::PI),
    ("m", "mm", 1e3),
    ("Pa", "MPa", 1e-6),
];

/// The log categories the FMU honours (`fmi2SetDebugLogging`).
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "impacts, edge loading and other model events"),
    ("logStatusWarning", "calls that return fmi2Warning"),
    ("logStatusDiscard", "calls that return fmi2Discard"),
    ("logStatusError", "calls that return fmi2Error"),
    ("logStatusFatal", "calls that return fmi2Fatal"),
    ("logAll", "every message"),
];

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Continuous => "continuous",
        Variability::Discrete => "discrete",
    }
}

fn body(guid: &str) -> String {
    let defaults = super::variables::fmu_defaults();
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="hipwear" guid="{guid}" description="Wear and creep of a metal-on-polyethylene hip implant (Askari and Andersen 2019)" generationTool="hipwear {}" version="{}" variableNamingConvention="flat">"#,
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );
    let mut units: Vec<&str> = variables().iter().map(|v| v.unit).filter(|u| !u.is_empty()).collect();
    units.sort_unstable();
    units.dedup();
    let _ = writeln!(x, "  <UnitDefinitions>");
    for unit in units {
        match DISPLAY_UNITS.iter().find(|(u, _, _)| *u == unit) {
            Some((_, display, factor)) => {
                let _ = writeln!(
                    x,
                    r#"    <Unit name="{}"><DisplayUnit name="{display}" factor="{factor:?}"/></Unit>"#,
                    escape(unit)
                );
            }
            None => {
                let _ = writeln!(x, r#"    <Unit name="{}"/>"#, escape(unit));
            }
        }
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
    let _ = writeln!(x, "  <TypeDefinitions>");
    for spec in PARAMETERS {
        if let ParamKind::Enumeration { type_name, items } = spec.kind {
            let _ = writeln!(x, r#"    <SimpleType name="{type_name}"><Enumeration>"#);
            for (k, (name, description)) in items().iter().enumerate() {
                let _ = writeln!(
                    x,
                    r#"      <Item name="{name}" value="{}" description="{}"/>"#,
                    k + 1,
                    escape(description)
                );
            }
            let _ = writeln!(x, "    </Enumeration></SimpleType>");
        }
    }
    let _ = writeln!(x, "  </TypeDefinitions>");
    let _ = writeln!(x, "  <LogCategories>");
    for (name, description) in LOG_CATEGORIES {
        let _ = writeln!(x, r#"    <Category name="{name}" description="{description}"/>"#);
    }
    let _ = writeln!(x, "  </LogCategories>");
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0" stopTime="1.1" stepSize="0.001"/>"#
    );
    let _ = writeln!(x, "  <ModelVariables>");
    let mut outputs = Vec::new();
    for (index, var) in variables().iter().enumerate() {
        let initial = match var.causality {
            Causality::Parameter => r#" initial="exact""#,
            Causality::Output => r#" initial="calculated""#,
            Causality::Input => "",
        };
        let _ = writeln!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{}" variability="{}"{initial}>"#,
            var.name,
            var.value_reference,
            escape(var.description),
            causality(var.causality),
            variability(var.variability)
        );
        let start = match var.role {
            Role::Parameter(spec) => Some(match (spec.get)(&defaults) {
                ParamValue::Real(v) => format!("{v:?}"),
                ParamValue::Integer(i) => i.to_string(),
                ParamValue::Enum(i) => (i + 1).to_string(),
                ParamValue::Text(s) => escape(&s),
            }),
            Role::Input(_) => Some("0.0".to_string()),
            Role::Output(_) => {
                outputs.push(index + 1);
                None
            }
        };
        let start = start.map(|s| format!(r#" start="{s}""#)).unwrap_or_default();
        let unit = if var.unit.is_empty() {
            String::new()
        } else {
            format!(r#" unit="{}""#, escape(var.unit))
        };
        let display = var
            .display_unit
            .map(|d| format!(r#" displayUnit="{d}""#))
            .unwrap_or_default();
        let element = match var.ty {
            VarType::Real => format!("<Real{unit}{display}{start}/>"),
            VarType::Integer => format!("<Integer{start}/>"),
            VarType::Boolean => format!("<Boolean{start}/>"),
            VarType::String => format!("<String{start}/>"),
            VarType::Enumeration(name) => format!(r#"<Enumeration declaredType="{name}"{start}/>"#),
        };
        let _ = writeln!(x, "      {element}");
        let _ = writeln!(x, "    </ScalarVariable>");
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    let _ = writeln!(x, "    <Outputs>");
    for index in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{index}"/>"#);
    }
    let _ = writeln!(x, "    </Outputs>");
    let _ = writeln!(x, "    <InitialUnknowns>");
    for index in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{index}"/>"#);
    }
    let _ = writeln!(x, "    </InitialUnknowns>");
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

/// FNV-1a, 64 bits, from a given offset basis.
fn fnv1a(bytes: &[u8], basis: u64) -> u64 {
    bytes
        .iter()
        .fold(basis, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3))
}

/// The GUID: a 128-bit hash of the model description without its GUID, as `{8-4-4-4-12}`.
pub fn guid() -> &'static str {
    static GUID: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    GUID.get_or_init(|| {
        let text = body("");
        let a = fnv1a(text.as_bytes(), 0xcbf2_9ce4_8422_2325);
        let b = fnv1a(text.as_bytes(), 0x8422_2325_cbf2_9ce4);
        let hex = format!("{a:016x}{b:016x}");
        format!(
            "{{{}-{}-{}-{}-{}}}",
            &hex[0..8],
            &hex[8..12],
            &hex[12..16],
            &hex[16..20],
            &hex[20..32]
        )
    })
}

/// The complete `modelDescription.xml`.
pub fn model_description() -> String {
    body(guid())
}
