"""The fuzzer's core: one call and the oracles on what comes back, the hostile values, the calls both
interfaces share, and the run loop. Every action (one turn of the loop, a call or a few) draws from its own
generator, seeded by the batch seed and its index: an action's arguments do not depend on the actions
before it, so a finding replays from (seed, action indices) and a subset of the actions can be tried
without the rest (fmi_fuzz.py --minimise)."""

from __future__ import annotations

import ctypes as C
import math
import mmap
import random
import struct
import time
from dataclasses import dataclass

from . import rules
from .fmus import CO_SIMULATION, DISCARD, ERROR, FATAL, MODEL_EXCHANGE, OK, PENDING, STATUS, Callbacks, LOGGER, \
    Model, Variable, bind, value_error


@dataclass
class Live:
    """An instance the fuzzer made, with what it believes of it (from the statuses it got back)."""
    model: Model
    lib: C.CDLL
    component: int
    env: int
    interface: str  # "cs" or "me"
    time: float = 0.0
    phase: str = "instantiated"  # rules.py: the phases
    next_event: float | None = None  # model exchange: the last nextEventTime announced


class Base:
    MAX_N = 40

    def __init__(self, models: list[Model], seed: int, counter: mmap.mmap | None, interfaces=("cs",),
                 trace: bool = False, forbid=()):
        self.seed = seed
        self.rng = random.Random(seed)
        self.models = models
        self.interfaces = tuple(interfaces)
        self.libs = {m.identifier: bind(m.library) for m in models}
        self.counter = counter
        self.calls = 0
        self.action = 0
        self.statuses = [0] * 6
        self.per_function: dict[str, int] = {}
        self.findings: dict[str, int] = {}
        self.examples: list[str] = []
        self.first: dict | None = None
        self.trace: list[str] | None = [] if trace else None
        # (function, phase) pairs the oracle is told, wrongly, are forbidden: a planted finding that tests
        # replay and minimisation (test_fuzz_model_exchange.py).
        self.forbid = {tuple(x.split(":")) for x in forbid}
        self.slowest = (0.0, "")
        self.on_action = None  # called with each action's index (the parent watches it in shared memory)
        self.messages: list[tuple[int, int, bytes, bytes]] = []  # (env, status, category, text)
        self.logger = LOGGER(self._log)
        self.callbacks = Callbacks(self.logger, None, None, None, 0)
        self.next_env = 1
        self.live: list[Live] = []
        self.states: dict[str, list[int]] = {m.identifier: [] for m in models}  # FMUstate pointers per model
        self.handles: dict = {}  # FMUstate pointer -> states.Handle
        self.blobs: dict[str, list[bytes]] = {m.identifier: [] for m in models}
        self.vr = (C.c_uint * self.MAX_N)()
        self.reals = (C.c_double * self.MAX_N)()
        self.ints = (C.c_int * self.MAX_N)()
        self.out_reals = (C.c_double * self.MAX_N)()
        self.out_ints = (C.c_int * self.MAX_N)()
        self.ptr = C.c_void_p()
        self.size = C.c_size_t()
        self.tables = {"cs": self.cs_actions(), "me": self.me_actions()}

    def _log(self, env, instance, status, category, fmt, text):
        if fmt != b"%s":
            self.finding("odd", f"a message not passed through %s: format {fmt!r}")
        self.messages.append((env or 0, status, category or b"", text or b""))

    def finding(self, kind: str, what: str):
        self.findings[kind] = self.findings.get(kind, 0) + 1
        if self.first is None:
            self.first = {"kind": kind, "action": self.action, "call": self.calls, "what": what}
        if len(self.examples) < 25:
            self.examples.append(f"{kind} at call {self.calls} (action {self.action}): {what}")

    def live_of(self, model: Model, lib, component, env: int, interface: str) -> Live:
        return Live(model, lib, component, env, interface)

    # -- random arguments ---------------------------------------------------------------------------

    def real_value(self, v: Variable | None = None) -> float:
        r = self.rng.random()
        if v is not None and r < 0.55:
            lo, hi = v.min, v.max
            if lo is not None and hi is not None:
                return self.rng.choice([lo, hi, self.rng.uniform(lo, hi), self.rng.uniform(lo, hi)])
            return self.rng.choice([v.start or 0.0, self.rng.gauss(0, 30), self.rng.gauss(0, 1)])
        return self.rng.choice([0.0, -0.0, 1.0, -1.0, 0.5, 1e300, -1e300, 1e154, -1e154, 5e-324, 1e-9, 1e9,
                                math.nan, math.inf, -math.inf, self.rng.gauss(0, 1e3), 1.0000001, -1e-300])

    def int_value(self, v: Variable | None = None) -> int:
        if v is not None and v.min is not None and self.rng.random() < 0.6:
            return self.rng.randint(int(v.min), int(v.max))
        return self.rng.choice([0, 1, 2, 3, 5, -1, 7, 2**31 - 1, -2**31, self.rng.randint(-10, 10)])

    def raw_value(self, v: Variable | None, kind: str):
        if kind == "Real":
            return self.real_value(v)
        if kind == "Integer":
            return self.int_value(v)
        return self.rng.choice([0, 1, 1, 2, -1])

    def vrs(self, model: Model, kind: str) -> list[int]:
        r = self.rng.random()
        pool = model.by_type[kind]
        if r < 0.05:
            return []
        if r < 0.1:
            return [self.rng.choice([len(model.variables), 999, 2**32 - 1])]
        if r < 0.15:
            return [self.rng.choice(model.variables).vr]  # maybe the wrong type
        n = self.rng.randint(1, min(len(pool), 6)) if pool else 1
        return [v.vr for v in self.rng.sample(pool, n)] if pool else [0]

    def fill_vr(self, vrs: list[int]) -> int:
        for i, x in enumerate(vrs):
            self.vr[i] = x
        return len(vrs)

    def null_or(self, array, n: int):
        """The array, or (rarely) NULL with n > 0."""
        return None if n > 0 and self.rng.random() < 0.03 else array

    # -- one call -----------------------------------------------------------------------------------

    def call(self, live: Live | None, name: str, f, *args, expect: bool | None = None,
             refused: str = "refused-valid"):
        """Makes one call and checks what came back: the status and its message (module docstring of
        fmi_fuzz.py), the state table for the fuzzer's belief of the instance's phase, and `expect` where
        the caller knows the outcome (True: must succeed, else a finding of kind `refused`; False: must be
        refused with fmi2Error)."""
        self.calls += 1
        if self.counter is not None:
            struct.pack_into("q", self.counter, 0, self.calls)
        self.per_function[name] = self.per_function.get(name, 0) + 1
        start = len(self.messages)
        t0 = time.perf_counter()
        status = f(*args)
        elapsed = time.perf_counter() - t0
        if elapsed > self.slowest[0]:
            self.slowest = (elapsed, f"{name}{self.describe(args)}")
        if self.trace is not None:
            shown = STATUS[status] if isinstance(status, int) and 0 <= status <= 5 else repr(status)
            where = f"[{live.interface} {live.model.identifier} #{live.env} {live.phase}] " if live else ""
            self.trace.append(f"action {self.action}: {where}{name}{self.describe(args)} -> {shown}")
        if not isinstance(status, int) or not 0 <= status <= 5:
            if status is not None:
                self.finding("odd", f"{name} returned {status!r}")
            return status
        self.statuses[status] += 1
        if status == PENDING:
            self.finding("odd", f"{name} returned fmi2Pending")
        new = self.messages[start:]
        del self.messages[:]
        what = f"{name}{self.describe(args)} returned {STATUS[status]}"
        if status != OK:
            env = live.env if live else 0
            named = [m for m in new if m[0] == env and m[1] == status and m[3].startswith(name.encode() + b":")]
            if not named:
                self.finding("silent", f"{what} with {new!r}")
        if live is not None:
            self.check_state(live, name, status, expect, refused, f"{what} in {live.interface} phase {live.phase}")
            if status == FATAL:
                live.phase = "fatal"
        return status

    def check_state(self, live: Live, name: str, status: int, expect, refused: str, what: str):
        if status == DISCARD:
            # Co-simulation discards a failed step only; model exchange an evaluation its integrator's
            # trial values overflow, which happens in event and continuous-time mode only.
            if live.interface == "cs" and name not in ("fmi2DoStep", "fmi3DoStep") or \
                    live.interface == "me" and live.phase not in ("event", "continuous", "unknown"):
                self.finding("odd", f"{what}: Discard where none is documented")
        allowed = rules.allowed(live.interface, name, live.phase)
        if (name, live.phase) in self.forbid:
            allowed = False
        if allowed is False or expect is False:
            if status != ERROR:
                self.finding("forbidden-accepted", what)
        elif expect and status != OK:
            self.finding(refused, what)

    @staticmethod
    def describe(args) -> str:
        """The arguments after the instance, as a replayed trace shows them (an array as its first n
        elements, n its length argument beside it)."""
        args, shown = args[1:], []
        for i, a in enumerate(args):
            if isinstance(a, C.Array):
                near = [x for x in args[i + 1:i + 2] + args[max(i - 1, 0):i] if isinstance(x, int)]
                n = min(near[0] if near else 1, 8, len(a))
                shown.append(repr([x.value if hasattr(x, "value") else x for x in a[:n]]))
            elif isinstance(a, (C.c_double, C.c_int)):
                shown.append(repr(a.value))
            else:
                shown.append(repr(a)[:40])
        return "(" + ", ".join(shown) + ")"

    def check_values(self, name: str, model: Model, vrs: list[int], out, kind: str):
        for i, vr in enumerate(vrs):
            x = float(out[i]) if kind != "Boolean" else float(out[i] != 0)
            if kind == "Boolean" and out[i] not in (0, 1):
                self.finding("non-finite", f"{name}: {model.by_vr[vr].name} = {out[i]} is not fmi2True/fmi2False")
            why = value_error(model.by_vr[vr], x)
            if why:
                self.finding("non-finite", f"{name} returned fmi2OK with {model.by_vr[vr].name} = {x!r}: {why}")

    # -- the calls both interfaces have -------------------------------------------------------------

    def instantiate(self):
        model = self.rng.choice(self.models)
        interface = self.rng.choice(self.interfaces)
        lib = self.libs[model.identifier]
        env = self.next_env
        self.next_env += 1
        self.callbacks.componentEnvironment = env
        r = self.rng.random()
        kind = CO_SIMULATION if interface == "cs" else MODEL_EXCHANGE
        name, guid, callbacks = b"fuzz", model.guid.encode(), C.byref(self.callbacks)
        if r < 0.03:
            guid = b"{not-the-guid}"
        elif r < 0.05:
            kind = self.rng.choice([2, -1, 99])
        elif r < 0.06:
            name = b""
        elif r < 0.065:
            callbacks = None
        start = len(self.messages)
        self.calls += 1
        self.per_function["fmi2Instantiate"] = self.per_function.get("fmi2Instantiate", 0) + 1
        c = lib.fmi2Instantiate(name, kind, guid, b"file:///nowhere", callbacks, 0, self.rng.random() < 0.2)
        if self.trace is not None:
            self.trace.append(f"action {self.action}: fmi2Instantiate({model.identifier}, fmuType {kind}, "
                              f"env {env}) -> {'NULL' if not c else 'instance'}")
        new = self.messages[start:]
        del self.messages[:]
        if not c:
            if callbacks is not None and not any(m[0] == env and m[3].startswith(b"fmi2Instantiate:") for m in new):
                self.finding("silent", f"fmi2Instantiate refused without a message: {new!r}")
            if r >= 0.065:
                self.finding("refused-valid", f"fmi2Instantiate({model.identifier}, {interface}) refused: {new!r}")
            return
        if r < 0.065:
            self.finding("odd", f"fmi2Instantiate accepted bad arguments (case {r:.3f})")
        self.live.append(self.live_of(model, lib, c, env, interface))

    def initialization_step(self, live: Live, stop: float, initialized: str) -> bool:
        """The life cycle's first phases, both interfaces: set up and enter initialization, or leave it (to
        the phase `initialized`). False if the instance is past them."""
        lib, c = live.lib, live.component
        if live.phase == "instantiated":
            if self.call(live, "fmi2SetupExperiment", lib.fmi2SetupExperiment, c, 0, 0.0, 0.0,
                         self.rng.random() < 0.3, stop) == OK:
                live.time = 0.0
            if self.call(live, "fmi2EnterInitializationMode", lib.fmi2EnterInitializationMode, c) == OK:
                live.phase = "init"
        elif live.phase == "init":
            if self.call(live, "fmi2ExitInitializationMode", lib.fmi2ExitInitializationMode, c) == OK:
                live.phase = initialized
        else:
            return False
        return True

    def free(self, live: Live):
        self.call(live, "fmi2FreeInstance", live.lib.fmi2FreeInstance, live.component)
        self.live.remove(live)
        self.forget_states_of(live)

    def reset(self, live: Live):
        if self.call(live, "fmi2Reset", live.lib.fmi2Reset, live.component) == OK:
            live.phase, live.time = "instantiated", 0.0

    def read(self, live: Live, kind: str, vrs: list[int]) -> tuple[int, list[float]]:
        """fmi2Get<kind> of these variables, checked; the values as the set rules compare them."""
        n = self.fill_vr(vrs)
        out = self.out_reals if kind == "Real" else self.out_ints
        status = self.call(live, f"fmi2Get{kind}", getattr(live.lib, f"fmi2Get{kind}"), live.component, self.vr, n,
                           out)
        if status != OK:
            return status, []
        self.check_values(f"fmi2Get{kind}", live.model, vrs, out, kind)
        return status, [rules.as_value(live.model.by_vr[vr], out[i]) for i, vr in enumerate(vrs)]

    def get(self, live: Live, kind: str):
        n = self.fill_vr(self.vrs(live.model, kind))
        vrs = list(self.vr[:n])
        out = self.out_reals if kind == "Real" else self.out_ints
        f = getattr(live.lib, f"fmi2Get{kind}")
        status = self.call(live, f"fmi2Get{kind}", f, live.component, self.null_or(self.vr, n), n, self.null_or(out, n))
        if status == OK:
            self.check_values(f"fmi2Get{kind}", live.model, vrs, out, kind)

    def set(self, live: Live, kind: str):
        """A set with hostile values, held to the set rules (rules.expected_set): where some variable may
        not change in this phase, its value is read first and, half the time, set again unchanged."""
        model = live.model
        vrs = self.vrs(model, kind)
        raws = [self.raw_value(model.by_vr.get(vr), kind) for vr in vrs]
        which = rules.set_kind(live.phase)
        locked = [vr for vr in vrs if which and (v := model.by_vr.get(vr)) is not None and v.type == kind
                  and v.causality in ("input", "parameter") and not rules.may_change(v, which)]
        current = None
        if locked and rules.allowed(live.interface, f"fmi2Get{kind}", live.phase):
            status, values = self.read(live, kind, locked)
            if status == OK:
                current = dict(zip(locked, values))
                if self.rng.random() < 0.5:
                    raws = [current[vr] if vr in current else raw for vr, raw in zip(vrs, raws)]
        n = self.fill_vr(vrs)
        values = self.reals if kind == "Real" else self.ints
        for i, raw in enumerate(raws):
            values[i] = raw if kind == "Real" else int(raw)
        vr_arg, value_arg = self.null_or(self.vr, n), self.null_or(values, n)
        expect = rules.expected_set(model, kind, live.phase, vrs, [values[i] for i in range(n)],
                                    vr_arg is None or value_arg is None, current)
        self.call(live, f"fmi2Set{kind}", getattr(live.lib, f"fmi2Set{kind}"), live.component, vr_arg, n, value_arg,
                  expect=expect)

    def setup(self, live: Live):
        r = self.rng
        start = r.choice([0.0, 0.0, 1.0, -5.0, 1e15, 1e303, math.nan, math.inf])
        stop = r.choice([10.0, start + 1.0, start - 1.0, math.nan, 1e300])
        tol = r.choice([1e-6, 1e-11, 1e-20, 0.5, -1.0, math.nan])
        if self.call(live, "fmi2SetupExperiment", live.lib.fmi2SetupExperiment, live.component, r.random() < 0.3, tol,
                     start, r.random() < 0.4, stop) in (OK, 1):
            live.time = start

    def debug_logging(self, live: Live):
        names = [b"logAll", b"logStatusError", b"logStatusWarning", b"logStatusDiscard", b"logStatusFatal", b"bogus"]
        chosen = self.rng.sample(names, self.rng.randint(0, 3))
        array = (C.c_char_p * max(1, len(chosen)))(*chosen)
        self.call(live, "fmi2SetDebugLogging", live.lib.fmi2SetDebugLogging, live.component, self.rng.random() < 0.5,
                  len(chosen), self.null_or(array, len(chosen)))

    def directional_derivative(self, live: Live):
        m = live.model
        unknowns = [v.vr for v in self.rng.sample(m.variables, self.rng.randint(0, 3))]
        knowns = [v.vr for v in self.rng.sample(m.variables, self.rng.randint(0, 3))]
        u = (C.c_uint * max(1, len(unknowns)))(*unknowns)
        k = (C.c_uint * max(1, len(knowns)))(*knowns)
        dv = (C.c_double * max(1, len(knowns)))(*[self.real_value() for _ in knowns])
        out = (C.c_double * max(1, len(unknowns)))()
        status = self.call(live, "fmi2GetDirectionalDerivative", live.lib.fmi2GetDirectionalDerivative, live.component,
                           u, len(unknowns), k, len(knowns), dv, out)
        if status == OK and not all(math.isfinite(out[i]) for i in range(len(unknowns))):
            self.finding("non-finite", f"fmi2GetDirectionalDerivative = {list(out)} with fmi2OK")

    def strings(self, live: Live):
        name = self.rng.choice(["fmi2GetString", "fmi2SetString"])
        n = self.rng.choice([0, 1])
        self.fill_vr([0])
        strings = (C.c_char_p * 1)(b"x")
        self.call(live, name, getattr(live.lib, name), live.component, self.vr, n, strings)

    def read_everything(self, live: Live):
        """Every variable of every type, checked (a restored state's outputs must hold)."""
        for kind in ("Real", "Integer", "Boolean"):
            vrs = [v.vr for v in live.model.by_type[kind]]
            if vrs:
                self.read(live, kind, vrs)
        (self.read_own_me if live.interface == "me" else self.read_own_cs)(live)

    # -- the run ------------------------------------------------------------------------------------

    def run(self, calls: int | None = None, actions=None):
        """Actions until `calls` calls were made, or exactly the actions of these indices."""
        indices = sorted(set(actions)) if actions is not None else None
        i = 0
        while True:
            if indices is None:
                if self.calls >= calls:
                    break
                self.action = i
                i += 1
            else:
                if i == len(indices):
                    break
                self.action = indices[i]
                i += 1
            if self.on_action is not None:
                self.on_action(self.action)
            self.rng = random.Random(self.seed * 1_000_003 + self.action)
            self.step()
        for live in list(self.live):
            self.free(live)

    def step(self):
        if len(self.live) < 2 or self.rng.random() < 0.002:
            self.instantiate()
            return
        live = self.rng.choice(self.live)
        if live.phase == "fatal":
            self.free(live)
            return
        functions, weights = self.tables[live.interface]
        self.rng.choices(functions, weights)[0](live)

    def report(self) -> dict:
        return {"calls": self.calls, "actions": self.action + 1, "statuses": dict(zip(STATUS, self.statuses)),
                "findings": self.findings, "examples": self.examples, "first": self.first,
                "per_function": self.per_function, "slowest_call_s": self.slowest[0],
                "slowest_call": self.slowest[1], "trace": self.trace}
