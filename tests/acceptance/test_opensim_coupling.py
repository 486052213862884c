"""examples/opensim_to_hipwear.py: OpenSim files written by OpenSim's own writer from the
builtin cycle drive the FMU step by step and give the CLI's figures within 1%."""
import json
import os
import subprocess
import sys

from conftest import CLI, GROUND_COLUMNS, ROOT, builtin_table, cli_summary, rel, write_builtin_as_opensim, write_table

EXAMPLE = os.path.join(ROOT, "examples", "opensim_to_hipwear.py")
sys.path.insert(0, os.path.join(ROOT, "examples"))
from hipwear_fmu import InputError  # noqa: E402
from opensim_to_hipwear import force_meaning  # noqa: E402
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


def test_a_raw_trial_needs_no_force_options(fmu, tmp_path):
    # The names `hip_r_on_femur_r_in_ground_f*` say side, frame and body: the same inputs as
    # the options spelled out, so the same figures to the last digit, and the CLI's.
    motion, forces = write_builtin_as_opensim(fmu, tmp_path)
    told = example(tmp_path, "--fmu", fmu, "--motion", motion, "--forces", forces)
    spelled = example(tmp_path, "--fmu", fmu, "--motion", motion, "--forces", forces,
                      "--force-columns", ",".join(GROUND_COLUMNS), "--force-frame", "ground", "--force-on", "femur",
                      "--side", "right")
    assert told == spelled
    files = cli("--motion", motion, "--forces", forces)
    for key in KEYS:
        assert rel(told[key[0]], figure(files, key)) < 0.01, key


def refused(fmu, tmp_path, motion, forces, *args):
    """The example's one-line refusal of a run; nothing written."""
    out = subprocess.run([sys.executable, EXAMPLE, "--fmu", fmu, "--motion", str(motion), "--forces", str(forces),
                          "--out", str(tmp_path / "plot.png"), *args], capture_output=True, text=True)
    assert out.returncode == 2, out.stderr
    assert len(out.stderr.strip().splitlines()) == 1, out.stderr
    assert not (tmp_path / "plot.png").exists()
    return out.stderr


def test_an_option_the_column_names_contradict_is_refused(fmu, tmp_path):
    motion, forces = write_builtin_as_opensim(fmu, tmp_path)
    text = refused(fmu, tmp_path, motion, forces, "--force-frame", "femur")
    assert "`--force-frame femur` contradicts the force columns hip_r_on_femur_r_in_ground_fx" in text, text
    assert "expressed in the ground frame" in text, text
    text = refused(fmu, tmp_path, motion, forces, "--side", "left")
    assert "`--side left` contradicts the force columns hip_r_on_femur_r_in_ground_fx, _fy, _fz" in text, text


def test_a_missing_column_is_one_sentence(fmu, tmp_path):
    motion, forces = write_builtin_as_opensim(fmu, tmp_path)
    named = [c.replace("ground", "femur_r") for c in GROUND_COLUMNS]
    text = refused(fmu, tmp_path, motion, forces, "--force-columns", ",".join(named))
    assert "jr.sto: no column `hip_r_on_femur_r_in_femur_r_fx`" in text, text
    assert "hip_r_on_femur_r_in_ground_fx" in text, text  # the columns the file has


def test_the_force_columns_and_their_meaning_are_read_as_the_cli_reads_them():
    femur = [f"hip_r_on_femur_r_in_femur_r_f{a}" for a in "xyz"]
    pelvis_left = [f"hip_l_on_pelvis_in_pelvis_f{a}" for a in "xyz"]
    moments = [f"hip_r_on_femur_r_in_ground_m{a}" for a in "xyz"]
    assert force_meaning(["time", *GROUND_COLUMNS, *moments], "jr.sto", None, None, None, None) == \
        ("right", GROUND_COLUMNS, "ground", "femur")
    assert force_meaning(pelvis_left, "jr.sto", None, None, None, None) == ("left", pelvis_left, "pelvis", "pelvis")
    # Several reactions: the femur-frame one on the femur, as OpenSim's default.
    assert force_meaning([*GROUND_COLUMNS, *femur], "jr.sto", None, None, None, None)[1] == femur
    # The side chooses among both hips' reactions.
    assert force_meaning([*GROUND_COLUMNS, *pelvis_left], "jr.sto", "left", None, None, None)[1] == pelvis_left
    # One hip's reaction on both bodies (apply_on_bodies parent and child): the one on the femur;
    # of both hips', the one of the hip the motion has.
    on_pelvis = [f"hip_r_on_pelvis_in_ground_f{a}" for a in "xyz"]
    assert force_meaning([*on_pelvis, *GROUND_COLUMNS], "jr.sto", None, None, None, None)[1] == GROUND_COLUMNS
    left_on_femur = [f"hip_l_on_femur_l_in_ground_f{a}" for a in "xyz"]
    right_motion = ["time", "hip_flexion_r", "hip_adduction_r", "hip_rotation_r"]
    assert force_meaning([*on_pelvis, *GROUND_COLUMNS, *left_on_femur], "jr.sto", None, None, None, None,
                         right_motion)[1] == GROUND_COLUMNS
    # Names that say nothing: the options, else right, femur, femur.
    drive = ["Fx", "Fy", "Fz"]
    assert force_meaning(drive, "f.sto", None, drive, None, None) == ("right", drive, "femur", "femur")
    assert force_meaning(drive, "f.sto", "left", drive, "pelvis", "pelvis") == ("left", drive, "pelvis", "pelvis")
    for labels, options, words in [
        ([*GROUND_COLUMNS, *pelvis_left], (None, None, None, None), "has 2 hip joint reactions"),
        (drive, (None, None, None, None), "no hip joint reaction columns (JOINT_on_BODY_in_FRAME_fx"),
        (GROUND_COLUMNS, (None, moments, None, None), "is a moment column"),
        (GROUND_COLUMNS, (None, None, None, "pelvis"), "`--force-on pelvis` contradicts"),
        (pelvis_left, ("right", None, None, None), "`--side right` contradicts the force columns hip_l_on_pelvis"),
    ]:
        try:
            force_meaning(labels, "jr.sto", *options)
        except InputError as e:
            assert words in str(e) and str(e).startswith("jr.sto: "), (labels, options, str(e))
        else:
            raise AssertionError(f"{labels} {options} was not refused")
