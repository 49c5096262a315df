"""What a Dask task runs: one batch of cases in a private folder on the worker; the rows come back to the
client as the bytes of a Parquet file written by `syncfmu batch`.

Two engines (docs/campaign.md): "rust" runs the cases in the Rust master inside `syncfmu batch`; "fmpy" runs
them in the worker through the fmpy master of syncfmu.cosim (the cases as `syncfmu batch --plan` resolves
them), and `syncfmu batch` then computes each row from the recorded communication points, so both engines'
rows have one schema and one definition of every figure.

The FMUs reach the workers in one of two ways (docs/campaign.md): their bytes travel with the campaign
(scattered once to every worker, unpacked once per worker into a folder named by their hash), or every
worker reads them from a path it shares with the client. The `syncfmu` binary is a path valid on every
worker (the same checkout built on each machine, or a shared file system)."""

import decimal
import hashlib
import json
import os
import pathlib
import shutil
import subprocess
import tempfile
import time
from typing import Any

from ..fmus import FOLDERS, Extracted
from ..fmus import MODELS as FMU_NAMES


def read_fmus(folder: pathlib.Path) -> dict[str, bytes]:
    fmus = {}
    for name in FMU_NAMES:
        path = pathlib.Path(folder) / f"{name}.fmu"
        if not path.is_file():
            raise FileNotFoundError(f"{path} is missing: run `cargo syncfmu package --out {folder}` first")
        fmus[name] = path.read_bytes()
    # FMI 3.0's archives too where `package` wrote them (FOLDER/fmi3/): the cases with fmi = 3 run them.
    for name in FMU_NAMES:
        path = pathlib.Path(folder) / FOLDERS[3] / f"{name}.fmu"
        if path.is_file():
            fmus[f"{FOLDERS[3]}/{name}"] = path.read_bytes()
    return fmus


def fmus_digest(fmus: dict[str, bytes]) -> str:
    h = hashlib.sha256()
    for name in [*FMU_NAMES, *sorted(set(fmus) - set(FMU_NAMES))]:
        h.update(name.encode())
        h.update(fmus[name])
    return h.hexdigest()[:16]


def unpack_fmus(fmus: dict[str, bytes]) -> pathlib.Path:
    """The FMUs written once per worker machine into a folder named by their hash (atomically: concurrent
    workers of one machine never see half a file)."""
    folder = pathlib.Path(tempfile.gettempdir()) / f"syncfmu-campaign-fmus-{fmus_digest(fmus)}"
    folder.mkdir(exist_ok=True)
    for name in fmus:
        target = folder / f"{name}.fmu"
        if not target.exists():
            target.parent.mkdir(exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.stem}.")
            with os.fdopen(fd, "wb") as f:
                f.write(fmus[name])
            os.replace(tmp, target)
    return folder


def _batch(syncfmu: str, cases: list[dict[str, Any]], folder: pathlib.Path, tmp: pathlib.Path, *options: str) -> None:
    case_file = tmp / "cases.json"
    case_file.write_text(json.dumps({"cases": cases}))
    done = subprocess.run([syncfmu, "batch", str(case_file), "--fmus", str(folder), *options],
                          capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"syncfmu batch failed (exit {done.returncode}): {done.stderr.strip()}")


def run_batch(cases: list[dict[str, Any]], syncfmu: str, fmus: dict[str, bytes] | None = None,
              fmus_dir: str | None = None, engine: str = "rust") -> bytes:
    """Runs the cases through the engine's master; returns the Parquet file's bytes. `fmus`: the FMUs'
    bytes (by model identifier), or `fmus_dir`: a folder of FMUs on this worker."""
    if fmus is None and fmus_dir is None:
        raise ValueError("run_batch: give the FMUs' bytes (fmus) or their folder (fmus_dir)")
    folder = unpack_fmus(fmus) if fmus is not None else pathlib.Path(str(fmus_dir))
    with tempfile.TemporaryDirectory(prefix="syncfmu-batch-") as name:
        tmp = pathlib.Path(name)
        out = tmp / "rows.parquet"
        if engine == "fmpy":
            cases = _run_in_fmpy(cases, syncfmu, folder, tmp)
        elif engine != "rust":
            raise ValueError(f"engine = {engine!r}: rust or fmpy")
        _batch(syncfmu, cases, folder, tmp, "--out", str(out))
        return out.read_bytes()


# --- The fmpy engine ---------------------------------------------------------------------------------------

_extracted: dict[str, dict[str, Extracted]] = {}


