"""Two importers, the same FMUs: the fmpy master (syncfmu.cosim) and the Rust master on the fmi crate
(`syncfmu simulate`, on the FMI 2.0 and on the FMI 3.0 FMUs) run the same Gauss-Seidel step with the same
step size, so every value at every communication point must agree. They are bit for bit equal: each FMU is
deterministic, and the CSV writes shortest round-trip floats; the test allows 1e-12 (relative to the value's
size) all the same."""

import numpy as np
import pytest

import commands
from conftest import DIST, REPO
from syncfmu import FIELDS, all_scenarios, paper_runs

SYNCFMU = REPO / "target" / "release" / "syncfmu"
CONFIGS = paper_runs()


def rust_master(name, gains, h, out, fmi=2):
    if not SYNCFMU.exists():
        pytest.fail(f"{SYNCFMU} is missing: tools/scripts/test.sh builds it with cargo test --release")
    commands.run([SYNCFMU, "simulate", name, "--gains", gains, "--comm-step", repr(h), "--out", out, "--fmus", DIST,
                  "--fmi", str(fmi)])
    suffix = "-fmi3" if fmi == 3 else ""
    return np.genfromtxt(out / f"{name}-{gains}-{h * 1e3:g}ms{suffix}.csv", delimiter=",", names=True)


# The Rust master runs the FMI 2.0 and the FMI 3.0 FMUs (DIST/fmi3/): both against fmpy's FMI 2.0 run.
@pytest.mark.parametrize("fmi", [2, 3], ids=["fmi2", "fmi3"])
@pytest.mark.parametrize("gains,h", CONFIGS, ids=[f"{g}-{h * 1e3:g}ms" for g, h in CONFIGS])
@pytest.mark.parametrize("name", all_scenarios())
def test_fmpy_and_the_rust_master_agree(simulate, tmp_path, name, gains, h, fmi):
    rust = rust_master(name, gains, h, tmp_path, fmi)
    py = simulate(name, gains, h)
    assert len(rust) == len(py)
    assert list(rust.dtype.names) == FIELDS
    for field in FIELDS:
        a, b = py[field], rust[field]
        assert np.abs(a - b).max() <= 1e-12 * max(1.0, np.abs(a).max()), field
    # And in fact exactly: the same FMUs given the same inputs in the same order.
    assert all(np.array_equal(py[f], rust[f]) for f in FIELDS)


def _policy_scenario(tmp_path, far: bool):
    """S1 shortened to 2 s at the default's 20-ms step; `far`: the slave starts 51 from the master, above
    attractor scale, where the adaptive policy follows the certificate."""
    from syncfmu import load_scenario
    scenario = load_scenario("s1")
    scenario.update(duration=2.0, comm_step=0.02)
    if far:
        scenario["slave_ic"] = [m + d for m, d in zip(scenario["master_ic"], [40.0, -30.0, 10.0])]
    law = "\n".join(f"{k} = {v!r}" for k, v in scenario["law"].items())
    name = "far" if far else "near"
    path = tmp_path / f"{name}.toml"
    path.write_text(
        f'name = "{name}"\ndescription = "step policy"\nduration = 2.0\ncomm_step = 0.02\ngains = "default"\n'
        f'master_ic = {scenario["master_ic"]!r}\nslave_ic = {scenario["slave_ic"]!r}\n\n[law]\n{law}\n')
    return scenario, path


@pytest.mark.parametrize("policy,far", [("certified", False), ("adaptive", True)])
def test_both_masters_take_the_same_variable_steps(fmus, tmp_path, policy, far):
    from syncfmu import run
    scenario, path = _policy_scenario(tmp_path, far)
    commands.run([SYNCFMU, "simulate", path, "--gains", "default", "--step-policy", policy, "--out", tmp_path,
                  "--fmus", DIST])
    rust = np.genfromtxt(tmp_path / f"{path.stem}-default-20ms-{policy}.csv", delimiter=",", names=True)
    py = run(fmus, scenario, "default", step_policy=policy)
    steps = np.diff(py["time"])
    # The policy did choose: steps below the scenario's 20 ms, and the last one ends at the duration.
    assert steps.min() < 0.02 / 10 and py["time"][-1] == 2.0
    assert len(rust) == len(py)
    assert all(np.array_equal(py[f], rust[f]) for f in FIELDS)
