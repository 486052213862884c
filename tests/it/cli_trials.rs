//! Raw recorded trials as users bring them (issue table of docs/studies.md, "Running a raw
//! trial"): several strides at their own cadences, partial strides at both ends, sensor
//! noise, separate time bases for motion and forces, and every mistake that once gave a
//! confident wrong answer, each with its exit status and the key words of its sentence.

use crate::support::cli::{figure, hipwear, json, rel, scratch};
use hipwear::gait::builtin::{BuiltinWalking, WALKING_PERIOD};
use hipwear::gait::kinematics::femur_rotation;
use hipwear::gait::GaitSignal;
use hipwear::params::Side;
use std::fmt::Write as _;
use std::path::Path;

/// A trial made of the builtin cycle, time-scaled stride by stride.
struct TrialSpec {
    /// Duration of each stride, s.
    strides: Vec<f64>,
    /// Share of a stride recorded before the first heel strike's cycle start, and after the
    /// last stride's end (partial strides), 1.
    lead: f64,
    tail: f64,
    /// Sample rates of the motion and of the forces, Hz.
    motion_hz: f64,
    forces_hz: f64,
    /// Force noise, N (deterministic).
    noise: f64,
    /// Noise on the hip angles, deg (deterministic, uniform with this standard deviation).
    angle_noise: f64,
    side: Side,
    /// Angles written in degrees (with inDegrees=yes) or radians (inDegrees=no).
    degrees: bool,
    /// The header's inDegrees word.
    header_degrees: bool,
    /// Pelvis orientation in ground, rad.
    pelvis: [f64; 3],
}

impl Default for TrialSpec {
    fn default() -> Self {
        TrialSpec {
            strides: vec![WALKING_PERIOD; 2],
            lead: 0.3,
            tail: 0.4,
            motion_hz: 100.0,
            forces_hz: 200.0,
            noise: 0.0,
            angle_noise: 0.0,
            side: Side::Right,
            degrees: true,
            header_degrees: true,
            pelvis: [8f64.to_radians(), (-4f64).to_radians(), 3f64.to_radians()],
        }
    }
}

impl TrialSpec {
    /// Start and end of the recording, s (the first stride's cycle starts at 0).
    fn span(&self) -> (f64, f64) {
        let total: f64 = self.strides.iter().sum();
        (
            -self.lead * self.strides[0],
            total + self.tail * self.strides[self.strides.len() - 1],
        )
    }

    /// The builtin cycle's sample at trial time `t`: strides time-scaled, partial strides
    /// continued at the first and last stride's cadence.
    fn sample(&self, t: f64) -> hipwear::gait::GaitSample {
        let walk = BuiltinWalking {
            body_weight: 833.85,
            side: self.side,
        };
        let mut start = 0.0;
        let last = self.strides.len() - 1;
        let mut k = 0;
        while k < last && t >= start + self.strides[k] {
            start += self.strides[k];
            k += 1;
        }
        let phase = if t < 0.0 {
            t / self.strides[0]
        } else {
            (t - start) / self.strides[k]
        };
        walk.sample(phase * WALKING_PERIOD)
    }

