"""examples/opensim_to_hipwear.py: OpenSim files written by OpenSim's own writer from the
builtin cycle drive the FMU step by step and give the CLI's figures within 1%."""
import json
import os
import subprocess
import sys

from conftest import CLI, GROUND_COLUMNS, ROOT, builtin_table, cli_summary, rel, write_builtin_as_opensim, write_table

EXAMPLE = os.path.join(ROOT, "examples", "opensim_to_hipwear.py")
KEYS = [("linear_wear_mm_per_year", "kang2008"), ("volumetric_wear_mm3_per_year", "kang2008"), ("creep_mm",)]


def figure(summary, path):
    for key in path:
        summary = summary[key]
    return summary


def example(tmp_path, *args):
    out = subprocess.run([sys.executable, EXAMPLE, "--set", "mesh_resolution=90", "--out", str(tmp_path / "plot.png"),
                          "--json", str(tmp_path / "summary.json"), *args], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    with open(tmp_path / "summary.json") as f:
        return json.load(f)


def cli(*args):
    out = subprocess.run([CLI, "simulate", "--json", "--set", "mesh_resolution=90", *args], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def test_ground_frame_joint_reaction_gives_the_cli_figures(fmu, tmp_path):
    motion, forces = write_builtin_as_opensim(fmu, tmp_path)
    frame = ["--force-columns", ",".join(GROUND_COLUMNS), "--force-frame", "ground", "--force-on", "femur"]
    result = example(tmp_path, "--fmu", fmu, "--motion", motion, "--forces", forces, *frame)
    builtin = cli_summary("mesh_resolution=90")
    files = cli("--motion", motion, "--forces", forces, *frame)
    for key in KEYS:
        assert rel(result[key[0]], figure(builtin, key)) < 0.01, key
        assert rel(result[key[0]], figure(files, key)) < 0.01, key
    assert result["edge_loading"] is False
    assert os.path.getsize(tmp_path / "plot.png") > 10_000


def test_a_left_hip_drive_in_the_pelvis_frame_is_the_mirrored_right(fmu, tmp_path):
    # Mirroring Z -> -Z (docs/model.md section 1): the pelvis-frame drive's z component changes sign;
    # OpenSim's left-hip coordinates are anatomical, so the angles are the right hip's.
    cycle = builtin_table(fmu)
    motion, forces = tmp_path / "left.mot", tmp_path / "left.sto"
    write_table(motion, cycle["time"], {
        "hip_flexion_l": cycle["hip_flexion"],
        "hip_adduction_l": cycle["hip_adduction"],
        "hip_rotation_l": cycle["hip_rotation"],
    }, in_degrees=False)
    names = [f"drive_{a}" for a in "xyz"]
    write_table(forces, cycle["time"], dict(zip(names, [cycle["hip_force_x"], cycle["hip_force_y"], -cycle["hip_force_z"]])))
    frame = ["--force-columns", ",".join(names), "--force-frame", "pelvis", "--force-on", "pelvis"]
    result = example(tmp_path, "--fmu", fmu, "--motion", str(motion), "--forces", str(forces), "--side", "left", *frame)
    builtin = cli_summary("mesh_resolution=90")
    files = cli("--motion", str(motion), "--forces", str(forces), "--set", "side=left", *frame)
    for key in KEYS:
        assert rel(result[key[0]], figure(builtin, key)) < 0.01, key
        assert rel(result[key[0]], figure(files, key)) < 0.01, key


def test_a_missing_column_is_one_sentence(fmu, tmp_path):
    motion, forces = write_builtin_as_opensim(fmu, tmp_path)
    out = subprocess.run([sys.executable, EXAMPLE, "--fmu", fmu, "--motion", motion, "--forces", forces,
                          "--out", str(tmp_path / "plot.png")], capture_output=True, text=True)
    assert out.returncode != 0
    assert "jr.sto: no column `hip_r_on_femur_r_in_femur_r_fx`" in out.stderr, out.stderr
    assert len(out.stderr.strip().splitlines()) == 1, out.stderr
    assert not (tmp_path / "plot.png").exists()
