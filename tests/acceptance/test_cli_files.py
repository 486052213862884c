"""The CLI on files written by other tools: OpenSim's own writer (the `opensim` package), and
the VTK map read back by meshio."""
import os
import subprocess

import meshio
import numpy as np

from conftest import CLI, GROUND_COLUMNS, cli_summary, rel, write_builtin_as_opensim

FIGURES = [("volumetric_wear_mm3_per_year", "kang2008"), ("linear_wear_mm_per_year", "kang2008"), ("creep_mm",)]


def figure(summary, path):
    for key in path:
        summary = summary[key]
    return summary


def test_opensim_files_give_the_builtin_figures(fmu, tmp_path):
    write_builtin_as_opensim(fmu, tmp_path)
    names = GROUND_COLUMNS
    out = subprocess.run([CLI, "simulate", "--json", "--set", "mesh_resolution=90", "--motion", str(tmp_path / "ik.mot"),
                          "--forces", str(tmp_path / "jr.sto"), "--force-columns", ",".join(names),
                          "--force-frame", "ground", "--force-on", "femur"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    import json
    files = json.loads(out.stdout)
    builtin = cli_summary("mesh_resolution=90")
    for path in FIGURES:
        assert rel(figure(files, path), figure(builtin, path)) < 0.005, path
    assert files["parameters"]["load_convention"] == "joint_reaction"

    # Without options the column names tell the frame and the body: the same figures.
    raw = subprocess.run([CLI, "simulate", "--json", "--set", "mesh_resolution=90", "--motion", str(tmp_path / "ik.mot"),
                          "--forces", str(tmp_path / "jr.sto")], capture_output=True, text=True)
    assert raw.returncode == 0, raw.stderr
    assert json.loads(raw.stdout)["linear_wear_mm_per_year"] == files["linear_wear_mm_per_year"]

    # A missing column is one clear sentence and exit status 2.
    bad = subprocess.run([CLI, "simulate", "--motion", str(tmp_path / "ik.mot"), "--forces", str(tmp_path / "jr.sto"),
                          "--force-columns", "hip_r_on_femur_r_in_femur_r_fx,b,c"], capture_output=True, text=True)
    assert bad.returncode == 2 and "hip_r_on_femur_r_in_femur_r_fx" in bad.stderr and "jr.sto" in bad.stderr, bad.stderr
    assert "closest names" in bad.stderr and len(bad.stderr.strip().splitlines()) == 1, bad.stderr


def test_maps_vtk_is_read_by_meshio(tmp_path):
    out = subprocess.run([CLI, "simulate", "--quiet", "--set", "mesh_resolution=45", "--out", str(tmp_path)],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    mesh = meshio.read(os.path.join(tmp_path, "maps.vtk"))
    cells = sum(len(block.data) for block in mesh.cells)
    assert cells == 23 * 90
    for field in ["wear_kang2008_mm_per_yr", "creep_mm", "total_penetration_mm", "mean_pressure_MPa", "area_mm2"]:
        values = np.concatenate(mesh.cell_data[field])
        assert len(values) == cells, field
    assert np.concatenate(mesh.cell_data["creep_mm"]).max() > 0.05
    radius = np.linalg.norm(mesh.points, axis=1)
    assert np.allclose(radius, 14.08, atol=1e-5)


def test_the_worn_surface_vtk_is_read_by_meshio(tmp_path):
    out = subprocess.run([CLI, "simulate", "--quiet", "--set", "mesh_resolution=45", "--set", "wear_sample_interval=1e-3",
                          "--set", "service_years=2", "--set", "geometry_update_cycles=500000", "--out", str(tmp_path)],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    import json
    with open(os.path.join(tmp_path, "summary.json")) as f:
        last = json.load(f)["yearly"][-1]
    mesh = meshio.read(os.path.join(tmp_path, "worn_surface.vtk"))
    cells = sum(len(block.data) for block in mesh.cells)
    assert cells == 23 * 90
    field = {name: np.concatenate(mesh.cell_data[name]) for name in
             ["wear_mm", "last_year_wear_mm", "creep_mm", "total_penetration_mm", "mean_pressure_MPa", "area_mm2"]}
    assert rel(field["total_penetration_mm"].max(), last["total_penetration_mm"]) < 1e-6
    # The year's largest mean pressure is the surface's, between the element centres: at
    # least the largest element's.
    assert field["mean_pressure_MPa"].max() <= last["mean_pressure_max_MPa"] * (1 + 1e-6)
    assert last["mean_pressure_max_MPa"] < 1.05 * field["mean_pressure_MPa"].max()
    volume = (field["last_year_wear_mm"] * field["area_mm2"]).sum()
    assert rel(volume, last["volumetric_wear_mm3"]) < 1e-5
    assert np.allclose(field["wear_mm"] + field["creep_mm"], field["total_penetration_mm"], rtol=1e-6, atol=1e-12)
