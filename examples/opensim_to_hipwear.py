#!/usr/bin/env python3
"""Drive hipwear.fmu with an OpenSim inverse-kinematics motion and a JointReaction storage.

    python examples/opensim_to_hipwear.py --motion ik.mot --forces jr.sto --out hip.png

The force file's one hip joint reaction is read, and its column names
(`JOINT_on_BODY_in_FRAME_fx`, e.g. `hip_r_on_femur_r_in_ground_fx`) tell the side, the frame
and the body the force acts on, as `hipwear simulate` reads them; `--force-columns`,
`--force-frame`, `--force-on` and `--side` choose where the names do not tell, and an option
the names contradict is refused.

OpenSim's own Python API (the `opensim` package) reads both files (`TimeSeriesTable`, with
the motion's `inDegrees` header honoured) and turns a ground-frame force into the pelvis frame
with the pelvis orientation of the motion (`pelvis_tilt`, `pelvis_list`, `pelvis_rotation`,
a body-fixed Z-X-Y `Rotation`, as OpenSim's gait models define the pelvis). The six FMU inputs
are then the hip angles `hip_flexion_<s>`, `hip_adduction_<s>`, `hip_rotation_<s>` (rad) and
the force in the pelvis or femur frame; a force on the femur is a joint reaction
(`load_convention = joint_reaction`), a force on the pelvis the drive (`drive`). Each file's
signals are rebuilt as the CLI rebuilds them (not-a-knot splines on the file's own time base),
and every step hands the FMU the splines' piece over the step: the inputs at its start and
their time derivatives of orders 1 to 3 (`fmi2SetRealInputDerivatives`), so that the FMU's
inputs are continuous in value and slope, as the CLI's are (docs/coupling.md, "How a host should
feed the FMU"). The run covers the whole strides inside the time both files share, annualised
per stride, like `hipwear simulate --motion ... --forces ...`; the FMU's warnings are printed,
after the one `hipwear simulate` gives of noise on the hip angles. `--lowpass-forces HZ` and
`--lowpass-angles HZ` filter the forces and the angles first, with the CLI's zero-lag filter.

The plot shows the contact force and the wear volume accumulated so far against the gait
cycle; the summary (annual linear and volumetric wear, creep after a year) is printed, and
written as JSON with --json. Conventions and frames: docs/coupling.md.
"""
import argparse
import json
import os
import sys

import numpy as np

from hipwear_fmu import (InputError, NotAKnotSpline, Session, add_trial_options, angle_noise_warning, parse_settings,
                         trial_on_grid, trial_options, whole_strides, zero_lag_lowpass)

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_FMU = os.path.join(HERE, "..", "target", "fmu", "hipwear.fmu")


def read_table(path):
    """A .mot/.sto file through OpenSim's TimeSeriesTable: (times, {label: column}, metadata)."""
    import opensim as osim

    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file")
    try:
        table = osim.TimeSeriesTable(path)
    except Exception as e:  # OpenSim raises its own exception types through SWIG
        raise InputError(f"{path}: OpenSim cannot read it ({str(e).strip().splitlines()[0]})") from None
    times = np.array(table.getIndependentColumn(), dtype=float)
    if len(times) < 2 or np.any(np.diff(times) <= 0):
        raise InputError(f"{path}: needs at least two rows with increasing times")
    labels = list(table.getColumnLabels())
    columns = {name: table.getDependentColumn(name).to_numpy().astype(float) for name in labels}
    meta = {key: table.getTableMetaDataAsString(key) for key in table.getTableMetaDataKeys()}
    return times, columns, meta


def with_coordinate_names(columns):
    """A states table's columns (OpenSim 4's `/jointset/hip_r/hip_flexion_r/value`, as the
    states of a forward simulation or Moco write them) under their coordinate's name
    (`hip_flexion_r`) where the table has no column of that name already, as `hipwear
    simulate` reads them; the speeds and every other column keep theirs."""
    renamed = dict(columns)
    for name in columns:
        path = name[:-len("/value")] if name.endswith("/value") else None
        if path and "/" in path:
            short = path.rsplit("/", 1)[-1]
            if short and short not in columns and short not in renamed:
                renamed[short] = renamed.pop(name)
    return renamed


