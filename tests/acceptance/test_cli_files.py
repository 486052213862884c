"""The CLI on files written by other tools: OpenSim's own writer (the `opensim` package), and
the VTK map read back by meshio."""
import os
import subprocess

import meshio
import numpy as np
import opensim as osim

from conftest import CLI, builtin_table, cli_summary, rel

FIGURES = [("volumetric_wear_mm3_per_year", "kang2008"), ("linear_wear_mm_per_year", "kang2008"), ("creep_mm",)]


def figure(summary, path):
    for key in path:
        summary = summary[key]
    return summary


def rotation(a, b, c):
    """Body-fixed Z-X-Y: Rz(a) Rx(b) Ry(c)."""
    ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
    rz = np.array([[ca, -sa, 0], [sa, ca, 0], [0, 0, 1]])
    rx = np.array([[1, 0, 0], [0, cb, -sb], [0, sb, cb]])
    ry = np.array([[cc, 0, sc], [0, 1, 0], [-sc, 0, cc]])
    return rz @ rx @ ry


def write_table(path, times, columns, in_degrees=None):
    table = osim.TimeSeriesTable()
    table.setColumnLabels(list(columns))
    for k, t in enumerate(times):
        table.appendRow(float(t), osim.RowVector([float(columns[c][k]) for c in columns]))
    if in_degrees is not None:
        table.addTableMetaDataString("inDegrees", "yes" if in_degrees else "no")
    osim.STOFileAdapter.write(table, str(path))


def test_opensim_files_give_the_builtin_figures(fmu, tmp_path):
    cycle = builtin_table(fmu)  # loads in N (drive, pelvis frame), angles in rad, at 1 ms
    pelvis = np.radians([8.0, -4.0, 3.0])  # tilt, list, rotation: a tilted pelvis in ground
    r_pelvis = rotation(*pelvis)
    motion = {
        "pelvis_tilt": np.full(len(cycle), np.degrees(pelvis[0])),
        "pelvis_list": np.full(len(cycle), np.degrees(pelvis[1])),
        "pelvis_rotation": np.full(len(cycle), np.degrees(pelvis[2])),
        "hip_flexion_r": np.degrees(cycle["hip_flexion"]),
        "hip_adduction_r": np.degrees(cycle["hip_adduction"]),
        "hip_rotation_r": np.degrees(cycle["hip_rotation"]),
    }
    write_table(tmp_path / "ik.mot", cycle["time"], motion, in_degrees=True)
    # The JointReaction on the femur (the negated drive), in ground, on a 2 ms time base.
    every = slice(None, None, 2)
    drive = np.stack([cycle["hip_force_x"], cycle["hip_force_y"], cycle["hip_force_z"]])[:, every]
    ground = -(r_pelvis @ drive)
    names = [f"hip_r_on_femur_r_in_ground_f{a}" for a in "xyz"]
    write_table(tmp_path / "jr.sto", cycle["time"][every], dict(zip(names, ground)))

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

    # A missing column is one clear sentence and exit status 2.
    bad = subprocess.run([CLI, "simulate", "--motion", str(tmp_path / "ik.mot"), "--forces", str(tmp_path / "jr.sto")],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "hip_r_on_femur_r_in_femur_r_fx" in bad.stderr and "jr.sto" in bad.stderr, bad.stderr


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
