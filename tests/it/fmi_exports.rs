//! The exported FMI 2.0 functions called in-process: bad pointers and references, illegal
//! call sequences, a forced panic, status queries, state round trips, two instances in two
//! threads, and agreement with the CLI's model.
#![allow(unsafe_code)]

use crate::support::fmu::*;
use hipwear::fmi2::variables::PARAMETER_BASE;
use hipwear::fmi2::xml::guid;
use hipwear::model::HipModel;
use hipwear::params::Params;
use hipwear::summary::Summary;
use std::ffi::{c_char, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;
#[test]
fn version_and_platform() {
    assert_eq!(unsafe { CStr::from_ptr(fmi2GetVersion()) }.to_str().unwrap(), "2.0");
    assert_eq!(
        unsafe { CStr::from_ptr(fmi2GetTypesPlatform()) }.to_str().unwrap(),
        "default"
    );
}

#[test]
fn a_wrong_guid_or_type_is_refused_with_a_message() {
    assert!(Fmu::new("{00000000-0000-0000-0000-000000000000}").is_none());
    let messages: Messages = Mutex::new(Vec::new());
    let functions = callbacks(&messages);
    let name = CString::new("hip").unwrap();
    let g = CString::new("{wrong}").unwrap();
    assert!(unsafe { fmi2Instantiate(name.as_ptr(), 1, g.as_ptr(), null(), &functions, 0, 0) }.is_null());
    assert!(messages.lock().unwrap()[0].2.contains("GUID"));
    let g = CString::new(guid()).unwrap();
    assert!(unsafe { fmi2Instantiate(name.as_ptr(), 0, g.as_ptr(), null(), &functions, 0, 0) }.is_null());
    // A NULL logger and NULL callbacks are tolerated.
    let c = unsafe { fmi2Instantiate(name.as_ptr(), 1, g.as_ptr(), null(), null(), 0, 1) };
    assert!(!c.is_null());
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn null_instance_and_null_arrays_are_errors() {
    let mut v = 0.0;
    unsafe {
        assert_eq!(fmi2GetReal(null_mut(), &0, 1, &mut v), ERROR);
        assert_eq!(fmi2DoStep(null_mut(), 0.0, 1e-3, 1), ERROR);
        assert_eq!(fmi2Terminate(null_mut()), ERROR);
        fmi2FreeInstance(null_mut());
    }
    let fmu = Fmu::ours();
    fmu.init(0.0, None);
    unsafe {
        // nvr = 0 is fine without touching the arrays.
        assert_eq!(fmi2GetReal(fmu.c, null(), 0, null_mut()), OK);
        assert_eq!(fmi2SetReal(fmu.c, null(), 0, null()), OK);
        assert_eq!(fmi2GetReal(fmu.c, null(), 1, &mut v), ERROR);
    }
    assert!(fmu.errors().iter().any(|m| m.contains("NULL")));
}

#[test]
fn unknown_references_wrong_types_and_non_finite_values_are_errors() {
    for (case, call) in [
        (
            "unknown",
            Box::new(|f: &Fmu| unsafe { fmi2GetReal(f.c, &99_999, 1, &mut 0.0) }) as Box<dyn Fn(&Fmu) -> u32>,
        ),
        (
            "type",
            Box::new(|f: &Fmu| unsafe { fmi2GetInteger(f.c, &vr("contact_force"), 1, &mut 0) }),
        ),
        ("nan", Box::new(|f: &Fmu| f.set_real("hip_force_y", f64::NAN))),
        ("inf", Box::new(|f: &Fmu| f.set_real("hip_flexion", f64::INFINITY))),
        ("output", Box::new(|f: &Fmu| f.set_real("contact_force", 1.0))),
        ("enum", Box::new(|f: &Fmu| f.set_integer("wear_law", 7))),
    ] {
        let fmu = Fmu::ours();
        fmu.init(0.0, None);
        assert_eq!(call(&fmu), ERROR, "{case}");
        assert_eq!(fmu.errors().len(), 1, "{case}: {:?}", fmu.errors());
        // The instance is in the error state now: stepping is an illegal call.
        assert_eq!(fmu.step(0.0, 1e-3), ERROR, "{case}");
    }
}

/// A get with one bad value reference among good ones writes nothing into the caller's
/// array, also for calls longer than the stack scratch the values pass through.
#[test]
fn a_get_with_a_bad_reference_writes_nothing() {
    for n in [2usize, 300] {
        let fmu = Fmu::ours();
        assert_eq!(fmu.set_real("hip_force_y", -800.0), OK);
        fmu.init(0.0, None);
        let mut refs = vec![vr("hip_force_y"); n];
        *refs.last_mut().unwrap() = 99_999;
        let mut values = vec![f64::NAN; n];
        assert_eq!(
            unsafe { fmi2GetReal(fmu.c, refs.as_ptr(), n, values.as_mut_ptr()) },
            ERROR
        );
        assert!(values.iter().all(|v| v.is_nan()), "{n} values: the array was written");
        let mut values = vec![f64::NAN; n - 1];
        assert_eq!(
            unsafe { fmi2GetReal(fmu.c, refs.as_ptr(), n - 1, values.as_mut_ptr()) },
            OK
        );
        assert!(values.iter().all(|v| *v == -800.0), "{n} values");
    }
}

/// A set with one bad value among good ones writes none of them: the instance is then in the
/// error state, where FMI 2.0 lets a host read for diagnosis, and it reads the values held
/// before the call, in initialization mode (inputs and parameters) and while stepping (inputs
/// and the tunable parameters, which reach the running model).
#[test]
fn a_set_with_a_bad_value_writes_nothing() {
    let names = ["hip_force_y", "cycles_per_year", "cycle_period", "hip_flexion"];
    for stepping in [false, true] {
        for bad in ["contact_force", "head_diameter", "no such"] {
            let fmu = Fmu::ours();
            assert_eq!(fmu.set_real("hip_force_y", 800.0), OK);
            // While stepping, the annual wear (scaled by the model's cycles per year and
            // cycle period) shows whether the model got the tunable parameters back.
            let read = if stepping { &["annual_wear_volume"][..] } else { &[] };
            if stepping {
                fmu.init(0.0, None);
                // A circle of the head: crossing paths, so that the cross-shear dependent
                // wear factor is not zero.
                for k in 0..40 {
                    let angle = 0.2 * k as f64;
                    assert_eq!(fmu.set_real("hip_flexion", 0.1 * angle.sin()), OK);
                    assert_eq!(fmu.set_real("hip_adduction", 0.1 * angle.cos()), OK);
                    assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3), OK);
                }
                assert!(fmu.real("annual_wear_volume") > 0.0);
            } else {
                unsafe {
                    assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
                    assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
                }
            }
            let before: Vec<f64> = names.iter().chain(read).map(|n| fmu.real(n)).collect();
            let mut refs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
            let mut values = vec![500.0, 2e6, 1.2, 0.3];
            // An output, a non-finite diameter, or an unknown reference, last.
            refs.push(if bad == "no such" { 99_999 } else { vr(bad) });
            values.push(if bad == "head_diameter" { f64::NAN } else { 0.028 });
            let status = unsafe { fmi2SetReal(fmu.c, refs.as_ptr(), refs.len(), values.as_ptr()) };
            assert_eq!(status, ERROR, "{bad}, stepping {stepping}");
            // Refused for the last value, so that the good ones before it had been written.
            let errors = fmu.errors();
            let named = if bad == "no such" { "99999" } else { bad };
            assert!(errors.len() == 1 && errors[0].contains(named), "{bad}: {errors:?}");
            let after: Vec<f64> = names.iter().chain(read).map(|n| fmu.real(n)).collect();
            assert_eq!(
                after, before,
                "{bad}, stepping {stepping}: the good values were written"
            );
        }
    }
}

