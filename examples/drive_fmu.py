#!/usr/bin/env python3
"""Drive hipwear.fmu with a gait through FMPy and plot the contact force and the growing wear.

    python examples/drive_fmu.py --gait my_gait.csv --out hip.png
    python examples/drive_fmu.py                      # the builtin cycle shipped in the FMU

The gait is a CSV table with a header of names and units, as `hipwear cycle builtin_walking`
writes it: time[s], hip_force_x[N], hip_force_y[N], hip_force_z[N] (the drive on the head in
the pelvis frame), hip_flexion[deg], hip_adduction[deg], hip_rotation[deg]; columns in any
order, times in s or ms, forces in N, kN or %BW (of --body-mass), angles in deg or rad
(docs/studies.md). The table is rebuilt as `hipwear simulate` rebuilds it (not-a-knot
splines, the whole strides between its heel strikes), and at every communication step the FMU
receives the splines' piece: the six inputs in N and rad with their time derivatives of
orders 1 to 3 (`fmi2SetRealInputDerivatives`, through FMPy's `FMU2Slave`), so that its figures
are the CLI's on the same file. It returns the contact force and the wear accumulated so far.
"""
import argparse
import os
import sys
import zipfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from hipwear_fmu import (InputError, NotAKnotSpline, Session, angle_noise_warning,  # noqa: E402
                         gait_csv_in_body_weight, gait_csv_text, parse_gait_csv, trial_on_grid, whole_strides,
                         zero_lag_lowpass)

DEFAULT_FMU = os.path.join(HERE, "..", "target", "fmu", "hipwear.fmu")


def fail(sentence, status=2):
    """One sentence on standard error and the exit status (2 bad input, 1 a failed run)."""
    print(f"drive_fmu: {sentence}", file=sys.stderr)
    sys.exit(status)


def read_gait(path, fmu, body_mass, lowpass_angles=None, lowpass_forces=None):
    """The gait table's times (s) and six signals (N and rad), its hip angles low-pass
    filtered at `lowpass_angles` Hz and its forces at `lowpass_forces` Hz where given; whether its forces were in %BW (scaled by
    `body_mass`); and the warning of noise on its hip angles, as `hipwear simulate` gives it,
    or None."""
    try:
        if path:
            text = gait_csv_text(path)
            times, values = parse_gait_csv(text, path, body_mass)
            in_body_weight = gait_csv_in_body_weight(text, path)
        else:
            path = "the builtin cycle"
            with zipfile.ZipFile(fmu) as z:
                text = z.read("resources/builtin_walking.csv").decode()
            times, values = parse_gait_csv(text, path, body_mass)
            in_body_weight = False
        values = list(values)
        if lowpass_forces is not None:
            values[:3] = [zero_lag_lowpass(times, f, lowpass_forces, path) for f in values[:3]]
        if lowpass_angles is not None:
            values[3:] = [zero_lag_lowpass(times, a, lowpass_angles, path, "--lowpass-angles", "angle")
                          for a in values[3:]]
    except InputError as e:
        fail(str(e))
    return times, values, in_body_weight, angle_noise_warning(times, values[3:], path)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", default=DEFAULT_FMU)
    parser.add_argument("--gait", help="gait CSV (default: the FMU's builtin walking cycle)")
    parser.add_argument("--step", type=float, default=1e-3, help="communication step, s")
    parser.add_argument("--accuracy", type=float, default=1e-3,
                        help="relative error target of the figures; the FMU chooses its grid from it (default 1e-3)")
    parser.add_argument("--body-mass", type=float, default=85.0, help="body mass for loads in %%BW, kg (default 85)")
    parser.add_argument("--lowpass-forces", type=float, metavar="HZ",
                        help="filter the forces below HZ first, as the CLI's --lowpass-forces (zero-lag fourth-order "
                             "Butterworth; e.g. 30 for forces recorded with noise above about 200 Hz)")
    parser.add_argument("--lowpass-angles", type=float, metavar="HZ",
                        help="filter the hip angles below HZ first, as the CLI's --lowpass-angles (zero-lag "
                             "fourth-order Butterworth; e.g. 6: noise on the angles adds sliding and cross-shear)")
    parser.add_argument("--out", default="hipwear_fmu.png", help="plot file")
    args = parser.parse_args(argv)

    # Bad input is refused before the run, so that a finished run is not lost at the plot.
    if not os.path.isfile(args.fmu):
        fail(f"{args.fmu}: no such FMU (build it with `bash fmu/build.sh`)")
    folder = os.path.dirname(os.path.abspath(args.out))
    if os.path.isdir(args.out):
        fail(f"--out {args.out} is a folder; give the plot's file name, e.g. {os.path.join(args.out, 'hip.png')}")
    if not os.path.isdir(folder) or not os.access(folder, os.W_OK):
        fail(f"--out {args.out}: {folder} is not a folder that can be written")
    times, values, in_body_weight, noise = read_gait(args.gait, args.fmu, args.body_mass, args.lowpass_angles,
                                                     args.lowpass_forces)
    if in_body_weight:
        print(f"drive_fmu: note: the forces in %BW are scaled by --body-mass {args.body_mass:g} kg", file=sys.stderr)
    if noise:
        print(f"drive_fmu: warning: {noise}", file=sys.stderr)
    splines = [NotAKnotSpline(times, v) for v in values]
    start, stop, strikes, note = whole_strides(splines, (times[0], times[-1]), (times[0], times[-1]))
    if note:
        print(f"drive_fmu: note: {note}", file=sys.stderr)
    grid, signals, derivatives = trial_on_grid(splines, start, stop, args.step)
    parameters = {"accuracy": args.accuracy, "cycle_period": (stop - start) / max(len(strikes) - 1, 1),
                  "body_mass": args.body_mass}
    try:
        fmu = Session(args.fmu)
        grid, outputs, flags = fmu.run(parameters, start, stop, grid_signals=(grid, signals), grid_slopes=derivatives)
    except InputError as e:
        # The FMU's own sentence: a setting it refused (exit 2) or a validity limit of the run (1).
        fail(f"the FMU stopped the run: {e}", 2 if "fmi2DoStep" not in str(e) else 1)
    for w in flags["warnings"]:
        print(f"drive_fmu: warning: {w}", file=sys.stderr)
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    top.plot(grid, outputs["contact_force"])
    top.set_ylabel("contact force [N]")
    bottom.plot(grid, outputs["wear_volume"] * 1e9)
    bottom.set_ylabel("wear volume so far [mm$^3$]")
    bottom.set_xlabel("time [s]")
    fig.suptitle("hipwear.fmu driven by FMPy")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"annual linear wear {outputs['annual_wear_depth'][-1] * 1e3:.4f} mm/yr")
    print(f"annual volumetric wear {outputs['annual_wear_volume'][-1] * 1e9:.3f} mm^3/yr")
    print(f"creep after one year {outputs['annual_creep_depth'][-1] * 1e3:.4f} mm")
    print(f"plot written to {args.out}")
    return grid, outputs


if __name__ == "__main__":
    main()
