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
