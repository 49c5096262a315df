"""A 1-second run of the packaged plant FMU with fmpy, for each family member: prints the final state."""

import pathlib
import sys

from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

dist = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "dist")
fmu = dist / "UnifiedChaoticSystem.fmu"
problems = validate_fmu(str(fmu))
print(f"{fmu}: fmpy validation {'passed' if not problems else 'FAILED: ' + '; '.join(problems)}")
for name, alpha in [("Lorenz", 0.0), ("Lu", 0.8), ("Chen", 1.0)]:
    result = simulate_fmu(str(fmu), stop_time=1.0, step_size=1e-3, output_interval=1e-3,
                          start_values={"alpha": alpha})
    last = result[-1]
    print(f"{name:6} alpha = {alpha:.1f}: t = {last['time']:.3f} s, "
          f"x = {last['x']:+.9f}, y = {last['y']:+.9f}, z = {last['z']:+.9f}")
sys.exit(1 if problems else 0)