#[test]
fn illegal_call_sequences_are_errors() {
    let fmu = Fmu::ours();
    assert_eq!(fmu.step(0.0, 1e-3), ERROR);
    let fmu = Fmu::ours();
    unsafe {
        assert_eq!(fmi2ExitInitializationMode(fmu.c), ERROR);
    }
    let fmu = Fmu::ours();
    fmu.init(0.0, None);
    unsafe {
        assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), ERROR);
    }
    assert!(fmu.errors()[0].contains("illegal call sequence"));
    // A fixed parameter cannot change after initialization; a tunable one can.
    let fmu = Fmu::ours();
    fmu.init(0.0, None);
    assert_eq!(fmu.set_real("cycles_per_year", 2e6), OK);
    assert_eq!(fmu.set_real("head_diameter", 0.032), ERROR);
}

#[test]
fn do_step_checks_its_time_and_step() {
    for (t, h) in [
        (0.5, 1e-3),
        (0.0, 0.0),
        (0.0, -1e-3),
        (0.0, f64::NAN),
        (f64::INFINITY, 1e-3),
    ] {
        let fmu = Fmu::ours();
        fmu.init(0.0, None);
        assert_eq!(fmu.step(t, h), ERROR, "t {t}, h {h}");
    }
    let fmu = Fmu::ours();
    fmu.init(2.0, None);
    assert_eq!(fmu.step(2.0, 1e-3), OK);
    assert_eq!(fmu.step(2.001, 0.5), OK);
    assert!((fmu.real("eccentricity_y") - (-hipwear::params::Params::default().radial_clearance)).abs() < 1e-5);
}

/// Needs the cargo feature `test-hooks` (`bash scripts/test-all.sh` enables it).
#[cfg(feature = "test-hooks")]
#[test]
fn a_panic_becomes_fatal_and_the_host_survives() {
    let fmu = Fmu::ours();
    fmu.init(0.0, None);
    unsafe { arm_panic_for_test(fmu.c) };
    assert_eq!(fmu.step(0.0, 1e-3), FATAL);
    assert!(fmu
        .messages
        .lock()
        .unwrap()
        .iter()
        .any(|m| m.0 == FATAL && m.2.contains("forced panic")));
    // Every further call is fatal; freeing still works (in Drop).
    assert_eq!(fmu.step(0.0, 1e-3), FATAL);
    let mut v = 0.0;
    assert_eq!(unsafe { fmi2GetReal(fmu.c, &vr("contact_force"), 1, &mut v) }, FATAL);
}

#[test]
fn unsupported_functions_refuse_and_status_queries_follow_the_standard() {
    let fmu = Fmu::ours();
    fmu.init(0.0, None);
    assert_eq!(fmu.step(0.0, 1e-3), OK);
    unsafe {
        assert_eq!(
            fmi2GetDirectionalDerivative(fmu.c, null(), 0, null(), 0, null(), null_mut()),
            ERROR
        );
        assert_eq!(
            fmi2GetRealOutputDerivatives(fmu.c, null(), 0, null(), null_mut()),
            ERROR
        );
        assert_eq!(fmi2CancelStep(fmu.c), ERROR);
    }
    // Refusals leave the instance usable.
    assert_eq!(fmu.step(1e-3, 1e-3), OK);
    let (mut t, mut terminated, mut status) = (0.0, 1, 0u32);
    unsafe {
        assert_eq!(fmi2GetRealStatus(fmu.c, 2, &mut t), OK);
        assert_eq!(fmi2GetBooleanStatus(fmu.c, 3, &mut terminated), OK);
        assert_eq!(fmi2GetStatus(fmu.c, 0, &mut status), DISCARD);
        assert_eq!(fmi2GetIntegerStatus(fmu.c, 0, null_mut()), DISCARD);
    }
    assert!((t - 2e-3).abs() < 1e-15 && terminated == 0);
}

