"""The paper's box feasibility LMI (32 vertices) the way a Python user would write it, with cvxpy and the
solvers CLARABEL and SCS, timed against `syncfmu design` (the whole process). Each result is checked
with numpy's eigenvalues. Run: tools/bench/design_vs_cvxpy.sh"""

import itertools
import resource
import statistics
import subprocess
import sys
import time

import numpy as np

RUNS = 20


def box_vertices():
    lo = {(0, 0): -10.0, (0, 1): 10.0, (1, 0): 28.0, (1, 1): -1.0, (2, 2): -8.0 / 3.0}
    hi = {(0, 0): -35.0, (0, 1): 35.0, (1, 0): -7.0, (1, 1): 28.0, (2, 2): -3.0}
    for choice in itertools.product([0, 1], repeat=5):
        a = np.zeros((3, 3))
        for bit, key in zip(choice, lo):
            a[key] = (lo, hi)[bit][key]
        yield a


def solve(solver: str):
    import cvxpy as cp
    eps = 1e-6
    b = np.ones((3, 1))
    y = cp.Variable((3, 3), symmetric=True)
    ka = cp.Variable((1, 3))
    constraints = [y >> eps * np.eye(3), y << np.eye(3)]
    for a in box_vertices():
        lmi = a @ y + y @ a.T + b @ ka + ka.T @ b.T
        constraints.append(-(lmi + lmi.T) / 2 >> eps * np.eye(3))
    cp.Problem(cp.Minimize(0), constraints).solve(solver=solver)
    k = ka.value @ np.linalg.inv(y.value)
    p = np.linalg.inv(y.value)
    worst = max(np.linalg.eigvalsh((a + b @ k).T @ p + p @ (a + b @ k)).max() for a in box_vertices())
    return k.ravel(), worst


def median_seconds(f, runs=RUNS):
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def whole_process(args, runs):
    """A command's wall and CPU times (user + system, the figure a loaded machine inflates least) over
    `runs` whole processes: (wall median, CPU min, CPU median) in seconds."""
    walls, cpus = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(args, check=True, capture_output=True)
        walls.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return statistics.median(walls), min(cpus), statistics.median(cpus)


def main():
    syncfmu = sys.argv[1] if len(sys.argv) > 1 else "target/release/syncfmu"
    print(f"box feasibility LMI, 32 vertices; {RUNS} runs of syncfmu, 5 of each Python process; "
          f"load average {' '.join(open('/proc/loadavg').read().split()[:3])}")
    wall, cpu_min, cpu = whole_process([syncfmu, "design"], RUNS)
    print(f"  syncfmu design (whole process: solve, independent check, poles, h_max): wall median "
          f"{wall * 1e3:7.1f} ms, CPU min / median {cpu_min * 1e3:6.1f} / {cpu * 1e3:6.1f} ms")
    for solver in ["CLARABEL", "SCS"]:
        k, worst = solve(solver)
        inproc = median_seconds(lambda: solve(solver))
        py_wall, py_cpu_min, py_cpu = whole_process([sys.executable, __file__, "--once", solver], 5)
        print(f"  cvxpy + {solver:8} in process: {inproc * 1e3:7.1f} ms; whole python process: wall median "
              f"{py_wall * 1e3:7.1f} ms, CPU min / median {py_cpu_min * 1e3:6.0f} / {py_cpu * 1e3:6.0f} ms "
              f"({py_cpu / cpu:.0f}x syncfmu's CPU, {py_wall / wall:.0f}x its wall);"
              f" K = {np.array2string(k, precision=3)}, worst vertex eigenvalue {worst:+.3e}")


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--once":
        solve(sys.argv[2])
    else:
        main()
