//! The reproduction report: one self-contained HTML page (inline CSS and SVG) that states its verdict
//! first ([`verdict`]), then each gain's certificate, every run, the communication-step sweep, the step
//! policies ([`tables`]), the hold of u per order ([`taylor`]) and the figures ([`figures`], drawn by
//! [`plots`]).

pub mod figures;
pub mod format;
pub mod plots;
pub mod tables;
pub mod taylor;
pub mod verdict;

use crate::cosim::trajectory::{Row, Summary};
use crate::design::gain_file::GainFile;
use fmu_runtime::description::escape as esc;
use format::{count, ms};

/// One co-simulated run, kept thin for the figures.
pub struct RunRecord {
    pub scenario_id: String,
    pub scenario_name: String,
    pub description: String,
    pub gains: String,
    pub comm_step: f64,
    pub interface: crate::cosim::scenario::Interface,
    pub summary: Summary,
    pub stopped: Option<String>,
    pub rows: Vec<Row>,
    pub csv: String,
    pub switches_controller: bool,
}

pub struct SweepPoint {
    pub gains: String,
    pub comm_step: f64,
    pub first_below_1e6: Option<f64>,
    pub final_e_norm: f64,
    pub diverged: bool,
}

/// One run under a step policy (the steps it took), docs/held-loop.md.
pub struct PolicyRun {
    pub gains: String,
    /// Which start: the scenario's own, or the slave moved away from the master.
    pub start: String,
    pub policy: &'static str,
    pub steps: usize,
    pub shortest: f64,
    pub longest: f64,
    pub first_below_1e6: Option<f64>,
    pub final_e_norm: f64,
    pub diverged: bool,
}

pub struct Report {
    pub gains: Vec<(String, GainFile)>,
    pub runs: Vec<RunRecord>,
    pub sweep: Vec<SweepPoint>,
    pub sweep_scenario: String,
    /// Which scenario the sweep runs (its file's stem: its runs give the sweep's initial error).
    pub sweep_scenario_id: String,
    /// The step policies on S1 at the policies' base step (`policy_scenario` says which).
    pub policies: Vec<PolicyRun>,
    pub policy_scenario: String,
    pub command: String,
    pub elapsed_s: f64,
    /// The small Monte-Carlo campaign (its page is campaign/report.html): its summary, or why it did not
    /// run; None: not asked for.
    pub campaign: Option<std::result::Result<String, String>>,
    /// The hold of u per order (report/taylor.rs); None: not measured.
    pub taylor: Option<taylor::TaylorHold>,
}

fn campaign_section(campaign: &Option<std::result::Result<String, String>>) -> String {
    let how =
        "<code>.venv/bin/python -m syncfmu.campaign reproduce</code> (python/src/syncfmu/campaign/, docs/campaign.md)";
    match campaign {
        Some(Ok(summary)) => format!(
            "<p>A small campaign on Dask, {how}: {}. <a href=\"campaign/report.html\">Its page</a>: P(sync) over \
             the communication step and the initial distance, sync times, the worst cases.</p>",
            esc(summary)
        ),
        Some(Err(why)) => format!("<p>Not run: {}. Run {how}.</p>", esc(why)),
        None => "<p>Not run (<code>--no-campaign</code>).</p>".into(),
    }
}

/// What the step-policy table needs said before it shows a divergence: which gains the policies' step is
/// beyond the limit of (the sweep's first divergence, or h_sync).
fn policy_note(report: &Report) -> String {
    let Some(base) = report.policies.iter().filter(|p| p.policy == "fixed").map(|p| p.longest).reduce(f64::max) else {
        return String::new();
    };
    let mut s = String::new();
    for (name, g) in &report.gains {
        let v = verdict::Verdict::of(report, name, g);
        let limit = v.sweep_diverges_at.or(v.h_sync());
        if limit.is_some_and(|l| base >= l) {
            s.push_str(&format!(
                "<p class=note><b>{} ms is beyond the {name} gain's limit</b>: {} diverges from {} in the step sweep \
                 (h_sync {}, h* {}). There the fixed policy is expected to diverge, and the adaptive one too once the \
                 error is below attractor scale (it then takes the scenario's step): that shows the limit, it is \
                 no failure. The certified policy keeps to h* and must synchronize.</p>\n",
                ms(base),
                esc(verdict::sweep_name(report)),
                v.sweep_diverges_at.map_or("-".into(), |h| format!("{} ms", ms(h))),
                v.h_sync().map_or("-".into(), |h| format!("{} ms", ms(h))),
                v.h_star.map_or("-".into(), |(h, _)| format!("{} ms", ms(h))),
            ));
        }
    }
    s
}