#[test]
fn a_failed_step_is_discarded_with_its_last_successful_time() {
    let fmu = Fmu::ours();
    // A tolerance so strict that the error control needs steps below min_step.
    assert_eq!(fmu.set_real("min_step", 1e-4), OK);
    assert_eq!(fmu.set_real("max_step", 1e-3), OK);
    assert_eq!(fmu.set_real("hip_force_y", 2000.0), OK);
    assert_eq!(fmu.set_integer("initial_state", 2), OK);
    fmu.init(0.0, None);
    assert_eq!(fmu.step(0.0, 0.1), DISCARD);
    let (mut t, mut terminated) = (f64::NAN, 0);
    unsafe {
        assert_eq!(fmi2GetRealStatus(fmu.c, 2, &mut t), OK);
        assert_eq!(fmi2GetBooleanStatus(fmu.c, 3, &mut terminated), OK);
    }
    assert!((0.0..0.1).contains(&t), "{t}");
    assert_eq!(terminated, 1);
    assert!(fmu.real("penetration").is_finite(), "outputs stay readable");
    assert_eq!(unsafe { fmi2Terminate(fmu.c) }, OK, "a failed step may be terminated");
    assert_eq!(fmu.step(t, 1e-3), ERROR, "no stepping after a discard");
}

/// A host-driven instance without gravity, initialized under a 2000 N superior load.
fn host_driven_under_2000_n() -> Fmu {
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_real("gravity", 0.0), OK);
    // A cup opening of 150 deg keeps the patch clear of the rim: the closed form holds.
    assert_eq!(fmu.set_real("cup_opening_angle", 150f64.to_radians()), OK);
    unsafe { assert_eq!(fmi2EnterInitializationMode(fmu.c), OK) };
    assert_eq!(fmu.set_real("hip_force_y", 2000.0), OK);
    unsafe { assert_eq!(fmi2ExitInitializationMode(fmu.c), OK) };
    fmu
}

#[test]
fn host_inputs_drive_the_head_into_equilibrium() {
    let fmu = host_driven_under_2000_n();
    for k in 0..10 {
        assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3), OK);
    }
    assert!(
        (fmu.real("contact_force") - 2000.0).abs() < 1e-3,
        "{}",
        fmu.real("contact_force")
    );
    assert!(fmu.real("contact_force_y") < -1999.0);
    let mut in_contact = 0;
    unsafe { assert_eq!(fmi2GetBoolean(fmu.c, &vr("in_contact"), 1, &mut in_contact), OK) };
    assert_eq!(in_contact, 1);
}

/// The head swings in the cup as a pendulum whose "gravity" is the load: tilted from under a
/// steady 2000 N load by 0.01 rad, its centre swings about the new load direction with the
/// period `2 pi sqrt(m e / F)` (head mass `m`, eccentricity `e`), 0.52 ms (1.9 kHz) for the
/// paper's implant, and the swing is not damped: Eq. 17's hysteresis acts on the approach
/// speed along `n`, which the swing leaves unchanged. This is the mode that a host's input
/// corners excite (docs/coupling.md, "How a host should feed the FMU").
#[test]
fn the_head_swings_in_the_cup_undamped_at_the_pendulum_period() {
    let fmu = host_driven_under_2000_n();
    for k in 0..10 {
        assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3), OK);
    }
    let (force, tilt) = (2000.0, 0.01f64);
    assert_eq!(fmu.set_real("hip_force_x", force * tilt.sin()), OK);
    assert_eq!(fmu.set_real("hip_force_y", force * tilt.cos()), OK);
    let h = 1e-5;
    let (mut angles, mut eccentricity) = (Vec::new(), 0.0);
    for k in 0..600 {
        assert_eq!(fmu.step(0.01 + k as f64 * h, h), OK);
        let (x, y) = (fmu.real("eccentricity_x"), fmu.real("eccentricity_y"));
        angles.push(x.atan2(y) - tilt);
        eccentricity += x.hypot(y) / 600.0;
    }
    // Upward crossings of the new load direction, interpolated within a step.
    let crossings: Vec<f64> = (1..angles.len())
        .filter(|&k| angles[k - 1] < 0.0 && angles[k] >= 0.0)
        .map(|k| (k as f64 - angles[k] / (angles[k] - angles[k - 1])) * h)
        .collect();
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let head_radius = 0.014;
    let mass = 8330.0 * 4.0 / 3.0 * std::f64::consts::PI * head_radius * head_radius * head_radius;
    let expected = 2.0 * std::f64::consts::PI * (mass * eccentricity / force).sqrt();
    assert!(crossings.len() >= 10, "{crossings:?}");
    assert!(
        (period / expected - 1.0).abs() < 1e-4,
        "period {period:e} s against {expected:e} s"
    );
    let swing = |part: &[f64]| part.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    let (first, last) = (swing(&angles[..100]), swing(&angles[500..]));
    assert!(
        first > 0.9 * tilt && last > 0.98 * first,
        "swing {first:e} then {last:e} rad"
    );
}

