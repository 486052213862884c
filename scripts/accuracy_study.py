#!/usr/bin/env python3
"""The accuracy study of docs/accuracy.md: converged reference figures, the discretisation
error against mesh resolution and wear sample interval, and the check of `accuracy`.

    python3 scripts/accuracy_study.py reference   # docs/accuracy/reference.json (about 15 min,
                                                  # and 15 minutes for the ten-year case;
                                                  # --cases A,B: only those cases again)
    python3 scripts/accuracy_study.py errors      # docs/accuracy/errors.json: error against grid
    python3 scripts/accuracy_study.py check       # every case at accuracy 1e-3 and 1e-4
                                                  # (--targets 3e-3,1e-2: other targets)
    python3 scripts/accuracy_study.py plot        # docs/accuracy.png, error against cost

Each run is `hipwear simulate --json --quiet` with `--set` options; results are cached in
target/accuracy/runs.json so that a step can be repeated without running its grids again
(`--fresh` ignores the cache). The reference of a figure is its value at rho 720 and
dt_w 2.5e-5 s plus a Richardson correction from rho 360 and from dt_w 5e-5 s (the order of
each axis taken as 2, the order the error model of docs/accuracy.md assumes; the size of the
correction is kept as the reference's uncertainty). The ten-year case takes rho 720 and dt_w 1e-4 s, corrected from rho 360 and from
dt_w 2e-4 s: each of its surface updates simulates a cycle on that grid.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HIPWEAR = os.environ.get("HIPWEAR", os.path.join(ROOT, "target", "release", "hipwear"))
CACHE = os.environ.get("HIPWEAR_STUDY_CACHE", os.path.join(ROOT, "target", "accuracy", "runs.json"))
OUT = os.path.join(ROOT, "docs", "accuracy")

# The summary figures the accuracy target covers: relative errors. The PMO angle is an angle
# (its error is given in degrees), the peak load an input, not a result of the grid.
FIGURES = [
    ("linear_wear_mm_per_year", "kang2008"),
    ("linear_wear_mm_per_year", "kang2009"),
    ("volumetric_wear_mm3_per_year", "kang2008"),
    ("volumetric_wear_mm3_per_year", "kang2009"),
    ("creep_mm", None),
    ("total_penetration_mm", None),
    ("cross_shear_ratio", None),
    ("wear_factor_mm3_per_Nm", None),
    ("mean_pressure_max_MPa", None),
    ("peak_contact_pressure_MPa", None),
    ("max_sliding_distance_mm", None),
    ("contact_path_length_mm", None),
    ("contact_radius_min_mm", None),
    ("contact_radius_max_mm", None),
]

FINE_RHO, FINE_DT = 720, 2.5e-5
REFERENCE_UNCERTAINTY = 1e-4  # the finest target `check` runs by default
MESH_SEQUENCE = [30, 45, 60, 90, 120, 180, 360]  # at dt_w 5e-5 s, against rho 720
TIME_SEQUENCE = [2e-3, 1.4e-3, 1e-3, 7e-4, 5e-4, 3.5e-4, 2.5e-4, 1e-4]  # at rho 360, against 5e-5 s


def fast_heel_strike_gait():
    """The builtin cycle with its loading response three times as fast: [0, 0.2] s of the
    1.1 s cycle is played in [0, 0.0667] s and the rest stretched to keep the period."""
    path = os.path.join(ROOT, "target", "accuracy", "fast_heel_strike.csv")
    if os.path.exists(path):
        return path
    rows = subprocess.run([HIPWEAR, "cycle", "builtin_walking"], check=True, capture_output=True,
                          text=True).stdout.splitlines()
    head, body = rows[0], [r.split(",") for r in rows[1:]]
    period, knee, fast = 1.1, 0.2, 0.2 / 3.0
    out = [head]
    for r in body:
        t = float(r[0])
        if t > period:
            continue
        w = t * fast / knee if t <= knee else fast + (t - knee) * (period - fast) / (period - knee)
        out.append(",".join([f"{w:.6f}"] + r[1:]))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
    return path


def cases():
    """name -> the simulate arguments of the case (besides the grid)."""
    c = {}
    for d in (22, 28, 32, 36):
        c[f"table4_head{d}mm"] = ["--set", f"head_diameter={d}mm"]
    for cl in (20, 40, 100, 200):
        c[f"table5_clearance{cl}um"] = ["--set", f"radial_clearance={cl}um"]
    for d in (22, 40):
        for cl in (20, 300):
            c[f"head{d}mm_clearance{cl}um"] = ["--set", f"head_diameter={d}mm", "--set", f"radial_clearance={cl}um"]
    c["edge_loading_65_25deg"] = ["--set", "cup_inclination=65deg", "--set", "cup_anteversion=25deg"]
    c["edge_loading_70_40deg"] = ["--set", "cup_inclination=70deg", "--set", "cup_anteversion=40deg"]
    c["fast_heel_strike"] = ["--gait", fast_heel_strike_gait()]
    c["ten_years_updated"] = ["--set", "service_years=10", "--set", "geometry_update_cycles=250000"]
    return c


def load_cache(fresh):
    if fresh or not os.path.exists(CACHE):
        return {}
    with open(CACHE) as f:
        return json.load(f)


def save_cache(cache):
    os.makedirs(os.path.dirname(CACHE), exist_ok=True)
    tmp = CACHE + ".tmp"
    with open(tmp, "w") as f:
        json.dump(cache, f)
    os.replace(tmp, CACHE)


def run(cache, name, args, grid):
    """The summary of case `name` on `grid`: {"rho": R, "dt": DT} or {"accuracy": A}."""
    # The case's arguments are part of the key, so that a case defined anew runs anew.
    key = f"{name}|" + "|".join(f"{k}={v}" for k, v in sorted(grid.items())) + "|args=" + " ".join(args)
    if key in cache:
        return cache[key]
    sets = []
    if "rho" in grid:
        sets += ["--set", f"mesh_resolution={grid['rho']}", "--set", f"wear_sample_interval={grid['dt']}"]
    if "accuracy" in grid:
        sets += ["--set", f"accuracy={grid['accuracy']}"]
    cmd = [HIPWEAR, "simulate", "--json", "--quiet"] + args + sets
    start = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if p.returncode != 0:
        sys.exit(f"accuracy_study: {' '.join(cmd)} failed (exit {p.returncode}): {p.stderr.strip()}")
    s = json.loads(p.stdout)
    s["process_s"] = wall
    s.pop("strides", None)
    cache[key] = s
    save_cache(cache)
    print(f"  {name:28s} {grid}  {s['run_time_s']:.3f} s", file=sys.stderr)
    return s


def value(s, figure):
    key, law = figure
    v = s[key]
    return v[law] if law else v


def label(figure):
    key, law = figure
    return f"{key}[{law}]" if law else key


def multiyear_values(s):
    """The last year's figures of a multi-year run, by figure label."""
    last = s["yearly"][-1]
    return {k: v for k, v in last.items()
            if k not in ("year", "update_gain") and isinstance(v, (int, float)) and not isinstance(v, bool)}