def column(columns, name, path):
    if name not in columns:
        raise InputError(f"{path}: no column `{name}` (it has {', '.join(sorted(columns)) or 'none'})")
    values = columns[name]
    if not np.all(np.isfinite(values)):
        raise InputError(f"{path}: column `{name}` holds a value that is not a finite number")
    return values


def pelvis_rotations(tilt, list_, rotation):
    """The pelvis orientation in ground at each sample (OpenSim's body-fixed Z-X-Y), 3x3."""
    import opensim as osim

    out = np.empty((len(tilt), 3, 3))
    z, x, y = osim.CoordinateAxis(2), osim.CoordinateAxis(0), osim.CoordinateAxis(1)
    for k, (a, b, c) in enumerate(zip(tilt, list_, rotation)):
        r = osim.Rotation(osim.BodyRotationSequence, float(a), z, float(b), x, float(c), y)
        out[k] = [[r.get(i, j) for j in range(3)] for i in range(3)]
    return out


def reaction_name(name):
    """What an OpenSim JointReaction force column `JOINT_on_BODY_in_FRAME_f{x,y,z}` says, as
    {"joint", "body", "frame", "axis"}; None for a name of another form."""
    stem, sep, axis = name.rpartition("_f")
    if not sep or axis not in ("x", "y", "z"):
        return None
    joint, sep, rest = stem.partition("_on_")
    body, sep2, frame = rest.rpartition("_in_")
    if not (sep and sep2 and joint and body and frame):
        return None
    return {"joint": joint, "body": body, "frame": frame, "axis": axis}


def _body_kind(name):
    """"femur" or "pelvis" for a body name that starts so (`femur_r`), else None."""
    return next((kind for kind in ("femur", "pelvis") if name.startswith(kind)), None)


def _told(names):
    """What all the parsed column names say alike: {"on", "frame", "side"} -> value or None."""
    def each(reaction):
        if reaction is None:
            return {"on": None, "frame": None, "side": None}
        sides = [n[-1] for n in (reaction["joint"], reaction["body"], reaction["frame"]) if n[-2:] in ("_r", "_l")]
        return {
            "on": _body_kind(reaction["body"]),
            "frame": "ground" if reaction["frame"] == "ground" else _body_kind(reaction["frame"]),
            "side": {"r": "right", "l": "left"}[sides[0]] if sides else None,
        }
    said = [each(n) for n in names]
    return {key: said[0][key] if all(s[key] is not None and s[key] == said[0][key] for s in said) else None
            for key in ("on", "frame", "side")}


def default_force_columns(side):
    """The joint reaction on the femur expressed in the femur, the default of a JointReaction
    analysis, of `side`'s hip."""
    s = "r" if side == "right" else "l"
    return [f"hip_{s}_on_femur_{s}_in_femur_{s}_f{a}" for a in "xyz"]


def motion_side(labels):
    """The hip whose three coordinates (hip_flexion_r, hip_adduction_r, hip_rotation_r or _l)
    the motion's labels hold, where they hold one hip's only; else None."""
    def has(s):
        return all(f"hip_{a}_{s}" in labels for a in ("flexion", "adduction", "rotation"))
    return {(True, False): "right", (False, True): "left"}.get((has("r"), has("l")))


def on_the_femur(stems, side):
    """Of the reactions `stems` (JOINT_on_BODY_in_FRAME), those of `side`'s hip (all where
    None): where they are all one joint's, the one that acts on the femur, if exactly one does."""
    of_the_hip = [(stem, reaction_name(f"{stem}_fx")) for stem in stems]
    of_the_hip = [(stem, r) for stem, r in of_the_hip if r and (side is None or _told([r])["side"] == side)]
    on_femur = [stem for stem, r in of_the_hip if _told([r])["on"] == "femur"]
    one_joint = len({r["joint"] for _, r in of_the_hip}) == 1
    return on_femur[0] if one_joint and len(on_femur) == 1 else None


