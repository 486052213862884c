#!/usr/bin/env python3
"""Measures how one cycle's cost grows with the mesh resolution and the sample interval, and
plots it (docs/scaling.png), printing the fitted exponents. Needs a release build and
matplotlib (the acceptance venv has it):
    .venv/bin/python scripts/plot_scaling.py
"""
import json
import os
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLI = os.path.join(ROOT, "target", "release", "hipwear")


def run_time(rho, dt, repeats=3):
    """The fastest of `repeats` runs' run_time_s (the machine is shared and noisy)."""
    times = []
    for _ in range(repeats):
        out = subprocess.run([CLI, "simulate", "--json", "--quiet", "--set", f"mesh_resolution={rho}",
                              "--set", f"wear_sample_interval={dt}"], check=True, capture_output=True)
        times.append(json.loads(out.stdout)["run_time_s"])
    return min(times)


def main():
    rhos = [90, 180, 360, 720]
    dts = [1e-4, 2e-4, 3.5e-4, 7e-4]
    by_rho = [run_time(r, 1e-4) for r in rhos]
    by_dt = [run_time(360, d) for d in dts]
    rho_exp = np.polyfit(np.log(rhos), np.log(by_rho), 1)[0]
    dt_exp = np.polyfit(np.log(dts), np.log(by_dt), 1)[0]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.loglog(rhos, by_rho, "o-")
    a.set_xlabel("mesh resolution rho")
    a.set_ylabel("run time of one cycle [s]")
    a.set_title(f"dt_w = 1e-4 s: cost ~ rho^{rho_exp:.2f}")
    b.loglog(dts, by_dt, "o-")
    b.set_xlabel("wear sample interval dt_w [s]")
    b.set_title(f"rho = 360: cost ~ dt_w^{dt_exp:.2f}")
    for ax in (a, b):
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(ROOT, "docs", "scaling.png"), dpi=90)
    print("rho:", dict(zip(rhos, [round(t, 3) for t in by_rho])), f"exponent {rho_exp:.2f}")
    print("dt_w:", dict(zip(dts, [round(t, 3) for t in by_dt])), f"exponent {dt_exp:.2f}")


if __name__ == "__main__":
    main()
