"""The random call-sequence fuzzer of tests/fuzz/ (docs/reliability.md) for the FMI 3.0 API of the same
binaries: every function of both interfaces (co-simulation and model exchange) and the ones the FMUs
declare absent, in random states, with random arguments, bad ones included; the same child processes, per-call
time limit, corrupted-state campaign and findings (crash, hang, silent, non-finite, stderr, odd), the rules
restated from FMI 3.0 and the FMI 3.0 modelDescription.xml.

Usage: fmi3_fuzz.py --fmus DIR [--calls N] [--batch N] [--seed S] [--time-limit SECONDS] [--json FILE]
[--campaign] (DIR holds the packaging's fmi3/ folder of .fmu files, or the extracted FMUs, one folder per
model identifier). Exit code 0 when nothing was found, 1 otherwise.
"""

from __future__ import annotations

import argparse
import ctypes as C
import json
import math
import mmap
import random
import struct
import sys
import tempfile
from pathlib import Path

import zlib

sys.path.insert(0, str(Path(__file__).resolve().parent))

import fmi_fuzz as two  # noqa: E402
from fuzz.base import Base, Live  # noqa: E402
from fuzz.blobs import blob_error, corrupt, variants  # noqa: E402
from fuzz.fmi3_fmus import (ARRAYS, DISCARD, ERROR, FATAL, LOG, OK, OTHER, SIGNATURES, STATUS,  # noqa: E402,F401
                             WARNING, bind, extract, load_model)
from fuzz.fmus import MODELS, Model  # noqa: E402
from fuzz.states import interface_of  # noqa: E402




