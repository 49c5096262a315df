"""The FMI 3.0 API of the packaged plant through fmpy's FMU3Slave and FMU3Model, as an FMI 3.0 importer
calls it: the bad-input matrix of FMI 2.0's tests (test_plant.py) in FMI 3.0's words (each refusal an
fmi3Error with a log line naming the function, the variable and the value, the instance unchanged and
usable), wrong array lengths and NULL pointers, wrong-state calls, a corrupted serialized state, a step
that fails (fmi3Discard, the state of its start kept, still in Step Mode), the importer's tolerance, and
the FMU states of both interfaces."""

import ctypes as C

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Model, FMU3Slave, fmi3Float64, fmi3ValueReference

from conftest import DIST

STATES = ["x", "y", "z"]
STATUS = ["ok", "warning", "discard", "error", "fatal"]


@pytest.fixture(scope="module")
def plant3(tmp_path_factory):
    path = DIST / "fmi3" / "UnifiedChaoticSystem.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `cargo syncfmu package` first")
    directory = extract(str(path), unzipdir=str(tmp_path_factory.mktemp("fmi3") / "plant"))
    md = read_model_description(directory)
    return directory, md, {v.name: v.valueReference for v in md.modelVariables}


class Plant3:
    """One FMI 3.0 instance of the plant; `log` collects (status, category, message) from its callback."""

    def __init__(self, plant3, name, interface="cs", logging_on=False):
        directory, md, self.vr = plant3
        self.log = []
        kind = FMU3Slave if interface == "cs" else FMU3Model
        self.fmu = kind(guid=md.guid, unzipDirectory=directory, modelIdentifier="UnifiedChaoticSystem",
                        instanceName=name)

        def record(env, status, category, message):
            self.log.append((STATUS[status], category.decode(), message.decode()))

        self.fmu.instantiate(loggingOn=logging_on, logMessage=record)
        self.time = 0.0

    def initialize(self, values=None, tolerance=None):
        self.fmu.enterInitializationMode(tolerance=tolerance, startTime=0.0)
        for name, value in (values or {}).items():
            self.fmu.setFloat64([self.vr[name]], [value])
        self.fmu.exitInitializationMode()

    def get(self, *names):
        return self.fmu.getFloat64([self.vr[n] for n in names])

    def step(self, h):
        self.fmu.doStep(self.time, h)
        self.time += h


BAD_INPUTS = [
    ("alpha above 1", lambda f, vr: f.setFloat64([vr["alpha"]], [1.5]), "alpha = 1.5 is outside its range [0.0, 1.0]"),
    ("alpha NaN", lambda f, vr: f.setFloat64([vr["alpha"]], [float("nan")]), "alpha = NaN is not a finite number"),
    ("u1 infinite", lambda f, vr: f.setFloat64([vr["u1"]], [float("inf")]), "u1 = inf is not a finite number"),
    ("unknown value reference", lambda f, vr: f.setFloat64([999], [1.0]), "unknown value reference 999"),
    ("wrong type", lambda f, vr: f.setInt32([vr["alpha"]], [1]), "is alpha (Float64), not Int32"),
    ("a type no variable has", lambda f, vr: f.setFloat32([vr["alpha"]], [0.5]),
     "is alpha (Float64), not Float32: this FMU has no Float32 variables"),
    ("output", lambda f, vr: f.setFloat64([vr["x"]], [1.0]), "x cannot be set: its causality is output"),
    ("time", lambda f, vr: f.setFloat64([vr["time"]], [1.0]), "is time, the independent variable"),
    ("fixed parameter after init", lambda f, vr: f.setFloat64([vr["x0"]], [1.0]), "x0 is a fixed parameter"),
    ("fixed Int32 after init", lambda f, vr: f.setInt32([vr["solver"]], [1]), "solver is a fixed parameter"),
    ("too many values", lambda f, vr: f.setFloat64([vr["alpha"]], [0.1, 0.2]),
     "nValues = 2, nValueReferences = 1: every variable of this FMU is a scalar"),
    ("too few values out", lambda f, vr: f.getFloat64([vr["x"], vr["y"]], nValues=1), "nValues = 1"),
    ("NULL values", lambda f, vr: f.fmi3SetFloat64(f.component, (fmi3ValueReference * 1)(vr["alpha"]), 1, None, 1),
     "fmi3SetFloat64: values[] is NULL"),
    ("negative step", lambda f, vr: f.doStep(0.0, -1e-3), "communicationStepSize = -0.001 must be positive"),
    ("wrong time", lambda f, vr: f.doStep(0.5, 1e-3), "does not match the FMU's time"),
    ("a step below the time's resolution", lambda f, vr: f.doStep(0.0, 0.0), "must be positive"),
    ("NULL out-argument", lambda f, vr: f.fmi3DoStep(f.component, 0.0, 1e-3, False, None, None, None, None),
     "fmi3DoStep: eventHandlingNeeded is NULL"),
]


@pytest.mark.parametrize("case,call,expected", BAD_INPUTS, ids=[c[0] for c in BAD_INPUTS])
def test_bad_input_is_refused_and_the_instance_keeps_working(plant3, case, call, expected):
    p = Plant3(plant3, "bad")
    p.initialize({"alpha": 0.3})
    before = p.get("alpha", "u1", *STATES, "time")
    with pytest.raises(FMICallException, match="status 3"):
        call(p.fmu, p.vr)
    status, category, message = p.log[-1]
    assert (status, category) == ("error", "logStatusError")
    assert expected in message, message
    assert message.startswith("fmi3"), message
    assert p.get("alpha", "u1", *STATES, "time") == before
    p.step(1e-3)
    assert p.get("x") != before[2:3]
    assert p.get("time") == [1e-3]


