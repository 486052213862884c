#!/usr/bin/env python3
"""A population study of virtual patients and implant designs, run as FMU simulations on Dask.

    python examples/population_study.py --patients 200 --seed 1 --out study/
    python examples/population_study.py --patients 2000 --scheduler tcp://10.0.0.5:8786 --out study/
    python examples/population_study.py --patients 100 --design thin:liner_thickness=0.006 \\
        --design paper: --activity builtin_walking:0.95 --activity stairs.csv:0.05 --out study/

Each virtual patient is drawn, from `--seed`, from the distributions below; every patient is
run with every design (`--design LABEL:NAME=VALUE,...`, FMU parameters in SI units or item
names; default one design `paper` with the paper's implant). A patient's year is the mix of
`--activity GAIT:SHARE` (GAIT `builtin_walking`, a CSV gait or a recorded OpenSim trial
`MOTION.mot+FORCES.sto`, SHARE its part of the patient's cycles per year; default all walking).
A recorded gait is rebuilt as `hipwear simulate` rebuilds it: not-a-knot splines of each file
on its own time base, handed to the FMU piece by piece (input derivatives of orders 1 to 3),
and the whole strides between its heel strikes, annualised per stride (a span without two heel
strikes is one cycle). The trial options `--side`, `--force-columns`, `--force-frame`,
`--force-on`, `--lowpass-forces` and `--lowpass-angles` are those of
examples/opensim_to_hipwear.py and apply to every trial (the two filters to the CSV gaits
too); a gait whose hip angles carry noise is warned of, as `hipwear simulate` warns of it.
One Dask task is one patient with one design: it runs the FMU once per activity and combines the activities as `hipwear simulate --activity` does
(docs/coupling.md): wear adds up element by element, creep is Eq. 34 of the year's total loaded
time at the time-weighted mean pressure, from the maps the FMU writes at fmi2Terminate.

By default the tasks run on a `LocalCluster` on the computer it runs on (`--workers`, one thread each);
`--scheduler ADDRESS` uses an existing cluster instead (the FMU and the gaits are sent to the
workers, which need Python with FMPy, NumPy and Dask; nothing is read from a shared disk).

Distributions (docs/model.md parameter names; clipped to the ranges given):
  body_mass        normal, mean 80 kg, sd 15 kg, in [45, 150] kg
  activity level   log-normal cycles per year, median 1.0e6, sigma 0.5, in [2e5, 4e6]
  cup_inclination  normal, mean 45 deg, sd 7 deg, in [25, 65] deg
  cup_anteversion  normal, mean 15 deg, sd 8 deg, in [-5, 35] deg
  head_diameter    28 mm (45%), 32 mm (35%), 36 mm (20%)
  radial_clearance normal, mean 80 um, sd 20 um, in [30, 150] um

Output (with --out DIR): population.csv (one row per patient and design: the drawn values and
the annual linear wear, volumetric wear, creep and total penetration; a run stopped at a
validity limit keeps its row, with the FMU's sentence in `failure`, and the FMU's warnings of
a run that finished are in `warnings`, counted under the table), population.json (the
same with the distributions and the summary), population.png (histograms of the annual linear
wear, the volume and the creep per design, with the threshold), and a table on stdout: per
design the median and 5-95% range of each figure and the share of patients above
`--threshold` mm/yr of linear wear (default 0.1, a common osteolysis threshold).
"""
import argparse
import csv
import json
import os
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import hipwear_fmu  # noqa: E402
from hipwear_fmu import (InputError, NotAKnotSpline, Session, add_trial_options, angle_noise_warning,  # noqa: E402
                         gait_csv_in_body_weight, parse_gait_csv, parse_settings, trial_on_grid, trial_options,
                         whole_strides, zero_lag_lowpass)

DEFAULT_FMU = os.path.join(HERE, "..", "target", "fmu", "hipwear.fmu")
BUILTIN = "builtin_walking"
BUILTIN_PERIOD = 1.1
HEADS = ([0.028, 0.032, 0.036], [0.45, 0.35, 0.20])
WEAR_LAWS = ["kang2008", "kang2009", "constant"]
#: The patient's drawn values and their FMU parameter names.
PATIENT_PARAMETERS = ["body_mass", "cup_inclination", "cup_anteversion", "head_diameter", "radial_clearance"]


