"""A co-simulation master on fmpy: the switching law, a master and a slave plant, and the controller,
one Gauss-Seidel communication step after another (docs/fmu-contracts.md §4):

    read law, master and slave outputs at t -> set controller inputs (alpha included) -> read u -> set the
    slave's u (and, for a Taylor hold, u's derivatives: `hold_order`) and both plants' alpha -> doStep every
    FMU from t to t + h.

Scenarios are the TOML files of tests/scenarios/ (syncfmu.scenarios) or SSP archives (syncfmu.ssp); the
result is a numpy structured array with one row per communication point, the fields FIELDS (the u of row k
is the one held over [t_k, t_k + h]).

`run(..., interface="me")` is the continuous master instead (docs/model-exchange.md): the four FMUs as
model exchange, one ODE for the master's and the slave's states, the law and the controller evaluated
through the FMUs inside its right-hand side, integrated by scipy's solve_ivp (DOP853, tight tolerances)
from one time event of the law to the next; u is never held. Rows are then output points every
`comm_step`, with the values right after any event at that instant.

Either master runs FMI 2.0 or FMI 3.0 FMUs (`load_fmus(..., fmi=3)`), each instance in the words of the
version its description declares (syncfmu.calls), the same loop on the same numbers: a run through FMI 3.0
equals the FMI 2.0 run bit for bit (docs/fmi3.md). FMI 3.0 has no input derivatives, so a Taylor hold
(`hold_order` above 0) needs the FMI 2.0 FMUs."""

from collections.abc import Sequence
from ctypes import c_double, c_int, c_uint
from typing import Any

import numpy as np
from fmpy.fmi1 import FMICallException
from scipy.integrate import solve_ivp

from .calls import Port, States, stepper, time_setter
from .fmus import Extracted, Instance
from .scenarios import Scenario, load_gains, load_scenario
from .step_policy import StepRule

# The columns of a result, one row per communication point: time (s), the law's alpha and enable (1.0 or
# 0.0), the master's and the slave's states, the controller's u, the error e = slave - master and ||e||.
FIELDS = ["time", "alpha", "enable", "xm", "ym", "zm", "xs", "ys", "zs", "u1", "u2", "u3", "e1", "e2", "e3", "e_norm"]
RESULT = np.dtype([(f, np.float64) for f in FIELDS])

Gains = str | Sequence[float] | None
FMUs = dict[str, Extracted] | None
# How u is passed over a step: an order p (0: held), or "omsimulator" (_Derivatives).
Hold = int | str
OMSIMULATOR_HOLD = "omsimulator"


class _Derivatives:
    """The controller's output derivatives of u to the slave's input derivatives, as the Rust master passes
    them (tools/src/cosim/hold.rs): orders 1..p in one call each way (hold_order = p), or OMSimulator's way
    (hold_order = "omsimulator": the controller's declared maxOutputDerivativeOrder-th derivative of each u
    alone, one get and one set per variable). Order 0: no call at all, u held."""

    def __init__(self, controller: Instance, slave: Instance, hold_order: Hold):
        declared = int(controller.unzipped.description.coSimulation.maxOutputDerivativeOrder or 0)
        if hold_order == OMSIMULATOR_HOLD:
            orders, alone = ([declared] if declared > 0 else []), True
        elif isinstance(hold_order, int) and not isinstance(hold_order, bool) and hold_order >= 0:
            orders, alone = list(range(1, hold_order + 1)), False
        else:
            raise ValueError(f"hold_order = {hold_order!r}: an order (0, 1, ...) or {OMSIMULATOR_HOLD!r}")
        if orders and orders[-1] > declared:
            raise ValueError(f"hold order {orders[-1]}: the controller declares maxOutputDerivativeOrder = "
                             f"{declared}")
        if orders and 3 in (controller.fmi, slave.fmi):
            raise ValueError(f"hold order {orders[-1]}: the plant takes no input derivatives (FMI 3.0 has none): "
                             "a Taylor hold needs the FMI 2.0 FMUs")
        pairs = [(controller.vr[u], slave.vr[u], j) for j in orders for u in ("u1", "u2", "u3")]
        calls = [pairs[i:i + 1] for i in range(len(pairs))] if alone else [pairs] if pairs else []
        self.controller, self.slave = controller.fmu, slave.fmu
        self.ports = [((c_uint * len(c))(*[a for a, _, _ in c]), (c_uint * len(c))(*[b for _, b, _ in c]),
                       (c_int * len(c))(*[j for _, _, j in c]), (c_double * len(c))(), len(c)) for c in calls]

    def passing(self) -> None:
        for source, target, order, values, n in self.ports:
            self.controller.fmi2GetRealOutputDerivatives(self.controller.component, source, n, order, values)
            self.slave.fmi2SetRealInputDerivatives(self.slave.component, target, n, order, values)


