"""The continuous closed loop: the four FMUs as model exchange, integrated by the continuous master
(syncfmu.run(..., interface="me"): u never held), against a reference integrated here from the paper's
equations in master and error coordinates (no cancellation of large states), and against the certificate,
which for a continuous u holds as proven (docs/model-exchange.md)."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import commands
from syncfmu import load_gains, load_scenario, run
from reference import _control, _rates, law_values

OUTPUT_STEP = 1e-3


def reference(scenario: dict, k, times):
    """Master and error at `times` for u applied continuously: e' = slave rates - master rates with
    u = the paper's law at (m, e). Integrated from one switching instant of alpha and enable to the next
    (the law restated in reference.py, sampled on a fine grid to find them), DOP853 at rtol 1e-12 and
    atol 1e-14 (the error is integrated directly, so its absolute tolerance can be that small)."""
    k = np.array(k, float)
    fine = np.linspace(0.0, times[-1], int(round(times[-1] * 1000)) + 1)
    alpha, enable = law_values(scenario["law"], fine)
    change = np.flatnonzero((np.diff(alpha) != 0) | (np.diff(enable) != 0)) + 1
    cuts = [0.0, *fine[change], times[-1]]
    y = np.r_[scenario["master_ic"], np.subtract(scenario["slave_ic"], scenario["master_ic"])].astype(float)
    out = np.zeros((len(times), 6))
    for start, end in zip(cuts[:-1], cuts[1:]):
        if end <= start:
            continue
        a, on = law_values(scenario["law"], [start])
        a, on = float(a[0]), bool(on[0])

        def f(t, y):
            m, e = y[:3], y[3:]
            u = _control(k, m, e) if on else np.zeros(3)
            dm, de = _rates(a, m, e, u)
            return np.r_[dm, de]

        inside = (times >= start - 1e-12) & (times < end - 1e-12)
        sol = solve_ivp(f, (start, end), y, method="DOP853", rtol=1e-12, atol=1e-14, max_step=OUTPUT_STEP,
                        t_eval=np.r_[times[inside], end])
        out[inside] = sol.y.T[:-1]
        y = sol.y[:, -1]
    out[-1] = y
    return out[:, :3], out[:, 3:]


def settle_time(times, values, level):
    """The first time from which `values` stays below `level`."""
    above = np.flatnonzero(values >= level)
    return times[above[-1] + 1] if len(above) else times[0]


@pytest.fixture(scope="module")
def s1(fmus):
    scenario = load_scenario("s1")
    k = load_gains("paper")["k"]
    sim = run(fmus, scenario, "paper", OUTPUT_STEP, duration=12.0, interface="me")
    m, e = reference(scenario, k, sim["time"])
    return sim, m, e


def test_reference_has_the_papers_continuous_figures(s1):
    """The figures of an independent continuous-time integration (issue 9), 1e-3 relative, times within 2 ms."""
    sim, _, e = s1
    t, norm = sim["time"], np.linalg.norm(e, axis=1)
    assert norm[np.searchsorted(t, 1.0)] == pytest.approx(0.18043, rel=1e-3)
    assert norm[np.searchsorted(t, 2.0)] == pytest.approx(0.012329, rel=1e-3)
    assert abs(settle_time(t, norm, 1e-3) - 2.936) <= 2e-3
    assert abs(settle_time(t, norm, 1e-6) - 5.510) <= 2e-3


def test_continuous_master_matches_the_reference_on_s1(s1):
    sim, m, e = s1
    t = sim["time"]
    norm = sim["e_norm"]
    assert norm[np.searchsorted(t, 1.0)] == pytest.approx(0.18043, rel=1e-3)
    assert norm[np.searchsorted(t, 2.0)] == pytest.approx(0.012329, rel=1e-3)
    assert abs(settle_time(t, norm, 1e-3) - 2.936) <= 2e-3
    assert abs(settle_time(t, norm, 1e-6) - 5.510) <= 2e-3
    # The master runs free: chaos amplifies any difference, so over the first 2 s only.
    master = np.stack([sim["xm"], sim["ym"], sim["zm"]], axis=1)
    assert np.abs(master - m)[t <= 2.0].max() < 1e-7
    # The error wherever it is above the master's integration noise: e = s - m of states of size 20 at
    # rtol 1e-12 carries some 1e-10; above 1e-8 it must agree within 1e-4 relative.
    ref = np.linalg.norm(e, axis=1)
    compared = ref > 1e-8
    relative = np.abs(norm[compared] - ref[compared]) / ref[compared]
    assert relative.max() < 1e-4, f"worst {relative.max():.2e} at t = {t[compared][np.argmax(relative)]}"
    # The step of alpha at 10 s arrives at its instant: the row of t = 10 already has alpha = 0.8.
    at = np.flatnonzero(t == 10.0)
    assert len(at) == 1 and sim["alpha"][at[0]] == 0.8 and sim["alpha"][at[0] - 1] == 0.0
    # Below 1e-8 it stays there across the switch to the Lü system: the cancellation is exact.
    assert norm[t >= 9.0].max() < 1e-8


def test_continuous_master_stops_at_the_on_off_events(fmus):
    """S6: the controller is switched on at 5 s and off at 10 s by the law's square wave; the master stops
    at each edge, and e follows the reference, growing while off and falling once on."""
    scenario = load_scenario("s6")
    k = load_gains("default")["k"]
    sim = run(fmus, scenario, "default", OUTPUT_STEP, duration=10.0, interface="me")
    t = sim["time"]
    _, e = reference(scenario, k, t)
    ref = np.linalg.norm(e, axis=1)
    assert np.array_equal(sim["enable"] == 1.0, law_values(scenario["law"], t)[1])
    relative = np.abs(sim["e_norm"] - ref) / ref
    assert relative.max() < 1e-4, f"worst {relative.max():.2e} at t = {t[np.argmax(relative)]}"
    assert sim["e_norm"][t < 5.0].min() > 1.0 and sim["e_norm"][-1] < 1e-3


def _global_case(rng, radius):
    direction = rng.normal(size=3)
    master = rng.uniform(-15, 15, 3)
    return master, master + radius * direction / np.linalg.norm(direction), int(rng.integers(1, 2**31 - 1))


GLOBAL = [(gains, radius) for gains in ("paper", "default") for radius in (1e2, 1e3, 1e4)]


@pytest.mark.parametrize("gains,radius", GLOBAL, ids=[f"{g}-R{r:g}" for g, r in GLOBAL])
def test_global_synchronization_within_the_certified_envelope(fmus, gains, radius):
    """Slaves started far from the master (random direction, random alpha held 0.25 s) synchronize, and
    ||e(t)||_P <= exp(-lambda t) ||e(0)||_P at every output point: with u continuous the certificate of the
    gain file is a proof, so no allowance is made (only 1e-9 relative for rounding), down to the floor
    where the integration's noise on e = s - m (1e-10 relative to the slave's start) takes over."""
    rng = np.random.default_rng(int(radius) + (0 if gains == "paper" else 7))
    master, slave, seed = _global_case(rng, radius)
    scenario = load_scenario("s4_ts025")
    scenario.update(master_ic=list(master), slave_ic=list(slave))
    scenario["law"] = dict(scenario["law"], seed=seed)
    gain = load_gains(gains)
    sim = run(fmus, scenario, gains, 0.01, duration=12.0, interface="me")
    assert len(sim) == 1201
    e = np.stack([sim["e1"], sim["e2"], sim["e3"]], axis=1)
    p = np.array(gain["p"])
    norm_p = np.sqrt(np.einsum("ij,jk,ik->i", e, p, e))
    bound = np.exp(-gain["certificate"]["decay_rate"] * sim["time"]) * norm_p[0]
    floor = 1e-10 * radius * np.sqrt(np.linalg.eigvalsh(p).max())
    checked = bound > floor
    assert checked.sum() > 100
    ratio = norm_p[checked] / bound[checked]
    assert ratio.max() <= 1 + 1e-9, f"{ratio.max():.6f}x at t = {sim['time'][checked][np.argmax(ratio)]}"
    assert sim["e_norm"][-1] < 1e-6 * max(1.0, radius / 1e2), "synchronized"


def test_the_rust_and_fmpy_continuous_masters_agree(s1, tmp_path):
    """`syncfmu simulate --interface me` (Dormand-Prince 5(4) at rtol = atol = 1e-12, tools/src/cosim/
    continuous.rs) against the fmpy master (DOP853 at the same tolerances): two integrators, so agreement to
    their tolerance, not bit for bit: the master within 1e-7 over 2 s, e within 1e-4 relative above 1e-8."""
    from test_cross_importer import SYNCFMU
    from conftest import DIST

    if not SYNCFMU.exists():
        pytest.fail(f"{SYNCFMU} is missing: tools/scripts/test.sh builds it with cargo test --release")
    commands.run([SYNCFMU, "simulate", "s1", "--gains", "paper", "--comm-step", "0.001", "--interface", "me",
                  "--out", tmp_path, "--fmus", DIST])
    rust = np.genfromtxt(tmp_path / "s1-paper-1ms-me.csv", delimiter=",", names=True)
    sim, _, _ = s1
    rust = rust[: len(sim)]
    t = sim["time"]
    assert np.array_equal(rust["time"], t)
    master = lambda r: np.stack([r["xm"], r["ym"], r["zm"]], axis=1)  # noqa: E731
    assert np.abs(master(rust) - master(sim))[t <= 2.0].max() < 1e-7
    compared = sim["e_norm"] > 1e-8
    relative = np.abs(rust["e_norm"][compared] - sim["e_norm"][compared]) / sim["e_norm"][compared]
    assert relative.max() < 1e-4, f"worst {relative.max():.2e} at t = {t[compared][np.argmax(relative)]}"
    assert np.array_equal(rust["alpha"], sim["alpha"])