def draw_patients(n, seed):
    """`n` virtual patients from the stated distributions, reproducible from `seed`."""
    rng = np.random.default_rng(seed)
    clip = np.clip
    patients = {
        "body_mass": clip(rng.normal(80.0, 15.0, n), 45.0, 150.0),
        "cycles_per_year": clip(1.0e6 * np.exp(rng.normal(0.0, 0.5, n)), 2e5, 4e6),
        "cup_inclination": np.radians(clip(rng.normal(45.0, 7.0, n), 25.0, 65.0)),
        "cup_anteversion": np.radians(clip(rng.normal(15.0, 8.0, n), -5.0, 35.0)),
        "head_diameter": rng.choice(HEADS[0], size=n, p=HEADS[1]),
        "radial_clearance": clip(rng.normal(80e-6, 20e-6, n), 30e-6, 150e-6),
    }
    return [{key: float(values[k]) for key, values in patients.items()} | {"patient": k + 1} for k in range(n)]


def parse_design(text):
    """`LABEL:NAME=VALUE,...` -> (label, {name: value})."""
    label, sep, rest = text.partition(":")
    if not sep or not label.strip():
        raise InputError(f"--design {text} must have the form LABEL:NAME=VALUE,... (e.g. thin:liner_thickness=0.006)")
    items = filter(None, (x.strip() for x in rest.split(",")))
    return label.strip(), parse_settings(items, f"--design {text}")


def parse_activity(text):
    """`GAIT:SHARE` -> (gait, share)."""
    gait, sep, share = text.rpartition(":")
    try:
        share = float(share)
    except ValueError:
        share = -1.0
    if not sep or not gait or not (share > 0 and np.isfinite(share)):
        raise InputError(f"--activity {text} must have the form GAIT:SHARE with a share > 0 (e.g. builtin_walking:0.95)")
    if gait != BUILTIN and not gait.endswith(".csv") and trial_files(gait) is None:
        raise InputError(f"--activity {text}: the gait must be {BUILTIN}, a CSV file or MOTION.mot+FORCES.sto")
    return gait, share


def csv_signals(text, gait, body_mass, lowpass, lowpass_angles=None):
    """A CSV gait's times and six signals (`parse_gait_csv`), the forces low-pass filtered at
    `lowpass` Hz and the angles at `lowpass_angles` Hz where given."""
    times, signals = parse_gait_csv(text, gait, body_mass)
    forces, angles = signals[:3], signals[3:]
    if lowpass is not None:
        forces = [zero_lag_lowpass(times, s, lowpass, gait) for s in forces]
    if lowpass_angles is not None:
        angles = [zero_lag_lowpass(times, s, lowpass_angles, gait, "--lowpass-angles", "angle") for s in angles]
    return times, np.vstack([*forces, *angles])


def trial_files(gait):
    """`MOTION.mot+FORCES.sto` (either file .mot or .sto: a states table is a .sto motion) ->
    (motion, forces), else None."""
    motion, plus, forces = gait.partition("+")
    if plus and motion.endswith((".mot", ".sto")) and forces.endswith((".sto", ".mot")):
        return motion, forces
    return None