def choose_force_columns(labels, path, side, motion_labels=()):
    """The file's one hip joint reaction (JOINT_on_BODY_in_FRAME_fx, _fy, _fz, JOINT hip_r or
    hip_l, all three present), of `side`'s hip where given; where the file has several, the
    femur-frame reaction on the femur; else, of the hip whose coordinates the motion's labels
    hold (where they hold one hip's only), or where all are one hip's, the one reaction on the
    femur (a hip's reactions on the femur and on the pelvis are one force, opposite in sign).
    As `hipwear simulate` chooses them."""
    reactions = []  # (stem, side its names say)
    for label in labels:
        r = reaction_name(label)
        if r is None or r["joint"] not in ("hip_r", "hip_l"):
            continue
        stem = label[:-3]
        if all(f"{stem}_f{a}" in labels for a in "xyz") and stem not in [s for s, _ in reactions]:
            reactions.append((stem, _told([r])["side"]))
    stems = [stem for stem, said in reactions if side is None or said == side]
    default = default_force_columns(side or "right")
    if not stems and side is not None and reactions and reactions[0][1] is not None:
        other, other_side = reactions[0]
        raise InputError(f"{path}: `--side {side}` contradicts the force columns {other}_fx, _fy, _fz, whose names "
                         f"say they are the {other_side} hip's; drop the option or give the {side} hip's columns")
    if not stems:
        of = f" of the {side} hip" if side else ""
        raise InputError(f"{path}: no hip joint reaction columns{of} (JOINT_on_BODY_in_FRAME_fx, _fy, _fz, e.g. "
                         f"{default[0]}); name the force columns with --force-columns X,Y,Z (it has "
                         f"{', '.join(labels) or 'none'})")
    if len(stems) > 1:
        on_femur = on_the_femur(stems, motion_side(motion_labels))
        if default[0][:-3] in stems:
            stems = [default[0][:-3]]
        elif on_femur:
            stems = [on_femur]
        else:
            listed = "; ".join(f"{s}_fx,_fy,_fz" for s in stems)
            raise InputError(f"{path}: the file has {len(stems)} hip joint reactions ({listed}); choose one with "
                             "--force-columns X,Y,Z")
    return [f"{stems[0]}_f{a}" for a in "xyz"]


def force_meaning(labels, path, side, columns, frame, on, motion_labels=()):
    """The force columns to read and what they mean, as `hipwear simulate` settles them: the
    columns given (else `choose_force_columns`, which the motion's labels help); then side, frame and body each from its
    option where given, else from what all three column names say, else right, femur and
    femur. An option the names contradict is refused. Returns (side, columns, frame, on)."""
    if columns is None:
        columns = choose_force_columns(labels, path, side, motion_labels)
    for c in columns:
        if c[-3:] in ("_mx", "_my", "_mz"):
            raise InputError(f"{path}: column `{c}` is a moment column (_mx, _my, _mz), not a force; give the force "
                             "columns _fx, _fy, _fz to --force-columns")
    told = _told([reaction_name(c) for c in columns])
    listed = ", ".join(columns)

    def settle(option, given, said, default, says):
        if given is not None and said is not None and given != said:
            raise InputError(f"{path}: `--{option} {given}` contradicts the force columns {listed}, whose names say "
                             f"{says(said)}; drop the option or choose other columns")
        return given if given is not None else said if said is not None else default

    on = settle("force-on", on, told["on"], "femur", lambda t: f"the force acts on the {t}")
    frame = settle("force-frame", frame, told["frame"], "femur", lambda t: f"it is expressed in the {t} frame")
    side = settle("side", side, told["side"], "right", lambda t: f"they are the {t} hip's")
    return side, columns, frame, on


