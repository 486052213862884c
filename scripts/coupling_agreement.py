#!/usr/bin/env python3
"""The agreement table of docs/coupling.md: the OpenSim example and the population study on
recorded trials against `hipwear simulate` on the same files (mesh_resolution 90, 1 ms steps).

Each trial is the builtin cycle written as OpenSim writes a recording (`write_trial` of
tests/acceptance/test_real_trials.py: motion at 60 Hz, the reaction on the femur in ground at
200 Hz, Gaussian noise on the forces, half a stride before and after). Prints one line per case
with the largest relative difference over the annual figures.

    .venv/bin/python scripts/coupling_agreement.py   (after `bash fmu/build.sh`)
"""
import json
import os
import pathlib
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path[:0] = [os.path.join(ROOT, "examples"), os.path.join(ROOT, "tests", "acceptance")]

import population_study  # noqa: E402
from test_real_trials import write_trial  # noqa: E402

CLI = os.path.join(ROOT, "target", "release", "hipwear")
FMU = os.path.join(ROOT, "target", "fmu", "hipwear.fmu")
RHO = ["--set", "mesh_resolution=90"]
FIGURES = ["linear_wear_mm_per_year", "volumetric_wear_mm3_per_year", "creep_mm", "total_penetration_mm"]
COLUMNS = ",".join(f"hip_r_on_femur_r_in_ground_f{a}" for a in "xyz")
TRIAL_OPTIONS = ["--force-frame", "ground", "--force-on", "femur", "--force-columns", COLUMNS]


def cli(*args):
    return json.loads(subprocess.run([CLI, "simulate", "--json", "--quiet", *RHO, *args], check=True,
                                     capture_output=True, text=True).stdout)


def figure(summary, key):
    value = summary[key]
    return value["kang2008"] if isinstance(value, dict) else value


def largest(ours, reference):
    return max(abs(ours[k] / figure(reference, k) - 1) for k in FIGURES if k in ours)


def example_case(strides, noise):
    work = tempfile.mkdtemp(prefix="hipwear-agreement-")
    motion, forces = write_trial(FMU, work, strides=strides, noise_n=noise)
    result = os.path.join(work, "example.json")
    subprocess.run([sys.executable, os.path.join(ROOT, "examples", "opensim_to_hipwear.py"), "--fmu", FMU,
                    "--motion", motion, "--forces", forces, *TRIAL_OPTIONS, *RHO, "--out",
                    os.path.join(work, "plot.png"), "--json", result], check=True, capture_output=True)
    with open(result) as f:
        return largest(json.load(f), cli("--motion", motion, "--forces", forces))


def population_case(activity, cli_gait, extra=()):
    out = pathlib.Path(tempfile.mkdtemp(prefix="hipwear-agreement-"))
    subprocess.run([sys.executable, os.path.join(ROOT, "examples", "population_study.py"), "--fmu", FMU,
                    "--workers", "2", *RHO, "--out", str(out), "--patients", "3", "--seed", "4", "--quiet",
                    "--activity", activity, *extra], check=True, capture_output=True)
    rows = json.loads((out / "population.json").read_text())["patients"]
    names = population_study.PATIENT_PARAMETERS + ["cycles_per_year"]
    return max(largest(row, cli(*[a for n in names for a in ("--set", f"{n}={row[n]!r}")], *cli_gait))
               for row in rows)


def main():
    print(f"example, one stride, no noise: {100 * example_case(1, 0.0):.4f}%", flush=True)
    print(f"example, one stride, 15 N of noise: {100 * example_case(1, 15.0):.4f}%", flush=True)
    print(f"example, three strides, 15 N of noise: {100 * example_case(3, 15.0):.4f}%", flush=True)
    work = tempfile.mkdtemp(prefix="hipwear-agreement-")
    motion, forces = write_trial(FMU, work, strides=3, noise_n=15.0)
    worst = population_case(f"{motion}+{forces}:1", ["--motion", motion, "--forces", forces], TRIAL_OPTIONS)
    print(f"population study, three strides, 15 N of noise, three patients: {100 * worst:.4f}%", flush=True)
    gait = os.path.join(ROOT, "examples", "gait", "walking_10ms.csv")
    worst = population_case(f"{gait}:1", ["--gait", gait])
    print(f"population study, walking_10ms.csv, three patients: {100 * worst:.4f}%", flush=True)


if __name__ == "__main__":
    main()
