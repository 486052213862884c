//! Value access by reference (`fmi2GetXXX`, `fmi2SetXXX`), input derivatives, status queries
//! and the serialized FMU state, in safe Rust on [`Instance`].

use super::instance::Instance;
use super::state::{allowed, FmiState, Status};
use super::variables::{by_reference, DamageOutput, NowOutput, Output, Role, VarType, Variable};
use crate::gait::host::MAX_INPUT_ORDER;
use crate::model::{HipModel, Outputs};
use crate::params::{ParamValue, WearLaw};
use crate::surface::damage::law_index;
use crate::surface::DamageFigures;

/// `fmi2StatusKind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatusKind {
    /// `fmi2DoStepStatus`.
    DoStep,
    /// `fmi2PendingStatus`.
    Pending,
    /// `fmi2LastSuccessfulTime`.
    LastSuccessfulTime,
    /// `fmi2Terminated`.
    Terminated,
}

impl StatusKind {
    /// The kind of a C `fmi2StatusKind` value.
    pub fn from_raw(raw: u32) -> Option<StatusKind> {
        match raw {
            0 => Some(StatusKind::DoStep),
            1 => Some(StatusKind::Pending),
            2 => Some(StatusKind::LastSuccessfulTime),
            3 => Some(StatusKind::Terminated),
            _ => None,
        }
    }
}

/// A value read from the instance.
enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    Text(String),
}

/// The family of get and set functions a call came through (`fmi2GetReal`, ...).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Access {
    /// `fmi2GetReal`, `fmi2SetReal`, input derivatives.
    Real,
    /// `fmi2GetInteger`, `fmi2SetInteger` (and enumerations).
    Integer,
    /// `fmi2GetBoolean`, `fmi2SetBoolean`.
    Boolean,
    /// `fmi2GetString`, `fmi2SetString`.
    String,
}

impl Access {
    /// The FMI type name, for messages.
    fn name(self) -> &'static str {
        match self {
            Access::Real => "Real",
            Access::Integer => "Integer",
            Access::Boolean => "Boolean",
            Access::String => "String",
        }
    }
}

fn type_name(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
        VarType::Enumeration(_) => "Enumeration",
    }
}

/// Whether a variable of type `ty` is read and written through the functions of `access`
/// (an enumeration through the Integer ones, FMI 2.0 section 2.2.7).
fn accessed_as(ty: VarType, access: Access) -> bool {
    match ty {
        VarType::Real => access == Access::Real,
        VarType::Integer | VarType::Enumeration(_) => access == Access::Integer,
        VarType::Boolean => access == Access::Boolean,
        VarType::String => access == Access::String,
    }
}

