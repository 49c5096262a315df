"""syncfmu: co-simulate the syncfmu FMUs with fmpy.

The FMUs (UnifiedChaoticSystem, SyncController, SwitchingLaw: `cargo syncfmu package`) are FMI 2.0 and FMI 3.0
FMUs with both interfaces (`load_fmus(folder, fmi=3)` for FMI 3.0's); this package is the four-FMU master that
runs the paper's scenarios through them, bit for bit as the Rust master (`syncfmu simulate`) does:

    import syncfmu
    fmus = syncfmu.load_fmus("dist")
    result = syncfmu.run(fmus, syncfmu.load_scenario("s1"), gains="default")   # numpy structured array
    result["e_norm"][-1]                                                          # the final ||e||

Modules: cosim (the masters: co-simulation and model exchange), calls (their repeated calls in either FMI
version's words), scenarios (the scenario and gain files the Rust side reads), fmus (extracting and
instantiating the FMUs), step_policy (fixed, certified, adaptive), ssp (an SSP 1.0 archive as a scenario),
campaign (Monte-Carlo campaigns on Dask; the `campaign` extra)."""

from importlib.metadata import PackageNotFoundError, version

from .cosim import FIELDS, RESULT, run, run_continuous
from .fmus import MODELS, Extracted, Instance, load_fmus
from .scenarios import (
    GainError,
    Scenario,
    ScenarioError,
    all_scenarios,
    gain_path,
    load_gains,
    load_scenario,
    paper_runs,
)
from .ssp import SspError
from .step_policy import POLICIES

try:
    # The Rust workspace's version (Cargo.toml), written into the package's metadata when it is built.
    __version__ = version("syncfmu")
except PackageNotFoundError:  # imported from a source tree that was never installed
    __version__ = "0+unknown"

__all__ = [
    "FIELDS", "MODELS", "POLICIES", "RESULT", "Extracted", "GainError", "Instance", "Scenario", "ScenarioError",
    "SspError", "__version__", "all_scenarios", "gain_path", "load_fmus", "load_gains", "load_scenario",
    "paper_runs", "run", "run_continuous",
]
