//! The parameter table: one row per parameter with its name, SI unit, display unit, kind and
//! accessors. `--set`, `hipwear describe` and the FMU's variable table are built from it.

use super::choices::*;
use super::Params;

/// The value type of a parameter.
#[derive(Debug, Clone, Copy)]
pub enum ParamKind {
    /// A real number in the SI unit of the row.
    Real,
    /// An integer.
    Integer,
    /// An enumeration: its type name and its items' (name, description).
    Enumeration {
        /// Type name, e.g. `Side`.
        type_name: &'static str,
        /// Items in order (FMI values 1, 2, ...).
        items: fn() -> Vec<(&'static str, &'static str)>,
    },
    /// Free text.
    Text,
}

/// A parameter value, as the table's accessors pass it.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// A real number in SI units.
    Real(f64),
    /// An integer.
    Integer(i64),
    /// An enumeration item, zero-based.
    Enum(usize),
    /// Text.
    Text(String),
}

/// One row of the parameter table.
#[derive(Clone, Copy)]
pub struct ParamSpec {
    /// The name (docs/interface.md).
    pub name: &'static str,
    /// SI unit ("" for dimensionless).
    pub unit: &'static str,
    /// Display unit for users (deg, mm, MPa), if different from the SI unit.
    pub display_unit: Option<&'static str>,
    /// Value type.
    pub kind: ParamKind,
    /// Whether an FMU host may change it during stepping.
    pub tunable: bool,
    /// One line describing it.
    pub description: &'static str,
    /// Reads the value.
    pub get: fn(&Params) -> ParamValue,
    /// Writes the value (the kind is checked; the range is checked by `Params::validate`).
    pub set: fn(&mut Params, ParamValue) -> Result<(), String>,
}

fn items<C: Choice>() -> Vec<(&'static str, &'static str)> {
    C::ALL.iter().map(|c| (c.name(), c.description())).collect()
}

fn wrong_kind(name: &str) -> String {
    format!("parameter `{name}` was given a value of the wrong type")
}

macro_rules! real {
    ($field:ident, $unit:literal, $display:expr, $tunable:expr, $desc:literal) => {
        ParamSpec {
            name: stringify!($field),
            unit: $unit,
            display_unit: $display,
            kind: ParamKind::Real,
            tunable: $tunable,
            description: $desc,
            get: |p| ParamValue::Real(p.$field),
            set: |p, v| match v {
                ParamValue::Real(x) => {
                    p.$field = x;
                    Ok(())
                }
                _ => Err(wrong_kind(stringify!($field))),
            },
        }
    };
}

macro_rules! integer {
    ($field:ident, $desc:literal) => {
        ParamSpec {
            name: stringify!($field),
            unit: "",
            display_unit: None,
            kind: ParamKind::Integer,
            tunable: false,
            description: $desc,
            get: |p| ParamValue::Integer(i64::from(p.$field)),
            set: |p, v| match v {
                ParamValue::Integer(x) => {
                    p.$field = u32::try_from(x).map_err(|_| {
                        format!(
                            "parameter `{}` = {x} does not fit an unsigned 32-bit integer",
                            stringify!($field)
                        )
                    })?;
                    Ok(())
                }
                _ => Err(wrong_kind(stringify!($field))),
            },
        }
    };
}

macro_rules! choice {
    ($field:ident, $ty:ty, $desc:literal) => {
        ParamSpec {
            name: stringify!($field),
            unit: "",
            display_unit: None,
            kind: ParamKind::Enumeration {
                type_name: <$ty as Choice>::TYPE_NAME,
                items: items::<$ty>,
            },
            tunable: false,
            description: $desc,
            get: |p| ParamValue::Enum(p.$field.index()),
            set: |p, v| match v {
                ParamValue::Enum(i) => {
                    p.$field = <$ty as Choice>::from_index(i)
                        .ok_or_else(|| format!("parameter `{}` has no item number {}", stringify!($field), i + 1))?;
                    Ok(())
                }
                _ => Err(wrong_kind(stringify!($field))),
            },
        }
    };
}

