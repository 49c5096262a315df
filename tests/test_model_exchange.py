"""The packaged FMUs through FMI 2.0 model exchange, with fmpy as the importer: the importer integrates
(CVode), the FMU answers with derivatives and time events. References are the paper's equations and the
laws restated in reference.py, never the code under test."""

import ctypes

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi2 import FMU2Model
from fmpy.validation import validate_fmu

from reference import free_run, law_values, unified

STATES = ("x", "y", "z")


def _pointer(a: np.ndarray):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


def set_states(fmu: FMU2Model, x):
    a = np.ascontiguousarray(x, dtype=float)
    fmu.setContinuousStates(_pointer(a), len(a))


def get_vector(method, n: int) -> np.ndarray:
    """fmi2GetContinuousStates, fmi2GetDerivatives, ... into a fresh array."""
    a = np.full(n, np.nan)
    method(_pointer(a), n)
    return a


def model(unzipped, name="me") -> FMU2Model:
    md = unzipped.description
    fmu = FMU2Model(guid=md.guid, unzipDirectory=unzipped.directory,
                    modelIdentifier=md.modelExchange.modelIdentifier, instanceName=name)
    fmu.instantiate()
    return fmu


def continuous_time(fmu: FMU2Model, start_values=None, vr=None):
    """Initialization, the first event iteration, continuous-time mode: where an integrator starts."""
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in (start_values or {}).items():
        fmu.setReal([vr[name]], [value])
    fmu.exitInitializationMode()
    info = fmu.newDiscreteStates()
    fmu.enterContinuousTimeMode()
    return info


@pytest.mark.parametrize("identifier", ["UnifiedChaoticSystem", "SyncController", "SwitchingLaw"])
def test_fmpy_validation_finds_no_problems(fmus, identifier):
    unzipped = fmus[identifier]
    assert validate_fmu(str(unzipped.path)) == []
    md = unzipped.description
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier == identifier


def test_plant_declares_its_states_and_their_dependencies(plant):
    md = plant.description
    assert md.numberOfContinuousStates == 3 and md.numberOfEventIndicators == 0
    derivatives = {u.variable.name: (u.variable.derivative.name, sorted(d.name for d in u.dependencies))
                   for u in md.derivatives}
    # From the equations: x' needs alpha, u1, x, y; y' and z' need alpha, their u and all three states.
    assert derivatives == {
        "der(x)": ("x", ["alpha", "u1", "x", "y"]),
        "der(y)": ("y", ["alpha", "u2", "x", "y", "z"]),
        "der(z)": ("z", ["alpha", "u3", "x", "y", "z"]),
    }
    initial = {u.variable.name: sorted(d.name for d in u.dependencies) for u in md.initialUnknowns}
    assert initial["der(y)"] == ["alpha", "u2", "x0", "y0", "z0"]
    assert initial["x"] == ["x0"]


@pytest.mark.parametrize("alpha", [0.0, 0.8, 1.0], ids=["Lorenz", "Lu", "Chen"])
def test_cvode_on_the_plant_matches_scipy(plant, alpha):
    """The same figure as the co-simulation plant test: within 1e-6 of DOP853 over 2 s. CVode (BDF) at
    rtol 1e-12 (abstol = rtol x nominal 1) reaches it on the chaotic system; the looser rtol 1e-6 does
    not, so the comparison has teeth."""
    def run(rtol):
        result = simulate_fmu(str(plant.path), fmi_type="ModelExchange", solver="CVode", stop_time=2.0,
                              relative_tolerance=rtol, output_interval=1e-3, start_values={"alpha": alpha},
                              record_events=False)
        states = np.stack([result[n] for n in STATES], axis=1)
        return result, np.abs(states - free_run(alpha, result["time"])).max()

    result, error = run(1e-12)
    assert len(result) == 2001 and result["time"][-1] == pytest.approx(2.0)
    assert error < 1e-6, f"alpha {alpha}: max error {error:.3g}"
    _, loose = run(1e-6)
    assert loose > 1e-5, f"rtol 1e-6 gives {loose:.3g}: the test would not see a wrong derivative"


def test_derivatives_and_jacobian_are_the_equations(plant):
    """fmi2GetDerivatives is the paper's right-hand side at any state and input; the directional
    derivative is its Jacobian, against central differences of the restated equations."""
    vr = plant.vr
    fmu = model(plant)
    continuous_time(fmu, {"alpha": 0.3}, vr)
    rng = np.random.default_rng(3)
    states = [vr[n] for n in STATES]
    derivatives = [vr[f"der({n})"] for n in STATES]
    for _ in range(5):
        s, u, alpha = rng.uniform(-30, 30, 3), rng.uniform(-50, 50, 3), rng.uniform(0, 1)
        set_states(fmu, s)
        fmu.setReal([vr["u1"], vr["u2"], vr["u3"], vr["alpha"]], [*u, alpha])
        assert np.allclose(get_vector(fmu.getDerivatives, 3), unified(alpha, s, u), rtol=1e-14, atol=1e-12)
        assert np.array_equal(fmu.getReal(derivatives), get_vector(fmu.getDerivatives, 3))
        for j, known in enumerate([*states, vr["alpha"]]):
            column = fmu.getDirectionalDerivative(derivatives, [known], [1.0])
            d = 1e-6
            e = np.zeros(3)
            if j < 3:
                e[j] = d
                numeric = (unified(alpha, s + e, u) - unified(alpha, s - e, u)) / (2 * d)
            else:
                numeric = (unified(alpha + d, s, u) - unified(alpha - d, s, u)) / (2 * d)
            # The equations are quadratic: central differences are exact up to rounding, ~1e-8 here.
            assert np.allclose(column, numeric, rtol=0, atol=1e-6), (j, column, numeric)
    fmu.terminate()
    fmu.freeInstance()