fn policy_section(report: &Report) -> String {
    if report.policies.is_empty() {
        return "<p>Not run.</p>".into();
    }
    format!(
        "<p>{}: the steps each policy takes (docs/held-loop.md): <code>fixed</code> the scenario's step; \
         <code>certified</code> at every point the step h*(c) the gain file's held-loop table proves for the current \
         error level (never above the scenario's step); <code>adaptive</code> certified while ||e|| &gt; 50, then \
         the scenario's step. Only the certified policy's steps are proven, from any start in its table's level \
         sets: a fixed or adaptive run that diverges from the far start is a finding about the large-error loop, \
         not a failure (the certified runs' shortest steps show how short a proven step is there).</p>\n{}{}",
        esc(&report.policy_scenario),
        policy_note(report),
        tables::policies(report, &report.policies)
    )
}

const STYLE: &str = "\
body{font-family:sans-serif;font-size:16px;margin:1.5em auto;max-width:92em;padding:0 1em;line-height:1.45;color:#222}
h2{margin-top:2em;border-bottom:1px solid #ccc}h3{margin-top:1.5em}
a.back{font-size:75%;font-weight:normal;margin-left:1em}
table{border-collapse:collapse;margin:1em 0;font-size:90%}td,th{border:1px solid #bbb;padding:.2em .5em;text-align:left;vertical-align:top}
th{background:#f0f0f0}td.num{text-align:right}.nowrap{white-space:nowrap}code{font-size:85%;overflow-wrap:anywhere}
.ok{color:#185}.bad{color:#b00;font-weight:bold}.finding{color:#8a5a00}.limit{color:#555;font-style:italic}
table.verdict th[scope=row]{font-weight:normal;max-width:22em}table.verdict td{min-width:16em}
p.note{border-left:4px solid #8a5a00;padding-left:.7em}
nav ol{columns:2 22em}nav li{break-inside:avoid}
.figs{display:grid;grid-template-columns:repeat(auto-fill,minmax(min(100%,30em),1fr));gap:1em 1.5em;align-items:start}
.fig{margin:0}.fig>svg{display:block;box-sizing:border-box;width:100%;height:auto;border:1px solid #e4e4e4}
figcaption{margin-top:.3em}.legend{display:flex;flex-wrap:wrap;gap:.2em 1.2em;margin-top:.3em}
.key{white-space:nowrap}.key svg{vertical-align:middle;margin-right:.35em}
";

/// The sections of the page, in order: (id, title).
const SECTIONS: [(&str, &str); 9] = [
    ("verdict", "Verdict"),
    ("gains", "The gains and their certificates"),
    ("runs", "Every run"),
    ("sweep", "The communication step"),
    ("policies", "Step policies"),
    ("hold", "The hold of u"),
    ("campaign", "Monte-Carlo campaign"),
    ("figures", "Figures"),
    ("made", "How this page was made"),
];

fn contents(scenarios: &[(&str, &str)]) -> String {
    let mut s = String::from("<nav><ol>\n");
    for (id, title) in SECTIONS {
        s.push_str(&format!("<li><a href=\"#{id}\">{title}</a>"));
        if id == "figures" {
            let links: Vec<String> =
                scenarios.iter().map(|(id, name)| format!("<a href=\"#{id}\">{}</a>", esc(name))).collect();
            s.push_str(&format!(": {}", links.join(", ")));
        }
        s.push_str("</li>\n");
    }
    s + "</ol></nav>\n"
}

fn heading(id: &str) -> String {
    let title = SECTIONS.iter().find(|(i, _)| *i == id).map_or(id, |(_, t)| t);
    format!("<h2 id=\"{id}\">{title} <a class=back href=\"#contents\">contents</a></h2>\n")
}

pub fn html(report: &Report) -> String {
    let mut scenarios: Vec<(&str, &str)> =
        report.runs.iter().map(|r| (r.scenario_id.as_str(), r.scenario_name.as_str())).collect();
    scenarios.dedup();
    let mut figs = String::new();
    for (id, _) in &scenarios {
        let runs: Vec<&RunRecord> = report.runs.iter().filter(|r| r.scenario_id == *id).collect();
        figs.push_str(&figures::scenario(id, &runs));
    }
    let steps: usize = report.policies.iter().map(|p| p.steps).sum();
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>syncfmu: the paper reproduced as FMI 2.0 co-simulation</title>
<style>
{STYLE}</style></head><body>
<header id="contents">
<h1>Synchronizing switched unified chaotic systems: the paper reproduced as FMI 2.0 co-simulation</h1>
<p>Pan, Das &amp; Routh, <i>Towards a Global Controller Design for Guaranteed Synchronization of Switched Chaotic
Systems</i>, with the packaged FMUs (SwitchingLaw, two UnifiedChaoticSystem, SyncController): {runs} runs of
{scenarios} scenarios, {sweep} sweep points and {policies} step-policy runs ({steps} communication steps).</p>
{contents}</header>
{verdict_h}{verdict}
{gains_h}{certificates}
{runs_h}<p id="envelope">The certified envelope is ||e(t)||<sub>P</sub> &lt;= exp(-lambda t) ||e(0)||<sub>P</sub>
with the gain file's P, lambda the certified decay rate, or the sampled-data rate of the linear loop where
smaller (the zero-order-hold slack), checked while the bound is above 1e-8. It is proven for a continuous u only:
at long steps the held nonlinear term is outside it, so <span class=finding>exceeded</span> on a run that
synchronizes is a finding about the held loop, not a failure; <span class=bad>red</span> marks a failure only.</p>
<p id="exact-zero">A final |e| of <b>0 (exact)</b> is an exact zero in double precision: the slave's state equals
the master's bit for bit (the error fell below the smallest difference of two doubles near the state).</p>
{runs_table}
{sweep_h}<div class=figs>{sweep_figure}<div>{sweep_table}</div></div>
{policies_h}{policy}
{hold_h}{hold}
{campaign_h}{campaign}
{figures_h}{figs}
{made_h}<p>Designed by LMIs (clarabel) and checked with nalgebra; every scenario co-simulated by the Rust master on
the <code>fmi</code> crate, u held over each communication step, and continuously as model exchange. Produced by
<code>{command}</code> in {elapsed:.1} s.</p>
</body></html>
"#,
        runs = count(report.runs.len()),
        scenarios = scenarios.len(),
        sweep = count(report.sweep.len()),
        policies = count(report.policies.len()),
        steps = count(steps),
        contents = contents(&scenarios),
        verdict_h = heading("verdict"),
        verdict = verdict::section(report),
        gains_h = heading("gains"),
        certificates = tables::certificates(&report.gains),
        runs_h = heading("runs"),
        runs_table = tables::runs(&report.runs),
        sweep_h = heading("sweep"),
        sweep_figure = figures::sweep(report),
        sweep_table = tables::sweep(report),
        policies_h = heading("policies"),
        policy = policy_section(report),
        hold_h = heading("hold"),
        hold = report.taylor.as_ref().map_or("<p>Not run.</p>".into(), taylor::section),
        campaign_h = heading("campaign"),
        campaign = campaign_section(&report.campaign),
        figures_h = heading("figures"),
        made_h = heading("made"),
        command = esc(&report.command),
        elapsed = report.elapsed_s,
    )
}