const DEG: Option<&str> = Some("deg");
const MM: Option<&str> = Some("mm");
const MPA: Option<&str> = Some("MPa");

/// Every parameter, in the order of docs/interface.md.
pub const PARAMETERS: &[ParamSpec] = &[
    real!(head_diameter, "m", MM, false, "femoral head diameter 2 R_h"),
    real!(radial_clearance, "m", MM, false, "radial clearance c = R_c - R_h"),
    real!(
        liner_thickness,
        "m",
        MM,
        false,
        "polyethylene liner thickness Gamma (Eq. 8)"
    ),
    real!(
        liner_youngs_modulus,
        "Pa",
        MPA,
        false,
        "Young's modulus E of the liner (Eq. 8)"
    ),
    real!(
        liner_poisson_ratio,
        "",
        None,
        false,
        "Poisson ratio nu of the liner (Eq. 8)"
    ),
    real!(
        head_density,
        "kg/m3",
        None,
        false,
        "density of the femoral head (its mass in Eq. 35)"
    ),
    real!(
        restitution_coefficient,
        "",
        None,
        false,
        "coefficient of restitution c_e (Eq. 17)"
    ),
    real!(
        reference_impact_speed,
        "m/s",
        None,
        false,
        "floor of the captured impact speed v_imp (Eq. 20)"
    ),
    real!(
        friction_coefficient,
        "",
        None,
        false,
        "Coulomb friction coefficient mu (0 in the paper)"
    ),
    real!(cup_inclination, "rad", DEG, false, "radiographic cup inclination RI"),
    real!(cup_anteversion, "rad", DEG, false, "radiographic cup anteversion RA"),
    real!(
        cup_opening_angle,
        "rad",
        DEG,
        false,
        "polar extent of the bearing surface about the cup pole"
    ),
    choice!(side, Side, "which hip: a left hip is mirrored Z -> -Z"),
    real!(
        gravity,
        "m/s2",
        None,
        false,
        "gravitational acceleration along -Y (0: off)"
    ),
    choice!(load_convention, LoadConvention, "sign convention of the load input"),
    choice!(load_frame, LoadFrame, "frame of the load input"),
    real!(
        body_mass,
        "kg",
        None,
        false,
        "body mass (BW = body_mass * 9.81 N for %BW loads)"
    ),
    choice!(input_source, InputSource, "where loads and angles come from"),
    real!(
        accuracy,
        "",
        None,
        false,
        "relative error target of the summary figures; chooses the grid when mesh_resolution and wear_sample_interval are 0"
    ),
    integer!(
        mesh_resolution,
        "mesh resolution rho: polar and azimuthal steps of pi/rho (0: chosen from accuracy)"
    ),
    real!(
        wear_sample_interval,
        "s",
        None,
        false,
        "interval between wear samples dt_w (0: chosen from accuracy)"
    ),
    real!(
        relative_tolerance,
        "",
        None,
        false,
        "relative tolerance of the RK 4(5) error control"
    ),
    real!(min_step, "s", None, false, "failure threshold of the integration step"),
    real!(max_step, "s", None, false, "largest integration step"),
    choice!(initial_state, InitialState, "how the head starts"),
    choice!(wear_law, WearLaw, "the selected wear factor law"),
    real!(
        constant_wear_factor,
        "m3/(N.m)",
        None,
        false,
        "wear factor of the constant law"
    ),
    choice!(
        sliding_model,
        SlidingModel,
        "how sliding distance is attributed to elements"
    ),
    choice!(
        cross_shear_model,
        CrossShearModel,
        "where the cross-shear ratio is evaluated"
    ),
    real!(cycles_per_year, "1/yr", None, true, "gait cycles per year of service"),
    real!(cycle_period, "s", None, true, "period of one gait cycle"),
    integer!(service_years, "years of service to predict"),
    integer!(
        geometry_update_cycles,
        "largest number of cycles between updates of the cup surface by its wear and creep (0: never, the paper's method; else 1000 to 1e7, CLI only)"
    ),
    real!(
        contact_pressure_warning,
        "Pa",
        MPA,
        false,
        "peak pressure above which a warning is logged once per episode"
    ),
    real!(
        contact_pressure_limit,
        "Pa",
        MPA,
        false,
        "peak pressure above which a step is discarded"
    ),
    real!(
        max_penetration_fraction,
        "",
        None,
        false,
        "largest penetration as a share of the liner thickness"
    ),
    real!(
        dislocation_force_threshold,
        "N",
        None,
        false,
        "contact force below which leaving the cup is no dislocation"
    ),
    ParamSpec {
        name: "results_dir",
        unit: "",
        display_unit: None,
        kind: ParamKind::Text,
        tunable: false,
        description: "folder for summary.json and maps.csv, written at the end of an FMU run (\"\": none)",
        get: |p| ParamValue::Text(p.results_dir.clone()),
        set: |p, v| match v {
            ParamValue::Text(s) => {
                p.results_dir = s;
                Ok(())
            }
            _ => Err(wrong_kind("results_dir")),
        },
    },
];

