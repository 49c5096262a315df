"""The FMI 3.0 API of the packaged binaries under a hostile importer (docs/reliability.md): fmi3_fuzz.py's
random call sequences over every function of both interfaces, and its corrupted-state campaign. The suite
runs 10^5 calls; the long test 10^6 (`pytest -m long`); tools/bench/fuzz.sh records 10^7."""

import pytest

import fmi3_fuzz
import fmi_fuzz
from conftest import DIST

CALLS = 100_000
LONG_CALLS = 1_000_000
BATCH = 25_000
TIME_LIMIT = 5.0


@pytest.fixture(scope="module")
def fmu_dir(tmp_path_factory):
    for m in fmi_fuzz.MODELS:
        if not (DIST / "fmi3" / f"{m}.fmu").is_file():
            pytest.fail(f"{DIST / 'fmi3' / m}.fmu is missing: run `cargo syncfmu package` first")
    return fmi3_fuzz.extract(DIST, tmp_path_factory.mktemp("fuzz3"))


def fuzz(fmu_dir, calls, seed):
    report = fmi_fuzz.fuzz(fmu_dir, calls, BATCH, seed=seed, time_limit=TIME_LIMIT, script=fmi3_fuzz.__file__)
    assert report["findings"] == {}, "\n".join(report["examples"])
    assert report["calls"] >= calls
    # Every function of fmi3Functions.h was called, and every outcome a hostile importer can provoke came back.
    assert sorted(report["per_function"]) == sorted(fmi3_fuzz.SIGNATURES)
    assert len(report["per_function"]) == 75
    for status in ("fmi3OK", "fmi3Warning", "fmi3Discard", "fmi3Error"):
        assert report["statuses"][status] > 0, report["statuses"]
    assert report["slowest_call_s"] < TIME_LIMIT
    return report


def test_random_fmi3_calls_find_no_crash_hang_silent_status_or_bad_output(fmu_dir):
    fuzz(fmu_dir, CALLS, seed=20)


@pytest.mark.long
def test_a_million_random_fmi3_calls_find_nothing(fmu_dir):
    fuzz(fmu_dir, LONG_CALLS, seed=21)


def test_every_corrupted_fmi3_state_is_refused_or_valid(fmu_dir):
    report = fmi_fuzz.run_batch(fmu_dir, 20, 0, TIME_LIMIT, ("--campaign",), script=fmi3_fuzz.__file__)
    assert report["findings"] == {}, "\n".join(report["examples"])
    assert report["accepted_invalid"] == 0
    assert report["blobs"] > 20_000
    assert 0 < report["accepted"] < report["blobs"] / 5
