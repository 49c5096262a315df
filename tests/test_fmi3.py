"""The FMI 3.0 FMUs (DIST/fmi3/, `cargo syncfmu package` writes them beside the FMI 2.0 ones) as an FMI 3.0
importer sees them: fmpy's validation finds nothing, fmpy's simulate_fmu runs each in both interfaces, and
every run equals the FMI 2.0 FMU's run bit for bit (the same binary behind two APIs, the same master)."""

import zipfile

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

import commands
from conftest import DIST, REPO

MODELS = ["UnifiedChaoticSystem", "SyncController", "SwitchingLaw"]
# Start values that make each model do something over a short run: the plant driven off its attractor's
# start, the controller fed two different states, the law switching within the run.
STARTS = {
    "UnifiedChaoticSystem": {"alpha": 0.8, "u1": 0.5, "x0": 1.0},
    "SyncController": {"xm": 1.0, "ym": -2.0, "zm": 3.0, "xs": 1.5, "ys": 0.5, "zs": -1.0},
    "SwitchingLaw": {"step_time1": 0.3, "step_time2": 0.7},
}


def fmu3(identifier: str):
    path = DIST / "fmi3" / f"{identifier}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `cargo syncfmu package` first (tools/scripts/test.sh does)")
    return path


@pytest.mark.parametrize("identifier", MODELS)
def test_fmpy_validation_finds_no_problem(identifier):
    assert validate_fmu(str(fmu3(identifier))) == []


@pytest.mark.parametrize("identifier", MODELS)
def test_the_archive_holds_the_fmi2_binary_and_its_own_description(identifier):
    with zipfile.ZipFile(fmu3(identifier)) as three, zipfile.ZipFile(DIST / f"{identifier}.fmu") as two:
        names = three.namelist()
        assert f"binaries/x86_64-linux/{identifier}.so" in names, names
        # One binary exports both APIs (docs/fmi3.md): the same bytes in both archives.
        assert three.read(f"binaries/x86_64-linux/{identifier}.so") == two.read(f"binaries/linux64/{identifier}.so")
        golden = (REPO / "modelDescription" / "fmi3" / f"{identifier}.xml").read_text()
        assert three.read("modelDescription.xml").decode() == golden
        assert 'fmiVersion="3.0"' in golden


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
@pytest.mark.parametrize("identifier", MODELS)
def test_simulate_fmu_runs_it_as_the_fmi2_fmu_does(identifier, fmi_type):
    def simulate(path):
        return fmpy.simulate_fmu(str(path), fmi_type=fmi_type, start_values=STARTS[identifier], stop_time=1.0,
                                 output_interval=0.01)
    three, two = simulate(fmu3(identifier)), simulate(DIST / f"{identifier}.fmu")
    assert three.dtype.names == two.dtype.names
    assert len(three) >= 101, "every output point (model exchange adds the law's events)"
    for name in three.dtype.names:
        assert np.array_equal(three[name], two[name]), name
    moved = [n for n in three.dtype.names[1:] if np.any(three[n].astype(float) != float(three[n][0]))]
    assert moved or all(three[n][0] != 0 for n in three.dtype.names[1:]), "the run did something"


# S6 for 12 s: alpha and the controller switch at 5 s, the controller again at 10 s.
@pytest.mark.parametrize("scenario,duration", [("s1", 3), ("s4_ts01", 3), ("s6", 12)])
def test_model_exchange_through_fmi3_equals_fmi2_with_the_same_master(tmp_path, scenario, duration):
    """The Rust continuous master (`simulate --interface me`) on both versions: one integrator, the same
    FMUs behind two APIs, so the same rows bit for bit, the law's time events (S4's samples, S6's
    switching of the controller) included."""
    from test_cross_importer import SYNCFMU
    if not SYNCFMU.exists():
        pytest.fail(f"{SYNCFMU} is missing: tools/scripts/test.sh builds it with cargo test --release")
    runs = {}
    for fmi in (2, 3):
        commands.run([SYNCFMU, "simulate", scenario, "--interface", "me", "--fmi", fmi, "--duration", duration,
                      "--out", tmp_path, "--fmus", DIST])
        (csv,) = [p for p in tmp_path.glob(f"{scenario}-*-me{'-fmi3' if fmi == 3 else ''}.csv")]
        runs[fmi] = csv.read_bytes()
    assert runs[2] == runs[3]