/// Input derivatives of orders 1 to 3 make the host's load the cubic
/// `F + F' t + F'' t^2/2 + F''' t^3/6` over the step: a slow cubic ramp of 0.1 s from 2000 N
/// (1000 N/s, 2000 N/s^2, 6000 N/s^3) is followed quasi-statically to 2111 N, and to 2100 N
/// with the first derivative alone. Orders 0 and 4 are refused with a sentence.
#[test]
fn input_derivatives_up_to_order_3_make_the_load_a_cubic() {
    let ramp = |orders: &[i32], values: &[f64]| {
        let fmu = host_driven_under_2000_n();
        for k in 0..10 {
            assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3), OK);
        }
        let refs = vec![vr("hip_force_y"); orders.len()];
        let status =
            unsafe { fmi2SetRealInputDerivatives(fmu.c, refs.as_ptr(), refs.len(), orders.as_ptr(), values.as_ptr()) };
        assert_eq!(status, OK);
        assert_eq!(fmu.step(0.01, 0.1), OK);
        fmu.real("contact_force")
    };
    let cubic = ramp(&[1, 2, 3], &[1000.0, 2000.0, 6000.0]);
    assert!((cubic - 2111.0).abs() < 0.05, "{cubic}");
    let linear = ramp(&[1], &[1000.0]);
    assert!((linear - 2100.0).abs() < 0.05, "{linear}");
    for order in [0, 4] {
        let fmu = host_driven_under_2000_n();
        let status = unsafe { fmi2SetRealInputDerivatives(fmu.c, &vr("hip_force_y"), 1, &order, &1.0) };
        assert_eq!(status, ERROR, "order {order}");
        let errors = fmu.errors();
        assert!(
            errors.len() == 1 && errors[0].contains(&format!("order {order}")) && errors[0].contains("orders 1 to 3"),
            "{errors:?}"
        );
    }
}

#[test]
fn implausible_host_inputs_warn_once_per_episode() {
    let fmu = host_driven_under_2000_n();
    let warnings = |fmu: &Fmu| {
        fmu.messages
            .lock()
            .unwrap()
            .iter()
            .filter(|m| m.0 == 1)
            .map(|m| m.2.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(fmu.step(0.0, 1e-3), OK);
    // Flexion of 30 "rad": degrees sent as radians.
    assert_eq!(fmu.set_real("hip_flexion", 30.0), OK);
    assert_eq!(fmu.step(1e-3, 1e-3), 1, "fmi2Warning");
    assert_eq!(fmu.step(2e-3, 1e-3), OK, "the same episode warns once");
    let w = warnings(&fmu);
    assert!(
        w.len() == 1 && w[0].contains("hip_flexion = 30 rad") && w[0].contains("degrees"),
        "{w:?}"
    );
    assert_eq!(fmu.set_real("hip_flexion", 0.3), OK);
    assert_eq!(fmu.step(3e-3, 1e-3), OK);
    // 15 kN, 18 body weights: a force in other units or of another joint.
    assert_eq!(fmu.set_real("hip_force_y", 15e3), OK);
    assert_eq!(fmu.step(4e-3, 1e-3), 1, "fmi2Warning");
    let w = warnings(&fmu);
    assert!(w[1].contains("15000 N") && w[1].contains("body weights"), "{w:?}");
}

/// One `fmi2GetReal` of every real output gives, bit for bit, what each read alone gives (a
/// call computes the instantaneous outputs once and the damage once), on the builtin cycle
/// and under host inputs; on the builtin cycle the call's instantaneous outputs and wear
/// volume are those of the library's model stepped alike, at each instant read.
#[test]
fn one_read_of_every_output_equals_each_read_alone() {
    use hipwear::fmi2::variables::{variables, Causality, VarType};
    let outputs: Vec<(u32, &str)> = variables()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .map(|v| (v.value_reference, v.name))
        .collect();
    assert!(outputs.len() > 20, "{} real outputs", outputs.len());
    let position = |name: &str| outputs.iter().position(|o| o.1 == name).expect(name);
    let check = |fmu: &Fmu, at: &str| {
        let refs: Vec<u32> = outputs.iter().map(|o| o.0).collect();
        let mut together = vec![f64::NAN; refs.len()];
        assert_eq!(
            unsafe { fmi2GetReal(fmu.c, refs.as_ptr(), refs.len(), together.as_mut_ptr()) },
            OK
        );
        for ((_, name), value) in outputs.iter().zip(&together) {
            assert_eq!(value.to_bits(), fmu.real(name).to_bits(), "{name} at {at}");
        }
        together
    };
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_integer("input_source", 2), OK);
    assert_eq!(fmu.set_integer("mesh_resolution", 30), OK);
    fmu.init(0.0, Some(1.1));
    let params = Params {
        mesh_resolution: 30,
        ..Params::default()
    };
    let mut model = HipModel::builtin_walking(params, 1.0).unwrap();
    let mut forces = Vec::new();
    for k in 0..300 {
        assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3), OK);
        // The FMU steps to its own time plus the step, as here.
        model.advance_to_deferred(model.time() + 1e-3).unwrap();
        if k % 50 == 7 {
            let at = format!("{} ms", k + 1);
            let read = check(&fmu, &at);
            model.apply_pending_samples();
            let (o, year_factor) = (model.outputs(), model.damage_settings().year_factor);
            let volume = model.selected_law_damage().volumetric_wear[0] / year_factor;
            for (name, value) in [
                ("contact_force", o.contact_force_magnitude),
                ("contact_force_y", o.contact_force.y),
                ("penetration", o.penetration),
                ("sliding_speed", o.sliding_speed),
                ("contact_radius", o.contact_radius),
                ("wear_volume", volume),
            ] {
                assert_eq!(read[position(name)].to_bits(), value.to_bits(), "{name} at {at}");
            }
            forces.push(read[position("contact_force")]);
        }
    }
    assert!(
        forces.windows(2).all(|w| w[0] != w[1]),
        "the force changes between reads: {forces:?}"
    );
    let host = host_driven_under_2000_n();
    for k in 0..20 {
        assert_eq!(host.step(k as f64 * 1e-3, 1e-3), OK);
    }
    check(&host, "20 ms of host input");
}

