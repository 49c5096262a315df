//! The batch mode: many cases in one process, the FMUs unpacked and loaded once, one summary row per case,
//! written as a Parquet file (docs/campaign.md).
//!
//! A case file is JSON: `{"cases": [{"id": 0, "seed": 1, "scenario": "s1", "gains": "default",
//! "comm_step": 0.02, "slave_ic": [25.0, -5.0, 15.0], "law": {"seed": 1}, "fmi": 3}, ...]}`. Every field but
//! `scenario` may be left out (the scenario's own value, or the defaults below; `fmi` 2, the FMI version of
//! the FMUs the case runs). Each case runs through
//! [`master::run_with`], the same code as `syncfmu simulate`, with fresh instances and the case's step
//! policy.
//!
//! A case may instead bring its run (`recorded`): the communication points another master computed (the
//! fmpy engine of a campaign, python/src/syncfmu/campaign/engine.py). Its row is then computed from those points by the
//! same code, so both engines' rows have one schema and one definition of every figure.

use super::case::{diverged_above, Outcome, Overrides};
use super::fmus::Versions;
use super::hold::Hold;
use super::master;
use super::scenario::Scenario;
use super::step_policy::{StepPolicy, StepRule};
use super::trajectory::{self, Row, Trajectory, FIELDS};
use crate::design::gain_file::GainFile;
use crate::models::Fmi;
use anyhow::{anyhow, bail, Context, Result};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

// The rows' columns and their Parquet file.
mod rows;
pub use rows::write_parquet;

#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    pub cases: Vec<Case>,
}

/// One case: the scenario (a name of tests/scenarios/ or a file) and what replaces its values.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// The case's number in its campaign (default: its index in the file).
    #[serde(default)]
    pub id: Option<u64>,
    /// The seed the campaign drew the case's values from; recorded, not used by the master.
    #[serde(default)]
    pub seed: i64,
    pub scenario: String,
    /// A gain file's name (tools/gains/) or path; default: the scenario's.
    #[serde(default)]
    pub gains: Option<String>,
    /// Communication step (s); default: the scenario's.
    #[serde(default)]
    pub comm_step: Option<f64>,
    /// How the master chooses each step (tools/src/cosim/step_policy.rs); default: the scenario's.
    #[serde(default)]
    pub step_policy: Option<StepPolicy>,
    /// How u is passed over a step (tools/src/cosim/hold.rs): an order p (0, the default: held) or
    /// "omsimulator".
    #[serde(default)]
    pub hold_order: Hold,
    /// The run stops once e_norm passes this (it has diverged); default [`diverged_above`] of its states.
    #[serde(default)]
    pub stop_above: Option<f64>,
    // What replaces the scenario's values: the fields of [`Overrides`] (serde's flatten would lose the
    // path of a bad field and cannot refuse unknown ones).
    #[serde(default)]
    pub master_ic: Option<Vec<f64>>,
    #[serde(default)]
    pub slave_ic: Option<Vec<f64>>,
    #[serde(default)]
    pub law: toml::Table,
    #[serde(default)]
    pub duration: Option<f64>,
    /// The FMI version of the FMUs the case runs: 2 (default) or 3.
    #[serde(default)]
    pub fmi: Option<u8>,
    /// The case's run made by another master: its points are read, not simulated.
    #[serde(default)]
    pub recorded: Option<RecordedRun>,
}

/// A run another master made of a case: its communication points as raw little-endian f64, one row of the
/// 16 [`FIELDS`] after another (numpy's `tofile` of syncfmu.run's result), why it stopped early (in the
/// words of [`master::run_with`]), and its wall time.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordedRun {
    pub points: std::path::PathBuf,
    #[serde(default)]
    pub stopped: Option<String>,
    pub wall_time_s: f64,
}