def fmu_inputs(motion, forces, side=None, force_columns=None, frame=None, on=None, lowpass=None,
               lowpass_angles=None):
    """The FMU's inputs on the motion's and the force file's own time bases; the forces, in
    the frame the FMU takes, low-pass filtered at `lowpass` Hz and the hip angles at
    `lowpass_angles` Hz where given (as the CLI's `--lowpass-forces` and `--lowpass-angles`).
    Side, force columns, frame and body: `force_meaning` (None: what the column names say).

    Returns (angle_times, angles[3][n] in rad, force_times, forces[3][m] in N, parameters,
    warnings): the warning of noise on the hip angles, as the CLI gives it, if they carry it."""
    t_motion, motion_cols, meta = read_table(motion)
    motion_cols = with_coordinate_names(motion_cols)
    t_forces, force_cols, _ = read_table(forces)
    side, force_columns, frame, on = force_meaning(list(force_cols), forces, side, force_columns, frame, on,
                                                   list(motion_cols))
    s = "r" if side == "right" else "l"
    in_degrees = meta.get("inDegrees", "no").strip().lower() == "yes"
    to_rad = np.radians if in_degrees else (lambda v: v)
    angles = [to_rad(column(motion_cols, f"hip_{n}_{s}", motion)) for n in ("flexion", "adduction", "rotation")]
    if lowpass_angles is not None:
        angles = [zero_lag_lowpass(t_motion, a, lowpass_angles, motion, "--lowpass-angles", "angle") for a in angles]
    warnings = [w for w in [angle_noise_warning(t_motion, angles, motion)] if w]
    force = np.stack([column(force_cols, name, forces) for name in force_columns])
    load_frame = frame
    if frame == "ground":
        pelvis = [to_rad(column(motion_cols, f"pelvis_{n}", motion)) for n in ("tilt", "list", "rotation")]
        # The pelvis orientation at the force samples, then F_pelvis = R^T F_ground.
        pelvis = [NotAKnotSpline(t_motion, p).value(t_forces) for p in pelvis]
        rotations = pelvis_rotations(*pelvis)
        force = np.einsum("kji,jk->ik", rotations, force)
        load_frame = "pelvis"
    if lowpass is not None:
        force = np.stack([zero_lag_lowpass(t_forces, f, lowpass, forces) for f in force])
    parameters = {
        "side": side,
        "load_frame": load_frame,
        "load_convention": "joint_reaction" if on == "femur" else "drive",
    }
    return t_motion, angles, t_forces, force, parameters, warnings


def window_inside(window, motion, t_motion, forces, t_forces):
    """The window (from, to; either None: the files' shared time) checked against both files'
    ranges, as the CLI's `--from`/`--to`; returns (start, stop), s."""
    start, stop = max(t_motion[0], t_forces[0]), min(t_motion[-1], t_forces[-1])
    low, high = window
    if low is not None and high is not None and high <= low:
        raise InputError(f"the window --from {low} --to {high} is empty: --to must be later than --from")
    for name, t in ((motion, t_motion), (forces, t_forces)):
        if (low is not None and not t[0] - 1e-9 <= low <= t[-1] + 1e-9) or \
                (high is not None and not t[0] - 1e-9 <= high <= t[-1] + 1e-9):
            raise InputError(
                f"{name}: the window --from {low} --to {high} lies outside its data ({motion} covers "
                f"{t_motion[0]:g} to {t_motion[-1]:g} s; {forces} covers {t_forces[0]:g} to {t_forces[-1]:g} s)")
    return (start if low is None else low), (stop if high is None else high)


def run(fmu_path, motion, forces, side=None, force_columns=None, frame=None, on=None, step=1e-3,
        start_values=None, window=(None, None), lowpass=None, lowpass_angles=None):
    """Drives the FMU step by step over the files' shared time, or `window` (from, to, s):
    over the whole strides in it, annualised per stride, as `hipwear simulate` does (a span
    without two heel strikes runs as one cycle). Returns (times, outputs, flags, strikes): the
    heel strikes that bound the strides run, s ([] for one cycle). The flags' warnings begin
    with the trial's own (noise on the hip angles)."""
    grid, signals, derivatives, strikes, note, parameters, warnings = trial_inputs(
        motion, forces, (side, force_columns, frame, on, lowpass, lowpass_angles), window, step)
    if note:
        print(f"opensim_to_hipwear: note: {note}", file=sys.stderr)
    start, stop = grid[0], grid[-1]
    values = {"cycle_period": (stop - start) / max(len(strikes) - 1, 1), **parameters, **(start_values or {})}
    times, outputs, flags = Session(fmu_path).run(values, start, stop, grid_signals=(grid, signals),
                                                  grid_slopes=derivatives)
    flags["warnings"] = warnings + list(flags["warnings"])
    return times, outputs, flags, strikes


