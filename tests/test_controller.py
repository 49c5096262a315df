"""The packaged SyncController FMU through fmpy."""

import json

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from conftest import GAINS
from syncfmu import Instance

STATES = ["xm", "ym", "zm", "xs", "ys", "zs"]
OUTPUTS = ["u1", "u2", "u3", "e1", "e2", "e3", "e_norm"]
M, S = [1.5, -2.0, 30.0], [4.0, 5.5, 21.0]


def law(k, m, s):
    """The paper's law (eq. 10 with eq. 13), restated."""
    e = np.subtract(s, m)
    lin = np.dot(k, e)
    return [lin, m[2] * e[0] + s[0] * e[2] + lin, -m[1] * e[0] - s[0] * e[1] + lin]


def ready(controller, name="c"):
    c = Instance(controller, name)
    c.initialize()
    c.set(dict(zip(STATES, M + S)))
    return c


def test_fmpy_validation_finds_no_problems(controller):
    assert validate_fmu(str(controller.path)) == []


def test_model_structure_declares_direct_feedthrough(controller):
    deps = {u.variable.name: sorted(d.name for d in u.dependencies) for u in controller.description.outputs}
    # alpha too: u's output derivatives depend on it (docs/fmu-contracts.md §3), u itself does not.
    assert deps["u1"] == sorted(STATES + ["enable", "alpha"])
    assert deps["e1"] == ["xm", "xs"]
    assert deps["e_norm"] == sorted(STATES)
    assert controller.description.coSimulation.providesDirectionalDerivative


def test_gain_starts_at_the_packaged_default(controller):
    k = json.loads((GAINS / "default.json").read_text())["k"]
    starts = {v.name: float(v.start) for v in controller.description.modelVariables if v.name in ("k1", "k2", "k3")}
    assert [starts["k1"], starts["k2"], starts["k3"]] == k


def test_outputs_are_the_law_at_once(controller):
    c = ready(controller)
    k = c.get("k1", "k2", "k3")
    assert np.allclose(c.get("u1", "u2", "u3"), law(k, M, S), rtol=1e-15, atol=1e-13)
    assert c.get("e1", "e2", "e3") == [2.5, 7.5, -9.0]
    c.close()


def test_directional_derivatives_against_finite_differences(controller):
    c = ready(controller)
    outputs = [c.vr[n] for n in OUTPUTS]
    for j, name in enumerate(STATES):
        analytic = c.fmu.getDirectionalDerivative(outputs, [c.vr[name]], [1.0])
        d = 1e-6
        up, down = list(M + S), list(M + S)
        up[j] += d
        down[j] -= d
        c.set(dict(zip(STATES, up)))
        yp = np.array(c.get(*OUTPUTS))
        c.set(dict(zip(STATES, down)))
        ym = np.array(c.get(*OUTPUTS))
        c.set(dict(zip(STATES, M + S)))
        # Central differences of a quadratic law: exact up to rounding, about 1e-9 here.
        assert np.allclose(analytic, (yp - ym) / (2 * d), rtol=1e-6, atol=1e-6), name
    c.close()


def test_enable_toggles_mid_run(controller):
    c = ready(controller)
    on = c.get("u1", "u2", "u3")
    for step in range(5):
        c.set({"enable": step % 2 == 1})
        u = c.get("u1", "u2", "u3")
        assert u == ([0.0, 0.0, 0.0] if step % 2 == 0 else on)
        assert c.get("e1") == [2.5]
        c.step(1e-3)
    c.close()


def test_two_controllers_in_one_process(controller):
    a, b = ready(controller, "a"), ready(controller, "b")
    b.set({"k1": 1.0, "k2": 0.0, "k3": 0.0})
    assert a.get("u1") != b.get("u1")
    assert b.get("u1") == [2.5]
    a.close()
    b.close()


def test_bad_inputs(controller):
    c = ready(controller)
    with pytest.raises(FMICallException):
        c.fmu.setReal([c.vr["zs"]], [float("inf")])
    assert c.log[-1][2] == "fmi2SetReal: zs = inf is not a finite number"
    with pytest.raises(FMICallException):
        c.fmu.getDirectionalDerivative([c.vr["u1"]], [c.vr["enable"]], [1.0])
    assert "enable (Boolean), not Real" in c.log[-1][2]
    assert c.get("e3") == [-9.0]
    c.close()
