"""The error model's constants (src/params/grid.rs) against the committed accuracy study
(docs/accuracy/errors.json, docs/accuracy.md): the rule's constants must bound what the study
measured, or the grid it chooses is not backed by it."""
import json
import os
import re
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def grid_constant(name):
    """`pub const NAME: f64 = VALUE;` of src/params/grid.rs."""
    with open(os.path.join(ROOT, "src", "params", "grid.rs")) as f:
        found = re.search(rf"pub const {name}: f64 = ([0-9.eE+-]+);", f.read())
    assert found, f"{name} not found in src/params/grid.rs"
    return float(found.group(1))


def test_the_rules_constants_bound_the_committed_study():
    out = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "accuracy_fit.py")],
                         capture_output=True, text=True, check=True).stdout
    last = out.strip().splitlines()[-1]
    found = re.match(r"largest C_mesh ([0-9.e+-]+) \((\w+)\), largest C_time ([0-9.e+-]+) \((\w+)\)", last)
    assert found, last
    c_mesh, c_time = float(found.group(1)), float(found.group(3))
    # Fifteen cases, each with a mesh term above the noise floor.
    rows = [line.split() for line in out.splitlines()[1:-1]]
    assert len(rows) == 15 and all(float(r[2]) > 0 for r in rows), out
    assert c_mesh <= grid_constant("C_MESH"), f"the study's largest e (a/h)^2 {c_mesh} is above C_MESH"
    # C_TIME is the study's largest over the intervals the rule chooses (docs/accuracy.md), to
    # the three digits the fit prints.
    assert c_time <= grid_constant("C_TIME") * 1.0005, f"the study's largest e / dt_w^2 {c_time} is above C_TIME"


def test_the_fit_names_a_missing_errors_file(tmp_path):
    missing = tmp_path / "errors.json"
    run = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "accuracy_fit.py"), str(missing)],
                         capture_output=True, text=True)
    assert run.returncode != 0 and str(missing) in run.stderr and "errors" in run.stderr, run.stderr


def test_the_committed_reference_can_judge_the_finest_target():
    """`check` compares runs at accuracy 1e-4 with docs/accuracy/reference.json: a reference
    figure must be known well inside that, here to a fifth of it."""
    with open(os.path.join(ROOT, "docs", "accuracy", "reference.json")) as f:
        cases = json.load(f)["cases"]
    assert len(cases) == 16
    worst = max((fig["uncertainty"] / abs(fig["value"]), case, label)
                for case, c in cases.items() for label, fig in c["figures"].items()
                if fig["value"] != 0)
    assert worst[0] <= 2e-5, f"the reference of {worst[2]} of {worst[1]} is uncertain by {worst[0]:.1e}"
