"""FMPy on the packaged FMU: validation, the builtin cycle, host inputs with and without
derivatives, several instances, reset, serialized states, errors as exceptions, logging."""
import logging
import os
import shutil
import subprocess
import sys
import threading

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from conftest import INPUTS, builtin_table, cli_summary, rel

EXAMPLES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples")
sys.path.insert(0, EXAMPLES)
from hipwear_fmu import collecting_callbacks  # noqa: E402

OUTPUTS = ["annual_wear_volume", "annual_wear_depth", "annual_creep_depth", "sliding_distance"]


def test_validate_fmu_finds_no_problem(fmu):
    assert validate_fmu(fmu) == []


def test_builtin_cycle_matches_the_cli_to_1e_9(fmu):
    result = simulate_fmu(fmu, stop_time=1.1, step_size=1e-3, output_interval=1e-3,
                          start_values={"input_source": 2}, output=OUTPUTS)
    cli = cli_summary()
    last = result[-1]
    assert rel(last["annual_wear_volume"] * 1e9, cli["volumetric_wear_mm3_per_year"]["kang2008"]) < 1e-9
    assert rel(last["annual_wear_depth"] * 1e3, cli["linear_wear_mm_per_year"]["kang2008"]) < 1e-9
    assert rel(last["annual_creep_depth"] * 1e3, cli["creep_mm"]) < 1e-9


def test_host_inputs_at_1_ms_agree_with_the_cli_within_1_percent(fmu):
    result = simulate_fmu(fmu, stop_time=1.1, step_size=1e-3, output_interval=1e-3,
                          input=builtin_table(fmu), start_values={"mesh_resolution": 180}, output=OUTPUTS)
    cli = cli_summary("mesh_resolution=180")
    last = result[-1]
    assert rel(last["annual_wear_volume"] * 1e9, cli["volumetric_wear_mm3_per_year"]["kang2008"]) < 0.01
    assert rel(last["annual_wear_depth"] * 1e3, cli["linear_wear_mm_per_year"]["kang2008"]) < 0.01
    assert rel(last["annual_creep_depth"] * 1e3, cli["creep_mm"]) < 0.01


# FMPy changes the process's working directory while it loads an FMU's library (into the
# unzip directory, and back to the directory it found), so two threads loading at once can
# leave the process in the other's unzip directory, which is deleted after its run: every
# later `os.getcwd()` fails, in forked workers too, and libcosim crashed loading an FMU there.
# Loads are therefore taken one at a time; the runs themselves are concurrent.
_LOADING = threading.Lock()


