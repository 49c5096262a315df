"""Packaging with a gain file: the controller's binary, its modelDescription.xml and its GUID come from one
compilation (the packager asks the freshly built binary for its own description), so another gain file gives
another description and a binary that starts with that gain."""

import json
import os
import zipfile

import pytest

import commands
from conftest import DIST, REPO, unzipped
from syncfmu import Instance, load_gains

SYNCFMU = REPO / "target" / "release" / "syncfmu"
GAINS = ["k1", "k2", "k3"]


@pytest.fixture(scope="module")
def paper_controller(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper-fmus")
    # linux64 only: the controller is loaded here through fmpy (test_windows.py covers win64).
    commands.run([SYNCFMU, "package", "--gains", REPO / "tools/gains/paper.json", "--out", out, "--platforms", "linux64"])
    return unzipped("SyncController", out, path=out / "SyncController.fmu")


def test_the_description_starts_with_the_gain_file_and_names_a_new_guid(paper_controller, controller):
    starts = {v.name: float(v.start) for v in paper_controller.description.modelVariables if v.name in GAINS}
    assert [starts[k] for k in GAINS] == load_gains("paper")["k"]
    assert paper_controller.description.guid != controller.description.guid


def test_the_binary_starts_with_the_same_gain(paper_controller):
    # fmi2Instantiate checks the GUID against the binary's own: it accepts this description's.
    c = Instance(paper_controller, "paper")
    c.initialize()
    assert c.get(*GAINS) == load_gains("paper")["k"]


def test_the_gain_file_travels_with_the_fmu(paper_controller):
    with zipfile.ZipFile(paper_controller.path) as z:
        carried = z.read("documentation/gains.json")
    assert carried == (REPO / "tools/gains/paper.json").read_bytes()
    assert json.loads(carried)["k"] == load_gains("paper")["k"]


def test_the_shipped_fmus_carry_their_binarys_description(fmus):
    # dist/ was packaged with the default gain: its XML is the golden copy, byte for byte.
    for identifier in fmus:
        with zipfile.ZipFile(DIST / f"{identifier}.fmu") as z:
            golden = (REPO / "modelDescription" / f"{identifier}.xml").read_text()
            assert z.read("modelDescription.xml").decode() == golden, identifier


@pytest.mark.skipif(bool(os.environ.get("SYNCFMU_NO_WIN64")), reason="SYNCFMU_NO_WIN64 is set: no win64 binaries")
def test_the_shipped_fmus_carry_linux64_and_win64(fmus):
    for identifier in fmus:
        names = zipfile.ZipFile(DIST / f"{identifier}.fmu").namelist()
        assert {f"binaries/linux64/{identifier}.so", f"binaries/win64/{identifier}.dll"} <= set(names), names


def package(*args, env=None):
    """`syncfmu package` with `args`; the test judges its exit status (stderr shown where it asserts)."""
    return commands.run([SYNCFMU, "package", *args], expect=None, env=env)


def test_an_unknown_platform_is_named(tmp_path):
    done = package("--platforms", "linux64,win32", "--out", str(tmp_path))
    assert done.returncode != 0 and 'unknown platform "win32"' in done.stderr, done.stderr
    assert not list(tmp_path.iterdir()), "nothing is written"


def test_a_missing_toolchain_is_named(tmp_path):
    # The win64 linker replaced by one that does not exist: asked for win64, the packager refuses and names
    # the Debian package; by default it packages linux64 and says what win64 lacks.
    env = {k: v for k, v in os.environ.items() if k != "SYNCFMU_NO_WIN64"} | {"SYNCFMU_WIN64_LINKER": "no-such-mingw-gcc"}
    done = package("--platforms", "win64", "--out", str(tmp_path / "asked"), env=env)
    assert done.returncode != 0, done.stderr
    assert "cannot build win64 binaries: missing the Debian packages gcc-mingw-w64-x86-64-win32" in done.stderr
    done = package("--out", str(tmp_path / "default"), env=env)
    assert done.returncode == 0, done.stderr
    assert "warning: no win64 binaries in the FMUs: missing the Debian packages gcc-mingw-w64-x86-64-win32" in (
        done.stderr)
    names = zipfile.ZipFile(tmp_path / "default" / "SwitchingLaw.fmu").namelist()
    assert "binaries/linux64/SwitchingLaw.so" in names and not any("win64" in n for n in names)
