#!/usr/bin/env python3
"""Times FMPy driving hipwear.fmu through the builtin walking cycle, against the CLI's
run_time_s for the same cycle (the performance issue's target: the simulate_fmu call at
1 ms communication steps at most 1.5 times the CLI). Imports and the FMU's extraction are
outside the timed call. Needs a release build, `bash fmu/build.sh` and the acceptance venv:
    .venv/bin/python scripts/bench_fmpy.py [--repeats N]
Prints the best and the median of N runs of each case.

Two more cases split FMPy's share from the FMU's: the same 1100 steps and the same reads
through FMPy's `FMU2Slave` without `simulate_fmu`'s recorder, once reading every output and
once only the instantaneous ones (no damage output, so no evaluation over the mesh).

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
from fmpy.fmi2 import FMU2Slave
from fmpy.simulation import _get_output_variables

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


#: The damage outputs (docs/interface.md): a read of any of them evaluates the damage over the mesh.
DAMAGE_OUTPUTS = {"wear_depth_max", "wear_volume", "annual_wear_depth", "annual_wear_volume", "annual_creep_depth",
                  "annual_total_penetration", "cross_shear_ratio", "pmo_angle", "wear_factor", "mean_pressure_max"}


def stepping_time(unzipped, description, damage):
    """1100 steps of 1 ms through FMPy's FMU2Slave, every Real and Boolean output read after
    each as simulate_fmu's recorder reads them (one call per type); without `damage`, the
    damage outputs left out. Returns the time of the steps and reads, s."""
    outputs = _get_output_variables(description)
    missing = DAMAGE_OUTPUTS - {v.name for v in outputs}
    if missing:
        raise SystemExit(f"the FMU has no output {sorted(missing)}")
    wanted = [v for v in outputs if damage or v.name not in DAMAGE_OUTPUTS]
    reals = [v.valueReference for v in wanted if v.type == "Real"]
    booleans = [v.valueReference for v in wanted if v.type == "Boolean"]
    source = next(v.valueReference for v in description.modelVariables if v.name == "input_source")
    slave = FMU2Slave(guid=description.guid, unzipDirectory=unzipped,
                      modelIdentifier=description.coSimulation.modelIdentifier, instanceName="bench")
    slave.instantiate()
    try:
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.setInteger([source], [2])
        slave.exitInitializationMode()
        start = time.perf_counter()
        for k in range(1100):
            slave.doStep(currentCommunicationPoint=k * 1e-3, communicationStepSize=1e-3)
            slave.getReal(reals)
            slave.getBoolean(booleans)
        elapsed = time.perf_counter() - start
        slave.terminate()
    finally:
        slave.freeInstance()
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
        "FMU2Slave, 1 ms steps, every output read": lambda: stepping_time(unzipped, description, True),
        "FMU2Slave, 1 ms steps, the instantaneous outputs read": lambda: stepping_time(unzipped, description, False),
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