def test_a_huge_step_is_bounded(plant3):
    """A step of 10^6 s: refused or failed within a bounded time, never left running; the state of its start
    kept either way."""
    p = Plant3(plant3, "huge")
    p.initialize()
    before = p.get(*STATES)
    with pytest.raises(FMICallException) as refused:
        p.fmu.doStep(0.0, 1e6)
    assert refused.value.status == 2, p.log
    assert "step from t = 0.0 by h = 1000000.0 failed" in p.log[-1][2], p.log
    assert p.get(*STATES, "time") == [*before, 0.0]
    p.step(1e-3)


def test_calls_in_the_wrong_state_are_refused_by_name(plant3):
    p = Plant3(plant3, "order")
    with pytest.raises(FMICallException):
        p.fmu.doStep(0.0, 1e-3)
    assert p.log[-1][2] == "fmi3DoStep: not allowed in state Instantiated"
    with pytest.raises(FMICallException):
        p.fmu.getFloat64([p.vr["x"]])
    assert p.log[-1][2] == "fmi3GetFloat64: not allowed in state Instantiated"
    p.initialize()
    with pytest.raises(FMICallException):
        p.fmu.enterEventMode()
    assert "hasEventMode = false" in p.log[-1][2]
    with pytest.raises(FMICallException):
        p.fmu.fmi3SetTime(p.fmu.component, 1.0)
    assert p.log[-1][2] == "fmi3SetTime: not allowed in state StepMode"
    p.step(1e-3)


def test_a_wrong_token_is_refused_at_instantiate(plant3):
    directory, _, _ = plant3
    fmu = FMU3Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=directory,
                    modelIdentifier="UnifiedChaoticSystem", instanceName="stale")
    log = []
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate(logMessage=lambda env, status, category, message: log.append(message.decode()))
    assert log and log[0].startswith("fmi3InstantiateCoSimulation: instantiationToken"), log


def test_corrupted_serialized_state_is_refused(plant3):
    p = Plant3(plant3, "corrupt")
    p.initialize()
    blob = bytearray(p.fmu.serializeFMUState(p.fmu.getFMUState()))
    blob[40] ^= 0xFF
    with pytest.raises(FMICallException):
        p.fmu.deserializeFMUState(bytes(blob))
    assert "checksum" in p.log[-1][2]
    p.step(1e-3)


def test_a_failed_step_keeps_its_start_and_step_mode(plant3):
    p = Plant3(plant3, "blow-up")
    p.initialize({"x0": 1e150, "z0": -1e150})
    last = fmi3Float64(-1.0)
    flags = [C.c_bool() for _ in range(3)]
    # fmpy's unchecked binding of fmi3DoStep: its status is the point.
    status = p.fmu._functions["fmi3DoStep"](p.fmu.component, 0.0, 0.1, False, *[C.byref(f) for f in flags],
                                            C.byref(last))
    assert status == 2, p.log
    assert p.log[-1][:2] == ("discard", "logStatusDiscard")
    assert last.value == 0.0, "lastSuccessfulTime: the step's start"
    assert p.get("x", "z", "time") == [1e150, -1e150, 0.0]
    # FMI 3.0: the FMU is in the state it was in before the call (Step Mode): it may be asked again.
    p.fmu.setFloat64([p.vr["alpha"]], [0.5])
    p.fmu.reset()
    p.initialize()
    p.step(1e-3)


def test_a_tolerance_from_enter_initialization_mode_is_adopted_and_logged(plant3):
    default = float(next(v.start for v in plant3[1].modelVariables if v.name == "rel_tol"))
    p = Plant3(plant3, "told", logging_on=True)
    p.initialize(tolerance=1e-4)
    line = ("ok", "logInfo", f"fmi3EnterInitializationMode: tolerance = {1e-4!r} adopted as rel_tol (was {default!r})")
    assert line in p.log, p.log
    assert p.get("rel_tol") == [1e-4]


@pytest.mark.parametrize("interface", ["cs", "me"])
def test_fmu_states_restore_either_interface(plant3, interface):
    p = Plant3(plant3, "state", interface=interface)
    p.initialize({"alpha": 0.5})
    if interface == "me":
        p.fmu.updateDiscreteStates()
        p.fmu.enterContinuousTimeMode()
    state = p.fmu.getFMUState()
    before = p.get(*STATES, "time")
    if interface == "cs":
        p.step(0.01)
    else:
        p.fmu.setTime(0.5)
        p.fmu.setContinuousStates((fmi3Float64 * 3)(1.0, 2.0, 3.0), 3)
    assert p.get(*STATES, "time") != before
    p.fmu.setFMUState(p.fmu.deserializeFMUState(p.fmu.serializeFMUState(state)))
    assert p.get(*STATES, "time") == before
    derivatives = (fmi3Float64 * 3)()
    if interface == "me":
        p.fmu.getContinuousStateDerivatives(derivatives, 3)
        assert np.all(np.isfinite(list(derivatives)))
