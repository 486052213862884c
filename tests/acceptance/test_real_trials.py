"""Raw multi-stride trials written by OpenSim's own writer (STOFileAdapter): the CLI runs them
with no option but the two files and gives the builtin cycle's figures per stride; the OpenSim
example runs one of the strides the CLI found with --from/--to."""
import json
import os
import subprocess
import sys

import numpy as np

from conftest import CLI, ROOT, builtin_table, rel, rotation, write_table

EXAMPLE = os.path.join(ROOT, "examples", "opensim_to_hipwear.py")
PERIOD = 1.1
KEYS = [("linear_wear_mm_per_year", "kang2008"), ("volumetric_wear_mm3_per_year", "kang2008"), ("creep_mm",)]


def figure(summary, path):
    for key in path:
        summary = summary[key]
    return summary


def write_trial(fmu_path, directory, strides, side="r", lead=0.35, tail=0.45, motion_hz=60.0, forces_hz=200.0,
                noise_n=15.0, angle_noise_deg=0.0):
    """The builtin cycle as `strides` cycles (plus `lead` and `tail` shares of a cycle before
    and after) recorded as OpenSim writes them: motion at `motion_hz` in degrees (with Gaussian
    noise of `angle_noise_deg` on the hip angles), the reaction on the femur in ground at
    `forces_hz` with Gaussian noise. Returns the two paths."""
    cycle = builtin_table(fmu_path)
    t_cycle = np.asarray(cycle["time"], dtype=float)
    phase = lambda t: np.mod(t, PERIOD)
    sample = lambda name, t: np.interp(phase(t), t_cycle, np.asarray(cycle[name], dtype=float), period=PERIOD)
    start, stop = -lead * PERIOD, (strides + tail) * PERIOD
    t_motion = np.arange(start, stop, 1.0 / motion_hz)
    # Its own time base, within a sample interval of the motion's range at both ends.
    t_forces = np.arange(start + 0.26 / forces_hz, stop - 0.4 / forces_hz, 1.0 / forces_hz)
    pelvis = np.radians([8.0, -4.0, 3.0])
    motion = {
        "pelvis_tilt": np.full(len(t_motion), np.degrees(pelvis[0])),
        "pelvis_list": np.full(len(t_motion), np.degrees(pelvis[1])),
        "pelvis_rotation": np.full(len(t_motion), np.degrees(pelvis[2])),
    }
    angle_noise = np.random.default_rng(5).normal(0.0, angle_noise_deg, (3, len(t_motion)))
    for k, name in enumerate(("flexion", "adduction", "rotation")):
        motion[f"hip_{name}_{side}"] = np.degrees(sample(f"hip_{name}", t_motion)) + angle_noise[k]
    drive = np.stack([sample(f"hip_force_{a}", t_forces) for a in "xyz"])
    ground = -(rotation(*pelvis) @ drive) + np.random.default_rng(3).normal(0.0, noise_n, drive.shape)
    columns = [f"hip_{side}_on_femur_{side}_in_ground_f{a}" for a in "xyz"]
    motion_path, forces_path = os.path.join(directory, "ik.mot"), os.path.join(directory, "jr.sto")
    write_table(motion_path, t_motion, motion, in_degrees=True)
    write_table(forces_path, t_forces, dict(zip(columns, ground)))
    return motion_path, forces_path


def cli(*args):
    out = subprocess.run([CLI, "simulate", "--json", "--quiet", "--set", "mesh_resolution=90", *args],
                         capture_output=True, text=True)
    return out


