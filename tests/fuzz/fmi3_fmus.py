"""The FMI 3.0 FMUs as the FMI 3.0 fuzzer (tests/fmi3_fuzz.py) sees them: their FMI 3.0 modelDescription.xml
read into fmus.py's Model (the tables' types under FMI 2.0's names, which the shared oracles use), and every
function of fmi3Functions.h bound through ctypes."""

from __future__ import annotations

import ctypes as C
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from .fmus import MODELS, Model, Variable

STATUS = ["fmi3OK", "fmi3Warning", "fmi3Discard", "fmi3Error", "fmi3Fatal"]
OK, WARNING, DISCARD, ERROR, FATAL = range(5)
# FMI 3.0's types of the tables' variables, as fmi_fuzz.py's checks name them.
KINDS = {"Float64": "Real", "Int32": "Integer", "Boolean": "Boolean"}
# The types no variable has: every get and set of them must be answered (OK for none, else Error).
OTHER = {"Float32": C.c_float, "Int8": C.c_int8, "UInt8": C.c_uint8, "Int16": C.c_int16, "UInt16": C.c_uint16,
         "UInt32": C.c_uint32, "Int64": C.c_int64, "UInt64": C.c_uint64, "String": C.c_char_p}


def load_model(directory: Path) -> Model:
    root = ET.parse(directory / "modelDescription.xml").getroot()
    identifier = root.find("CoSimulation").get("modelIdentifier")
    variables = []
    for element in root.find("ModelVariables"):
        if element.get("causality") == "independent":
            continue
        kind = KINDS[element.tag]
        number = (lambda s: None if s is None else float(s)) if kind != "Boolean" else (
            lambda s: None if s is None else float(s == "true"))
        variables.append(Variable(element.get("name"), int(element.get("valueReference")), kind,
                                  element.get("causality", "local"), element.get("variability", "continuous"),
                                  number(element.get("start")), number(element.get("min")), number(element.get("max"))))
    library = directory / "binaries" / "x86_64-linux" / f"{identifier}.so"
    return Model(identifier, root.get("instantiationToken"), library, variables)


def extract(fmus: Path, into: Path) -> Path:
    """A folder with one extracted FMI 3.0 FMU per model identifier (from DIR/fmi3/ or DIR itself)."""
    if all((fmus / m / "modelDescription.xml").is_file() for m in MODELS):
        return fmus
    folder = fmus / "fmi3" if (fmus / "fmi3").is_dir() else fmus
    for m in MODELS:
        with zipfile.ZipFile(folder / f"{m}.fmu") as z:
            z.extractall(into / m)
    return into


LOG = C.CFUNCTYPE(None, C.c_void_p, C.c_int, C.c_char_p, C.c_char_p)
P, S, D, B, I32 = C.c_void_p, C.c_size_t, C.c_double, C.c_uint8, C.c_int32
# Every function of fmi3Functions.h: (result, arguments); None as result for void.
SIGNATURES = {
    "fmi3InstantiateModelExchange": (P, [C.c_char_p, C.c_char_p, C.c_char_p, B, B, P, LOG]),
    "fmi3InstantiateCoSimulation": (P, [C.c_char_p, C.c_char_p, C.c_char_p, B, B, B, B, P, S, P, LOG, P]),
    "fmi3InstantiateScheduledExecution": (P, [C.c_char_p, C.c_char_p, C.c_char_p, B, B, P, LOG, P, P, P]),
    "fmi3FreeInstance": (None, [P]),
    "fmi3GetVersion": (C.c_char_p, []),
    "fmi3SetDebugLogging": (C.c_int, [P, B, S, P]),
    "fmi3EnterInitializationMode": (C.c_int, [P, B, D, D, B, D]),
    "fmi3DoStep": (C.c_int, [P, D, D, B, P, P, P, P]),
    "fmi3SetTime": (C.c_int, [P, D]),
    "fmi3CompletedIntegratorStep": (C.c_int, [P, B, P, P]),
    "fmi3UpdateDiscreteStates": (C.c_int, [P, P, P, P, P, P, P]),
    "fmi3GetDirectionalDerivative": (C.c_int, [P, P, S, P, S, P, S, P, S]),
    "fmi3GetAdjointDerivative": (C.c_int, [P, P, S, P, S, P, S, P, S]),
    "fmi3GetOutputDerivatives": (C.c_int, [P, P, S, P, P, S]),
    "fmi3GetNumberOfVariableDependencies": (C.c_int, [P, C.c_uint32, P]),
    "fmi3GetVariableDependencies": (C.c_int, [P, C.c_uint32, P, P, P, P, S]),
    "fmi3ActivateModelPartition": (C.c_int, [P, C.c_uint32, D]),
    "fmi3GetFMUState": (C.c_int, [P, P]), "fmi3SetFMUState": (C.c_int, [P, P]), "fmi3FreeFMUState": (C.c_int, [P, P]),
    "fmi3SerializedFMUStateSize": (C.c_int, [P, P, P]), "fmi3SerializeFMUState": (C.c_int, [P, P, P, S]),
    "fmi3DeserializeFMUState": (C.c_int, [P, P, S, P]),
    "fmi3GetBinary": (C.c_int, [P, P, S, P, P, S]), "fmi3SetBinary": (C.c_int, [P, P, S, P, P, S]),
    "fmi3GetClock": (C.c_int, [P, P, S, P]), "fmi3SetClock": (C.c_int, [P, P, S, P]),
}
for name in ("ExitInitializationMode", "EnterEventMode", "Terminate", "Reset", "EnterConfigurationMode",
             "ExitConfigurationMode", "EvaluateDiscreteStates", "EnterContinuousTimeMode", "EnterStepMode"):
    SIGNATURES[f"fmi3{name}"] = (C.c_int, [P])
for name in ("SetContinuousStates", "GetContinuousStates", "GetContinuousStateDerivatives", "GetEventIndicators",
             "GetNominalsOfContinuousStates"):
    SIGNATURES[f"fmi3{name}"] = (C.c_int, [P, P, S])
for name in ("GetNumberOfEventIndicators", "GetNumberOfContinuousStates"):
    SIGNATURES[f"fmi3{name}"] = (C.c_int, [P, P])
for kind in ("Float64", "Int32", "Boolean", *OTHER):
    SIGNATURES[f"fmi3Get{kind}"] = SIGNATURES[f"fmi3Set{kind}"] = (C.c_int, [P, P, S, P, S])


# The functions of clocks and binaries, which no variable here is: how many arrays each takes after the
# value references.
ARRAYS = {"fmi3GetClock": 1, "fmi3SetClock": 1, "fmi3GetIntervalDecimal": 2, "fmi3GetIntervalFraction": 3,
          "fmi3GetShiftDecimal": 1, "fmi3GetShiftFraction": 2, "fmi3SetIntervalDecimal": 1,
          "fmi3SetIntervalFraction": 2, "fmi3SetShiftDecimal": 1, "fmi3SetShiftFraction": 2, "fmi3GetBinary": 0,
          "fmi3SetBinary": 0}


for name, arrays in ARRAYS.items():
    SIGNATURES.setdefault(name, (C.c_int, [P, P, S] + [P] * arrays))


def bind(path: Path) -> C.CDLL:
    lib = C.CDLL(str(path))
    for name, (restype, argtypes) in SIGNATURES.items():
        f = getattr(lib, name)
        f.restype, f.argtypes = restype, argtypes
    return lib
