#!/usr/bin/env python3
"""How a host should feed the FMU: the annual figures of one recorded stride against the rate
at which the host has its inputs and how it rebuilds them between communication points.

The trial is the builtin cycle recorded as OpenSim would give it (motion and forces written by
OpenSim's own writer at 1 kHz, the reaction on the femur in ground), one stride. A host with
samples at RATE Hz rebuilds the six inputs on the FMU's 1 ms communication grid in one of four
ways, and the FMU runs the stride (mesh_resolution 90):
  hold      the last sample, held (no input derivatives)
  linear    linear interpolation between the samples, held over each 1 ms step
  linear+d  linear interpolation, with the chord to the next point as the input derivative
  cubic+d   the CLI's not-a-knot spline of the samples, with its derivatives for the angles
            and the chords for the forces (what examples/opensim_to_hipwear.py does)
The reference is `hipwear simulate` on the same 1 kHz files. Prints a Markdown table.

    .venv/bin/python scripts/host_feeding.py [--fmu target/fmu/hipwear.fmu]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "examples"))
sys.path.insert(0, os.path.join(ROOT, "tests", "acceptance"))

from hipwear_fmu import NotAKnotSpline, Session, on_grid_from_splines  # noqa: E402

RATES = [1000, 200, 100, 60]
WAYS = ["hold", "linear", "linear+d", "cubic+d"]
STEP = 1e-3


def rebuilt(way, t_samples, samples, grid):
    """The six signals on `grid` and their slopes (None: no input derivatives)."""
    if way == "hold":
        index = np.clip(np.searchsorted(t_samples, grid, side="right") - 1, 0, len(t_samples) - 1)
        return samples[:, index], None
    if way in ("linear", "linear+d"):
        values = np.vstack([np.interp(grid, t_samples, s) for s in samples])
        if way == "linear":
            return values, None
        return values, np.diff(values, axis=1) / np.diff(grid)
    return on_grid_from_splines([NotAKnotSpline(t_samples, s) for s in samples], grid)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", default=os.path.join(ROOT, "target", "fmu", "hipwear.fmu"))
    args = parser.parse_args()
    from conftest import rotation  # the pelvis rotation written out independently of OpenSim
    from test_real_trials import write_trial

    work = tempfile.mkdtemp(prefix="hipwear-feeding-")
    motion, forces = write_trial(args.fmu, work, strides=2, motion_hz=1000.0, forces_hz=1000.0, noise_n=0.0)
    cli = os.path.join(ROOT, "target", "release", "hipwear")
    trial = json.loads(subprocess.run([cli, "simulate", "--json", "--quiet", "--motion", motion, "--forces", forces,
                                       "--set", "mesh_resolution=90"], check=True, capture_output=True).stdout)
    first = trial["strides"][0]
    start, stop = first["start_s"], first["start_s"] + first["duration_s"]
    reference = json.loads(subprocess.run(
        [cli, "simulate", "--json", "--quiet", "--motion", motion, "--forces", forces, "--from", str(start),
         "--to", str(stop), "--set", "mesh_resolution=90"], check=True, capture_output=True).stdout)
    # The trial's inputs in the pelvis frame, as the FMU takes them (drive convention).
    import opensim as osim

    m, f = osim.TimeSeriesTable(motion), osim.TimeSeriesTable(forces)
    t = np.array(m.getIndependentColumn())
    angles = np.radians([m.getDependentColumn(c).to_numpy() for c in ("hip_flexion_r", "hip_adduction_r",
                                                                       "hip_rotation_r")])
    pelvis = np.radians([8.0, -4.0, 3.0])
    ground = np.array([f.getDependentColumn(f"hip_r_on_femur_r_in_ground_f{a}").to_numpy() for a in "xyz"])
    drive = -(rotation(*pelvis).T @ ground)
    steps = int(round((stop - start) / STEP))
    grid = start + (stop - start) * np.arange(steps + 1) / steps
    session = Session(args.fmu)
    keys = [("cross_shear_ratio", "cross_shear_ratio", 1.0), ("linear_wear_mm_per_year", "annual_wear_depth", 1e3),
            ("volumetric_wear_mm3_per_year", "annual_wear_volume", 1e9)]
    print("| rate | rebuilt as | cross-shear | linear wear | volume |")
    print("|---|---|---|---|---|")
    for rate in RATES:
        t_samples = np.arange(t[0], t[-1] + 1e-12, 1.0 / rate)
        samples = np.vstack([np.interp(t_samples, t, s) for s in np.vstack([drive, angles])])
        for way in WAYS:
            values, slopes = rebuilt(way, t_samples, samples, grid)
            parameters = {"cycle_period": stop - start, "mesh_resolution": 90, "load_frame": "pelvis",
                          "load_convention": "drive"}
            _, outputs, _ = session.run(parameters, start, stop, grid_signals=(grid, values), record=False,
                                        grid_slopes=slopes, hold=slopes is None)
            cells = []
            for summary_key, output, scale in keys:
                ours = float(outputs[output][-1]) * scale
                theirs = reference[summary_key] if summary_key == "cross_shear_ratio" else reference[summary_key]["kang2008"]
                cells.append(f"{100 * (ours / theirs - 1):+.2f}%")
            print(f"| {rate} Hz | {way} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
