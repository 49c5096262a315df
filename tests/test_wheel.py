"""The syncfmu package as a user installs it (python/, README "The Python package"): its wheel, built from its
sdist as `python -m build` does, installed into clean virtual environments with only its declared
dependencies (uv installs them, at the versions of tests/requirements.txt, from PyPI or uv's cache: seconds
once cached). There:
- `pip check` is clean; the package is the wheel's (not this checkout), with the Cargo workspace's version and
  byte-for-byte copies of the repository's scenario, run and gain files;
- without extras its own tests (python/tests) pass, and the campaign names the extra it needs;
- with the extras (plot, campaign), the README's first script, run exactly as written, prints the final |e|
  that `syncfmu simulate s1` writes (the same float), and draws the figure; the campaign's command line
  starts.
Each examples/ script runs too, in .venv (the editable install): a Dask cluster's worth of modules compiled
afresh in a new environment would cost a minute here."""

import os
import pathlib
import re
import sys
import tarfile
import tomllib
import zipfile

import numpy as np
import pytest

import syncfmu
from commands import run
from conftest import DIST, REPO

SYNCFMU = REPO / "target" / "release" / "syncfmu"
PACKAGE = REPO / "python"
UV = pathlib.Path(sys.executable).parent / "uv"
REQUIREMENTS = REPO / "tests" / "requirements.txt"
VERSION = tomllib.loads((REPO / "Cargo.toml").read_text())["workspace"]["package"]["version"]
# The repository's files the wheel carries a copy of (python/src/syncfmu/shared.py).
SHARED = syncfmu.shared.SHARED


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> pathlib.Path:
    """The wheel built from the sdist (so the sdist carries everything a wheel needs), with the pinned
    hatchling of .venv (no build isolation: nothing fetched)."""
    out = tmp_path_factory.mktemp("build")
    sdist = run([sys.executable, "-c", f"from hatchling.build import build_sdist; print(build_sdist({str(out)!r}))"],
                cwd=PACKAGE).stdout.strip()
    with tarfile.open(out / sdist) as archive:
        archive.extractall(out / "sdist", filter="data")
    run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
         out / "sdist" / f"syncfmu-{VERSION}", "-w", out])
    wheels = list(out.glob("syncfmu-*.whl"))
    assert len(wheels) == 1, wheels
    return wheels[0]


def make_venv(folder: pathlib.Path, requirement: str) -> pathlib.Path:
    """A new virtual environment with `requirement` (the wheel, perhaps with extras), pytest and pip only;
    returns its python."""
    run([UV, "venv", "--quiet", "--python", sys.executable, folder])
    python = folder / "bin" / "python"
    run([UV, "pip", "install", "--quiet", "--python", python, "-c", REQUIREMENTS, requirement, "pytest", "pip"])
    run([python, "-m", "pip", "check"])
    return python


@pytest.fixture(scope="module")
def bare(wheel, tmp_path_factory) -> pathlib.Path:
    return make_venv(tmp_path_factory.mktemp("bare"), str(wheel))


@pytest.fixture(scope="module")
def full(wheel, tmp_path_factory) -> pathlib.Path:
    return make_venv(tmp_path_factory.mktemp("full"), f"{wheel}[campaign,plot]")


def test_with_the_extras_the_campaign_command_line_starts(full, tmp_path):
    assert "run a campaign file's cases" in run([full, "-m", "syncfmu.campaign", "--help"], cwd=tmp_path).stdout


def test_the_editable_install_has_the_workspace_version():
    assert syncfmu.__version__ == VERSION, "the .venv install is stale: run tools/scripts/setup.sh"


def test_the_wheel_has_the_workspace_version_and_copies_of_the_shared_files(wheel):
    assert wheel.name == f"syncfmu-{VERSION}-py3-none-any.whl"
    with zipfile.ZipFile(wheel) as archive:
        names = set(archive.namelist())
        metadata = archive.read(f"syncfmu-{VERSION}.dist-info/METADATA").decode()
        for name, repository_path in SHARED.items():
            source = REPO / repository_path
            for f in [source] if source.is_file() else sorted(source.iterdir()):
                packaged = f"syncfmu/data/{name}" + ("" if source.is_file() else f"/{f.name}")
                assert archive.read(packaged) == f.read_bytes(), packaged
        assert not [n for n in names if n.startswith("syncfmu/data/") and not n.endswith((".toml", ".json"))]
    assert f"Version: {VERSION}" in metadata
    declared = re.findall(r"^Requires-Dist: ([\w-]+)", metadata, re.M)
    assert sorted(set(declared)) == ["dask", "distributed", "fmpy", "matplotlib", "numpy", "pandas", "pyarrow",
                                     "scipy"]


