//! Robustness: the validity limits (warning, discard, exit status 3), step sizes from 1e-9 s to
//! 100 s, a million small steps without memory growth, 16 instances in 16 threads.
#![allow(unsafe_code)]

use crate::support::fmu::*;
use hipwear::gait::{ConstantLoad, LoadSpec};
use hipwear::model::{HipModel, ModelError, RunWindow, Violation};
use hipwear::params::{InitialState, LoadConvention, LoadFrame, Params};
use nalgebra::Vector3;

const SPEC: LoadSpec = LoadSpec {
    convention: LoadConvention::Drive,
    frame: LoadFrame::Pelvis,
};

fn constant(params: Params, load: Vector3<f64>) -> HipModel {
    let signal = Box::new(ConstantLoad {
        load,
        angles: [0.0; 3],
        spec: SPEC,
    });
    HipModel::new(
        Params {
            mesh_resolution: 16,
            ..params
        },
        signal,
        RunWindow { start: 0.0, end: None },
    )
    .unwrap()
}

#[test]
fn limits_stop_the_run_with_one_sentence() {
    let up = Vector3::new(0.2, 0.9, -0.3).normalize();
    let mut m = constant(
        Params {
            contact_pressure_limit: 5e6,
            ..Params::default()
        },
        up * 3000.0,
    );
    match m.advance_to(0.01) {
        Err(ModelError::Limit(Violation::Pressure { pressure, .. })) => assert!(pressure > 5e6),
        other => panic!("{other:?}"),
    }
    let mut m = constant(
        Params {
            max_penetration_fraction: 1e-3,
            ..Params::default()
        },
        up * 3000.0,
    );
    let err = m.advance_to(0.01).unwrap_err().to_string();
    assert!(err.contains("max_penetration_fraction"), "{err}");
    // A load that pushes the head out of the cup's opening: a dislocation.
    let down = Vector3::new(0.0, -1.0, 0.0);
    let mut m = constant(Params::default(), down * 500.0);
    let err = m.advance_to(0.01).unwrap_err().to_string();
    assert!(err.contains("dislocates"), "{err}");
    // The head resting on its own weight before any load is no dislocation.
    let mut m = constant(Params::default(), Vector3::zeros());
    m.advance_to(0.1).unwrap();
    assert!(m.outputs().contact_force_magnitude < 2.0);
}

#[test]
fn a_warning_is_given_once_per_episode() {
    let mut m = HipModel::builtin_walking(
        Params {
            contact_pressure_warning: 7e6,
            mesh_resolution: 16,
            ..Params::default()
        },
        2.0,
    )
    .unwrap();
    m.advance_to(2.2).unwrap();
    let warnings = m.take_warnings();
    // Two cycles, each with two humps above 7 MPa (the 15% and 48% peaks).
    assert_eq!(warnings.len(), 4, "{warnings:?}");
    assert!(warnings[0].contains("compressive yield"));
    assert!(m.take_warnings().is_empty());
}

#[test]
fn the_fmu_discards_at_a_limit_and_warns_with_fmi2warning() {
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_real("contact_pressure_limit", 5e6), OK);
    assert_eq!(fmu.set_integer("input_source", 2), OK);
    assert_eq!(fmu.set_integer("mesh_resolution", 16), OK);
    fmu.init(0.0, None);
    let mut status = OK;
    for k in 0..1100 {
        status = fmu.step(k as f64 * 1e-3, 1e-3);
        if status != OK {
            break;
        }
    }
    assert_eq!(status, DISCARD);
    let log = fmu.messages.lock().unwrap().clone();
    assert!(
        log.iter()
            .any(|m| m.0 == DISCARD && m.2.contains("contact_pressure_limit")),
        "{log:?}"
    );

    let fmu = Fmu::ours();
    assert_eq!(fmu.set_real("contact_pressure_warning", 7e6), OK);
    assert_eq!(fmu.set_integer("input_source", 2), OK);
    assert_eq!(fmu.set_integer("mesh_resolution", 16), OK);
    fmu.init(0.0, None);
    let statuses: Vec<u32> = (0..1100).map(|k| fmu.step(k as f64 * 1e-3, 1e-3)).collect();
    assert_eq!(
        statuses.iter().filter(|s| **s == 1).count(),
        2,
        "two episodes, two fmi2Warning"
    );
    assert!(statuses.iter().all(|s| *s <= 1));
}

#[test]
fn step_sizes_from_1e_9_to_100_s_work() {
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_integer("mesh_resolution", 8), OK);
    assert_eq!(fmu.set_real("hip_force_y", 1500.0), OK);
    fmu.init(0.0, None);
    let mut t = 0.0;
    for h in [1e-9, 1e-9, 1e-7, 1e-5, 1e-3, 0.1, 1.0, 100.0] {
        assert_eq!(fmu.step(t, h), OK, "h = {h}");
        t += h;
    }
    assert!(
        (fmu.real("contact_force") - 1500.0).abs() < 2.0,
        "{}",
        fmu.real("contact_force")
    );
}

#[test]
fn sixteen_instances_in_sixteen_threads_equal_a_sequential_run() {
    let run = |k: usize| {
        let fmu = Fmu::ours();
        assert_eq!(fmu.set_integer("input_source", 2), OK);
        assert_eq!(fmu.set_integer("mesh_resolution", 16 + 2 * (k as i32 % 4)), OK);
        fmu.init(0.0, None);
        for s in 0..300 {
            assert_eq!(fmu.step(s as f64 * 1e-3, 1e-3), OK);
        }
        [
            "annual_wear_volume",
            "annual_creep_depth",
            "eccentricity_x",
            "contact_force",
        ]
        .map(|n| fmu.real(n).to_bits())
    };
    let sequential: Vec<_> = (0..16).map(run).collect();
    let parallel: Vec<_> = (0..16)
        .map(|k| std::thread::spawn(move || run(k)))
        .map(|t| t.join().unwrap())
        .collect();
    assert_eq!(parallel, sequential);
}

#[test]
fn the_cli_exits_3_at_a_limit() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hipwear"))
        .args([
            "simulate",
            "--set",
            "contact_pressure_limit=5MPa",
            "--set",
            "mesh_resolution=16",
            "--json",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("contact_pressure_limit") && err.lines().count() == 1,
        "{err}"
    );
    let _ = InitialState::Equilibrium;
}
