"""An SSP 1.0 archive (written by `cargo syncfmu ssp`, docs/ssp.md) as a scenario of the fmpy master
(syncfmu.cosim). fmpy's own SSP reader (`fmpy.ssp.ssd.read_ssd`, which validates SystemStructure.ssd
against the SSP 1.0 schema) gives the components, their connections and their parameter bindings; the
standard library's XML parser gives what fmpy's reader skips (the default experiment and the communication
step). The archive must wire
exactly what the master steps (WIRING); its bindings become the scenario's values and its FMUs (from
resources/) the FMUs of the run."""

import os
import pathlib
import tempfile
import zipfile
from typing import Any
from xml.etree import ElementTree

from fmpy.ssp.ssd import read_ssd

from .fmus import Extracted
from .scenarios import Scenario, ScenarioError

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
}
# OMSimulator's vendor annotation: SSP 1.0 has no element for the communication step.
OMS_FIXED_STEP = "{https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd}FixedStepMaster"

# The component each role of the master is an instance of.
ROLES = {"law": "SwitchingLaw", "master": "UnifiedChaoticSystem", "slave": "UnifiedChaoticSystem",
         "controller": "SyncController"}
# The master's Gauss-Seidel step (README, "The paper's scenarios"): the law's alpha to both plants and the
# controller and its enable to the controller, both plants' states to the controller, the controller's u to
# the slave.
WIRING = {
    ("law", "alpha", "master", "alpha"), ("law", "alpha", "slave", "alpha"), ("law", "alpha", "controller", "alpha"),
    ("law", "enable", "controller", "enable"),
    *{(plant, s, "controller", s + tag) for plant, tag in [("master", "m"), ("slave", "s")] for s in "xyz"},
    *{("controller", u, "slave", u) for u in ["u1", "u2", "u3"]},
}


class SspError(ScenarioError):
    """The archive is not one the master can run; the message names the file and the element."""


def _typed(parameter: Any, path: pathlib.Path, component: str) -> float | int | bool:
    kinds: dict[str, Any] = {"Real": float, "Integer": int,
                             "Boolean": lambda text: {"true": True, "false": False}[text]}
    if parameter.type not in kinds:
        raise SspError(f"{path}: {component}.{parameter.name}: type {parameter.type} is not Real, Integer or Boolean")
    value: float | int | bool = kinds[parameter.type](parameter.value)
    return value


def bindings(ssd: Any, path: pathlib.Path) -> dict[str, dict[str, float | int | bool]]:
    """The values bound to each component of fmpy's parsed SSD, by component and variable name, typed."""
    values: dict[str, dict[str, float | int | bool]] = {}
    for component in ssd.system.elements:
        bound = values.setdefault(component.name, {})
        for binding in component.parameterBindings:
            for parameter_set in binding.parameterValues:
                for p in parameter_set.parameters:
                    bound[p.name] = _typed(p, path, component.name)
    return values


def experiment(path: str | os.PathLike[str]) -> tuple[float, float]:
    """(duration in s, communication step in s) of the archive."""
    with zipfile.ZipFile(path) as archive:
        root = ElementTree.fromstring(archive.read("SystemStructure.ssd"))
    default = root.find("ssd:DefaultExperiment", NS)
    master = root.find(f"ssd:System/ssd:Annotations/ssc:Annotation/*/*/{OMS_FIXED_STEP}", NS)
    if default is None or master is None:
        raise SspError(f"{path}: no ssd:DefaultExperiment or no oms:FixedStepMaster with the communication step")
    stop, step = default.get("stopTime"), master.get("stepSize")
    if stop is None or step is None:
        raise SspError(f"{path}: no stopTime in ssd:DefaultExperiment or no stepSize in oms:FixedStepMaster")
    return float(stop) - float(default.get("startTime", "0")), float(step)


def load(path: str | os.PathLike[str], unzipdir: str | os.PathLike[str] | None = None) -> Scenario:
    """A Scenario as syncfmu.load_scenario returns, from an .ssp; its "fmus" are the archive's FMUs,
    extracted into `unzipdir` (default: a new temporary folder, the caller's to remove: scenario["unzipdir"]).

    Raises SspError naming the file and the element when the archive wires, binds or holds something else
    than the master runs."""
    path = pathlib.Path(path)
    ssd = read_ssd(str(path))  # validates SystemStructure.ssd against the SSP 1.0 schema
    components = {c.name: c for c in ssd.system.elements}
    if set(components) != set(ROLES):
        raise SspError(f"{path}: components {sorted(components)}, the master needs {sorted(ROLES)}")
    wiring = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    if wiring != WIRING:
        raise SspError(f"{path}: connections differ from the master's: missing {sorted(WIRING - wiring)}, "
                       f"extra {sorted(wiring - WIRING)}")
    unzipdir = pathlib.Path(unzipdir or tempfile.mkdtemp(prefix="ssp-"))
    with zipfile.ZipFile(path) as archive:
        archive.extractall(unzipdir / "archive")
    fmus: dict[str, Extracted] = {}
    for name, identifier in ROLES.items():
        fmu = Extracted.extract(unzipdir / "archive" / components[name].source, unzipdir / name)
        if fmu.description.coSimulation.modelIdentifier != identifier:
            raise SspError(f"{path}: component {name} is {components[name].source}, not a {identifier}")
        fmus.setdefault(identifier, fmu)
    values = bindings(ssd, path)
    if set(values["controller"]) != {"k1", "k2", "k3"}:
        raise SspError(f"{path}: the controller's bindings are {sorted(values['controller'])}, not k1, k2, k3")
    plant = {role: dict(values[role]) for role in ["master", "slave"]}
    initial = {role: [float(plant[role].pop(v)) for v in ["x0", "y0", "z0"]] for role in plant}
    duration, comm_step = experiment(path)
    return {
        "name": ssd.name,
        "description": f"the SSP archive {path.name}",
        "file": path.name,
        "duration": duration,
        "comm_step": comm_step,
        "gains": [float(values["controller"][k]) for k in ["k1", "k2", "k3"]],
        "master_ic": initial["master"],
        "slave_ic": initial["slave"],
        "master_parameters": plant["master"],
        "slave_parameters": plant["slave"],
        "law": dict(values["law"]),
        "fmus": fmus,
        "unzipdir": unzipdir,
    }
