#!/usr/bin/env python3
"""Times FMPy driving hipwear.fmu through the builtin walking cycle at 1 ms communication
steps, against the CLI's run_time_s for the same cycle (the performance issue's target: the
simulate_fmu call at most 1.5 times the CLI). Imports and the FMU's extraction are outside
the timed call. Needs a release build, `bash fmu/build.sh` and the acceptance venv:
    .venv/bin/python scripts/bench_fmpy.py [--repeats N]
Prints the best and the median of N runs of each case.
"""
import argparse
import json
import os
import statistics
import subprocess
import time

from fmpy import extract, read_model_description, simulate_fmu

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLI = os.path.join(ROOT, "target", "release", "hipwear")
FMU = os.path.join(ROOT, "target", "fmu", "hipwear.fmu")


def cli_run_time():
    out = subprocess.run([CLI, "simulate", "--json", "--quiet"], check=True, capture_output=True)
    return json.loads(out.stdout)["run_time_s"]


def fmpy_time(unzipped, description, output_interval, outputs):
    start = time.perf_counter()
    simulate_fmu(unzipped, model_description=description, stop_time=1.1, step_size=1e-3,
                 output_interval=output_interval, output=outputs, start_values={"input_source": 2})
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    unzipped = extract(FMU)
    description = read_model_description(unzipped)
    every = [v.name for v in description.modelVariables if v.causality == "output"]
    cases = {
        "CLI run_time_s": cli_run_time,
        "FMPy, every output each 2 ms (FMPy's default)": lambda: fmpy_time(unzipped, description, 2e-3, every),
        "FMPy, every output each 1 ms": lambda: fmpy_time(unzipped, description, 1e-3, every),
        "FMPy, contact_force only, each 1 ms": lambda: fmpy_time(unzipped, description, 1e-3, ["contact_force"]),
    }
    times = {name: [] for name in cases}
    for _ in range(args.repeats):
        # Alternate the cases, so that the machine's slow spells fall on all of them.
        for name, case in cases.items():
            times[name].append(case())
    cli = statistics.median(times["CLI run_time_s"])
    for name, t in times.items():
        median = statistics.median(t)
        print(f"{name}: best {min(t):.3f} s, median {median:.3f} s ({median / cli:.2f}x the CLI's median)")


if __name__ == "__main__":
    main()