#[test]
fn the_builtin_cycle_gives_the_clis_annual_wear() {
    let fmu = builtin_cycle(90);
    let mut model = HipModel::builtin_walking(
        Params {
            mesh_resolution: 90,
            ..Params::default()
        },
        1.0,
    )
    .unwrap();
    model.advance_to(1.1).unwrap();
    let cli = Summary::of(&model, 0.0);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(
            fmu.real("annual_wear_volume") * 1e9,
            cli.volumetric_wear_mm3_per_year["kang2008"]
        ) < 1e-9
    );
    assert!(
        rel(
            fmu.real("annual_wear_depth") * 1e3,
            cli.linear_wear_mm_per_year["kang2008"]
        ) < 1e-9
    );
    assert!(rel(fmu.real("annual_creep_depth") * 1e3, cli.creep_mm) < 1e-9);
    assert!(rel(fmu.real("sliding_distance") * 1e3, cli.contact_path_length_mm) < 1e-9);
    assert!(
        rel(
            fmu.real("wear_volume") * model.damage_settings().year_factor,
            fmu.real("annual_wear_volume")
        ) < 1e-12
    );
}

/// The summary the FMU writes at fmi2Terminate of the 22 mm head at 300 um (`results_dir`,
/// a stop time): `stop` the experiment's stop time, or none.
fn summary_written_by_the_fmu(stop: Option<f64>) -> (serde_json::Value, Vec<f64>) {
    let dir = std::env::temp_dir().join(format!("hipwear-fmu-summary-{}-{stop:?}", std::process::id()));
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_string("results_dir", dir.to_str().unwrap()), OK);
    assert_eq!(fmu.set_integer("input_source", 2), OK);
    assert_eq!(fmu.set_real("head_diameter", 0.022), OK);
    assert_eq!(fmu.set_real("radial_clearance", 300e-6), OK);
    fmu.init(0.0, stop);
    for k in 0..1100 {
        assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3), OK);
    }
    unsafe { assert_eq!(fmi2Terminate(fmu.c), OK) };
    let summary = serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    // The largest element's Kang 2009 wear, from the map's column.
    let maps = std::fs::read_to_string(dir.join("maps.csv")).unwrap();
    let column = maps
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|h| h == "wear_kang2009[mm/yr]")
        .unwrap();
    let wear: Vec<f64> = maps
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(column).unwrap().parse().unwrap())
        .collect();
    std::fs::remove_dir_all(&dir).ok();
    (summary, wear)
}

#[test]
fn the_summary_written_at_terminate_finds_the_maxima_between_the_centres_as_the_clis() {
    // The design whose largest Eq. 33 wear lies on the edge of the always-loaded region.
    let mut model = HipModel::builtin_walking(
        Params {
            head_diameter: 0.022,
            radial_clearance: 300e-6,
            ..Params::default()
        },
        1.0,
    )
    .unwrap();
    model.advance_to(1.1).unwrap();
    let cli = Summary::of(&model, 0.0);
    let (fmu, elements) = summary_written_by_the_fmu(Some(1.1));
    let element_max = elements.iter().copied().fold(0.0, f64::max);
    let kang2009 = fmu["linear_wear_mm_per_year"]["kang2009"].as_f64().unwrap();
    assert_eq!(kang2009, cli.linear_wear_mm_per_year["kang2009"]);
    assert_eq!(
        fmu["max_sliding_distance_mm"].as_f64().unwrap(),
        cli.max_sliding_distance_mm
    );
    assert!(
        kang2009 > element_max * 1.001,
        "{kang2009} against the element's {element_max}"
    );
    assert_eq!(fmu["warnings"].as_array().unwrap().len(), 0, "{}", fmu["warnings"]);
    // Without a stop time the samples are not kept, and the summary says what that costs.
    let (open_ended, elements) = summary_written_by_the_fmu(None);
    let element_max = elements.iter().copied().fold(0.0, f64::max);
    let kang2009 = open_ended["linear_wear_mm_per_year"]["kang2009"].as_f64().unwrap();
    assert!(
        (kang2009 / element_max - 1.0).abs() < 1e-6,
        "{kang2009} against {element_max}"
    );
    let warnings = open_ended["warnings"].as_array().unwrap();
    assert!(
        warnings.len() == 1 && warnings[0].as_str().unwrap().contains("kept no wear samples"),
        "{warnings:?}"
    );
}

#[test]
fn two_instances_in_two_threads_equal_one_after_the_other() {
    let run = || {
        let fmu = builtin_cycle(45);
        [
            fmu.real("annual_wear_volume"),
            fmu.real("annual_creep_depth"),
            fmu.real("contact_force"),
        ]
    };
    let sequential = [run(), run()];
    let threads: Vec<_> = (0..2).map(|_| std::thread::spawn(run)).collect();
    for t in threads {
        let parallel = t.join().unwrap();
        assert_eq!(parallel.map(f64::to_bits), sequential[0].map(f64::to_bits));
    }
    assert_eq!(sequential[0].map(f64::to_bits), sequential[1].map(f64::to_bits));
}

