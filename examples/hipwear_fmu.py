"""Helpers the Python examples share: driving hipwear.fmu step by step through FMPy, setting
its parameters by name (Enumerations by item name), and reading the CSV gait format of
`hipwear cycle builtin_walking` (docs/studies.md).

    from hipwear_fmu import Session, read_gait_csv
    with Session(fmu_bytes) as fmu:
        times, outputs = fmu.run({"mesh_resolution": 180, "input_source": "builtin_walking"},
                                 start=0.0, stop=1.1, step=1e-3)
"""
import csv
import hashlib
import io
import os
import shutil
import tempfile
import zipfile

import numpy as np

INPUTS = ["hip_force_x", "hip_force_y", "hip_force_z", "hip_flexion", "hip_adduction", "hip_rotation"]
#: Outputs read after every step (Real) and at the end (Boolean).
REAL_OUTPUTS = ["contact_force", "wear_volume", "annual_wear_depth", "annual_wear_volume", "annual_creep_depth",
                "annual_total_penetration", "mean_pressure_max", "cross_shear_ratio", "wear_factor"]


class InputError(Exception):
    """A problem with the user's files, arguments or parameters, stated in one sentence."""


def parse_value(text):
    """A parameter value: a number where the text reads as one, else the text (an item name)."""
    try:
        return float(text)
    except ValueError:
        return text


def parse_settings(items, where):
    """`NAME=VALUE` items as {name: value}; `where` names the option in the error."""
    values = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise InputError(f"{where}: `{item}` must have the form NAME=VALUE")
        values[name.strip()] = parse_value(value.strip())
    return values


def extracted(fmu_bytes):
    """The FMU unpacked once per machine into the temporary folder (keyed by its hash), so
    that workers on other machines can be sent the bytes; returns the folder."""
    digest = hashlib.sha256(fmu_bytes).hexdigest()[:16]
    folder = os.path.join(tempfile.gettempdir(), f"hipwear-fmu-{digest}")
    if not os.path.isdir(folder):
        staging = tempfile.mkdtemp(prefix=f"hipwear-fmu-{digest}-")
        with zipfile.ZipFile(io.BytesIO(fmu_bytes)) as z:
            z.extractall(staging)
        try:
            os.rename(staging, folder)
        except OSError:  # another process got there first
            shutil.rmtree(staging, ignore_errors=True)
    return folder


class _ProcessLogger:
    """The one Python logger of a process (see `collecting_callbacks`), never freed, and where
    it puts the FMU's messages: the lists of the latest run. Pickled (this module travels to
    Dask workers by value) as an empty holder, so each process makes its own."""

    def __init__(self):
        self.function = None
        self.messages, self.warnings = [], None

    def __reduce__(self):
        return _ProcessLogger, ()


_PROCESS_LOGGER = _ProcessLogger()


def collecting_callbacks(messages, warnings=None):
    """FMI 2.0 callbacks whose logger appends the FMU's discard, error and fatal messages to
    `messages`, and its warnings to `warnings` (the caller keeps the returned structure alive
    while the instance lives).

    FMPy's logger proxy (`addLoggerProxy`, which formats the FMU's variadic message) keeps one
    Python logger for the whole process, the last one registered, also for the instances FMPy
    creates with its default callbacks. The logger registered here is therefore one function
    that lives as long as the process, writing into the lists of the latest call: a logger
    freed after its run would crash the next instance that logs (docs/coupling.md, "FMPy's
    logger")."""
    from fmpy import calloc, free
    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                           fmi2CallbackLoggerTYPE)
    from fmpy.logging import addLoggerProxy
    from ctypes import byref

    sink = _PROCESS_LOGGER
    if sink.function is None:
        def logger(component, instance, status, category, message):
            text = message.decode("utf-8", "replace")
            if status >= 2:  # fmi2Discard (a validity limit), fmi2Error, fmi2Fatal
                sink.messages.append(text)
            elif status == 1 and sink.warnings is not None:  # fmi2Warning
                sink.warnings.append(text)

        sink.function = fmi2CallbackLoggerTYPE(logger)
    sink.messages, sink.warnings = messages, warnings
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = sink.function
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))
    return callbacks