/// How a unit suffix converts to SI: a power of ten (applied exactly, by shifting the decimal
/// exponent, so that `80um` is the same number as `80e-6`) or a factor.
#[derive(Clone, Copy)]
enum Conversion {
    Decimal(i32),
    Factor(f64),
}

/// Unit suffixes accepted on the command line: (suffix, SI unit it converts to, conversion).
const SUFFIXES: &[(&str, &str, Conversion)] = &[
    ("deg", "rad", Conversion::Factor(std::f64::consts::PI / 180.0)),
    ("rad", "rad", Conversion::Decimal(0)),
    ("GPa", "Pa", Conversion::Decimal(9)),
    ("MPa", "Pa", Conversion::Decimal(6)),
    ("kPa", "Pa", Conversion::Decimal(3)),
    ("Pa", "Pa", Conversion::Decimal(0)),
    ("mm", "m", Conversion::Decimal(-3)),
    ("um", "m", Conversion::Decimal(-6)),
    ("µm", "m", Conversion::Decimal(-6)),
    ("m", "m", Conversion::Decimal(0)),
    ("ms", "s", Conversion::Decimal(-3)),
    ("s", "s", Conversion::Decimal(0)),
    ("N", "N", Conversion::Decimal(0)),
    ("kg", "kg", Conversion::Decimal(0)),
];

impl ParamSpec {
    /// The row named `name`, if any.
    pub fn find(name: &str) -> Option<&'static ParamSpec> {
        PARAMETERS.iter().find(|s| s.name == name)
    }

    /// "unknown parameter `x`; did you mean ...?" with the closest valid names.
    pub fn unknown_name_message(name: &str) -> String {
        let mut scored: Vec<(usize, &str)> = PARAMETERS
            .iter()
            .map(|s| (edit_distance(name, s.name), s.name))
            .collect();
        scored.sort();
        let close: Vec<&str> = scored
            .iter()
            .filter(|(d, n)| *d <= 3 || n.contains(name))
            .take(3)
            .map(|(_, n)| *n)
            .collect();
        if close.is_empty() {
            format!("unknown parameter `{name}`; `hipwear describe` lists them all")
        } else {
            format!("unknown parameter `{name}`; did you mean {}?", close.join(", "))
        }
    }

    /// Parses user text for this parameter: a number with an optional unit suffix matching
    /// the SI unit (`45deg`, `28mm`, `80um`, `0.5GPa`), an integer, or an item name.
    pub fn parse(&self, text: &str) -> Result<ParamValue, String> {
        let text = text.trim();
        match self.kind {
            ParamKind::Real => parse_real(self.name, self.unit, text).map(ParamValue::Real),
            ParamKind::Integer => text
                .parse::<i64>()
                .map(ParamValue::Integer)
                .map_err(|_| format!("parameter `{}` needs an integer, not `{text}`", self.name)),
            ParamKind::Enumeration { items, .. } => {
                let list = items();
                list.iter()
                    .position(|(n, _)| *n == text)
                    .map(ParamValue::Enum)
                    .ok_or_else(|| {
                        let names: Vec<&str> = list.iter().map(|(n, _)| *n).collect();
                        format!(
                            "parameter `{}` has no item `{text}`; it takes one of {}",
                            self.name,
                            names.join(", ")
                        )
                    })
            }
            ParamKind::Text => Ok(ParamValue::Text(text.to_string())),
        }
    }

    /// Writes `value` into `params`.
    pub fn set(&self, params: &mut Params, value: ParamValue) -> Result<(), String> {
        (self.set)(params, value)
    }

    /// The value as users write it (SI number, integer or item name).
    pub fn format(&self, params: &Params) -> String {
        match ((self.get)(params), self.kind) {
            (ParamValue::Real(x), _) => format!("{x}"),
            (ParamValue::Integer(i), _) => i.to_string(),
            (ParamValue::Enum(i), ParamKind::Enumeration { items, .. }) => {
                items().get(i).map(|(n, _)| n.to_string()).unwrap_or_default()
            }
            (ParamValue::Enum(i), _) => i.to_string(),
            (ParamValue::Text(s), _) => format!("{s:?}"),
        }
    }
}

