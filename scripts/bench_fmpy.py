#!/usr/bin/env python3
"""Times FMPy driving hipwear.fmu through the builtin walking cycle, against the CLI's
run_time_s for the same cycle (the performance issue's target: the simulate_fmu call at
1 ms communication steps at most 1.5 times the CLI). Imports and the FMU's extraction are
outside the timed call. Needs a release build, `bash fmu/build.sh` and the acceptance venv:
    .venv/bin/python scripts/bench_fmpy.py [--repeats N]
Prints the best and the median of N runs of each case.

In co-simulation FMPy steps at its output interval and records the outputs after every step
(its step_size argument is for model exchange only): 1 ms steps are output_interval=1e-3.
Without an output interval it takes the DefaultExperiment's 1 ms, doubled while the run
would have more than 1000 points: 2 ms for the 1.1 s cycle.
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
    steps = [0]

    def count(time, recorder):
        steps[0] += 1
        return True

    start = time.perf_counter()
    simulate_fmu(unzipped, model_description=description, stop_time=1.1,
                 output_interval=output_interval, output=outputs, start_values={"input_source": 2},
                 step_finished=count)
    elapsed = time.perf_counter() - start
    expected = round(1.1 / (output_interval or 2e-3))
    if steps[0] != expected:
        raise SystemExit(f"FMPy took {steps[0]} steps where {expected} were meant")
    return elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    unzipped = extract(FMU)
    description = read_model_description(unzipped)
    cases = {
        "CLI run_time_s": cli_run_time,
        "FMPy, 1 ms steps, every output recorded": lambda: fmpy_time(unzipped, description, 1e-3, None),
        "FMPy, 1 ms steps, contact_force recorded": lambda: fmpy_time(unzipped, description, 1e-3, ["contact_force"]),
        "FMPy, its default interval (2 ms steps), every output recorded": lambda: fmpy_time(unzipped, description, None, None),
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