class Session:
    """One FMU instance at a time from an unpacked FMU (bytes or a path to the .fmu); the
    FMU's error messages become the sentence of an InputError."""

    def __init__(self, fmu):
        from fmpy import read_model_description

        if isinstance(fmu, (str, os.PathLike)):
            if not os.path.isfile(fmu):
                raise InputError(f"{fmu}: no such FMU (build it with `bash fmu/build.sh`)")
            with open(fmu, "rb") as f:
                fmu = f.read()
        self.directory = extracted(fmu)
        self.md = read_model_description(os.path.join(self.directory, "modelDescription.xml"))
        self.variables = {v.name: v for v in self.md.modelVariables}

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def set_value(self, slave, name, value):
        """Sets a variable by its FMI type; Enumerations take their item names too."""
        variable = self.variables.get(name)
        if variable is None:
            raise InputError(f"the FMU has no variable `{name}`")
        ref = [variable.valueReference]
        if variable.type == "Real":
            slave.setReal(ref, [float(value)])
        elif variable.type in ("Integer", "Enumeration"):
            if isinstance(value, str):
                items = {item.name: int(item.value) for item in variable.declaredType.items}
                if value not in items:
                    raise InputError(f"{name} takes one of {', '.join(items)}, not `{value}`")
                value = items[value]
            slave.setInteger(ref, [int(value)])
        elif variable.type == "Boolean":
            slave.setBoolean(ref, [bool(value)])
        else:
            slave.setString(ref, [str(value)])

    def run(self, parameters, start, stop, step=1e-3, grid_signals=None, record=True, grid_slopes=None, hold=False):
        """Runs one instance from `start` to `stop` s in steps of about `step` s with
        `parameters` (name -> value). `grid_signals` = (grid, signals[6][n]) gives the host's
        inputs (N, rad) on the communication grid; every step sets them at its start with their
        time derivatives (`fmi2SetRealInputDerivatives`): `grid_slopes`, either [6][n-1] first
        derivatives (N/s, rad/s) or [k][6][n-1] derivatives of orders 1 to k (k <= 3, as
        `on_grid_from_splines` gives them), where given, else the chords over the step; with
        `hold` no derivatives (the FMU holds each input over the step).
        Without it the grid is uniform and no inputs are set (the builtin cycle). Returns
        (grid, {output: values at the grid points}, {"edge_loading": bool, "warnings": [the FMU's
        warning sentences]}); with `record` false only the last point is read (reading a wear output evaluates the whole mesh),
        and the values are (start, end) pairs."""
        from fmpy.fmi1 import FMICallException
        from fmpy.fmi2 import FMU2Slave

        if grid_signals is None:
            steps = max(int(round((stop - start) / step)), 1)
            grid, signals = start + (stop - start) * np.arange(steps + 1) / steps, None
        else:
            grid, signals = grid_signals
        if grid_slopes is not None:
            slopes = np.asarray(grid_slopes, dtype=float)
        else:
            slopes = None if signals is None else np.diff(signals, axis=1) / np.diff(grid)
        if slopes is not None and slopes.ndim == 2:
            slopes = slopes[np.newaxis]  # first derivatives only
        slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.directory,
                          modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName="hip")
        messages, warnings = [], []
        callbacks = collecting_callbacks(messages, warnings)
        slave.instantiate(callbacks=callbacks)
        try:
            slave.setupExperiment(startTime=float(grid[0]))
            slave.enterInitializationMode()
            for name, value in parameters.items():
                self.set_value(slave, name, value)
            input_refs = [self.variables[n].valueReference for n in INPUTS]
            if signals is not None:
                slave.setReal(input_refs, list(signals[:, 0]))
            slave.exitInitializationMode()
            refs = [self.variables[n].valueReference for n in REAL_OUTPUTS]
            history = np.zeros((len(grid) if record else 2, len(refs)))
            history[0] = slave.getReal(refs)
            for k in range(len(grid) - 1):
                if signals is not None:
                    slave.setReal(input_refs, list(signals[:, k]))
                    if not hold:
                        orders = len(slopes)
                        slave.setRealInputDerivatives(input_refs * orders,
                                                      [o + 1 for o in range(orders) for _ in INPUTS],
                                                      list(slopes[:, :, k].ravel()))
                slave.doStep(currentCommunicationPoint=float(grid[k]),
                             communicationStepSize=float(grid[k + 1] - grid[k]))
                if record:
                    history[k + 1] = slave.getReal(refs)
            if not record:
                history[1] = slave.getReal(refs)
            flags = {"edge_loading": bool(slave.getBoolean([self.variables["edge_loading"].valueReference])[0])}
            slave.terminate()
            flags["warnings"] = warnings
        except FMICallException as e:
            raise InputError(messages[-1] if messages else f"the FMU refused the run: {e}") from None
        finally:
            slave.freeInstance()
        return grid, {n: history[:, i] for i, n in enumerate(REAL_OUTPUTS)}, flags