fn parse_real(name: &str, unit: &str, text: &str) -> Result<f64, String> {
    if let Ok(x) = text.parse::<f64>() {
        return finite(name, text, x);
    }
    for (suffix, si, conversion) in SUFFIXES {
        if let Some(number) = text.strip_suffix(suffix).map(str::trim) {
            let Ok(x) = number.parse::<f64>() else { continue };
            if *si != unit {
                return Err(format!(
                    "parameter `{name}` is in {}, so `{text}` has the wrong unit",
                    if unit.is_empty() { "no unit" } else { unit }
                ));
            }
            let value = match conversion {
                Conversion::Factor(f) => x * f,
                Conversion::Decimal(k) => shift_decimal(number, *k).unwrap_or(x * 10f64.powi(*k)),
            };
            return finite(name, text, value);
        }
    }
    Err(format!("parameter `{name}` needs a number, not `{text}`"))
}

/// `number` times 10^k, parsed as one decimal literal (`80` and -6 give `80e-6`).
fn shift_decimal(number: &str, k: i32) -> Option<f64> {
    let (mantissa, exponent) = match number.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().ok()?),
        None => (number, 0),
    };
    format!("{mantissa}e{}", exponent + k).parse().ok()
}

fn finite(name: &str, text: &str, x: f64) -> Result<f64, String> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("parameter `{name}` needs a finite number, not `{text}`"))
    }
}

/// Levenshtein distance between two names (for "did you mean").
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut previous = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous + usize::from(ca != *cb);
            previous = row[j + 1];
            row[j + 1] = substitution.min(row[j] + 1).min(previous + 1);
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_covers_every_field_and_round_trips() {
        let json = serde_json::to_value(Params::default()).unwrap();
        let fields = json.as_object().unwrap();
        assert_eq!(fields.len(), PARAMETERS.len());
        for spec in PARAMETERS {
            assert!(fields.contains_key(spec.name), "{} missing from Params", spec.name);
            let mut p = Params::default();
            let v = (spec.get)(&p);
            spec.set(&mut p, v).unwrap();
            assert_eq!(p, Params::default());
        }
    }

    #[test]
    fn wrong_units_are_rejected() {
        let spec = ParamSpec::find("head_diameter").unwrap();
        assert!(spec.parse("45deg").unwrap_err().contains("wrong unit"));
        assert!(spec.parse("nan").is_err());
        assert_eq!(spec.parse("28mm").unwrap(), ParamValue::Real(0.028));
        let clearance = ParamSpec::find("radial_clearance").unwrap();
        assert_eq!(clearance.parse("80um").unwrap(), ParamValue::Real(80e-6));
        assert_eq!(clearance.parse("8e1um").unwrap(), ParamValue::Real(80e-6));
        assert_eq!(
            ParamSpec::find("liner_youngs_modulus")
                .unwrap()
                .parse("0.5GPa")
                .unwrap(),
            ParamValue::Real(0.5e9)
        );
    }

    #[test]
    fn edit_distance_counts_edits() {
        assert_eq!(edit_distance("side", "side"), 0);
        assert_eq!(edit_distance("sied", "side"), 2);
        assert_eq!(edit_distance("", "abc"), 3);
    }
}