class Fuzzer3(Base):
    """tests/fuzz/'s core (fuzz/base.py: one call and its oracles, the hostile values, the bookkeeping) on the
    FMI 3.0 functions: their arguments and FMI 3.0's calls. Its own loop, not the FMI 2.0 fuzzer's replayable
    actions: a finding names its batch seed, and replays by running that batch again."""

    def __init__(self, models: list[Model], seed: int, counter: mmap.mmap | None):
        # Base's bookkeeping without its FMI 2.0 action tables and bindings.
        self.seed, self.action, self.first, self.trace, self.forbid, self.on_action = seed, 0, None, None, set(), None
        self.interfaces, self.handles = ("cs", "me"), {}
        self.rng = random.Random(seed)
        self.models = models
        self.libs = {m.identifier: bind(m.library) for m in models}
        self.counter = counter
        self.calls, self.statuses, self.per_function = 0, [0] * 6, {}
        self.findings, self.examples, self.slowest = {}, [], (0.0, "")
        self.messages = []
        self.log = LOG(self._log3)
        self.next_env, self.live = 1, []
        self.states = {m.identifier: [] for m in models}
        self.blobs = {m.identifier: [] for m in models}
        self.vr = (C.c_uint * self.MAX_N)()
        self.reals, self.out_reals = (C.c_double * self.MAX_N)(), (C.c_double * self.MAX_N)()
        self.ints, self.out_ints = (C.c_int32 * self.MAX_N)(), (C.c_int32 * self.MAX_N)()
        self.bools, self.out_bools = (C.c_uint8 * self.MAX_N)(), (C.c_uint8 * self.MAX_N)()
        self.flags = [C.c_uint8() for _ in range(6)]
        self.last = C.c_double()
        self.ptr, self.size = C.c_void_p(), C.c_size_t()

    def _log3(self, env, status, category, text):
        self.messages.append((env or 0, status, category or b"", text or b""))

    def check_values(self, name: str, model: Model, vrs: list[int], out, kind: str):
        """fmi_fuzz's check, and `time` (the value reference after the table's last) a finite Float64 (a start
        time may be negative)."""
        time_vr = len(model.variables)
        for i, vr in enumerate(vrs):
            if vr == time_vr and not (kind == "Real" and math.isfinite(out[i])):
                self.finding("non-finite", f"{name} returned fmi3OK with time = {out[i]!r}")
        kept = [(i, vr) for i, vr in enumerate(vrs) if vr != time_vr]
        values = [out[i] for i, _ in kept]
        super().check_values(name, model, [vr for _, vr in kept], values, kind)

    def out(self, i: int):
        return C.byref(self.flags[i]) if self.rng.random() > 0.02 else None

    def instantiate(self):
        model = self.rng.choice(self.models)
        lib, env = self.libs[model.identifier], self.next_env
        self.calls += 1
        self.per_function["fmi3GetVersion"] = self.per_function.get("fmi3GetVersion", 0) + 1
        if lib.fmi3GetVersion() != b"3.0":
            self.finding("odd", f"fmi3GetVersion = {lib.fmi3GetVersion()!r}")
        self.next_env += 1
        r = self.rng.random()
        name, token = b"fuzz", model.guid.encode()
        if r < 0.03:
            token = b"{not-the-token}"
        elif r < 0.04:
            name = b" "
        interface = "me" if self.rng.random() < 0.4 else "cs"
        function = "fmi3InstantiateModelExchange" if interface == "me" else "fmi3InstantiateCoSimulation"
        if self.rng.random() < 0.01:
            function, interface = "fmi3InstantiateScheduledExecution", "se"
        logging = self.rng.random() < 0.2
        event_mode = self.rng.random() < 0.03
        self.calls += 1
        self.per_function[function] = self.per_function.get(function, 0) + 1
        start = len(self.messages)
        f = getattr(lib, function)
        if interface == "me":
            c = f(name, token, None, 0, logging, env, self.log)
        elif interface == "cs":
            required = (C.c_uint * 1)(0)
            n_required = 1 if self.rng.random() < 0.02 else 0
            c = f(name, token, None, 0, logging, event_mode, self.rng.random() < 0.5, required, n_required, env,
                  self.log, None)
        else:
            c = f(name, token, None, 0, logging, env, self.log, None, None, None)
        new = self.messages[start:]
        del self.messages[:]
        bad = r < 0.04 or interface == "se" or (interface == "cs" and (event_mode or n_required))
        if not c:
            if not any(m[0] == env and m[3].startswith(function.encode() + b":") for m in new):
                self.finding("silent", f"{function} refused without a message: {new!r}")
            if not bad:
                self.finding("odd", f"{function} refused good arguments: {new!r}")
            return
        if bad:
            self.finding("odd", f"{function} accepted bad arguments")
        self.live.append(Live(model, lib, c, env, interface))

    def free(self, live):
        self.call(live, "fmi3FreeInstance", live.lib.fmi3FreeInstance, live.component)
        self.live.remove(live)
        # Its FMU states were freed with it (issue 24's registry): no longer the fuzzer's to restore or free.
        mine = self.states[live.model.identifier]
        mine[:] = [s for s in mine if s[4] is not live]

    def plain(self, live, name: str):
        """A call with the instance alone, its state change noted when it succeeds."""
        status = self.call(live, name, getattr(live.lib, name), live.component)
        if status in (OK, WARNING):
            live.phase = {"fmi3ExitInitializationMode": "event" if live.interface == "me" else "stepping",
                          "fmi3EnterEventMode": "event", "fmi3EnterContinuousTimeMode": "continuous",
                          "fmi3Terminate": "terminated", "fmi3Reset": "instantiated"}.get(name, live.phase)
            if name == "fmi3Reset":
                live.time = 0.0
        return status

    def enter_initialization(self, live, honest: bool):
        r = self.rng
        start = 0.0 if honest else r.choice([0.0, 0.0, 1.0, -5.0, 1e15, 1e303, math.nan, math.inf])
        stop = r.choice([10.0, start + 1.0, start - 1.0, math.nan, 1e300]) if not honest else 10.0
        tol = r.choice([1e-6, 1e-11, 1e-20, 0.5, -1.0, math.nan])
        status = self.call(live, "fmi3EnterInitializationMode", live.lib.fmi3EnterInitializationMode, live.component,
                           r.random() < 0.3, tol, start, r.random() < 0.4, stop)
        if status in (OK, WARNING):
            live.time, live.phase = start, "init"

    def lifecycle(self, live):
        step = {"instantiated": lambda: self.enter_initialization(live, True),
                "init": lambda: self.plain(live, "fmi3ExitInitializationMode"),
                "stepping": lambda: self.do_step(live, honest=True),
                "event": lambda: self.update_discrete_states(live),
                "continuous": lambda: self.continuous(live, honest=True)}.get(live.phase)
        if step is None:
            self.plain(live, "fmi3Reset")
        else:
            step()

    def do_step(self, live, honest: bool):
        r = self.rng.random()
        h = self.rng.choice([1e-3, 1e-2, 0.1, 1e-3, 0.05]) if honest or r < 0.5 else self.rng.choice(
            [0.0, -1e-3, math.nan, math.inf, 1e300, 1e6, 1e4, 1e-12, 5e-324, 10.0 ** self.rng.uniform(-12, 3)])
        t = live.time if honest or self.rng.random() < 0.7 else self.rng.choice(
            [live.time + 1e-3, live.time - 1e-3, math.nan, -1.0, 1e15, live.time + h])
        self.last.value = math.nan
        last = C.byref(self.last) if self.rng.random() > 0.02 else None
        status = self.call(live, "fmi3DoStep", live.lib.fmi3DoStep, live.component, t, h, self.rng.random() < 0.5,
                           self.out(0), self.out(1), self.out(2), last)
        if status == OK:
            if any(self.flags[i].value for i in range(3)) or self.last.value != t + h:
                self.finding("odd", f"fmi3DoStep({t}, {h}) = OK with flags {[f.value for f in self.flags[:3]]}, "
                                    f"lastSuccessfulTime {self.last.value}")
            live.time = t + h
        elif status == FATAL:
            live.phase = "fatal"

    def get(self, live, kind: str):
        n = self.fill_vr(self.vrs(live.model, kind))
        vrs = list(self.vr[:n])
        out = {"Real": self.out_reals, "Integer": self.out_ints, "Boolean": self.out_bools}[kind]
        name = f"fmi3Get{ {'Real': 'Float64', 'Integer': 'Int32'}.get(kind, kind) }"
        m = n if self.rng.random() > 0.03 else n + 1
        status = self.call(live, name, getattr(live.lib, name), live.component, self.null_or(self.vr, n), n,
                           self.null_or(out, n), m)
        if status == OK:
            self.check_values(name, live.model, vrs, out, kind)

    def set(self, live, kind: str):
        n = self.fill_vr(self.vrs(live.model, kind))
        by_vr = {v.vr: v for v in live.model.variables}
        for i in range(n):
            v = by_vr.get(self.vr[i])
            if kind == "Real":
                self.reals[i] = self.real_value(v)
            elif kind == "Integer":
                self.ints[i] = self.int_value(v)
            else:
                self.bools[i] = self.rng.choice([0, 1, 1, 2, 255])
        values = {"Real": self.reals, "Integer": self.ints, "Boolean": self.bools}[kind]
        name = f"fmi3Set{ {'Real': 'Float64', 'Integer': 'Int32'}.get(kind, kind) }"
        m = n if self.rng.random() > 0.03 else max(0, n - 1)
        self.call(live, name, getattr(live.lib, name), live.component, self.null_or(self.vr, n), n,
                  self.null_or(values, n), m)

    def other_type(self, live):
        kind = self.rng.choice(list(OTHER))
        name = f"fmi3{self.rng.choice(['Get', 'Set'])}{kind}"
        n = self.fill_vr(self.vrs(live.model, "Real") if self.rng.random() < 0.8 else [])
        values = (OTHER[kind] * max(1, n))()
        self.call(live, name, getattr(live.lib, name), live.component, self.vr, n, self.null_or(values, n), n)

    def continuous(self, live, honest: bool):
        """Model exchange between events: time, states, derivatives, indicators, nominals, the step's end."""
        nx = 3 if live.model.identifier == "UnifiedChaoticSystem" else 0
        n = nx if honest or self.rng.random() < 0.7 else self.rng.choice([0, 1, 2, 4, 40])
        lib, c = live.lib, live.component
        which = self.rng.random()
        if which < 0.25:
            t = live.time + 1e-3 if honest or self.rng.random() < 0.7 else self.rng.choice([math.nan, -1.0, 1e300])
            if self.call(live, "fmi3SetTime", lib.fmi3SetTime, c, t) == OK:
                live.time = t
        elif which < 0.45:
            for i in range(n):
                self.reals[i] = self.real_value() if not honest else self.rng.gauss(0, 10)
            self.call(live, "fmi3SetContinuousStates", lib.fmi3SetContinuousStates, c, self.null_or(self.reals, n), n)
        elif which < 0.8:
            name = self.rng.choice(["fmi3GetContinuousStates", "fmi3GetContinuousStateDerivatives",
                                    "fmi3GetEventIndicators", "fmi3GetNominalsOfContinuousStates"])
            if self.call(live, name, getattr(lib, name), c, self.null_or(self.out_reals, n), n) == OK:
                bad = [self.out_reals[i] for i in range(n) if not math.isfinite(self.out_reals[i])]
                if bad or name.endswith("Nominals") and any(self.out_reals[i] <= 0 for i in range(n)):
                    self.finding("non-finite", f"{name} = {list(self.out_reals[:n])} with fmi3OK")
        else:
            status = self.call(live, "fmi3CompletedIntegratorStep", lib.fmi3CompletedIntegratorStep, c,
                               self.rng.random() < 0.5, self.out(0), self.out(1))
            if status == OK and (self.flags[0].value or self.flags[1].value):
                self.finding("odd", "fmi3CompletedIntegratorStep asks for an event or the end: no model has either")

    def update_discrete_states(self, live):
        status = self.call(live, "fmi3UpdateDiscreteStates", live.lib.fmi3UpdateDiscreteStates, live.component,
                           *[self.out(i) for i in range(5)], C.byref(self.last))
        if status == OK and self.flags[4].value and not math.isfinite(self.last.value):
            self.finding("non-finite", f"fmi3UpdateDiscreteStates: nextEventTime {self.last.value}")
        if status == OK and self.rng.random() < 0.7:
            self.plain(live, "fmi3EnterContinuousTimeMode")

    def fmu_state(self, live):
        lib, c, mine = live.lib, live.component, self.states[live.model.identifier]
        r = self.rng.random()
        if r < 0.3:
            self.ptr.value = None
            if self.call(live, "fmi3GetFMUState", lib.fmi3GetFMUState, c, C.byref(self.ptr)) == OK and self.ptr.value:
                mine.append((self.ptr.value, live.phase, live.time, live.interface, live))
        elif r < 0.5 and mine:
            p, phase, t, interface, _ = self.rng.choice(mine)
            # An own state of a known phase this interface can be in must restore (fuzz/states.py's oracle).
            expect = interface_of(phase, interface) in (None, live.interface) if phase != "unknown" else None
            if self.call(live, "fmi3SetFMUState", lib.fmi3SetFMUState, c, C.c_void_p(p), expect=expect,
                         refused="refused-own-state") == OK:
                # Instantiated, initialization and Terminated are both interfaces' states; the others not.
                own = {"cs": {"stepping"}, "me": {"event", "continuous"}}
                if phase in own.get(interface, set()) - own[live.interface]:
                    self.finding("odd", f"fmi3SetFMUState restored a {interface} state ({phase}) into a "
                                        f"{live.interface} instance")
                live.phase, live.time = phase, t
        elif r < 0.55:
            foreign = [s[0] for k, v in self.states.items() if k != live.model.identifier for s in v]
            if foreign:
                self.call(live, "fmi3SetFMUState", lib.fmi3SetFMUState, c, C.c_void_p(self.rng.choice(foreign)))
        elif r < 0.65 and mine:
            self.ptr.value = mine.pop(self.rng.randrange(len(mine)))[0]
            self.call(live, "fmi3FreeFMUState", lib.fmi3FreeFMUState, c, C.byref(self.ptr))
        elif r < 0.85 and mine:
            p = C.c_void_p(self.rng.choice(mine)[0])
            if self.call(live, "fmi3SerializedFMUStateSize", lib.fmi3SerializedFMUStateSize, c, p,
                         C.byref(self.size)) == OK:
                n = self.size.value + (0 if self.rng.random() < 0.9 else self.rng.choice([-1, 1]))
                buffer = (C.c_uint8 * max(n, 1))()
                if self.call(live, "fmi3SerializeFMUState", lib.fmi3SerializeFMUState, c, p, buffer, n) == OK:
                    self.blobs[live.model.identifier] = (self.blobs[live.model.identifier] + [bytes(buffer)])[-8:]
        else:
            blob = corrupt(self.rng, self.rng.choice(self.blobs[live.model.identifier] or [b"SYNCFMU\0" + bytes(40)]))
            self.ptr.value = None
            if self.call(live, "fmi3DeserializeFMUState", lib.fmi3DeserializeFMUState, c, blob, len(blob),
                         C.byref(self.ptr)) == OK and self.ptr.value:
                mine.append((self.ptr.value, "unknown", live.time, "unknown", live))
        del mine[:-16]

    def misc(self, live):
        """The rest of the API: derivatives, the calls declared absent, the numbers of model exchange."""
        lib, c = live.lib, live.component
        name = self.rng.choice(["fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative", "fmi3GetOutputDerivatives",
                                "fmi3GetNumberOfContinuousStates", "fmi3GetNumberOfEventIndicators",
                                "fmi3GetNumberOfVariableDependencies", "fmi3GetVariableDependencies",
                                "fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode", "fmi3EnterStepMode",
                                "fmi3EvaluateDiscreteStates", "fmi3ActivateModelPartition", "fmi3SetDebugLogging",
                                "fmi3EnterEventMode", "fmi3Terminate", *ARRAYS])
        f, n = getattr(lib, name), self.fill_vr(self.vrs(live.model, "Real"))
        if name in ("fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative"):
            k = self.rng.randint(0, 3)
            for i in range(k):
                self.reals[i] = self.real_value()
            status = self.call(live, name, f, c, self.vr, n, self.vr, k, self.reals, k if self.rng.random() > 0.05
                               else k + 1, self.out_reals, n)
            if status == OK and not all(math.isfinite(self.out_reals[i]) for i in range(n)):
                self.finding("non-finite", f"{name} = {list(self.out_reals[:n])} with fmi3OK")
        elif name == "fmi3GetOutputDerivatives":
            # Orders around the declared 1..maxOutputDerivativeOrder (the controller's 6), now and then a
            # wrong count of values.
            for i in range(n):
                self.ints[i] = self.rng.randint(-1, 7)
            status = self.call(live, name, f, c, self.vr, n, self.ints, self.out_reals,
                               n if self.rng.random() > 0.05 else n + 1)
            if status == OK and not all(math.isfinite(self.out_reals[i]) for i in range(n)):
                self.finding("non-finite", f"{name} = {list(self.out_reals[:n])} with fmi3OK")
        elif name.startswith("fmi3GetNumberOf") and name != "fmi3GetNumberOfVariableDependencies":
            status = self.call(live, name, f, c, C.byref(self.size) if self.rng.random() > 0.05 else None)
            expected = 3 if name.endswith("ContinuousStates") and live.model.identifier == "UnifiedChaoticSystem" else 0
            if status == OK and self.size.value != expected:
                self.finding("odd", f"{name} = {self.size.value}, the description declares {expected}")
        elif name == "fmi3GetNumberOfVariableDependencies":
            self.call(live, name, f, c, self.vr[0], C.byref(self.size))
        elif name == "fmi3GetVariableDependencies":
            self.call(live, name, f, c, self.vr[0], self.out_ints, self.out_ints, self.out_ints, self.out_ints, n)
        elif name in ARRAYS:
            # Arrays of the right length for any of them (the FMUs have no clocks or binaries: none is read).
            arrays = [(C.c_uint64 * self.MAX_N)() for _ in range(ARRAYS[name])]
            args = [None, (C.c_void_p * self.MAX_N)(), n] if "Binary" in name else arrays
            self.call(live, name, f, c, self.vr, n, *args)
        elif name == "fmi3ActivateModelPartition":
            self.call(live, name, f, c, 0, live.time)
        elif name == "fmi3SetDebugLogging":
            names = [b"logAll", b"logStatusError", b"logInfo", b"bogus"]
            chosen = self.rng.sample(names, self.rng.randint(0, 3))
            array = (C.c_char_p * max(1, len(chosen)))(*chosen)
            self.call(live, name, f, c, self.rng.random() < 0.5, len(chosen), self.null_or(array, len(chosen)))
        else:
            self.plain(live, name)

    def run(self, calls: int):
        actions = [(0.2, self.lifecycle), (0.13, lambda l: self.get(l, "Real")),
                   (0.04, lambda l: self.get(l, "Integer")), (0.04, lambda l: self.get(l, "Boolean")),
                   (0.11, lambda l: self.set(l, "Real")), (0.04, lambda l: self.set(l, "Integer")),
                   (0.03, lambda l: self.set(l, "Boolean")), (0.03, self.other_type),
                   (0.09, lambda l: self.do_step(l, honest=False)), (0.1, lambda l: self.continuous(l, honest=False)),
                   (0.03, self.update_discrete_states), (0.02, lambda l: self.enter_initialization(l, False)),
                   (0.07, self.fmu_state), (0.05, self.misc), (0.01, lambda l: self.plain(l, "fmi3Reset")),
                   (0.004, self.free)]
        weights, functions = [w for w, _ in actions], [f for _, f in actions]
        while self.calls < calls:
            if len(self.live) < 2 or self.rng.random() < 0.002:
                self.instantiate()
                continue
            live = self.rng.choice(self.live)
            if live.phase == "fatal":
                self.free(live)
                continue
            self.rng.choices(functions, weights)[0](live)
        for live in list(self.live):
            self.free(live)


