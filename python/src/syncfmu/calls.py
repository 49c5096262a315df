"""The calls the masters of syncfmu.cosim repeat at every point, on preallocated ctypes arrays and in the
words of the FMI version the instance speaks (Instance.fmi): FMI 2.0's fmi2GetReal, fmi2GetBoolean (C ints),
fmi2DoStep, fmi2GetDerivatives, or FMI 3.0's fmi3GetFloat64, fmi3GetBoolean (C bools), fmi3DoStep,
fmi3GetContinuousStateDerivatives. The version is chosen once, when a port or a stepper is made, so the loop
makes the same calls on the same arrays either way, and both versions' runs are the same numbers (one binary
behind both APIs: docs/fmi3.md)."""

from collections.abc import Callable, Sequence
from ctypes import Array, byref, c_bool, c_double, c_int, c_uint
from functools import partial
from typing import Any

import numpy as np

from .fmus import Instance


class Port:
    """One repeated get or set of the variables `names` of `instance`: Reals (Float64) or, `boolean`, its
    Booleans, through preallocated value-reference and value arrays."""

    def __init__(self, instance: Instance, names: list[str], boolean: bool = False):
        fmu, n = instance.fmu, len(names)
        self.vr = (c_uint * n)(*[instance.vr[name] for name in names])
        ctype = (c_bool if instance.fmi == 3 else c_int) if boolean else c_double
        self.values: Array[Any] = (ctype * n)()
        self.n = n
        if instance.fmi == 3:
            get, put = (fmu.fmi3GetBoolean, fmu.fmi3SetBoolean) if boolean else (fmu.fmi3GetFloat64, fmu.fmi3SetFloat64)
            # FMI 3.0's gets and sets take the number of values too (one per scalar variable).
            self._get = partial(get, fmu.component, self.vr, n, self.values, n)
            self._set = partial(put, fmu.component, self.vr, n, self.values, n)
        else:
            get, put = (fmu.fmi2GetBoolean, fmu.fmi2SetBoolean) if boolean else (fmu.fmi2GetReal, fmu.fmi2SetReal)
            self._get = partial(get, fmu.component, self.vr, n, self.values)
            self._set = partial(put, fmu.component, self.vr, n, self.values)

    def get(self) -> Array[Any]:
        """The variables' values (the port's own array, overwritten by the next get)."""
        self._get()
        return self.values

    def set(self, values: Sequence[float] | np.ndarray) -> None:
        """Sets the variables to `values`."""
        for i, v in enumerate(values):
            self.values[i] = v
        self._set()


def stepper(instance: Instance) -> Callable[[float, float], None]:
    """The instance's co-simulation step from t by h: fmi2DoStep, or fmi3DoStep with no Event Mode (the
    FMUs declare none and the master asks for none), where a step that asks for event handling, to
    terminate, or returns early is refused as the Rust master refuses it (tools/src/cosim/slave.rs). A
    failed step raises fmpy's FMICallException."""
    fmu = instance.fmu
    if instance.fmi == 2:
        return lambda t, h: fmu.fmi2DoStep(fmu.component, t, h, 1)
    flags = [c_bool() for _ in range(3)]
    last = c_double()
    out = [byref(f) for f in flags] + [byref(last)]

    def do_step(t: float, h: float) -> None:
        fmu.fmi3DoStep(fmu.component, t, h, True, *out)
        if any(f.value for f in flags):
            event, terminate, early = (f.value for f in flags)
            raise RuntimeError(f"{fmu.instanceName}: fmi3DoStep from t = {t} by {h}: eventHandlingNeeded = "
                               f"{event}, terminateSimulation = {terminate}, earlyReturn = {early} "
                               f"(lastSuccessfulTime {last.value}), which this master does not handle")
    return do_step


def time_setter(instance: Instance) -> Callable[[float], None]:
    """The instance's fmi2SetTime or fmi3SetTime (model exchange)."""
    fmu = instance.fmu
    return partial(fmu.fmi3SetTime if instance.fmi == 3 else fmu.fmi2SetTime, fmu.component)


class States:
    """A model exchange instance's continuous states and their derivatives, n of them, through
    preallocated arrays: fmi2SetContinuousStates/fmi3SetContinuousStates, fmi2GetDerivatives/
    fmi3GetContinuousStateDerivatives."""

    def __init__(self, instance: Instance, n: int):
        fmu, self.n = instance.fmu, n
        self.x, self.dx = (c_double * n)(), (c_double * n)()
        three = instance.fmi == 3
        self._states = partial(fmu.fmi3SetContinuousStates if three else fmu.fmi2SetContinuousStates,
                               fmu.component, self.x, n)
        self._derivatives = partial(fmu.fmi3GetContinuousStateDerivatives if three else fmu.fmi2GetDerivatives,
                                    fmu.component, self.dx, n)

    def set_states(self, x: Sequence[float] | np.ndarray) -> None:
        for i in range(self.n):
            self.x[i] = x[i]
        self._states()

    def derivatives(self) -> list[float]:
        self._derivatives()
        return list(self.dx)
