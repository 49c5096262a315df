"""What a campaign shows: P(sync) over the communication step h and the initial distance R per gain, step
policy and law (heat maps), the time to 1e-6 per h, the runs that neither synchronized nor diverged, and the
worst cases, each with the `cargo syncfmu simulate` command that reruns it alone (bit for bit: the floats are
written in shortest round-trip form). One HTML page with PNGs beside it (figures.py)."""

import html
import json
import os
import pathlib
import shlex
from typing import Any

import numpy as np
import pandas as pd

from . import figures
from .run import MANIFEST

# Rows of the worst-case tables: failures per gain, policy and law; the slowest synchronized runs; the
# runs that neither synchronized nor diverged (all of them up to this many).
FAILURES_PER_GROUP = 2
WORST = 12
UNSETTLED = 30

SECTIONS = [("summary", "Summary"), ("duration", "What a case runs"), ("p-sync", "P(sync) over h and R"),
            ("times", "Time to synchronize"), ("unsettled", "Runs that neither synchronized nor diverged"),
            ("failures", "Diverged runs nearest to the master"), ("slow", "Slowest synchronized cases")]

STYLE = """
body{font-family:sans-serif;font-size:16px;max-width:92em;margin:1.5em auto;padding:0 1em;line-height:1.45;color:#222}
h2{margin-top:2em;border-bottom:1px solid #ccc}a.back{font-size:75%;font-weight:normal;margin-left:1em}
table{border-collapse:collapse;margin:1em 0;font-size:90%}
td,th{border:1px solid #bbb;padding:.2em .5em;text-align:left;vertical-align:top}
th{background:#f0f0f0}td.num{text-align:right}td.cmd{background:#fafafa}code{font-size:85%;overflow-wrap:anywhere}
img{max-width:100%;height:auto}"""


def rerun_args(row: dict[str, Any]) -> list[str]:
    """The `syncfmu simulate` arguments that rerun one row's case alone."""
    args = ["simulate", str(row["scenario"]), "--gains", str(row["gains"]),
            "--comm-step", repr(float(row["comm_step"])), "--duration", repr(float(row["duration"])),
            "--master-ic", ",".join(repr(float(row[f"master_{c}0"])) for c in "xyz"),
            "--slave-ic", ",".join(repr(float(row[f"slave_{c}0"])) for c in "xyz"),
            "--stop-above", repr(float(row["stop_above"])), "--step-policy", str(row["step_policy"])]
    for name, value in json.loads(row["law"]).items():
        text = str(value).lower() if isinstance(value, bool) else repr(value)
        args += ["--law", f"{name}={text}"]
    hold = hold_of(row)
    if hold != "0":
        args += ["--hold-order", hold]
    return args


def hold_of(row: dict[str, Any]) -> str:
    """The row's hold as `simulate --hold-order` names it ("0" in a dataset written before the hold existed)."""
    if row.get("hold_alone", False):
        return "omsimulator"
    return str(int(row.get("hold_order", 0)))


def rerun_command(row: dict[str, Any]) -> str:
    return "cargo syncfmu " + shlex.join(rerun_args(row))


def load(dataset: str | os.PathLike[str]) -> tuple[pd.DataFrame, dict[str, Any]]:
    dataset = pathlib.Path(dataset)
    manifest = json.loads((dataset / MANIFEST).read_text())
    return pd.read_parquet(dataset), manifest


def _t(x: float | None) -> str:
    return "-" if x is None or not np.isfinite(x) else f"{x:.3f}"


def _heading(id_: str) -> str:
    title = dict(SECTIONS)[id_]
    return f"<h2 id='{id_}'>{title} <a class=back href='#contents'>contents</a></h2>"


def _cases_table(part: pd.DataFrame) -> str:
    """A row per case, and under it the command that reruns it (long: a row of its own)."""
    cells = "".join(
        f"<tr><td>{r.id}</td><td>{html.escape(r.gains)}</td><td>{r.step_policy}</td><td>{r.law_kind}</td>"
        f"<td>{r.comm_step * 1e3:g}</td><td>{r.radius:g}</td><td>{_t(r.first_below_1e6)}</td>"
        f"<td>{r.final_e_norm:.3g}</td><td>{_t(r.diverged_at)}</td></tr>"
        f"<tr><td class=cmd colspan=9>rerun: <code>{html.escape(rerun_command(r._asdict()))}</code></td></tr>"
        for r in part.itertuples(index=False))
    return ("<table><tr><th>id</th><th>gain</th><th>policy</th><th>law</th><th>h (ms)</th><th>R</th>"
            "<th>1e-6 at (s)</th><th>final e_norm</th><th>diverged at (s)</th></tr>"
            f"{cells or '<tr><td colspan=9>none</td></tr>'}</table>")