def trial_inputs(motion, forces, options, window, step):
    """A recorded trial as the FMU's inputs, as `hipwear simulate` runs it: the files read with
    `options` (side, force columns, frame, body, low-pass cutoffs: `fmu_inputs`), each file's
    signals as not-a-knot splines on its own time base, the heel strikes found in |F| over the
    files' whole shared time and the whole strides inside `window` (from, to, s; None: the
    shared time) on a communication grid of about `step` s. Returns (grid, values[6][n],
    derivatives[3][6][n-1], strikes, note, parameters, warnings) as `trial_on_grid`,
    `whole_strides` and `fmu_inputs` give them."""
    t_motion, angles, t_forces, force, parameters, warnings = fmu_inputs(motion, forces, *options)
    start, stop = window_inside(window, motion, t_motion, forces, t_forces)
    if stop - start < 10 * step:
        raise InputError(f"{motion} and {forces} share only {max(stop - start, 0):.4g} s of time")
    splines = trial_splines(t_motion, angles, t_forces, force)
    shared = max(t_motion[0], t_forces[0]), min(t_motion[-1], t_forces[-1])
    start, stop, strikes, note = whole_strides(splines, shared, (start, stop))
    return (*trial_on_grid(splines, start, stop, step), strikes, note, parameters, warnings)


def trial_splines(t_motion, angles, t_forces, force):
    """Each file's signals as the CLI rebuilds them: not-a-knot splines on their own time
    bases, the three forces then the three angles."""
    return [NotAKnotSpline(t_forces, f) for f in force] + [NotAKnotSpline(t_motion, a) for a in angles]


def summary(outputs, flags):
    """The year's figures at the end of the run, in the CLI's units."""
    return {
        "linear_wear_mm_per_year": float(outputs["annual_wear_depth"][-1] * 1e3),
        "volumetric_wear_mm3_per_year": float(outputs["annual_wear_volume"][-1] * 1e9),
        "creep_mm": float(outputs["annual_creep_depth"][-1] * 1e3),
        "total_penetration_mm": float(outputs["annual_total_penetration"][-1] * 1e3),
        "mean_pressure_max_MPa": float(outputs["mean_pressure_max"][-1] * 1e-6),
        "peak_contact_force_N": float(outputs["contact_force"].max()),
        "edge_loading": flags["edge_loading"],
    }


