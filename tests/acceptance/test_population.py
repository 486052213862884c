"""examples/population_study.py: virtual patients on a Dask LocalCluster of 2 workers give the
figures of single CLI runs with the same parameters; an activity mix gives the CLI's mix; the
combination of the FMU's maps is the CLI's; the draws follow the stated distributions."""
import json
import os
import subprocess
import time
import sys

import numpy as np
import pytest

from conftest import CLI, ROOT, rel, write_noisy_gait_csv

EXAMPLES = os.path.join(ROOT, "examples")
STUDY = os.path.join(EXAMPLES, "population_study.py")
sys.path.insert(0, EXAMPLES)
import population_study  # noqa: E402

FIGURES = ["linear_wear_mm_per_year", "volumetric_wear_mm3_per_year", "creep_mm", "total_penetration_mm"]
RHO = "mesh_resolution=90"


def study(fmu, out, *args):
    run = subprocess.run([sys.executable, STUDY, "--fmu", fmu, "--workers", "2", "--set", RHO, "--out", str(out), *args],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    with open(out / "population.json") as f:
        return json.load(f), run


def cli(*args):
    run = subprocess.run([CLI, "simulate", "--json", "--set", RHO, *args], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


def patient_sets(row, with_cycles=True):
    names = population_study.PATIENT_PARAMETERS + (["cycles_per_year"] if with_cycles else [])
    return [a for n in names for a in ("--set", f"{n}={row[n]!r}")]


def heavier_slower_cycle(path):
    """The builtin cycle with 1.25 times its loads over 1.4 s, as a CSV gait in %BW (so that it
    scales with each patient's body mass)."""
    walk = subprocess.run([CLI, "cycle", "builtin_walking"], capture_output=True, text=True, check=True).stdout
    lines = walk.strip().splitlines()
    header = lines[0].replace("[N]", "[%BW]")
    rows = [header]
    for line in lines[1:]:
        v = [float(x) for x in line.split(",")]
        rows.append(",".join(f"{x:.9f}" for x in [v[0] * 1.4 / 1.1] + [f * 1.25 / 833.85 * 100 for f in v[1:4]] + v[4:]))
    path.write_text("\n".join(rows) + "\n")
    return str(path)


def test_two_workers_give_the_single_runs(fmu, tmp_path):
    result, run = study(fmu, tmp_path / "out", "--patients", "3", "--seed", "7", "--design", "paper:",
                        "--design", "thin:liner_thickness=0.006,wear_law=kang2009")
    rows = result["patients"]
    assert len(rows) == 6 and {r["design"] for r in rows} == {"paper", "thin"}
    assert "simulations done" in run.stderr and "paper" in run.stdout
    for row in rows:
        design = ["--set", "liner_thickness=0.006", "--set", "wear_law=kang2009"] if row["design"] == "thin" else []
        single = cli(*patient_sets(row), *design)
        law = single["wear_law"]
        assert rel(row["linear_wear_mm_per_year"], single["linear_wear_mm_per_year"][law]) < 1e-6
        assert rel(row["volumetric_wear_mm3_per_year"], single["volumetric_wear_mm3_per_year"][law]) < 1e-6
        assert rel(row["creep_mm"], single["creep_mm"]) < 1e-6
        assert rel(row["total_penetration_mm"], single["total_penetration_mm"]) < 1e-6
        assert row["edge_loading"] == single["edge_loading"]
    # The summary's share above the threshold is the rows' share.
    paper = [r["linear_wear_mm_per_year"] for r in rows if r["design"] == "paper"]
    assert result["summary"]["paper"]["share_above_threshold"] == np.mean(np.array(paper) > 0.1)
    for name in ("population.csv", "population.png"):
        assert os.path.getsize(tmp_path / "out" / name) > 100
    # The CSV names its units and the study: gait, wear law, seed.
    with open(tmp_path / "out" / "population.csv") as f:
        lines = f.read().splitlines()
    assert lines[0].startswith("# HipWear population study: gait builtin_walking") and "seed" in lines[0], lines[0]
    assert "wear law kang2008, kang2009" in lines[0], lines[0]
    header = lines[2].split(",")
    for name in ("cup_inclination[deg]", "radial_clearance[um]", "head_diameter[mm]", "body_mass[kg]"):
        assert name in header, header
    first = dict(zip(header, lines[3].split(",")))
    patient0 = [r for r in rows if r["patient"] == int(first["patient"]) and r["design"] == first["design"]][0]
    assert abs(float(first["cup_inclination[deg]"]) - np.degrees(patient0["cup_inclination"])) < 1e-9


def test_an_activity_mix_gives_the_cli_mix(fmu, tmp_path):
    stairs = heavier_slower_cycle(tmp_path / "stairs.csv")
    result, _ = study(fmu, tmp_path / "out", "--patients", "2", "--seed", "3", "--quiet",
                      "--activity", "builtin_walking:0.95", "--activity", f"{stairs}:0.05")
    for row in result["patients"]:
        n = row["cycles_per_year"]
        mix = cli(*patient_sets(row, with_cycles=False), "--activity", f"builtin_walking:{0.95 * n!r}",
                  "--activity", f"{stairs}:{0.05 * n!r}")
        # Both rebuild the file with the same splines; the FMU takes their pieces over 1 ms steps.
        assert rel(row["linear_wear_mm_per_year"], mix["linear_wear_mm_per_year"]["kang2008"]) < 1e-4
        assert rel(row["volumetric_wear_mm3_per_year"], mix["volumetric_wear_mm3_per_year"]["kang2008"]) < 1e-4
        assert rel(row["creep_mm"], mix["creep_mm"]) < 1e-4
        assert rel(row["total_penetration_mm"], mix["total_penetration_mm"]) < 1e-4


def test_a_recorded_gait_at_100_hz_gives_the_clis_figures(fmu, tmp_path):
    # examples/gait/walking_10ms.csv: the builtin cycle sampled at 10 ms, as a recording would
    # be. The study rebuilds it with the CLI's splines (examples/hipwear_fmu.py, on_grid).
    gait = os.path.join(ROOT, "examples", "gait", "walking_10ms.csv")
    result, _ = study(fmu, tmp_path / "out", "--patients", "2", "--seed", "5", "--quiet", "--activity", f"{gait}:1")
    for row in result["patients"]:
        single = cli(*patient_sets(row), "--gait", gait)
        for key in FIGURES[:3]:
            ours = single[key]["kang2008"] if isinstance(single[key], dict) else single[key]
            assert rel(row[key], ours) < 5e-3, (key, row[key], ours)


def test_the_combination_of_maps_is_the_clis_mix(tmp_path):
    stairs = heavier_slower_cycle(tmp_path / "stairs.csv")
    for name, args in [("walk", ["--set", "cycles_per_year=1.1e6"]), ("stairs", ["--gait", stairs, "--set", "cycles_per_year=6e4"])]:
        cli(*args, "--out", str(tmp_path / name))
    mix = cli("--activity", "builtin_walking:1.1e6", "--activity", f"{stairs}:6e4")
    maps = [population_study.read_maps(tmp_path / n / "maps.csv") for n in ("walk", "stairs")]
    for law in ("kang2008", "kang2009"):
        combined = population_study.combine(maps, law, 0.008)
        assert rel(combined["linear_wear_mm_per_year"], mix["linear_wear_mm_per_year"][law]) < 1e-5
        assert rel(combined["volumetric_wear_mm3_per_year"], mix["volumetric_wear_mm3_per_year"][law]) < 1e-5
        assert rel(combined["creep_mm"], mix["creep_mm"]) < 1e-5
        assert rel(combined["mean_pressure_max_MPa"], mix["mean_pressure_max_MPa"]) < 1e-5
    # Creep is not the sum of the activities' creep: it restarts no log law.
    alone = [cli(*a)["creep_mm"] for a in (["--set", "cycles_per_year=1.1e6"], ["--gait", stairs, "--set", "cycles_per_year=6e4"])]
    assert mix["creep_mm"] < sum(alone)


def test_a_run_stopped_at_a_limit_is_reported_not_lost(fmu, tmp_path):
    result, run = study(fmu, tmp_path / "out", "--patients", "2", "--quiet", "--design", "paper:",
                        "--design", "limited:contact_pressure_limit=6e6,contact_pressure_warning=5e6")
    limited = [r for r in result["patients"] if r["design"] == "limited"]
    assert len(limited) == 2 and all("contact_pressure_limit" in r["failure"] for r in limited)
    assert all(r["linear_wear_mm_per_year"] is None for r in limited)
    assert result["summary"]["limited"] == {"patients": 0, "failed": 2, "warned": 0}
    assert result["summary"]["paper"]["failed"] == 0 and "every run failed (2)" in run.stdout


def test_the_draws_follow_the_stated_distributions():
    patients = population_study.draw_patients(20000, seed=11)
    assert patients == population_study.draw_patients(20000, seed=11)
    column = {k: np.array([p[k] for p in patients]) for k in patients[0]}
    assert abs(column["body_mass"].mean() - 80.0) < 0.5 and abs(column["body_mass"].std() - 15.0) < 0.5
    assert abs(np.median(column["cycles_per_year"]) - 1e6) < 2e4
    assert abs(np.degrees(column["cup_inclination"]).mean() - 45.0) < 0.2
    assert abs(np.degrees(column["cup_anteversion"]).mean() - 15.0) < 0.3
    assert abs(np.mean(column["head_diameter"] == 0.028) - 0.45) < 0.02
    assert 30e-6 <= column["radial_clearance"].min() and column["radial_clearance"].max() <= 150e-6


@pytest.mark.parametrize("args, needle", [
    (["--design", "thin"], "LABEL:NAME=VALUE"),
    (["--design", "x:no_such_parameter=1"], "no variable `no_such_parameter`"),
    (["--design", "x:liner_thickness=-1"], "liner_thickness"),
    (["--activity", "stairs.csv:0.1"], "stairs.csv: no such file"),
    (["--set", "cycles_per_year=5"], "set by the study itself"),
    (["--patients", "0"], "at least 1"),
    (["--scheduler", "tcp://127.0.0.1:9"], "cannot reach the Dask scheduler at tcp://127.0.0.1:9 within 3 s"),
])
def test_bad_input_is_one_sentence_and_writes_nothing(fmu, tmp_path, args, needle):
    out = tmp_path / "out"
    started = time.time()
    run = subprocess.run([sys.executable, STUDY, "--fmu", fmu, "--out", str(out), *args], capture_output=True, text=True)
    assert run.returncode == 2, "bad input exits 2, as the CLI"
    assert time.time() - started < 30, "an unreachable scheduler is named within seconds"
    assert needle in run.stderr, run.stderr
    assert len(run.stderr.strip().splitlines()) == 1, run.stderr
    assert not out.exists()


def test_an_existing_cluster_gives_the_same_study(fmu, tmp_path):
    from dask.distributed import LocalCluster

    local, _ = study(fmu, tmp_path / "local", "--patients", "2", "--seed", "5", "--quiet")
    # Workers started here know nothing of the example's modules: the task and its helpers
    # travel by value, the FMU as scattered bytes.
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        remote, _ = study(fmu, tmp_path / "remote", "--patients", "2", "--seed", "5", "--quiet",
                          "--scheduler", cluster.scheduler_address)
    assert remote["patients"] == local["patients"]


def test_a_recorded_multi_rate_trial_gives_the_clis_figures(fmu, tmp_path):
    # Three strides written with OpenSim's STOFileAdapter (motion at 60 Hz, the reaction on the
    # femur in ground at 200 Hz with 15 N of noise, half a stride before and after): the study
    # runs the whole strides and annualises per stride, as `hipwear simulate` does on the files.
    # Neither is told the force's frame, body or side: both read them from the column names.
    from test_real_trials import write_trial

    motion, forces = write_trial(fmu, tmp_path, strides=3, motion_hz=60.0, forces_hz=200.0, noise_n=15.0)
    result, run = study(fmu, tmp_path / "out", "--patients", "2", "--seed", "9", "--quiet",
                        "--activity", f"{motion}+{forces}:1")
    assert "3 whole stride(s)" in run.stderr, run.stderr
    for row in result["patients"]:
        assert not row["failure"], row["failure"]
        single = cli(*patient_sets(row), "--motion", motion, "--forces", forces)
        assert single["stride_count"] == 3
        for key in FIGURES:
            ours = single[key]["kang2008"] if isinstance(single[key], dict) else single[key]
            assert rel(row[key], ours) < 5e-3, (key, row[key], ours)


def test_a_spreadsheets_csv_utf8_reads_like_the_plain_file_and_other_separators_are_named():
    # A spreadsheet's "CSV UTF-8": a byte-order mark and CRLF line ends, and a comma at the end
    # of each line, as the CLI reads them.
    from hipwear_fmu import InputError, parse_gait_csv

    walk = subprocess.run([CLI, "cycle", "builtin_walking"], capture_output=True, text=True, check=True).stdout
    times, signals = parse_gait_csv(walk, "plain.csv")
    marked_times, marked_signals = parse_gait_csv("\ufeff" + walk.replace("\n", "\r\n"), "marked.csv")
    assert np.array_equal(times, marked_times) and np.array_equal(signals, marked_signals)
    trailing_times, trailing_signals = parse_gait_csv(walk.replace("\n", ",\n"), "trailing.csv")
    assert np.array_equal(times, trailing_times) and np.array_equal(signals, trailing_signals)
    for separator, named in [(";", "separated by `;`"), ("\t", "separated by tabs")]:
        with pytest.raises(InputError, match=named):
            parse_gait_csv(walk.replace(",", separator), "separated.csv")


def test_a_gait_with_noisy_hip_angles_is_warned_of_unless_filtered(tmp_path, capsys):
    # The study reads each gait once (`load_activities`) and warns of noise on its hip angles
    # as `hipwear simulate` does; `--lowpass-angles` filters them before the patients' runs.
    path = write_noisy_gait_csv(tmp_path / "noisy.csv")
    cli_run = cli("--gait", str(path))
    [cli_warning] = [w for w in cli_run["warnings"] if "hip angles carry" in w]
    measure = cli_warning.split("carry ")[1].split(" deg")[0]

    population_study.load_activities([f"{path}:1"], (None, None, None, None, None, None), 1e-3)
    assert f"warning: {path}: the hip angles carry {measure} deg RMS above 12 Hz" in capsys.readouterr().err
    [(_, _, table)] = population_study.load_activities([f"{path}:1"], (None, None, None, None, None, 6.0), 1e-3)
    assert "hip angles" not in capsys.readouterr().err
    # The angles on the grid are the filtered ones: of the noise's 0.1 deg RMS, what lies below
    # 6 Hz is left (about a third of it, 6 of the 50 Hz the samples hold).
    clean = population_study.load_activities([os.path.join(EXAMPLES, "gait", "walking_10ms.csv") + ":1"],
                                             (None, None, None, None, None, 6.0), 1e-3)[0][2]
    left = np.degrees(np.sqrt(np.mean((np.asarray(table["values"][3:]) - np.asarray(clean["values"][3:])) ** 2)))
    assert left < 0.05, left


def test_the_fmus_warnings_of_a_patient_are_kept_in_its_row(fmu, tmp_path):
    # Friction 0.1 swings the head over 15% of its path (docs/coupling.md): every run of the
    # rough design warns, none of the smooth one does, and the table counts them.
    result, run = study(fmu, tmp_path, "--patients", "3", "--design", "smooth:",
                        "--design", "rough:friction_coefficient=0.1")
    rows = result["patients"]
    rough = [r for r in rows if r["design"] == "rough"]
    assert len(rough) == 3 and all("driven by friction" in r["warnings"] for r in rough), rough
    assert all(r["warnings"] == "" for r in rows if r["design"] == "smooth")
    assert result["summary"]["rough"]["warned"] == 3 and result["summary"]["smooth"]["warned"] == 0
    assert "3 run(s) finished with a warning of the FMU" in run.stdout, run.stdout
    with open(tmp_path / "population.csv") as f:
        assert f.read().splitlines()[2].endswith(",warnings")


def test_the_examples_reader_takes_a_row_of_units_and_any_case_as_the_cli_does(tmp_path):
    with open(os.path.join(EXAMPLES, "gait", "walking_10ms.csv")) as f:
        header, *rows = f.read().splitlines()
    names = [c.split("[")[0] for c in header.split(",")]
    units = [c.split("[")[1].rstrip("]") for c in header.split(",")]
    plain = population_study.parse_gait_csv("\n".join([header, *rows]), "plain.csv", 80.0)
    under = population_study.parse_gait_csv("\n".join([",".join(names), ",".join(units), *rows]), "under.csv", 80.0)
    assert np.array_equal(plain[0], under[0]) and np.array_equal(plain[1], under[1])
    capitalised = population_study.parse_gait_csv("\n".join([header.replace("time", "Time"), *rows]), "cap.csv", 80.0)
    assert np.array_equal(plain[0], capitalised[0]) and np.array_equal(plain[1], capitalised[1])
    with pytest.raises(population_study.InputError, match="`time` has no unit: name it with its unit in brackets"):
        population_study.parse_gait_csv("\n".join([",".join(names), *rows]), "bare.csv", 80.0)
