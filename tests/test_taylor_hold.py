"""The Taylor hold's two halves against references computed from the equations (docs/math.md), not from the
code under test (docs/taylor-hold.md):

- the controller's jet, u^(j)(t_k) along the continuous closed loop with alpha held, against Cauchy's
  integral formula: the closed loop integrated by scipy in complex time around a circle about t_k, u's
  Taylor coefficients the discrete Fourier coefficients of u on that circle (spectrally accurate);
- the plant's step with u(t) = sum_j u^(j)(t_k) (t - t_k)^j / j!, both integrators, against solve_ivp given
  the same polynomial.

Both through the packaged FMUs and fmpy: the controller's fmi2GetRealOutputDerivatives, the plant's
fmi2SetRealInputDerivatives followed by fmi2DoStep. The hold in the masters, and the refusals of both calls,
are tests/test_hold_order.py's.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from syncfmu import Instance

GAINS = {
    "default": [-8.365151356222949, -40.003831855749276, -0.27669290175274625],
    "paper": [-28.3433, -543.0217, 1.095],
}
STATES = ["xm", "ym", "zm", "xs", "ys", "zs"]
U = ["u1", "u2", "u3"]


def max_order(controller) -> int:
    """The highest order the controller gives (its maxOutputDerivativeOrder: the number's one home)."""
    return controller.description.coSimulation.maxOutputDerivativeOrder


def fmu_derivatives(controller, k, alpha, m, s) -> np.ndarray:
    """u^(j), j = 1..max order (row j - 1), through fmi2GetRealOutputDerivatives of a fresh instance."""
    order = max_order(controller)
    c = Instance(controller, "jet")
    c.initialize({"k1": float(k[0]), "k2": float(k[1]), "k3": float(k[2])})
    c.set(dict(zip(STATES, [*map(float, m), *map(float, s)])) | {"alpha": float(alpha)})
    vrs = [c.vr[u] for j in range(order) for u in U]
    orders = [j + 1 for j in range(order) for _ in U]
    values = c.fmu.getRealOutputDerivatives(vrs, orders)
    c.close()
    return np.array(values).reshape(order, 3)


def fmu_step(plant, solver, tol, substep, alpha, x0, t, h, derivatives) -> list[float]:
    """One plant step from t to t + h with u(t_k) = derivatives[0] and its derivatives of orders 1.. set by
    fmi2SetRealInputDerivatives."""
    p = Instance(plant, "step")
    p.fmu.setupExperiment(startTime=t)
    p.fmu.enterInitializationMode()
    p.set({"solver": solver, "rel_tol": tol, "abs_tol": tol / 10, "fixed_step": substep,
           "x0": float(x0[0]), "y0": float(x0[1]), "z0": float(x0[2])})
    p.fmu.exitInitializationMode()
    p.set({"alpha": float(alpha)} | dict(zip(U, map(float, derivatives[0]))))
    if len(derivatives) > 1:
        vrs = [p.vr[u] for j in range(1, len(derivatives)) for u in U]
        orders = [j for j in range(1, len(derivatives)) for _ in U]
        p.fmu.setRealInputDerivatives(vrs, orders, [float(x) for d in derivatives[1:] for x in d])
    p.fmu.doStep(t, h)
    x = p.get("x", "y", "z")
    p.close()
    return x


def unified(alpha, s):
    """The unified chaotic system, docs/math.md: x' = (25a+10)(y-x), y' = (28-35a)x + (29a-1)y - xz,
    z' = xy - (a+8)/3 z (numpy arrays, real or complex)."""
    x, y, z = s
    return np.array(
        [(25 * alpha + 10) * (y - x), (28 - 35 * alpha) * x + (29 * alpha - 1) * y - x * z, x * y - (alpha + 8) / 3 * z]
    )


def law(k, m, s):
    """u = [0, z_m e1 + x_s e3, -y_m e1 - x_s e2] + B (k . e), B = [1, 1, 1], e = s - m (docs/math.md)."""
    e = s - m
    linear = k[0] * e[0] + k[1] * e[1] + k[2] * e[2]
    return np.array([linear, m[2] * e[0] + s[0] * e[2] + linear, -m[1] * e[0] - s[0] * e[1] + linear])


def closed_loop(k, alpha):
    """Master and error, w = (m, e): m' = f(m), e' = f(m + e) + u(m, m + e) - f(m). The error integrated as such
    (not the slave, whose state near the master's would leave e as a difference of two integrated numbers)."""

    def field(w):
        m, e = w[:3], w[3:]
        return np.concatenate([unified(alpha, m), unified(alpha, m + e) + law(k, m, m + e) - unified(alpha, m)])

    return field


def cauchy_derivatives(k, alpha, m, s, radius, order, points=128):
    """u^(j)(t_k), j = 0..order, from u on the circle |t - t_k| = radius: the closed loop integrated out along
    the real axis to t_k + radius, then around the circle (t = t_k + r e^{i theta}, dw/dtheta = F(w) i t'),
    u's Fourier coefficients there c_j r^j (trapezoidal rule, exact up to aliasing (r / R)^points)."""
    field = closed_loop(k, alpha)
    w0 = np.concatenate([m, s - m]).astype(complex)
    tight = dict(method="DOP853", rtol=1e-13, atol=1e-13 * np.abs(w0).min())
    out = solve_ivp(lambda t, w: field(w), (0, radius), w0, **tight)
    assert out.success, out.message
    theta = 2 * np.pi * np.arange(points) / points
    around = solve_ivp(
        lambda th, w: field(w) * 1j * radius * np.exp(1j * th),
        (0, 2 * np.pi),
        out.y[:, -1],
        t_eval=theta,
        **tight,
    )
    assert around.success, around.message
    u = np.array([law(k, w[:3], w[:3] + w[3:]) for w in around.y.T])  # (points, 3)
    coefficients = np.fft.fft(u, axis=0) / points  # c_j r^j
    return np.array([coefficients[j].real * math.factorial(j) / radius**j for j in range(order + 1)])


def random_cases(seed, count):
    rng = np.random.default_rng(seed)
    cases = []
    for i in range(count):
        m = rng.uniform([-20, -25, 5], [20, 25, 45])
        # Errors from 1e-3 to 1e3: the jet is quadratic in e, so both ends matter.
        e = rng.normal(size=3)
        e *= 10.0 ** rng.uniform(-3, 3) / np.linalg.norm(e)
        k = list(GAINS.values())[i % 2] if i < 4 else list(rng.uniform([-30, -100, -5], [10, 0, 10]))
        cases.append((k, rng.uniform(0, 1), m, m + e))
    return cases


def test_controller_jet_against_cauchy_integral(controller):
    order = max_order(controller)
    assert order >= 1
    worst = 0.0
    for k, alpha, m, s in random_cases(seed=19, count=16):
        got = fmu_derivatives(controller, k, alpha, m, s)
        # Inside the closed loop's radius of convergence (the master's: about 65 ms on the attractor; the error's
        # series is entire, but its fastest mode, which grows with |K| (about -550 /s for the paper's gain),
        # swells by exp(r |lambda|) around the circle). Two radii must agree: the reference checks itself.
        # (At 0.01 to 0.025 s for the other gains the reference's own error is below 3e-9 at order 6.)
        radius = 0.025 / (1 + np.linalg.norm(k) / 50)
        reference = cauchy_derivatives(k, alpha, m, s, radius, order)
        second = cauchy_derivatives(k, alpha, m, s, 0.8 * radius, order)
        for j in range(1, order + 1):
            scale = np.linalg.norm(reference[j])
            assert np.linalg.norm(reference[j] - second[j]) <= 5e-9 * scale, f"reference radii disagree at order {j}"
            relative = np.linalg.norm(got[j - 1] - reference[j]) / scale
            worst = max(worst, relative)
            assert relative <= 1e-8, f"u^({j}) at k={k}, alpha={alpha}, m={m}, s={s}: {got[j - 1]} vs {reference[j]}"
    print(f"worst relative difference over orders 1..{order}: {worst:.2e}")


def polynomial_input(derivatives):
    def u(tau):
        return sum(d * tau**j / math.factorial(j) for j, d in enumerate(derivatives))

    return u


@pytest.mark.parametrize("solver", ["dormand-prince", "rk4"])
def test_plant_integrates_a_polynomial_input(plant, controller, solver):
    rng = np.random.default_rng(7)
    steps, references, held = [], [], []
    for order in range(max_order(controller) + 1):
        for _ in range(3):
            alpha = rng.uniform(0, 1)
            x0 = rng.uniform([-20, -25, 5], [20, 25, 45])
            t, h = rng.uniform(0, 30), 0.02
            # Derivatives of the size the controller gives near the attractor (u ~ 1e2, growing ~60 per order).
            derivatives = [rng.normal(size=3) * 100 * 60.0**j for j in range(order + 1)]
            u = polynomial_input(derivatives)
            exact = solve_ivp(
                lambda time, x: unified(alpha, x) + u(time - t),
                (t, t + h),
                x0,
                method="DOP853",
                rtol=1e-13,
                atol=1e-12,
            )
            assert exact.success
            references.append(exact.y[:, -1])
            # The same step with u held at u(t_k): the polynomial must matter.
            hold = solve_ivp(
                lambda time, x: unified(alpha, x) + derivatives[0],
                (t, t + h),
                x0,
                method="DOP853",
                rtol=1e-13,
                atol=1e-12,
            )
            held.append(hold.y[:, -1])
            steps.append(fmu_step(plant, 0 if solver == "dormand-prince" else 1, 1e-12, 1e-4, alpha, x0, t, h,
                                derivatives))
    for i, (got, exact, hold) in enumerate(zip(steps, references, held)):
        order = i // 3
        scale = np.abs(exact).max()
        # Dormand-Prince at rel_tol 1e-12 over one 20-ms step, RK4 at 0.1-ms substeps (local error ~1e-4^5
        # times the fifth derivative): both well below 1e-9 of the state.
        assert np.abs(np.array(got) - exact).max() <= 1e-9 * scale, f"order {order}: {got} vs {exact}"
        if order > 0:
            assert np.abs(hold - exact).max() > 1e-3 * scale, f"order {order}: the polynomial did not change the step"