class Slave:
    """An FMU2Slave with value references by name."""

    def __init__(self, fmu, name="hip", **kwargs):
        self.md = read_model_description(fmu)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.dir = extract(fmu)
        with _LOADING:
            self.slave = FMU2Slave(guid=kwargs.pop("guid", self.md.guid), unzipDirectory=self.dir,
                                   modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.slave.instantiate(**kwargs)

    def real(self, *names):
        return self.slave.getReal([self.vr[n] for n in names])

    def free(self):
        self.slave.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def drive(slave, table, steps, derivatives, start=0, h=1e-3):
    """Steps `slave` through the rows of `table` from `start`, optionally with derivatives."""
    vrs = [slave.vr[n] for n in INPUTS]
    slopes = {n: np.gradient(table[n], table["time"]) for n in INPUTS}
    for k in range(start, start + steps):
        slave.slave.setReal(vrs, [float(table[n][k]) for n in INPUTS])
        if derivatives:
            slave.slave.setRealInputDerivatives(vrs, [1] * 6, [float(slopes[n][k]) for n in INPUTS])
        slave.slave.doStep(k * h, h)


def initialized(fmu, table, rho=180, **kwargs):
    s = Slave(fmu, **kwargs)
    s.slave.setupExperiment(startTime=0.0, stopTime=1.1)
    s.slave.setInteger([s.vr["mesh_resolution"]], [rho])
    s.slave.enterInitializationMode()
    s.slave.setReal([s.vr[n] for n in INPUTS], [float(table[n][0]) for n in INPUTS])
    s.slave.exitInitializationMode()
    return s


def test_input_derivatives_agree_with_the_cli_within_0_2_percent(fmu):
    table = builtin_table(fmu)
    s = initialized(fmu, table)
    drive(s, table, 1100, derivatives=True)
    wear, depth, creep, _ = s.real(*OUTPUTS)
    s.free()
    cli = cli_summary("mesh_resolution=180")
    assert rel(wear * 1e9, cli["volumetric_wear_mm3_per_year"]["kang2008"]) < 0.002
    assert rel(depth * 1e3, cli["linear_wear_mm_per_year"]["kang2008"]) < 0.002
    assert rel(creep * 1e3, cli["creep_mm"]) < 0.002


def test_forces_held_over_the_steps_are_named_as_the_swings_cause(fmu):
    # The builtin table set at 1 ms without derivatives (what FMPy's simulate_fmu does with an
    # `input`): the forces jump at every step and the head swings over about 9% of its path;
    # the FMU's warning names the held forces and their remedy. With the derivatives, no swing.
    table = builtin_table(fmu)
    found = {}
    for derivatives in (False, True):
        messages, warnings = [], []
        s = initialized(fmu, table, callbacks=collecting_callbacks(messages, warnings))
        drive(s, table, 1100, derivatives=derivatives)
        s.slave.terminate()
        s.free()
        found[derivatives] = [w for w in warnings if "swings across the contact normal" in w]
    [held] = found[False]
    assert "driven by the host's forces held over each communication step" in held, held
    assert "fmi2SetRealInputDerivatives" in held, held
    assert found[True] == [], found[True]


def test_two_instances_reset_and_serialized_state(fmu):
    table = builtin_table(fmu)
    a, b = initialized(fmu, table, rho=45, name="a"), initialized(fmu, table, rho=45, name="b")
    for k in range(0, 400, 100):  # interleaved
        drive(a, table, 100, False, start=k)
        drive(b, table, 100, False, start=k)
    assert a.real(*OUTPUTS) == b.real(*OUTPUTS)
    state = a.slave.serializeFMUstate(a.slave.getFMUstate())
    drive(a, table, 300, False, start=400)
    straight = a.real(*OUTPUTS)

    fresh = Slave(fmu, name="fresh")
    fresh.slave.setFMUstate(fresh.slave.deSerializeFMUstate(state))
    drive(fresh, table, 300, False, start=400)
    assert fresh.real(*OUTPUTS) == straight

    b.slave.reset()
    b.slave.setupExperiment(startTime=0.0, stopTime=1.1)
    b.slave.setInteger([b.vr["mesh_resolution"]], [45])
    b.slave.enterInitializationMode()
    b.slave.setReal([b.vr[n] for n in INPUTS], [float(table[n][0]) for n in INPUTS])
    b.slave.exitInitializationMode()
    drive(b, table, 700, False)
    assert b.real(*OUTPUTS) == straight
    for s in (a, b, fresh):
        s.free()


def test_nan_inputs_and_a_wrong_guid_raise(fmu):
    table = builtin_table(fmu)
    s = initialized(fmu, table, rho=16)
    with pytest.raises(Exception, match="(?i)status|error|3"):
        s.slave.setReal([s.vr["hip_force_y"]], [float("nan")])
    s.free()
    with pytest.raises(Exception):
        Slave(fmu, guid="{00000000-0000-0000-0000-000000000000}")


def test_log_messages_reach_pythons_logger(fmu, caplog):
    log = logging.getLogger("hipwear.fmu")

    def logger(_env, instance, status, category, message):
        log.warning("%s [%s] %s", instance.decode(), category.decode(), message.decode())

    with caplog.at_level(logging.INFO, logger="hipwear.fmu"):
        # Centred start (an impact: logEvents), and a results folder that cannot be written
        # (fmi2Terminate fails: logStatusError, and FMPy raises).
        with pytest.raises(Exception, match="fmi2Terminate"):
            simulate_fmu(fmu, stop_time=0.01, step_size=1e-3, start_values={"mesh_resolution": 16,
                         "initial_state": 2, "results_dir": "/proc/not-writable"},
                         input=builtin_table(fmu)[:20], debug_logging=True, logger=logger)
    text = "\n".join(r.getMessage() for r in caplog.records)
    assert "[logEvents]" in text and "impact" in text, text
    assert "[logStatusError]" in text and "could not write the results" in text, text
    # FMPy's logger proxy still points at `logger`'s freed wrapper: give it a logger that
    # lives as long as the process before later tests log through FMPy's default callbacks.
    collecting_callbacks([], [])


FMPY_LOGGER_SCRIPT = """
import sys
sys.path[:0] = [{examples!r}, {acceptance!r}]
from conftest import builtin_table
from fmpy import simulate_fmu
from hipwear_fmu import Session
fmu = {fmu!r}
table = builtin_table(fmu)
def run_with_its_own_logger():
    simulate_fmu(fmu, stop_time=0.02, step_size=1e-3, input=table[:30], start_values={{"mesh_resolution": 16}},
                 logger=lambda *args: None)
run_with_its_own_logger()
Session(fmu).run({{"mesh_resolution": 16, "input_source": "builtin_walking"}}, 0.0, 0.01, 1e-3, record=False)
# The builtin table held over 1 ms steps: the FMU warns of the head's swing at fmi2Terminate.
simulate_fmu(fmu, stop_time=1.1, step_size=1e-3, input=table, start_values={{"mesh_resolution": 16}})
import hipwear_fmu
print("survived", *hipwear_fmu._PROCESS_LOGGER.warnings)
"""


def test_fmpys_default_logger_survives_a_run_with_its_own_logger(fmu, tmp_path):
    # FMPy keeps one Python logger per process for its proxy; `simulate_fmu(logger=...)` leaves
    # it pointing at a freed function, and the next instance that logs through FMPy's default
    # callbacks would crash the process. A `Session` run registers a logger that lives as long
    # as the process (docs/coupling.md, "FMPy's logger").
    script = FMPY_LOGGER_SCRIPT.format(examples=EXAMPLES, acceptance=os.path.dirname(__file__), fmu=fmu)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and "survived" in out.stdout, (out.returncode, out.stderr[-2000:])
    assert "swings across the contact normal" in out.stdout, "the last run logged through the proxy"


def _one_run(fmu, rho=16):
    """0.3 s of the builtin cycle at 1 ms steps, every output read after each step (as
    `simulate_fmu` with a 1 ms output interval), by FMPy's FMU2Slave so that the library loads
    can be serialized (see `_LOADING`); the last values read."""
    s = Slave(fmu)
    s.slave.setupExperiment(startTime=0.0, stopTime=0.3)
    s.slave.setInteger([s.vr["input_source"], s.vr["mesh_resolution"]], [2, rho])
    s.slave.enterInitializationMode()
    s.slave.exitInitializationMode()
    for k in range(300):
        s.slave.doStep(k * 1e-3, 1e-3)
        last = s.real(*OUTPUTS)
    s.slave.terminate()
    s.free()
    return list(last)


def test_threads_and_processes_give_bit_identical_results(fmu):
    from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

    sequential = [_one_run(fmu, 16 + 2 * k) for k in range(4)]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threads = list(pool.map(lambda k: _one_run(fmu, 16 + 2 * k), range(4)))
    with ProcessPoolExecutor(max_workers=2) as pool:
        processes = list(pool.map(_one_run, [fmu] * 4, [16 + 2 * k for k in range(4)]))
    assert all(run[0] > 0 for run in sequential) and len({tuple(run) for run in sequential}) == 4
    assert threads == sequential
    assert processes == sequential
