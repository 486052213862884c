//! The activity mix (`hipwear simulate --activity GAIT:CYCLES_PER_YEAR ...`): wear adds up over
//! the activities, creep follows Eq. 34 of the year's total loaded time at the time-weighted
//! mean pressure, per element; one activity is the single run; bad mixes get one sentence.

use crate::support::cli::{figure, hipwear, rel, scratch, simulate_rho90};
use std::path::Path;

/// A second activity: the builtin cycle with its loads 1.25 times and its period 1.4 s (a
/// stand-in for stair climbing), written as a CSV gait into `dir`.
fn heavier_slower_cycle(dir: &Path) -> String {
    let walk = String::from_utf8(hipwear(&["cycle", "builtin_walking"]).stdout).unwrap();
    let mut lines = walk.lines();
    let mut out = format!("{}\n", lines.next().unwrap());
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let row = [
            v[0] * 1.4 / 1.1,
            v[1] * 1.25,
            v[2] * 1.25,
            v[3] * 1.25,
            v[4],
            v[5],
            v[6],
        ];
        let row: Vec<String> = row.iter().map(|x| format!("{x:.9}")).collect();
        out.push_str(&(row.join(",") + "\n"));
    }
    let path = dir.join("stairs.csv");
    std::fs::write(&path, out).unwrap();
    path.to_str().unwrap().to_string()
}

fn without(mut v: serde_json::Value, keys: &[&str]) -> serde_json::Value {
    for k in keys {
        v.as_object_mut().unwrap().remove(*k);
    }
    v
}

#[test]
fn one_activity_is_the_single_run() {
    let single = simulate_rho90(&["--set", "cycles_per_year=1.2e6"]);
    let mix = simulate_rho90(&["--activity", "builtin_walking:1.2e6"]);
    let activities = mix["activities"].as_array().expect("an activities array").clone();
    assert_eq!(activities.len(), 1);
    assert_eq!(activities[0]["activity"], "builtin_walking");
    // The span keys describe one run: an activity's own summary has them, the year's total not.
    assert_eq!(activities[0]["window_s"], single["window_s"]);
    assert_eq!(activities[0]["stride_count"], single["stride_count"]);
    let single = without(single, &["run_time_s", "window_s", "stride_count", "strides"]);
    assert_eq!(without(mix, &["run_time_s", "activities"]), single);
    assert_eq!(
        without(
            activities[0].clone(),
            &["run_time_s", "activity", "window_s", "stride_count"]
        ),
        single
    );
}

#[test]
fn an_activity_split_in_two_is_the_same_year() {
    let whole = simulate_rho90(&["--activity", "builtin_walking:1.2e6"]);
    let split = simulate_rho90(&["--activity", "builtin_walking:7e5", "--activity", "builtin_walking:5e5"]);
    for path in [
        &["linear_wear_mm_per_year", "kang2008"][..],
        &["linear_wear_mm_per_year", "kang2009"],
        &["volumetric_wear_mm3_per_year", "kang2008"],
        &["volumetric_wear_mm3_per_year", "kang2009"],
        &["creep_mm"],
        &["total_penetration_mm"],
        &["mean_pressure_max_MPa"],
        &["cross_shear_ratio"],
        &["wear_factor_mm3_per_Nm"],
        &["contact_path_length_mm"],
        &["max_sliding_distance_mm"],
        &["cycles_per_year"],
        &["cycle_period_s"],
    ] {
        let (a, b) = (figure(&split, path), figure(&whole, path));
        assert!(rel(a, b) < 1e-12, "{path:?}: split {a}, whole {b}");
    }
    // Each half alone creeps less than the whole year: creep is no sum of the parts' creep.
    let halves = split["activities"].as_array().unwrap();
    assert!(figure(&halves[0], &["creep_mm"]) < figure(&whole, &["creep_mm"]));
}

/// Eq. 34 as docs/model.md section 6 writes it: strain of the loaded time (s) and mean pressure
/// (MPa), times the 8 mm liner, in mm.
fn lee_pienkowski_creep_mm(loaded_time_s: f64, mean_pressure_mpa: f64) -> f64 {
    if loaded_time_s <= 0.0 {
        return 0.0;
    }
    let strain = (3.491e-3 + 7.996e-4 * ((loaded_time_s / 60.0).log10() - 4.0)) * mean_pressure_mpa;
    strain.max(0.0) * 8.0
}

/// The columns of a maps.csv by header name, one vector per column.
fn columns(path: &Path) -> std::collections::HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for line in lines {
        for (c, x) in line.split(',').enumerate() {
            cols[c].push(x.parse().unwrap());
        }
    }
    names.into_iter().zip(cols).collect()
}