def _loop_ports(law: Instance, master: Instance, slave: Instance, controller: Instance) -> tuple[Port, ...]:
    """The variables the closed loop passes between the four FMUs, the same for both interfaces: the law's
    alpha and enable, the controller's inputs (both plants' states and alpha) and outputs, the slave's u and
    both plants' alpha."""
    return (Port(law, ["alpha"]), Port(law, ["enable"], boolean=True),
            Port(controller, ["xm", "ym", "zm", "xs", "ys", "zs", "alpha"]), Port(controller, ["enable"], boolean=True),
            Port(controller, ["u1", "u2", "u3", "e1", "e2", "e3", "e_norm"]), Port(slave, ["u1", "u2", "u3"]),
            Port(master, ["alpha"]), Port(slave, ["alpha"]))


def _start(fmus: FMUs, scenario: Scenario, k: Sequence[float], stop: float, interface: str
           ) -> tuple[Instance, Instance, Instance, Instance]:
    """The four instances, initialized with the scenario's values (both interfaces alike). `fmus` None: the
    scenario's own (an SSP archive's, syncfmu.ssp)."""
    if fmus is None:
        if "fmus" not in scenario:
            raise ValueError(f"scenario {scenario['file']}: no FMUs given, and it brings none "
                             "(only an SSP archive does)")
        fmus = scenario["fmus"]
    law = Instance(fmus["SwitchingLaw"], "law", interface=interface)
    master = Instance(fmus["UnifiedChaoticSystem"], "master", interface=interface)
    slave = Instance(fmus["UnifiedChaoticSystem"], "slave", interface=interface)
    controller = Instance(fmus["SyncController"], "controller", interface=interface)
    everyone = [law, master, slave, controller]
    for fmu in everyone:
        fmu.enter_initialization(stop)
    law.set(scenario["law"])
    master.set(dict(zip(["x0", "y0", "z0"], map(float, scenario["master_ic"]))) | scenario.get("master_parameters", {}))
    slave.set(dict(zip(["x0", "y0", "z0"], map(float, scenario["slave_ic"]))) | scenario.get("slave_parameters", {}))
    controller.set({"k1": float(k[0]), "k2": float(k[1]), "k3": float(k[2])})
    for fmu in everyone:
        fmu.fmu.exitInitializationMode()
    return law, master, slave, controller


def _gain(gains: Gains, scenario: Scenario) -> tuple[list[float], dict[str, Any] | None]:
    """K, and the gain file it came from (None for a K given as numbers)."""
    if gains is None:
        gains = scenario["gains"]
    if isinstance(gains, str):
        gain_file = load_gains(gains)
        return [float(x) for x in gain_file["k"]], gain_file
    k = [float(x) for x in gains]
    if len(k) != 3:
        raise ValueError(f"gains = {gains!r}: a gain file's name or path, or K as three numbers")
    return k, None


