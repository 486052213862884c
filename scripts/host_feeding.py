#!/usr/bin/env python3
"""How a host should feed the FMU: the annual figures of one recorded stride against the rate
at which the host has its inputs and how it rebuilds them between communication points.

The trial is the builtin cycle recorded as OpenSim would give it (motion and forces written by
OpenSim's own writer at 1 kHz, the reaction on the femur in ground), one stride; with
`--noise N` the forces carry N newtons of Gaussian noise, as a recorded JointReaction does. A
host with samples at RATE Hz rebuilds the six inputs on the FMU's 1 ms communication grid in
one of five ways, and the FMU runs the stride (mesh_resolution 90):
  hold      the last sample, held (no input derivatives)
  linear    linear interpolation between the samples, held over each 1 ms step
  linear+d  linear interpolation, with the chord to the next point as the input derivative
  cubic+d   the CLI's not-a-knot spline of the samples, first derivatives only: the angles'
            spline derivatives and the forces' chords (a first-order hold)
  cubic+d3  the same spline handed over piece by piece: derivatives of orders 1 to 3 of the
            cubic with the spline's values and slopes at both ends of each step (what
            examples/opensim_to_hipwear.py and examples/population_study.py do)
The reference is `hipwear simulate` on the same 1 kHz files; with `--noise`, on the host's own
samples written as a CSV gait (the CLI's splines of what the host has). Prints a Markdown table.

With `--start-shift S` the run starts S s after the stride's heel strike and lasts as long (a
whole period of the cycle, the reference on the same span as one stride): the FMU's start,
at rest in equilibrium, then falls elsewhere in the cycle.

    .venv/bin/python scripts/host_feeding.py [--fmu target/fmu/hipwear.fmu] [--noise 15] [--start-shift 0.35]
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

from hipwear_fmu import InputError, NotAKnotSpline, Session, on_grid_from_splines  # noqa: E402

RATES = [1000, 200, 100, 60]
WAYS = ["hold", "linear", "linear+d", "cubic+d", "cubic+d3"]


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
    values, derivatives = on_grid_from_splines([NotAKnotSpline(t_samples, s) for s in samples], grid)
    if way == "cubic+d3":
        return values, derivatives
    chords = np.diff(values, axis=1) / np.diff(grid)
    return values, np.vstack([chords[:3], derivatives[0][3:]])


def write_gait_csv(path, times, samples):
    """The host's samples (pelvis-frame drive in N, angles in rad) as a CSV gait."""
    header = "time[s],hip_force_x[N],hip_force_y[N],hip_force_z[N],hip_flexion[deg],hip_adduction[deg],hip_rotation[deg]"
    rows = np.column_stack([times, samples[:3].T, np.degrees(samples[3:]).T])
    np.savetxt(path, rows, delimiter=",", header=header, comments="", fmt="%.9g")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", default=os.path.join(ROOT, "target", "fmu", "hipwear.fmu"))
    parser.add_argument("--noise", type=float, default=0.0, help="noise on the recorded forces, N (default 0)")
    parser.add_argument("--step", type=float, default=1e-3, help="communication step, s (default 1e-3)")
    parser.add_argument("--start-shift", type=float, default=0.0,
                        help="start the run this long after the stride's heel strike, s (default 0)")
    args = parser.parse_args()
    if not 0.0 <= args.start_shift < 1.0:
        parser.error(f"--start-shift {args.start_shift} must lie in [0, 1) s: the trial holds one more stride")
    from conftest import rotation  # the pelvis rotation written out independently of OpenSim
    from test_real_trials import write_trial

    work = tempfile.mkdtemp(prefix="hipwear-feeding-")
    motion, forces = write_trial(args.fmu, work, strides=2, motion_hz=1000.0, forces_hz=1000.0,
                                 noise_n=args.noise)
    cli = os.path.join(ROOT, "target", "release", "hipwear")
    trial = json.loads(subprocess.run([cli, "simulate", "--json", "--quiet", "--motion", motion, "--forces", forces,
                                       "--set", "mesh_resolution=90"], check=True, capture_output=True).stdout)
    first = trial["strides"][0]
    start = first["start_s"] + args.start_shift
    stop = start + first["duration_s"]
    reference = json.loads(subprocess.run(
        [cli, "simulate", "--json", "--quiet", "--motion", motion, "--forces", forces, "--from", str(start),
         "--to", str(stop), "--strides", "1", "--set", "mesh_resolution=90"], check=True,
        capture_output=True).stdout)
    # The trial's inputs in the pelvis frame, as the FMU takes them (drive convention).
    import opensim as osim

    m, f = osim.TimeSeriesTable(motion), osim.TimeSeriesTable(forces)
    t = np.array(m.getIndependentColumn())
    angles = np.radians([m.getDependentColumn(c).to_numpy() for c in ("hip_flexion_r", "hip_adduction_r",
                                                                       "hip_rotation_r")])
    pelvis = np.radians([8.0, -4.0, 3.0])
    ground = np.array([f.getDependentColumn(f"hip_r_on_femur_r_in_ground_f{a}").to_numpy() for a in "xyz"])
    drive = -(rotation(*pelvis).T @ ground)
    steps = int(round((stop - start) / args.step))
    grid = start + (stop - start) * np.arange(steps + 1) / steps
    session = Session(args.fmu)
    keys = [("cross_shear_ratio", "cross_shear_ratio", 1.0), ("linear_wear_mm_per_year", "annual_wear_depth", 1e3),
            ("volumetric_wear_mm3_per_year", "annual_wear_volume", 1e9)]
    print("| rate | rebuilt as | cross-shear | linear wear | volume |")
    print("|---|---|---|---|---|")
    for rate in RATES:
        t_samples = np.arange(t[0], t[-1] + 1e-12, 1.0 / rate)
        samples = np.vstack([np.interp(t_samples, t, s) for s in np.vstack([drive, angles])])
        expected = reference
        if args.noise > 0.0:
            gait = os.path.join(work, f"host_{rate}.csv")
            write_gait_csv(gait, t_samples, samples)
            expected = json.loads(subprocess.run(
                [cli, "simulate", "--json", "--quiet", "--gait", gait, "--from", str(start), "--to", str(stop),
                 "--strides", "1", "--set", "mesh_resolution=90"], check=True, capture_output=True).stdout)
        for way in WAYS:
            values, slopes = rebuilt(way, t_samples, samples, grid)
            parameters = {"cycle_period": stop - start, "mesh_resolution": 90, "load_frame": "pelvis",
                          "load_convention": "drive"}
            try:
                _, outputs, _ = session.run(parameters, start, stop, grid_signals=(grid, values), record=False,
                                            grid_slopes=slopes, hold=slopes is None)
            except InputError as e:
                stopped = str(e).split(": ", 1)[-1].split(":")[0]
                print(f"| {rate} Hz | {way} | stopped: {stopped} | | |")
                continue
            cells = []
            for summary_key, output, scale in keys:
                ours = float(outputs[output][-1]) * scale
                theirs = expected[summary_key] if summary_key == "cross_shear_ratio" else expected[summary_key]["kang2008"]
                cells.append(f"{100 * (ours / theirs - 1):+.2f}%")
            print(f"| {rate} Hz | {way} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