def load_activities(specs, trial_options, step):
    """The activities as (name, share, gait); shares are normalised to sum 1. The gait is None
    for the builtin cycle; for a CSV gait {"csv": its text, "start", "stop" (s), "strides",
    "lowpass", "lowpass_angles" (Hz or None)}, the whole strides the patient's run covers
    (the text is parsed per patient, whose body mass a %BW force needs); for a recorded trial {"grid", "values", "derivatives",
    "parameters", "strides"}, its inputs on the communication grid of `step` s. Files are read
    here, once, and sent to the workers; a note names the partial strides left out, and a
    warning noise on a gait's hip angles."""
    from opensim_to_hipwear import trial_inputs

    parsed = [parse_activity(s) for s in specs] or [(BUILTIN, 1.0)]
    total = sum(share for _, share in parsed)
    lowpass, lowpass_angles = trial_options[-2:]
    activities = []
    for gait, share in parsed:
        table, note, warnings = None, None, []
        files = trial_files(gait)
        if files is not None:
            grid, values, derivatives, strikes, note, parameters, warnings = trial_inputs(
                *files, trial_options, (None, None), step)
            strides = max(len(strikes) - 1, 1)
            table = {"grid": grid, "values": values, "derivatives": derivatives, "parameters": parameters,
                     "strides": strides}
        elif gait != BUILTIN:
            if not os.path.isfile(gait):
                raise InputError(f"{gait}: no such file")
            with open(gait) as f:
                text = f.read()
            # The strikes and the angles do not depend on the forces' scale.
            times, signals = csv_signals(text, gait, 80.0, lowpass, lowpass_angles)
            warnings = [w for w in [angle_noise_warning(times, signals[3:], gait)] if w]
            splines = [NotAKnotSpline(times, s) for s in signals]
            start, stop, strikes, note = whole_strides(splines, (times[0], times[-1]), (times[0], times[-1]))
            strides = max(len(strikes) - 1, 1)
            if gait_csv_in_body_weight(text, gait):
                table = {"csv": text, "start": start, "stop": stop, "strides": strides, "lowpass": lowpass,
                         "lowpass_angles": lowpass_angles}
            else:
                # Forces in N or kN: every patient's inputs are these, put on the grid once.
                grid, values, derivatives = trial_on_grid(splines, start, stop, step)
                table = {"grid": grid, "values": values, "derivatives": derivatives, "parameters": {},
                         "strides": strides}
        if note:
            print(f"population_study: note: {gait}: {note}", file=sys.stderr)
        for w in warnings:
            print(f"population_study: warning: {w}", file=sys.stderr)
        activities.append((gait, share / total, table))
    return activities


def lee_pienkowski_strain(loaded_time, mean_pressure):
    """Eq. 34 as docs/model.md section 6 reads it: loaded time in s, mean pressure in Pa."""
    with np.errstate(divide="ignore", invalid="ignore"):
        strain = (3.491e-3 + 7.996e-4 * (np.log10(loaded_time / 60.0) - 4.0)) * mean_pressure * 1e-6
    return np.where(loaded_time > 0, np.maximum(strain, 0.0), 0.0)


def read_maps(path):
    """maps.csv written by the FMU (one row per element): {column name without unit: values}."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names = [h.partition("[")[0] for h in rows[0]]
    data = np.array(rows[1:], dtype=float)
    return {n: data[:, k] for k, n in enumerate(names)}


def combine(maps, wear_law, liner_thickness):
    """The year of a mix from each activity's maps (each at its own cycles per year): wear
    summed per element, creep from the summed loaded time at the time-weighted mean pressure.
    Returns the figures in mm, mm^3 and MPa."""
    area = maps[0]["area"]
    wear = {law: sum(m[f"wear_{law}"] for m in maps) for law in WEAR_LAWS}
    loaded = sum(m["loaded_time"] for m in maps)
    pressure_time = sum(m["mean_pressure"] * m["loaded_time"] for m in maps)
    with np.errstate(divide="ignore", invalid="ignore"):
        mean_pressure = np.where(loaded > 0, pressure_time / loaded, 0.0)
    creep = lee_pienkowski_strain(loaded, mean_pressure * 1e6) * liner_thickness * 1e3
    return {
        "linear_wear_mm_per_year": float(wear[wear_law].max()),
        "volumetric_wear_mm3_per_year": float((wear[wear_law] * area).sum()),
        "creep_mm": float(creep.max()),
        "total_penetration_mm": float((wear[wear_law] + creep).max()),
        "mean_pressure_max_MPa": float(mean_pressure.max()),
    }


def pin_to_core(core):
    """Pins this worker process to one core, so that the FMU instances it creates use one
    kernel thread each (the FMU takes as many as the process may use)."""
    os.sched_setaffinity(0, {core})
    return core


def pin_workers(client):
    """On a local cluster with a worker per core or more, each worker on a core of its own:
    two workers sharing two cores with two kernel threads each would contend for them
    (BENCHMARKS.md, "The grid chosen from accuracy"). Does nothing where the platform has no
    affinity call or there are fewer workers than cores."""
    cores = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
    workers = sorted(client.scheduler_info()["workers"])
    if not cores or len(workers) < len(cores):
        return
    for k, address in enumerate(workers):
        client.run(pin_to_core, cores[k % len(cores)], workers=[address])


#: Dask settings of a LocalCluster whose workers only run simulations. The sampling profiler
#: (a stack every 10 ms), the event loops' 20 ms tick and the memory and system monitors wake
#: threads that take their time from the cores the workers are pinned to; at these intervals
#: the same 200 patients took 4-10% less time (BENCHMARKS.md, "The grid chosen from accuracy").
#: A cluster given by `--scheduler` keeps its own settings.
QUIET_LOCAL_CLUSTER = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "1s",
}


def simulate_batch(fmu_bytes, jobs, activities, common, step):
    """One task: several (patient, design) pairs through one unpacked FMU, so that Dask's
    hand-off and the FMU's unpacking are paid once per batch. Returns their rows."""
    session = Session(fmu_bytes)
    return [simulate_patient(session, patient, design, activities, common, step) for patient, design in jobs]


