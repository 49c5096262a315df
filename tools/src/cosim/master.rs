//! A co-simulation master in Rust on the `fmi` crate (a second importer beside fmpy), for FMI 2.0 and FMI
//! 3.0 alike (fmus.rs loads either, slave.rs drives either): the switching law, a master and a slave plant
//! and the controller, one Gauss-Seidel communication step after another, the same step as
//! python/src/syncfmu/cosim.py:
//!
//! read law, master and slave outputs at t -> set the controller's inputs (alpha included) -> read u -> set
//! the slave's u (and, for a Taylor hold, u's derivatives: hold.rs; FMI 2.0 only) and both plants' alpha ->
//! doStep every FMU from t to t + h.

pub use super::fmus::Fmus;
use super::fmus::{Import, Loaded, Set};
use super::hold::{Hold, Passing};
use super::scenario::Scenario;
use super::slave::{CoSimulation as _, Slave};
use super::step_policy::{StepPolicy, StepRule};
use super::trajectory::{Row, Trajectory};
use anyhow::{anyhow, bail, Context, Result};
use std::collections::BTreeMap;

/// An instance (either interface, either version) with its value references by name.
pub(super) struct Unit<'a, S> {
    vrs: &'a BTreeMap<String, u32>,
    model: &'a str,
    pub(super) instance: S,
}

impl<'a, S: Slave> Unit<'a, S> {
    fn new<I: Import>(fmu: &'a Loaded<I>, instance: S) -> Self {
        Unit { vrs: &fmu.vrs, model: fmu.import.model_name(), instance }
    }
}

/// A co-simulation instance of the FMU named `name`.
fn co_simulation<'a, I: Import>(fmu: &'a Loaded<I>, name: &str) -> Result<Unit<'a, I::Cs>> {
    Ok(Unit::new(fmu, fmu.import.co_simulation(name)?))
}

/// A model exchange instance of the FMU named `name`.
pub(super) fn model_exchange<'a, I: Import>(fmu: &'a Loaded<I>, name: &str) -> Result<Unit<'a, I::Me>> {
    Ok(Unit::new(fmu, fmu.import.model_exchange(name)?))
}

/// Sets up and initializes the four units of a run (law, master, slave, controller) with the scenario's
/// start values and the gain k: the same sequence for both interfaces and both versions.
pub(super) fn initialize<S: Slave>(
    units: [&mut Unit<S>; 4],
    scenario: &Scenario,
    k: &[f64; 3],
    stop: f64,
) -> Result<()> {
    let [law, master, slave, controller] = units;
    for unit in [&mut *law, &mut *master, &mut *slave, &mut *controller] {
        unit.instance.enter_initialization(stop)?;
    }
    for (name, value) in &scenario.law {
        law.set_start(name, value).with_context(|| format!("scenario {}: [law] {name}", scenario.id))?;
    }
    master.set_reals(&["x0", "y0", "z0"], &scenario.master_ic)?;
    slave.set_reals(&["x0", "y0", "z0"], &scenario.slave_ic)?;
    controller.set_reals(&["k1", "k2", "k3"], k)?;
    for unit in [law, master, slave, controller] {
        unit.instance.exit_initialization()?;
    }
    Ok(())
}

impl<S: Slave> Unit<'_, S> {
    pub(super) fn vr(&self, name: &str) -> Result<u32> {
        self.vrs.get(name).copied().ok_or_else(|| anyhow!("{}: no variable {name}", self.model))
    }
    pub(super) fn vrs(&self, names: &[&str]) -> Result<Vec<u32>> {
        names.iter().map(|n| self.vr(n)).collect()
    }
    pub(super) fn name(&self) -> String {
        self.instance.name().to_string()
    }
    fn set_start(&mut self, name: &str, value: &toml::Value) -> Result<()> {
        let vr = [self.vr(name)?];
        match value {
            toml::Value::Integer(i) => {
                let Ok(i) = i32::try_from(*i) else {
                    bail!("{}: parameter {name} = {i} does not fit {}", self.name(), self.instance.integer_type())
                };
                self.instance.set_integer(&vr, &[i])
            }
            toml::Value::Float(x) => self.instance.set_real(&vr, &[*x]),
            toml::Value::Boolean(b) => self.instance.set_boolean(&vr, &[*b]),
            other => bail!("{}: parameter {name} = {other}: only integers, floats and booleans", self.name()),
        }
    }
    pub(super) fn set_reals(&mut self, names: &[&str], values: &[f64]) -> Result<()> {
        let vrs = self.vrs(names)?;
        self.instance.set_real(&vrs, values)
    }
}

/// Runs a scenario with gain k and communication step h. A step that fails (a diverging loop makes the
/// slave's state overflow: fmi2Discard) ends the run; the rows up to it are returned.
pub fn run(fmus: &Fmus, scenario: &Scenario, k: &[f64; 3], h: f64) -> Result<Trajectory> {
    run_until(fmus, scenario, k, h, None)
}

/// As [`run`], and stops early once e_norm exceeds `diverged_above` (the loop has clearly diverged).
pub fn run_until(
    fmus: &Fmus,
    scenario: &Scenario,
    k: &[f64; 3],
    h: f64,
    diverged_above: Option<f64>,
) -> Result<Trajectory> {
    let rule = StepRule::new(StepPolicy::Fixed, h, None)?;
    run_with(fmus, scenario, k, &rule, Hold::default(), diverged_above)
}