def test_the_bare_install_is_the_wheels_and_names_the_campaign_extra(bare):
    where = run([bare, "-c", "import syncfmu; print(syncfmu.__version__, syncfmu.__file__)"], cwd=bare.parent).stdout
    version, path = where.split()
    assert version == VERSION and pathlib.Path(path).is_relative_to(bare.parent.parent), path
    done = run([bare, "-m", "syncfmu.campaign", "--help"], expect=None)
    assert done.returncode != 0 and 'pip install "syncfmu[campaign]"' in done.stderr, done.stderr
    extras = ["dask", "distributed", "pyarrow", "pandas", "matplotlib"]
    found = run([bare, "-c", f"import importlib.util as u; print([m for m in {extras} if u.find_spec(m)])"]).stdout
    assert found == "[]\n", found


def test_the_packages_own_tests_pass_without_extras(bare, tmp_path):
    run([bare, "-m", "pytest", "-q", "-p", "no:cacheprovider", PACKAGE / "tests"], cwd=tmp_path,
        env={**os.environ, "SYNCFMU_DIST": str(DIST)})


def readme_first_script() -> str:
    text = (REPO / "README.md").read_text()
    section = text[text.index("## The Python package (fmpy): a user's first script"):]
    return section[section.index("```python\n") + len("```python\n"):section.index("\n```\n", section.index("```python"))]


def test_the_readme_first_script_prints_what_syncfmu_simulate_writes(full, tmp_path):
    script = readme_first_script()
    assert 'syncfmu.load_fmus("dist")' in script and len(script.splitlines()) <= 10
    (tmp_path / "dist").symlink_to(DIST.resolve())
    printed = run([full, "-c", script], cwd=tmp_path, env={**os.environ, "MPLBACKEND": "Agg"}).stdout
    final = float(re.fullmatch(r"final \|e\| = (\S+)\n", printed).group(1))
    rust = run([SYNCFMU, "simulate", "s1", "--fmus", DIST, "--out", tmp_path / "rust"]).stdout
    rows = np.genfromtxt(tmp_path / "rust" / "s1-default-1ms.csv", delimiter=",", names=True)
    assert final == rows["e_norm"][-1]
    assert f"final e_norm {final:.3e}" in rust, rust
    assert (tmp_path / "s1.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_far_start_sweep_example(tmp_path):
    out = run([sys.executable, REPO / "examples" / "far_start_sweep.py", "--fmus", DIST, "--radii", "10", "--starts", "1",
               "--duration", "8"], cwd=tmp_path).stdout
    lines = {line.split()[1]: line.split() for line in out.splitlines()[1:]}
    assert sorted(lines) == ["certified", "fixed"], out
    for policy, (radius, _, synchronized, _, of, median, steps) in lines.items():
        assert (radius, synchronized, of) == ("10", "1", "1"), out
        assert 4.0 < float(median) < 8.0, out
    assert int(lines["fixed"][-1]) == 400 < int(lines["certified"][-1]), out


CAMPAIGN = """name = "example"
scenario = "s1"
duration = 8.0
batch_size = 2
[cases]
per_cell = 2
[axes]
gains = ["default", "paper"]
comm_step = [0.002, 0.02]
radius = [10]
"""


def test_the_campaign_and_dataset_examples(tmp_path):
    (tmp_path / "example.toml").write_text(CAMPAIGN)
    out = run([sys.executable, REPO / "examples" / "campaign_local_cluster.py", "--campaign", tmp_path / "example.toml",
               "--out", tmp_path / "out", "--workers", "1", "--fmus", DIST, "--syncfmu", SYNCFMU], cwd=tmp_path).stdout
    assert "example: 8 cases" in out and (tmp_path / "out" / "report.html").is_file(), out
    read = run([sys.executable, REPO / "examples" / "read_dataset.py", tmp_path / "out" / "dataset"]).stdout
    # The paper's gain synchronizes at 2 ms and diverges at 20 ms (its limit is 3.5 ms); the default at both.
    assert read.startswith("8 cases, 6 synchronized\n"), read
    table = read[read.index("P(sync)"):read.index("slowest")]
    p_sync = {tuple(line.split()[:3]): line.split()[3] for line in table.splitlines() if " fixed " in line}
    assert p_sync == {("default", "fixed", "0.002"): "1.00", ("default", "fixed", "0.020"): "1.00",
                      ("paper", "fixed", "0.002"): "1.00", ("paper", "fixed", "0.020"): "0.00"}, read