#[test]
fn a_state_round_trip_is_bit_identical() {
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_integer("input_source", 2), OK);
    assert_eq!(fmu.set_integer("mesh_resolution", 45), OK);
    fmu.init(0.0, None);
    for k in 0..300 {
        assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3), OK);
    }
    let mut state: Fmi2FmuState = null_mut();
    unsafe { assert_eq!(fmi2GetFMUstate(fmu.c, &mut state), OK) };
    let mut size = 0usize;
    unsafe { assert_eq!(fmi2SerializedFMUstateSize(fmu.c, state, &mut size), OK) };
    let mut bytes = vec![0 as c_char; size];
    unsafe { assert_eq!(fmi2SerializeFMUstate(fmu.c, state, bytes.as_mut_ptr(), size), OK) };
    let go_on = |f: &Fmu| {
        for k in 300..600 {
            assert_eq!(f.step(k as f64 * 1e-3, 1e-3), OK);
        }
        ["annual_wear_volume", "eccentricity_x", "contact_force"].map(|n| f.real(n).to_bits())
    };
    let straight = go_on(&fmu);
    // Back to the saved state in the same instance.
    unsafe { assert_eq!(fmi2SetFMUstate(fmu.c, state), OK) };
    assert_eq!(go_on(&fmu), straight);
    // Deserialized into a fresh instance.
    let fresh = Fmu::ours();
    let mut restored: Fmi2FmuState = null_mut();
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(fresh.c, bytes.as_ptr(), size, &mut restored),
            OK
        );
        assert_eq!(fmi2SetFMUstate(fresh.c, restored), OK);
        assert_eq!(fmi2FreeFMUstate(fresh.c, &mut restored), OK);
    }
    assert!(restored.is_null());
    assert_eq!(go_on(&fresh), straight);
    // Damaged bytes are an error, not a crash.
    let mut other: Fmi2FmuState = null_mut();
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(fresh.c, bytes.as_ptr(), size / 2, &mut other),
            ERROR
        )
    };
    unsafe { assert_eq!(fmi2FreeFMUstate(fmu.c, &mut state), OK) };
}

/// A host that rolls back (a state taken before each step into the same `fmi2FMUstate`, which
/// the FMU overwrites in place, and every third step done again from it) gets the bits of a
/// straight run through the builtin cycle ([`builtin_cycle`]); so does a state overwritten by
/// one of another mesh after `fmi2Reset`, whose buffers are of other sizes.
#[test]
fn states_overwritten_in_place_and_restored_are_bit_identical() {
    let outputs = [
        "annual_wear_volume",
        "annual_creep_depth",
        "eccentricity_x",
        "contact_force",
    ];
    let straight = |resolution: i32| outputs.map(|n| builtin_cycle(resolution).real(n).to_bits());
    let fmu = Fmu::ours();
    let mut state: Fmi2FmuState = null_mut();
    let rolled_back = |resolution: i32, state: &mut Fmi2FmuState| {
        assert_eq!(fmu.set_integer("input_source", 2), OK);
        assert_eq!(fmu.set_integer("mesh_resolution", resolution), OK);
        fmu.init(0.0, Some(1.1));
        for k in 0..1100 {
            let t = k as f64 * 1e-3;
            let before = *state;
            unsafe { assert_eq!(fmi2GetFMUstate(fmu.c, state), OK) };
            if !before.is_null() {
                assert_eq!(*state, before, "a state of ours is overwritten, not replaced");
            }
            assert_eq!(fmu.step(t, 1e-3), OK);
            if k % 3 == 0 {
                unsafe { assert_eq!(fmi2SetFMUstate(fmu.c, *state), OK) };
                assert_eq!(fmu.step(t, 1e-3), OK);
            }
        }
        outputs.map(|n| fmu.real(n).to_bits())
    };
    assert_eq!(rolled_back(45, &mut state), straight(45));
    unsafe { assert_eq!(fmi2Reset(fmu.c), OK) };
    assert_eq!(rolled_back(30, &mut state), straight(30));
    unsafe { assert_eq!(fmi2Reset(fmu.c), OK) };
    assert_eq!(rolled_back(60, &mut state), straight(60));
    unsafe { assert_eq!(fmi2FreeFMUstate(fmu.c, &mut state), OK) };
}

