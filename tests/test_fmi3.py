"""The FMI 3.0 FMUs (DIST/fmi3/, `cargo syncfmu package` writes them beside the FMI 2.0 ones) as an FMI 3.0
importer sees them: fmpy's validation finds nothing, fmpy's simulate_fmu runs each in both interfaces, and
every run equals the FMI 2.0 FMU's run bit for bit (the same binary behind two APIs, the same master): fmpy's
simulate_fmu, the Rust continuous master, the fmpy masters of the syncfmu package (syncfmu.cosim through
fmpy's FMU3Slave and FMU3Model) and the campaign's fmpy engine on cases with fmi = 3."""

import io
import zipfile

import fmpy
import numpy as np
import pandas as pd
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

import commands
import syncfmu
from conftest import DIST, REPO
from syncfmu.campaign import engine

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


@pytest.fixture(scope="module")
def versions(tmp_path_factory):
    """The packaged FMUs of both versions, extracted for the syncfmu package's masters."""
    fmu3("SyncController")
    return {fmi: syncfmu.load_fmus(DIST, tmp_path_factory.mktemp(f"fmi{fmi}"), fmi=fmi) for fmi in (2, 3)}


def test_load_fmus_gives_each_versions_archives(versions):
    for fmi, fmus in versions.items():
        assert sorted(fmus) == sorted(syncfmu.MODELS)
        for extracted in fmus.values():
            assert extracted.fmi == fmi and extracted.description.fmiVersion == f"{fmi}.0"
            assert extracted.path.parent == (DIST / "fmi3" if fmi == 3 else DIST)


# S1 under both gains, then one scenario of each other law kind (tests/scenarios/: S2's, S3's, S4's sampled
# alpha, S5's and S6's, whose controller switches off and on), each for its whole duration.
CO_SIMULATION = [("s1", "paper"), ("s1", "default"), ("s2", None), ("s3", None), ("s4_ts01", None),
                 ("s5_case1", None), ("s6", None)]


@pytest.mark.parametrize("scenario,gains", CO_SIMULATION)
def test_the_fmpy_master_runs_fmi3_as_fmi2_bit_for_bit(versions, scenario, gains):
    """syncfmu.run through fmpy's FMU3Slave equals the run through FMU2Slave in every bit of every row: the
    same loop, the same binary behind both APIs."""
    runs = {fmi: syncfmu.run(fmus, scenario, gains) for fmi, fmus in versions.items()}
    two, three = runs[2], runs[3]
    s = syncfmu.load_scenario(scenario)
    assert len(two) == round(s["duration"] / s["comm_step"]) + 1, "the whole run"
    assert np.unique(two["alpha"]).size > 1, "alpha switched"
    assert two["e_norm"][-1] < two["e_norm"][0] / 1e3, "it synchronized"
    assert two.tobytes() == three.tobytes(), [f for f in syncfmu.FIELDS if not np.array_equal(two[f], three[f])]


# Model exchange: S1, S4's samples (time events every 0.1 s) and S6 past its switch of the controller at 5 s.
MODEL_EXCHANGE = [("s1", 3.0), ("s4_ts01", 3.0), ("s6", 6.0)]


@pytest.mark.parametrize("scenario,duration", MODEL_EXCHANGE)
def test_the_fmpy_continuous_master_runs_fmi3_as_fmi2_bit_for_bit(versions, scenario, duration):
    """syncfmu.run(interface="me") through fmpy's FMU3Model equals the run through FMU2Model bit for bit: one
    integrator (solve_ivp), the same right-hand side through both APIs, the law's time events from
    fmi3UpdateDiscreteStates as from fmi2NewDiscreteStates."""
    runs = {fmi: syncfmu.run(fmus, scenario, interface="me", duration=duration) for fmi, fmus in versions.items()}
    two, three = runs[2], runs[3]
    assert two["time"][-1] == duration and np.unique(two["u1"]).size > 500, "u moved (S6: from 5 s on)"
    assert two.tobytes() == three.tobytes(), [f for f in syncfmu.FIELDS if not np.array_equal(two[f], three[f])]


