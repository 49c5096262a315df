"""The model exchange API of the packaged FMUs under the random fuzzer (issue 23, docs/reliability.md): a
short run in the suite, 10^6 calls as a long test (`pytest -m long`), the oracles shown to see the breaches
they are for, and a planted finding replayed and minimised."""

import math
import types

import pytest

import fmi_fuzz
from fuzz import Fuzzer, rules
from fuzz.fmus import CO_SIMULATION_ONLY, DISCARD, ERROR, MODEL_EXCHANGE_API, OK
from test_reliability import TIME_LIMIT, fmu_dir, models  # noqa: F401 (fixtures)

# The suite's share: a few seconds. The long test and tools/bench/fuzz.sh run more.
CALLS, BATCH = 30_000, 15_000
LONG_CALLS, LONG_BATCH = 1_000_000, 50_000
EVERY_FUNCTION = set(MODEL_EXCHANGE_API) | set(CO_SIMULATION_ONLY)


def check(report, calls):
    assert report["findings"] == {}, "\n".join(report["examples"])
    assert report["calls"] >= calls
    # Every function of model exchange, and co-simulation's own refused on a model exchange instance.
    assert set(report["per_function"]) == EVERY_FUNCTION, sorted(EVERY_FUNCTION - set(report["per_function"]))
    for status in ("fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error"):
        assert report["statuses"][status] > 0, report["statuses"]
    assert report["slowest_call_s"] < TIME_LIMIT


def test_random_model_exchange_calls_find_nothing(fmu_dir):  # noqa: F811
    check(fmi_fuzz.fuzz(fmu_dir, CALLS, BATCH, seed=23, time_limit=TIME_LIMIT, interfaces=("me",)), CALLS)


@pytest.mark.long
def test_a_million_model_exchange_calls_find_nothing(fmu_dir):  # noqa: F811
    check(fmi_fuzz.fuzz(fmu_dir, LONG_CALLS, LONG_BATCH, seed=2323, time_limit=TIME_LIMIT, interfaces=("me",)),
          LONG_CALLS)


def fake(models, **functions):  # noqa: F811
    """A fuzzer and a model exchange instance of the plant whose C functions are these Python ones (each
    returns a status and fills its out-arguments as told): the oracles judged on breaches made to order."""
    fz = Fuzzer([models["UnifiedChaoticSystem"]], 1, None, ("me",))
    lib = types.SimpleNamespace(**functions)
    live = fz.live_of(models["UnifiedChaoticSystem"], lib, 1, 0, "me")
    return fz, live


def test_the_oracles_see_what_they_are_for(models):  # noqa: F811
    def nan_derivatives(c, array, n):
        for i in range(n):
            array[i] = math.nan if i == 1 else 1.0
        return OK

    fz, live = fake(models, fmi2GetDerivatives=nan_derivatives)
    live.phase = "continuous"
    fz.rng.random = lambda: 0.5  # no NULL arrays
    fz.vector(live, "fmi2GetDerivatives", 3)
    assert fz.findings == {"non-finite": 1}, fz.examples

    def past_event(c, info):
        info._obj.__init__(0, 0, 0, 0, 1, 4.0)  # (info is byref(an EventInfo))
        return OK

    fz, live = fake(models, fmi2NewDiscreteStates=past_event)
    live.phase, live.time = "event", 5.0
    fz.rng.random = lambda: 0.5
    fz.new_discrete_states(live)
    assert fz.findings == {"event-in-past": 1}, fz.examples

    # A forbidden call accepted: fmi2SetTime before initialization, fmi2NewDiscreteStates between events.
    fz, live = fake(models, fmi2SetTime=lambda c, t: OK)
    fz.set_time(live, 1.0)
    live.phase = "continuous"
    fz.call(live, "fmi2NewDiscreteStates", lambda c, i: OK, 1, None)
    assert fz.findings == {"forbidden-accepted": 2}, fz.examples
    # A change of a discrete input between events accepted; an unchanged one refused.
    model = models["SyncController"]
    enable = next(v.vr for v in model.variables if v.name == "enable")
    assert rules.expected_set(model, "Boolean", "continuous", [enable], [0], False, {enable: 1.0}) is False
    assert rules.expected_set(model, "Boolean", "continuous", [enable], [2], False, {enable: 1.0}) is True
    assert rules.expected_set(model, "Boolean", "continuous", [enable], [1], False, None) is None
    assert rules.expected_set(model, "Boolean", "terminated", [enable], [1], False, {enable: 1.0}) is False
    assert rules.expected_set(model, "Boolean", "event", [enable], [0], False, None) is True

    # An FMU state the FMU wrote and then refuses.
    fz, live = fake(models, fmi2DeSerializeFMUstate=lambda c, b, n, p: ERROR)
    live.phase = "event"
    blob = fmi_fuzz.reseal(b"SYNCFMU\0" + bytes(60))
    fz.call(live, "fmi2DeSerializeFMUstate", live.lib.fmi2DeSerializeFMUstate, 1, blob, len(blob), None,
            expect=True, refused="refused-own-state")
    assert "refused-own-state" in fz.findings, fz.examples
    # fmi2Discard before initialization ends: none is documented there.
    fz, live = fake(models)
    live.phase = "init"
    fz.call(live, "fmi2GetReal", lambda *a: DISCARD, 1, None, 0, None)
    assert "odd" in fz.findings, fz.examples


def test_a_planted_finding_replays_and_minimises(fmu_dir):  # noqa: F811
    # The oracle told, wrongly, that fmi2EnterEventMode is forbidden in event mode (the FMU accepts it
    # there, docs/fmu-contracts.md): the run finds it, and the minimiser keeps the few actions it needs.
    planted = ("fmi2EnterEventMode:event",)
    result = fmi_fuzz.minimise(fmu_dir, 7, 2_000, TIME_LIMIT, ("me",), forbid=planted)
    assert result["found"] and result["kind"] == "forbidden-accepted", result
    assert result["reproduced"], result
    assert len(result["actions"]) <= 6 < result["from"], result
    assert any("event] fmi2EnterEventMode" in line and line.endswith("fmi2OK") for line in result["trace"]), \
        result["trace"]
    # The same actions replay to the same calls.
    again = fmi_fuzz.run_batch(fmu_dir, 7, 0, TIME_LIMIT, interfaces=("me",), actions=result["actions"], trace=True,
                               forbid=planted)
    assert again["trace"] == result["trace"]