def example(fmu, tmp_path, motion, forces, *args):
    """The OpenSim example's summary (its --json) on the two files at rho 90 with `args`, and
    its standard error; the run must succeed."""
    out = subprocess.run([sys.executable, EXAMPLE, "--fmu", fmu, "--motion", str(motion), "--forces", str(forces),
                          "--set", "mesh_resolution=90", "--out", str(tmp_path / "plot.png"),
                          "--json", str(tmp_path / "example.json"), *args], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    with open(tmp_path / "example.json") as f:
        return json.load(f), out.stderr


#: The example's options that name the trial's force columns and what they are.
GROUND_FEMUR = ["--force-frame", "ground", "--force-on", "femur",
                "--force-columns", ",".join(f"hip_r_on_femur_r_in_ground_f{a}" for a in "xyz")]


def test_a_raw_trial_needs_only_its_two_files(fmu, tmp_path):
    motion, forces = write_trial(fmu, tmp_path, strides=3, noise_n=5.0)
    out = cli("--motion", motion, "--forces", forces)
    assert out.returncode == 0, out.stderr
    trial = json.loads(out.stdout)
    assert "partial strides" in out.stderr, out.stderr
    assert trial["stride_count"] == 3
    assert len(trial["strides"]) == 3
    builtin = json.loads(cli().stdout)
    # The noise itself moves the figures (15 N: the cross-shear ratio +3%, the volume +1.4%);
    # 5 N moves them by less than 0.5%.
    for key in KEYS:
        assert rel(figure(trial, key), figure(builtin, key)) < 5e-3, key
    for stride in trial["strides"]:
        assert abs(stride["duration_s"] - PERIOD) < 5e-3, stride
    assert trial["warnings"] == []


def test_the_example_runs_a_stride_the_cli_found(fmu, tmp_path):
    # A multi-rate trial (motion at 60 Hz, forces at 200 Hz): the example rebuilds both files'
    # signals with the CLI's not-a-knot splines, so the two agree within 0.5%.
    motion, forces = write_trial(fmu, tmp_path, strides=2, motion_hz=60.0, forces_hz=200.0, noise_n=0.0)
    trial = json.loads(cli("--motion", motion, "--forces", forces).stdout)
    first = trial["strides"][0]
    window = ["--from", str(first["start_s"]), "--to", str(first["start_s"] + first["duration_s"])]
    one = cli("--motion", motion, "--forces", forces, *window)
    assert one.returncode == 0, one.stderr
    one = json.loads(one.stdout)
    assert one["stride_count"] == 1
    ran, _ = example(fmu, tmp_path, motion, forces, *GROUND_FEMUR, *window)
    for key in KEYS:
        assert rel(ran[key[0]], figure(one, key)) < 5e-3, key
    outside = subprocess.run([sys.executable, EXAMPLE, "--fmu", fmu, "--motion", motion, "--forces", forces,
                              "--force-frame", "ground",
                              "--force-columns", ",".join(f"hip_r_on_femur_r_in_ground_f{a}" for a in "xyz"),
                              "--from", "0", "--to", "99", "--out", str(tmp_path / "no.png")],
                             capture_output=True, text=True)
    assert outside.returncode == 2, "bad input exits 2, as the CLI"
    assert "outside its data" in outside.stderr and "covers" in outside.stderr, outside.stderr
    assert not (tmp_path / "no.png").exists()
    # An output folder that does not exist is refused before the run.
    missing = subprocess.run([sys.executable, EXAMPLE, "--fmu", fmu, "--motion", motion, "--forces", forces,
                              "--out", str(tmp_path / "no such folder" / "p.png")], capture_output=True, text=True)
    assert missing.returncode == 2 and "does not exist" in missing.stderr, missing.stderr
    assert "Traceback" not in missing.stderr


def test_a_left_trial_with_a_short_force_file_is_refused_then_windowed(fmu, tmp_path):
    motion, forces = write_trial(fmu, tmp_path, strides=2, side="l")
    with open(forces) as f:
        lines = f.read().splitlines()
    header_end = lines.index("endheader") + 2
    kept = lines[:header_end] + [l for l in lines[header_end:] if float(l.split("\t")[0]) <= 1.3]
    short = os.path.join(tmp_path, "short.sto")
    with open(short, "w") as f:
        f.write("\n".join(kept) + "\n")
    out = cli("--motion", motion, "--forces", short)
    assert out.returncode == 2, out.stderr
    assert "short.sto" in out.stderr and "differs from the motion's" in out.stderr, out.stderr
    out = cli("--motion", motion, "--forces", short, "--from", "0", "--to", "1.25")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["parameters"]["side"] == "left"


def test_noisy_forces_over_three_strides_agree_at_1_ms_steps(fmu, tmp_path):
    # 15 N of noise on 200 Hz forces over three strides: held linearly between 1 ms
    # communication points (first derivatives only) the forces' corners drive the head's swing
    # in the cup (docs/coupling.md); handed the splines' pieces (derivatives of orders 1 to 3),
    # as the example does, the FMU gives the CLI's figures.
    motion, forces = write_trial(fmu, tmp_path, strides=3, motion_hz=60.0, forces_hz=200.0, noise_n=15.0)
    cli_run = json.loads(cli("--motion", motion, "--forces", forces).stdout)
    ran, _ = example(fmu, tmp_path, motion, forces, *GROUND_FEMUR)
    for key in KEYS:
        assert rel(ran[key[0]], figure(cli_run, key)) < 5e-3, (key, ran[key[0]], figure(cli_run, key))


def test_forces_recorded_at_1_khz_with_noise_are_filtered_as_the_cli_filters_them(fmu, tmp_path):
    # 5 N of noise on 1 kHz forces drives the head's swing (the CLI's wear is 2.3 times the
    # noise-free one, docs/coupling.md); `--lowpass-forces 30` in the example and in the CLI
    # gives the same figures, and the example prints no swing warning.
    motion, forces = write_trial(fmu, tmp_path, strides=3, motion_hz=200.0, forces_hz=1000.0, noise_n=5.0)
    cli_run = json.loads(cli("--motion", motion, "--forces", forces, "--lowpass-forces", "30").stdout)
    assert cli_run["swing_share"] < 0.02 and not cli_run["warnings"], cli_run["warnings"]
    ran, stderr = example(fmu, tmp_path, motion, forces, *GROUND_FEMUR, "--lowpass-forces", "30")
    assert "swings" not in stderr, stderr
    for key in KEYS:
        assert rel(ran[key[0]], figure(cli_run, key)) < 5e-3, (key, ran[key[0]], figure(cli_run, key))


def test_noise_on_the_hip_angles_is_warned_of_and_filtered_as_the_cli_does_it(fmu, tmp_path):
    # 0.1 deg of noise on 100 Hz angles adds about 12% to the linear wear (docs/studies.md,
    # "Noise in the motion"): the example warns of it with the CLI's measure of it, and
    # `--lowpass-angles 6` in both removes the warning and gives the same figures.
    motion, forces = write_trial(fmu, tmp_path, strides=2, motion_hz=100.0, noise_n=0.0, angle_noise_deg=0.1)

    cli_noisy = json.loads(cli("--motion", motion, "--forces", forces).stdout)
    [cli_warning] = [w for w in cli_noisy["warnings"] if "hip angles carry" in w]
    measure = cli_warning.split("carry ")[1].split(" deg")[0]
    _, stderr = example(fmu, tmp_path, motion, forces)
    assert f"warning: {motion}: the hip angles carry {measure} deg RMS above 12 Hz" in stderr, stderr
    assert "--lowpass-angles 6" in stderr, stderr

    cli_filtered = json.loads(cli("--motion", motion, "--forces", forces, "--lowpass-angles", "6").stdout)
    assert not cli_filtered["warnings"], cli_filtered["warnings"]
    filtered, stderr = example(fmu, tmp_path, motion, forces, "--lowpass-angles", "6", *GROUND_FEMUR)
    assert "hip angles" not in stderr, stderr
    for key in KEYS:
        assert rel(filtered[key[0]], figure(cli_filtered, key)) < 5e-3, (key, filtered[key[0]],
                                                                         figure(cli_filtered, key))
    # The noise is what the warning says it is: filtered, the wear is lower.
    assert figure(cli_filtered, KEYS[0]) < 0.97 * figure(cli_noisy, KEYS[0])


def test_a_states_table_with_coordinate_paths_reads_like_the_ik_motion(fmu, tmp_path):
    # OpenSim 4's states tables (a forward simulation's, Moco's) name each coordinate by its
    # path, `/jointset/hip_r/hip_flexion_r/value`, in radians, beside its speed.
    import opensim as osim

    motion, forces = write_trial(fmu, tmp_path, strides=2, noise_n=0.0)
    ik = osim.TimeSeriesTable(motion)
    joints = {"hip": "hip_r", "pelvis": "ground_pelvis"}
    states = {}
    for label in ik.getColumnLabels():
        path = f"/jointset/{joints[label.split('_')[0]]}/{label}"
        values = np.radians(ik.getDependentColumn(label).to_numpy())
        states[f"{path}/value"] = values
        states[f"{path}/speed"] = np.gradient(values, np.array(ik.getIndependentColumn()))
    states_path = tmp_path / "states.sto"
    write_table(states_path, np.array(ik.getIndependentColumn()), states, in_degrees=False)
    from_ik = json.loads(cli("--motion", motion, "--forces", forces).stdout)
    run = cli("--motion", str(states_path), "--forces", forces)
    assert run.returncode == 0, run.stderr
    from_states = json.loads(run.stdout)
    for key in KEYS:
        assert rel(figure(from_states, key), figure(from_ik, key)) < 1e-6, key
    # As an activity of a year too, where the motion is a .sto.
    mixed = json.loads(cli("--activity", f"{states_path}+{forces}:1e6").stdout)
    assert rel(figure(mixed, KEYS[0]), figure(from_ik, KEYS[0])) < 1e-6
    ran, _ = example(fmu, tmp_path, states_path, forces)
    for key in KEYS:
        assert rel(ran[key[0]], figure(from_ik, key)) < 5e-3, (key, ran[key[0]], figure(from_ik, key))
