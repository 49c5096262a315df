"""One 30-s scenario (S1, four FMUs, h = 1 ms) through the Rust master (`syncfmu simulate`, which times the
run itself, FMU loading excluded): the median of several runs; and the whole `syncfmu reproduce`.
Run: tools/bench/cosim_rust.sh"""

import re
import statistics
import subprocess
import sys
import tempfile
import time

RUNS = 15


def main():
    syncfmu = sys.argv[1]
    out = tempfile.mkdtemp()
    runs = []
    for _ in range(RUNS):
        text = subprocess.run([syncfmu, "simulate", "s1", "--gains", "default", "--out", out], check=True,
                              capture_output=True, text=True).stdout
        runs.append(float(re.search(r"steps in ([0-9.]+) ms", text).group(1)))
    print(f"S1, 30 s at h = 1 ms through the Rust master, median of {RUNS}: {statistics.median(runs):.1f} ms "
          f"(runs {min(runs):.1f} to {max(runs):.1f} ms), {statistics.median(runs) / 30:.2f} us per step")
    t0 = time.perf_counter()
    subprocess.run([syncfmu, "reproduce", "--out", out], check=True, capture_output=True)
    print(f"syncfmu reproduce (design, packaging with a warm build, 48 runs, 18 sweep runs, report): "
          f"{time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
