"""A campaign file (TOML): the base scenario, the axes and their values, the cases per cell, and how the
cases' random values are drawn; expanded into cells, cases and batches (docs/campaign.md).

Every random value of a case comes from its seed alone (numpy's PCG64 seeded with it), so a case is the
same whichever batch, worker or run computes it, and a batch is named by its cell and seed range."""

import dataclasses
import hashlib
import itertools
import json
import math
import os
import pathlib
import tomllib
from typing import Any

import numpy as np

from ..scenarios import all_scenarios, gain_dir, gain_path, read_toml, scenario_dir
from ..step_policy import POLICIES

# The built-in campaign files (small: the main job's; roa and policies: docs/campaign.md).
EXAMPLES = pathlib.Path(__file__).resolve().parent / "examples"
# The axes a campaign may name, in the order cells are enumerated (hold_order last: a campaign without it
# keeps its cells' numbers).
AXES = ("gains", "step_policy", "law", "comm_step", "radius", "hold_order")
# How the master passes u over a step (tools/src/cosim/hold.rs, syncfmu.cosim): an order p (0: held; the
# masters refuse one above the controller's maxOutputDerivativeOrder when the case runs), or "omsimulator"
# (OMSimulator's hold, the declared order alone: the Rust master's imitation only).
OMSIMULATOR_HOLD = "omsimulator"
# The masters' step policies (tools/src/cosim/step_policy.rs, syncfmu.step_policy); all but fixed need the
# gain file's h*(c) table, its "sampled_certificate" (`cargo syncfmu certify-sampled`).
STEP_POLICIES = POLICIES
# Which master runs a batch's cases: the Rust master in `syncfmu batch`, or the fmpy master of
# syncfmu.cosim in the worker (docs/campaign.md).
ENGINES = ("rust", "fmpy")
# Switching laws a case can draw: the base scenario's own, uniform random alpha held over a sample period
# (seeded by the case's seed), or a constant alpha drawn uniformly in [0, 1].
LAW_KINDS = ("scenario", "random", "constant")
# The SwitchingLaw's seed is an FMI Integer in [0, 2^31 - 1] (its modelDescription.xml).
MAX_SEED = 2**31 - 1
RANDOM_LAW_DEFAULTS = {"sample_period": 0.1, "random_low": 0.0, "random_high": 1.0}
# How the slave's initial state lies around the master's: on the sphere of radius R, or uniform in the ball.
IC_DISTRIBUTIONS = ("sphere", "ball")
TOP_LEVEL = {"name", "description", "scenario", "duration", "batch_size", "stop_above", "initial_state", "cases",
             "axes", "law", "engine"}


class CampaignError(ValueError):
    """A bad campaign file; the message names the file and the field."""


@dataclasses.dataclass(frozen=True)
class Cell:
    index: int
    gains: str
    step_policy: str
    law: str
    comm_step: float
    radius: float
    hold_order: int | str = 0

    def label(self) -> str:
        hold = "" if self.hold_order == 0 else f" hold_order={self.hold_order}"
        return (f"gains={self.gains} step_policy={self.step_policy} law={self.law} "
                f"h={self.comm_step * 1e3:g}ms R={self.radius:g}{hold}")


@dataclasses.dataclass(frozen=True)
class Batch:
    """The cases of one cell with seeds in [seed_lo, seed_hi): the unit of work, and of resuming."""
    cell: Cell
    seed_lo: int
    seed_hi: int

    @property
    def key(self) -> str:
        return f"c{self.cell.index:05d}-s{self.seed_lo}-{self.seed_hi}"