impl RecordedRun {
    fn read(&self, comm_step: f64) -> Result<Trajectory> {
        let bytes = std::fs::read(&self.points).with_context(|| format!("reading {}", self.points.display()))?;
        let width = FIELDS.len() * 8;
        if bytes.is_empty() || bytes.len() % width != 0 {
            bail!(
                "{}: {} bytes is not a whole number of rows of {} f64",
                self.points.display(),
                bytes.len(),
                FIELDS.len()
            );
        }
        let rows = bytes
            .chunks_exact(width)
            .map(|chunk| {
                let v: Vec<f64> = chunk.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().unwrap())).collect();
                Row {
                    time: v[0],
                    alpha: v[1],
                    enable: v[2] != 0.0,
                    master: [v[3], v[4], v[5]],
                    slave: [v[6], v[7], v[8]],
                    u: [v[9], v[10], v[11]],
                    e: [v[12], v[13], v[14]],
                    e_norm: v[15],
                }
            })
            .collect();
        Ok(Trajectory { rows, stopped: self.stopped.clone(), comm_step })
    }
}

impl Case {
    pub fn overrides(&self) -> Overrides {
        Overrides {
            master_ic: self.master_ic.clone(),
            slave_ic: self.slave_ic.clone(),
            law: self.law.iter().map(|(k, v)| (k.clone(), v.clone())).collect(),
            duration: self.duration,
        }
    }
}

impl CaseFile {
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).with_context(|| format!("reading case file {}", path.display()))?;
        let file: CaseFile = serde_path_to_error::deserialize(&mut serde_json::Deserializer::from_str(&text))
            .map_err(|e| anyhow!("case file {}: field \"{}\": {}", path.display(), e.path(), e.inner()))?;
        for (i, case) in file.cases.iter().enumerate() {
            for (field, value) in [("comm_step", case.comm_step), ("stop_above", case.stop_above)] {
                if let Some(v) = value.filter(|v| !(v.is_finite() && *v > 0.0)) {
                    bail!("case file {}: field \"cases[{i}].{field}\" = {v} must be a positive number", path.display());
                }
            }
            if let Some(v) = case.fmi.filter(|v| Fmi::parse(&v.to_string()).is_err()) {
                bail!("case file {}: field \"cases[{i}].fmi\" = {v} must be 2 or 3", path.display());
            }
        }
        Ok(file)
    }
}

/// A case made concrete: its scenario with the replacements applied, its gain and step.
pub struct ResolvedCase<'a> {
    pub id: u64,
    pub seed: i64,
    pub scenario: Scenario,
    pub gain_label: String,
    /// The gain as the case (or its scenario) names it: a name of tools/gains/ or a path.
    pub gain_name: String,
    pub gain: Arc<GainFile>,
    pub comm_step: f64,
    /// The step rule of the case's policy at its step (the gain's h*(c) table for certified and adaptive).
    pub rule: StepRule,
    pub hold: Hold,
    pub stop_above: f64,
    /// The certified envelope's rate at this gain and step (computed once per pair: ~2 ms each).
    pub envelope_rate: f64,
    /// The law values the case replaced, as JSON (to rerun it).
    pub law_overrides: String,
    /// The FMI version of the FMUs it runs.
    pub fmi: Fmi,
    pub recorded: Option<&'a RecordedRun>,
}

/// Resolves every case before any runs, so a bad case fails the batch at once, naming it. Scenarios and
/// gain files are read once each.
pub fn resolve(file: &CaseFile) -> Result<Vec<ResolvedCase<'_>>> {
    let mut scenarios: HashMap<String, Scenario> = HashMap::new();
    let mut gains: HashMap<String, (String, Arc<GainFile>)> = HashMap::new();
    let mut rates: HashMap<(String, u64), f64> = HashMap::new();
    let mut out = Vec::with_capacity(file.cases.len());
    for (i, case) in file.cases.iter().enumerate() {
        let what = format!("cases[{i}]");
        if !scenarios.contains_key(&case.scenario) {
            let s = Scenario::find(&case.scenario).with_context(|| format!("{what}.scenario"))?;
            scenarios.insert(case.scenario.clone(), s);
        }
        let base = &scenarios[&case.scenario];
        let gain_name = case.gains.clone().unwrap_or_else(|| base.gains.clone());
        if !gains.contains_key(&gain_name) {
            let (label, g) = GainFile::find(&gain_name).with_context(|| format!("{what}.gains"))?;
            gains.insert(gain_name.clone(), (label, Arc::new(g)));
        }
        let (gain_label, gain) = gains[&gain_name].clone();
        let scenario = case.overrides().apply(base, &what)?;
        let law_overrides = serde_json::to_string(&case.law)?;
        let comm_step = case.comm_step.unwrap_or(scenario.comm_step);
        let envelope_rate = *rates.entry((gain_name.clone(), comm_step.to_bits())).or_insert_with(|| {
            trajectory::envelope_rate(&gain.k, &gain.p_matrix(), gain.certificate.decay_rate, comm_step)
        });
        let stop_above = case.stop_above.unwrap_or_else(|| diverged_above(&scenario.master_ic, &scenario.slave_ic));
        if case.recorded.is_some() && case.hold_order == Hold::DeclaredOrderAlone {
            bail!(
                "{what}.hold_order = \"{}\" is the Rust master's imitation of OMSimulator: a recorded run cannot have it",
                Hold::OMSIMULATOR
            );
        }
        let policy = case.step_policy.unwrap_or(scenario.step_policy);
        let rule = StepRule::new(policy, comm_step, gain.sampled_certificate.as_ref()).map_err(|e| {
            anyhow!(
                "{what}.step_policy = \"{}\": gain file {gain_name}: field \"sampled_certificate\": {e}",
                policy.name()
            )
        })?;
        out.push(ResolvedCase {
            id: case.id.unwrap_or(i as u64),
            seed: case.seed,
            comm_step,
            envelope_rate,
            scenario,
            gain_label,
            gain_name,
            gain,
            rule,
            hold: case.hold_order,
            stop_above,
            law_overrides,
            fmi: case.fmi.map_or(Fmi::V2, |v| Fmi::parse(&v.to_string()).expect("checked on reading")),
            recorded: case.recorded.as_ref(),
        });
    }
    Ok(out)
}

