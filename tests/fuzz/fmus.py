"""The FMUs as their modelDescription.xml describes them, and their C API (both interfaces) through ctypes."""

from __future__ import annotations

import ctypes as C
import math
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

STATUS = ["fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending"]
OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)
MODELS = ("UnifiedChaoticSystem", "SyncController", "SwitchingLaw")
# fmi2Type
MODEL_EXCHANGE, CO_SIMULATION = 0, 1


@dataclass
class Variable:
    name: str
    vr: int
    type: str  # Real, Integer, Boolean
    causality: str
    variability: str
    start: float | None
    min: float | None
    max: float | None


@dataclass
class Model:
    identifier: str
    guid: str
    library: Path
    variables: list[Variable]
    # Model exchange: the continuous states and their derivatives in the order of ModelStructure/Derivatives
    # (the order of fmi2GetContinuousStates), and numberOfEventIndicators.
    states: list[Variable] = field(default_factory=list)
    derivatives: list[Variable] = field(default_factory=list)
    event_indicators: int = 0
    # CoSimulation's capability flags for input and output derivatives (issue 19).
    can_interpolate_inputs: bool = False
    max_output_derivative_order: int = 0
    by_type: dict = field(default_factory=dict)
    by_vr: dict = field(default_factory=dict)

    def __post_init__(self):
        for t in ("Real", "Integer", "Boolean"):
            self.by_type[t] = [v for v in self.variables if v.type == t]
        self.by_vr = {v.vr: v for v in self.variables}


def load_model(directory: Path) -> Model:
    root = ET.parse(directory / "modelDescription.xml").getroot()
    identifier = root.find("CoSimulation").get("modelIdentifier")
    variables, derivative_of = [], {}
    for index, sv in enumerate(root.find("ModelVariables"), start=1):
        kind = next(child for child in sv if child.tag in ("Real", "Integer", "Boolean"))
        number = (lambda s: None if s is None else float(s)) if kind.tag != "Boolean" else (
            lambda s: None if s is None else float(s == "true"))
        variables.append(Variable(sv.get("name"), int(sv.get("valueReference")), kind.tag, sv.get("causality", "local"),
                                  sv.get("variability", "continuous"), number(kind.get("start")),
                                  number(kind.get("min")), number(kind.get("max"))))
        if kind.get("derivative"):
            derivative_of[index] = int(kind.get("derivative"))
    order = [int(u.get("index")) for u in root.find("ModelStructure").find("Derivatives") or []]
    return Model(identifier, root.get("guid"), directory / "binaries" / "linux64" / f"{identifier}.so", variables,
                 states=[variables[derivative_of[i] - 1] for i in order], derivatives=[variables[i - 1] for i in order],
                 event_indicators=int(root.get("numberOfEventIndicators", "0")),
                 can_interpolate_inputs=root.find("CoSimulation").get("canInterpolateInputs") == "true",
                 max_output_derivative_order=int(root.find("CoSimulation").get("maxOutputDerivativeOrder", "0")))


def extract(fmus: Path, into: Path) -> Path:
    """A folder with one extracted FMU per model identifier: `fmus` itself if it holds them already."""
    if all((fmus / m / "modelDescription.xml").is_file() for m in MODELS):
        return fmus
    for m in MODELS:
        with zipfile.ZipFile(fmus / f"{m}.fmu") as z:
            z.extractall(into / m)
    return into


def value_error(v: Variable, x: float) -> str | None:
    """Why x is not a value v may hold, restated from FMI 2.0 §2.2.7 and the declaration."""
    if v.type == "Real" and not math.isfinite(x):
        return "not finite"
    if v.type == "Integer" and not (math.isfinite(x) and x == int(x) and -2**31 <= x < 2**31):
        return "not an Integer"
    if v.type == "Boolean" and x not in (0.0, 1.0):
        return "not a Boolean"
    if v.min is not None and x < v.min or v.max is not None and x > v.max:
        return f"outside [{v.min}, {v.max}]"
    return None


LOGGER = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.c_char_p)


class Callbacks(C.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", C.c_void_p), ("freeMemory", C.c_void_p),
                ("stepFinished", C.c_void_p), ("componentEnvironment", C.c_void_p)]


class EventInfo(C.Structure):
    """fmi2EventInfo (fmi2FunctionTypes.h): five fmi2Booleans and nextEventTime."""
    _fields_ = [("newDiscreteStatesNeeded", C.c_int), ("terminateSimulation", C.c_int),
                ("nominalsOfContinuousStatesChanged", C.c_int), ("valuesOfContinuousStatesChanged", C.c_int),
                ("nextEventTimeDefined", C.c_int), ("nextEventTime", C.c_double)]