/// As [`run_until`], each step's length chosen by `rule` (at most the scenario's step; the last one ends
/// at the duration) and u passed over each step as `hold` says. With the fixed policy t_i = i h, as before.
pub fn run_with(
    fmus: &Fmus,
    scenario: &Scenario,
    k: &[f64; 3],
    rule: &StepRule,
    hold: Hold,
    diverged_above: Option<f64>,
) -> Result<Trajectory> {
    run_observed(fmus, scenario, k, rule, hold, diverged_above, &mut |_| {})
}

/// As [`run_with`], and hands each row to `on_row` as soon as it is taken (a CSV written while the run goes
/// on: `simulate`).
pub fn run_observed(
    fmus: &Fmus,
    scenario: &Scenario,
    k: &[f64; 3],
    rule: &StepRule,
    hold: Hold,
    diverged_above: Option<f64>,
    on_row: &mut dyn FnMut(&Row),
) -> Result<Trajectory> {
    match fmus {
        Fmus::Fmi2(set) => run_loop(set, scenario, k, rule, hold, diverged_above, on_row),
        Fmus::Fmi3(set) => run_loop(set, scenario, k, rule, hold, diverged_above, on_row),
    }
}

/// [`run_observed`] in one version: the loop, written once.
fn run_loop<I: Import>(
    fmus: &Set<I>,
    scenario: &Scenario,
    k: &[f64; 3],
    rule: &StepRule,
    hold: Hold,
    diverged_above: Option<f64>,
    on_row: &mut dyn FnMut(&Row),
) -> Result<Trajectory> {
    let h = rule.base();
    let fixed = rule.policy() == StepPolicy::Fixed;
    let n = (scenario.duration / h).round() as usize;
    let mut law = co_simulation(&fmus.law, "law")?;
    let mut master = co_simulation(&fmus.plant, "master")?;
    let mut slave = co_simulation(&fmus.plant, "slave")?;
    let mut controller = co_simulation(&fmus.controller, "controller")?;
    let stop = if fixed { n as f64 * h } else { scenario.duration };
    initialize([&mut law, &mut master, &mut slave, &mut controller], scenario, k, stop)?;

    let (alpha_vr, enable_vr) = (law.vrs(&["alpha"])?, law.vrs(&["enable"])?);
    let state_vrs = master.vrs(&["x", "y", "z"])?;
    let u_vrs = slave.vrs(&["u1", "u2", "u3"])?;
    let plant_alpha = master.vrs(&["alpha"])?;
    let c_states = controller.vrs(&["xm", "ym", "zm", "xs", "ys", "zs"])?;
    let c_enable = controller.vrs(&["enable"])?;
    let c_alpha = controller.vrs(&["alpha"])?;
    let c_out = controller.vrs(&["u1", "u2", "u3", "e1", "e2", "e3", "e_norm"])?;
    let (declared, interpolates) = (fmus.controller.import.declared_order(), fmus.plant.import.interpolates_inputs());
    let mut passing = Passing::new(hold, &c_out[..3], &u_vrs, declared, interpolates)?;

    let mut rows = Vec::with_capacity(n + 1);
    let mut stopped = None;
    let (mut alpha, mut enable, mut m, mut s, mut y) = ([0.0], [false], [0.0; 3], [0.0; 3], [0.0; 7]);
    let mut t = 0.0;
    for i in 0.. {
        if fixed {
            t = i as f64 * h;
        }
        law.instance.get_real(&alpha_vr, &mut alpha)?;
        law.instance.get_boolean(&enable_vr, &mut enable)?;
        master.instance.get_real(&state_vrs, &mut m)?;
        slave.instance.get_real(&state_vrs, &mut s)?;
        let states = [m[0], m[1], m[2], s[0], s[1], s[2]];
        controller.instance.set_real(&c_states, &states)?;
        controller.instance.set_boolean(&c_enable, &enable)?;
        controller.instance.set_real(&c_alpha, &alpha)?;
        controller.instance.get_real(&c_out, &mut y)?;
        let row = Row {
            time: t,
            alpha: alpha[0],
            enable: enable[0],
            master: m,
            slave: s,
            u: [y[0], y[1], y[2]],
            e: [y[3], y[4], y[5]],
            e_norm: y[6],
        };
        on_row(&row);
        rows.push(row);
        if (fixed && i == n) || (!fixed && t >= stop * (1.0 - 1e-12)) {
            break;
        }
        let step = if fixed { h } else { rule.step(&[y[3], y[4], y[5]], y[6]).min(stop - t) };
        if diverged_above.is_some_and(|limit| y[6].is_nan() || y[6] > limit) {
            stopped = Some(format!("e_norm = {:.3e} at t = {t}: diverged", y[6]));
            break;
        }
        slave.instance.set_real(&u_vrs, &y[..3])?;
        passing.pass(&mut controller.instance, &mut slave.instance)?;
        master.instance.set_real(&plant_alpha, &alpha)?;
        slave.instance.set_real(&plant_alpha, &alpha)?;
        let mut failed = None;
        for unit in [&mut law, &mut master, &mut slave, &mut controller] {
            if let Err(e) = unit.instance.do_step(t, step) {
                failed = Some(e.to_string());
                break;
            }
        }
        if failed.is_some() {
            stopped = failed;
            break;
        }
        t += step;
    }
    Ok(Trajectory { rows, stopped, comm_step: h })
}
