"""The packaged FMUs, extracted and read once (`load_fmus`: FMI 2.0's or FMI 3.0's), and one instance of an
FMU driven with fmpy's FMU2Slave or FMU3Slave (co-simulation), FMU2Model or FMU3Model (model exchange), the
version the FMU's own modelDescription.xml declares, recording what it logs (`Instance`)."""

import atexit
import itertools
import os
import pathlib
import shutil
import tempfile
from ctypes import byref
from typing import Any

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model, FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.fmi3 import FMU3Model, FMU3Slave
from fmpy.logging import addLoggerProxy

# The three models, by model identifier (each FMU is <identifier>.fmu, as `cargo syncfmu package` writes it).
MODELS = ("UnifiedChaoticSystem", "SyncController", "SwitchingLaw")
STATUS = ["ok", "warning", "discard", "error", "fatal", "pending"]
# The FMI versions packaged, by the folder of DIST their archives are in (`cargo syncfmu package`).
FOLDERS = {2: ".", 3: "fmi3"}


class Extracted:
    """An FMU extracted into a folder, with its model description and value references by name (what
    Instance and the masters take); `fmi`: the FMI version its description declares (2 or 3). `path`: the
    .fmu it came from, if known."""

    def __init__(self, directory: str | os.PathLike[str], path: pathlib.Path | None = None):
        self.path = path
        self.directory = str(directory)
        self.description = read_model_description(self.directory)
        self.fmi = fmi_version(self.description.fmiVersion)
        self.vr: dict[str, int] = {v.name: v.valueReference for v in self.description.modelVariables}

    @classmethod
    def extract(cls, fmu: str | os.PathLike[str], unzipdir: str | os.PathLike[str]) -> "Extracted":
        """The FMU file `fmu` extracted into `unzipdir` (created)."""
        return cls(extract(str(fmu), unzipdir=str(unzipdir)), pathlib.Path(fmu))


def fmi_version(declared: str) -> int:
    """2 or 3, from a modelDescription's fmiVersion ("2.0", "3.0"); ValueError for any other."""
    major = declared.split(".")[0]
    if major not in ("2", "3"):
        raise ValueError(f"fmiVersion = {declared!r}: this package runs FMI 2.0 and FMI 3.0 FMUs")
    return int(major)


def load_fmus(folder: str | os.PathLike[str] = "dist", unzipdir: str | os.PathLike[str] | None = None,
              fmi: int = 2) -> dict[str, Extracted]:
    """The three packaged FMUs of `folder` (UnifiedChaoticSystem.fmu, SyncController.fmu and
    SwitchingLaw.fmu, as `cargo syncfmu package --out FOLDER` writes them; `fmi=3`: FMI 3.0's, in
    FOLDER/fmi3/), extracted into `unzipdir` (default: a temporary folder removed when the process exits).
    Returns them by model identifier, as `run` takes them.

    Raises FileNotFoundError naming the missing FMU, ValueError for another version."""
    if fmi not in FOLDERS:
        raise ValueError(f"fmi = {fmi!r}: 2 (FMI 2.0) or 3 (FMI 3.0)")
    packaged, folder = pathlib.Path(folder), pathlib.Path(folder) / FOLDERS[fmi]
    missing = [folder / f"{m}.fmu" for m in MODELS if not (folder / f"{m}.fmu").is_file()]
    if missing:
        raise FileNotFoundError(f"{missing[0]} is missing: package the FMUs with "
                                f"`cargo syncfmu package --out {packaged}`")
    if unzipdir is None:
        unzipdir = tempfile.mkdtemp(prefix="syncfmu-fmus-")
        atexit.register(shutil.rmtree, unzipdir, ignore_errors=True)
    return {m: Extracted.extract(folder / f"{m}.fmu", pathlib.Path(unzipdir) / m) for m in MODELS}

# fmpy's native logger proxy (it formats the printf-style message) forwards to ONE process-wide Python
# logger: the one registered last. A logger per instance would receive every instance's messages, and
# crash the process once garbage-collected. So there is one logger, alive for the whole process, and
# it routes each message by componentEnvironment to the log of the instance that sent it.
_logs: dict[int, list[tuple[str, str, str]]] = {0: []}
_environments = itertools.count(1)