#[test]
fn wear_adds_up_and_creep_follows_the_total_loaded_time_per_element() {
    let dir = scratch("activity-maps");
    let stairs = heavier_slower_cycle(&dir);
    let (walk_dir, stairs_dir, mix_dir) = (dir.join("walk"), dir.join("stairs"), dir.join("mix"));
    let walk = simulate_rho90(&["--set", "cycles_per_year=1.2e6", "--out", walk_dir.to_str().unwrap()]);
    let climb = simulate_rho90(&[
        "--set",
        "cycles_per_year=5e4",
        "--gait",
        &stairs,
        "--out",
        stairs_dir.to_str().unwrap(),
    ]);
    let walk_activity = "builtin_walking:1.2e6".to_string();
    let stairs_activity = format!("{stairs}:5e4");
    let mix = simulate_rho90(&[
        "--activity",
        &walk_activity,
        "--activity",
        &stairs_activity,
        "--out",
        mix_dir.to_str().unwrap(),
    ]);
    // The totals: volumes add up; the largest linear wear lies between the largest part and
    // the sum of the parts; peak load and cycles are the activities' largest and sum.
    for law in ["kang2008", "kang2009"] {
        let part = |s: &serde_json::Value, key: &str| figure(s, &[key, law]);
        let volume = part(&walk, "volumetric_wear_mm3_per_year") + part(&climb, "volumetric_wear_mm3_per_year");
        assert!(rel(part(&mix, "volumetric_wear_mm3_per_year"), volume) < 1e-12, "{law}");
        let (a, b) = (
            part(&walk, "linear_wear_mm_per_year"),
            part(&climb, "linear_wear_mm_per_year"),
        );
        let linear = part(&mix, "linear_wear_mm_per_year");
        assert!(
            linear >= a.max(b) && linear <= (a + b) * (1.0 + 1e-12),
            "{law}: {linear} {a} {b}"
        );
    }
    assert_eq!(figure(&mix, &["peak_load_N"]), figure(&climb, &["peak_load_N"]));
    assert_eq!(figure(&mix, &["cycles_per_year"]), 1.25e6);
    // Element by element (maps.csv, 7 significant digits).
    let (w, s, m) = (
        columns(&walk_dir.join("maps.csv")),
        columns(&stairs_dir.join("maps.csv")),
        columns(&mix_dir.join("maps.csv")),
    );
    let time = "loaded_time[s/yr]";
    let (mut loaded, mut creep_max) = (0, 0.0f64);
    for j in 0..m[time].len() {
        let wear = w["wear_kang2008[mm/yr]"][j] + s["wear_kang2008[mm/yr]"][j];
        assert!(
            (m["wear_kang2008[mm/yr]"][j] - wear).abs() <= 2e-6 * wear + 1e-15,
            "element {j}"
        );
        let t = w[time][j] + s[time][j];
        assert!((m[time][j] - t).abs() <= 2e-6 * t, "element {j}");
        if t <= 0.0 {
            continue;
        }
        loaded += 1;
        let p = (w["mean_pressure[MPa]"][j] * w[time][j] + s["mean_pressure[MPa]"][j] * s[time][j]) / t;
        assert!((m["mean_pressure[MPa]"][j] - p).abs() <= 5e-6 * p, "element {j}");
        let creep = lee_pienkowski_creep_mm(t, p);
        assert!(
            (m["creep[mm]"][j] - creep).abs() <= 2e-5 * creep + 1e-12,
            "element {j}: {} {creep}",
            m["creep[mm]"][j]
        );
        creep_max = creep_max.max(m["creep[mm]"][j]);
    }
    assert!(loaded > 100, "{loaded} loaded elements");
    assert!(rel(creep_max, figure(&mix, &["creep_mm"])) < 1e-6);
    // The folder: the year's maps and one time series per activity.
    for name in [
        "summary.json",
        "activity_1_timeseries.csv",
        "activity_2_timeseries.csv",
        "maps.csv",
        "maps.vtk",
        "wear.png",
        "creep.png",
    ] {
        assert!(mix_dir.join(name).is_file(), "{name}");
    }
    let written: serde_json::Value =
        serde_json::from_slice(&std::fs::read(mix_dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        written["activities"][1]["activity"],
        serde_json::Value::from(stairs.clone())
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_mix_gets_one_sentence_and_exit_status_2() {
    let dir = scratch("activity-errors");
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let cases: [(&[&str], &str); 7] = [
        (&["--activity", "builtin_walking"], "GAIT:CYCLES_PER_YEAR"),
        (&["--activity", "builtin_walking:0"], "must be a number > 0"),
        (&["--activity", "builtin_walking:many"], "`many`"),
        (
            &["--activity", "running:1e5"],
            "builtin_walking, a FILE.csv or MOTION.mot+FORCES.sto",
        ),
        (&["--activity", "missing.csv:1e5"], "missing.csv"),
        (&["--activity", "builtin_walking:1e6", "--gait", "walk.csv"], "not both"),
        (
            &["--activity", "builtin_walking:1e6", "--set", "cycles_per_year=2"],
            "cycles per year",
        ),
    ];
    for (args, needle) in cases {
        let mut all = vec!["simulate", "--out", out];
        all.extend_from_slice(args);
        let run = hipwear(&all);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().filter(|l| !l.starts_with("Try")).count(), 1, "{stderr}");
        assert!(!Path::new(out).exists(), "{args:?} left an output folder");
    }
    let seventeen: Vec<String> = (0..17)
        .flat_map(|_| ["--activity".to_string(), "builtin_walking:1e4".into()])
        .collect();
    let mut all = vec!["simulate"];
    all.extend(seventeen.iter().map(String::as_str));
    let run = hipwear(&all);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("at most 16"));
    let _ = std::fs::remove_dir_all(&dir);
}
