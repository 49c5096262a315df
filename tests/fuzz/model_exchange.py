"""The model exchange half of the fuzzer (issue 23): the life cycle an integrator drives (initialization,
event iterations, explicit Euler steps between time events), and every model exchange call with hostile
arguments: times (NaN, infinite, before the start, past the stop, backwards, 1e300), states (the hostile
reals, wrong lengths, NULL), vectors of every length, NULL out-arguments. Oracles beyond the common ones:
no fmi2OK with a non-finite state, derivative, event indicator or nominal, an fmi2EventInfo of booleans
with a next event time after the current time, fmi2CompletedIntegratorStep's booleans."""

from __future__ import annotations

import ctypes as C
import math

from .fmus import OK, EventInfo, value_error


class ModelExchange:
    def me_actions(self):
        actions = [(0.20, self.lifecycle_me), (0.08, lambda l: self.get(l, "Real")),
                   (0.02, lambda l: self.get(l, "Integer")), (0.02, lambda l: self.get(l, "Boolean")),
                   (0.07, lambda l: self.set(l, "Real")), (0.03, lambda l: self.set(l, "Integer")),
                   (0.03, lambda l: self.set(l, "Boolean")), (0.06, self.set_time), (0.06, self.set_states),
                   (0.08, self.get_vector), (0.03, self.completed_step), (0.04, self.enter_event_mode),
                   (0.05, self.new_discrete_states), (0.03, self.enter_continuous_time_mode),
                   (0.02, self.setup), (0.02, self.debug_logging), (0.07, self.fmu_state),
                   (0.03, self.directional_derivative), (0.02, self.other_interface), (0.02, self.misc_me),
                   (0.01, self.reset), (0.004, self.free)]
        return [f for _, f in actions], [w for w, _ in actions]

    # -- the life cycle of an integrator ------------------------------------------------------------

    def lifecycle_me(self, live):
        # (A short stop time too: integrators go past it, and states are taken there.)
        if self.initialization_step(live, self.rng.choice([10.0, 1.0, 0.5]), "event"):
            return
        if live.phase == "event":
            info = self.new_discrete_states(live)
            if info is not None and not info.newDiscreteStatesNeeded:
                self.enter_continuous_time_mode(live)
        elif live.phase == "continuous":
            self.integrate(live)
        else:
            self.reset(live)

    def integrate(self, live):
        """One explicit Euler step as an importer makes it, ending at the next time event if that comes
        first, and the event iteration there."""
        nx = len(live.model.states)
        status, x = self.vector(live, "fmi2GetContinuousStates", nx)
        if status != OK:
            return
        status, dx = self.vector(live, "fmi2GetDerivatives", nx)
        if status != OK:
            return
        t0, dt, next_event = live.time, self.rng.choice([1e-3, 1e-2, 0.1, 0.5]), live.next_event
        t1 = t0 + dt if next_event is None or next_event <= t0 else min(t0 + dt, next_event)
        if self.call(live, "fmi2SetTime", live.lib.fmi2SetTime, live.component, t1) == OK:
            live.time = t1
        self.set_states(live, [xi + (t1 - t0) * di for xi, di in zip(x, dx)])
        self.completed_step(live)
        if next_event is not None and live.time >= next_event:
            self.enter_event_mode(live)

    # -- model exchange's calls ---------------------------------------------------------------------

    def time_value(self, live) -> float:
        return self.rng.choice([live.time + 1e-3, live.time + 0.1, live.time - 1e-3, live.time, live.time * 2 + 1,
                                math.nan, math.inf, -math.inf, -1.0, 1e300, 1e15, 2.0 ** 35, 31.0, 1e-300,
                                live.next_event or 0.0, self.rng.uniform(0, 40)])

    def set_time(self, live, t: float | None = None):
        t = self.time_value(live) if t is None else t
        if self.call(live, "fmi2SetTime", live.lib.fmi2SetTime, live.component, t) == OK:
            live.time = t

    def set_states(self, live, x: list[float] | None = None):
        model = live.model
        nx = len(model.states)
        if x is None:
            r = self.rng.random()
            n = nx if r < 0.9 else self.rng.choice([0, 1, nx + 1, 7])
            x = [self.real_value(model.states[i] if i < nx else None) for i in range(n)]
        n = len(x)
        array = (C.c_double * max(n, 1))(*x)
        null = self.rng.random() < 0.03
        valid = n == nx and not (null and n) and all(value_error(v, xi) is None for v, xi in zip(model.states, x))
        # Between events the states are the importer's: valid ones of the right number must be taken.
        expect = valid if live.phase == "continuous" else None
        self.call(live, "fmi2SetContinuousStates", live.lib.fmi2SetContinuousStates, live.component,
                  None if null else array, n, expect=expect)

    def vector(self, live, name: str, n: int) -> tuple[int, list[float]]:
        """One of fmi2Get{ContinuousStates,Derivatives,EventIndicators,NominalsOfContinuousStates}, its
        values checked when it answers fmi2OK."""
        array = (C.c_double * max(n, 1))(*([math.nan] * max(n, 1)))
        status = self.call(live, name, getattr(live.lib, name), live.component, self.null_or(array, n), n)
        values = list(array[:n])
        if status == OK:
            model = live.model
            for i, x in enumerate(values):
                why = None
                if name == "fmi2GetContinuousStates" and i < len(model.states):
                    why = value_error(model.states[i], x)
                elif not math.isfinite(x):
                    why = "not finite"
                elif name == "fmi2GetNominalsOfContinuousStates" and not x > 0:
                    why = "not positive"
                if why:
                    self.finding("non-finite", f"{name}[{i}] = {x!r} with fmi2OK: {why}")
        return status, values

    def get_vector(self, live):
        model = live.model
        name = self.rng.choice(["fmi2GetContinuousStates", "fmi2GetDerivatives", "fmi2GetEventIndicators",
                                "fmi2GetNominalsOfContinuousStates"])
        right = model.event_indicators if name == "fmi2GetEventIndicators" else len(model.states)
        n = right if self.rng.random() < 0.85 else self.rng.choice([0, 1, right + 1, 40])
        self.vector(live, name, n)

    def completed_step(self, live):
        enter, terminate = C.c_int(-1), C.c_int(-1)
        args = [C.byref(enter) if self.rng.random() > 0.03 else None,
                C.byref(terminate) if self.rng.random() > 0.03 else None]
        status = self.call(live, "fmi2CompletedIntegratorStep", live.lib.fmi2CompletedIntegratorStep,
                           live.component, self.rng.random() < 0.5, *args)
        if status == OK and (enter.value not in (0, 1) or terminate.value not in (0, 1)):
            self.finding("non-finite", f"fmi2CompletedIntegratorStep gave ({enter.value}, {terminate.value})")

    def enter_event_mode(self, live):
        if self.call(live, "fmi2EnterEventMode", live.lib.fmi2EnterEventMode, live.component) == OK:
            live.phase = "event"

    def new_discrete_states(self, live) -> EventInfo | None:
        info = EventInfo(-1, -1, -1, -1, -1, math.nan)
        target = C.byref(info) if self.rng.random() > 0.03 else None
        status = self.call(live, "fmi2NewDiscreteStates", live.lib.fmi2NewDiscreteStates, live.component, target)
        if status != OK:
            return None
        flags = [info.newDiscreteStatesNeeded, info.terminateSimulation, info.nominalsOfContinuousStatesChanged,
                 info.valuesOfContinuousStatesChanged, info.nextEventTimeDefined]
        if any(b not in (0, 1) for b in flags):
            self.finding("non-finite", f"fmi2NewDiscreteStates: fmi2EventInfo flags {flags}")
        live.next_event = None
        if info.nextEventTimeDefined == 1:
            t = info.nextEventTime
            if not (math.isfinite(t) and t > live.time):
                self.finding("event-in-past", f"fmi2NewDiscreteStates at t = {live.time!r} ({live.model.identifier}) "
                                              f"announced nextEventTime = {t!r}")
            live.next_event = t
        return info

    def enter_continuous_time_mode(self, live):
        if self.call(live, "fmi2EnterContinuousTimeMode", live.lib.fmi2EnterContinuousTimeMode,
                     live.component) == OK:
            live.phase = "continuous"

    def misc_me(self, live):
        lib, c = live.lib, live.component
        name = self.rng.choice(["strings", "fmi2Terminate", "fmi2EnterInitializationMode",
                                "fmi2ExitInitializationMode"])
        if name == "strings":
            self.strings(live)
            return
        status = self.call(live, name, getattr(lib, name), c)
        if status == OK:
            live.phase = {"fmi2Terminate": "terminated", "fmi2EnterInitializationMode": "init",
                          "fmi2ExitInitializationMode": "event"}[name]

    def other_interface(self, live):
        """A call of the other interface: an instance has only its own (the tables refuse the rest). The
        arguments are plausible ones: the refusal must come from the state table, not from them."""
        lib, c = live.lib, live.component
        t, b, n = C.c_double(), C.c_int(), self.fill_vr([0])
        if live.interface == "cs":
            calls = {"fmi2SetTime": (live.time,), "fmi2SetContinuousStates": (self.reals, 0),
                     "fmi2GetContinuousStates": (self.out_reals, 0), "fmi2GetDerivatives": (self.out_reals, 0),
                     "fmi2GetEventIndicators": (self.out_reals, 0),
                     "fmi2GetNominalsOfContinuousStates": (self.out_reals, 0),
                     "fmi2CompletedIntegratorStep": (0, C.byref(b), C.byref(C.c_int())),
                     "fmi2EnterEventMode": (), "fmi2NewDiscreteStates": (C.byref(EventInfo()),),
                     "fmi2EnterContinuousTimeMode": ()}
        else:
            order = (C.c_int * 1)(1)
            calls = {"fmi2DoStep": (live.time, 1e-3, 0), "fmi2CancelStep": (),
                     "fmi2SetRealInputDerivatives": (self.vr, n, order, self.reals),
                     "fmi2GetRealOutputDerivatives": (self.vr, n, order, self.out_reals),
                     "fmi2GetStatus": (0, C.byref(b)), "fmi2GetRealStatus": (2, C.byref(t)),
                     "fmi2GetIntegerStatus": (0, C.byref(b)), "fmi2GetBooleanStatus": (3, C.byref(b)),
                     "fmi2GetStringStatus": (0, C.byref(C.c_char_p()))}
        name = self.rng.choice(sorted(calls))
        self.call(live, name, getattr(lib, name), c, *calls[name])

    def read_own_me(self, live):
        """After a restored state: its states and derivatives."""
        for name in ("fmi2GetContinuousStates", "fmi2GetDerivatives"):
            self.vector(live, name, len(live.model.states))
