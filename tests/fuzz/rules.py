"""What the fuzzer holds the FMUs to, restated from FMI 2.0 and the project's documentation (never from the
runtime's code): the state tables of both interfaces (§4.2.4 co-simulation, §3.2.3 model exchange, the
Reference FMUs' masks agree), which variable may be set in which state (§2.2.7, §3.2.3), and the one
deliberate departure docs/fmu-contracts.md §6 states: a set that the state forbids but that changes no
value is accepted.

The fuzzer's belief of an instance's state is a phase: instantiated, init, then stepping and failed
(co-simulation) or event and continuous (model exchange), terminated, fatal, or unknown (after a call
whose effect it cannot tell, where it checks no table until it knows again)."""

from __future__ import annotations

from .fmus import Model, value_error

CS_PHASES = ("instantiated", "init", "stepping", "failed", "terminated")
ME_PHASES = ("instantiated", "init", "event", "continuous", "terminated")
# The state codes of a serialized FMU state (README, "FMU states"), as phases.
STATE_CODES = {1: "instantiated", 2: "init", 3: "stepping", 4: "failed", 5: "terminated", 8: "event",
               9: "continuous"}


def _table(alive, rows):
    """A state table: function -> the phases that allow it; `alive` is every phase but fatal."""
    table = {}
    for phases, names in rows:
        for name in names.split():
            table["fmi2" + name] = set(alive if phases == "alive" else phases.split())
    return table


_EVERYWHERE = ("alive", "SetDebugLogging Reset GetFMUstate SetFMUstate FreeFMUstate SerializedFMUstateSize "
               "SerializeFMUstate DeSerializeFMUstate")
CO_SIMULATION = _table(CS_PHASES, [
    _EVERYWHERE,
    ("instantiated", "SetupExperiment EnterInitializationMode"),
    ("init", "ExitInitializationMode"),
    ("stepping failed", "Terminate"),
    ("init stepping failed terminated", "GetReal GetInteger GetBoolean GetString GetDirectionalDerivative"),
    ("instantiated init stepping", "SetReal SetInteger SetBoolean SetString SetRealInputDerivatives"),
    ("stepping failed terminated", "GetRealOutputDerivatives GetStatus GetRealStatus GetIntegerStatus "
                                   "GetBooleanStatus GetStringStatus"),
    ("stepping", "DoStep"),
    ("", "CancelStep"),  # only in StepInProgress, which a synchronous step never leaves behind
    ("", "SetTime SetContinuousStates GetContinuousStates GetDerivatives GetEventIndicators "
         "GetNominalsOfContinuousStates CompletedIntegratorStep EnterEventMode NewDiscreteStates "
         "EnterContinuousTimeMode"),
])
MODEL_EXCHANGE = _table(ME_PHASES, [
    _EVERYWHERE,
    ("instantiated", "SetupExperiment EnterInitializationMode"),
    ("init", "ExitInitializationMode"),
    ("event continuous", "Terminate EnterEventMode SetTime"),
    ("init event continuous terminated", "GetReal GetInteger GetBoolean GetString GetDirectionalDerivative "
                                         "GetEventIndicators GetContinuousStates"),
    # fmi2SetInteger and fmi2SetBoolean in continuous-time mode: the standard forbids them; the FMU
    # accepts the ones that change nothing (settable() below decides).
    ("instantiated init event continuous", "SetReal SetInteger SetBoolean"),
    ("instantiated init event", "SetString"),
    ("event", "NewDiscreteStates EnterContinuousTimeMode"),
    ("continuous", "CompletedIntegratorStep SetContinuousStates"),
    ("event continuous terminated", "GetDerivatives"),
    ("instantiated event continuous terminated", "GetNominalsOfContinuousStates"),
    ("", "SetRealInputDerivatives GetRealOutputDerivatives DoStep CancelStep GetStatus GetRealStatus "
         "GetIntegerStatus GetBooleanStatus GetStringStatus"),
])


def allowed(interface: str, name: str, phase: str) -> bool | None:
    """Whether the interface's table allows this call in this phase; None where the fuzzer cannot tell
    (the phase unknown, or a function outside the tables: fmi2Instantiate, fmi2FreeInstance)."""
    table = MODEL_EXCHANGE if interface == "me" else CO_SIMULATION
    if phase == "unknown" or name not in table:
        return None
    return phase in table[name]


def set_kind(phase: str) -> str | None:
    """Which of §2.2.7's cases a set in this phase falls under: setup (before initialization ends), event
    (a communication point, event mode), continuous (between events), or None (no set: failed,
    terminated)."""
    return {"instantiated": "setup", "init": "setup", "stepping": "event", "event": "event",
            "continuous": "continuous"}.get(phase)


def may_change(v, kind: str) -> bool:
    """Whether the importer may change v now: inputs and exact parameters before initialization ends,
    inputs and tunable parameters after it, only continuous inputs between events."""
    if v.causality not in ("input", "parameter"):
        return False
    if kind == "setup":
        return True
    if kind == "event":
        return v.causality == "input" or v.variability == "tunable"
    return v.causality == "input" and v.variability == "continuous"


def as_value(v, raw) -> float:
    """The value a set of `raw` gives v (fmi2Boolean: anything but fmi2False is true)."""
    if v.type == "Boolean":
        return 1.0 if raw != 0 else 0.0
    return float(raw)


def expected_set(model: Model, kind: str, phase: str, vrs: list[int], raws: list, null: bool,
                 current: dict | None) -> bool | None:
    """Whether fmi2Set<kind> of these values must succeed (True) or be refused (False); None where the
    fuzzer cannot tell (the phase unknown, or a value it would have to compare with one it does not know).
    All or nothing: one refused value refuses the call."""
    if phase == "unknown":
        return None
    which = set_kind(phase)
    if which is None or (null and vrs):
        return False
    unsure = False
    for vr, raw in zip(vrs, raws):
        v = model.by_vr.get(vr)
        if v is None or v.type != kind:
            return False
        x = as_value(v, raw)
        if value_error(v, x) or v.causality not in ("input", "parameter"):
            return False
        if may_change(v, which):
            continue
        # docs/fmu-contracts.md §6: a set to the value the variable holds changes nothing and is accepted.
        if current is None or vr not in current:
            unsure = True
        elif current[vr] != x:
            return False
    return None if unsure else True
