"""The main job's demonstration: fmpy validates the packaged FMUs, then co-simulates S1 (Lorenz -> Lü ->
Chen) through the four FMUs under the paper's gain and the shipped default, and says how fast they synchronize."""

import pathlib
import sys
import tempfile

import numpy as np
from fmpy.validation import validate_fmu

root = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(root / "tests"))
from conftest import Unzipped  # noqa: E402
from cosim import load_scenario, run  # noqa: E402

dist = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else root / "dist")
failed = False
for name in ["UnifiedChaoticSystem", "SyncController", "SwitchingLaw"]:
    problems = validate_fmu(str(dist / f"{name}.fmu"))
    failed |= bool(problems)
    print(f"{dist / name}.fmu: fmpy validation {'passed' if not problems else 'FAILED: ' + '; '.join(problems)}")
tmp = pathlib.Path(tempfile.mkdtemp())
fmus = {n: Unzipped(n, tmp) for n in ["UnifiedChaoticSystem", "SyncController", "SwitchingLaw"]}
scenario = load_scenario("s1")
print(f"\n{scenario['name']}: {scenario['description']}, 30 s")
for gains, h in [("paper", 1e-3), ("default", 1e-3), ("default", 0.02), ("paper", 4e-3)]:
    r = run(fmus, scenario, gains, h)
    first = lambda level: next((f"{t:6.3f} s" for t, e in zip(r["time"], r["e_norm"]) if e < level), "  never")
    end = f"final |e| = {r['e_norm'][-1]:.2e}" if len(r) == int(round(30 / h)) + 1 else f"diverged at t = {r['time'][-1]:.3f} s"
    print(f"  {gains:7} gain, h = {h * 1e3:4g} ms: |e| < 1e-3 at {first(1e-3)}, < 1e-6 at {first(1e-6)}; {end}")
sys.exit(1 if failed else 0)
