"""Shared fixtures: the packaged FMUs (built by `cargo syncfmu package`, see tools/scripts/test.sh),
extracted once per session for the fmpy master of the syncfmu package (python/)."""

import os
import pathlib

import pytest

from syncfmu.fmus import Extracted

REPO = pathlib.Path(__file__).resolve().parent.parent
DIST = pathlib.Path(os.environ.get("SYNCFMU_DIST", REPO / "dist"))
# The shared files, read by the tests from the repository itself (references: not through the package).
SCENARIOS = REPO / "tests" / "scenarios"
GAINS = REPO / "tools" / "gains"


def fmu_path(identifier: str) -> pathlib.Path:
    path = DIST / f"{identifier}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `cargo syncfmu package` first (tools/test.sh does)")
    return path


def unzipped(identifier: str, tmp: pathlib.Path, path: pathlib.Path | None = None) -> Extracted:
    """The packaged FMU `identifier` (or the FMU file `path`), extracted under `tmp`."""
    return Extracted.extract(path or fmu_path(identifier), tmp / identifier)


@pytest.fixture(scope="session")
def plant(tmp_path_factory) -> Extracted:
    return unzipped("UnifiedChaoticSystem", tmp_path_factory.mktemp("fmus"))


@pytest.fixture(scope="session")
def controller(tmp_path_factory) -> Extracted:
    return unzipped("SyncController", tmp_path_factory.mktemp("fmus"))


@pytest.fixture(scope="session")
def switching(tmp_path_factory) -> Extracted:
    return unzipped("SwitchingLaw", tmp_path_factory.mktemp("fmus"))


@pytest.fixture(scope="session")
def fmus(plant, controller, switching) -> dict:
    return {"UnifiedChaoticSystem": plant, "SyncController": controller, "SwitchingLaw": switching}


@pytest.fixture(scope="session")
def simulate(fmus):
    """Co-simulates (scenario, gains, h) through fmpy once per session (syncfmu.cosim)."""
    from syncfmu import load_scenario, run
    cache = {}

    def get(name, gains, h):
        if (name, gains, h) not in cache:
            cache[(name, gains, h)] = run(fmus, load_scenario(name), gains, h)
        return cache[(name, gains, h)]

    return get


@pytest.fixture(scope="session")
def reproduced(tmp_path_factory):
    """One `syncfmu reproduce` run (the main job, with the small campaign) for every test that reads its
    pages: (its output folder, its stdout)."""
    import commands
    syncfmu = REPO / "target" / "release" / "syncfmu"
    out = tmp_path_factory.mktemp("reproduce")
    # With OPENBLAS_NUM_THREADS=1, as Dask's nanny left it in a process that had run a campaign (this suite's,
    # before test_reproduce) and as clusters often set it: the design then gave a default K that differed from
    # the shipped one in the ninth digit, and reproduce stopped for want of its h*(c) table.
    done = commands.run([syncfmu, "reproduce", "--out", out], env={**os.environ, "OPENBLAS_NUM_THREADS": "1"})
    return out, done.stdout
