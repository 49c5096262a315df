"""A random FMI 2.0 call-sequence fuzzer through the packaged shared libraries, of both interfaces (issues 14
and 23; docs/reliability.md). The fuzzer itself is the package tests/fuzz/; this file runs it.

It loads the three FMUs' binaries with ctypes, as any C importer would, and makes random calls: every
function of the co-simulation and of the model exchange API, in random states, with random arguments, bad
ones included (NaN, infinities, huge and tiny numbers, values outside the declared ranges, unknown value
references, NULL arrays, wrong step sizes, communication points and times, states of the wrong length,
foreign and corrupted FMU states). Seeded: each action (one turn of the loop) draws from a generator of the
batch seed and its index, so a batch seed and action indices give the same calls again (--replay), and a
finding is minimised to the few actions that still give it (--minimise).

Each batch runs in a child process, so a crash or a hang ends only the child; the parent watches a call
counter the child keeps in shared memory and kills a child whose call takes longer than the time limit.
What it reports (the rules restated from the standard, the modelDescription.xml and the docs, in
tests/fuzz/rules.py and blobs.py, not taken from the runtime's code):

- crash: the child died (a signal, or an exit without its report);
- hang: one call took longer than the per-call time limit;
- silent: a status other than fmi2OK with no log message of that status naming the function;
- non-finite: fmi2OK from a get whose value is not finite, not in the declared range or not of its type,
  or from a model exchange call that hands out a non-finite state, derivative, event indicator or
  nominal, or flags that are not booleans;
- forbidden-accepted: a call the state table forbids in the instance's state, or a set the variable rules
  forbid (a change the state does not allow, a bad value), not refused with fmi2Error;
- refused-valid: a valid instantiation, set of valid values (or of values the state forbids to change,
  unchanged) or states not accepted;
- refused-own-state: an FMU state the FMU wrote (the bytes it serialized, a state it handed out) that it
  then refuses to read back or restore into an instance of its interface;
- event-in-past: a nextEventTime not after the instance's time;
- stderr: anything the FMUs wrote to the host's stderr;
- odd: any other breach (a status outside the enum, a message not passed through "%s", fmi2Pending,
  fmi2Discard where none is documented).

Usage: fmi_fuzz.py --fmus DIR [--calls N] [--batch N] [--seed S] [--interfaces cs,me] [--time-limit SECONDS]
[--json FILE]; --campaign for the corrupted-state campaign; --replay SEED --actions I,J,.. [--trace] to
replay a batch's actions; --minimise SEED [--calls N] to minimise the first finding of that batch (SEED is
a batch seed as the report's examples name it). DIR holds the extracted FMUs, one folder per model
identifier, or the .fmu files. Exit code 0 when nothing was found, 1 otherwise.
"""

from __future__ import annotations

import argparse
import json
import math
import mmap
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fuzz import Fuzzer  # noqa: E402
from fuzz.blobs import blob_error, campaign, layout, reseal  # noqa: E402,F401
from fuzz.fmus import (CO_SIMULATION_API, LOGGER, MODEL_EXCHANGE_ONLY, MODELS, Callbacks, bind,  # noqa: E402,F401
                       extract, load_model)

# Kinds of finding a trial in the parent process cannot see: they need the child.
CHILD_ONLY = ("crash", "hang", "stderr")


def child_main(args):
    models = [load_model(Path(args.fmus) / m) for m in MODELS]
    counter = None
    if args.counter:
        with open(args.counter, "r+b") as f:
            counter = mmap.mmap(f.fileno(), 16)
    actions = json.loads(Path(args.actions).read_text()) if args.actions else None
    fuzzer = Fuzzer(models, args.seed, counter, args.interfaces.split(","), trace=args.trace, forbid=args.forbid)
    if counter is not None:
        fuzzer.on_action = lambda i: struct.pack_into("q", counter, 8, i)
    if args.campaign:
        tally = campaign(fuzzer, args.seed)
        report = fuzzer.report()
        report.update(tally)
    else:
        fuzzer.run(args.calls, actions)
        report = fuzzer.report()
    sys.stdout.write(json.dumps(report) + "\n")
    sys.stdout.flush()