@dataclasses.dataclass
class Campaign:
    path: pathlib.Path
    name: str
    description: str
    scenario: str
    scenario_data: dict[str, Any]
    duration: float | None
    batch_size: int
    stop_above: float | None
    initial_state: str
    per_cell: int
    first_seed: int
    axes: dict[str, list[Any]]
    random_law: dict[str, float]
    engine: str = "rust"

    def cells(self) -> list[Cell]:
        values = [self.axes[a] for a in AXES]
        return [Cell(i, *combo) for i, combo in enumerate(itertools.product(*values))]

    def batches(self) -> list[Batch]:
        out = []
        for cell in self.cells():
            for lo in range(self.first_seed, self.first_seed + self.per_cell, self.batch_size):
                out.append(Batch(cell, lo, min(lo + self.batch_size, self.first_seed + self.per_cell)))
        return out

    @property
    def n_cases(self) -> int:
        return len(self.cells()) * self.per_cell

    def case_id(self, cell: Cell, seed: int) -> int:
        return cell.index * self.per_cell + (seed - self.first_seed)

    def case(self, cell: Cell, seed: int) -> dict[str, Any]:
        """One case of the batch mode's case file (`syncfmu batch`), drawn from its seed."""
        rng = np.random.default_rng(seed)
        direction = rng.standard_normal(3)
        direction /= np.linalg.norm(direction)
        r = cell.radius if self.initial_state == "sphere" else cell.radius * rng.random() ** (1 / 3)
        master = [float(x) for x in self.scenario_data["master_ic"]]
        slave = [m + r * float(d) for m, d in zip(master, direction)]
        case: dict[str, Any] = {"id": self.case_id(cell, seed), "seed": seed, "scenario": self.scenario,
                                "gains": cell.gains, "comm_step": cell.comm_step, "step_policy": cell.step_policy,
                                "slave_ic": slave}
        if cell.law == "random":
            case["law"] = {"law": 4, "seed": seed, **self.random_law}
        elif cell.law == "constant":
            case["law"] = {"law": 0, "alpha0": float(rng.random())}
        if cell.hold_order != 0:
            case["hold_order"] = cell.hold_order
        if self.duration is not None:
            case["duration"] = self.duration
        if self.stop_above is not None:
            case["stop_above"] = self.stop_above
        return case

    def cases(self, batch: Batch) -> list[dict[str, Any]]:
        return [self.case(batch.cell, seed) for seed in range(batch.seed_lo, batch.seed_hi)]

    def identity(self) -> dict[str, Any]:
        """What defines the campaign's cases, and the master that ran them: a dataset holds the rows of one
        identity only. (The engine is named only when it is not the Rust master, so the datasets written
        before the fmpy engine existed keep their fingerprint; likewise the hold axis, when it holds the
        default alone.)"""
        axes = {k: v for k, v in self.axes.items() if not (k == "hold_order" and v == [0])}
        identity = {"scenario": self.scenario, "scenario_data": self.scenario_data, "duration": self.duration,
                    "batch_size": self.batch_size, "stop_above": self.stop_above,
                    "initial_state": self.initial_state, "per_cell": self.per_cell, "first_seed": self.first_seed,
                    "axes": axes, "random_law": self.random_law}
        return identity if self.engine == "rust" else {**identity, "engine": self.engine}

    def fingerprint(self) -> str:
        return hashlib.sha256(json.dumps(self.identity(), sort_keys=True).encode()).hexdigest()[:16]


def _values(where: str, spec: Any, positive: bool) -> list[float]:
    """An axis of numbers: a list, or {from, to, count, spacing = "log" | "linear"}."""
    if isinstance(spec, dict):
        unknown = set(spec) - {"from", "to", "count", "spacing"}
        if unknown:
            raise CampaignError(f"field \"{where}.{sorted(unknown)[0]}\": unknown "
                                "(a range has from, to, count, spacing)")
        for k in ("from", "to", "count"):
            if k not in spec:
                raise CampaignError(f"field \"{where}.{k}\" is missing")
        lo, hi, count, spacing = spec["from"], spec["to"], spec["count"], spec.get("spacing", "linear")
        if not isinstance(count, int) or isinstance(count, bool) or count < 1:
            raise CampaignError(f"field \"{where}.count\" = {count!r}: the range is empty (count must be >= 1)")
        if spacing not in ("log", "linear"):
            raise CampaignError(f"field \"{where}.spacing\" = {spacing!r}: log or linear")
        for k, v in (("from", lo), ("to", hi)):
            if not _number(v) or (positive and v <= 0):
                raise CampaignError(f"field \"{where}.{k}\" = {v!r} must be a positive number")
        if hi < lo:
            raise CampaignError(f"field \"{where}\": the range is empty (to = {hi!r} < from = {lo!r})")
        if count == 1:
            values = [float(lo)]
        elif spacing == "log":
            values = [float(x) for x in np.geomspace(lo, hi, count)]
        else:
            values = [float(x) for x in np.linspace(lo, hi, count)]
    elif isinstance(spec, list):
        if not spec:
            raise CampaignError(f"field \"{where}\": the list is empty")
        values = []
        for i, v in enumerate(spec):
            if not _number(v) or (positive and v <= 0):
                raise CampaignError(f"field \"{where}[{i}]\" = {v!r} must be a positive number")
            values.append(float(v))
    else:
        raise CampaignError(f"field \"{where}\": a list of numbers or a range {{from, to, count, spacing}}")
    if len(set(values)) != len(values):
        raise CampaignError(f"field \"{where}\": repeated values {values}")
    return values