def _axes(manifest: dict[str, Any]) -> str:
    """The campaign's axes as a sentence: what was varied, over what."""
    axes, campaign = manifest["campaign"]["axes"], manifest["campaign"]
    parts = [f"gains {', '.join(axes['gains'])}",
             f"h {', '.join(f'{h * 1e3:g}' for h in axes['comm_step'])} ms",
             f"R {', '.join(f'{r:g}' for r in axes['radius'])}",
             f"law {', '.join(axes['law'])}", f"step policy {', '.join(axes['step_policy'])}"]
    return html.escape(f"{'; '.join(parts)}; {campaign['per_cell']} cases per cell")


def _summary(frame: pd.DataFrame) -> str:
    frame = frame.assign(unsettled=~frame.synchronized & ~frame.diverged)
    summary = frame.groupby(["gains", "step_policy"]).agg(
        cases=("id", "size"), synchronized=("synchronized", "mean"), diverged=("diverged", "mean"),
        steps=("steps", "median"), n_unsettled=("unsettled", "sum"), wall_s=("wall_time_s", "sum"))
    rows = "".join(
        f"<tr><td>{html.escape(g)}</td><td>{p}</td><td>{int(s.cases):,}</td><td>{s.synchronized:.3f}</td>"
        f"<td>{s.diverged:.3f}</td><td>{s.steps:,.0f}</td><td class=num>{int(s.n_unsettled):,}</td>"
        f"<td>{s.wall_s:.1f}</td></tr>"
        for (g, p), s in summary.iterrows())
    return ("<table><tr><th>gain</th><th>policy</th><th>cases</th><th>P(sync)</th><th>P(diverged)</th>"
            "<th>steps (median)</th><th><a href='#unsettled'>neither</a> (cases)</th><th>run time (s, summed)</th>"
            f"</tr>{rows}</table>")


def _duration(frame: pd.DataFrame, manifest: dict[str, Any], back: str | None) -> str:
    """How long each case runs against its scenario, and what that means for P(sync), with the cell that
    shows it: the largest h at which every case of the smallest R synchronized, per gain."""
    campaign, scenario = manifest["campaign"], manifest["campaign"]["scenario_data"]
    durations = sorted(frame.duration.unique())
    each = " s, ".join(f"{d:g}" for d in durations)
    text = (f"<p>Each case runs {each} s of scenario {html.escape(scenario['name'])} "
            f"({html.escape(campaign['scenario'])}) from its own initial states; the scenario itself runs "
            f"{scenario['duration']:g} s: "
            f"{html.escape(scenario['description'])}.")
    if max(durations) < scenario["duration"]:
        text += (f" A case sees only the first {max(durations):g} s of that law, so its P(sync) is not the full "
                 f"{scenario['duration']:g}-s scenario's")
        if back:
            text += f" (the reproduction report's <a href='{html.escape(back)}#sweep'>step sweep</a> runs that)"
        text += "."
    examples = []
    r_min = frame.radius.min()
    for g, part in frame[frame.radius == r_min].groupby("gains"):
        p = part.groupby("comm_step").synchronized.mean()
        ok = p[p == 1.0]
        if not ok.empty:
            examples.append(f"gain {html.escape(g)}: P(sync) = 1 up to h = {ok.index.max() * 1e3:g} ms")
    if examples:
        text += f" At R = {r_min:g}: {'; '.join(examples)}."
    return text + "</p>"


def _unsettled(unsettled: pd.DataFrame, frame: pd.DataFrame) -> str:
    """How many cases ended between synchronized and diverged, and what their errors did."""
    grew = unsettled[unsettled.final_e_norm > unsettled.radius]
    growing = grew[grew.final_e_norm >= grew.max_e_norm]
    durations = " s, ".join(f"{d:g}" for d in sorted(frame.duration.unique()))
    text = (f"<p>{len(unsettled):,} of {len(frame):,} cases ran to the end of their {durations} s with e_norm at or "
            "above 1e-6 but never past their limit. They count against P(sync), not for P(diverged).")
    if len(unsettled):
        text += (f" {len(grew):,} of them ended above their initial distance R: {len(growing):,} at the largest "
                 "error of their run, still growing when it stopped (diverging, too slowly to pass the limit in "
                 f"time), {len(grew) - len(growing):,} past a peak; {len(unsettled) - len(grew):,} ended below R, "
                 f"still settling. The largest final errors first (at most {UNSETTLED}).")
    return text + "</p>"


