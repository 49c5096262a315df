"""Shared fixtures: the packaged FMUs (built by `cargo syncfmu package`, see tools/scripts/test.sh),
extracted once per session for the fmpy master of the syncfmu package (python/)."""

import os
import pathlib

import pytest

from syncfmu.fmus import Extracted

REPO = pathlib.Path(__file__).resolve().parent.parent
# Files whose tests co-simulate the same (scenario, gains, h) through fmpy, cached for the session
# (`simulate`): their tests of one scenario share a worker.
SHARED_RUNS = {"test_scenarios.py", "test_cross_importer.py", "test_ssp.py"}
# Files that read another file's session run, and share its worker: the report pages of `reproduced`.
WITH = {"test_report_pages.py": "test_reproduce.py"}
# The longest groups (minutes each on two cores), started first so that no worker is left with one at the end.
LONGEST = ["test_reproduce.py", "test_campaign.py", "test_continuous.py"]


def pytest_collection_modifyitems(items):
    """tools/scripts/test.sh runs the suite on every core (pytest-xdist, `--dist loadgroup`): each file's
    tests on one worker, as they share module fixtures, except in SHARED_RUNS, where the tests of one scenario
    share a worker and its cached fmpy runs, and the files of WITH go with the file named. No test depends on which worker runs it or on what ran before it
    there."""
    for item in items:
        item.add_marker(pytest.mark.xdist_group(group_of(item)))
    items.sort(key=lambda item: LONGEST.index(group_of(item)) if group_of(item) in LONGEST else len(LONGEST))


def group_of(item) -> str:
    params = getattr(item, "callspec", None)
    if item.path.name in SHARED_RUNS and params is not None and "name" in params.params:
        return f"scenario {params.params['name']}"
    return WITH.get(item.path.name, item.path.name)


def pytest_terminal_summary(terminalreporter):
    """Each file's time, its tests' setup, call and teardown added up (BENCHMARKS.md's split of the suite);
    a file's groups ran on one worker each."""
    totals: dict[str, float] = {}
    for reports in terminalreporter.stats.values():
        for r in reports:
            if isinstance(r, pytest.TestReport):
                name = r.nodeid.split("::")[0].rsplit("/", 1)[-1]
                totals[name] = totals.get(name, 0.0) + r.duration
    if totals:
        terminalreporter.section("time by file")
        for name, seconds in sorted(totals.items(), key=lambda kv: -kv[1]):
            terminalreporter.write_line(f"{seconds:8.1f} s  {name}")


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
