//! The command line: the JSON summary's keys, the table, and clear errors with exit codes.

use std::process::Command;

fn hipwear(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hipwear"))
        .args(args)
        .output()
        .expect("runs")
}

const KEYS: &[&str] = &[
    "peak_load_N",
    "peak_contact_pressure_MPa",
    "mean_pressure_max_MPa",
    "contact_radius_min_mm",
    "contact_radius_max_mm",
    "max_sliding_distance_mm",
    "contact_path_length_mm",
    "cross_shear_ratio",
    "pmo_angle_deg",
    "wear_factor_mm3_per_Nm",
    "linear_wear_mm_per_year",
    "volumetric_wear_mm3_per_year",
    "creep_mm",
    "total_penetration_mm",
    "edge_loading",
    "cycles_per_year",
    "wear_law",
    "run_time_s",
    "parameters",
];

#[test]
fn json_summary_has_every_key_and_nothing_else_on_stdout() {
    let out = hipwear(&["simulate", "--json", "--set", "mesh_resolution=45"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("stdout is one JSON object");
    for key in KEYS {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert!(v["linear_wear_mm_per_year"]["kang2008"].as_f64().unwrap() > 0.0);
    assert!(v["volumetric_wear_mm3_per_year"]["kang2009"].as_f64().unwrap() > 0.0);
    assert_eq!(v["parameters"]["mesh_resolution"], 45);
    assert_eq!(v["parameters"]["wear_law"], "kang2008");
    let peak = v["peak_load_N"].as_f64().unwrap();
    assert!((peak - 1977.9).abs() < 2.0, "{peak}");
}

#[test]
fn the_table_shows_the_papers_figures_for_the_papers_design() {
    let out = hipwear(&["simulate", "--set", "mesh_resolution=45"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("linear wear, Eq. 32 (kang2008)") && text.contains("0.135"),
        "{text}"
    );
    assert!(text.contains("28.3") && text.contains("23.5"));
    let out = hipwear(&["simulate", "--set", "mesh_resolution=45", "--set", "head_diameter=32mm"]);
    assert!(!String::from_utf8(out.stdout).unwrap().contains("0.135"));
}

#[test]
fn bad_input_gets_one_sentence_and_exit_status_2() {
    for (args, needle) in [
        (vec!["simulate", "--set", "radial_clearance=-5um"], "radial_clearance"),
        (
            vec!["simulate", "--set", "head_diamter=28mm"],
            "did you mean head_diameter",
        ),
        (
            vec!["simulate", "--set", "wear_law=archard"],
            "kang2008, kang2009, constant",
        ),
        (vec!["simulate", "--cycles", "zero"], "--cycles"),
        (
            vec!["simulate", "--params", "/nonexistent/p.toml"],
            "/nonexistent/p.toml",
        ),
        (vec!["simulate", "--frobnicate"], "--frobnicate"),
        (
            vec!["sweep", "head_diameter=28mm,0.028"],
            "gives one value twice (`28mm` and `0.028`)",
        ),
        (
            vec!["sweep", "head_diameter=28mm", "head_diameter=32mm"],
            "names `head_diameter` in two axes",
        ),
        (vec!["explode"], "explode"),
        (vec!["cycle"], "not provided: <NAME> (usage: hipwear cycle <NAME>)"),
        (
            vec!["simulate", "--period", "1.0"],
            "the builtin cycle is one (use `--cycles`)",
        ),
        (
            vec!["simulate", "--force-columns", "a,b,c"],
            "`--force-columns` tells how to read an OpenSim force storage",
        ),
        (
            vec![
                "simulate",
                "--gait",
                "examples/gait/walking_10ms.csv",
                "--force-frame",
                "ground",
            ],
            "a CSV gait's loads are its hip_force_x, _y, _z",
        ),
        (
            vec!["simulate", "--activity", "builtin_walking:1e6", "--force-on", "pelvis"],
            "no activity is an OpenSim trial",
        ),
    ] {
        let out = hipwear(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty());
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn parameter_files_are_read() {
    let dir = std::env::temp_dir().join(format!("hipwear-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let toml = dir.join("p.toml");
    std::fs::write(&toml, "mesh_resolution = 45\nwear_law = \"kang2009\"\n").unwrap();
    let out = hipwear(&["simulate", "--json", "--params", toml.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["wear_law"], "kang2009");
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{\"liner_poisson_ratio\": 0.5}").unwrap();
    let out = hipwear(&["simulate", "--params", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr).unwrap().contains("liner_poisson_ratio"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_spreadsheets_csv_utf8_is_read_like_the_plain_file_and_other_separators_are_named() {
    let dir = std::env::temp_dir().join(format!("hipwear-cli-spreadsheet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cycle = hipwear(&["cycle", "builtin_walking"]);
    assert!(cycle.status.success());
    let plain = String::from_utf8(cycle.stdout).unwrap();
    let (plain_path, marked_path) = (dir.join("plain.csv"), dir.join("marked.csv"));
    std::fs::write(&plain_path, &plain).unwrap();
    // What a spreadsheet's "CSV UTF-8" writes: a byte-order mark and CRLF line ends.
    std::fs::write(&marked_path, format!("\u{feff}{}", plain.replace('\n', "\r\n"))).unwrap();
    let run = |gait: &std::path::Path| {
        let out = hipwear(&["simulate", "--json", "--quiet", "--gait", gait.to_str().unwrap()]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let mut v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v.as_object_mut().unwrap().remove("run_time_s");
        v.as_object_mut().unwrap().remove("gait");
        v
    };
    assert_eq!(run(&plain_path), run(&marked_path));
    // What R's write.csv writes: every name quoted, and a first column of quoted row names.
    let r_path = dir.join("r.csv");
    let mut r = String::new();
    for (k, line) in plain.lines().enumerate() {
        let cells: Vec<String> = if k == 0 {
            line.split(',').map(|c| format!("\"{c}\"")).collect()
        } else {
            vec![line.to_string()]
        };
        let name = if k == 0 { String::new() } else { k.to_string() };
        r += &format!("\"{name}\",{}\n", cells.join(","));
    }
    std::fs::write(&r_path, r).unwrap();
    assert_eq!(run(&plain_path), run(&r_path));
    let params = dir.join("marked.json");
    std::fs::write(&params, "\u{feff}{\"wear_law\": \"kang2009\", \"mesh_resolution\": 45}").unwrap();
    let out = hipwear(&["simulate", "--json", "--quiet", "--params", params.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["wear_law"], "kang2009");
    for (separator, named) in [(";", "separated by `;`"), ("\t", "separated by tabs")] {
        let path = dir.join("separated.csv");
        std::fs::write(&path, plain.replace(',', separator)).unwrap();
        let out = hipwear(&["simulate", "--quiet", "--gait", path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains("separated.csv, line 1") && err.contains(named), "{err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn forces_in_body_weight_say_which_body_mass_scaled_them() {
    let dir = std::env::temp_dir().join(format!("hipwear-cli-bw-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cycle = String::from_utf8(hipwear(&["cycle", "builtin_walking"]).stdout).unwrap();
    let mut lines = cycle.lines();
    let mut bw = lines.next().unwrap().replace("[N]", "[%BW]") + "\n";
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let cells: Vec<String> = (0..7)
            .map(|k| {
                if (1..4).contains(&k) {
                    v[k] / 833.85 * 100.0
                } else {
                    v[k]
                }
            })
            .map(|x| format!("{x:.9}"))
            .collect();
        bw += &(cells.join(",") + "\n");
    }
    let (bw_path, n_path) = (dir.join("bw.csv"), dir.join("n.csv"));
    std::fs::write(&bw_path, bw).unwrap();
    std::fs::write(&n_path, &cycle).unwrap();
    let mass = 72.5;
    let run = |path: &std::path::Path| {
        let out = hipwear(&[
            "simulate",
            "--json",
            "--quiet",
            "--set",
            &format!("body_mass={mass}"),
            "--set",
            "mesh_resolution=45",
            "--gait",
            path.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stderr).unwrap()
    };
    let note = run(&bw_path);
    assert!(
        note.contains("bw.csv: the forces in %BW are scaled by body_mass 72.5 kg"),
        "{note}"
    );
    assert!(!run(&n_path).contains("%BW"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_output_folder_is_checked_before_the_run_and_a_failed_write_keeps_the_summary() {
    let dir = std::env::temp_dir().join(format!("hipwear-cli-out-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a_file");
    std::fs::write(&file, "").unwrap();
    for (out, needle) in [
        (file.clone(), "is a file, not a folder"),
        (file.join("sub"), "the folder cannot be made, as"),
    ] {
        let started = std::time::Instant::now();
        let run = hipwear(&["simulate", "--quiet", "--out", out.to_str().unwrap()]);
        assert_eq!(run.status.code(), Some(2));
        assert!(run.stdout.is_empty());
        let err = String::from_utf8(run.stderr).unwrap();
        assert!(err.contains(out.to_str().unwrap()) && err.contains(needle), "{err}");
        assert!(started.elapsed().as_secs_f64() < 5.0, "refused before the run");
    }
    assert!(
        std::fs::read_dir(&dir).unwrap().count() == 1,
        "the probe leaves nothing behind"
    );
    // A folder that takes no summary.json (a folder of that name is in the way): the run's
    // summary is still printed, and the status says the folder was not written.
    let blocked = dir.join("blocked");
    std::fs::create_dir_all(blocked.join("summary.json")).unwrap();
    let run = hipwear(&[
        "simulate",
        "--json",
        "--quiet",
        "--set",
        "mesh_resolution=45",
        "--out",
        blocked.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert!(v["linear_wear_mm_per_year"]["kang2008"].as_f64().unwrap() > 0.0);
    let err = String::from_utf8(run.stderr).unwrap();
    assert!(
        err.contains("could not write the results") && err.contains("standard output"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn describe_lists_every_parameter() {
    let out = hipwear(&["describe"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for spec in hipwear::params::PARAMETERS {
        assert!(text.contains(spec.name), "{}", spec.name);
    }
}