def write(dataset: str | os.PathLike[str], out: str | os.PathLike[str], back: str | None = None) -> pathlib.Path:
    """The page and its PNGs into `out`; `back`: the page to link back to (relative to `out`), if any."""
    frame, manifest = load(dataset)
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    frame["hold"] = [hold_of(r) for r in frame.to_dict("records")]
    figures.p_sync(frame, out / "p_sync.png")
    synced = frame[frame.synchronized & frame.first_below_1e6.notna()]
    figures.sync_times(synced, out / "sync_times.png")
    quantiles = synced.groupby(["gains", "step_policy", "comm_step"]).first_below_1e6
    q = quantiles.quantile([0.5, 0.9, 1.0]).unstack()
    n = quantiles.size()
    times = "".join(f"<tr><td>{html.escape(g)}</td><td>{p}</td><td>{h * 1e3:g}</td>"
                    f"<td class=num>{n[(g, p, h)]:,}</td>" + "".join(f"<td>{v:.3f}</td>" for v in row) + "</tr>"
                    for (g, p, h), row in q.iterrows())
    unsettled = (frame[~frame.synchronized & ~frame.diverged]
                 .sort_values(["final_e_norm", "id"], ascending=[False, True]))
    # The worst cases: for each gain, policy and law the divergences nearest to the master (smallest R, then
    # smallest h), then the synchronized runs that took longest.
    failed = (frame[frame.diverged].sort_values(["radius", "comm_step", "id"])
              .groupby(["gains", "step_policy", "law_kind"]).head(FAILURES_PER_GROUP))
    slow = synced.sort_values("first_below_1e6", ascending=False).head(WORST)
    name = html.escape(manifest["name"])
    title = f"Campaign {name}: how often {html.escape(manifest['campaign']['scenario_data']['name'])} synchronizes"
    back_link = f"<p><a href='{html.escape(back)}'>Back to the reproduction report</a></p>" if back else ""
    dataset_text = os.path.relpath(pathlib.Path(dataset).resolve(), out.resolve())
    contents = "".join(f"<li><a href='#{i}'>{t}</a></li>" for i, t in SECTIONS)
    page = out / "report.html"
    page.write_text(f"""<!doctype html><html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1"><title>{title}</title>
<style>{STYLE}</style></head><body>
<header id='contents'><h1>{title}</h1>{back_link}
<p>{_axes(manifest)}: {len(frame):,} cases through the {html.escape(manifest['campaign'].get('engine', 'rust'))}
master (fingerprint {manifest['fingerprint']}); the dataset is <code>{html.escape(dataset_text)}</code> beside
this page.</p>
<nav><ol>{contents}</ol></nav></header>
{_heading('summary')}
<p>Synchronized: the run did not diverge and its final e_norm is below 1e-6. Diverged: e_norm passed the case's
limit (its stop_above). Neither: it ran to its end between the two.</p>
{_summary(frame)}
{_heading('duration')}{_duration(frame, manifest, back)}
{_heading('p-sync')}<p>Each cell is the fraction of its cases that synchronized.</p>
<img src='p_sync.png' alt='P(sync) heat maps over h and R'>
{_heading('times')}<p>The first time e_norm falls below 1e-6, of the cases that synchronized: a panel per
communication step.</p><img src='sync_times.png' alt='time to synchronize per communication step'>
<table><tr><th>gain</th><th>policy</th><th>h (ms)</th><th>cases</th><th>median (s)</th><th>90%</th><th>max</th></tr>
{times}</table>
{_heading('unsettled')}{_unsettled(unsettled, frame)}
{_cases_table(unsettled.head(UNSETTLED))}
{_heading('failures')}<p>For each gain, policy and law the {FAILURES_PER_GROUP} diverged cases with the smallest R,
then the smallest h.</p>{_cases_table(failed)}
{_heading('slow')}{_cases_table(slow)}
{back_link}</body></html>
""")
    return page


def summary_line(dataset: str | os.PathLike[str]) -> str:
    frame, manifest = load(dataset)
    rates = frame.groupby(["gains", "step_policy"]).synchronized.mean()
    parts = ", ".join(f"{g} ({p}) {v:.3f}" for (g, p), v in rates.items())
    return f"campaign {manifest['name']}: {len(frame)} cases, P(sync) {parts}"
