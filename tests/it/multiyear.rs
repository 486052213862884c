//! Years of service with the cup surface updated by its own wear and creep
//! (`geometry_update_cycles` > 0): the rates fall as the surface conforms, the result converges
//! in the update interval, and the settings that cannot take it say so.

use crate::support::cli::{hipwear, json, rel, scratch, warnings};

/// The multi-year settings of docs/multiyear.md, coarser than the defaults (measured there).
const SETTINGS: [&str; 4] = ["--set", "mesh_resolution=90", "--set", "wear_sample_interval=7e-4"];

fn years(extra: &[&str]) -> Vec<serde_json::Value> {
    let mut args = vec!["simulate", "--json", "--quiet"];
    args.extend_from_slice(&SETTINGS);
    args.extend_from_slice(extra);
    json(&hipwear(&args))["yearly"]
        .as_array()
        .expect("a yearly array")
        .clone()
}

fn f(y: &serde_json::Value, key: &str) -> f64 {
    y[key].as_f64().unwrap_or_else(|| panic!("{key}"))
}

#[test]
fn with_updates_the_wear_rate_and_the_peak_pressure_fall_year_on_year() {
    let updated = years(&["--set", "service_years=3", "--set", "geometry_update_cycles=250000"]);
    let constant = years(&["--set", "service_years=3"]);
    assert_eq!(updated.len(), 3);
    for w in updated.windows(2) {
        assert!(f(&w[1], "linear_wear_mm") < f(&w[0], "linear_wear_mm"), "{w:?}");
        assert!(
            f(&w[1], "peak_contact_pressure_MPa") < f(&w[0], "peak_contact_pressure_MPa"),
            "{w:?}"
        );
        assert!(
            f(&w[1], "total_penetration_mm") > f(&w[0], "total_penetration_mm"),
            "{w:?}"
        );
        assert!(f(&w[1], "creep_mm") >= f(&w[0], "creep_mm"), "no recovery");
    }
    // The conforming surface wears and creeps less than the paper's constant geometry.
    for (u, c) in updated.iter().zip(&constant) {
        assert!(f(u, "linear_wear_mm") < f(c, "linear_wear_mm"));
        assert!(f(u, "creep_mm") < f(c, "creep_mm"));
        assert!(f(u, "total_penetration_mm") < f(c, "total_penetration_mm"));
    }
    // The first block is the original surface: the first year's peak is the constant one's.
    assert!(
        rel(
            f(&updated[0], "peak_contact_pressure_MPa"),
            f(&constant[0], "peak_contact_pressure_MPa")
        ) < 0.01
    );
}

#[test]
fn halving_the_recommended_interval_changes_the_result_by_less_than_2_percent() {
    let recommended = years(&["--set", "service_years=2", "--set", "geometry_update_cycles=250000"]);
    let halved = years(&["--set", "service_years=2", "--set", "geometry_update_cycles=125000"]);
    for (a, b) in recommended.iter().zip(&halved) {
        for key in [
            "linear_wear_mm",
            "volumetric_wear_mm3",
            "creep_mm",
            "total_penetration_mm",
            "peak_contact_pressure_MPa",
        ] {
            assert!(
                rel(f(a, key), f(b, key)) < 0.02,
                "{key}: {} vs {}",
                f(a, key),
                f(b, key)
            );
        }
    }
}

/// The columns of a CSV file by their headers.
fn columns(text: &str) -> std::collections::HashMap<String, Vec<f64>> {
    let mut lines = text.lines();
    let headers: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
    let mut out: std::collections::HashMap<String, Vec<f64>> =
        headers.iter().map(|h| (h.clone(), Vec::new())).collect();
    for line in lines {
        for (h, v) in headers.iter().zip(line.split(',')) {
            out.get_mut(h).unwrap().push(v.parse().unwrap());
        }
    }
    out
}