def run(fmus: FMUs, scenario: Scenario | str, gains: Gains = None, comm_step: float | None = None,
        duration: float | None = None, interface: str = "cs", step_policy: str | None = None,
        stop_above: float | None = None, stopped: dict[str, Any] | None = None, *, hold_order: Hold = 0,
        rtol: float = 1e-12, atol: float = 1e-12) -> np.ndarray:
    """Co-simulates a scenario; returns one row per communication point, a numpy structured array of dtype
    RESULT (the columns FIELDS; times in s).

    `fmus`: the extracted FMUs by model identifier (`load_fmus`: FMI 2.0's, or with `fmi=3` FMI 3.0's, each
    run in its own version's calls), or None for the scenario's own (an SSP archive's). `scenario`: a
    Scenario (`load_scenario`), or what `load_scenario` takes ("s1", a TOML or .ssp path). `gains`: a gain
    file's name ("paper", "default") or path, K as three numbers, or None for the scenario's own.
    `comm_step` (s) and `duration` (s) replace the scenario's. A run whose step fails (a diverging loop
    makes the slave's state overflow: fmi2Discard or fmi3Discard) ends there: the rows up to it are
    returned.

    `interface="me"`: the continuous master (run_continuous), `rtol` and `atol` its tolerances (unused by
    co-simulation). `step_policy` (syncfmu.step_policy): "fixed", "certified" or "adaptive"; default the
    scenario's, else fixed. `stop_above`: the run stops once e_norm passes it (or is NaN), where the Rust
    master's `--stop-above` stops it; then, and when a step fails, `stopped` (if given) gets why:
    {"diverged": (t, e_norm)} or {"failed": (instance name, t, the fmpy FMICallException)}.

    `hold_order` (co-simulation): 0, the default, holds u over each step; p > 0 passes u's time derivatives
    of orders 1..p at each point from the controller (fmi2GetRealOutputDerivatives) to the slave
    (fmi2SetRealInputDerivatives), which integrates u's Taylor polynomial over the step (docs/taylor-hold.md);
    "omsimulator" passes the controller's declared maxOutputDerivativeOrder-th derivative alone, as
    OMSimulator's --inputExtrapolation does. Either needs the FMI 2.0 FMUs (FMI 3.0 has no input derivatives).

    Raises ScenarioError or GainError naming the file and the field, ValueError for a bad step policy."""
    if isinstance(scenario, str):
        scenario = load_scenario(scenario)
    if interface == "me":
        return run_continuous(fmus, scenario, gains, comm_step, duration, rtol=rtol, atol=atol)
    if interface != "cs":
        raise ValueError(f"interface = {interface!r}: cs (co-simulation) or me (model exchange)")
    h = comm_step or scenario["comm_step"]
    duration = duration or scenario["duration"]
    k, gain_file = _gain(gains, scenario)
    rule = StepRule(step_policy or scenario.get("step_policy", "fixed"), h,
                    gain_file.get("sampled_certificate") if gain_file else None)
    fixed = rule.policy == "fixed"
    n = round(duration / h)
    stop = n * h if fixed else duration

    law, master, slave, controller = everyone = list(_start(fmus, scenario, k, stop, "cs"))

    (law_alpha, law_enable, controller_states, controller_enable, controller_out, slave_u, master_alpha,
     slave_alpha) = _loop_ports(law, master, slave, controller)
    master_out = Port(master, ["x", "y", "z"])
    slave_out = Port(slave, ["x", "y", "z"])
    derivatives = _Derivatives(controller, slave, hold_order)
    steps = [(f, stepper(f)) for f in everyone]

    rows: list[tuple[float, ...]] = []
    i, t = 0, 0.0
    while True:
        if fixed:
            t = i * h
        alpha = law_alpha.get()[0]
        enable = law_enable.get()[0]
        m = list(master_out.get())
        s = list(slave_out.get())
        controller_states.set(m + s + [alpha])
        controller_enable.set([enable])
        y = list(controller_out.get())
        rows.append((t, alpha, float(enable != 0), *m, *s, *y))
        if (fixed and i == n) or (not fixed and t >= stop * (1.0 - 1e-12)):
            break
        # Variable steps accumulate t += h_k; the last one ends at the duration.
        step = h if fixed else min(rule.step(y[3:6], y[6]), stop - t)
        if stop_above is not None and (y[6] != y[6] or y[6] > stop_above):
            if stopped is not None:
                stopped["diverged"] = (t, y[6])
            break
        # The slave's u over [t, t + step): held at its value at t (zero-order hold), or its Taylor polynomial.
        slave_u.set(y[:3])
        derivatives.passing()
        master_alpha.set([alpha])
        slave_alpha.set([alpha])
        try:
            for fmu, do_step in steps:  # noqa: B007 (the instance whose step failed is named below)
                do_step(t, step)
        except FMICallException as e:
            if stopped is not None:
                stopped["failed"] = (fmu.fmu.instanceName, t, e)
            break
        t += step
        i += 1
    for fmu in everyone:
        fmu.fmu.freeInstance()
    return np.array(rows, dtype=RESULT)


# --- The continuous master: model exchange ---------------------------------------------------------------

