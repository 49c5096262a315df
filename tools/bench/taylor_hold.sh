#!/usr/bin/env bash
# The Taylor hold's calls (issue 19), through the packaged binaries (results: BENCHMARKS.md, "The Taylor hold's
# calls"). Two parts:
#  1. fmu_vs_c.sh's C master with ROWS=taylor: the controller's setReal(6) + fmi2GetRealOutputDerivatives of
#     u1..u3 at orders 1..p, and the plant's RK4 step (h = 1 ms) with input derivatives of orders 1..p set before
#     each step, against the zero-order step; beside the C peer (tools/bench/c/: the same jet and the same
#     polynomial step, checked bit for bit at every order).
#  2. S1 at a 20-ms communication step, the whole `syncfmu simulate` process at --hold-order p against 0: wall
#     and CPU (user + sys of the child, from wait4), the orders interleaved in rotating order, min and median;
#     each order's CSV checked to be the same bits in every repetition.
#
#   tools/bench/taylor_hold.sh          builds syncfmu, packages dist/ (linux64) and runs both parts
#   REPS=21 RUNS=7 tools/bench/taylor_hold.sh     repetitions of part 1 (default 51) and of part 2 (default 31)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
cargo build --release --quiet -p syncfmu
target/release/syncfmu package --out dist --platforms linux64 >/dev/null
echo "$(grep -m1 'model name' /proc/cpuinfo); load average $(cut -d' ' -f1-3 /proc/loadavg); $(date -u '+%F %H:%M UTC')"

ROWS=taylor tools/bench/fmu_vs_c.sh project=dist

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
RUNS=${RUNS:-31} ORDERS=${ORDERS:-0 1 4 6} python3 - "$out" <<'PY'
import glob, hashlib, os, statistics, subprocess, sys, time

out, runs = sys.argv[1], int(os.environ["RUNS"])
orders = [int(p) for p in os.environ["ORDERS"].split()]
csv = {}  # each order's CSV, the same bits in every repetition
wall = {p: [] for p in orders}
cpu = {p: [] for p in orders}
for rep in range(runs):
    for i in range(len(orders)):
        p = orders[(i + rep) % len(orders)]
        command = ["target/release/syncfmu", "simulate", "s1", "--comm-step", "0.02", "--hold-order", str(p),
                   "--out", out]
        t0 = time.perf_counter()
        child = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        _, status, usage = os.wait4(child.pid, 0)
        wall[p].append(time.perf_counter() - t0)
        child.returncode = os.waitstatus_to_exitcode(status)
        error = child.stderr.read().decode()
        if child.returncode != 0:
            sys.exit(f"{' '.join(command)} failed ({child.returncode}):\n{error}")
        cpu[p].append(usage.ru_utime + usage.ru_stime)
        (written,) = glob.glob(f"{out}/*.csv")  # removed after each run: the only one
        digest = hashlib.sha256(open(written, "rb").read()).hexdigest()
        if csv.setdefault(p, digest) != digest:
            sys.exit(f"{' '.join(command)}: {written} differs from the first repetition's")
        os.remove(written)
ms = lambda x: f"{1e3 * x:.1f}"
print(f"\n| S1, 20 ms, whole `syncfmu simulate` | wall min | wall median | CPU min | CPU median | wall / order 0 | CPU / order 0 |")
print("|---|---|---|---|---|---|---|")
w0, c0 = statistics.median(wall[orders[0]]), statistics.median(cpu[orders[0]])
for p in orders:
    w, c = statistics.median(wall[p]), statistics.median(cpu[p])
    print(f"| --hold-order {p} | {ms(min(wall[p]))} ms | {ms(w)} ms | {ms(min(cpu[p]))} ms | {ms(c)} ms "
          f"| {w / w0:.2f}x | {c / c0:.2f}x |")
print(f"medians of {runs} processes per order, orders interleaved; CPU = user + sys of the child (wait4); "
      f"each order's CSV the same bits in every repetition, {len(set(csv.values()))} different CSVs for {len(orders)} orders")
PY
