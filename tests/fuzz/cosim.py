"""The co-simulation half of the fuzzer: the life cycle, fmi2DoStep with honest and hostile arguments, the
status queries and co-simulation's other calls."""

from __future__ import annotations

import ctypes as C
import math

from .fmus import DISCARD, OK


class CoSimulation:
    def cs_actions(self):
        actions = [(0.22, self.lifecycle_cs), (0.14, lambda l: self.get(l, "Real")),
                   (0.04, lambda l: self.get(l, "Integer")), (0.04, lambda l: self.get(l, "Boolean")),
                   (0.13, lambda l: self.set(l, "Real")), (0.05, lambda l: self.set(l, "Integer")),
                   (0.03, lambda l: self.set(l, "Boolean")), (0.12, lambda l: self.do_step(l, honest=False)),
                   (0.02, self.setup), (0.02, self.debug_logging), (0.07, self.fmu_state),
                   (0.03, self.status_query), (0.03, self.directional_derivative), (0.03, self.misc_cs),
                   (0.04, self.time_derivatives), (0.01, self.reset), (0.004, self.free)]
        return [f for _, f in actions], [w for w, _ in actions]

    def lifecycle_cs(self, live):
        """The call that takes the instance one phase further (so that random runs reach every state)."""
        if self.initialization_step(live, 10.0, "stepping"):
            return
        if live.phase == "stepping":
            self.do_step(live, honest=True)
        else:
            self.reset(live)

    def do_step(self, live, honest: bool):
        r = self.rng.random()
        h = self.rng.choice([1e-3, 1e-2, 0.1, 1e-3, 0.05]) if honest or r < 0.5 else self.rng.choice(
            [0.0, -1e-3, math.nan, math.inf, 1e300, 1e6, 1e4, 1e-12, 5e-324, 10.0 ** self.rng.uniform(-12, 3)])
        t = live.time if honest or self.rng.random() < 0.7 else self.rng.choice(
            [live.time + 1e-3, live.time - 1e-3, live.time * (1 + 1e-12), math.nan, -1.0, 1e15, live.time + h])
        status = self.call(live, "fmi2DoStep", live.lib.fmi2DoStep, live.component, t, h, self.rng.random() < 0.5)
        if status == OK:
            live.time = t + h
        elif status == DISCARD:
            live.phase = "failed"

    def status_query(self, live):
        kind = self.rng.choice([0, 1, 2, 3, 99])
        name = self.rng.choice(["fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
                                "fmi2GetStringStatus"])
        out = {"fmi2GetRealStatus": C.c_double(), "fmi2GetStatus": C.c_int(), "fmi2GetIntegerStatus": C.c_int(),
               "fmi2GetBooleanStatus": C.c_int(), "fmi2GetStringStatus": C.c_char_p()}[name]
        target = C.byref(out) if self.rng.random() > 0.03 else None
        status = self.call(live, name, getattr(live.lib, name), live.component, kind, target)
        if status == OK and name == "fmi2GetRealStatus" and not math.isfinite(out.value):
            self.finding("non-finite", f"fmi2GetRealStatus({kind}) = {out.value!r} with fmi2OK")

    def misc_cs(self, live):
        lib, c = live.lib, live.component
        name = self.rng.choice(["fmi2CancelStep", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives",
                                "strings", "fmi2Terminate", "fmi2EnterInitializationMode",
                                "fmi2ExitInitializationMode", "model exchange"])
        if name == "fmi2CancelStep":
            self.call(live, name, lib.fmi2CancelStep, c)
        elif name in ("fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives"):
            n = self.fill_vr([0])
            order = (C.c_int * 1)(1)
            self.call(live, name, getattr(lib, name), c, self.vr, n, order, self.reals)
        elif name == "strings":
            self.strings(live)
        elif name == "model exchange":
            self.other_interface(live)
        else:
            status = self.call(live, name, getattr(lib, name), c)
            if status == OK:
                live.phase = {"fmi2Terminate": "terminated", "fmi2EnterInitializationMode": "init",
                              "fmi2ExitInitializationMode": "stepping"}[name]

    def time_derivatives(self, live):
        """fmi2SetRealInputDerivatives and fmi2GetRealOutputDerivatives with random variables, orders and values
        (issue 19). fmi2OK for a pair the modelDescription.xml does not allow is a breach (odd): an order outside
        1..maxOutputDerivativeOrder (input derivatives: 1.. with canInterpolateInputs), a variable that is not a
        continuous Real input (set) or output (get), a non-finite value set; a value got with fmi2OK must be
        finite (non-finite)."""
        m = live.model
        setting = self.rng.random() < 0.5
        name = "fmi2SetRealInputDerivatives" if setting else "fmi2GetRealOutputDerivatives"
        n = self.rng.choice([0, 1, 1, 2, 3, 6, 18])
        pool = [v.vr for v in m.variables] + [len(m.variables), 2**32 - 1]
        vrs = [self.rng.choice(pool) for _ in range(n)]
        top = m.max_output_derivative_order if not setting else (6 if m.can_interpolate_inputs else 0)
        orders = (C.c_int * max(1, n))(*[self.rng.choice([-1, 0, 1, 1, 2, top, top + 1, 2**31 - 1])
                                         for _ in range(n)])
        self.fill_vr(vrs)
        values = [self.real_value() for _ in range(n)]
        for i, x in enumerate(values):
            self.reals[i] = x
        target = self.reals if setting else self.out_reals
        status = self.call(live, name, getattr(live.lib, name), live.component, self.null_or(self.vr, n), n,
                           self.null_or(orders, n), self.null_or(target, n))
        if status != OK:
            return
        causality = "input" if setting else "output"
        for i, vr in enumerate(vrs):
            v = m.by_vr.get(vr)
            allowed = (v is not None and v.type == "Real" and v.causality == causality and v.variability == "continuous"
                       and 1 <= orders[i] and (setting or orders[i] <= m.max_output_derivative_order)
                       and (not setting or m.can_interpolate_inputs))
            if not allowed:
                what = v.name if v else f"value reference {vr}"
                self.finding("odd", f"{name} returned fmi2OK for {what}, order {orders[i]}")
            elif setting and not math.isfinite(values[i]):
                self.finding("odd", f"{name} returned fmi2OK for {v.name}, order {orders[i]} = {values[i]!r}")
            elif not setting and not math.isfinite(self.out_reals[i]):
                self.finding("non-finite", f"{name} returned fmi2OK with {v.name}, order {orders[i]} = "
                                           f"{self.out_reals[i]!r}")

    def read_own_cs(self, live):
        """After a restored state: its time, and a step from it."""
        t = C.c_double()
        if self.call(live, "fmi2GetRealStatus", live.lib.fmi2GetRealStatus, live.component, 2, C.byref(t)) == OK:
            self.call(live, "fmi2DoStep", live.lib.fmi2DoStep, live.component, t.value, 1e-3, 0)