/// A state deserialized and set into an instance leaves it stepping on every core, as an
/// instance's own model does (a model read from bytes alone has one kernel thread).
#[test]
fn a_state_from_bytes_keeps_the_instance_on_every_core() {
    use hipwear::fmi2::{Instance, Snapshot, Status};
    let mut instance = Instance::new("states".into(), None, false);
    let settings = [vr("input_source"), vr("mesh_resolution")];
    assert_eq!(instance.set_integer(&settings, &[2, 45]), Status::Ok);
    assert_eq!(instance.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(instance.enter_initialization_mode(), Status::Ok);
    assert_eq!(instance.exit_initialization_mode(), Status::Ok);
    for k in 0..100 {
        assert_eq!(instance.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
    }
    let threads = |i: &Instance| i.model().expect("a model").threads().count();
    let every_core = threads(&instance);
    assert_eq!(every_core, std::thread::available_parallelism().map_or(1, |n| n.get()));
    let restored = Snapshot::from_bytes(&instance.snapshot().to_bytes()).unwrap();
    instance.restore(&restored);
    assert_eq!(threads(&instance), every_core, "the restored instance's kernel threads");
}

#[test]
fn a_host_tolerance_that_replaces_relative_tolerance_is_logged() {
    let fmu = Fmu::ours();
    unsafe {
        assert_eq!(fmi2SetDebugLogging(fmu.c, 1, 0, null()), OK);
        assert_eq!(fmi2SetupExperiment(fmu.c, 1, 1e-4, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
        assert_eq!(fmi2ExitInitializationMode(fmu.c), OK);
    }
    let logged: Vec<String> = fmu.messages.lock().unwrap().iter().map(|m| m.2.clone()).collect();
    assert!(
        logged
            .iter()
            .any(|m| m.contains("tolerance 0.0001") && m.contains("replaces relative_tolerance = 0.000001")),
        "{logged:?}"
    );
}

#[test]
fn a_run_under_kang2009_logs_that_its_outputs_are_the_largest_elements() {
    let logged_with = |law: i32| {
        let fmu = Fmu::ours();
        assert_eq!(fmu.set_integer("wear_law", law), OK);
        unsafe { assert_eq!(fmi2SetDebugLogging(fmu.c, 1, 0, null()), OK) };
        fmu.init(0.0, None);
        let logged: Vec<String> = fmu.messages.lock().unwrap().iter().map(|m| m.2.clone()).collect();
        logged
            .iter()
            .any(|m| m == hipwear::fmi2::instance::KANG2009_OUTPUTS_ARE_ELEMENTS)
    };
    // The enumeration's items from 1: kang2008, kang2009, constant.
    assert!(logged_with(2));
    assert!(!logged_with(1));
    assert!(!logged_with(3));
}

#[test]
fn reset_returns_to_the_instantiated_state() {
    let fmu = builtin_cycle(45);
    unsafe { assert_eq!(fmi2Reset(fmu.c), OK) };
    let mut rho = 0;
    unsafe { assert_eq!(fmi2GetInteger(fmu.c, &vr("mesh_resolution"), 1, &mut rho), ERROR) };
    let fmu = builtin_cycle(45);
    unsafe { assert_eq!(fmi2Reset(fmu.c), OK) };
    fmu.init(0.0, None);
    unsafe { assert_eq!(fmi2GetInteger(fmu.c, &vr("mesh_resolution"), 1, &mut rho), OK) };
    assert_eq!(
        rho,
        hipwear::params::Params::default().grid().mesh_resolution as i32,
        "back to the defaults: the grid chosen from accuracy"
    );
    assert_eq!(fmu.real("wear_volume"), 0.0);
}

#[test]
fn parameters_read_back_and_strings_work() {
    let fmu = Fmu::ours();
    let dir = CString::new("/tmp/x").unwrap();
    let p = dir.as_ptr();
    unsafe { assert_eq!(fmi2SetString(fmu.c, &vr("results_dir"), 1, &p), OK) };
    fmu.init(0.0, None);
    let mut out: *const c_char = null();
    unsafe { assert_eq!(fmi2GetString(fmu.c, &vr("results_dir"), 1, &mut out), OK) };
    assert_eq!(unsafe { CStr::from_ptr(out) }.to_str().unwrap(), "/tmp/x");
    assert_eq!(fmu.real("head_diameter"), 0.028);
    assert!(vr("head_diameter") >= PARAMETER_BASE);
}

#[test]
fn log_categories_are_honoured() {
    let fmu = Fmu::ours();
    let category = CString::new("logStatusDiscard").unwrap();
    let list = [category.as_ptr()];
    unsafe { assert_eq!(fmi2SetDebugLogging(fmu.c, 1, 1, list.as_ptr()), OK) };
    fmu.init(0.0, None);
    assert_eq!(fmu.step(0.0, 1e-3), OK);
    let mut status = 0u32;
    unsafe { assert_eq!(fmi2GetStatus(fmu.c, 0, &mut status), DISCARD) };
    assert_eq!(
        fmu.messages
            .lock()
            .unwrap()
            .iter()
            .filter(|m| m.1 == "logStatusDiscard")
            .count(),
        1
    );
    let unknown = CString::new("logNothing").unwrap();
    let list = [unknown.as_ptr()];
    unsafe { assert_eq!(fmi2SetDebugLogging(fmu.c, 1, 1, list.as_ptr()), 1) };
}

#[test]
fn results_are_written_at_terminate() {
    let dir = std::env::temp_dir().join(format!("hipwear-fmu-results-{}", std::process::id()));
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_string("results_dir", dir.to_str().unwrap()), OK);
    assert_eq!(fmu.set_integer("mesh_resolution", 16), OK);
    fmu.init(0.0, None);
    assert_eq!(fmu.step(0.0, 0.01), OK);
    unsafe { assert_eq!(fmi2Terminate(fmu.c), OK) };
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert!(summary.get("creep_mm").is_some());
    let maps = std::fs::read_to_string(dir.join("maps.csv")).unwrap();
    assert_eq!(maps.lines().count(), 1 + 8 * 32);
    std::fs::remove_dir_all(&dir).ok();
    // An unwritable folder is a logged error; the outputs stay readable.
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_string("results_dir", "/proc/hipwear-cannot-write-here"), OK);
    assert_eq!(fmu.set_integer("mesh_resolution", 16), OK);
    fmu.init(0.0, None);
    assert_eq!(fmu.step(0.0, 0.01), OK);
    unsafe { assert_eq!(fmi2Terminate(fmu.c), ERROR) };
    assert!(fmu.errors().iter().any(|m| m.contains("could not write")));
    assert!(fmu.real("contact_force").is_finite());
}

#[test]
fn the_summary_written_at_terminate_holds_the_warnings_the_run_logged() {
    let dir = std::env::temp_dir().join(format!("hipwear-fmu-warnings-{}", std::process::id()));
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_string("results_dir", dir.to_str().unwrap()), OK);
    assert_eq!(fmu.set_integer("mesh_resolution", 16), OK);
    unsafe {
        assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 1, 0.01), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
    }
    assert_eq!(fmu.set_real("hip_force_y", 2000.0), OK);
    unsafe { assert_eq!(fmi2ExitInitializationMode(fmu.c), OK) };
    // Two episodes of flexion in degrees sent as radians, each logged.
    for (k, flexion) in [30.0, 0.3, 30.0, 0.3].into_iter().enumerate() {
        assert_eq!(fmu.set_real("hip_flexion", flexion), OK);
        fmu.step(k as f64 * 1e-3, 1e-3);
    }
    unsafe { assert_eq!(fmi2Terminate(fmu.c), OK) };
    let logged: Vec<String> = fmu
        .messages
        .lock()
        .unwrap()
        .iter()
        .filter(|m| m.0 == 1)
        .map(|m| m.2.clone())
        .collect();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let warnings = crate::support::cli::warnings(&summary);
    // Each episode's sentence once, as logged (fmi2Terminate's own under its prefix).
    let flexion = warnings.iter().filter(|w| w.contains("hip_flexion = 30 rad")).count();
    assert_eq!(flexion, 2, "{warnings:?}");
    let unprefixed: Vec<&str> = logged.iter().map(|m| m.trim_start_matches("fmi2Terminate: ")).collect();
    assert_eq!(warnings, unprefixed);
}