def reference_grid(cache, name, args):
    """The finest grid of a case: rho 720 and 2.5e-5 s, rho 1440 where the grid the case gets at
    accuracy 1e-4 is finer than rho 720 (so that the check compares it with a finer one), and
    rho 720 and 1e-4 s for the ten-year run, whose 53 surface updates each simulate a cycle on
    that grid."""
    if name == "ten_years_updated":
        return FINE_RHO, 1e-4
    chosen = run(cache, name, args, {"accuracy": 1e-4})["parameters"]["mesh_resolution"]
    return (2 * FINE_RHO if chosen > FINE_RHO else FINE_RHO), FINE_DT


def case_values(s):
    """Every figure of a run that has a reference: the summary figures and, for a multi-year
    run, its last year's."""
    vals = {label(fig): value(s, fig) for fig in FIGURES}
    if "yearly" in s:
        vals.update({f"year{len(s['yearly'])}.{k}": v for k, v in multiyear_values(s).items()})
    return vals


def reference_figures(cache, name, args, rho, dt):
    """Every figure of case `name` from its runs at (rho, dt), (rho, 2 dt) and (rho / 2, dt):
    {label: {"value", "uncertainty", "fine"}}."""
    fine = case_values(run(cache, name, args, {"rho": rho, "dt": dt}))
    coarse_time = case_values(run(cache, name, args, {"rho": rho, "dt": 2 * dt}))
    coarse_mesh = case_values(run(cache, name, args, {"rho": rho // 2, "dt": dt}))
    figs = {}
    for k, f in fine.items():
        by_mesh = (f - coarse_mesh[k]) / 3.0
        by_time = (f - coarse_time[k]) / 3.0
        figs[k] = {"value": f + by_mesh + by_time, "uncertainty": abs(by_mesh) + abs(by_time), "fine": f}
    return figs


def largest_relative_uncertainty(figs):
    return max(f["uncertainty"] / abs(f["value"]) for f in figs.values() if f["value"] != 0)


def reference(cache, only=None):
    """Writes reference.json: every case, or the cases named in `only` (the others keep their
    committed entries). A single-cycle case whose figures are uncertain by more than the finest
    target the check runs (1e-4) takes its reference again on a mesh twice as fine, up to 1440."""
    out = read_reference() if only else {"cases": {}}
    for name, args in cases().items():
        if only and name not in only:
            continue
        rho, dt = reference_grid(cache, name, args)
        figs = reference_figures(cache, name, args, rho, dt)
        while (name != "ten_years_updated" and rho < 2 * FINE_RHO
               and largest_relative_uncertainty(figs) > REFERENCE_UNCERTAINTY):
            rho *= 2
            figs = reference_figures(cache, name, args, rho, dt)
        out["cases"][name] = {"args": [a.replace(ROOT + "/", "") for a in args], "figures": figs,
                              "grid": {"mesh_resolution": rho, "wear_sample_interval": dt},
                              "fine_run_time_s": run(cache, name, args, {"rho": rho, "dt": dt})["run_time_s"]}
    os.makedirs(OUT, exist_ok=True)
    write_json(os.path.join(OUT, "reference.json"), out)
    worst = max((f["uncertainty"] / abs(f["value"]), c, k) for c, v in out["cases"].items()
                for k, f in v["figures"].items() if f["value"] != 0)
    print(f"largest relative uncertainty of a reference figure: {worst[0]:.1e} ({worst[1]}, {worst[2]})")


def write_json(path, obj):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(obj, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(tmp, path)


def relative_errors(s, ref):
    errs = {}
    for k, v in case_values(s).items():
        r = ref["figures"].get(k)
        if r and r["value"] != 0:
            errs[k] = abs(v - r["value"]) / abs(r["value"])
    return errs


def errors(cache):
    """Error of every figure against the grid, one axis at a time, for the error model."""
    out = {}
    for name, args in cases().items():
        if name == "ten_years_updated":
            continue  # its one-year figures are the default case's; its years are checked in `check`
        fine_m = run(cache, name, args, {"rho": FINE_RHO, "dt": 5e-5})
        fine_t = run(cache, name, args, {"rho": 360, "dt": 5e-5})
        mesh, tim = {}, {}
        for rho in MESH_SEQUENCE:
            mesh[rho] = max(relative_to(run(cache, name, args, {"rho": rho, "dt": 5e-5}), fine_m).values())
        for dt in TIME_SEQUENCE:
            tim[dt] = max(relative_to(run(cache, name, args, {"rho": 360, "dt": dt}), fine_t).values())
        # Every figure's largest error, which `accuracy_fit.py` fits the constants to.
        out[name] = {"mesh": mesh, "time": tim}
    write_json(os.path.join(OUT, "errors.json"), out)


def relative_to(s, base):
    b = case_values(base)
    return {k: abs(v - b[k]) / abs(b[k]) for k, v in case_values(s).items() if b.get(k)}


def read_reference():
    with open(os.path.join(OUT, "reference.json")) as f:
        return json.load(f)


def check(cache, targets=(1e-3, 1e-4)):
    ref = read_reference()
    rows, worst, years = [], {}, {}
    for name, args in cases().items():
        for target in targets:
            s = run(cache, name, args, {"accuracy": target})
            finest = ref["cases"][name]["grid"]["mesh_resolution"]
            if s["parameters"]["mesh_resolution"] >= finest:
                sys.exit(f"accuracy_study: {name} at accuracy {target:g} runs on rho "
                         f"{s['parameters']['mesh_resolution']}, not below its reference's {finest}: run "
                         "`reference` again, whose grid follows the rule's")
            errs = relative_errors(s, ref["cases"][name])
            k = max(errs, key=errs.get)
            ratio = errs[k] / target
            worst[target] = max(worst.get(target, (0, "", "")), (ratio, name, k))
            p = s["parameters"]
            rows.append((name, target, p["mesh_resolution"], p["wear_sample_interval"], s["run_time_s"],
                         errs[k], k, ratio))
            if "yearly" in s:
                years[(name, target, p["mesh_resolution"])] = {k: e for k, e in errs.items() if k.startswith("year")}
    print("| case | accuracy | rho | dt_w s | run_time_s | largest error | figure | error/target |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r[0]} | {r[1]:g} | {r[2]} | {r[3]:.3g} | {r[4]:.3f} | {r[5]:.1e} | {r[6]} | {r[7]:.2f} |")
    for t, w in worst.items():
        print(f"accuracy {t:g}: worst error/target {w[0]:.2f} ({w[1]}, {w[2]})")
    # The last year's figures of each multi-year case, each against its reference.
    for case in dict.fromkeys(name for name, _, _ in years):
        rows = [(target, rho, errs) for (name, target, rho), errs in years.items() if name == case]
        labels = sorted(rows[0][2])
        print(f"\n{case}, the last year's figures: relative error against the reference")
        print("| accuracy | rho | " + " | ".join(l.split(".", 1)[1] for l in labels) + " |")
        print("|---|---|" + "---|" * len(labels))
        for target, rho, errs in rows:
            print(f"| {target:g} | {rho} | " + " | ".join(f"{errs[l]:.1e}" for l in labels) + " |")
    return all(w[0] <= 1.0 for w in worst.values())


def plot(cache):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ref = read_reference()
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for name, args in cases().items():
        pts = []
        for key, s in cache.items():
            if not key.startswith(name + "|") or "rho=" not in key:
                continue
            e = max(relative_errors(s, ref["cases"][name]).values())
            if e > 0:
                pts.append((s["run_time_s"], e))
        for key, s in cache.items():
            if key.startswith((f"{name}|accuracy=0.001|", f"{name}|accuracy=0.0001|")):
                e = max(relative_errors(s, ref["cases"][name]).values())
                ax.scatter([s["run_time_s"]], [max(e, 1e-8)], marker="*", s=60, color="black", zorder=3)
        if pts:
            pts.sort()
            ax.scatter(*zip(*pts), s=8, alpha=0.5, label=name)
    for t in (1e-3, 1e-4):
        ax.axhline(t, color="grey", lw=0.8, ls="--")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("run time of one simulate, s (run_time_s)")
    ax.set_ylabel("largest relative error of a summary figure, 1")
    ax.set_title("Error against cost: every grid of the study (dots), accuracy 1e-3 and 1e-4 (stars)")
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(ROOT, "docs", "accuracy.png"), dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("step", choices=["reference", "errors", "check", "plot"])
    ap.add_argument("--fresh", action="store_true", help="ignore the cached runs")
    ap.add_argument("--targets", default="1e-3,1e-4", metavar="A,B,...",
                    help="the accuracies `check` runs (default 1e-3,1e-4)")
    ap.add_argument("--cases", metavar="A,B,...",
                    help="`reference` only: the cases to compute again (the others keep their committed entries)")
    a = ap.parse_args()
    try:
        targets = tuple(float(t) for t in a.targets.split(","))
    except ValueError:
        sys.exit(f"accuracy_study: --targets {a.targets} must be numbers separated by commas, e.g. 3e-3,1e-2")
    if not os.access(HIPWEAR, os.X_OK):
        sys.exit(f"accuracy_study: {HIPWEAR} not found; run `cargo build --release` first")
    cache = load_cache(a.fresh)
    only = set(a.cases.split(",")) if a.cases else None
    if only and (a.step != "reference" or not only <= set(cases())):
        sys.exit(f"accuracy_study: --cases takes the step `reference` and names among {', '.join(cases())}")
    if a.step == "reference":
        reference(cache, only)
    elif a.step == "errors":
        errors(cache)
    elif a.step == "check":
        sys.exit(0 if check(cache, targets) else 1)
    else:
        plot(cache)


if __name__ == "__main__":
    main()
