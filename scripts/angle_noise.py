#!/usr/bin/env python3
"""Noise in the motion against the figures (docs/studies.md, "Noise in the motion"): two strides
of the builtin cycle (`hipwear cycle builtin_walking`) written as an OpenSim motion at 100 Hz,
with Gaussian noise of the given standard deviations on the three hip angles, and the hip load
as the reaction on the femur in ground at 1 kHz; each run by `hipwear simulate` at the default
accuracy. Prints a Markdown table of the annual figures against the noise-free motion and the
angles' content above 12 Hz that the run warns of; with `--lowpass HZ` every run filters the
angles first (`hipwear simulate --lowpass-angles HZ`), and the figures are against the
noise-free motion unfiltered.

    python3 scripts/angle_noise.py [--seed 3] [--lowpass 6]   (after `cargo build --release`)
"""
import argparse
import json
import os
import random
import re
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLI = os.path.join(ROOT, "target", "release", "hipwear")
NOISE_DEG = [0.0, 0.01, 0.03, 0.1, 0.3]
MOTION_STEP = 10  # of the cycle's 1 ms rows: 100 Hz


def write_trial(folder, noise_deg, seed):
    """ik.mot (100 Hz, noise on the hip angles) and jr.sto (1 kHz) of two builtin strides."""
    text = subprocess.run([CLI, "cycle", "builtin_walking"], capture_output=True, text=True, check=True).stdout
    rows = [[float(x) for x in line.split(",")] for line in text.strip().splitlines()[1:]]
    period = rows[-1][0] - rows[0][0]
    trial = [[r[0] + k * period] + r[1:] for k in range(2) for r in rows[:-1]]
    trial.append([rows[-1][0] + period] + rows[-1][1:])
    rand = random.Random(seed)
    motion = [r[:1] + [0.0, 0.0, 0.0] + [a + rand.gauss(0.0, noise_deg) for a in r[4:7]] for r in trial[::MOTION_STEP]]
    head = "version=1\nnRows={}\nnColumns={}\ninDegrees=yes\nendheader\n"
    with open(os.path.join(folder, "ik.mot"), "w") as f:
        f.write("Coordinates\n" + head.format(len(motion), 7))
        f.write("time\tpelvis_tilt\tpelvis_list\tpelvis_rotation\thip_flexion_r\thip_adduction_r\thip_rotation_r\n")
        f.writelines("\t".join(f"{v:.6f}" for v in r) + "\n" for r in motion)
    with open(os.path.join(folder, "jr.sto"), "w") as f:
        f.write("JointReaction\n" + head.format(len(trial), 4))
        f.write("time\t" + "\t".join(f"hip_r_on_femur_r_in_ground_f{a}" for a in "xyz") + "\n")
        # The drive on the head is the load on the pelvis; the reaction on the femur is its opposite.
        f.writelines("\t".join(f"{v:.6f}" for v in [r[0], -r[1], -r[2], -r[3]]) + "\n" for r in trial)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=3, help="seed of the noise (default 3)")
    parser.add_argument("--lowpass", type=float, help="filter the angles below this frequency first, Hz")
    args = parser.parse_args()
    print("| noise | content above 12 Hz | linear wear | volume | cross-shear | warned |")
    print("|---|---|---|---|---|---|")
    clean = None
    for noise in ([0.0] if args.lowpass else []) + NOISE_DEG:
        with tempfile.TemporaryDirectory() as folder:
            write_trial(folder, noise, args.seed)
            extra = ["--lowpass-angles", str(args.lowpass)] if args.lowpass and clean else []
            run = subprocess.run([CLI, "simulate", "--json", "--quiet", "--motion", os.path.join(folder, "ik.mot"),
                                  "--forces", os.path.join(folder, "jr.sto"), *extra], capture_output=True,
                                 text=True, check=True)
        s = json.loads(run.stdout)
        figures = (s["linear_wear_mm_per_year"]["kang2008"], s["volumetric_wear_mm3_per_year"]["kang2008"],
                   s["cross_shear_ratio"])
        if clean is None and args.lowpass:
            clean = figures  # the noise-free motion unfiltered: the reference
            continue
        clean = clean or figures
        said = re.search(r"carry ([0-9.]+) deg RMS", run.stderr)
        changes = " | ".join(f"{100 * (f / c - 1):+.1f}%" for f, c in zip(figures, clean))
        print(f"| {noise} deg | {said.group(1) + ' deg' if said else 'below 0.02 deg'} | {changes} | "
              f"{'yes' if said else 'no'} |")


if __name__ == "__main__":
    main()
