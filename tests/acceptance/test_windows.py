"""The win64 binaries of hipwear.fmu and hipwear.exe under Wine, against the linux64 ones.

A small C host (`wine/fmi_host.c`), built with mingw for Windows and with gcc for Linux, runs
each case on both binaries; every printed output must be equal to the last digit. The FMU is
extracted to a Windows path with a space and a non-ASCII letter, and reached through a
`file:///C:/...` resource location, as a Windows tool would. Each run of the tests makes its own
Wine prefix; under Wine 8, which lacks `ProcessPrng`, a mingw-built `bcryptprimitives.dll`
(`wine/bcryptprimitives_shim.c`) goes into that prefix's system32, never into the FMU.
"""
import json
import math
import os
import shutil
import struct
import subprocess
import urllib.parse
import xml.etree.ElementTree as ET
import zipfile

import pytest

from conftest import CLI, ROOT

WINE_DIR = os.path.join(ROOT, "tests", "acceptance", "wine")
EXE = os.path.join(ROOT, "target", "fmu", "hipwear.exe")
FOLDER = "FMU tests ü"
SYSTEM_DLLS = {"kernel32.dll", "msvcrt.dll", "ntdll.dll", "userenv.dll", "ws2_32.dll", "bcryptprimitives.dll",
               "advapi32.dll", "bcrypt.dll", "api-ms-win-core-synch-l1-2-0.dll", "shell32.dll", "ole32.dll"}


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, errors="replace", **kw)


@pytest.fixture(scope="session")
def wine(fmu, tmp_path_factory):
    """A fresh Wine prefix with the FMU extracted under C:/FMU tests ü/, and the two hosts."""
    assert shutil.which("wine"), "Wine is missing: scripts/test-all.sh installs Debian's wine64"
    base = tmp_path_factory.mktemp("wine")
    env = dict(os.environ, WINEPREFIX=str(base / "prefix"), WINEDEBUG="-all", WINEDLLOVERRIDES="mscoree,mshtml=")
    boot = run(["wine", "wineboot", "--init"], env=env, timeout=300)
    assert boot.returncode == 0, boot.stderr
    run(["wineserver", "-w"], env=env, timeout=300)
    version = run(["wine", "--version"], env=env).stdout.strip()
    if version.startswith("wine-8"):
        shim = base / "prefix" / "drive_c" / "windows" / "system32" / "bcryptprimitives.dll"
        built = run(["x86_64-w64-mingw32-gcc", "-O2", "-shared", "-o", str(shim),
                     os.path.join(WINE_DIR, "bcryptprimitives_shim.c"), "-ladvapi32"])
        assert built.returncode == 0, built.stderr
        env["WINEDLLOVERRIDES"] += ";bcryptprimitives=n"
    host_exe, host_linux = base / "fmi_host.exe", base / "fmi_host"
    for compiler, out, extra in (("x86_64-w64-mingw32-gcc", host_exe, ["-lshell32"]), ("gcc", host_linux, ["-ldl"])):
        built = run([compiler, "-O1", "-o", str(out), os.path.join(WINE_DIR, "fmi_host.c"), *extra])
        assert built.returncode == 0, built.stderr
    unpacked = base / "prefix" / "drive_c" / FOLDER / "hipwear"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(unpacked)
        xml = z.read("modelDescription.xml")
    root = ET.fromstring(xml)
    references = base / "references.txt"
    with open(references, "w") as f:
        for v in root.iter("ScalarVariable"):
            causality = v.get("causality", "local")
            if causality == "output" and v.find("Real") is None:
                continue  # the host reads the Real outputs
            f.write(f"{v.get('name')} {v.get('valueReference')} {causality}\n")
    uri = "file:///" + urllib.parse.quote(f"C:/{FOLDER}/hipwear/resources")
    return {
        "env": env, "base": base, "unpacked": unpacked, "guid": root.get("guid"), "uri": uri,
        "host_exe": host_exe, "host_linux": host_linux, "references": references,
        "dll": f"C:\\{FOLDER}\\hipwear\\binaries\\win64\\hipwear.dll",
        "so": str(unpacked / "binaries" / "linux64" / "hipwear.so"),
    }


def windows_path(w, path):
    """The Windows path of a file inside the prefix's drive C."""
    relative = os.path.relpath(path, w["base"] / "prefix" / "drive_c")
    return "C:\\" + relative.replace("/", "\\")


def both(w, case, windows_arg=None, linux_arg=None):
    """The host's output for `case` on win64 (under Wine) and on linux64."""
    win = run(["wine", str(w["host_exe"]), w["dll"], w["guid"], w["uri"], str(w["references"]), case,
               *([windows_arg] if windows_arg else [])], env=w["env"], timeout=600)
    lin = run([str(w["host_linux"]), w["so"], w["guid"], w["uri"], str(w["references"]), case,
               *([linux_arg] if linux_arg else [])], timeout=600)
    assert win.returncode == 0, win.stderr
    assert lin.returncode == 0, lin.stderr
    return win.stdout.replace("\r\n", "\n"), lin.stdout


def outputs(text):
    return [line for line in text.splitlines() if "=" in line and not line.startswith("log ")]


