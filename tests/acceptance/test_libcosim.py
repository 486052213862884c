"""libcosim (the Open Simulation Platform's co-simulation library) runs the packaged FMU.

libcosim 0.0.6 skips FMI 2.0 Enumeration variables (it warns "Enumeration variable type not
supported" and refuses their value references), so `input_source` cannot be switched to
`builtin_walking` from it. The builtin cycle is therefore sent as host inputs, at every 1 ms
step through libcosim's override manipulator, and compared with FMPy sending the same table.
"""
import numpy as np
from fmpy import simulate_fmu
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

from conftest import INPUTS, builtin_table, cli_summary, rel

OUTPUTS = ["annual_wear_volume", "annual_wear_depth", "annual_creep_depth", "sliding_distance", "contact_force"]


def test_libcosim_runs_one_cycle_like_fmpy(fmu):
    table = builtin_table(fmu)
    execution = CosimExecution.from_step_size(step_size=1_000_000)  # 1 ms in ns
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=fmu, instance_name="hip"))
    variables = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    assert execution.integer_initial_value(index, variables["mesh_resolution"], 90)
    inputs = [variables[n] for n in INPUTS]
    for vr, name in zip(inputs, INPUTS):
        assert execution.real_initial_value(index, vr, float(table[name][0]))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    manipulator = CosimManipulator.create_override()
    execution.add_manipulator(manipulator)
    for k in range(1100):
        manipulator.slave_real_values(index, inputs, [float(table[n][k]) for n in INPUTS])
        assert execution.step(1), f"step {k}"
    cosim = observer.last_real_values(index, [variables[n] for n in OUTPUTS])

    result = simulate_fmu(fmu, stop_time=1.1, step_size=1e-3, output_interval=1e-3, input=table,
                          start_values={"mesh_resolution": 90}, output=OUTPUTS)
    fmpy = result[np.argmin(abs(result["time"] - 1.1))]
    for name, value in zip(OUTPUTS, cosim):
        assert rel(value, fmpy[name]) < 1e-6, (name, value, fmpy[name])
    # And both are the CLI's figure within the 1% of held inputs.
    cli = cli_summary("mesh_resolution=90")
    assert rel(cosim[0] * 1e9, cli["volumetric_wear_mm3_per_year"]["kang2008"]) < 0.01
