"""The campaign page's figures as PNGs: P(sync) heat maps over h and R per gain, step policy and law, and the
time to synchronize, one panel per communication step (the distribution differs with h), legends below
the panels so none covers a bar."""

import pathlib
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D

# Axis text at about the page's body size once the PNG is shown at its width.
plt.rcParams.update({"font.size": 11, "axes.titlesize": 11, "axes.labelsize": 11})
DPI = 110


def _heatmap(ax: Any, table: pd.DataFrame, title: str) -> Any:
    im = ax.imshow(table.values, origin="lower", cmap="viridis", vmin=0, vmax=1, aspect="auto")
    ax.set_xticks(range(len(table.columns)), [f"{r:g}" for r in table.columns])
    ax.set_yticks(range(len(table.index)), [f"{h * 1e3:g}" for h in table.index])
    ax.set_xlabel("R = |slave(0) - master(0)|")
    ax.set_ylabel("h (ms)")
    ax.set_title(title)
    for (i, j), v in np.ndenumerate(table.values):
        if np.isfinite(v):
            ax.text(j, i, f"{v:.2f}", ha="center", va="center", color="white" if v < 0.6 else "black")
    return im


def p_sync(frame: pd.DataFrame, path: pathlib.Path) -> None:
    """One heat map per gain, step policy, hold of u and law: a row per (gain, policy, hold), a column per law."""
    rows_of = sorted(frame.groupby(["gains", "step_policy", "hold"]).groups)
    laws = sorted(frame.law_kind.unique())
    fig, axes = plt.subplots(len(rows_of), len(laws), figsize=(4.6 * len(laws) + 1.2, 3.8 * len(rows_of)),
                             squeeze=False, layout="constrained")
    im = None
    for (g, policy, hold), ax_row in zip(rows_of, axes):
        for law, ax in zip(laws, ax_row):
            part = frame[(frame.gains == g) & (frame.step_policy == policy) & (frame.hold == hold)
                         & (frame.law_kind == law)]
            if part.empty:
                ax.set_axis_off()
                continue
            table = part.pivot_table(index="comm_step", columns="radius", values="synchronized", aggfunc="mean")
            held = "" if hold == "0" else f", hold order {hold}"
            im = _heatmap(ax, table, f"gain {g}{held}, {policy} step policy, law {law}")
    if im is not None:
        fig.colorbar(im, ax=axes.ravel().tolist(), shrink=0.8, label="P(sync)")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def sync_times(synced: pd.DataFrame, path: pathlib.Path) -> None:
    """The first time e_norm < 1e-6 of the synchronized cases: a panel per communication step, a step
    histogram per gain and policy in each, all on the same bins."""
    steps = sorted(synced.comm_step.unique()) or [np.nan]
    groups = sorted(synced.groupby(["gains", "step_policy"]).groups)
    times = synced.first_below_1e6.to_numpy()
    bins = np.linspace(times.min(), times.max(), 21) if len(times) and times.max() > times.min() else 10
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, axes = plt.subplots(1, len(steps), figsize=(2.6 * len(steps) + 1, 3.3), sharex=True, sharey=True,
                             squeeze=False, layout="constrained")
    for h, ax in zip(steps, axes[0]):
        for i, (g, policy) in enumerate(groups):
            part = synced[(synced.comm_step == h) & (synced.gains == g) & (synced.step_policy == policy)]
            if not part.empty:
                ax.hist(part.first_below_1e6, bins=bins, histtype="step", linewidth=1.6,
                        color=colors[i % len(colors)], label=f"{g}, {policy}")
        ax.set_title(f"h = {h * 1e3:g} ms")
        ax.set_xlabel("first e_norm < 1e-6 (s)")
    axes[0][0].set_ylabel("cases")
    handles = [Line2D([], [], color=colors[i % len(colors)], linewidth=1.6) for i in range(len(groups))]
    if groups:
        fig.legend(handles, [f"gain {g}, {p}" for g, p in groups], loc="outside lower center", ncols=len(groups),
                   frameon=False)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