impl Instance {
    fn lookup(&mut self, function: &str, access: Access, vr: u32) -> Result<&'static Variable, Status> {
        match by_reference(vr) {
            Some(var) if accessed_as(var.ty, access) => Ok(var),
            Some(var) => Err(self.fail(
                Status::Error,
                &format!(
                    "{function}: value reference {vr} is `{}`, a {} variable, not {}",
                    var.name,
                    type_name(var.ty),
                    access.name()
                ),
            )),
            None => Err(self.fail(Status::Error, &format!("{function}: unknown value reference {vr}"))),
        }
    }

    /// The model, built from the current settings if initialization mode changed them.
    fn ensure_model(&mut self, function: &str) -> Result<&HipModel, Status> {
        if self.current.model.is_none() {
            if let Err(text) = self.build_model() {
                return Err(self.fail(Status::Error, &format!("{function}: {text}")));
            }
        }
        Ok(self.current.model.as_ref().expect("built above"))
    }

    fn damage(&mut self) -> DamageFigures {
        let model = self.current.model.as_mut().expect("outputs need a model");
        model.apply_pending_samples();
        let model = &*model;
        let key = (model.time(), model.stats().samples);
        match self.damage_cache {
            Some((t, n, d)) if (t, n) == key => d,
            _ => {
                let d = model.selected_law_damage();
                self.damage_cache = Some((key.0, key.1, d));
                d
            }
        }
    }

    /// The value of `output`; `now` holds the instantaneous outputs once one is read, so that
    /// one get call computes them once (a contact evaluation each).
    fn output(&mut self, function: &str, output: Output, now: &mut Option<Outputs>) -> Result<Value, Status> {
        let model = self.ensure_model(function)?;
        match output {
            Output::Now(which) => Ok({
                let o = now.get_or_insert_with(|| model.outputs());
                match which {
                    NowOutput::ContactForceX => Value::Real(o.contact_force.x),
                    NowOutput::ContactForceY => Value::Real(o.contact_force.y),
                    NowOutput::ContactForceZ => Value::Real(o.contact_force.z),
                    NowOutput::ContactForce => Value::Real(o.contact_force_magnitude),
                    NowOutput::Penetration => Value::Real(o.penetration),
                    NowOutput::EccentricityX => Value::Real(o.eccentricity.x),
                    NowOutput::EccentricityY => Value::Real(o.eccentricity.y),
                    NowOutput::EccentricityZ => Value::Real(o.eccentricity.z),
                    NowOutput::ContactPressureMax => Value::Real(o.contact_pressure_max),
                    NowOutput::ContactRadius => Value::Real(o.contact_radius),
                    NowOutput::ContactHalfAngle => Value::Real(o.contact_half_angle),
                    NowOutput::SlidingSpeed => Value::Real(o.sliding_speed),
                    NowOutput::FrictionMomentX => Value::Real(o.friction_moment.x),
                    NowOutput::FrictionMomentY => Value::Real(o.friction_moment.y),
                    NowOutput::FrictionMomentZ => Value::Real(o.friction_moment.z),
                    NowOutput::SlidingDistance => Value::Real(o.sliding_distance),
                    NowOutput::InContact => Value::Boolean(o.in_contact),
                    NowOutput::EdgeLoading => Value::Boolean(o.edge_loading),
                }
            }),
            Output::Damage(damage) => {
                let law = law_index(model.params().wear_law);
                let year_factor = model.damage_settings().year_factor;
                let d = self.damage();
                let per_run = |annual: f64| if year_factor > 0.0 { annual / year_factor } else { 0.0 };
                Ok(Value::Real(match damage {
                    DamageOutput::WearDepthMax => per_run(d.linear_wear[law]),
                    DamageOutput::WearVolume => per_run(d.volumetric_wear[law]),
                    DamageOutput::AnnualWearDepth => d.linear_wear[law],
                    DamageOutput::AnnualWearVolume => d.volumetric_wear[law],
                    DamageOutput::AnnualCreepDepth => d.creep_max,
                    DamageOutput::AnnualTotalPenetration => d.total_penetration_max,
                    DamageOutput::CrossShearRatio => d.cross_shear,
                    DamageOutput::PmoAngle => d.pmo_angle,
                    DamageOutput::WearFactor => d.wear_factor,
                    DamageOutput::MeanPressureMax => d.mean_pressure_max,
                }))
            }
        }
    }

    /// The value of the variable `vr` (see [`Instance::output`] for `now`).
    fn read(&mut self, function: &str, access: Access, vr: u32, now: &mut Option<Outputs>) -> Result<Value, Status> {
        let var = self.lookup(function, access, vr)?;
        match var.role {
            Role::Input(k) => Ok(Value::Real(self.current.inputs[k])),
            Role::Output(o) => self.output(function, o, now),
            // Once the model exists, its parameters: the values it uses (a grid chosen from
            // `accuracy` written in, a host's tolerance in relative_tolerance).
            Role::Parameter(spec) => Ok(
                match (spec.get)(self.current.model.as_ref().map_or(&self.current.params, |m| m.params())) {
                    ParamValue::Real(x) => Value::Real(x),
                    ParamValue::Integer(i) => Value::Integer(i32::try_from(i).unwrap_or(i32::MAX)),
                    ParamValue::Enum(i) => Value::Integer(i as i32 + 1),
                    ParamValue::Text(s) => Value::Text(s),
                },
            ),
        }
    }

    /// `fmi2GetReal`, `fmi2GetInteger`, `fmi2GetBoolean`: reads each reference with `store`.
    fn get_each(&mut self, function: &str, access: Access, vrs: &[u32], mut store: impl FnMut(usize, Value)) -> Status {
        if let Err(s) = self.check_state(function, allowed::GET) {
            return s;
        }
        #[cfg(feature = "test-hooks")]
        self.maybe_panic();
        let mut now = None;
        for (k, vr) in vrs.iter().enumerate() {
            match self.read(function, access, *vr, &mut now) {
                Ok(v) => store(k, v),
                Err(s) => return s,
            }
        }
        Status::Ok
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        self.get_each("fmi2GetReal", Access::Real, vrs, |k, v| {
            if let Value::Real(x) = v {
                values[k] = x;
            }
        })
    }

    /// `fmi2GetInteger` (integers and enumerations, items numbered from 1).
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Status {
        self.get_each("fmi2GetInteger", Access::Integer, vrs, |k, v| {
            if let Value::Integer(x) = v {
                values[k] = x;
            }
        })
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Status {
        self.get_each("fmi2GetBoolean", Access::Boolean, vrs, |k, v| {
            if let Value::Boolean(x) = v {
                values[k] = x;
            }
        })
    }

    /// `fmi2GetString`: the texts stay valid until the next call on this instance.
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<&[std::ffi::CString], Status> {
        let mut texts = Vec::with_capacity(vrs.len());
        let status = self.get_each("fmi2GetString", Access::String, vrs, |_, v| {
            if let Value::Text(s) = v {
                texts.push(std::ffi::CString::new(s.replace('\0', "")).unwrap_or_default());
            }
        });
        if status != Status::Ok {
            return Err(status);
        }
        self.strings = texts;
        Ok(&self.strings)
    }

    fn write(&mut self, function: &str, access: Access, vr: u32, value: ParamValue) -> Result<(), Status> {
        let var = self.lookup(function, access, vr)?;
        let state = self.current.state;
        if let ParamValue::Real(x) = value {
            if !x.is_finite() {
                return Err(self.fail(
                    Status::Error,
                    &format!("{function}: `{}` = {x} is not a finite number", var.name),
                ));
            }
        }
        match var.role {
            Role::Output(_) => Err(self.fail(
                Status::Error,
                &format!("{function}: `{}` is an output and cannot be set", var.name),
            )),
            Role::Input(k) => {
                if let ParamValue::Real(x) = value {
                    self.current.inputs[k] = x;
                }
                if state == FmiState::InitializationMode {
                    self.current.model = None;
                }
                Ok(())
            }
            Role::Parameter(spec) if state == FmiState::StepComplete => {
                if !spec.tunable {
                    let text = format!(
                        "{function}: `{}` is a fixed parameter and cannot be changed after initialization",
                        spec.name
                    );
                    return Err(self.fail(Status::Error, &text));
                }
                let mut params = self.current.params.clone();
                spec.set(&mut params, value)
                    .map_err(|e| self.fail(Status::Error, &format!("{function}: {e}")))?;
                let model = self.current.model.as_mut().expect("stepping has a model");
                set_tunables(model, &params).map_err(|e| self.fail(Status::Error, &format!("{function}: {e}")))?;
                self.current.params = params;
                self.damage_cache = None;
                Ok(())
            }
            Role::Parameter(spec) => {
                let value = match (value, spec.kind) {
                    (ParamValue::Integer(i), crate::params::ParamKind::Enumeration { items, .. }) => {
                        let n = items().len() as i64;
                        if !(1..=n).contains(&i) {
                            let text = format!(
                                "{function}: `{}` = {i} is no item of its enumeration (1 to {n})",
                                spec.name
                            );
                            return Err(self.fail(Status::Error, &text));
                        }
                        ParamValue::Enum((i - 1) as usize)
                    }
                    (v, _) => v,
                };
                let mut params = self.current.params.clone();
                spec.set(&mut params, value)
                    .map_err(|e| self.fail(Status::Error, &format!("{function}: {e}")))?;
                self.current.params = params;
                self.current.model = None;
                Ok(())
            }
        }
    }

    /// Writes `value(k)` to `vrs[k]`, all of them or none: where one is refused, the inputs
    /// and parameters the call had written get back the values they held before it (the
    /// parameters are copied once, when the call first reaches one, so that setting inputs
    /// copies nothing).
    fn set_each(&mut self, function: &str, access: Access, vrs: &[u32], value: impl Fn(usize) -> ParamValue) -> Status {
        if let Err(s) = self.check_state(function, allowed::SET) {
            return s;
        }
        #[cfg(feature = "test-hooks")]
        self.maybe_panic();
        let inputs_before = self.current.inputs;
        let mut params_before = None;
        for (k, vr) in vrs.iter().enumerate() {
            let is_parameter = by_reference(*vr).is_some_and(|v| matches!(v.role, Role::Parameter(_)));
            if is_parameter && params_before.is_none() {
                params_before = Some(self.current.params.clone());
            }
            if let Err(s) = self.write(function, access, *vr, value(k)) {
                self.undo_writes(inputs_before, params_before);
                return s;
            }
        }
        Status::Ok
    }

    /// Puts back the inputs and, where a set call had reached a parameter, the parameters
    /// held before the call, also in a stepping model (whose tunable parameters the call may
    /// have changed).
    fn undo_writes(&mut self, inputs: [f64; 6], params: Option<crate::params::Params>) {
        self.current.inputs = inputs;
        let Some(params) = params else { return };
        if let Some(model) = self.current.model.as_mut() {
            // The values held before the call passed the same validation then.
            let restored = set_tunables(model, &params);
            debug_assert!(restored.is_ok(), "a parameter held before a set call is refused");
        }
        self.current.params = params;
        self.damage_cache = None;
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.set_each("fmi2SetReal", Access::Real, vrs, |k| ParamValue::Real(values[k]))
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        self.set_each("fmi2SetInteger", Access::Integer, vrs, |k| {
            ParamValue::Integer(i64::from(values[k]))
        })
    }

    /// `fmi2SetBoolean`: the FMU has no Boolean inputs or parameters.
    pub fn set_boolean(&mut self, vrs: &[u32], _values: &[bool]) -> Status {
        self.set_each("fmi2SetBoolean", Access::Boolean, vrs, |_| ParamValue::Integer(0))
    }

    /// `fmi2SetString`.
    pub fn set_string(&mut self, vrs: &[u32], values: &[String]) -> Status {
        self.set_each("fmi2SetString", Access::String, vrs, |k| {
            ParamValue::Text(values[k].clone())
        })
    }

    /// `fmi2SetRealInputDerivatives`: time derivatives of inputs, orders 1 to
    /// [`MAX_INPUT_ORDER`], for the next step.
    pub fn set_real_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Status {
        const NAME: &str = "fmi2SetRealInputDerivatives";
        if let Err(s) = self.check_state(NAME, allowed::SET) {
            return s;
        }
        // All or none: the derivatives are written once every value passed.
        let mut derivatives = self.current.input_derivatives;
        for (k, vr) in vrs.iter().enumerate() {
            let var = match self.lookup(NAME, Access::Real, *vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            let Role::Input(index) = var.role else {
                return self.fail(Status::Error, &format!("{NAME}: `{}` is not an input", var.name));
            };
            let Some(order) = usize::try_from(orders[k])
                .ok()
                .filter(|o| (1..=MAX_INPUT_ORDER).contains(o))
            else {
                let text = format!(
                    "{NAME}: derivative order {} of `{}` is not supported (orders 1 to {MAX_INPUT_ORDER})",
                    orders[k], var.name
                );
                return self.fail(Status::Error, &text);
            };
            if !values[k].is_finite() {
                return self.fail(
                    Status::Error,
                    &format!("{NAME}: the derivative of `{}` = {} is not finite", var.name, values[k]),
                );
            }
            derivatives[index][order - 1] = Some(values[k]);
        }
        self.current.input_derivatives = derivatives;
        Status::Ok
    }

    /// `fmi2GetStatus`: no step is ever pending, so `fmi2DoStepStatus` has nothing to report.
    pub fn get_status(&mut self, kind: Option<StatusKind>) -> Result<Status, Status> {
        self.check_state("fmi2GetStatus", allowed::STATUS)?;
        let _ = kind;
        Err(self.discard_status(
            "fmi2GetStatus",
            "fmi2DoStep never returns fmi2Pending, so there is no asynchronous step status",
        ))
    }

    fn discard_status(&self, function: &str, why: &str) -> Status {
        self.log
            .message(Status::Discard, "logStatusDiscard", &format!("{function}: {why}"));
        Status::Discard
    }

    /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`.
    pub fn get_real_status(&mut self, kind: Option<StatusKind>) -> Result<f64, Status> {
        self.check_state("fmi2GetRealStatus", allowed::STATUS)?;
        match kind {
            Some(StatusKind::LastSuccessfulTime) => Ok(self.last_successful_time()),
            _ => Err(self.discard_status("fmi2GetRealStatus", "only fmi2LastSuccessfulTime is a Real status")),
        }
    }

    /// `fmi2GetIntegerStatus`: there is no Integer status.
    pub fn get_integer_status(&mut self, _kind: Option<StatusKind>) -> Result<i32, Status> {
        self.check_state("fmi2GetIntegerStatus", allowed::STATUS)?;
        Err(self.discard_status("fmi2GetIntegerStatus", "the standard defines no Integer status"))
    }

    /// `fmi2GetBooleanStatus`: `fmi2Terminated` is true after a discarded step (the slave
    /// cannot go on from there, but a restored state can).
    pub fn get_boolean_status(&mut self, kind: Option<StatusKind>) -> Result<bool, Status> {
        self.check_state("fmi2GetBooleanStatus", allowed::STATUS)?;
        match kind {
            Some(StatusKind::Terminated) => Ok(self.current.state == FmiState::StepFailed),
            _ => Err(self.discard_status("fmi2GetBooleanStatus", "only fmi2Terminated is a Boolean status")),
        }
    }

    /// `fmi2GetStringStatus`: no step is ever pending.
    pub fn get_string_status(&mut self, _kind: Option<StatusKind>) -> Result<(), Status> {
        self.check_state("fmi2GetStringStatus", allowed::STATUS)?;
        Err(self.discard_status(
            "fmi2GetStringStatus",
            "fmi2DoStep never returns fmi2Pending, so there is no pending status",
        ))
    }

    /// The wear law's name, for messages.
    pub fn wear_law(&self) -> WearLaw {
        self.current.params.wear_law
    }
}

/// Hands a stepping model the tunable parameters of `params` (the only ones a set call may
/// change after initialization): cycles per year and the cycle period.
fn set_tunables(model: &mut HipModel, params: &crate::params::Params) -> Result<(), crate::model::ModelError> {
    model.set_cycles_per_year(params.cycles_per_year)?;
    model.set_cycle_period(params.cycle_period)
}