    /// Writes `ik.mot` and `jr.sto` (the reaction on the femur in ground) into `dir`, with
    /// the force columns named by `columns` (x, y, z). Returns the two paths.
    fn write(&self, dir: &Path, columns: [&str; 3]) -> (String, String) {
        let (a, b) = self.span();
        let s = if self.side == Side::Left { "l" } else { "r" };
        let motion_rows = ((b - a) * self.motion_hz).floor() as usize;
        let scale = if self.degrees {
            180.0 / std::f64::consts::PI
        } else {
            1.0
        };
        let mut motion = String::new();
        let _ = write!(
            motion,
            "Coordinates\nversion=1\nnRows={}\nnColumns=7\ninDegrees={}\nendheader\ntime\tpelvis_tilt\tpelvis_list\tpelvis_rotation\thip_flexion_{s}\thip_adduction_{s}\thip_rotation_{s}\n",
            motion_rows + 1,
            if self.header_degrees { "yes" } else { "no" }
        );
        let mut angle_seed = 11u64;
        for k in 0..=motion_rows {
            let t = a + k as f64 / self.motion_hz;
            let x = self.sample(t);
            let p = self.pelvis.map(|v| v * scale);
            let mut h = x.angles.map(|v| v * scale);
            for a in h.iter_mut() {
                // Uniform noise of standard deviation `angle_noise` (half-width sqrt(3) sd).
                angle_seed = angle_seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let u = (angle_seed >> 11) as f64 / (1u64 << 53) as f64;
                *a += self.angle_noise.to_radians() * scale * 3f64.sqrt() * (2.0 * u - 1.0);
            }
            let _ = writeln!(
                motion,
                "{t:.6}\t{}\t{}\t{}\t{}\t{}\t{}",
                p[0], p[1], p[2], h[0], h[1], h[2]
            );
        }
        let forces_rows = ((b - a) * self.forces_hz).floor() as usize;
        let mut forces = String::new();
        let _ = write!(
            forces,
            "JointReaction\nversion=1\nnRows={}\nnColumns=4\ninDegrees=yes\nendheader\ntime\t{}\n",
            forces_rows + 1,
            columns.join("\t")
        );
        let r = femur_rotation(self.pelvis);
        let mut seed = 7u64;
        for k in 0..=forces_rows {
            let t = a + k as f64 / self.forces_hz;
            let ground = -(r * self.sample(t).load);
            let mut noisy = [0.0; 3];
            for (n, v) in noisy.iter_mut().zip(ground.iter()) {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                *n = v + self.noise * (((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5);
            }
            let _ = writeln!(forces, "{t:.6}\t{}\t{}\t{}", noisy[0], noisy[1], noisy[2]);
        }
        let (m, f) = (dir.join("ik.mot"), dir.join("jr.sto"));
        std::fs::write(&m, motion).unwrap();
        std::fs::write(&f, forces).unwrap();
        (m.to_str().unwrap().into(), f.to_str().unwrap().into())
    }
}

const GROUND_R: [&str; 3] = [
    "hip_r_on_femur_r_in_ground_fx",
    "hip_r_on_femur_r_in_ground_fy",
    "hip_r_on_femur_r_in_ground_fz",
];
const COARSE: [&str; 6] = [
    "--set",
    "mesh_resolution=90",
    "--set",
    "wear_sample_interval=7e-4",
    "--quiet",
    "--json",
];

fn run(files: &(String, String), extra: &[&str]) -> std::process::Output {
    let mut args = vec!["simulate", "--motion", &files.0, "--forces", &files.1];
    args.extend_from_slice(&COARSE);
    args.extend_from_slice(extra);
    hipwear(&args)
}

/// Exit status and standard error of a run expected to fail.
fn failure(files: &(String, String), extra: &[&str]) -> (i32, String) {
    let out = run(files, extra);
    assert!(out.stdout.is_empty(), "a failed run prints no summary");
    (
        out.status.code().unwrap(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn builtin() -> serde_json::Value {
    let mut args = vec!["simulate"];
    args.extend_from_slice(&COARSE);
    json(&hipwear(&args))
}

const KEYS: [&[&str]; 4] = [
    &["linear_wear_mm_per_year", "kang2008"],
    &["volumetric_wear_mm3_per_year", "kang2008"],
    &["creep_mm"],
    &["max_sliding_distance_mm"],
];

#[test]
fn a_raw_multi_stride_trial_gives_the_builtin_figures_per_stride() {
    let dir = scratch("trial-raw");
    let spec = TrialSpec {
        strides: vec![WALKING_PERIOD; 3],
        noise: 20.0,
        ..TrialSpec::default()
    };
    let files = spec.write(&dir, GROUND_R);
    let out = run(&files, &[]);
    let summary = json(&out);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("partial strides"), "{stderr}");
    assert_eq!(summary["stride_count"].as_f64(), Some(3.0));
    let strides = summary["strides"].as_array().unwrap();
    assert_eq!(strides.len(), 3);
    for s in strides {
        assert!(rel(s["duration_s"].as_f64().unwrap(), WALKING_PERIOD) < 2e-3, "{s}");
    }
    let reference = builtin();
    for key in KEYS {
        assert!(rel(figure(&summary, key), figure(&reference, key)) < 5e-3, "{key:?}");
    }
    let spread = &summary["stride_spread"];
    assert!(figure(spread, &["min", "creep_mm"]) <= figure(spread, &["max", "creep_mm"]));
    assert_eq!(summary["warnings"].as_array().map(Vec::len), Some(0));
    let window = summary["window_s"].as_array().unwrap();
    assert!(window[0].as_f64().unwrap() > 0.0 && window[1].as_f64().unwrap() < 3.0 * WALKING_PERIOD + 0.2);
}

#[test]
fn strides_at_their_own_cadence_are_found_and_a_window_selects_them() {
    let dir = scratch("trial-cadence");
    let spec = TrialSpec {
        strides: vec![1.0, 1.2, 1.1, 0.95],
        ..TrialSpec::default()
    };
    let files = spec.write(&dir, GROUND_R);
    let summary = json(&run(&files, &[]));
    let durations: Vec<f64> = summary["strides"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["duration_s"].as_f64().unwrap())
        .collect();
    assert_eq!(durations.len(), 4, "{durations:?}");
    // A heel strike lies a tenth into its stride's cycle, so a stride between two cadences
    // takes a tenth of their difference from the next one.
    for (k, d) in durations.iter().enumerate() {
        let (this, next) = (spec.strides[k], *spec.strides.get(k + 1).unwrap_or(&spec.strides[k]));
        assert!((d - this).abs() <= 0.15 * (next - this).abs() + 2e-3, "{durations:?}");
    }
    // A window around the second and third strides runs just those two.
    let windowed = json(&run(&files, &["--from", "0.9", "--to", "3.5"]));
    assert_eq!(windowed["stride_count"].as_f64(), Some(2.0));
    // --strides N takes the window as N equal strides.
    let forced = json(&run(&files, &["--from", "0.0", "--to", "2.2", "--strides", "2"]));
    assert_eq!(forced["stride_count"].as_f64(), Some(2.0));
    assert!(rel(figure(&forced, &["cycle_period_s"]), 1.1) < 1e-12);
}

#[test]
fn a_left_trial_is_read_as_the_left_hip_without_options() {
    let dir = scratch("trial-left");
    let spec = TrialSpec {
        side: Side::Left,
        ..TrialSpec::default()
    };
    let columns = [
        "hip_l_on_femur_l_in_ground_fx",
        "hip_l_on_femur_l_in_ground_fy",
        "hip_l_on_femur_l_in_ground_fz",
    ];
    let files = spec.write(&dir, columns);
    let left = json(&run(&files, &[]));
    assert_eq!(left["parameters"]["side"], "left");
    let reference = builtin();
    for key in KEYS {
        assert!(rel(figure(&left, key), figure(&reference, key)) < 5e-3, "{key:?}");
    }
    let (status, e) = failure(&files, &["--set", "side=right"]);
    assert_eq!(status, 2, "{e}");
    assert!(e.contains("--set side=right") && e.contains("left hip"), "{e}");
}

#[test]
fn options_that_contradict_the_column_names_are_errors() {
    let dir = scratch("trial-contradict");
    let files = TrialSpec::default().write(&dir, GROUND_R);
    for (flag, value, words) in [
        ("--force-frame", "femur", "ground frame"),
        ("--force-frame", "pelvis", "ground frame"),
        ("--force-on", "pelvis", "acts on the femur"),
        ("--set", "side=left", "right hip"),
    ] {
        let (status, e) = failure(&files, &[flag, value]);
        assert_eq!(status, 2, "{flag} {value}: {e}");
        assert!(
            e.contains("jr.sto") && e.contains("contradicts") && e.contains(words),
            "{e}"
        );
        assert_eq!(e.lines().count(), 1, "one sentence: {e}");
    }
    // The right options are accepted.
    assert!(run(&files, &["--force-frame", "ground", "--force-on", "femur"])
        .status
        .success());
}

#[test]
fn moment_columns_and_unknown_columns_are_named_briefly() {
    let dir = scratch("trial-columns");
    let moments = [
        "hip_r_on_femur_r_in_ground_mx",
        "hip_r_on_femur_r_in_ground_my",
        "hip_r_on_femur_r_in_ground_mz",
    ];
    let files = TrialSpec::default().write(&dir, moments);
    let (status, e) = failure(&files, &["--force-columns", &moments.join(",")]);
    assert_eq!(status, 2, "{e}");
    assert!(e.contains("moment"), "{e}");
    let (status, e) = failure(&files, &[]);
    assert_eq!(status, 2, "{e}");
    assert!(
        e.contains("no hip joint reaction columns") && e.contains("closest names"),
        "{e}"
    );
    assert!(e.len() < 1200, "{} characters: {e}", e.len());
    let (status, e) = failure(&files, &["--force-columns", "hip_r_on_femur_r_in_ground_fx,b,c"]);
    assert_eq!(status, 2, "{e}");
    assert!(
        e.contains("column `hip_r_on_femur_r_in_ground_fx`") && e.contains("closest names"),
        "{e}"
    );
}

#[test]
fn a_load_far_below_body_weight_is_an_error() {
    let dir = scratch("trial-small-load");
    let files = TrialSpec::default().write(&dir, GROUND_R);
    let (status, e) = failure(&files, &["--set", "body_mass=1000"]);
    assert_eq!(status, 2, "{e}");
    assert!(e.contains("body weights") && e.contains("moments"), "{e}");
}

#[test]
fn angle_units_that_contradict_the_header_are_caught() {
    let dir = scratch("trial-units");
    let degrees_as_radians = TrialSpec {
        header_degrees: false,
        ..TrialSpec::default()
    };
    let files = degrees_as_radians.write(&dir, GROUND_R);
    let (status, e) = failure(&files, &[]);
    assert_eq!(status, 2, "{e}");
    assert!(
        e.contains("ik.mot") && e.contains("look like degrees") && e.contains("inDegrees=yes"),
        "{e}"
    );
    let radians_as_degrees = TrialSpec {
        degrees: false,
        ..TrialSpec::default()
    };
    let files = radians_as_degrees.write(&dir, GROUND_R);
    let (status, e) = failure(&files, &[]);
    assert_eq!(status, 2, "{e}");
    assert!(e.contains("look like radians"), "{e}");
}

#[test]
fn time_ranges_windows_and_periods_outside_the_data_are_errors() {
    let dir = scratch("trial-ranges");
    let files = TrialSpec::default().write(&dir, GROUND_R);
    // A force file that ends early.
    let forces = std::fs::read_to_string(&files.1).unwrap();
    let short: String = forces
        .lines()
        .filter(|l| {
            l.split('\t')
                .next()
                .and_then(|t| t.parse::<f64>().ok())
                .is_none_or(|t| t <= 1.25)
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let short_path = dir.join("short.sto").to_str().unwrap().to_string();
    std::fs::write(&short_path, short).unwrap();
    let cut = (files.0.clone(), short_path);
    let (status, e) = failure(&cut, &[]);
    assert_eq!(status, 2, "{e}");
    assert!(
        e.contains("short.sto") && e.contains("differs from the motion's") && e.contains("--from"),
        "{e}"
    );
    // A window inside both files runs.
    assert!(run(&cut, &["--from", "0.0", "--to", "1.2"]).status.success());
    let (status, e) = failure(&files, &["--from", "0.0", "--to", "9.0"]);
    assert_eq!(status, 2, "{e}");
    assert!(
        e.contains("outside its data") && e.contains("ik.mot covers") && e.contains("jr.sto covers"),
        "{e}"
    );
    let (status, e) = failure(&files, &["--from", "0.1", "--to", "1.2", "--period", "2.0"]);
    assert_eq!(status, 2, "{e}");
    assert!(e.contains("--period 2") && e.contains("longer than the data"), "{e}");
    let (status, e) = failure(&files, &["--cycles", "2"]);
    assert_eq!(status, 2, "{e}");
    assert!(e.contains("holds 2 strides"), "{e}");
}

#[test]
fn a_flipped_force_without_names_dislocates_with_its_likely_causes() {
    let dir = scratch("trial-flipped");
    let plain = ["Fx", "Fy", "Fz"];
    let files = TrialSpec::default().write(&dir, plain);
    // The names tell nothing: the reaction read as the drive pulls the head out of the cup.
    let (status, e) = failure(
        &files,
        &[
            "--force-columns",
            "Fx,Fy,Fz",
            "--force-frame",
            "ground",
            "--force-on",
            "pelvis",
        ],
    );
    assert_eq!(status, 3, "{e}");
    assert!(
        e.contains("at t = ") && e.contains("--force-on") && e.contains("units"),
        "{e}"
    );
    assert!(run(&files, &["--force-columns", "Fx,Fy,Fz", "--force-frame", "ground"])
        .status
        .success());
}

#[test]
fn copies_of_the_builtin_cycle_give_its_annual_figures() {
    let dir = scratch("trial-copies");
    let csv = String::from_utf8(hipwear(&["cycle", "builtin_walking"]).stdout).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap().to_string();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let cycle = &rows[..rows.len() - 1]; // 0 to 1.099 s: the last row is the first again
    let reference = builtin();
    for (k, extra) in [(1, false), (2, true), (3, false), (5, true)] {
        let (a, b) = if extra {
            (-550i64, k * 1100 + 550)
        } else {
            (0, k * 1100)
        };
        let mut text = header.clone() + "\n";
        for i in a..=b {
            let mut row = cycle[i.rem_euclid(1100) as usize].clone();
            row[0] = i as f64 * 1e-3;
            text += &row.iter().map(|v| format!("{v}")).collect::<Vec<_>>().join(",");
            text += "\n";
        }
        let path = dir.join(format!("copies{k}{extra}.csv"));
        std::fs::write(&path, text).unwrap();
        let mut args = vec!["simulate", "--gait", path.to_str().unwrap()];
        args.extend_from_slice(&COARSE);
        let summary = json(&hipwear(&args));
        for key in KEYS {
            assert!(
                rel(figure(&summary, key), figure(&reference, key)) < 5e-3,
                "{k} copies, extra {extra}: {key:?}"
            );
        }
    }
}

/// Forces recorded at 1 kHz with noise drive the head's undamped swing in the cup
/// (docs/coupling.md, "The head's swing in the cup"): the summary's `swing_share` rises from
/// below 1% without noise to far above the 5% warning, the run warns with the share, and the
/// wear follows the swing; the same noise at 200 Hz stays below the warning.
#[test]
fn noisy_forces_at_1_khz_drive_the_swing_and_are_warned_of() {
    let swing = |name: &str, forces_hz: f64, noise: f64| {
        let spec = TrialSpec {
            forces_hz,
            noise,
            ..TrialSpec::default()
        };
        json(&run(&spec.write(&scratch(name), GROUND_R), &[]))
    };
    let quiet = swing("swing-quiet", 1000.0, 0.0);
    let noisy = swing("swing-noisy", 1000.0, 20.0);
    let slower = swing("swing-slower", 200.0, 20.0);
    let share = |s: &serde_json::Value| s["swing_share"].as_f64().unwrap();
    let warned = |s: &serde_json::Value| {
        s["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("swings across the contact normal"))
    };
    assert!(share(&quiet) < 0.01 && !warned(&quiet), "{}", quiet["swing_share"]);
    assert!(share(&noisy) > 0.2 && warned(&noisy), "{}", noisy["swing_share"]);
    assert!(share(&slower) < 0.05 && !warned(&slower), "{}", slower["swing_share"]);
    let wear = |s: &serde_json::Value| figure(s, KEYS[0]);
    assert!(
        wear(&noisy) > 1.1 * wear(&quiet),
        "{} against {}",
        wear(&noisy),
        wear(&quiet)
    );
}

/// Noise on the hip angles adds sliding and cross-shear (docs/studies.md, "Noise in the
/// motion"): the run warns of it, and `--lowpass-angles 6` gives the noise-free figures back.
#[test]
fn noise_on_the_angles_is_warned_of_and_a_low_pass_removes_it() {
    let trial = |name: &str, angle_noise: f64| {
        let spec = TrialSpec {
            angle_noise,
            ..TrialSpec::default()
        };
        spec.write(&scratch(name), GROUND_R)
    };
    let (quiet, noisy) = (trial("angles-quiet", 0.0), trial("angles-noisy", 0.2));
    let reference = json(&run(&quiet, &[]));
    let warned = |s: &serde_json::Value| {
        s["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("the hip angles carry"))
    };
    assert!(!warned(&reference), "{}", reference["warnings"]);
    let raw = json(&run(&noisy, &[]));
    assert!(warned(&raw), "{}", raw["warnings"]);
    let wear = ["linear_wear_mm_per_year", "kang2008"];
    assert!(
        figure(&raw, &wear) > 1.05 * figure(&reference, &wear),
        "the noise adds wear"
    );
    let filtered = json(&run(&noisy, &["--lowpass-angles", "6"]));
    assert!(!warned(&filtered), "{}", filtered["warnings"]);
    let quiet_filtered = json(&run(&quiet, &["--lowpass-angles", "6"]));
    for key in KEYS {
        assert!(rel(figure(&filtered, key), figure(&reference, key)) < 2e-2, "{key:?}");
        assert!(
            rel(figure(&quiet_filtered, key), figure(&reference, key)) < 2e-3,
            "{key:?}"
        );
    }
    let (code, stderr) = failure(&noisy, &["--lowpass-angles", "60"]);
    assert!(
        code == 2 && stderr.contains("half the angle samples' rate, 50 Hz"),
        "{stderr}"
    );
}

/// `--lowpass-forces 30` takes the noise out of forces recorded at 1 kHz: the swing is back
/// below 1% with no warning and every annual figure within 0.5% of the noise-free trial's,
/// while the noise-free trial itself is unchanged to 1e-4 (walking has nothing above 30 Hz
/// that the figures feel). A cutoff at or above half the samples' rate, or on the builtin
/// cycle, is exit 2 with its sentence.
#[test]
fn a_low_pass_on_the_forces_gives_the_noise_free_figures() {
    let trial = |name: &str, noise: f64| {
        let spec = TrialSpec {
            forces_hz: 1000.0,
            noise,
            ..TrialSpec::default()
        };
        spec.write(&scratch(name), GROUND_R)
    };
    let (quiet, noisy) = (trial("lowpass-quiet", 0.0), trial("lowpass-noisy", 20.0));
    let reference = json(&run(&quiet, &[]));
    let filtered = json(&run(&noisy, &["--lowpass-forces", "30"]));
    let quiet_filtered = json(&run(&quiet, &["--lowpass-forces", "30"]));
    assert!(
        filtered["swing_share"].as_f64().unwrap() < 0.01,
        "{}",
        filtered["swing_share"]
    );
    assert_eq!(
        filtered["warnings"].as_array().map(Vec::len),
        Some(0),
        "{}",
        filtered["warnings"]
    );
    for key in KEYS {
        assert!(rel(figure(&filtered, key), figure(&reference, key)) < 5e-3, "{key:?}");
        assert!(
            rel(figure(&quiet_filtered, key), figure(&reference, key)) < 1e-4,
            "{key:?}"
        );
    }
    let (code, stderr) = failure(&noisy, &["--lowpass-forces", "600"]);
    assert!(
        code == 2 && stderr.contains("half the force samples' rate, 500 Hz"),
        "{stderr}"
    );
    assert!(stderr.contains("lowpass-noisy"), "the file is named: {stderr}");
    let builtin = hipwear(&["simulate", "--lowpass-forces", "30"]);
    assert_eq!(builtin.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&builtin.stderr).contains("builtin cycle"));
}