def campaign(models: list[Model], seed: int, random_crafts: int = 400) -> dict:
    """fmi_fuzz.py's corrupted-state campaign through fmi3DeserializeFMUState and fmi3SetFMUState on a
    co-simulation instance: each blob refused, or restoring a state blob_error finds sound (a sound StepFailed
    state, which FMI 3.0's co-simulation never enters, is refused by fmi3SetFMUState), and then driven."""
    fz = Fuzzer3(models, seed, None)
    tally = {"blobs": 0, "refused": 0, "accepted": 0, "accepted_invalid": 0, "refused_valid": 0}
    for model in models:
        lib = fz.libs[model.identifier]
        c = lib.fmi3InstantiateCoSimulation(b"campaign", model.guid.encode(), None, 0, 0, 0, 0, None, 0, 0, fz.log,
                                            None)
        live = Live(model, lib, c, 0, "cs")
        valid = []
        for steps in (None, 3):
            if steps is not None:
                fz.call(live, "fmi3EnterInitializationMode", lib.fmi3EnterInitializationMode, c, 0, 0.0, 0.0, 1, 30.0)
                fz.call(live, "fmi3ExitInitializationMode", lib.fmi3ExitInitializationMode, c)
                for k in range(steps):
                    fz.call(live, "fmi3DoStep", lib.fmi3DoStep, c, k * 1e-3, 1e-3, 0, *[C.byref(f) for f in fz.flags[:3]],
                            C.byref(fz.last))
            state = C.c_void_p()
            fz.call(live, "fmi3GetFMUState", lib.fmi3GetFMUState, c, C.byref(state))
            fz.call(live, "fmi3SerializedFMUStateSize", lib.fmi3SerializedFMUStateSize, c, state, C.byref(fz.size))
            buffer = (C.c_uint8 * fz.size.value)()
            fz.call(live, "fmi3SerializeFMUState", lib.fmi3SerializeFMUState, c, state, buffer, fz.size.value)
            fz.call(live, "fmi3FreeFMUState", lib.fmi3FreeFMUState, c, C.byref(state))
            valid.append(bytes(buffer))
        rng = random.Random(seed)
        for blob in [b for one in valid for b in variants(rng, model, one, random_crafts)]:
            tally["blobs"] += 1
            restored = C.c_void_p()
            status = fz.call(live, "fmi3DeserializeFMUState", lib.fmi3DeserializeFMUState, c, blob, len(blob),
                             C.byref(restored))
            sound = len(blob) == len(valid[0]) and blob[:8] == valid[0][:8] and zlib.crc32(blob[:-4]) == \
                struct.unpack("<I", blob[-4:])[0]
            why = blob_error(model, blob) if sound else "malformed"
            if status == OK and fz.call(live, "fmi3SetFMUState", lib.fmi3SetFMUState, c, restored) != OK:
                fz.call(live, "fmi3FreeFMUState", lib.fmi3FreeFMUState, c, C.byref(restored))
                status = ERROR
            if status != OK:
                tally["refused"] += 1
                tally["refused_valid"] += why is None
                continue
            tally["accepted"] += 1
            if why is not None:
                tally["accepted_invalid"] += 1
                fz.finding("accepted-invalid", f"{model.identifier} accepted a blob with {why}")
            for kind in ("Real", "Integer", "Boolean"):
                fz.get(live, kind)
            fz.call(live, "fmi3FreeFMUState", lib.fmi3FreeFMUState, c, C.byref(restored))
        lib.fmi3FreeInstance(c)
    report = fz.report()
    report.update(tally)
    return report


