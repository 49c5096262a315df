"""What a campaign shows: P(sync) over the communication step h and the initial distance R per gain, step
policy and law (heat maps), the distribution of the time to 1e-6, and the worst cases, each with the
`cargo syncfmu simulate` command that reruns it alone (bit for bit: the floats are written in shortest
round-trip form). One HTML page with PNGs beside it."""

import html
import json
import pathlib
import shlex

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from .run import MANIFEST  # noqa: E402

# Rows of the worst-case tables: failures per gain, policy and law; the slowest synchronized runs.
FAILURES_PER_GROUP = 2
WORST = 12


def rerun_args(row) -> list[str]:
    """The `syncfmu simulate` arguments that rerun one row's case alone."""
    args = ["simulate", str(row["scenario"]), "--gains", str(row["gains"]), "--comm-step", repr(float(row["comm_step"])),
            "--duration", repr(float(row["duration"])),
            "--master-ic", ",".join(repr(float(row[f"master_{c}0"])) for c in "xyz"),
            "--slave-ic", ",".join(repr(float(row[f"slave_{c}0"])) for c in "xyz"),
            "--stop-above", repr(float(row["stop_above"])), "--step-policy", str(row["step_policy"])]
    for name, value in json.loads(row["law"]).items():
        text = str(value).lower() if isinstance(value, bool) else repr(value)
        args += ["--law", f"{name}={text}"]
    return args


def rerun_command(row) -> str:
    return "cargo syncfmu " + shlex.join(rerun_args(row))


def load(dataset) -> tuple[pd.DataFrame, dict]:
    dataset = pathlib.Path(dataset)
    manifest = json.loads((dataset / MANIFEST).read_text())
    return pd.read_parquet(dataset), manifest


def _heatmap(ax, table: pd.DataFrame, title: str):
    im = ax.imshow(table.values, origin="lower", cmap="viridis", vmin=0, vmax=1, aspect="auto")
    ax.set_xticks(range(len(table.columns)), [f"{r:g}" for r in table.columns], rotation=45)
    ax.set_yticks(range(len(table.index)), [f"{h * 1e3:g}" for h in table.index])
    ax.set_xlabel("R = |slave(0) - master(0)|")
    ax.set_ylabel("h (ms)")
    ax.set_title(title, fontsize=9)
    for (i, j), v in np.ndenumerate(table.values):
        if np.isfinite(v):
            ax.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=7, color="white" if v < 0.6 else "black")
    return im