def test_the_law_returns_its_steps_at_the_exact_event_times(switching):
    """S1's law (steps at 10 s and 20 s) and S6's square waves: fmpy stops at each announced time event
    and records the value before and after it; between events the value is that of the law."""
    result = simulate_fmu(str(switching.path), fmi_type="ModelExchange", stop_time=30.0, output_interval=0.5,
                          output=["alpha", "enable"], start_values={"law": 5, "enable_law": 1})
    t, alpha = result["time"], result["alpha"]
    # Square wave: delay 5, period 20, duty 0.5 -> edges at 5, 15, 25; enable: edges every 5 s from 5.
    for edge in [5.0, 15.0, 25.0]:
        at = np.flatnonzero(t == edge)
        assert len(at) == 2, f"one row before and one after the event at {edge}: {t[(t > edge - 1) & (t < edge + 1)]}"
        assert alpha[at[0]] != alpha[at[1]]
    expected_alpha, expected_enable = law_values({"law": 5, "enable_law": 1}, t)
    after = np.r_[t[1:] != t[:-1], True]   # the last row of each instant: the value after any event
    assert np.array_equal(alpha[after], expected_alpha[after])
    assert np.array_equal(result["enable"][after], expected_enable[after])

    steps = simulate_fmu(str(switching.path), fmi_type="ModelExchange", stop_time=30.0, output_interval=0.7,
                         output=["alpha"])
    t, alpha = steps["time"], steps["alpha"]
    jumps = t[1:][alpha[1:] != alpha[:-1]]
    assert list(jumps) == [10.0, 20.0], "the steps, at their exact instants (0.7 s output grid)"


def test_sampled_law_announces_every_sample(switching):
    start = {"law": 2, "sample_period": 0.25, "sine_omega": 1.0}
    result = simulate_fmu(str(switching.path), fmi_type="ModelExchange", stop_time=2.0, output_interval=1.0,
                          output=["alpha"], start_values=start)
    t = result["time"]
    instants = np.unique(t[1:][t[1:] == t[:-1]])
    assert np.allclose(instants, np.arange(1, 9) * 0.25), "every sample, the one at the stop time too"
    expected, _ = law_values(start, result["time"])
    after = np.r_[t[1:] != t[:-1], True]
    assert np.array_equal(result["alpha"][after], expected[after])


def test_fmu_state_round_trip_in_model_exchange(plant):
    """Get, serialize, deserialize and set the state in continuous-time mode: the derivatives and
    states come back bit for bit."""
    vr = plant.vr
    fmu = model(plant)
    continuous_time(fmu, {"alpha": 1.0}, vr)
    fmu.setTime(0.5)
    state = fmu.getFMUstate()
    blob = fmu.serializeFMUstate(state)
    before = get_vector(fmu.getDerivatives, 3), get_vector(fmu.getContinuousStates, 3)
    fmu.setTime(0.7)
    set_states(fmu, [1.0, 2.0, 3.0])
    fmu.setReal([vr["u1"]], [5.0])
    assert list(get_vector(fmu.getContinuousStates, 3)) == [1.0, 2.0, 3.0]
    fmu.setFMUstate(fmu.deSerializeFMUstate(blob))
    after = get_vector(fmu.getDerivatives, 3), get_vector(fmu.getContinuousStates, 3)
    assert [list(a) for a in after] == [list(b) for b in before]
    assert fmu.getReal([vr["u1"]]) == [0.0]
    fmu.freeFMUstate(state)
    fmu.terminate()
    fmu.freeInstance()


def test_unchanged_inputs_set_between_events_pass_silently(controller):
    """OMSimulator's way (issue 21): after the event iteration, back in continuous-time mode, every
    connected input is set again, the Boolean enable included. Unchanged, that passes with no message at
    warning level or above; enable switched off between events is refused, naming the rule."""
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import (calloc, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                           fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, free)
    from fmpy.logging import addLoggerProxy

    messages = []
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(
        lambda env, name, status, category, text: messages.append((status, text.decode())))
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(ctypes.byref(callbacks))
    md, vr = controller.description, controller.vr
    fmu = FMU2Model(guid=md.guid, unzipDirectory=controller.directory,
                    modelIdentifier=md.modelExchange.modelIdentifier, instanceName="controller")
    fmu.instantiate(callbacks=callbacks)
    continuous_time(fmu)
    states = [vr[n] for n in ("xm", "ym", "zm", "xs", "ys", "zs")]
    for t in (0.1, 0.2):
        fmu.setTime(t)
        fmu.setReal(states, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
        fmu.setBoolean([vr["enable"]], [True])
    assert [m for m in messages if m[0] >= 1] == []
    assert fmu.getReal([vr["u1"]]) != [0.0], "still enabled"
    with pytest.raises(FMICallException):
        fmu.setBoolean([vr["enable"]], [False])
    assert messages[-1] == (3, "fmi2SetBoolean: enable = false cannot be set in continuous-time mode: only "
                               "continuous inputs can, the rest at events"), messages
    fmu.freeInstance()
