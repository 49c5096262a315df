"""The paper's box feasibility LMI (32 vertices) the way a Python user would write it, with cvxpy and the
solvers CLARABEL and SCS, timed against `syncfmu design` (the whole process). Each result is checked
with numpy's eigenvalues. Run: tools/bench/design_vs_cvxpy.sh"""

import itertools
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


def main():
    syncfmu = sys.argv[1] if len(sys.argv) > 1 else "target/release/syncfmu"
    print(f"box feasibility LMI, 32 vertices; medians of {RUNS} runs")
    rust = median_seconds(lambda: subprocess.run([syncfmu, "design"], check=True, capture_output=True))
    print(f"  syncfmu design (whole process: solve, independent check, poles, h_max): {rust * 1e3:8.1f} ms")
    for solver in ["CLARABEL", "SCS"]:
        k, worst = solve(solver)
        inproc = median_seconds(lambda: solve(solver))
        cold = median_seconds(lambda: subprocess.run(
            [sys.executable, __file__, "--once", solver], check=True, capture_output=True), runs=5)
        print(f"  cvxpy + {solver:8} in process: {inproc * 1e3:8.1f} ms; whole python process: {cold * 1e3:8.1f} ms;"
              f" K = {np.array2string(k, precision=3)}, worst vertex eigenvalue {worst:+.3e}")


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--once":
        solve(sys.argv[2])
    else:
        main()
