"""Independent references: the paper's equations integrated by scipy, never by the code under test."""

import numpy as np
from scipy.integrate import solve_ivp

MASTER_IC = (15.0, 20.0, 10.0)


def unified(alpha: float, s, u=(0.0, 0.0, 0.0)):
    """The unified chaotic system, paper eq. (1), with control u added (eq. 3)."""
    x, y, z = s
    return np.array([
        (25 * alpha + 10) * (y - x) + u[0],
        (28 - 35 * alpha) * x + (29 * alpha - 1) * y - x * z + u[1],
        x * y - (alpha + 8) / 3 * z + u[2],
    ])


def free_run(alpha: float, times, x0=MASTER_IC) -> np.ndarray:
    """States at `times` of the uncontrolled system. DOP853 at rtol = atol = 1e-12: the free plant is not
    stiff, and at this setting it agrees with DOP853 at 1e-13 to about 1e-8 over 2 s for Chen (alpha = 1),
    two orders below the 1e-6 the tests allow."""
    times = np.asarray(times)
    sol = solve_ivp(lambda t, s: unified(alpha, s), (0.0, times[-1]), x0, method="DOP853",
                    rtol=1e-12, atol=1e-12, t_eval=times)
    assert sol.success, sol.message
    return sol.y.T


# --- The switching laws, written from SwitchingLaw's documentation (not from its Rust code) ---------------

TOL = 1e-9  # an instant counts as reached within this relative tolerance


def _floor(x):
    return np.floor(x + TOL * np.maximum(np.abs(x), 1.0))


def splitmix64_uniform(seed: int, k: int) -> float:
    """Draw k of SplitMix64 seeded with `seed`, as a number in [0, 1) from its top 53 bits."""
    mask = (1 << 64) - 1
    z = (seed + (k + 1) * 0x9E3779B97F4A7C15) & mask
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
    z ^= z >> 31
    return (z >> 11) / 2.0 ** 53


def _square(t, period, delay, duty, low, high):
    reached = t >= delay - TOL * max(abs(delay), 1.0)
    cycles = (t - delay) / period
    phase = cycles - _floor(cycles)
    return np.where(reached & (phase < duty - TOL), high, low)


def law_values(p: dict, times) -> tuple[np.ndarray, np.ndarray]:
    """(alpha, enable) of SwitchingLaw with parameters `p` (its start values where absent) at `times`."""
    d = dict(law=1, alpha0=0.0, step_count=2, step_time1=10.0, step_level1=0.8, step_time2=20.0, step_level2=1.0,
             step_time3=30.0, step_level3=0.0, sine_omega=1.0, amplitude=0.5, bias=0.5, chirp_f0=0.1, chirp_f1=1.0,
             chirp_duration=30.0, seed=1, random_low=0.0, random_high=1.0, square_period=20.0, square_delay=5.0,
             square_duty=0.5, square_low=0.0, square_high=1.0, sample_period=0.0, enable_law=0,
             enable_constant=True, enable_period=10.0, enable_delay=5.0, enable_duty=0.5)
    d.update(p)
    t = np.asarray(times, dtype=float)
    ts = d["sample_period"]
    index = _floor(t / ts) if ts > 0 else None
    held = index * ts if ts > 0 else t
    law = d["law"]
    if law == 0:
        alpha = np.full_like(t, d["alpha0"])
    elif law == 1:
        alpha = np.full_like(t, d["alpha0"])
        for i in range(1, d["step_count"] + 1):
            at = d[f"step_time{i}"]
            alpha = np.where(held >= at - TOL * max(abs(at), 1.0), d[f"step_level{i}"], alpha)
    elif law == 2:
        alpha = d["bias"] + d["amplitude"] * np.sin(d["sine_omega"] * held)
    elif law == 3:
        f0, f1, T = d["chirp_f0"], d["chirp_f1"], d["chirp_duration"]
        tau = np.minimum(held, T)
        cycles = f0 * tau + (f1 - f0) * tau ** 2 / (2 * T) + f1 * np.maximum(held - T, 0.0)
        alpha = d["bias"] + d["amplitude"] * np.sin(2 * np.pi * cycles)
    elif law == 4:
        u = np.array([splitmix64_uniform(d["seed"], int(k)) for k in index])
        alpha = d["random_low"] + (d["random_high"] - d["random_low"]) * u
    else:
        alpha = _square(held, d["square_period"], d["square_delay"], d["square_duty"], d["square_low"], d["square_high"])
    if d["enable_law"] == 1:
        enable = _square(t, d["enable_period"], d["enable_delay"], d["enable_duty"], 0.0, 1.0) == 1.0
    else:
        enable = np.full(t.shape, bool(d["enable_constant"]))
    return np.clip(alpha, 0.0, 1.0), enable