#[test]
fn the_years_are_drawn_and_tabled_and_the_worn_surface_is_mapped() {
    let dir = scratch("multiyear");
    let mut args = vec!["simulate", "--quiet", "--out", dir.to_str().unwrap()];
    args.extend_from_slice(&SETTINGS);
    args.extend_from_slice(&["--set", "service_years=2", "--set", "geometry_update_cycles=500000"]);
    let out = hipwear(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("cup surface updated by its wear and creep"), "{table}");
    for name in ["yearly.png", "worn_total_penetration.png", "worn_mean_pressure.png"] {
        let png = std::fs::read(dir.join(name)).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{name}");
    }
    // The worn surface's maps hold the last year's figures: its maxima and its volume.
    let summary: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    let last = summary["yearly"].as_array().unwrap().last().unwrap();
    let maps = columns(&std::fs::read_to_string(dir.join("worn_surface.csv")).unwrap());
    let largest = |h: &str| maps[h].iter().copied().fold(0.0, f64::max);
    for (header, key) in [
        ("last_year_wear[mm]", "linear_wear_mm"),
        ("creep[mm]", "creep_mm"),
        ("total[mm]", "total_penetration_mm"),
    ] {
        // The CSV's seven digits.
        assert!(
            rel(largest(header), f(last, key)) < 1e-6,
            "{header}: {} vs {}",
            largest(header),
            f(last, key)
        );
    }
    // The year's largest mean pressure is the surface's, found between the element centres:
    // at least the largest element's, and within the few per cent that the pressure varies
    // over an element there.
    let (element, surface) = (largest("mean_pressure[MPa]"), f(last, "mean_pressure_max_MPa"));
    assert!(
        surface >= element * (1.0 - 1e-6) && surface < element * 1.05,
        "{element} vs {surface}"
    );
    let volume: f64 = maps["last_year_wear[mm]"]
        .iter()
        .zip(&maps["area[mm2]"])
        .map(|(h, a)| h * a)
        .sum();
    assert!(rel(volume, f(last, "volumetric_wear_mm3")) < 1e-5);
    // Per element: the total is the wear plus the creep, and the last year's wear is part of
    // the service's; the loaded time of two years is at most two years.
    let n = maps["total[mm]"].len();
    let at = |h: &str, j: usize| maps[h][j];
    for j in 0..n {
        let (wear, creep, total) = (at("wear[mm]", j), at("creep[mm]", j), at("total[mm]", j));
        assert!((wear + creep - total).abs() <= 1e-6 * total.max(1e-9), "element {j}");
        assert!(at("last_year_wear[mm]", j) <= wear * (1.0 + 1e-6), "element {j}");
        assert!(at("loaded_time[s]", j) <= 2.0 * 1e6 * 1.1 * (1.0 + 1e-6), "element {j}");
    }
    // ParaView's file holds the same elements and fields.
    let vtk = std::fs::read_to_string(dir.join("worn_surface.vtk")).unwrap();
    assert!(vtk.contains(&format!("CELL_DATA {n}")));
    for name in [
        "wear_mm",
        "last_year_wear_mm",
        "creep_mm",
        "total_penetration_mm",
        "mean_pressure_MPa",
        "loaded_time_s",
    ] {
        assert!(vtk.contains(&format!("SCALARS {name} double 1")), "{name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A run whose surface updates simulate more samples than the search keeps says so, and its
/// years' largest mean pressures are the largest elements'.
#[test]
fn a_run_of_more_samples_than_the_years_record_holds_says_its_mean_pressures_are_elements() {
    let dir = scratch("years_record_full");
    let out = hipwear(&[
        "simulate",
        "--json",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
        "--set",
        "mesh_resolution=24",
        "--set",
        "wear_sample_interval=1.5e-5",
        "--set",
        "service_years=1",
        "--set",
        "geometry_update_cycles=250000",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary = json(&out);
    let said = warnings(&summary);
    assert!(
        said.iter()
            .any(|w| w.contains("too many to keep, so each year's largest mean pressure")),
        "{said:?}"
    );
    let last = summary["yearly"].as_array().unwrap().last().unwrap();
    let maps = columns(&std::fs::read_to_string(dir.join("worn_surface.csv")).unwrap());
    let element = maps["mean_pressure[MPa]"].iter().copied().fold(0.0, f64::max);
    assert!(rel(element, f(last, "mean_pressure_max_MPa")) < 1e-6);
    let _ = std::fs::remove_dir_all(&dir);
}

/// One year without surface updates leaves no worn-surface maps: the surface is the original.
#[test]
fn a_run_without_updates_writes_no_worn_surface() {
    let dir = scratch("no_updates");
    let mut args = vec!["simulate", "--quiet", "--out", dir.to_str().unwrap()];
    args.extend_from_slice(&SETTINGS);
    let out = hipwear(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(dir.join("maps.csv").exists());
    assert!(!dir.join("worn_surface.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn what_cannot_update_the_surface_says_so() {
    for (args, needle) in [
        (&["--set", "geometry_update_cycles=999"][..], "1000 to 10000000"),
        (
            &[
                "--set",
                "geometry_update_cycles=250000",
                "--activity",
                "builtin_walking:1e6",
            ],
            "not an activity mix",
        ),
    ] {
        let mut all = vec!["simulate"];
        all.extend_from_slice(args);
        let out = hipwear(&all);
        assert_eq!(out.status.code(), Some(2));
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(needle),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn a_gait_file_and_a_left_hip_give_the_builtin_right_hips_years() {
    let dir = scratch("multiyear-gait");
    let csv = dir.join("walk.csv");
    std::fs::write(&csv, hipwear(&["cycle", "builtin_walking"]).stdout).unwrap();
    let update = ["--set", "service_years=2", "--set", "geometry_update_cycles=500000"];
    let builtin = years(&update);
    let mut file_args = update.to_vec();
    file_args.extend_from_slice(&["--gait", csv.to_str().unwrap()]);
    let file = years(&file_args);
    let mut left_args = update.to_vec();
    left_args.extend_from_slice(&["--set", "side=left"]);
    let left = years(&left_args);
    for ((b, g), l) in builtin.iter().zip(&file).zip(&left) {
        for key in [
            "linear_wear_mm",
            "volumetric_wear_mm3",
            "creep_mm",
            "peak_contact_pressure_MPa",
        ] {
            // The file is the cycle at 1 ms through splines: within 0.5%; the left hip is the
            // mirrored right one.
            assert!(
                rel(f(g, key), f(b, key)) < 5e-3,
                "{key}: file {} builtin {}",
                f(g, key),
                f(b, key)
            );
            assert!(
                rel(f(l, key), f(b, key)) < 1e-9,
                "{key}: left {} right {}",
                f(l, key),
                f(b, key)
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The update gain per cycle in closed form, `(K/Gamma) k s`, 1/cycle: the foundation
/// stiffness of Eq. 8 over the liner's thickness, times the run's wear factor and its largest
/// sliding per cycle, from a one-cycle summary.
fn closed_form_gain_per_cycle(summary: &serde_json::Value) -> f64 {
    let p = &summary["parameters"];
    let (e, nu, h) = (
        f(p, "liner_youngs_modulus"),
        f(p, "liner_poisson_ratio"),
        f(p, "liner_thickness"),
    );
    let stiffness = (1.0 - nu) * e / ((1.0 + nu) * (1.0 - 2.0 * nu)) / h;
    stiffness * f(summary, "wear_factor_mm3_per_Nm") * 1e-9 * f(summary, "max_sliding_distance_mm") * 1e-3
}

/// Two years at `interval` cycles between updates, on the coarse settings.
fn two_years_at(interval: f64) -> std::process::Output {
    let interval = format!("geometry_update_cycles={}", (interval / 1000.0).round() * 1000.0);
    let mut args = vec![
        "simulate",
        "--json",
        "--quiet",
        "--set",
        "service_years=2",
        "--set",
        &interval,
    ];
    args.extend_from_slice(&SETTINGS);
    hipwear(&args)
}

/// [`two_years_at`] as a sweep of one design: the sweep's list of summaries.
fn two_years_swept_at(interval: f64) -> std::process::Output {
    let interval = format!("geometry_update_cycles={}", (interval / 1000.0).round() * 1000.0);
    let mut args = vec!["sweep", "service_years=2", "--json", "--quiet", "--set", &interval];
    args.extend_from_slice(&SETTINGS);
    hipwear(&args)
}

#[test]
fn updates_that_would_diverge_stop_the_run_and_name_an_interval_that_does_not() {
    let mut one_cycle = vec!["simulate", "--json", "--quiet"];
    one_cycle.extend_from_slice(&SETTINGS);
    let rate = closed_form_gain_per_cycle(&json(&hipwear(&one_cycle)));
    // Each update returns an element's depth error times 1 - gain: at 2.6 it grows.
    let out = two_years_at(2.6 / rate);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{stderr}");
    assert!(stderr.contains("would diverge"), "{stderr}");
    let steady: f64 = stderr
        .split("set geometry_update_cycles to at most ")
        .nth(1)
        .and_then(|rest| rest.split(',').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no interval named: {stderr}"));
    // The interval named keeps the gain at 1: the closed form's 1/rate, within the spread
    // between the elements' wear factors and the run's.
    assert!(rel(steady * rate, 1.0) < 0.15, "{steady} cycles against 1/{rate}");
    let named = two_years_at(steady);
    assert!(named.status.success(), "{}", String::from_utf8_lossy(&named.stderr));
    assert!(!String::from_utf8_lossy(&named.stderr).contains("overshoot"));
}

#[test]
fn updates_that_overshoot_are_warned_of_and_their_gain_is_the_closed_form() {
    let mut one_cycle = vec!["simulate", "--json", "--quiet"];
    one_cycle.extend_from_slice(&SETTINGS);
    let rate = closed_form_gain_per_cycle(&json(&hipwear(&one_cycle)));
    for (gain, warned) in [(0.5, false), (1.5, true)] {
        let out = two_years_at(gain / rate);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{stderr}");
        let summary = json(&out);
        let warnings = warnings(&summary);
        let in_summary = warnings.iter().any(|w| w.contains("overshoot"));
        let once: std::collections::HashSet<&&str> = warnings.iter().collect();
        assert_eq!(once.len(), warnings.len(), "a warning given twice: {warnings:?}");
        assert_eq!(stderr.contains("overshoot"), warned, "gain {gain}: {stderr}");
        assert_eq!(in_summary, warned, "gain {gain}: the summary's warnings");
        let years = summary["yearly"].as_array().expect("yearly");
        let largest = years.iter().map(|y| f(y, "update_gain")).fold(0.0, f64::max);
        assert!(
            rel(largest, gain) < 0.15,
            "gain {largest} against the closed form's {gain}"
        );
        // The sweep gives the design the same warnings, once each.
        let swept = two_years_swept_at(gain / rate);
        assert!(swept.status.success(), "{}", String::from_utf8_lossy(&swept.stderr));
        assert_eq!(
            json(&swept)[0]["warnings"],
            summary["warnings"],
            "gain {gain}: the sweep's warnings"
        );
    }
}
