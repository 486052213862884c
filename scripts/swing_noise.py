#!/usr/bin/env python3
"""The head's swing in the cup against the noise on recorded forces (docs/coupling.md, "The
head's swing in the cup"): three strides of the builtin cycle written as OpenSim recordings
(`write_trial` of tests/acceptance/test_real_trials.py: the reaction on the femur in ground
with Gaussian noise, the motion at the force rate up to 200 Hz), run by `hipwear simulate` on
the files at the default accuracy. Prints a Markdown table of `swing_share` and the annual
figures against the noise-free trial, and whether the run warned; with `--lowpass HZ` every run
filters the forces first (`hipwear simulate --lowpass-forces HZ`).

    .venv/bin/python scripts/swing_noise.py [--lowpass 30]   (after `cargo build --release` and
    `bash fmu/build.sh`)
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "acceptance"))

from test_real_trials import write_trial  # noqa: E402

CLI = os.path.join(ROOT, "target", "release", "hipwear")
FMU = os.path.join(ROOT, "target", "fmu", "hipwear.fmu")


def simulate(*args):
    return json.loads(subprocess.run([CLI, "simulate", "--json", "--quiet", *args], check=True,
                                     capture_output=True, text=True).stdout)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lowpass", type=float, help="filter the forces below this frequency first, Hz")
    args = parser.parse_args()
    extra = ["--lowpass-forces", str(args.lowpass)] if args.lowpass else []
    builtin = simulate()
    print(f"builtin cycle: swing_share {100 * builtin['swing_share']:.2f}%")
    print("| forces | noise | `swing_share` | linear wear | volume | cross-shear | warned |")
    print("|---|---|---|---|---|---|---|")
    reference = None
    for rate in [1000.0, 200.0, 100.0]:
        for noise in [0.0, 1.0, 5.0, 15.0]:
            work = tempfile.mkdtemp(prefix="hipwear-swing-")
            motion, forces = write_trial(FMU, work, strides=3, motion_hz=min(rate, 200.0), forces_hz=rate,
                                         noise_n=noise)
            run = simulate("--motion", motion, "--forces", forces, *extra)
            reference = reference or simulate("--motion", motion, "--forces", forces)
            change = lambda key: 100 * (run[key]["kang2008"] / reference[key]["kang2008"] - 1)
            cross_shear = 100 * (run["cross_shear_ratio"] / reference["cross_shear_ratio"] - 1)
            warned = "yes" if any("swings" in w for w in run["warnings"]) else "no"
            print(f"| {rate:.0f} Hz | {noise:g} N | {100 * run['swing_share']:.2f}% | "
                  f"{change('linear_wear_mm_per_year'):+.1f}% | {change('volumetric_wear_mm3_per_year'):+.1f}% | "
                  f"{cross_shear:+.1f}% | {warned} |", flush=True)


if __name__ == "__main__":
    main()
