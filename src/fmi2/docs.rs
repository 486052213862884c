//! The FMU's `documentation/index.html`, produced from the variable table: variables,
//! conventions, units and a worked example.

use super::variables::{fmu_defaults, variables, Causality, Role, VarType, Variability};
use crate::params::ParamValue;
use std::fmt::Write;

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

const CONVENTIONS: &str = r#"
<h2>Conventions</h2>
<ul>
<li>Pelvis frame (OpenSim/ISB): X anterior, Y superior, Z lateral to the right. All computation
is for a right hip; with <code>side = left</code> pelvis-frame vectors are mirrored Z &rarr; -Z on
the way in and on the way out; hip angles are anatomical on both sides and used unchanged.</li>
<li>Hip angles are OpenSim's <code>hip_flexion</code> (about pelvis Z), <code>hip_adduction</code>
(about the new X), <code>hip_rotation</code> (about the new Y): R = Rz(flex) Rx(add) Ry(rot).</li>
<li><code>load_convention = drive</code>: the load pushes the head into the cup (Eq. 35 of Askari
&amp; Andersen 2019); <code>joint_reaction</code>: the force of the pelvis on the femur (OrthoLoad,
OpenSim JointReaction <code>hip_r_on_femur_r</code>), negated inside.
<code>load_frame = femur</code> rotates the vector with R into the pelvis frame.</li>
<li>Inputs are held over a communication step, or follow their Taylor polynomial when the host
sends time derivatives of orders 1 to 3 (<code>fmi2SetRealInputDerivatives</code>,
<code>canInterpolateInputs</code>). Without them the angle rates come from the angles of the last
two communication points.</li>
<li>Feeding recorded inputs: rebuild each signal between its samples with a cubic spline, as the
command line does, and send at every communication point its value and the derivatives of
orders 1 to 3 of the spline's piece over the step (the cubic with the spline's values and slopes
at both ends). Holding a recorded sample until the next one arrives (a zero-order hold of
60-200 Hz data) over-predicts wear by 38-77% on a walking stride; even smooth inputs at 1 ms set
without derivatives (FMPy's <code>simulate_fmu</code> with an input table) wear up to 2% more,
depending on where the run starts. With 15 N of noise on 200 Hz forces, a first-order hold (the
slope to the next point) wears up to 19% more than the command line, and the spline's pieces
give its figures (docs/coupling.md of the HipWear repository, "How
a host should feed the FMU").</li>
<li>The head swings in the cup undamped (near 2 kHz for the paper's implant): forces with
high-frequency content (noise recorded above about 200 Hz, the corners of a first-order hold)
drive the swing, and the wear follows it, as do forces set without derivatives, which jump at
every communication point. <code>fmi2Terminate</code> warns where the swing exceeds 5% of the
sliding path, naming the held forces where the host sent no derivatives at most points; send
the derivatives, and low-pass filter noisy forces.</li>
<li>Inputs that cannot be a hip's (an angle beyond pi rad, a load above 12 body weights) are
logged as <code>fmi2Warning</code> once per episode.</li>
<li><code>input_source = builtin_walking</code> runs the builtin walking cycle (1.1 s, 85 kg body
mass); the inputs are then ignored. The cycle is in <code>resources/builtin_walking.csv</code>.</li>
<li>Annual figures scale the simulated time to a year: year factor =
<code>cycles_per_year * cycle_period / simulated time</code>.</li>
<li>SI units everywhere; display units: deg for rad, mm for m, MPa for Pa.</li>
</ul>
"#;

const EXAMPLE: &str = r#"
<h2>Worked example (FMPy)</h2>
<pre>
from fmpy import simulate_fmu
# The builtin walking cycle, one cycle at 1 ms communication steps:
result = simulate_fmu('hipwear.fmu', stop_time=1.1, step_size=1e-3, output_interval=1e-3,
                      start_values={'input_source': 2},
                      output=['contact_force', 'annual_wear_depth', 'annual_creep_depth'])
print(result['annual_wear_depth'][-1] * 1e3, 'mm/yr')

# A user's gait: a structured array with 'time' and the six inputs (N and rad), e.g. read from
# resources/builtin_walking.csv (degrees there) or from OpenSim results:
# result = simulate_fmu('hipwear.fmu', stop_time=1.1, step_size=1e-3, input=signals)
</pre>
"#;

/// `r` to six significant digits, in exponent form where it is very small or large (the
/// page's start column; the model description has every digit).
fn short_number(r: f64) -> String {
    let rounded: f64 = format!("{r:.5e}").parse().unwrap_or(r);
    if rounded != 0.0 && (rounded.abs() < 1e-3 || rounded.abs() >= 1e6) {
        format!("{rounded:e}")
    } else {
        format!("{rounded}")
    }
}

/// The documentation page.
pub fn documentation_html() -> String {
    let defaults = fmu_defaults();
    let mut x = String::new();
    x.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>hipwear.fmu</title>\n");
    // The variable table fills the page and no more: every column but the description as
    // narrow as its contents (causality, variability and type in one, starts to six digits),
    // the description taking the rest of the width and wrapping.
    x.push_str("<style>body{font-family:sans-serif;max-width:72em;margin:2em auto;padding:0 1em;box-sizing:border-box}table{border-collapse:collapse;width:100%}td,th{padding:2px 6px;border-bottom:1px solid #ddd;text-align:left;vertical-align:top;width:1%}td:not(:last-child){white-space:nowrap}td:last-child,th:last-child{width:auto}pre{overflow-x:auto}code{background:#f4f4f4}</style></head><body>\n");
    x.push_str("<h1>hipwear.fmu</h1>\n<p>Wear and creep of the polyethylene liner of a metal-on-polyethylene hip implant, after Askari &amp; Andersen, Multibody System Dynamics 45 (2019) 403-429. FMI 2.0 Co-Simulation; the head moves in the cup under the hip load held off by an elastic-foundation contact law; the hip rotations make it slide; a mesh of the cup surface accumulates pressure, sliding and cross-shear into Archard wear and Lee-Pienkowski creep.</p>\n");
    x.push_str(CONVENTIONS);
    x.push_str("<h2>Variables</h2>\n<table><tr><th>name</th><th>vr</th><th>kind</th><th>unit (display)</th><th>start</th><th>description</th></tr>\n");
    for v in variables() {
        let start = match v.role {
            Role::Parameter(spec) => match (spec.get)(&defaults) {
                ParamValue::Real(r) => short_number(r),
                ParamValue::Integer(i) => i.to_string(),
                ParamValue::Enum(_) | ParamValue::Text(_) => spec.format(&defaults),
            },
            Role::Input(_) => "0".into(),
            Role::Output(_) => String::new(),
        };
        let ty = match v.ty {
            VarType::Real => "Real".to_string(),
            VarType::Integer => "Integer".to_string(),
            VarType::Boolean => "Boolean".to_string(),
            VarType::String => "String".to_string(),
            VarType::Enumeration(name) => format!("Enumeration {name}"),
        };
        let causality = match v.causality {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        let variability = match v.variability {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Continuous => "continuous",
            Variability::Discrete => "discrete",
        };
        let _ = writeln!(
            x,
            "<tr><td><code>{}</code></td><td>{}</td><td>{causality} {variability}<br>{ty}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            v.name,
            v.value_reference,
            match v.display_unit {
                Some(display) => format!("{} ({display})", escape(v.unit)),
                None => escape(v.unit),
            },
            escape(&start),
            escape(v.description)
        );
    }
    x.push_str("</table>\n");
    x.push_str(EXAMPLE);
    x.push_str("</body></html>\n");
    x
}