# --- The closed loop with u held over each communication step ----------------------------------------------

from numba import njit  # noqa: E402


@njit(cache=True)
def _rates(alpha, m, e, u):
    """Master rates (paper eq. 2) and error rates: slave (eq. 3) minus master, expanded so that no two large
    numbers are subtracted (the nonlinear terms of s = m + e give x_m e3 + z_m e1 + e1 e3 and so on)."""
    a = 25.0 * alpha + 10.0
    c = 28.0 - 35.0 * alpha
    d = 29.0 * alpha - 1.0
    b = (alpha + 8.0) / 3.0
    x, y, z = m[0], m[1], m[2]
    dm = np.array([a * (y - x), c * x + d * y - x * z, x * y - b * z])
    de = np.array([
        a * (e[1] - e[0]) + u[0],
        c * e[0] + d * e[1] - (z * e[0] + x * e[2] + e[0] * e[2]) + u[1],
        y * e[0] + x * e[1] + e[0] * e[1] - b * e[2] + u[2],
    ])
    return dm, de


@njit(cache=True)
def _control(k, m, e):
    """The paper's law (eq. 10 with 13), with s = m + e."""
    xs = m[0] + e[0]
    lin = k[0] * e[0] + k[1] * e[1] + k[2] * e[2]
    return np.array([lin, m[2] * e[0] + xs * e[2] + lin, -m[1] * e[0] - xs * e[1] + lin])


@njit(cache=True)
def zoh_loop(alpha, enable, k, m0, s0, h, substep):
    """States at communication points t_i = i h of master and error, u computed at t_i and held over the
    step; each step integrated by classic RK4 in ceil(h / substep) equal substeps."""
    n = alpha.shape[0]
    ms = np.zeros((n, 3))
    es = np.zeros((n, 3))
    us = np.zeros((n, 3))
    m = m0.copy()
    e = s0 - m0
    sub = int(np.ceil(h / substep - 1e-9))
    dt = h / sub
    for i in range(n):
        ms[i] = m
        es[i] = e
        u = _control(k, m, e) if enable[i] else np.zeros(3)
        us[i] = u
        if i == n - 1:
            break
        for _ in range(sub):
            k1m, k1e = _rates(alpha[i], m, e, u)
            k2m, k2e = _rates(alpha[i], m + dt / 2 * k1m, e + dt / 2 * k1e, u)
            k3m, k3e = _rates(alpha[i], m + dt / 2 * k2m, e + dt / 2 * k2e, u)
            k4m, k4e = _rates(alpha[i], m + dt * k3m, e + dt * k3e, u)
            m = m + dt / 6 * (k1m + 2 * k2m + 2 * k3m + k4m)
            e = e + dt / 6 * (k1e + 2 * k2e + 2 * k3e + k4e)
        if not np.isfinite(e).all() or np.abs(e).max() > 1e8:
            ms[i + 1:] = np.nan
            es[i + 1:] = np.nan
            break
    return ms, es, us


REFERENCE_SUBSTEP = 1e-4


def closed_loop(scenario: dict, k, h: float, duration: float | None = None):
    """The reference of a co-simulated scenario: (times, alpha, enable, master, error, u)."""
    duration = duration or scenario["duration"]
    n = int(round(duration / h))
    times = np.arange(n + 1) * h
    alpha, enable = law_values(scenario["law"], times)
    m, e, u = zoh_loop(alpha, enable, np.array(k, float), np.array(scenario["master_ic"], float),
                       np.array(scenario["slave_ic"], float), h, REFERENCE_SUBSTEP)
    return times, alpha, enable, m, e, u