def child_main(args):
    models = [load_model(Path(args.fmus) / m) for m in MODELS]
    counter = None
    if args.counter:
        with open(args.counter, "r+b") as f:
            counter = mmap.mmap(f.fileno(), 16)
    if args.campaign:
        report = campaign(models, args.seed)
    else:
        fuzzer = Fuzzer3(models, args.seed, counter)
        fuzzer.run(args.calls)
        report = fuzzer.report()
    report["statuses"] = dict(zip(STATUS, fuzzer.statuses)) if not args.campaign else report["statuses"]
    sys.stdout.write(json.dumps(report) + "\n")
    sys.stdout.flush()


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--fmus", required=True)
    p.add_argument("--calls", type=float, default=1e5)
    p.add_argument("--batch", type=int, default=50_000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--time-limit", type=float, default=5.0, help="seconds one call may take before it is a hang")
    p.add_argument("--json", help="also write the report here")
    p.add_argument("--campaign", action="store_true", help="the corrupted-state campaign instead of random calls")
    p.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--counter", help=argparse.SUPPRESS)
    # What fmi_fuzz.run_batch passes every child: FMI 3.0's runs both interfaces always.
    p.add_argument("--interfaces", default="cs,me", help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.child:
        child_main(argparse.Namespace(fmus=args.fmus, seed=args.seed, calls=int(args.calls), counter=args.counter,
                                      campaign=args.campaign))
        return
    with tempfile.TemporaryDirectory() as tmp:
        fmus = extract(Path(args.fmus), Path(tmp))
        if args.campaign:
            report = two.run_batch(fmus, args.seed, 0, args.time_limit, ("--campaign",), script=__file__)
        else:
            report = two.fuzz(fmus, int(args.calls), args.batch, args.seed, args.time_limit, script=__file__,
                              progress=lambda t: print(f"\r{t['calls']:,} calls, {t['batches']} batches, findings "
                                                       f"{t['findings']}", end="", file=sys.stderr))
    print(file=sys.stderr)
    print(json.dumps(report, indent=1))
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1))
    sys.exit(1 if report["findings"] else 0)


if __name__ == "__main__":
    main()
