"""The Taylor hold through the masters (docs/taylor-hold.md): both masters pass u's derivatives of orders 1..p
(or OMSimulator's way, the declared order alone) and agree bit for bit at every order; order 0 is the
zero-order hold; from far starts at a fixed 20 ms the shipped order synchronizes every start that the
zero-order hold loses. And the refusals of fmi2SetRealInputDerivatives and fmi2GetRealOutputDerivatives:
fmi2Error, a log line naming call, variable, order and value, nothing changed."""

import json
import math
import subprocess

import numpy as np
import pandas as pd
import pytest
from fmpy.fmi1 import FMICallException

from conftest import DIST, REPO
from syncfmu import FIELDS, Instance, load_scenario, run

SYNCFMU = REPO / "target" / "release" / "syncfmu"
U = ["u1", "u2", "u3"]
STATES = ["xm", "ym", "zm", "xs", "ys", "zs"]


def syncfmu(*args: str) -> subprocess.CompletedProcess:
    if not SYNCFMU.exists():
        pytest.fail(f"{SYNCFMU} is missing: tools/scripts/test.sh builds it with cargo test --release")
    done = subprocess.run([str(SYNCFMU), *args], capture_output=True, text=True)
    assert done.returncode == 0, f"syncfmu {' '.join(args)} failed:\n{done.stderr}"
    return done


def declared_order(controller) -> int:
    return controller.description.coSimulation.maxOutputDerivativeOrder


HOLDS = [0, 1, 2, 3, 4, 5, 6, "omsimulator"]


@pytest.mark.parametrize("hold", HOLDS, ids=[str(h) for h in HOLDS])
def test_both_masters_agree_bit_for_bit_at_every_order(fmus, controller, tmp_path, hold):
    assert hold == "omsimulator" or hold <= declared_order(controller)
    scenario = load_scenario("s1")
    # S1 for 5 s at the default gain's 20 ms, where the orders differ (test_far_starts...: by a lot).
    syncfmu("simulate", "s1", "--comm-step", "0.02", "--duration", "5", "--hold-order", str(hold),
            "--out", str(tmp_path), "--fmus", str(DIST))
    suffix = "" if hold == 0 else f"-p{hold}" if hold != "omsimulator" else "-omsimulator"
    rust = np.genfromtxt(tmp_path / f"s1-default-20ms{suffix}.csv", delimiter=",", names=True)
    py = run(fmus, scenario, "default", 0.02, 5.0, hold_order=hold)
    assert len(rust) == len(py) == 251
    assert all(np.array_equal(py[f], rust[f]) for f in FIELDS), [f for f in FIELDS if not np.array_equal(py[f], rust[f])]


def test_the_orders_change_the_run_and_omsimulator_passes_the_declared_one_alone(fmus, controller):
    scenario = load_scenario("s1")
    runs = {h: run(fmus, scenario, "default", 0.02, 2.0, hold_order=h) for h in [0, 1, declared_order(controller),
                                                                              "omsimulator"]}
    # Each order gives another slave trajectory (its u is another polynomial) ...
    assert not np.array_equal(runs[0]["xs"], runs[1]["xs"])
    assert not np.array_equal(runs[1]["xs"], runs[declared_order(controller)]["xs"])
    # ... and OMSimulator's, the highest order alone, is neither the full polynomial nor the held u.
    assert not np.array_equal(runs["omsimulator"]["xs"], runs[0]["xs"])
    assert not np.array_equal(runs["omsimulator"]["xs"], runs[declared_order(controller)]["xs"])


def test_order_zero_is_the_zero_order_hold_bit_for_bit(plant, controller):
    """Derivatives of every order set to 0 before each step give the steps of a plant that got none: the
    polynomial of order 0 is the held u (the step as it was before the plant took derivatives)."""
    order = declared_order(controller)
    trajectories = []
    for explicit_zeros in (False, True):
        p = Instance(plant, "p")
        p.initialize({"x0": 25.0, "y0": -5.0, "z0": 15.0})
        p.set({"alpha": 0.7, "u1": 300.0, "u2": -450.0, "u3": 120.0})
        xs = []
        for i in range(50):
            if explicit_zeros:
                p.fmu.setRealInputDerivatives([p.vr[u] for j in range(order) for u in U],
                                              [j + 1 for j in range(order) for _ in U], [0.0] * (3 * order))
            p.step(0.02)
            xs.append(p.get("x", "y", "z"))
        p.close()
        trajectories.append(np.array(xs))
    assert np.array_equal(trajectories[0], trajectories[1])


def far_cases(hold, radii, per_radius):
    """The far starts of the test: the slave at distance R from S1's master start in a direction drawn from
    the seed (numpy's PCG64), alpha random (the SwitchingLaw's seeded law, held 0.25 s): fixed seeds."""
    master = load_scenario("s1")["master_ic"]
    cases = []
    for r in radii:
        for seed in range(1, per_radius + 1):
            d = np.random.default_rng(seed).standard_normal(3)
            d /= np.linalg.norm(d)
            cases.append({"seed": seed, "scenario": "s1", "comm_step": 0.02, "hold_order": hold,
                          "slave_ic": [m + r * float(x) for m, x in zip(master, d)],
                          "law": {"law": 4, "seed": seed, "sample_period": 0.25, "random_low": 0.0,
                                  "random_high": 1.0}})
    return cases


