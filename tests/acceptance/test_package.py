"""The packaged file itself: zip layout, the library's dependencies and exports, the tools'
checks, and the README's FMPy example."""
import json
import os
import re
import subprocess
import sys
import zipfile

import pytest

from conftest import CLI, ROOT, write_noisy_gait_csv

ALLOWED = {"libc.so.6", "libm.so.6", "libgcc_s.so.1", "libpthread.so.0", "libdl.so.2", "ld-linux-x86-64.so.2"}
FUNCTIONS = """GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance SetupExperiment
EnterInitializationMode ExitInitializationMode Terminate Reset GetReal GetInteger GetBoolean
GetString SetReal SetInteger SetBoolean SetString GetFMUstate SetFMUstate FreeFMUstate
SerializedFMUstateSize SerializeFMUstate DeSerializeFMUstate GetDirectionalDerivative
SetRealInputDerivatives GetRealOutputDerivatives DoStep CancelStep GetStatus GetRealStatus
GetIntegerStatus GetBooleanStatus GetStringStatus""".split()


def test_the_zip_is_as_the_standard_asks(fmu):
    with zipfile.ZipFile(fmu) as z:
        infos = z.infolist()
        names = {i.filename for i in infos}
        assert {"modelDescription.xml", "binaries/linux64/hipwear.so", "binaries/win64/hipwear.dll",
                "resources/builtin_walking.csv", "documentation/index.html"} <= names
        for i in infos:
            assert "\\" not in i.filename and not i.filename.startswith("/")
            assert i.compress_type in (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED)
            assert (i.external_attr >> 28) != 0xA, f"{i.filename} is a link"
        with open(os.path.join(ROOT, "modelDescription", "modelDescription.xml"), "rb") as f:
            assert z.read("modelDescription.xml") == f.read()


def library(fmu, tmp_path):
    with zipfile.ZipFile(fmu) as z:
        z.extract("binaries/linux64/hipwear.so", tmp_path)
    return str(tmp_path / "binaries" / "linux64" / "hipwear.so")


def test_the_library_needs_only_the_c_runtime_and_exports_every_function(fmu, tmp_path):
    so = library(fmu, tmp_path)
    dynamic = subprocess.run(["readelf", "-d", so], check=True, capture_output=True, text=True).stdout
    needed = set(re.findall(r"\(NEEDED\)\s+Shared library: \[(.+?)\]", dynamic))
    assert needed and needed <= ALLOWED, needed - ALLOWED
    symbols = subprocess.run(["nm", "-D", "--defined-only", so], check=True, capture_output=True, text=True).stdout
    exported = set(re.findall(r" T (fmi2\w+)", symbols))
    assert exported == {"fmi2" + f for f in FUNCTIONS}, exported ^ {"fmi2" + f for f in FUNCTIONS}


def test_fmpy_sees_both_platforms_and_validates(fmu):
    from fmpy import supported_platforms
    from fmpy.validation import validate_fmu

    assert supported_platforms(fmu) == ["linux64", "win64"]
    assert validate_fmu(fmu) == []


def test_fmutool_check_reports_no_error(fmu):
    fmutool = os.path.join(os.path.dirname(sys.executable), "fmutool")
    out = subprocess.run([fmutool, "-input", fmu, "-check"], capture_output=True, text=True)
    text = out.stdout + out.stderr
    assert out.returncode == 0, text
    assert "ERROR" not in text.upper().replace("NO SEMANTIC ERROR", ""), text
    assert "compliant with FMI-2.0" in text, text


def test_the_readme_example_runs_and_plots(fmu, tmp_path):
    plot = tmp_path / "hip.png"
    out = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "drive_fmu.py"), "--fmu", fmu,
                          "--accuracy", "3e-3", "--out", str(plot)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "annual volumetric wear" in out.stdout
    assert plot.stat().st_size > 10_000


def test_the_readme_example_gives_the_clis_figures_on_a_gait_file(fmu, tmp_path):
    # The example hands the FMU the splines' pieces, as the CLI reads the file: no swing of the
    # head from inputs held over a step (docs/coupling.md), and the CLI's figures.
    gait = os.path.join(ROOT, "examples", "gait", "walking_10ms.csv")
    out = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "drive_fmu.py"), "--fmu", fmu,
                          "--gait", gait, "--accuracy", "3e-3", "--out", str(tmp_path / "hip.png")],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "warning" not in out.stderr, out.stderr
    cli = json.loads(subprocess.run([CLI, "simulate", "--gait", gait, "--json", "--quiet", "--set", "accuracy=3e-3"],
                                    capture_output=True, text=True, check=True).stdout)
    printed = dict(re.findall(r"^(annual volumetric wear|creep after one year) ([0-9.]+)", out.stdout, re.M))
    # Within 1e-4 of the CLI's, and the rounding of the printed figures (3 and 4 decimals).
    volume = cli["volumetric_wear_mm3_per_year"]["kang2008"]
    assert abs(float(printed["annual volumetric wear"]) - volume) < 1e-4 * volume + 5e-4, (printed, volume)
    assert abs(float(printed["creep after one year"]) - cli["creep_mm"]) < 1e-4 * cli["creep_mm"] + 5e-5


def test_the_readme_example_warns_of_noisy_hip_angles_unless_filtered(fmu, tmp_path):
    gait = write_noisy_gait_csv(tmp_path / "noisy.csv")
    for args, warned in (([], True), (["--lowpass-angles", "6"], False)):
        out = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "drive_fmu.py"), "--fmu", fmu,
                              "--gait", str(gait), "--accuracy", "3e-3", "--out", str(tmp_path / "hip.png"), *args],
                             capture_output=True, text=True)
        assert out.returncode == 0, out.stderr
        assert (f"drive_fmu: warning: {gait}: the hip angles carry" in out.stderr) == warned, out.stderr


@pytest.mark.parametrize("args, needle, status", [
    (["--out", "{tmp}/no/such/folder/hip.png"], "is not a folder that can be written", 2),
    (["--out", "{tmp}"], "is a folder; give the plot's file name", 2),
    (["--accuracy", "5", "--out", "{tmp}/hip.png"], "the FMU stopped the run: fmi2ExitInitializationMode: parameter `accuracy`", 2),
    (["--lowpass-angles", "-1", "--out", "{tmp}/hip.png"], "--lowpass-angles -1 Hz must lie between 0 and half", 2),
    (["--lowpass-forces", "600", "--out", "{tmp}/hip.png"], "--lowpass-forces 600 Hz must lie between 0 and half", 2),
])
def test_the_readme_example_refuses_bad_input_in_one_sentence(fmu, tmp_path, args, needle, status):
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    out = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "drive_fmu.py"), "--fmu", fmu, *args],
                         capture_output=True, text=True)
    assert out.returncode == status, out.stderr
    assert needle in out.stderr and len(out.stderr.strip().splitlines()) == 1, out.stderr
    assert not (tmp_path / "hip.png").exists()
