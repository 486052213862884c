#!/usr/bin/env python3
"""The default accuracy on designs outside the study of docs/accuracy.md: each design at
accuracy 1e-3 against the same design at rho 600 and dt_w 4e-5 s (whose own error the error
model puts below 6e-5), every figure of the study: the largest error, and
the Kang 2009 linear wear's on its own (its largest value lies on a jump of the element mean
pressure, docs/accuracy.md, "Maxima between the element centres").

    python3 scripts/accuracy_spot_check.py               # the designs below and 8 drawn patients
    python3 scripts/accuracy_spot_check.py --patients 0  # the designs only

The designs vary what the study's cases hold fixed (body mass, liner, cup opening, friction,
the sliding and cross-shear models, the side); the patients are drawn as
examples/population_study.py draws them (`--seed`).
"""
import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
sys.path.insert(0, os.path.join(ROOT, "examples"))
from accuracy_study import FIGURES, HIPWEAR, label, value  # noqa: E402

REFERENCE_GRID = ["--set", "mesh_resolution=600", "--set", "wear_sample_interval=4e-5"]

DESIGNS = {
    "150 kg, 22 mm at 150 um, cup 60/30 deg": "body_mass=150 head_diameter=22mm radial_clearance=150um "
                                              "cup_inclination=60deg cup_anteversion=30deg",
    "45 kg, 36 mm at 30 um, 5 mm liner, Kang 2009": "body_mass=45 head_diameter=36mm radial_clearance=30um "
                                                    "liner_thickness=5mm wear_law=kang2009",
    "contact-path sliding, global cross-shear": "sliding_model=contact_path cross_shear_model=global",
    "friction 0.1, left hip": "friction_coefficient=0.1 side=left",
    "4 mm liner at 1 GPa": "liner_thickness=4mm liner_youngs_modulus=1GPa",
    "40 mm head, 12 mm liner at 300 MPa": "liner_thickness=12mm liner_youngs_modulus=300MPa head_diameter=40mm",
    "45 kg, 120 um, cup 30/0 deg": "body_mass=45 radial_clearance=120um cup_inclination=30deg cup_anteversion=0deg",
    "cup opening 80 deg at 55 deg": "cup_opening_angle=80deg cup_inclination=55deg",
    "32 mm at 50 um, friction 0.05": "head_diameter=32mm radial_clearance=50um friction_coefficient=0.05",
    "110 kg, 36 mm at 100 um, cup 50/20 deg": "head_diameter=36mm radial_clearance=100um cup_inclination=50deg "
                                              "cup_anteversion=20deg body_mass=110",
}


def simulate(sets):
    run = subprocess.run([HIPWEAR, "simulate", "--json", "--quiet"] + sets, capture_output=True, text=True)
    if run.returncode != 0:
        raise SystemExit(f"accuracy_spot_check: {' '.join(sets)}: {run.stderr.strip()}")
    return json.loads(run.stdout)


def check(name, sets):
    chosen, reference = simulate(sets), simulate(sets + REFERENCE_GRID)
    errors = {}
    for fig in FIGURES:
        ref = value(reference, fig)
        errors[label(fig)] = abs(value(chosen, fig) - ref) / abs(ref) if ref else 0.0
    largest = max((e, k) for k, e in errors.items())
    kang2009 = errors["linear_wear_mm_per_year[kang2009]"]
    print(f"| {name} | {chosen['parameters']['mesh_resolution']} | {'yes' if chosen['edge_loading'] else 'no'} "
          f"| {largest[0]:.1e} ({largest[1]}) | {kang2009:.1e} |", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--patients", type=int, default=8, help="drawn patients besides the designs (default 8)")
    parser.add_argument("--seed", type=int, default=7, help="seed of the draws (default 7)")
    args = parser.parse_args()
    print("| design | rho | edge loading | largest error | Kang 2009 linear wear |")
    print("|---|---|---|---|---|")
    for name, text in DESIGNS.items():
        check(name, [x for kv in text.split() for x in ("--set", kv)])
    if args.patients > 0:
        import population_study

        for p in population_study.draw_patients(args.patients, args.seed):
            sets = [x for k in population_study.PATIENT_PARAMETERS for x in ("--set", f"{k}={p[k]!r}")]
            check(f"drawn patient {p['patient']} (seed {args.seed})", sets)


if __name__ == "__main__":
    main()