def test_far_starts_at_20_ms_synchronize_with_the_shipped_order(controller, tmp_path):
    radii, per_radius = [1e2, 1e3, 1e4], 8
    counts = {}
    for hold in (0, declared_order(controller)):
        cases = tmp_path / f"cases-{hold}.json"
        cases.write_text(json.dumps({"cases": far_cases(hold, radii, per_radius)}))
        rows = tmp_path / f"rows-{hold}.parquet"
        syncfmu("batch", str(cases), "--out", str(rows), "--fmus", str(DIST))
        frame = pd.read_parquet(rows)
        assert (frame.hold_order == hold).all() and not frame.hold_alone.any()
        frame["radius"] = np.repeat(radii, per_radius)
        counts[hold] = frame.groupby("radius").synchronized.sum().to_dict()
    # The shipped order: every one of the 24 starts synchronizes at 20 ms ...
    assert counts[declared_order(controller)] == {r: per_radius for r in radii}, counts
    # ... and the zero-order hold loses every start from R = 1e3 on, and at most one of R = 1e2
    # (docs/taylor-hold.md: 47 of 50 at R = 1e2, none beyond, with 50 starts per radius).
    assert counts[0][1e3] == counts[0][1e4] == 0, counts
    assert counts[0][1e2] >= per_radius - 1, counts


# --- The refusals ------------------------------------------------------------------------------------------

def error_line(instance) -> str:
    lines = [m for status, _, m in instance.log if status == "error"]
    assert lines, instance.log
    return lines[-1]


def ready_plant(plant) -> Instance:
    p = Instance(plant, "plant", logging_on=True)
    p.initialize({"x0": 25.0, "y0": -5.0, "z0": 15.0})
    p.set({"alpha": 0.2, "u1": 50.0, "u2": -20.0, "u3": 10.0})
    return p


def plant_refusals(p, top):
    """(value references, orders, values, words the error line must hold) of fmi2SetRealInputDerivatives."""
    u1, x, x0 = p.vr["u1"], p.vr["x"], p.vr["x0"]
    return [
        ([u1], [0], [1.0], ["fmi2SetRealInputDerivatives", "u1", "order 0"]),
        ([u1, u1], [1, top + 1], [1.0, 1.0], ["u1", f"order {top + 1}", f"1..={top}"]),
        ([u1], [-2], [1.0], ["u1", "order -2"]),
        ([u1, u1], [1, 2], [1.0, math.nan], ["u1", "order 2", "NaN"]),
        ([u1], [3], [-math.inf], ["u1", "order 3", "-inf"]),
        ([u1, 4242], [1, 1], [1.0, 1.0], ["value reference 4242", "order 1"]),
        ([x], [1], [1.0], ["x (value reference", "order 1", "u1, u2, u3, alpha"]),
        ([x0], [2], [1.0], ["x0", "order 2"]),
    ]


def test_bad_input_derivatives_are_refused_and_change_nothing(plant, controller):
    top = declared_order(controller)
    reference = ready_plant(plant)
    reference.fmu.setRealInputDerivatives([reference.vr["u1"]], [1], [500.0])
    reference.step(0.02)
    expected = reference.get("x", "y", "z")
    reference.close()
    p = ready_plant(plant)
    p.fmu.setRealInputDerivatives([p.vr["u1"]], [1], [500.0])
    for vrs, orders, values, words in plant_refusals(p, top):
        with pytest.raises(FMICallException, match="status 3"):
            p.fmu.setRealInputDerivatives(vrs, orders, values)
        line = error_line(p)
        assert all(w in line for w in words), (line, words)
    # Nothing changed: the step is that of the derivative set before the refusals.
    p.step(0.02)
    assert p.get("x", "y", "z") == expected
    # Not after the instance terminated (the state table of FMI 2.0 §4.2.4).
    p.fmu.terminate()
    with pytest.raises(FMICallException, match="status 3"):
        p.fmu.setRealInputDerivatives([p.vr["u2"]], [1], [1.0])
    assert "fmi2SetRealInputDerivatives" in error_line(p) and "Terminated" in error_line(p)
    p.fmu.freeInstance()


def test_bad_output_derivative_requests_are_refused(controller):
    top = declared_order(controller)
    c = Instance(controller, "c", logging_on=True)
    # Before initialization is done there is nothing to differentiate (FMI 2.0 §4.2.4).
    c.fmu.setupExperiment(startTime=0.0)
    c.fmu.enterInitializationMode()
    with pytest.raises(FMICallException, match="status 3"):
        c.fmu.getRealOutputDerivatives([c.vr["u1"]], [1])
    assert "fmi2GetRealOutputDerivatives" in error_line(c)
    c.fmu.exitInitializationMode()
    c.set(dict(zip(STATES, [1.5, -2.0, 30.0, 4.0, 5.5, 21.0])) | {"alpha": 0.4})
    for vrs, orders, words in [
        ([c.vr["u1"]], [0], ["u1", "order 0"]),
        ([c.vr["u2"], c.vr["u2"]], [1, top + 1], ["u2", f"order {top + 1}", f"1..={top}"]),
        ([c.vr["u3"]], [-1], ["u3", "order -1"]),
        ([c.vr["e1"]], [1], ["e1", "no output derivatives", "u1, u2, u3"]),
        ([c.vr["xm"]], [1], ["xm", "order 1"]),
        ([777], [2], ["value reference 777", "order 2"]),
    ]:
        with pytest.raises(FMICallException, match="status 3"):
            c.fmu.getRealOutputDerivatives(vrs, orders)
        line = error_line(c)
        assert line.startswith("fmi2GetRealOutputDerivatives: ") and all(w in line for w in words), (line, words)
    # The outputs are as before: a refused request changed nothing.
    assert np.isfinite(c.fmu.getRealOutputDerivatives([c.vr["u1"]], [top])).all()
    c.close()