@pytest.mark.parametrize("hold_order", [1, 6, "omsimulator"])
def test_the_fmpy_master_refuses_a_taylor_hold_on_fmi3(versions, hold_order):
    """FMI 3.0 has no input derivatives (docs/fmi3.md): refused before the run, as the Rust master does."""
    with pytest.raises(ValueError, match=r"FMI 3\.0 has none"):
        syncfmu.run(versions[3], "s1", hold_order=hold_order, duration=0.1)
    assert len(syncfmu.run(versions[2], "s1", hold_order=hold_order, duration=0.1)) == 101


def test_an_fmi3_instance_logs_a_refusal(versions):
    """FMI 3.0's log-message callback reaches the Instance's log: a refused set is an fmi3Error with a line
    naming the variable and the value, the instance unchanged."""
    plant = syncfmu.Instance(versions[3]["UnifiedChaoticSystem"], "plant3")
    assert plant.fmi == 3
    plant.initialize({"x0": 2.0, "solver": 1})
    with pytest.raises(FMICallException) as e:
        plant.set({"alpha": 1.5})
    assert e.value.status == 3
    assert any(status == "error" and "alpha = 1.5" in message for status, _, message in plant.log), plant.log
    assert plant.get("x", "alpha") == [2.0, 0.0]
    plant.close()


# Cases of the campaign's engines with fmi = 3: synchronized runs under both gains and a far start whose slave
# overflows (a step ends in fmi3Discard, in the Rust master's words).
CASES = [{"id": i, "seed": i, "scenario": "s1", "gains": g, "comm_step": h, "duration": 4.0, "fmi": 3}
         for i, (g, h) in enumerate([("default", 0.02), ("paper", 0.002)])] + [
    {"id": 2, "seed": 2, "scenario": "s1", "comm_step": 0.04, "duration": 12.0, "stop_above": 1e300,
     "slave_ic": [1e6, -1e6, 1e6], "fmi": 3}]


def test_the_fmpy_engine_runs_the_cases_fmi3(tmp_path):
    """engine.run_batch with cases of fmi = 3: the fmpy engine (syncfmu.cosim on the FMI 3.0 FMUs, as the
    plan's fmi says) gives the Rust engine's rows, every column but the wall time, why the failed run
    stopped included; with the FMUs' bytes travelling (FMI 3.0's with them) as from a shared folder; and
    the same rows as the FMI 2.0 cases but for the column fmi."""
    from test_campaign import SYNCFMU, need_binaries, same
    need_binaries()
    fmus = engine.read_fmus(DIST)
    assert {f"fmi3/{m}" for m in syncfmu.MODELS} <= set(fmus)

    def rows(cases, **how):
        return pd.read_parquet(io.BytesIO(engine.run_batch(cases, str(SYNCFMU), **how))).sort_values("id")

    runs = {"rust": rows(CASES, fmus=fmus), "fmpy": rows(CASES, fmus=fmus, engine="fmpy"),
            "fmpy, shared folder": rows(CASES, fmus_dir=str(DIST), engine="fmpy"),
            "fmpy, FMI 2.0": rows([{**c, "fmi": 2} for c in CASES], fmus_dir=str(DIST), engine="fmpy")}
    rust = runs["rust"]
    assert list(rust.fmi) == [3, 3, 3] and list(runs["fmpy, FMI 2.0"].fmi) == [2, 2, 2]
    assert (rust.final_e_norm.iloc[:2] < 1e-3).all() and rust.diverged.tolist() == [False, False, True]
    assert rust.stopped.iloc[2].startswith("slave: fmi3DoStep at t = ") and rust.stopped.iloc[2].endswith(
        " failed: Discard"), rust.stopped.iloc[2]
    for name, other in runs.items():
        for column in rust.columns:
            if column == "wall_time_s" or (column == "fmi" and "2.0" in name):
                continue
            for a, b in zip(rust[column], other[column]):
                expected = a.replace("fmi3", "fmi2") if "2.0" in name and isinstance(a, str) else a
                assert same(expected, b), (name, column, a, b)
