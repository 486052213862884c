"""Shared helpers of the acceptance tests on the packaged FMU (target/fmu/hipwear.fmu)."""
import csv
import io
import json
import os
import subprocess
import zipfile

import numpy as np
import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
FMU = os.path.join(ROOT, "target", "fmu", "hipwear.fmu")
CLI = os.path.join(ROOT, "target", "release", "hipwear")
INPUTS = ["hip_force_x", "hip_force_y", "hip_force_z", "hip_flexion", "hip_adduction", "hip_rotation"]


@pytest.fixture(scope="session")
def fmu():
    assert os.path.exists(FMU), f"{FMU} is missing: run `bash fmu/build.sh`"
    return FMU


def cli_summary(*sets):
    """The CLI's JSON summary for the builtin cycle with `--set` options."""
    args = [CLI, "simulate", "--json"]
    for s in sets:
        args += ["--set", s]
    return json.loads(subprocess.run(args, check=True, capture_output=True).stdout)


def builtin_table(fmu_path):
    """The builtin cycle from the FMU's resources as FMPy's input array (N, rad)."""
    with zipfile.ZipFile(fmu_path) as z:
        rows = list(csv.reader(io.StringIO(z.read("resources/builtin_walking.csv").decode())))
    data = np.array([[float(x) for x in r] for r in rows[1:] if r])
    signals = np.zeros(len(data), dtype=[("time", float)] + [(n, float) for n in INPUTS])
    signals["time"] = data[:, 0]
    for k, name in enumerate(INPUTS):
        signals[name] = data[:, k + 1] if k < 3 else np.radians(data[:, k + 1])
    return signals


def rel(a, b):
    return abs(a - b) / abs(b)


def rotation(a, b, c):
    """Body-fixed Z-X-Y: Rz(a) Rx(b) Ry(c) (written out here, independent of OpenSim's)."""
    ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
    rz = np.array([[ca, -sa, 0], [sa, ca, 0], [0, 0, 1]])
    rx = np.array([[1, 0, 0], [0, cb, -sb], [0, sb, cb]])
    ry = np.array([[cc, 0, sc], [0, 1, 0], [-sc, 0, cc]])
    return rz @ rx @ ry


def write_table(path, times, columns, in_degrees=None):
    """A .mot/.sto file written by OpenSim's own STOFileAdapter."""
    import opensim as osim

    table = osim.TimeSeriesTable()
    table.setColumnLabels(list(columns))
    for k, t in enumerate(times):
        table.appendRow(float(t), osim.RowVector([float(columns[c][k]) for c in columns]))
    if in_degrees is not None:
        table.addTableMetaDataString("inDegrees", "yes" if in_degrees else "no")
    osim.STOFileAdapter.write(table, str(path))


GROUND_COLUMNS = [f"hip_r_on_femur_r_in_ground_f{a}" for a in "xyz"]


def write_builtin_as_opensim(fmu_path, directory):
    """The builtin cycle as OpenSim would give it, written by OpenSim's writer: `ik.mot` (hip
    angles in degrees, a pelvis tilted in ground by 8, -4, 3 deg) and `jr.sto` (the joint
    reaction on the femur, in ground, on a 2 ms time base). Returns the two paths."""
    cycle = builtin_table(fmu_path)  # loads in N (drive, pelvis frame), angles in rad, at 1 ms
    pelvis = np.radians([8.0, -4.0, 3.0])
    motion = {
        "pelvis_tilt": np.full(len(cycle), np.degrees(pelvis[0])),
        "pelvis_list": np.full(len(cycle), np.degrees(pelvis[1])),
        "pelvis_rotation": np.full(len(cycle), np.degrees(pelvis[2])),
        "hip_flexion_r": np.degrees(cycle["hip_flexion"]),
        "hip_adduction_r": np.degrees(cycle["hip_adduction"]),
        "hip_rotation_r": np.degrees(cycle["hip_rotation"]),
    }
    motion_path, forces_path = os.path.join(directory, "ik.mot"), os.path.join(directory, "jr.sto")
    write_table(motion_path, cycle["time"], motion, in_degrees=True)
    every = slice(None, None, 2)
    drive = np.stack([cycle["hip_force_x"], cycle["hip_force_y"], cycle["hip_force_z"]])[:, every]
    ground = -(rotation(*pelvis) @ drive)
    write_table(forces_path, cycle["time"][every], dict(zip(GROUND_COLUMNS, ground)))
    return motion_path, forces_path


def write_noisy_gait_csv(path, noise_deg=0.1, seed=5):
    """examples/gait/walking_10ms.csv (the builtin cycle at 100 Hz) with Gaussian noise of
    `noise_deg` on its three hip angles, written to `path`; returns the path."""
    with open(os.path.join(ROOT, "examples", "gait", "walking_10ms.csv")) as f:
        header, *rows = f.read().splitlines()
    noise = np.random.default_rng(seed).normal(0.0, noise_deg, (len(rows), 3))
    noisy = [",".join(v[:4] + [f"{float(x) + n:.6f}" for x, n in zip(v[4:], e)])
             for v, e in zip((r.split(",") for r in rows), noise)]
    with open(path, "w") as f:
        f.write("\n".join([header, *noisy]) + "\n")
    return path