def _holds(where: str, spec: Any) -> list[int | str]:
    """The hold axis: orders 0, 1, 2, ... or "omsimulator"."""
    if not isinstance(spec, list) or not spec:
        raise CampaignError(f"field \"{where}\": a non-empty list of orders (0, 1, ...) or \"{OMSIMULATOR_HOLD}\"")
    for i, v in enumerate(spec):
        order = isinstance(v, int) and not isinstance(v, bool) and v >= 0
        if not order and v != OMSIMULATOR_HOLD:
            raise CampaignError(f"field \"{where}[{i}]\" = {v!r}: an order (0, 1, ...) or \"{OMSIMULATOR_HOLD}\"")
    if len(set(spec)) != len(spec):
        raise CampaignError(f"field \"{where}\": repeated values {spec}")
    return list(spec)


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _names(where: str, spec: Any, known: tuple[str, ...] | None) -> list[str]:
    if not isinstance(spec, list) or not spec:
        raise CampaignError(f"field \"{where}\": a non-empty list of names")
    for i, v in enumerate(spec):
        if not isinstance(v, str):
            raise CampaignError(f"field \"{where}[{i}]\" = {v!r}: a name")
        if known is not None and v not in known:
            raise CampaignError(f"field \"{where}[{i}]\" = {v!r} is not known (known: {', '.join(known)})")
    if len(set(spec)) != len(spec):
        raise CampaignError(f"field \"{where}\": repeated names {spec}")
    return list(spec)


def has_step_table(gain: pathlib.Path) -> bool:
    """The gain file has an h*(c) table with a certified level (what the certified and adaptive policies
    step by)."""
    try:
        table = json.loads(gain.read_text()).get("sampled_certificate")
    except (OSError, ValueError):
        return False
    levels = table.get("levels", []) if isinstance(table, dict) else []
    return any(lv.get("h_star_s") is not None and lv.get("certificate") is not None for lv in levels)


def find(name: str | os.PathLike[str]) -> pathlib.Path:
    """A campaign file by path, or by the name of a built-in one (small, roa, policies: the package's
    campaign/examples/NAME.toml)."""
    path = pathlib.Path(name)
    builtin = EXAMPLES / f"{name}.toml"
    return builtin if not path.exists() and path.suffix == "" and builtin.is_file() else path


def load(path: str | os.PathLike[str]) -> Campaign:
    """The campaign of a file (or a built-in campaign's name: find), checked.

    Raises CampaignError naming the file and the field."""
    path = find(path)
    data = read_toml(path, "campaign", CampaignError)
    try:
        return _parse(path, data)
    except CampaignError as e:
        raise CampaignError(f"campaign {path}: {e}") from None