/// One row of a batch.
pub struct CaseRow<'a> {
    pub case: &'a ResolvedCase<'a>,
    pub outcome: Outcome,
    pub wall_time_s: f64,
    /// The highest derivative order passed (the declared one for OMSimulator's hold, from the FMUs run).
    pub hold_order: usize,
}

/// Runs one case through the master under its step policy, on the FMUs of its FMI version (or reads its
/// recorded run).
pub fn run_case<'a>(fmus: &Versions, case: &'a ResolvedCase<'a>) -> Result<CaseRow<'a>> {
    let started = std::time::Instant::now();
    let (trajectory, wall_time_s, declared) = match case.recorded {
        Some(run) => (run.read(case.comm_step)?, run.wall_time_s, 0),
        None => {
            let fmus = fmus
                .get(case.fmi)
                .ok_or_else(|| anyhow!("case {}: no FMI {} FMUs loaded to run it", case.id, case.fmi.number()))?;
            let (scenario, k, rule, stop) = (&case.scenario, &case.gain.k, &case.rule, Some(case.stop_above));
            let t = master::run_with(fmus, scenario, k, rule, case.hold, stop)?;
            (t, started.elapsed().as_secs_f64(), fmus.declared_order())
        }
    };
    let outcome = Outcome::of(&trajectory, &case.gain, case.envelope_rate, case.scenario.switches_controller());
    Ok(CaseRow { case, outcome, wall_time_s, hold_order: case.hold.order(declared) })
}

/// A case as the master runs it, every value resolved: what another master needs to run the same case
/// (`syncfmu batch --plan`).
#[derive(serde::Serialize)]
pub struct PlannedCase {
    pub id: u64,
    pub scenario: String,
    /// The gain file's name (tools/gains/) or path, as the case gave it.
    pub gains: String,
    pub comm_step: f64,
    pub step_policy: &'static str,
    pub hold_order: Hold,
    pub stop_above: f64,
    pub duration: f64,
    pub master_ic: [f64; 3],
    pub slave_ic: [f64; 3],
    /// The whole law table, the scenario's values with the case's replacements.
    pub law: toml::Table,
    /// The FMI version of the FMUs to run.
    pub fmi: u8,
}

impl ResolvedCase<'_> {
    pub fn plan(&self) -> PlannedCase {
        PlannedCase {
            id: self.id,
            scenario: self.scenario.id.clone(),
            gains: self.gain_name.clone(),
            comm_step: self.comm_step,
            step_policy: self.rule.policy().name(),
            hold_order: self.hold,
            stop_above: self.stop_above,
            duration: self.scenario.duration,
            master_ic: self.scenario.master_ic,
            slave_ic: self.scenario.slave_ic,
            law: self.scenario.law.clone(),
            fmi: self.fmi.number(),
        }
    }
}
