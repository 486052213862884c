#!/usr/bin/env python3
"""The constants of the error model (src/params/grid.rs, docs/accuracy.md) from the errors
that `scripts/accuracy_study.py errors` measured: for each case, the largest relative error of
a summary figure against the mesh step and against the sample interval, scaled by the
design's reference patch radius `a` (the elastic-foundation contact radius at one body
weight, Eq. 15 and Eq. 26, computed here on its own from docs/model.md's formulas).

    python3 scripts/accuracy_fit.py                 # the committed docs/accuracy/errors.json
    python3 scripts/accuracy_fit.py ERRORS.json     # another `errors` output

Prints, per case, `a`, the largest `e (a/h)^2` over the meshes with `h/a` below 0.06 and the
largest `e / dt_w^2` over the intervals the grid rule can choose (up to 3.9e-4 s) and over all
of them, among the figures above the noise floor (1e-6), then the
largest of each over all cases: `C_MESH` and `C_TIME` of src/params/grid.rs.
"""
import json
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import accuracy_study as study  # noqa: E402

BW = 85.0 * 9.81
NOISE = 1e-6
#: The longest interval the grid rule chooses, s (`CHOSEN_INTERVAL_RANGE` of src/params/grid.rs).
LONGEST_CHOSEN = 3.9e-4


def design(args):
    p = {"head_diameter": 0.028, "radial_clearance": 80e-6, "liner_thickness": 0.008,
         "liner_youngs_modulus": 0.5e9, "liner_poisson_ratio": 0.4}
    units = {"mm": 1e-3, "um": 1e-6}
    for i, a in enumerate(args):
        if args[i - 1] == "--set" and "=" in a:
            k, v = a.split("=")
            if k in p:
                for u, f in units.items():
                    if v.endswith(u):
                        p[k] = float(v[:-len(u)]) * f
    return p


def patch_radius(p, force):
    """Contact radius a = R_c sin psi_max at the penetration where H(delta) = force."""
    r = p["head_diameter"] / 2
    c = p["radial_clearance"]
    big_r = r + c
    nu, e_mod = p["liner_poisson_ratio"], p["liner_youngs_modulus"]
    k = (1 - nu) * e_mod / ((1 + nu) * (1 - 2 * nu)) / p["liner_thickness"]

    def eps(d):
        return d * (2 * r - d) / (2 * big_r * (c + d))

    def h(d):
        # Eq. 15 by quadrature over the patch: 2 pi R_c^2 int k S(psi) cos(psi) sin(psi) dpsi,
        # S = sqrt(R_h^2 - e^2 sin^2 psi) - e cos psi... in the cup's own form: compression
        # of the spring at angle psi, S = R_h' - R_c with R_h' the head surface distance.
        e = c + d
        psi_max = math.acos(1 - eps(d))
        n = 2000
        total = 0.0
        for i in range(n):
            psi = (i + 0.5) * psi_max / n
            s = e * math.cos(psi) + math.sqrt(r * r - (e * math.sin(psi)) ** 2) - big_r
            total += max(s, 0.0) * math.cos(psi) * math.sin(psi)
        return 2 * math.pi * k * big_r * big_r * total * psi_max / n

    lo, hi = 0.0, 1e-6
    while h(hi) < force:
        hi *= 2
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if h(mid) < force else (lo, mid)
    e_ = eps(0.5 * (lo + hi))
    return big_r * math.sqrt(e_ * (2 - e_)), big_r


def read_errors(path):
    """Per case, the largest error of a figure per mesh and per interval, from an
    `errors` output (docs/accuracy/errors.json)."""
    with open(path) as f:
        errors = json.load(f)
    missing = [name for name, e in errors.items() if "mesh" not in e or "time" not in e]
    if missing:
        sys.exit(f"accuracy_fit: {path} has no errors per mesh and interval for {', '.join(missing)}; "
                 "run `python3 scripts/accuracy_study.py errors` again")
    return {name: ({int(r): v for r, v in e["mesh"].items()}, {float(d): v for d, v in e["time"].items()})
            for name, e in errors.items()}


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "docs", "accuracy", "errors.json")
    if not os.path.exists(path):
        sys.exit(f"accuracy_fit: {path} not found; `python3 scripts/accuracy_study.py errors` writes it")
    errors = read_errors(path)
    worst_m, worst_t, worst_all = (0, ""), (0, ""), (0, "")
    print(f"{'case':28s} {'a mm':>6s} {'C_mesh':>8s} {'C_time 1/s^2':>12s} {'all dt_w':>9s}")
    for name, args in study.cases().items():
        if name not in errors:
            continue
        mesh, times = errors[name]
        a, big_r = patch_radius(design(args), BW)
        cm = ct = ct_all = 0.0
        for rho, e in mesh.items():
            h = math.pi * big_r / rho
            if e > NOISE and h / a < 0.06:
                cm = max(cm, e * (a / h) ** 2)
        for dt, e in times.items():
            if e > NOISE:
                ct_all = max(ct_all, e / dt ** 2)
                if dt <= LONGEST_CHOSEN:
                    ct = max(ct, e / dt ** 2)
        print(f"{name:28s} {a * 1e3:6.2f} {cm:8.3g} {ct:12.4g} {ct_all:9.4g}")
        worst_m, worst_t = max(worst_m, (cm, name)), max(worst_t, (ct, name))
        worst_all = max(worst_all, (ct_all, name))
    print(f"largest C_mesh {worst_m[0]:.3g} ({worst_m[1]}), largest C_time {worst_t[0]:.3g} ({worst_t[1]}); "
          f"over every interval {worst_all[0]:.3g} ({worst_all[1]})")


if __name__ == "__main__":
    main()
