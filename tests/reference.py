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
