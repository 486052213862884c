//! The command line for studies: gait files, result files, sweeps, and clear errors that leave
//! nothing behind.

use crate::support::cli::{figure, hipwear, json, rel, scratch, simulate_rho90};
use std::path::Path;

const FIGURES: [&[&str]; 4] = [
    &["volumetric_wear_mm3_per_year", "kang2008"],
    &["linear_wear_mm_per_year", "kang2008"],
    &["creep_mm"],
    &["contact_path_length_mm"],
];

#[test]
fn the_builtin_cycle_as_a_csv_file_gives_the_builtin_figures() {
    let dir = scratch("csv");
    let csv = dir.join("walk.csv");
    std::fs::write(&csv, hipwear(&["cycle", "builtin_walking"]).stdout).unwrap();
    let builtin = simulate_rho90(&[]);
    let file = simulate_rho90(&["--gait", csv.to_str().unwrap()]);
    for path in FIGURES {
        assert!(rel(figure(&file, path), figure(&builtin, path)) < 0.005, "{path:?}");
    }
    assert_eq!(
        figure(&file, &["cycle_period_s"]),
        1.1,
        "the cycle period comes from the file"
    );
    // Repeated as a cycle: two cycles give the same annual figures.
    let two = simulate_rho90(&["--gait", csv.to_str().unwrap(), "--cycles", "2"]);
    assert!(rel(figure(&two, FIGURES[0]), figure(&file, FIGURES[0])) < 0.01);
    // %BW loads with the body mass.
    let text = std::fs::read_to_string(&csv).unwrap();
    let bw = 85.0 * 9.81;
    let mut lines = text.lines();
    let mut percent = lines.next().unwrap().replace("[N]", "[%BW]") + "\n";
    for line in lines {
        let cells: Vec<String> = line
            .split(',')
            .enumerate()
            .map(|(k, c)| {
                if (1..=3).contains(&k) {
                    format!("{}", c.parse::<f64>().unwrap() / bw * 100.0)
                } else {
                    c.to_string()
                }
            })
            .collect();
        percent += &(cells.join(",") + "\n");
    }
    let pbw = dir.join("walk_bw.csv");
    std::fs::write(&pbw, percent).unwrap();
    let scaled = simulate_rho90(&["--set", "body_mass=85", "--gait", pbw.to_str().unwrap()]);
    // The %BW round trip changes the loads in their last bits, which the dynamics carry to
    // about 1e-6 of the figures (as any last-bit change does: docs/physics.md).
    let r = rel(figure(&scaled, FIGURES[0]), figure(&file, FIGURES[0]));
    assert!(r < 1e-5, "{r}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn malformed_gait_files_exit_2_naming_file_line_and_column_and_leave_nothing() {
    let dir = scratch("bad");
    let header =
        "time[s],hip_force_x[N],hip_force_y[N],hip_force_z[N],hip_flexion[deg],hip_adduction[deg],hip_rotation[deg]";
    let cases = [
        (
            "missing.csv",
            "time[s],hip_force_x[N]\n0,1\n1,2\n".to_string(),
            "line 1, column `hip_force_y`",
        ),
        (
            "text.csv",
            format!("{header}\n0,1,2,3,4,5,6\n0.1,1,2,abc,4,5,6\n"),
            "line 3, column `hip_force_z`",
        ),
        (
            "time.csv",
            format!("{header}\n0.1,1,2,3,4,5,6\n0.05,1,2,3,4,5,6\n"),
            "line 3, column `time`",
        ),
        (
            "nan.csv",
            format!("{header}\n0,1,2,3,4,5,6\n0.1,nan,2,3,4,5,6\n"),
            "line 3, column `hip_force_x`",
        ),
        ("empty.csv", String::new(), "empty"),
        (
            "unit.csv",
            format!("{}\n0,1,2,3,4,5,6\n0.1,1,2,3,4,5,6\n", header.replace("[deg]", "[gon]")),
            "unknown unit `[gon]`",
        ),
    ];
    for (name, text, needle) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let out_dir = dir.join(format!("out-{name}"));
        let out = hipwear(&[
            "simulate",
            "--gait",
            path.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(
            err.contains(path.to_str().unwrap()) && err.contains(needle),
            "{name}: {err}"
        );
        assert_eq!(err.lines().count(), 1, "one sentence: {err}");
        assert!(!out_dir.exists(), "{name}: nothing may be written");
    }
    let missing = hipwear(&["simulate", "--gait", "/nonexistent/walk.csv"]);
    assert_eq!(missing.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}

fn png_is_not_blank(path: &Path) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let pixels = &buf[..info.buffer_size()];
    let mut colours: Vec<&[u8]> = pixels.chunks(3).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        info.width >= 400 && colours.len() > 50,
        "{} looks blank ({} colours)",
        path.display(),
        colours.len()
    );
}

#[test]
fn out_writes_every_result_file() {
    let dir = scratch("out");
    let out = hipwear(&[
        "simulate",
        "--quiet",
        "--set",
        "mesh_resolution=45",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert!(summary["creep_mm"].as_f64().unwrap() > 0.0);
    let series = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    assert_eq!(series.lines().count(), 1 + 1101);
    assert!(series.starts_with("time[s],drive_x[N]"));
    let maps = std::fs::read_to_string(dir.join("maps.csv")).unwrap();
    // rho = 45: 90 deg / 4 deg = 22.5, so 22 whole rows and a partial one, of 90 elements.
    assert_eq!(maps.lines().count(), 1 + 23 * 90);
    // The largest element's sliding distance falls short of the surface's, which lies between
    // the element centres, by less than an element's rise (some 2% at 4 deg elements).
    assert!(maps.lines().next().unwrap().ends_with(",sliding_distance[mm/cycle]"));
    let largest_element = maps
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    let surface = summary["max_sliding_distance_mm"].as_f64().unwrap();
    assert!(
        largest_element <= surface * (1.0 + 1e-6) && largest_element > 0.98 * surface,
        "{largest_element} against {surface}"
    );
    let vtk = std::fs::read_to_string(dir.join("maps.vtk")).unwrap();
    assert!(
        vtk.contains("CELLS 2070 10350")
            && vtk.contains("CELL_TYPES 2070")
            && vtk.contains("SCALARS creep_mm double 1")
    );
    for png in ["wear.png", "creep.png", "total_penetration.png", "mean_pressure.png"] {
        png_is_not_blank(&dir.join(png));
    }
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_sweep_prints_each_designs_warnings_with_the_design() {
    // Friction 0.1 swings the head over 15% of its path on the builtin cycle (docs/coupling.md).
    let out = hipwear(&[
        "sweep",
        "friction_coefficient=0,0.1",
        "--set",
        "mesh_resolution=45",
        "--set",
        "wear_sample_interval=7e-4",
        "--quiet",
    ]);
    assert!(out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr.lines().collect();
    assert!(
        lines.len() == 1
            && lines[0].starts_with("hipwear: warning: design friction_coefficient=0.1: the head swings")
            && lines[0].contains("driven by friction"),
        "{stderr}"
    );
}

#[test]
fn a_2_by_2_sweep_equals_four_single_runs() {
    let out = hipwear(&[
        "sweep",
        "head_diameter=22mm,28mm",
        "radial_clearance=40um,80um",
        "--set",
        "mesh_resolution=45",
        "--json",
        "--quiet",
    ]);
    let sweep = json(&out);
    let rows = sweep.as_array().unwrap();
    assert_eq!(rows.len(), 4);
    let mut k = 0;
    for head in ["22mm", "28mm"] {
        for clearance in ["40um", "80um"] {
            let single = json(&hipwear(&[
                "simulate",
                "--json",
                "--set",
                "mesh_resolution=45",
                "--set",
                &format!("head_diameter={head}"),
                "--set",
                &format!("radial_clearance={clearance}"),
            ]));
            let (mut a, mut b) = (rows[k].clone(), single);
            a["run_time_s"] = 0.into();
            b["run_time_s"] = 0.into();
            assert_eq!(a, b, "{head} {clearance}");
            k += 1;
        }
    }
    let table = String::from_utf8(
        hipwear(&[
            "sweep",
            "radial_clearance=40um,80um",
            "--set",
            "mesh_resolution=16",
            "--quiet",
        ])
        .stdout,
    )
    .unwrap();
    assert!(
        table.contains("linear Eq.32") && table.contains("volume Eq.33") && table.lines().count() == 4,
        "{table}"
    );
    let bad = hipwear(&["sweep", "radial_clearance=40um,-1um"]);
    assert_eq!(bad.status.code(), Some(2));
    let bad = hipwear(&["sweep", "head_diamter=22mm"]);
    assert!(String::from_utf8(bad.stderr)
        .unwrap()
        .contains("did you mean head_diameter"));
}

#[test]
fn describe_prints_the_variable_table() {
    let text = String::from_utf8(hipwear(&["describe"]).stdout).unwrap();
    for needle in [
        "hip_force_x",
        "input",
        "contact_force",
        "output",
        "cycles_per_year",
        "tunable",
        "head_diameter",
        "parameter",
        "kang2008|kang2009|constant",
    ] {
        assert!(text.contains(needle), "{needle}");
    }
}