def test_the_dll_exports_the_34_functions_and_imports_system_dlls_only(fmu):
    with zipfile.ZipFile(fmu) as z:
        names = z.namelist()
        assert "binaries/win64/hipwear.dll" in names and "binaries/linux64/hipwear.so" in names
        dll = z.read("binaries/win64/hipwear.dll")
    path = os.path.join(ROOT, "target", "fmu", "check.dll")
    with open(path, "wb") as f:
        f.write(dll)
    table = run(["x86_64-w64-mingw32-objdump", "-p", path]).stdout
    sections = run(["x86_64-w64-mingw32-objdump", "-h", path]).stdout
    os.remove(path)
    assert ".debug_info" not in sections, "the shipped DLL has no debug information"
    exports = table[table.index("[Ordinal/Name Pointer] Table"):].split("\n\n")[0]
    exported = sorted(line.split("]")[1].strip() for line in exports.splitlines()[1:] if "]" in line)
    assert len(exported) == 34 and all(name.startswith("fmi2") for name in exported), exported
    imported = {line.split(":")[1].strip().lower() for line in table.splitlines() if "DLL Name:" in line}
    assert imported <= SYSTEM_DLLS, imported - SYSTEM_DLLS
    assert not any("libgcc" in d or "winpthread" in d or "libstdc" in d for d in imported), imported


def test_the_builtin_cycle_is_bit_identical_on_win64(wine):
    win, lin = both(wine, "builtin")
    assert outputs(win) == outputs(lin) and len(outputs(lin)) > 20, (win, lin)


def test_host_driven_inputs_from_the_fmus_csv_are_bit_identical(wine):
    # The FMU's own CSV (loads in N, angles in deg) as 1100 steps of six doubles in SI.
    with open(wine["unpacked"] / "resources" / "builtin_walking.csv") as f:
        rows = [[float(x) for x in line.split(",")] for line in f.read().splitlines()[1:] if line]
    inputs = wine["base"] / "prefix" / "drive_c" / FOLDER / "inputs.bin"
    with open(inputs, "wb") as f:
        for row in rows[:1100]:
            f.write(struct.pack("<6d", *row[1:4], *(math.radians(a) for a in row[4:7])))
    win, lin = both(wine, "host", windows_path(wine, inputs), str(inputs))
    assert outputs(win) == outputs(lin), (win, lin)


def test_two_instances_and_a_reset_give_the_single_run(wine):
    single, _ = both(wine, "builtin")
    two, two_linux = both(wine, "two")
    reset, _ = both(wine, "reset")
    ours = outputs(single)
    assert outputs(two) == outputs(two_linux)
    assert outputs(two)[: len(ours)] == ours and outputs(two)[len(ours):] == ours
    assert outputs(reset) == ours


def test_a_state_saved_on_windows_continues_on_windows_and_on_linux(wine):
    state = wine["base"] / "prefix" / "drive_c" / FOLDER / "state.bin"
    saved = run(["wine", str(wine["host_exe"]), wine["dll"], wine["guid"], wine["uri"], str(wine["references"]),
                 "save", windows_path(wine, state)], env=wine["env"], timeout=600)
    assert saved.returncode == 0 and state.exists(), saved.stderr
    single, _ = both(wine, "builtin")
    restored_win, restored_lin = both(wine, "restore", windows_path(wine, state), str(state))
    assert outputs(restored_win) == outputs(single)
    assert outputs(restored_lin) == outputs(single)


def test_the_logger_gets_percent_signs_verbatim_and_results_go_to_a_windows_path(wine):
    results = wine["base"] / "prefix" / "drive_c" / FOLDER / "results 100%s"
    win = run(["wine", str(wine["host_exe"]), wine["dll"], wine["guid"], wine["uri"], str(wine["references"]),
               "log", windows_path(wine, results)], env=wine["env"], timeout=600)
    assert win.returncode == 0, win.stderr
    text = win.stdout.replace("\r\n", "\n")
    assert "[hip %s %d %n]" in text, text
    assert "unknown value reference 999999" in text, text
    assert "terminate 0" in text, text
    assert (results / "summary.json").exists(), os.listdir(results.parent)


def cli_json(args, wine_env=None):
    if wine_env is None:
        out = run([CLI, *args], timeout=600)
    else:
        out = run(["wine", EXE, *args], env=wine_env, timeout=600)
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    for s in summary if isinstance(summary, list) else [summary]:
        s.pop("run_time_s")
    return summary


def test_the_windows_command_line_gives_the_linux_figures(wine):
    args = ["simulate", "--json", "--quiet", "--set", "mesh_resolution=90"]
    assert cli_json(args, wine["env"]) == cli_json(args)
    sweep = ["sweep", "head_diameter=22mm,28mm", "--set", "mesh_resolution=45", "--json", "--quiet"]
    assert cli_json(sweep, wine["env"]) == cli_json(sweep)
    out_dir = wine["base"] / "prefix" / "drive_c" / FOLDER / "cli out"
    written = run(["wine", EXE, "simulate", "--quiet", "--set", "mesh_resolution=45", "--out",
                   windows_path(wine, out_dir)], env=wine["env"], timeout=600)
    assert written.returncode == 0, written.stderr
    for name in ("summary.json", "timeseries.csv", "maps.csv", "maps.vtk"):
        assert (out_dir / name).exists(), name
    bad = run(["wine", EXE, "simulate", "--set", "head_diameter=-1"], env=wine["env"], timeout=600)
    assert bad.returncode == 2 and "head_diameter" in bad.stderr, bad.stderr