def _parse(path: pathlib.Path, data: dict[str, Any]) -> Campaign:
    unknown = set(data) - TOP_LEVEL
    if unknown:
        raise CampaignError(f"field \"{sorted(unknown)[0]}\": unknown (known: {', '.join(sorted(TOP_LEVEL))})")
    scenario = data.get("scenario", "s1")
    scenario_file = scenario_dir() / f"{scenario}.toml"
    if not isinstance(scenario, str) or not scenario_file.is_file():
        known = ", ".join(all_scenarios())
        raise CampaignError(f"field \"scenario\" = {scenario!r}: no such scenario (known: {known})")
    with open(scenario_file, "rb") as f:
        scenario_data = tomllib.load(f)
    for key in ("duration", "stop_above"):
        if key in data and (not _number(data[key]) or data[key] <= 0):
            raise CampaignError(f"field \"{key}\" = {data[key]!r} must be a positive number")
    batch_size = data.get("batch_size", 50)
    if not isinstance(batch_size, int) or isinstance(batch_size, bool) or batch_size < 1:
        raise CampaignError(f"field \"batch_size\" = {batch_size!r} must be a positive integer")
    initial_state = data.get("initial_state", "sphere")
    if initial_state not in IC_DISTRIBUTIONS:
        raise CampaignError(f"field \"initial_state\" = {initial_state!r}: one of {', '.join(IC_DISTRIBUTIONS)}")

    cases = data.get("cases", {})
    if not isinstance(cases, dict):
        raise CampaignError("field \"cases\": a table with per_cell and first_seed")
    if set(cases) - {"per_cell", "first_seed"}:
        raise CampaignError(f"field \"cases.{sorted(set(cases) - {'per_cell', 'first_seed'})[0]}\": unknown "
                            "(known: per_cell, first_seed)")
    per_cell, first_seed = cases.get("per_cell", 10), cases.get("first_seed", 1)
    if not isinstance(per_cell, int) or isinstance(per_cell, bool) or per_cell < 1:
        raise CampaignError(f"field \"cases.per_cell\" = {per_cell!r}: the seed range is empty (must be >= 1)")
    if not isinstance(first_seed, int) or isinstance(first_seed, bool) or first_seed < 0:
        raise CampaignError(f"field \"cases.first_seed\" = {first_seed!r} must be an integer >= 0")

    if first_seed + per_cell - 1 > MAX_SEED:
        raise CampaignError(f"field \"cases.first_seed\": seeds up to {first_seed + per_cell - 1} pass the "
                            f"SwitchingLaw's largest seed {MAX_SEED}")

    given = data.get("axes", {})
    if not isinstance(given, dict):
        raise CampaignError("field \"axes\": a table")
    unknown = set(given) - set(AXES)
    if unknown:
        raise CampaignError(f"field \"axes.{sorted(unknown)[0]}\": unknown axis (known: {', '.join(AXES)})")
    axes: dict[str, list[Any]] = {
        "gains": _names("axes.gains", given.get("gains", [scenario_data["gains"]]), None),
        "step_policy": _names("axes.step_policy", given.get("step_policy", ["fixed"]), STEP_POLICIES),
        "law": _names("axes.law", given.get("law", ["scenario"]), LAW_KINDS),
        "comm_step": _values("axes.comm_step", given.get("comm_step", [scenario_data["comm_step"]]), True),
        "radius": _values("axes.radius", given.get("radius", [10.0]), True),
        "hold_order": _holds("axes.hold_order", given.get("hold_order", [0])),
    }
    for i, g in enumerate(axes["gains"]):
        if not gain_path(g).is_file():
            raise CampaignError(f"field \"axes.gains[{i}]\" = {g!r}: no gain file {gain_dir() / (g + '.json')} nor {g}")
    for j, policy in enumerate(axes["step_policy"]):
        if policy == "fixed":
            continue
        for i, g in enumerate(axes["gains"]):
            if not has_step_table(gain_path(g)):
                raise CampaignError(f"field \"axes.step_policy[{j}]\" = {policy!r} needs the h*(c) table of every "
                                    f"gain, and axes.gains[{i}] = {g!r} has none: gain file {gain_path(g)} has no "
                                    "field \"sampled_certificate\" with a certified level (run `cargo syncfmu "
                                    f"certify-sampled {gain_path(g)}`)")
    engine = data.get("engine", "rust")
    if engine not in ENGINES:
        raise CampaignError(f"field \"engine\" = {engine!r}: one of {', '.join(ENGINES)}")
    if engine == "fmpy" and OMSIMULATOR_HOLD in axes["hold_order"]:
        raise CampaignError(f"field \"axes.hold_order\" = {axes['hold_order']!r}: \"{OMSIMULATOR_HOLD}\" is the Rust "
                            "master's imitation of OMSimulator; engine = \"fmpy\" passes orders only")

    law = data.get("law", {})
    if not isinstance(law, dict) or set(law) - {"random"}:
        raise CampaignError("field \"law\": only [law.random] (sample_period, random_low, random_high)")
    random_law = dict(RANDOM_LAW_DEFAULTS)
    for k, v in law.get("random", {}).items():
        if k not in RANDOM_LAW_DEFAULTS:
            raise CampaignError(f"field \"law.random.{k}\": unknown (known: {', '.join(RANDOM_LAW_DEFAULTS)})")
        if not _number(v) or v < 0:
            raise CampaignError(f"field \"law.random.{k}\" = {v!r} must be a number >= 0")
        random_law[k] = float(v)
    if random_law["sample_period"] <= 0:
        raise CampaignError("field \"law.random.sample_period\" must be positive")
    return Campaign(path=path, name=str(data.get("name", path.stem)), description=str(data.get("description", "")),
                    scenario=scenario, scenario_data=scenario_data,
                    duration=float(data["duration"]) if "duration" in data else None, batch_size=batch_size,
                    stop_above=float(data["stop_above"]) if "stop_above" in data else None,
                    initial_state=initial_state, per_cell=per_cell, first_seed=first_seed, axes=axes,
                    random_law=random_law, engine=engine)