_P, _S, _I, _D = C.c_void_p, C.c_size_t, C.c_int, C.c_double
# Every function that takes an instance, both interfaces: (restype, argtypes).
COMMON = {
    "fmi2FreeInstance": (None, [_P]),
    "fmi2SetDebugLogging": (_I, [_P, _I, _S, _P]),
    "fmi2SetupExperiment": (_I, [_P, _I, _D, _D, _I, _D]),
    "fmi2EnterInitializationMode": (_I, [_P]),
    "fmi2ExitInitializationMode": (_I, [_P]),
    "fmi2Terminate": (_I, [_P]),
    "fmi2Reset": (_I, [_P]),
    "fmi2GetReal": (_I, [_P, _P, _S, _P]),
    "fmi2GetInteger": (_I, [_P, _P, _S, _P]),
    "fmi2GetBoolean": (_I, [_P, _P, _S, _P]),
    "fmi2GetString": (_I, [_P, _P, _S, _P]),
    "fmi2SetReal": (_I, [_P, _P, _S, _P]),
    "fmi2SetInteger": (_I, [_P, _P, _S, _P]),
    "fmi2SetBoolean": (_I, [_P, _P, _S, _P]),
    "fmi2SetString": (_I, [_P, _P, _S, _P]),
    "fmi2GetFMUstate": (_I, [_P, _P]),
    "fmi2SetFMUstate": (_I, [_P, _P]),
    "fmi2FreeFMUstate": (_I, [_P, _P]),
    "fmi2SerializedFMUstateSize": (_I, [_P, _P, _P]),
    "fmi2SerializeFMUstate": (_I, [_P, _P, _P, _S]),
    "fmi2DeSerializeFMUstate": (_I, [_P, _P, _S, _P]),
    "fmi2GetDirectionalDerivative": (_I, [_P, _P, _S, _P, _S, _P, _P]),
}
CO_SIMULATION_ONLY = {
    "fmi2SetRealInputDerivatives": (_I, [_P, _P, _S, _P, _P]),
    "fmi2GetRealOutputDerivatives": (_I, [_P, _P, _S, _P, _P]),
    "fmi2DoStep": (_I, [_P, _D, _D, _I]),
    "fmi2CancelStep": (_I, [_P]),
    "fmi2GetStatus": (_I, [_P, _I, _P]),
    "fmi2GetRealStatus": (_I, [_P, _I, _P]),
    "fmi2GetIntegerStatus": (_I, [_P, _I, _P]),
    "fmi2GetBooleanStatus": (_I, [_P, _I, _P]),
    "fmi2GetStringStatus": (_I, [_P, _I, _P]),
}
MODEL_EXCHANGE_ONLY = {
    "fmi2SetTime": (_I, [_P, _D]),
    "fmi2SetContinuousStates": (_I, [_P, _P, _S]),
    "fmi2GetContinuousStates": (_I, [_P, _P, _S]),
    "fmi2GetDerivatives": (_I, [_P, _P, _S]),
    "fmi2GetEventIndicators": (_I, [_P, _P, _S]),
    "fmi2GetNominalsOfContinuousStates": (_I, [_P, _P, _S]),
    "fmi2CompletedIntegratorStep": (_I, [_P, _I, _P, _P]),
    "fmi2EnterEventMode": (_I, [_P]),
    "fmi2NewDiscreteStates": (_I, [_P, _P]),
    "fmi2EnterContinuousTimeMode": (_I, [_P]),
}
# The API of each interface: fmi2Instantiate, the common functions and its own (32 and 32, 42 in all).
CO_SIMULATION_API = ["fmi2Instantiate", *COMMON, *CO_SIMULATION_ONLY]
MODEL_EXCHANGE_API = ["fmi2Instantiate", *COMMON, *MODEL_EXCHANGE_ONLY]


def bind(path: Path) -> C.CDLL:
    lib = C.CDLL(str(path))
    lib.fmi2Instantiate.restype = _P
    lib.fmi2Instantiate.argtypes = [C.c_char_p, _I, C.c_char_p, C.c_char_p, _P, _I, _I]
    for name, (restype, argtypes) in {**COMMON, **CO_SIMULATION_ONLY, **MODEL_EXCHANGE_ONLY}.items():
        f = getattr(lib, name)
        f.restype, f.argtypes = restype, argtypes
    return lib