def plot(times, outputs, path, title, result, strikes=()):
    """The contact force and the wear volume so far against time, or against strides where the
    span holds two heel strikes or more (`strikes`, s: stride k runs from strike k to k + 1),
    titled with the trial, the implant and the wear law, with the year's figures on it.
    Written to a temporary name and renamed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if len(strikes) >= 2:
        # Piecewise linear from time to strides: 0 at the first strike, k at the k-th after.
        marks = np.asarray(strikes)
        x = np.interp(times, marks, np.arange(len(marks)), left=np.nan, right=np.nan)
        before, after = times < marks[0], times > marks[-1]
        x[before] = (times[before] - marks[0]) / (marks[1] - marks[0])
        x[after] = len(marks) - 1 + (times[after] - marks[-1]) / (marks[-1] - marks[-2])
        label = "stride (from the first heel strike)"
    else:
        x, label = times, "time [s]"
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 6.5))
    top.plot(x, outputs["contact_force"])
    top.set_ylabel("contact force [N]")
    volume = outputs["wear_volume"] * 1e9  # mm^3
    largest = float(np.max(np.abs(volume))) or 1.0
    power = 3 * int(np.floor(np.log10(largest) / 3))  # a multiple of 3: readable numbers
    bottom.plot(x, volume / 10.0**power)
    bottom.set_ylabel(f"wear volume so far [$10^{{{power}}}$ mm$^3$]" if power else "wear volume so far [mm$^3$]")
    bottom.ticklabel_format(axis="y", style="plain", useOffset=False)
    bottom.set_xlabel(label)
    fig.suptitle(title)
    bottom.text(0.02, 0.95, "per year: linear wear {:.4f} mm, volume {:.2f} mm$^3$, creep {:.4f} mm".format(
        result["linear_wear_mm_per_year"], result["volumetric_wear_mm3_per_year"], result["creep_mm"]),
        transform=bottom.transAxes, va="top", fontsize=9)
    fig.tight_layout()
    temporary = path + ".tmp.png"
    fig.savefig(temporary, dpi=120)
    plt.close(fig)
    os.replace(temporary, path)


def implant_label(values):
    """The implant and the wear law of a run, for a plot's title (the FMU's defaults where
    `values` does not set them)."""
    def mm(name, default, scale=1e3, unit="mm"):
        v = values.get(name, default)
        return f"{v * scale:g} {unit}" if isinstance(v, (int, float)) else str(v)
    return (f"head {mm('head_diameter', 0.028)}, clearance {mm('radial_clearance', 80e-6, 1e6, 'um')}, "
            f"liner {mm('liner_thickness', 0.008)}, wear law {values.get('wear_law', 'kang2008')}")


def writable_folder(path, what):
    """Refuses, before any work, a file whose folder does not exist or cannot be written."""
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise InputError(f"{what} {path}: the folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise InputError(f"{what} {path}: the folder {folder} cannot be written")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--motion", required=True, help="OpenSim inverse-kinematics motion (.mot)")
    parser.add_argument("--forces", required=True, help="OpenSim JointReaction storage (.sto)")
    add_trial_options(parser)
    parser.add_argument("--fmu", default=DEFAULT_FMU, help="hipwear.fmu (default target/fmu/hipwear.fmu)")
    parser.add_argument("--step", type=float, default=1e-3, help="communication step, s (default 1e-3)")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="an FMU parameter, SI units or an item name (repeatable)")
    parser.add_argument("--out", default="opensim_to_hipwear.png", help="plot file")
    parser.add_argument("--json", help="also write the summary to this JSON file")
    parser.add_argument("--from", dest="start", type=float, help="start of the part to run, s (default: the files' shared start)")
    parser.add_argument("--to", dest="stop", type=float, help="end of the part to run, s (default: the files' shared end)")
    args = parser.parse_args(argv)

    try:
        start_values = parse_settings(args.set, "--set")
    except InputError as e:
        parser.error(str(e))
    try:
        side, columns, force_frame, force_on, lowpass, lowpass_angles = trial_options(args)
        writable_folder(args.out, "--out")
        if args.json:
            writable_folder(args.json, "--json")
        times, outputs, flags, strikes = run(args.fmu, args.motion, args.forces, side, columns, force_frame, force_on,
                                             args.step, start_values, (args.start, args.stop), lowpass,
                                             lowpass_angles)
    except InputError as e:
        print(f"opensim_to_hipwear: {e}", file=sys.stderr)
        sys.exit(2)
    for w in flags["warnings"]:
        print(f"opensim_to_hipwear: warning: {w}", file=sys.stderr)
    result = summary(outputs, flags)
    # The figures first: nothing after the run can lose them.
    for key, value in result.items():
        print(f"{key:32} {value}")
    sys.stdout.flush()
    if args.json:
        with open(args.json + ".tmp", "w") as f:
            json.dump(result, f, indent=2)
        os.replace(args.json + ".tmp", args.json)
    title = f"{os.path.basename(args.motion)} + {os.path.basename(args.forces)}: {implant_label(start_values)}"
    plot(times, outputs, args.out, title, result, strikes)
    print(f"plot: {args.out}")


if __name__ == "__main__":
    main()