def write(dataset, out) -> pathlib.Path:
    frame, manifest = load(dataset)
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    # One heat map per gain, step policy and law: a row per (gain, policy), a column per law.
    rows_of = sorted(frame.groupby(["gains", "step_policy"]).groups)
    laws = sorted(frame.law_kind.unique())
    sections = []

    fig, axes = plt.subplots(len(rows_of), len(laws), figsize=(4.6 * len(laws) + 1, 4.2 * len(rows_of)),
                             squeeze=False, layout="constrained")
    for (g, policy), ax_row in zip(rows_of, axes):
        for law, ax in zip(laws, ax_row):
            part = frame[(frame.gains == g) & (frame.step_policy == policy) & (frame.law_kind == law)]
            if part.empty:
                ax.set_axis_off()
                continue
            table = part.pivot_table(index="comm_step", columns="radius", values="synchronized", aggfunc="mean")
            im = _heatmap(ax, table, f"P(sync): gain {g}\n{policy} step policy, law {law}")
    fig.colorbar(im, ax=axes.ravel().tolist(), shrink=0.8)
    fig.savefig(out / "p_sync.png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    sections.append("<h2>P(sync) over h and R</h2><p>Synchronized: the run did not diverge and its final e_norm "
                    "is below 1e-6. Each cell is the fraction of its cases.</p><img src='p_sync.png'>")

    fig, ax = plt.subplots(figsize=(6, 3.4))
    synced = frame[frame.synchronized & frame.first_below_1e6.notna()]
    for (g, policy), part in synced.groupby(["gains", "step_policy"]):
        ax.hist(part.first_below_1e6, bins=30, histtype="step", label=f"{g}, {policy}")
    ax.set_xlabel("first time e_norm < 1e-6 (s)")
    ax.set_ylabel("cases")
    if not synced.empty:
        ax.legend(fontsize=8)
    fig.savefig(out / "sync_times.png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    quantiles = synced.groupby(["gains", "step_policy"]).first_below_1e6.quantile([0.5, 0.9, 1.0]).unstack()
    rows = "".join(f"<tr><td>{html.escape(g)}</td><td>{p}</td>" + "".join(f"<td>{v:.3f}</td>" for v in q) + "</tr>"
                   for (g, p), q in quantiles.iterrows())
    sections.append("<h2>Time to synchronize</h2><img src='sync_times.png'><table><tr><th>gain</th><th>policy</th>"
                    f"<th>median (s)</th><th>90%</th><th>max</th></tr>{rows}</table>")

    # The worst cases: for each gain, policy and law the failures nearest to the master (smallest R, then
    # smallest h), then the synchronized runs that took longest.
    failed = (frame[~frame.synchronized].sort_values(["radius", "comm_step", "id"])
              .groupby(["gains", "step_policy", "law_kind"]).head(FAILURES_PER_GROUP))
    slow = synced.sort_values("first_below_1e6", ascending=False).head(WORST)
    for title, part in (("Failures nearest to the master", failed), ("Slowest synchronized cases", slow)):
        cells = "".join(
            f"<tr><td>{r.id}</td><td>{html.escape(r.gains)}</td><td>{r.step_policy}</td><td>{r.law_kind}</td>"
            f"<td>{r.comm_step * 1e3:g}</td><td>{r.radius:g}</td><td>{_t(r.first_below_1e6)}</td>"
            f"<td>{r.final_e_norm:.3g}</td><td>{_t(r.diverged_at)}</td>"
            f"<td><code>{html.escape(rerun_command(r._asdict()))}</code></td></tr>"
            for r in part.itertuples(index=False))
        sections.append(f"<h2>{title}</h2><table><tr><th>id</th><th>gain</th><th>policy</th><th>law</th>"
                        "<th>h (ms)</th><th>R</th><th>1e-6 at (s)</th><th>final e_norm</th><th>diverged at (s)</th>"
                        f"<th>rerun</th></tr>{cells or '<tr><td colspan=10>none</td></tr>'}</table>")

    summary = frame.groupby(["gains", "step_policy"]).agg(cases=("id", "size"), synchronized=("synchronized", "mean"),
                                                           diverged=("diverged", "mean"),
                                                           steps=("steps", "median"),
                                                           wall_s=("wall_time_s", "sum"))
    rows = "".join(f"<tr><td>{html.escape(g)}</td><td>{p}</td><td>{int(s.cases)}</td><td>{s.synchronized:.3f}</td>"
                   f"<td>{s.diverged:.3f}</td><td>{s.steps:.0f}</td><td>{s.wall_s:.1f}</td></tr>"
                   for (g, p), s in summary.iterrows())
    page = out / "report.html"
    page.write_text(f"""<!doctype html><html><head><meta charset="utf-8"><title>Campaign {html.escape(manifest['name'])}</title>
<style>body{{font-family:sans-serif;max-width:1400px;margin:1em auto}} td,th{{padding:2px 8px;text-align:left}}
code{{font-size:11px}} img{{max-width:100%}}</style></head><body>
<h1>Campaign {html.escape(manifest['name'])}</h1>
<p>{len(frame)} cases of scenario {html.escape(manifest['campaign']['scenario'])} through the
{html.escape(manifest['campaign'].get('engine', 'rust'))} master (fingerprint {manifest['fingerprint']}); dataset
<code>{html.escape(str(pathlib.Path(dataset).resolve()))}</code>.</p>
<table><tr><th>gain</th><th>policy</th><th>cases</th><th>P(sync)</th><th>P(diverged)</th><th>steps (median)</th><th>run time (s, summed)</th></tr>{rows}</table>
{''.join(sections)}</body></html>
""")
    return page


def summary_line(dataset) -> str:
    frame, manifest = load(dataset)
    rates = frame.groupby(["gains", "step_policy"]).synchronized.mean()
    parts = ", ".join(f"{g} ({p}) {v:.3f}" for (g, p), v in rates.items())
    return f"campaign {manifest['name']}: {len(frame)} cases, P(sync) {parts}"


def _t(x) -> str:
    return "-" if x is None or not np.isfinite(x) else f"{x:.3f}"