def run_continuous(fmus: FMUs, scenario: Scenario, gains: Gains = None, output_step: float | None = None,
                   duration: float | None = None, rtol: float = 1e-12, atol: float = 1e-12) -> np.ndarray:
    """The closed loop with u continuous, through the FMUs as model exchange; returns a row (dtype RESULT)
    every `output_step` seconds (default: the scenario's comm_step) up to `duration` (s), the values right
    after any event at that instant. `rtol`, `atol`: solve_ivp's tolerances. The state vector is
    [xm, ym, zm, xs, ys, zs]; its right-hand side sets time and states, reads alpha from the law, sets the
    controller's inputs, reads u, sets the slave's u and reads both plants' derivatives. At each time event
    of the law (steps, edges, samples: fmi2EventInfo.nextEventTime) the integration stops, every FMU goes
    through event mode (alpha and enable take their new values there) and a new integration starts."""
    h = output_step or scenario["comm_step"]
    duration = duration or scenario["duration"]
    k, _ = _gain(gains, scenario)
    n = round(duration / h)
    grid = np.arange(n + 1) * h
    law, master, slave, controller = everyone = list(_start(fmus, scenario, k, n * h, "me"))

    (law_alpha, law_enable, controller_states, controller_enable, controller_out, slave_u, master_alpha,
     slave_alpha) = _loop_ports(law, master, slave, controller)
    states = {p: States(p, 3) for p in (master, slave)}
    clocks = [time_setter(f) for f in everyone]

    def event(t: float) -> float:
        """One event iteration of every FMU at t (they are in event mode); the law's next time event."""
        for f in everyone:
            f.fmu.setTime(t)
        next_time = np.inf
        for f in everyone:
            *_, defined, next_event = (f.fmu.updateDiscreteStates if f.fmi == 3 else f.fmu.newDiscreteStates)()
            if defined:
                next_time = min(next_time, next_event)
        controller_enable.set([law_enable.get()[0]])
        for f in everyone:
            f.fmu.enterContinuousTimeMode()
        return next_time

    def loop(t: float, y: np.ndarray) -> tuple[float, list[float], list[float]]:
        """The loop through the FMUs at (t, y): the controller's outputs and both plants' derivatives."""
        for set_time in clocks:
            set_time(t)
        alpha = law_alpha.get()[0]
        states[master].set_states(y[:3])
        states[slave].set_states(y[3:])
        master_alpha.set([alpha])
        slave_alpha.set([alpha])
        controller_states.set([*y, alpha])
        out = list(controller_out.get())
        slave_u.set(out[:3])
        return alpha, out, states[master].derivatives() + states[slave].derivatives()

    out = np.zeros(n + 1, dtype=RESULT)
    rows = out.view(np.float64).reshape(n + 1, len(FIELDS))

    def record(indices: Sequence[int] | np.ndarray, times: Sequence[float] | np.ndarray,
               states: Sequence[np.ndarray] | np.ndarray) -> None:
        for i, t, y in zip(indices, times, states):
            alpha, y_c, _ = loop(t, y)
            rows[i] = [t, alpha, float(law_enable.values[0] != 0), *y, *y_c]

    y = np.r_[scenario["master_ic"], scenario["slave_ic"]].astype(float)
    t, next_event = 0.0, event(0.0)
    tolerance = 1e-9 * max(duration, 1.0)
    while True:
        end = min(next_event, duration)
        inside = np.flatnonzero((grid >= t - tolerance) & (grid < end - tolerance))
        if end > t:
            # The output points of this stretch, and its end: the state the next event starts from. A point
            # within the tolerance below the stretch's start (an event time the law computes as 3 * 0.1,
            # 0.30000000000000004, and the grid's 0.3) is the state at the start, recorded at its own time.
            sol = solve_ivp(lambda t, y: loop(t, y)[2], (t, end), y, method="DOP853", rtol=rtol, atol=atol, max_step=h,
                            t_eval=np.r_[np.maximum(grid[inside], t), end])
            if not sol.success:
                raise RuntimeError(f"solve_ivp failed at t = {sol.t[-1]}: {sol.message}")
            record(inside, grid[inside], sol.y.T[:-1])
            y = sol.y[:, -1]
        t = end
        if next_event <= t + tolerance:  # an event at the last output point too: rows are right-continuous
            for f in everyone:
                f.fmu.enterEventMode()
            next_event = event(t)
        if t >= duration - tolerance:
            break
    record([n], [duration], [y])
    for f in everyone:
        f.fmu.terminate()
        f.fmu.freeInstance()
    return out