def run_batch(fmus: Path, seed: int, calls: int, time_limit: float, mode: tuple = (), interfaces=("cs",),
              actions: list[int] | None = None, trace: bool = False, forbid=(), script: str = __file__) -> dict:
    """One batch in a child process running `script` (this file, or another fuzzer on tests/fuzz/:
    fmi3_fuzz.py): `calls` calls, or exactly the actions of these indices."""
    with tempfile.NamedTemporaryFile(prefix="fuzz-counter-") as counter_file, \
            tempfile.NamedTemporaryFile("w", prefix="fuzz-actions-", suffix=".json") as actions_file:
        counter_file.write(bytes(16))
        counter_file.flush()
        counter = mmap.mmap(counter_file.fileno(), 16)
        extra = list(mode) + [f"--forbid={x}" for x in forbid] + (["--trace"] if trace else [])
        if actions is not None:
            json.dump(actions, actions_file)
            actions_file.flush()
            extra += ["--actions", actions_file.name]
        child = subprocess.Popen([sys.executable, script, "--child", "--fmus", str(fmus), "--seed", str(seed),
                                  "--calls", str(calls), "--counter", counter_file.name,
                                  "--interfaces", ",".join(interfaces), *extra],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        last, since, hang = -1, time.monotonic(), None
        while child.poll() is None:
            time.sleep(0.02)
            now_count = struct.unpack_from("q", counter, 0)[0]
            if now_count != last:
                last, since = now_count, time.monotonic()
            elif time.monotonic() - since > time_limit:
                hang = now_count
                child.kill()
                break
        stdout, stderr = child.communicate()
        action = struct.unpack_from("q", counter, 8)[0]
        counter.close()
    report = {"calls": last, "findings": {}, "examples": [], "statuses": {}, "per_function": {},
              "slowest_call_s": 0.0, "slowest_call": "", "first": None}
    lines = stdout.decode(errors="replace").strip().splitlines()
    if hang is not None:
        report["findings"]["hang"] = 1
        report["examples"].append(f"hang at call {hang} (action {action}) of batch seed {seed}: no answer within "
                                  f"{time_limit} s")
        report["first"] = {"kind": "hang", "action": action, "call": hang}
    elif child.returncode != 0 or not lines:
        report["findings"]["crash"] = 1
        report["examples"].append(f"crash at call {last} (action {action}) of batch seed {seed}: exit code "
                                  f"{child.returncode}; {stderr.decode(errors='replace')[-500:]}")
        report["first"] = {"kind": "crash", "action": action, "call": last}
    else:
        report = json.loads(lines[-1])
    if stderr.strip() and hang is None and child.returncode == 0:
        report["findings"]["stderr"] = report["findings"].get("stderr", 0) + 1
        report["examples"].append(f"stderr of batch seed {seed}: {stderr.decode(errors='replace')[:300]!r}")
        report["first"] = report.get("first") or {"kind": "stderr", "action": report.get("actions", 1) - 1}
    return report


def batch_seed(seed: int, k: int) -> int:
    return seed * 1_000_003 + k


def fuzz(fmus: Path, calls: int, batch: int, seed: int, time_limit: float, progress=None, interfaces=("cs",),
         script: str = __file__) -> dict:
    total = {"calls": 0, "batches": 0, "findings": {}, "examples": [], "statuses": {}, "per_function": {},
             "slowest_call_s": 0.0, "slowest_call": "", "seed": seed, "batch_size": batch,
             "interfaces": list(interfaces), "first_findings": []}
    started = time.monotonic()
    for k in range(math.ceil(calls / batch)):
        n = min(batch, calls - k * batch)
        r = run_batch(fmus, batch_seed(seed, k), n, time_limit, interfaces=interfaces, script=script)
        total["calls"] += max(r["calls"], 0)
        total["batches"] += 1
        for key in ("findings", "statuses", "per_function"):
            for name, count in r[key].items():
                total[key][name] = total[key].get(name, 0) + count
        total["examples"] += [f"[batch seed {batch_seed(seed, k)}] {e}" for e in r["examples"]][
            : max(0, 40 - len(total["examples"]))]
        if r.get("first"):
            total["first_findings"].append({"batch_seed": batch_seed(seed, k), "calls": n, **r["first"]})
        if r["slowest_call_s"] > total["slowest_call_s"]:
            total["slowest_call_s"], total["slowest_call"] = r["slowest_call_s"], r["slowest_call"]
        if progress:
            progress(total)
    total["seconds"] = time.monotonic() - started
    return total


def trial(fmus: Path, seed: int, actions: list[int], kind: str, time_limit: float, interfaces, forbid) -> bool:
    """Whether these actions of the batch still give a finding of this kind: in this process where the kind
    allows it (fast), in a child otherwise."""
    if kind in CHILD_ONLY:
        r = run_batch(fmus, seed, 0, time_limit, interfaces=interfaces, actions=actions, forbid=forbid)
        return kind in r["findings"]
    fuzzer = Fuzzer([load_model(fmus / m) for m in MODELS], seed, None, interfaces, forbid=forbid)
    fuzzer.run(actions=actions)
    return kind in fuzzer.findings


def ddmin(items: list[int], test) -> list[int]:
    """Zeller's delta debugging: a subset of `items` for which `test` holds and from which no single chunk
    of the last granularity can be removed."""
    n = 2
    while len(items) >= 2:
        size = math.ceil(len(items) / n)
        chunks = [items[i:i + size] for i in range(0, len(items), size)]
        for i, chunk in enumerate(chunks):
            if test(chunk):
                items, n = chunk, 2
                break
            rest = [x for j, c in enumerate(chunks) if j != i for x in c]
            if len(chunks) > 2 and test(rest):
                items, n = rest, max(n - 1, 2)
                break
        else:
            if n >= len(items):
                break
            n = min(len(items), 2 * n)
    return items


def minimise(fmus: Path, seed: int, calls: int, time_limit: float, interfaces=("cs",), kind: str | None = None,
             forbid=()) -> dict:
    """The first finding of batch `seed` (of `calls` calls), reduced to the fewest actions that still give
    it: the actions up to the one that found it, then delta debugging; the replayed trace of the result."""
    report = run_batch(fmus, seed, calls, time_limit, interfaces=interfaces, forbid=forbid)
    first = report.get("first")
    if first is None or (kind and kind not in report["findings"]):
        return {"seed": seed, "found": False, "findings": report["findings"]}
    kind = kind or first["kind"]
    upto = first["action"] if kind == first["kind"] else report["actions"] - 1
    candidates = list(range(upto + 1))
    trials = [0]

    def test(actions):
        trials[0] += 1
        return trial(fmus, seed, actions, kind, time_limit, interfaces, forbid)

    if not test(candidates):
        return {"seed": seed, "found": True, "kind": kind, "reproduced": False, "actions": candidates}
    actions = ddmin(candidates, test)
    replay = run_batch(fmus, seed, 0, time_limit, interfaces=interfaces, actions=actions, trace=True, forbid=forbid)
    return {"seed": seed, "found": True, "kind": kind, "reproduced": kind in replay["findings"], "from": upto + 1,
            "actions": actions, "trials": trials[0], "trace": replay.get("trace"), "examples": replay["examples"]}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--fmus", required=True)
    p.add_argument("--calls", type=float, default=1e5)
    p.add_argument("--batch", type=int, default=50_000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--interfaces", default="cs", help="cs, me or cs,me: which interfaces' instances to make")
    p.add_argument("--time-limit", type=float, default=5.0, help="seconds one call may take before it is a hang")
    p.add_argument("--json", help="also write the report here")
    p.add_argument("--campaign", action="store_true", help="the corrupted-state campaign instead of random calls")
    p.add_argument("--replay", type=int, metavar="SEED", help="replay these --actions of batch SEED")
    p.add_argument("--minimise", type=int, metavar="SEED", help="minimise the first finding of batch SEED")
    p.add_argument("--kind", help="with --minimise: the kind of finding to keep (default: the first found)")
    p.add_argument("--actions", help="action indices, comma-separated (with --replay) or a JSON file (child)")
    p.add_argument("--trace", action="store_true", help="log every call with its arguments and status")
    p.add_argument("--forbid", action="append", default=[], metavar="CALL:PHASE",
                   help="tell the oracle, wrongly, that CALL is forbidden in PHASE (to test minimisation)")
    p.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--counter", help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.child:
        args.calls = int(args.calls)
        child_main(args)
        return
    interfaces = tuple(args.interfaces.split(","))
    with tempfile.TemporaryDirectory() as tmp:
        fmus = extract(Path(args.fmus), Path(tmp))

        def progress(t):
            print(f"\r{t['calls']:,} calls, {t['batches']} batches, findings {t['findings']}", end="", file=sys.stderr)

        if args.campaign:
            report = run_batch(fmus, args.seed, 0, args.time_limit, ("--campaign",))
        elif args.replay is not None:
            actions = [int(x) for x in args.actions.split(",")]
            report = run_batch(fmus, args.replay, 0, args.time_limit, interfaces=interfaces, actions=actions,
                               trace=args.trace, forbid=args.forbid)
        elif args.minimise is not None:
            report = minimise(fmus, args.minimise, int(args.calls), args.time_limit, interfaces, args.kind,
                              args.forbid)
            report["findings"] = {} if not report.get("found") else {report["kind"]: 1}
        else:
            report = fuzz(fmus, int(args.calls), args.batch, args.seed, args.time_limit, progress, interfaces)
    print(file=sys.stderr)
    print(json.dumps(report, indent=1))
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1))
    sys.exit(1 if report["findings"] else 0)


if __name__ == "__main__":
    main()