def _route(environment: int | None, instance: Any, status: int, category: bytes, message: bytes) -> None:
    _logs.get(environment or 0, _logs[0]).append((STATUS[status], category.decode(), message.decode()))


_LOGGER = fmi2CallbackLoggerTYPE(_route)


class Instance:
    """One instance of an extracted FMU (an Extracted, or anything with its `directory`, `description` and
    `vr`); `log` collects (status, category, message) from its logger callback. `interface`: "cs"
    (co-simulation: `fmu` is an fmpy FMU2Slave or FMU3Slave) or "me" (model exchange: an FMU2Model or
    FMU3Model), of the version the description declares (`fmi`: 2 or 3)."""

    def __init__(self, unzipped: Any, name: str, logging_on: bool = False, interface: str = "cs"):
        self.unzipped = unzipped
        self.vr = unzipped.vr
        md = unzipped.description
        self.fmi = fmi_version(md.fmiVersion)
        if interface not in ("cs", "me"):
            raise ValueError(f"interface = {interface!r}: cs (co-simulation) or me (model exchange)")
        identifier = (md.coSimulation if interface == "cs" else md.modelExchange).modelIdentifier
        kind = {(2, "cs"): FMU2Slave, (2, "me"): FMU2Model, (3, "cs"): FMU3Slave, (3, "me"): FMU3Model}
        self.fmu = kind[self.fmi, interface](guid=md.guid, unzipDirectory=unzipped.directory,
                                             modelIdentifier=identifier, instanceName=name)
        if self.fmi == 3:
            # FMI 3.0's callback takes the message formatted: one per instance, kept alive by the fmpy FMU.
            self.log: list[tuple[str, str, str]] = []

            def record(environment: Any, status: int, category: bytes, message: bytes) -> None:
                self.log.append((STATUS[status], category.decode(), message.decode()))

            self.fmu.instantiate(loggingOn=logging_on, logMessage=record)
        else:
            environment = next(_environments)
            self.log = _logs.setdefault(environment, [])
            # The FMU keeps the address of this struct's contents: it lives as long as the instance.
            self._callbacks = fmi2CallbackFunctions()
            self._callbacks.logger = _LOGGER
            self._callbacks.componentEnvironment = environment
            addLoggerProxy(byref(self._callbacks))
            self.fmu.instantiate(callbacks=self._callbacks, loggingOn=logging_on)
        self.time = 0.0

    def enter_initialization(self, stop: float | None = None) -> None:
        """The experiment from time 0 (no tolerance; `stop` the stop time, if given) and initialization mode:
        fmi2SetupExperiment and fmi2EnterInitializationMode, or fmi3EnterInitializationMode."""
        if self.fmi == 3:
            self.fmu.enterInitializationMode(startTime=0.0, stopTime=stop)
        else:
            self.fmu.setupExperiment(startTime=0.0, stopTime=stop)
            self.fmu.enterInitializationMode()

    def initialize(self, start_values: dict[str, float | int | bool] | None = None) -> None:
        """Initialization with these start values (by variable name), from time 0."""
        self.enter_initialization()
        self.set(start_values or {})
        self.fmu.exitInitializationMode()

    def set(self, values: dict[str, float | int | bool]) -> None:
        """Sets variables by name: a bool as an FMI Boolean, an int as an Integer (FMI 3.0: Int32), anything
        else as a Real (Float64)."""
        for name, value in values.items():
            vr = [self.vr[name]]
            if isinstance(value, bool):
                self.fmu.setBoolean(vr, [value])
            elif isinstance(value, int):
                (self.fmu.setInt32 if self.fmi == 3 else self.fmu.setInteger)(vr, [value])
            else:
                (self.fmu.setFloat64 if self.fmi == 3 else self.fmu.setReal)(vr, [float(value)])

    def get(self, *names: str) -> list[float]:
        """The Real (Float64) variables `names`."""
        vrs = [self.vr[n] for n in names]
        return list(self.fmu.getFloat64(vrs) if self.fmi == 3 else self.fmu.getReal(vrs))

    def step(self, h: float) -> None:
        """One co-simulation step of `h` seconds from the instance's time."""
        self.fmu.doStep(self.time, h)
        self.time += h

    def close(self) -> None:
        """Terminates and frees the instance."""
        self.fmu.terminate()
        self.fmu.freeInstance()