#: Units of the CSV gait format, to SI (forces in %BW need the body weight).
TIME_UNITS = {"s": 1.0, "ms": 1e-3}
FORCE_UNITS = {"N": 1.0, "kN": 1e3}
ANGLE_UNITS = {"deg": np.pi / 180, "rad": 1.0}


def gait_csv_text(path):
    """The text of a CSV gait file; a missing file is an InputError naming it."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file")
    with open(path, newline="") as f:
        return f.read()


def read_gait_csv(path, body_mass=None):
    """A CSV gait file as [`parse_gait_csv`] reads it; errors name the file."""
    return parse_gait_csv(gait_csv_text(path), path, body_mass)


def gait_csv_rows(text, path):
    """A CSV gait's rows without its `#` comments, and its header as {column name: (index,
    unit)}; `path` names it in errors. A leading byte-order mark (a spreadsheet's "CSV UTF-8")
    is dropped."""
    text = text.removeprefix("\ufeff")
    lines = (line for line in text.splitlines() if not line.lstrip().startswith("#"))
    # A comma at the end of a line (as spreadsheets and MATLAB's writers leave it) ends the last
    # cell rather than opening an empty one, as the CLI reads it.
    rows = [r[:-1] if len(r) > 1 and not r[-1].strip() else r for r in csv.reader(lines) if r]
    if len(rows) < 3:
        raise InputError(f"{path}: needs a header and at least two rows")
    if len(rows[0]) == 1:
        separator = next((name for c, name in ((";", "`;`"), ("\t", "tabs")) if c in rows[0][0]), None)
        if separator:
            raise InputError(f"{path}: the columns are separated by {separator}, not by commas: save the table "
                             "as comma-separated values with a point as the decimal mark")
    header = {}
    for k, cell in enumerate(rows[0]):
        name, _, unit = cell.strip().partition("[")
        header[name.strip()] = (k, unit.rstrip("]").strip())
    if all(not unit for _, unit in header.values()) and len(rows[1]) == len(rows[0]) and \
            all(cell.strip() and not _is_number(cell) for cell in rows[1]):
        # A header of bare names over a row of units (as motion-capture exports write them), as
        # the CLI reads it.
        header = {name: (k, rows[1][k].strip().strip("[]").strip()) for name, (k, _) in header.items()}
        rows = [rows[0]] + rows[2:]
        if len(rows) < 3:
            raise InputError(f"{path}: needs a header and at least two rows")
    return rows, header


def _is_number(cell):
    """Whether a CSV cell reads as a number."""
    try:
        float(cell)
        return True
    except ValueError:
        return False


def column_named(header, name):
    """The header's name for the column `name`: itself, else the one name that differs from it
    in case alone (`Time`), as the CLI finds it; None where there is neither."""
    if name in header:
        return name
    alike = [n for n in header if n.lower() == name.lower()]
    return alike[0] if len(alike) == 1 else None


def gait_csv_in_body_weight(text, path):
    """Whether a CSV gait gives a force in %BW, which a body mass scales."""
    _, header = gait_csv_rows(text, path)
    return any(header[found][1] == "%BW" for found in (column_named(header, n) for n in INPUTS[:3]) if found)


def parse_gait_csv(text, path, body_mass=None):
    """A CSV gait (docs/studies.md: `time[s]`, `hip_force_x[N]`... in any order, `#` comments)
    as (times in s, signals[6][n] in N and rad); `path` names it in errors. Forces in %BW need
    `body_mass` (kg)."""
    rows, header = gait_csv_rows(text, path)
    try:
        data = np.array([[float(x) for x in r] for r in rows[1:]], dtype=float)
    except ValueError:
        raise InputError(f"{path}: a cell is not a number") from None
    if data.shape[1] != len(rows[0]) or not np.all(np.isfinite(data)):
        raise InputError(f"{path}: every row needs {len(rows[0])} finite numbers")

    def scaled(name, units):
        found = column_named(header, name)
        if found is None:
            raise InputError(f"{path}: no column `{name}`")
        name = found
        k, unit = header[name]
        if unit == "%BW" and units is FORCE_UNITS:
            if body_mass is None:
                raise InputError(f"{path}: `{name}` is in %BW, which needs a body mass")
            return data[:, k] * 0.01 * body_mass * 9.81
        if not unit:
            raise InputError(f"{path}: `{name}` has no unit: name it with its unit in brackets, e.g. "
                             f"`{name}[{next(iter(units))}]` ({', '.join(units)}), or give a row of units under "
                             "the header")
        if unit not in units:
            raise InputError(f"{path}: `{name}` has the unit `{unit}`, not one of {', '.join(units)}")
        return data[:, k] * units[unit]

    times = scaled("time", TIME_UNITS)
    if np.any(np.diff(times) <= 0):
        raise InputError(f"{path}: the times must increase")
    signals = np.vstack([scaled(n, FORCE_UNITS) for n in INPUTS[:3]] + [scaled(n, ANGLE_UNITS) for n in INPUTS[3:]])
    return times, signals


class NotAKnotSpline:
    """The CLI's not-a-knot cubic spline through (t, y) (src/gait/spline.rs, the same
    equations): `value(t)` and `derivative(t)` at arrays of times, so that a host rebuilds its
    signals as `hipwear simulate` does (docs/coupling.md, "How a host should feed the FMU")."""

    def __init__(self, t, y):
        t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
        n = len(t)
        if n < 2 or len(y) != n:
            raise InputError("a spline needs two points or more")
        h = np.diff(t)
        s = np.diff(y) / h
        if n == 2:
            m = np.array([s[0], s[0]])
        elif n == 3:
            a = (s[1] - s[0]) / (t[2] - t[0])
            m = np.array([s[0] - a * h[0], s[0] + a * h[0], s[1] + a * h[1]])
        else:
            m = self._derivatives(h, s)
        self.t = t
        self.a = y[:-1]
        self.b = m[:-1]
        self.c = (3.0 * s - 2.0 * m[:-1] - m[1:]) / h
        self.d = (m[:-1] + m[1:] - 2.0 * s) / (h * h)

    @staticmethod
    def _derivatives(h, s):
        n = len(h) + 1
        lower, diag, upper, rhs = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
        diag[0], upper[0] = h[1], h[0] + h[1]
        rhs[0] = ((h[0] + 2.0 * (h[0] + h[1])) * h[1] * s[0] + h[0] * h[0] * s[1]) / (h[0] + h[1])
        lower[1:n - 1] = h[1:]
        diag[1:n - 1] = 2.0 * (h[:-1] + h[1:])
        upper[1:n - 1] = h[:-1]
        rhs[1:n - 1] = 3.0 * (h[1:] * s[:-1] + h[:-1] * s[1:])
        a, b = h[n - 2], h[n - 3]
        lower[n - 1], diag[n - 1] = a + b, b
        rhs[n - 1] = ((a + 2.0 * (a + b)) * b * s[n - 2] + a * a * s[n - 3]) / (a + b)
        for i in range(1, n):  # Thomas' algorithm, as the CLI's
            w = lower[i] / diag[i - 1]
            diag[i] -= w * upper[i - 1]
            rhs[i] -= w * rhs[i - 1]
        m = np.zeros(n)
        m[n - 1] = rhs[n - 1] / diag[n - 1]
        for i in range(n - 2, -1, -1):
            m[i] = (rhs[i] - upper[i] * m[i + 1]) / diag[i]
        return m

    def _segment(self, t):
        t = np.asarray(t, dtype=float)
        i = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.a) - 1)
        return i, t - self.t[i]

    def value(self, t):
        i, x = self._segment(t)
        return self.a[i] + x * (self.b[i] + x * (self.c[i] + x * self.d[i]))

    def derivative(self, t):
        i, x = self._segment(t)
        return self.b[i] + x * (2.0 * self.c[i] + 3.0 * x * self.d[i])


def heel_strikes(times, load):
    """The heel strikes in a load magnitude `load` (N) at `times` (s), as the CLI finds them
    (src/gait/strides.rs): upward crossings of 40% of the way from the 5th to the 95th
    percentile, re-armed below 20%, at least 0.35 s apart."""
    load = np.asarray(load, dtype=float)
    if len(load) < 3:
        return []
    swing, stance = np.quantile(load, 0.05, method="nearest"), np.quantile(load, 0.95, method="nearest")
    if not stance - swing > 1e-9 * max(abs(stance), 1.0):
        return []
    strike, rearm = swing + 0.4 * (stance - swing), swing + 0.2 * (stance - swing)
    strikes, armed = [], False
    for k in range(1, len(load)):
        armed = armed or load[k] < rearm
        if armed and load[k - 1] < strike <= load[k]:
            t = times[k - 1] + (strike - load[k - 1]) / (load[k] - load[k - 1]) * (times[k] - times[k - 1])
            if not strikes or t - strikes[-1] >= 0.35:
                strikes.append(t)
            armed = False
    return strikes


def on_grid(times, signals, step):
    """The six signals (N, rad) rebuilt as the CLI does, on a uniform communication grid of
    about `step` s over their span: not-a-knot splines of the samples, with the input
    derivatives that make the FMU follow them (see `on_grid_from_splines` and
    docs/coupling.md, "How a host should feed the FMU"). Returns (grid, values[6][n],
    derivatives[3][6][n-1])."""
    return trial_on_grid([NotAKnotSpline(times, s) for s in signals], times[0], times[-1], step)


def on_grid_from_splines(splines, grid):
    """The six inputs' splines (forces, then angles) at the communication points `grid`, with
    the input derivatives of orders 1 to 3 of the cubic Hermite piece over each step: the one
    cubic with the splines' values and slopes at both ends of the step, so that the FMU's inputs
    are continuous in value and slope at every communication point, as the CLI's splines are
    (a first-order hold has a corner there, which excites the head's swing in the cup:
    docs/coupling.md). Returns (values[6][n], derivatives[3][6][n-1])."""
    values = np.vstack([sp.value(grid) for sp in splines])
    slopes = np.vstack([sp.derivative(grid) for sp in splines])
    h = np.diff(grid)
    chords = np.diff(values, axis=1) / h
    d0, d1 = slopes[:, :-1], slopes[:, 1:]
    second = 2.0 * (3.0 * chords - 2.0 * d0 - d1) / h
    third = 6.0 * (d0 + d1 - 2.0 * chords) / h**2
    return values, np.stack([d0, second, third])

def whole_strides(splines, shared, window):
    """The whole strides of a trial, as `hipwear simulate` runs them: the heel strikes of the
    load magnitude of the force splines (the first three of `splines`) over the files' shared
    time `shared` (t0, t1), at 1 ms, and the strides between those inside `window` (t0, t1).
    Returns (start, stop, strikes, note): the heel strikes that bound the whole strides (s),
    or [] for a span without two heel strikes, which is one cycle over the whole window (note
    None); otherwise the note names the partial strides left out, if any. The run has
    `max(len(strikes) - 1, 1)` strides."""
    fine = np.arange(shared[0], shared[1], 1e-3)
    load = np.linalg.norm(np.vstack([sp.value(fine) for sp in splines[:3]]), axis=0)
    start, stop = window
    strikes = [s for s in heel_strikes(fine, load) if start - 1e-9 <= s <= stop + 1e-9]
    if len(strikes) < 2:
        return start, stop, [], None
    note = None
    if strikes[0] - start > 1e-3 or stop - strikes[-1] > 1e-3:
        note = (f"{len(strikes) - 1} whole stride(s) from {strikes[0]:.3f} to {strikes[-1]:.3f} s are run; "
                f"the partial strides at the ends are left out")
    return strikes[0], strikes[-1], strikes, note


def trial_on_grid(splines, start, stop, step):
    """A trial's six splines (forces, then angles) on a uniform communication grid of about
    `step` s from `start` to `stop`, with the input derivatives of `on_grid_from_splines`.
    Returns (grid, values[6][n], derivatives[3][6][n-1])."""
    steps = max(int(round((stop - start) / step)), 1)
    grid = start + (stop - start) * np.arange(steps + 1) / steps
    return (grid, *on_grid_from_splines(splines, grid))


def add_trial_options(parser, of=""):
    """The options that say how to read a recorded OpenSim trial (`fmu_inputs` of
    examples/opensim_to_hipwear.py); `of` ends their help texts' subject (" of the trials").
    Left out, side, columns, frame and body are what the force columns' names say, as
    `hipwear simulate` reads them."""
    parser.add_argument("--side", choices=["right", "left"],
                        help=f"hip{of} (default: what the force columns' names say, else right)")
    parser.add_argument("--force-columns",
                        help=f"X,Y,Z force columns{of} (default: the file's one hip joint reaction, "
                             "JOINT_on_BODY_in_FRAME_fx,_fy,_fz)")
    parser.add_argument("--force-frame", choices=["ground", "pelvis", "femur"],
                        help=f"frame of the force columns{of} (default: what their names say, else femur)")
    parser.add_argument("--force-on", choices=["femur", "pelvis"],
                        help=f"body the force{of} acts on (default: what the names say, else femur: the joint "
                             "reaction on the femur)")
    parser.add_argument("--lowpass-forces", type=float, metavar="HZ",
                        help=f"filter the forces{of} below HZ first, as the CLI's --lowpass-forces (zero-lag "
                             "fourth-order Butterworth; e.g. 30 for forces recorded with noise above about 200 Hz)")
    parser.add_argument("--lowpass-angles", type=float, metavar="HZ",
                        help=f"filter the hip angles{of} below HZ first, as the CLI's --lowpass-angles (the same "
                             "filter; e.g. 6: noise on the angles adds sliding and cross-shear)")


def trial_options(args):
    """The trial options of `add_trial_options` as (side, force columns, frame, on, forces'
    low-pass cutoff, angles' low-pass cutoff in Hz); each None where not given."""
    columns = None
    if args.force_columns:
        columns = [c.strip() for c in args.force_columns.split(",")]
        if len(columns) != 3:
            raise InputError(f"--force-columns needs three names X,Y,Z, not `{args.force_columns}`")
    return args.side, columns, args.force_frame, args.force_on, args.lowpass_forces, args.lowpass_angles


#: Largest spread of the sample intervals around their mean that counts as evenly spaced, 1
#: (src/gait/lowpass.rs, `EVEN_SPACING`).
EVEN_SPACING = 0.01

#: The hip angles' content above this frequency is noise, Hz: walking has almost none there
#: (src/gait/trial.rs, `ANGLE_NOISE_CUTOFF`).
ANGLE_NOISE_CUTOFF = 12.0

#: Content of the hip angles above `ANGLE_NOISE_CUTOFF` that is warned of, deg RMS
#: (src/gait/trial.rs, `ANGLE_NOISE_WARNING`; docs/studies.md, "Noise in the motion").
ANGLE_NOISE_WARNING_DEG = 0.02


def even_interval(times):
    """The mean sample interval of `times` (s) if they are evenly spaced, else None."""
    intervals = np.diff(np.asarray(times, dtype=float))
    mean = (times[-1] - times[0]) / (len(times) - 1)
    even = abs(intervals.max() - mean) <= EVEN_SPACING * mean and abs(mean - intervals.min()) <= EVEN_SPACING * mean
    return mean if even else None


def zero_lag_lowpass(times, values, cutoff, where, option="--lowpass-forces", samples="force"):
    """`values` (evenly spaced at `times`, s) low-pass filtered at `cutoff` Hz without lag: the
    CLI's `--lowpass-forces` and `--lowpass-angles` (src/gait/lowpass.rs, the same formulas). `where`
    names the file, `option` the option and `samples` what was sampled, in errors."""
    times, values = np.asarray(times, dtype=float), np.asarray(values, dtype=float)
    interval = even_interval(times)
    if interval is None:
        intervals = np.diff(times)
        raise InputError(f"{where}: {option} needs evenly spaced {samples} samples; their intervals run from "
                         f"{intervals.min():g} to {intervals.max():g} s")
    rate = 1.0 / interval
    if not 0.0 < cutoff < 0.5 * rate:
        raise InputError(f"{where}: {option} {cutoff:g} Hz must lie between 0 and half the {samples} samples' "
                         f"rate, {0.5 * rate:g} Hz")
    return _zero_lag(values, rate, cutoff)


def angle_noise_warning(times, angles, where):
    """The warning of hip angles (rad, sampled at `times`, s) whose content above
    `ANGLE_NOISE_CUTOFF` passes `ANGLE_NOISE_WARNING_DEG`, as `hipwear simulate` gives it, or
    None. The content is each angle's samples less their zero-lag low-pass at the cutoff, RMS;
    the largest of the three counts. Samples uneven or slower than four times the cutoff are
    not checked."""
    interval = even_interval(times)
    if interval is None or 1.0 / interval < 4.0 * ANGLE_NOISE_CUTOFF:
        return None
    noise = max(float(np.sqrt(np.mean((a - _zero_lag(np.asarray(a, dtype=float), 1.0 / interval,
                                                                ANGLE_NOISE_CUTOFF)) ** 2)))
                for a in angles)
    if np.degrees(noise) <= ANGLE_NOISE_WARNING_DEG:
        return None
    return (f"{where}: the hip angles carry {np.degrees(noise):.3f} deg RMS above {ANGLE_NOISE_CUTOFF:g} Hz, where "
            "walking has almost nothing: noise in the motion slides the head back and forth, which adds to the wear "
            "and the cross-shear (noise of 0.03 deg: about +1% linear wear; 0.1 deg: +12%, cross-shear +41%); "
            "low-pass filter the angles, e.g. at 6 Hz (--lowpass-angles 6; docs/studies.md, \"Noise in the motion\")")


def _zero_lag(values, rate, cutoff):
    """`values` sampled at `rate` Hz, low-pass filtered at `cutoff` Hz (below half the rate)
    without lag: a second-order Butterworth section (bilinear, prewarped) run forward and
    backward over the samples padded by their odd reflection (6 f_s / f_c samples), each pass
    starting at rest on its first value (src/gait/lowpass.rs)."""
    k = np.tan(np.pi * cutoff / rate)
    norm = 1.0 / (1.0 + np.sqrt(2.0) * k + k * k)
    b0 = k * k * norm
    b1, b2 = 2.0 * b0, b0
    a1, a2 = 2.0 * (k * k - 1.0) * norm, (1.0 - np.sqrt(2.0) * k + k * k) * norm
    n = len(values)
    pad = min(int(np.ceil(6.0 * rate / cutoff)), n - 1)
    x = np.concatenate([2.0 * values[0] - values[pad:0:-1], values, 2.0 * values[-1] - values[-2:-pad - 2:-1]])

    def one_pass(x):
        y = np.empty_like(x)
        x1 = x2 = y1 = y2 = x[0]
        for i, v in enumerate(x):
            out = b0 * v + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2
            x2, x1, y2, y1 = x1, v, y1, out
            y[i] = out
        return y

    return one_pass(one_pass(x)[::-1])[::-1][pad:pad + n]