def batches(jobs, workers):
    """`jobs` cut into batches: at least eight per worker, so that the last ones finish
    together, and at most 20 simulations each."""
    size = max(1, min(20, len(jobs) // (8 * max(workers, 1))))
    return [jobs[k:k + size] for k in range(0, len(jobs), size)]


def simulate_patient(session, patient, design, activities, common, step):
    """A patient with a design, every activity through the FMU (a `Session`), combined into
    the year. Runs on a Dask worker; returns the patient's row."""
    label, overrides = design
    parameters = {name: patient[name] for name in PATIENT_PARAMETERS} | common | overrides
    wear_law = parameters.get("wear_law", "kang2008")
    liner = float(parameters.get("liner_thickness", 0.008))
    row = dict(patient) | {"design": label, "failure": "", "warnings": ""}
    try:
        return row | year_of(session, parameters, patient, activities, step, wear_law, liner)
    except InputError as e:
        # A run stopped at a validity limit (or refused): the patient is reported, not lost.
        failure = " ".join(str(e).split())
        return row | {key: float("nan") for key in RESULT_KEYS} | {"edge_loading": False, "failure": failure}


#: The figures of a patient's year.
RESULT_KEYS = ["linear_wear_mm_per_year", "volumetric_wear_mm3_per_year", "creep_mm", "total_penetration_mm",
               "mean_pressure_max_MPa"]


def year_of(session, parameters, patient, activities, step, wear_law, liner):
    """A patient's year: each activity through the FMU, combined; the figures, the flag and
    the FMU's warnings (joined by `; `, each after its activity's name in a mix)."""
    row = {}
    maps, single, warnings = [], None, []
    with tempfile.TemporaryDirectory(prefix="hipwear-patient-") as scratch:
        for k, (gait, share, table) in enumerate(activities):
            values = dict(parameters, cycles_per_year=share * patient["cycles_per_year"])
            if len(activities) > 1:
                values["results_dir"] = os.path.join(scratch, str(k))
            if table is None:
                values |= {"input_source": BUILTIN, "cycle_period": BUILTIN_PERIOD}
                # No host inputs: the whole cycle is one communication step.
                _, outputs, flags = session.run(values, 0.0, BUILTIN_PERIOD, BUILTIN_PERIOD, record=False)
            else:
                if "csv" in table:
                    times, signals = csv_signals(table["csv"], gait, patient["body_mass"], table["lowpass"],
                                                 table["lowpass_angles"])
                    splines = [NotAKnotSpline(times, s) for s in signals]
                    grid, signals, derivatives = trial_on_grid(splines, table["start"], table["stop"], step)
                else:
                    grid, signals, derivatives = table["grid"], table["values"], table["derivatives"]
                    values |= table["parameters"]
                values["cycle_period"] = float(grid[-1] - grid[0]) / table["strides"]
                _, outputs, flags = session.run(values, grid[0], grid[-1], step, (grid, signals), record=False,
                                                grid_slopes=derivatives)
            row["edge_loading"] = row.get("edge_loading", False) or flags["edge_loading"]
            prefix = f"{gait}: " if len(activities) > 1 else ""
            warnings += [prefix + " ".join(w.split()) for w in flags["warnings"]]
            if len(activities) == 1:
                single = outputs
            else:
                maps.append(read_maps(os.path.join(values["results_dir"], "maps.csv")))
        if single is not None:
            row |= {
                "linear_wear_mm_per_year": float(single["annual_wear_depth"][-1] * 1e3),
                "volumetric_wear_mm3_per_year": float(single["annual_wear_volume"][-1] * 1e9),
                "creep_mm": float(single["annual_creep_depth"][-1] * 1e3),
                "total_penetration_mm": float(single["annual_total_penetration"][-1] * 1e3),
                "mean_pressure_max_MPa": float(single["mean_pressure_max"][-1] * 1e-6),
            }
        else:
            row |= combine(maps, wear_law, liner)
    row["warnings"] = "; ".join(dict.fromkeys(warnings))
    return row


FIGURES = [("linear_wear_mm_per_year", "annual linear wear [mm/yr]"),
           ("volumetric_wear_mm3_per_year", "annual volumetric wear [mm$^3$/yr]"),
           ("creep_mm", "creep after one year [mm]")]


def summarise(rows, designs, threshold):
    """Per design: median and 5-95% range of each figure, the share above the threshold (over
    the patients whose runs finished; `failed` counts the others)."""
    out = {}
    for label, _ in designs:
        mine = [r for r in rows if r["design"] == label and not r["failure"]]
        failed = sum(1 for r in rows if r["design"] == label and r["failure"])
        entry = {"patients": len(mine), "failed": failed, "warned": sum(1 for r in mine if r["warnings"])}
        if not mine:
            out[label] = entry
            continue
        for key, _ in FIGURES + [("total_penetration_mm", "")]:
            values = np.array([r[key] for r in mine])
            entry[key] = {"median": float(np.median(values)), "p05": float(np.percentile(values, 5)),
                          "p95": float(np.percentile(values, 95))}
        linear = np.array([r["linear_wear_mm_per_year"] for r in mine])
        entry["share_above_threshold"] = float(np.mean(linear > threshold))
        entry["edge_loading_share"] = float(np.mean([r["edge_loading"] for r in mine]))
        out[label] = entry
    return out


def summary_table(summary, threshold):
    lines = [f"{'design':<14}{'n':>6}{'linear wear [mm/yr]':>28}{'volume [mm3/yr]':>26}{'creep [mm]':>26}"
             f"{f'> {threshold} mm/yr':>14}{'edge':>7}"]
    for label, e in summary.items():
        if not e["patients"]:
            lines.append(f"{label:<14}{0:>6}  every run failed ({e['failed']})")
            continue
        cells = "".join(f"{e[k]['median']:>10.4f} ({e[k]['p05']:.4f}-{e[k]['p95']:.4f})".rjust(28 if i == 0 else 26)
                        for i, (k, _) in enumerate(FIGURES))
        lines.append(f"{label:<14}{e['patients']:>6}{cells}{100 * e['share_above_threshold']:>13.1f}%"
                     f"{100 * e['edge_loading_share']:>6.0f}%")
    lines.append("median (5th-95th percentile) over the patients; edge: share of patients with edge loading")
    failed = sum(e["failed"] for e in summary.values())
    if failed:
        lines.append(f"{failed} run(s) stopped at a validity limit and are left out (see the `failure` column)")
    warned = sum(e.get("warned", 0) for e in summary.values())
    if warned:
        lines.append(f"{warned} run(s) finished with a warning of the FMU, kept in the figures (see the `warnings` "
                     "column)")
    return "\n".join(lines)


def writable_or_creatable(folder):
    """Refuses, before any work, an output folder that is not a writable folder and cannot be
    made in a writable one (nothing is created here: bad input leaves nothing behind)."""
    path = os.path.abspath(folder)
    if os.path.exists(path):
        if not os.path.isdir(path) or not os.access(path, os.W_OK):
            raise InputError(f"--out {folder}: not a folder that can be written")
        return
    parent = os.path.dirname(path)
    while not os.path.exists(parent):
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent) or not os.access(parent, os.W_OK):
        raise InputError(f"--out {folder}: the folder cannot be made in {parent}")


def describe_study(meta):
    """The gait, the wear law and the seed of a study, in one line."""
    gaits = ", ".join(f"{a['gait']} ({a['share']:g})" for a in meta["activities"])
    laws = sorted({d.get("wear_law", meta["common"].get("wear_law", "kang2008")) for d in meta["designs"].values()})
    common = meta["common"]
    if "mesh_resolution" in common or "wear_sample_interval" in common:
        grid = "grid set by --set"
    else:
        grid = f"accuracy {float(common.get('accuracy', 1e-3)):g}"
    return f"gait {gaits}; wear law {', '.join(laws)}; seed {meta['seed']}; {grid}"


def plot(rows, designs, threshold, path, meta):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in rows if not r["failure"]]
    designs = [d for d in designs if any(r["design"] == d[0] for r in rows)]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, (key, title) in zip(axes, FIGURES):
        if not rows:
            ax.text(0.5, 0.5, "no finished runs", ha="center", transform=ax.transAxes)
            continue
        everything = [r[key] for r in rows]
        bins = np.histogram_bin_edges(everything, bins=max(5, min(40, len(everything) // (3 * len(designs)))))
        for label, _ in designs:
            values = [r[key] for r in rows if r["design"] == label]
            share = np.mean(np.array([r["linear_wear_mm_per_year"] for r in rows if r["design"] == label]) > threshold)
            name = f"{label} ({100 * share:.0f}% > {threshold})" if key == "linear_wear_mm_per_year" else label
            ax.hist(values, bins=bins, alpha=0.6, label=name)
        ax.set_xlabel(title)
        ax.set_ylabel("patients")
        if key == "linear_wear_mm_per_year":
            ax.axvline(threshold, color="k", linestyle="--", label=f"{threshold} mm/yr")
    axes[0].legend()
    fig.suptitle(f"HipWear population study: {len({r['patient'] for r in rows})} patients; {describe_study(meta)}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_outputs(out, rows, summary, meta, designs, threshold):
    """population.csv, population.json and population.png, each written atomically."""
    os.makedirs(out, exist_ok=True)
    keys = ["patient", "design", "body_mass", "cycles_per_year", "cup_inclination", "cup_anteversion", "head_diameter",
            "radial_clearance", "linear_wear_mm_per_year", "volumetric_wear_mm3_per_year", "creep_mm",
            "total_penetration_mm", "mean_pressure_max_MPa", "edge_loading", "failure", "warnings"]

    def atomic(name, write):
        temporary = os.path.join(out, f".{os.getpid()}.tmp.{name}")
        try:
            write(temporary)
            os.replace(temporary, os.path.join(out, name))
        finally:
            if os.path.exists(temporary):
                os.remove(temporary)

    # The inputs in the units a reader expects, named in the header (the JSON keeps SI).
    units = {"body_mass": ("body_mass[kg]", 1.0), "cycles_per_year": ("cycles_per_year[1/yr]", 1.0),
             "cup_inclination": ("cup_inclination[deg]", 180 / np.pi),
             "cup_anteversion": ("cup_anteversion[deg]", 180 / np.pi),
             "head_diameter": ("head_diameter[mm]", 1e3), "radial_clearance": ("radial_clearance[um]", 1e6)}

    def write_csv(path):
        with open(path, "w", newline="") as f:
            f.write(f"# HipWear population study: {describe_study(meta)}\n")
            f.write("# one row per patient and design; wear and creep for one year of service\n")
            w = csv.writer(f)
            w.writerow([units.get(k, (k, 1.0))[0] for k in keys])
            for r in rows:
                w.writerow([r[k] * units[k][1] if k in units and isinstance(r[k], float) else r[k] for k in keys])

    def write_json(path):
        # A failed run's figures are null (JSON has no NaN).
        clean = [{k: None if isinstance(v, float) and v != v else v for k, v in r.items()} for r in rows]
        with open(path, "w") as f:
            json.dump(meta | {"summary": summary, "patients": clean}, f, indent=1, allow_nan=False)

    atomic("population.csv", write_csv)
    atomic("population.json", write_json)
    atomic("population.png", lambda p: plot(rows, designs, threshold, p, meta))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog="\n".join(__doc__.splitlines()[1:]))
    parser.add_argument("--patients", type=int, default=50, help="virtual patients (default 50)")
    parser.add_argument("--seed", type=int, default=1, help="seed of the draws (default 1)")
    parser.add_argument("--design", action="append", default=[], metavar="LABEL:NAME=VALUE,...",
                        help="an implant design (repeatable; default paper:)")
    parser.add_argument("--activity", action="append", default=[], metavar="GAIT:SHARE",
                        help="an activity and its share of the cycles (repeatable; default builtin_walking:1)")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="an FMU parameter for every run, e.g. mesh_resolution=180 (repeatable)")
    parser.add_argument("--threshold", type=float, default=0.1, help="clinical threshold, mm/yr (default 0.1)")
    parser.add_argument("--fmu", default=DEFAULT_FMU, help="hipwear.fmu (default target/fmu/hipwear.fmu)")
    parser.add_argument("--step", type=float, default=1e-3, help="communication step, s (default 1e-3)")
    add_trial_options(parser, of=" of the recorded trials")
    parser.add_argument("--scheduler", help="address of an existing Dask scheduler (default: a LocalCluster)")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="workers of the LocalCluster (default: the number of cores)")
    parser.add_argument("--out", help="folder for population.csv, population.json and population.png")
    parser.add_argument("--quiet", action="store_true", help="no progress on standard error")
    args = parser.parse_args(argv)

    try:
        if args.patients < 1:
            raise InputError(f"--patients needs at least 1, not {args.patients}")
        if args.workers < 1:
            raise InputError(f"--workers needs at least 1, not {args.workers}")
        designs = [parse_design(d) for d in args.design] or [("paper", {})]
        if len({label for label, _ in designs}) != len(designs):
            raise InputError("two designs share a label")
        common = parse_settings(args.set, "--set")
        for name in ("cycles_per_year", "input_source", "results_dir", "cycle_period"):
            if name in common or any(name in d for _, d in designs):
                raise InputError(f"{name} is set by the study itself; drop it from --set and --design")
        activities = load_activities(args.activity, trial_options(args), args.step)
        if not os.path.isfile(args.fmu):
            raise InputError(f"{args.fmu}: no such FMU (build it with `bash fmu/build.sh`)")
        with open(args.fmu, "rb") as f:
            fmu_bytes = f.read()
        # Every design's parameters checked once here before any task runs.
        for _, overrides in designs:
            check = {"input_source": BUILTIN} | common | overrides
            Session(fmu_bytes).run(check, 0.0, 2 * args.step, args.step)
        if args.out:
            writable_or_creatable(args.out)
    except InputError as e:
        print(f"population_study: {e}", file=sys.stderr)
        sys.exit(2)

    import dask
    from dask.distributed import Client, LocalCluster, as_completed
    import cloudpickle

    cloudpickle.register_pickle_by_value(hipwear_fmu)  # the workers need not have the helpers
    patients = draw_patients(args.patients, args.seed)
    started = time.time()
    cluster = None
    if args.scheduler:
        try:
            client = Client(args.scheduler, timeout="3s")
        except (OSError, TimeoutError) as e:
            cause = str(e).splitlines()[0] if str(e) else type(e).__name__
            print(f"population_study: cannot reach the Dask scheduler at {args.scheduler} within 3 s: {cause}",
                  file=sys.stderr)
            sys.exit(2)
    else:
        dask.config.set(QUIET_LOCAL_CLUSTER)
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
        pin_workers(client)
    try:
        fmu_future = client.scatter(fmu_bytes, broadcast=True)
        jobs = [(p, d) for p in patients for d in designs]
        workers = len(client.scheduler_info()["workers"]) or 1
        futures = [client.submit(simulate_batch, fmu_future, batch, activities, common, args.step, pure=False)
                   for batch in batches(jobs, workers)]
        rows, done = [], 0
        tty = not args.quiet and sys.stderr.isatty()

        def progress(done, total):
            """A counter on a terminal; else a line at every tenth of the work."""
            if args.quiet:
                return
            if tty:
                print(f"\r{done}/{total} simulations", end="", file=sys.stderr, flush=True)
            elif done * 10 // total != (done - 1) * 10 // total:
                print(f"{done}/{total} simulations done", file=sys.stderr, flush=True)

        for future in as_completed(futures):
            batch = future.result()
            rows.extend(batch)
            done += len(batch)
            progress(done, len(jobs))
        if tty:
            print(file=sys.stderr)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    rows.sort(key=lambda r: (r["patient"], [label for label, _ in designs].index(r["design"])))
    summary = summarise(rows, designs, args.threshold)
    print(summary_table(summary, args.threshold))
    print(f"{len(rows)} simulations in {time.time() - started:.1f} s")
    if args.out:
        meta = {"seed": args.seed, "threshold_mm_per_year": args.threshold, "designs": dict(designs),
                "activities": [{"gait": g, "share": s} for g, s, _ in activities], "common": common}
        write_outputs(args.out, rows, summary, meta, designs, args.threshold)
        print(f"written: {os.path.join(args.out, 'population.csv')}, population.json, population.png")


if __name__ == "__main__":
    main()