/// A run too long to keep its samples warns at its first step, and its summary says so once.
#[test]
fn the_summary_of_a_run_too_long_to_keep_its_samples_says_so_once() {
    let dir = std::env::temp_dir().join(format!("hipwear-fmu-record-full-{}", std::process::id()));
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_string("results_dir", dir.to_str().unwrap()), OK);
    assert_eq!(fmu.set_integer("input_source", 2), OK);
    assert_eq!(fmu.set_integer("mesh_resolution", 16), OK);
    // 1,000 s of samples at the grid's interval: more than the record holds.
    fmu.init(0.0, Some(1000.0));
    assert_eq!(fmu.step(0.0, 1e-2), 1, "fmi2Warning: the samples cannot be kept");
    unsafe { assert_eq!(fmi2Terminate(fmu.c), OK) };
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let full = summary["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|w| w.as_str() == Some(hipwear::surface::peak_search::RECORD_FULL))
        .count();
    assert_eq!(full, 1, "{}", summary["warnings"]);
}

#[test]
fn the_fmu_refuses_surface_updates_with_a_sentence() {
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_integer("geometry_update_cycles", 250_000), OK);
    unsafe {
        assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
        assert_eq!(fmi2ExitInitializationMode(fmu.c), ERROR);
    }
    let errors = fmu.errors();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(
        errors[0].contains("geometry_update_cycles = 250000") && errors[0].contains("hipwear simulate"),
        "{errors:?}"
    );
}

/// The builtin cycle's loads and angles at `t` (N, rad), as a host would send them.
fn builtin_inputs(t: f64) -> [f64; 6] {
    use hipwear::gait::GaitSignal;
    let walking = hipwear::gait::BuiltinWalking {
        body_weight: Params::default().body_weight(),
        side: Params::default().side,
    };
    let s = walking.sample(t);
    [s.load.x, s.load.y, s.load.z, s.angles[0], s.angles[1], s.angles[2]]
}

fn drive_with_builtin_loads(inputs_in_initialization: bool) -> (Vec<u32>, Vec<String>) {
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_integer("mesh_resolution", 45), OK);
    let names = hipwear::gait::readers::csv::SIGNALS;
    unsafe {
        assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
    }
    if inputs_in_initialization {
        for (name, value) in names.iter().zip(builtin_inputs(0.0)) {
            assert_eq!(fmu.set_real(name, value), OK);
        }
    }
    unsafe { assert_eq!(fmi2ExitInitializationMode(fmu.c), OK) };
    let mut statuses = Vec::new();
    for k in 0..20 {
        for (name, value) in names.iter().zip(builtin_inputs(k as f64 * 1e-3)) {
            assert_eq!(fmu.set_real(name, value), OK);
        }
        let status = fmu.step(k as f64 * 1e-3, 1e-3);
        statuses.push(status);
        if status != OK {
            break;
        }
    }
    let logged = fmu.messages.lock().unwrap().iter().map(|m| m.2.clone()).collect();
    (statuses, logged)
}

/// A host that leaves initialization unloaded and then sends the walking load throws the
/// head at the cup; frictionless, it slides to the rim and the step is discarded as a
/// dislocation, with the sentence naming the fix. With the first inputs set in
/// initialization the same loads run (docs/coupling.md, "Start the FMU under its first load").
#[test]
fn an_unloaded_start_that_dislocates_says_to_set_the_first_inputs_in_initialization() {
    let (statuses, logged) = drive_with_builtin_loads(false);
    assert_eq!(statuses.last(), Some(&DISCARD), "{statuses:?}");
    let sentence = logged
        .iter()
        .find(|m| m.contains("dislocates"))
        .expect("the dislocation is logged");
    assert!(
        sentence.contains("set the first inputs in initialization mode"),
        "{sentence}"
    );
    let (statuses, _) = drive_with_builtin_loads(true);
    assert!(statuses.iter().all(|s| *s == OK), "{statuses:?}");
}