def _fmpy_fmus(folder: pathlib.Path, fmi: int = 2) -> dict[str, Extracted]:
    """The FMUs of `folder` (of FMI version `fmi`: FMI 3.0's in its fmi3/, as `syncfmu batch` reads them)
    extracted once per machine into a folder named by their hash (staged aside and renamed, so concurrent
    workers never see half of it), read once per worker process."""
    folder = folder / FOLDERS[fmi]
    key = str(folder.resolve())
    if key not in _extracted:
        from fmpy import extract
        root = pathlib.Path(tempfile.gettempdir())
        target = root / f"syncfmu-campaign-fmpy-{fmus_digest(read_fmus(folder))}"
        if not target.exists():
            staging = pathlib.Path(tempfile.mkdtemp(dir=root, prefix=".syncfmu-campaign-fmpy-"))
            for name in FMU_NAMES:
                extract(str(folder / f"{name}.fmu"), unzipdir=str(staging / name))
            try:
                os.rename(staging, target)
            except OSError:  # another worker got there first
                shutil.rmtree(staging, ignore_errors=True)
        _extracted[key] = {name: Extracted(target / name) for name in FMU_NAMES}
    return _extracted[key]


def _rust_display(x: float) -> str:
    """f64 as Rust's `{}` writes it: shortest round-trip digits, never an exponent ("1", "0.0005")."""
    text = format(decimal.Decimal(repr(x)), "f")
    return text.rstrip("0").rstrip(".") if "." in text else text


def _rust_exp3(x: float) -> str:
    """f64 as Rust's `{:.3e}` writes it ("1.234e4", "NaN")."""
    if x != x:
        return "NaN"
    if x in (float("inf"), float("-inf")):
        return "inf" if x > 0 else "-inf"
    mantissa, exponent = f"{x:.3e}".split("e")
    return f"{mantissa}e{int(exponent)}"


# The FMI statuses by number, as the `fmi` crate names a failed call's status (its Fmi2Error, Fmi3Error).
FMI2_STATUS = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")


def _stopped_text(stopped: dict[str, Any], fmi: int = 2) -> str | None:
    """Why the run stopped early, in the Rust master's words (tools/src/cosim/master.rs: run_with)."""
    if "diverged" in stopped:
        t, e_norm = stopped["diverged"]
        return f"e_norm = {_rust_exp3(e_norm)} at t = {_rust_display(t)}: diverged"
    if "failed" in stopped:
        name, t, error = stopped["failed"]
        status = FMI2_STATUS[error.status] if error.status in range(len(FMI2_STATUS)) else error
        return f"{name}: fmi{fmi}DoStep at t = {_rust_display(t)} failed: {status}"
    return None


def _run_in_fmpy(cases: list[dict[str, Any]], syncfmu: str, folder: pathlib.Path, tmp: pathlib.Path
                 ) -> list[dict[str, Any]]:
    """Runs each case through syncfmu.cosim's master as `syncfmu batch --plan` resolves it (every value the
    Rust master would use: states, law table, duration, step policy, divergence limit), and returns the
    cases with their recorded runs (`recorded`: the points, why the run stopped, its wall time)."""
    import numpy as np

    from .. import cosim, scenarios

    plan_file = tmp / "plan.json"
    _batch(syncfmu, cases, folder, tmp, "--plan", str(plan_file))
    planned = json.loads(plan_file.read_text())["cases"]
    recorded = []
    for case, plan in zip(cases, planned):
        # The FMI version the case runs (the plan's `fmi`; a plan without one is FMI 2.0's).
        fmi = int(plan.get("fmi", 2))
        fmus = _fmpy_fmus(folder, fmi)
        scenario = scenarios.load_scenario(plan["scenario"])
        scenario["master_ic"], scenario["slave_ic"], scenario["law"] = plan["master_ic"], plan["slave_ic"], plan["law"]
        stopped: dict[str, Any] = {}
        started = time.perf_counter()
        points = cosim.run(fmus, scenario, plan["gains"], plan["comm_step"], plan["duration"],
                           step_policy=plan["step_policy"], stop_above=plan["stop_above"], stopped=stopped,
                           hold_order=plan["hold_order"])
        wall = time.perf_counter() - started
        path = tmp / f"case{plan['id']}.f64"
        np.ascontiguousarray(points).view(np.float64).astype("<f8").tofile(path)
        recorded.append({**case, "recorded": {"points": str(path), "stopped": _stopped_text(stopped, fmi),
                                              "wall_time_s": wall}})
    return recorded
