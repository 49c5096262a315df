//! A co-simulation master in Rust on the `fmi` crate (a second importer beside fmpy): the switching law, a
//! master and a slave plant and the controller, one Gauss-Seidel communication step after another, the same
//! step as python/src/syncfmu/cosim.py:
//!
//! read law, master and slave outputs at t -> set the controller's inputs (alpha included) -> read u -> set
//! the slave's u (and, for a Taylor hold, u's derivatives: hold.rs) and both plants' alpha -> doStep every
//! FMU from t to t + h.

use super::hold::{Hold, Passing};
use super::instance::CsInstance;
use super::scenario::Scenario;
use super::step_policy::{StepPolicy, StepRule};
use super::trajectory::{Row, Trajectory};
use anyhow::{anyhow, bail, Context, Result};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{Common, InstanceME};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::FmiImport;
use std::path::Path;

/// The three FMUs, unpacked once and instantiated per run.
pub struct Fmus {
    pub plant: Fmi2Import,
    pub controller: Fmi2Import,
    pub law: Fmi2Import,
}

impl Fmus {
    pub fn load(dir: &Path) -> Result<Self> {
        let open = |name: &str| -> Result<Fmi2Import> {
            let path = dir.join(format!("{name}.fmu"));
            if !path.exists() {
                bail!("{} is missing: run `cargo syncfmu package --out {}` first", path.display(), dir.display());
            }
            fmi::import::from_path::<Fmi2Import>(&path).map_err(|e| anyhow!("loading {}: {e}", path.display()))
        };
        Ok(Fmus {
            plant: open("UnifiedChaoticSystem")?,
            controller: open("SyncController")?,
            law: open("SwitchingLaw")?,
        })
    }

    /// The controller's maxOutputDerivativeOrder, as its modelDescription.xml declares it.
    pub fn declared_order(&self) -> usize {
        let cs = self.controller.model_description().co_simulation.as_ref();
        cs.and_then(|cs| cs.max_output_derivative_order).unwrap_or(0) as usize
    }

    /// The plant's canInterpolateInputs.
    pub fn plant_interpolates(&self) -> bool {
        let cs = self.plant.model_description().co_simulation.as_ref();
        cs.and_then(|cs| cs.can_interpolate_inputs).unwrap_or(false)
    }
}

/// An instance (co-simulation or model exchange) with its value references looked up by name.
pub(super) struct Unit<'a, I> {
    import: &'a Fmi2Import,
    pub(super) instance: I,
}

pub(super) fn check<T, E: std::fmt::Debug>(what: &str, name: &str, r: std::result::Result<T, E>) -> Result<T> {
    r.map_err(|e| anyhow!("{name}: {what} failed: {e:?}"))
}

impl<'a> Unit<'a, CsInstance> {
    fn new(import: &'a Fmi2Import, name: &str) -> Result<Self> {
        Ok(Unit { import, instance: CsInstance::new(import, name)? })
    }
}

/// What setting up and initializing a unit needs of its instance, for both interfaces.
pub(super) trait Setup {
    fn name(&self) -> String;
    fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Fmi2Outcome;
    fn enter_initialization_mode(&mut self) -> Fmi2Outcome;
    fn exit_initialization_mode(&mut self) -> Fmi2Outcome;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Fmi2Outcome;
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Fmi2Outcome;
    fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Fmi2Outcome;
}

type Fmi2Outcome = std::result::Result<Fmi2Res, Fmi2Error>;

impl Setup for CsInstance {
    fn name(&self) -> String {
        CsInstance::name(self).to_string()
    }
    fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Fmi2Outcome {
        CsInstance::setup_experiment(self, tolerance, start, stop)
    }
    fn enter_initialization_mode(&mut self) -> Fmi2Outcome {
        CsInstance::enter_initialization_mode(self)
    }
    fn exit_initialization_mode(&mut self) -> Fmi2Outcome {
        CsInstance::exit_initialization_mode(self)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Fmi2Outcome {
        CsInstance::set_real(self, vrs, values)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Fmi2Outcome {
        CsInstance::set_integer(self, vrs, values)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Fmi2Outcome {
        CsInstance::set_boolean(self, vrs, values)
    }
}

impl Setup for InstanceME {
    fn name(&self) -> String {
        fmi::traits::FmiInstance::name(self).to_string()
    }
    fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Fmi2Outcome {
        Common::setup_experiment(self, tolerance, start, stop)
    }
    fn enter_initialization_mode(&mut self) -> Fmi2Outcome {
        Common::enter_initialization_mode(self)
    }
    fn exit_initialization_mode(&mut self) -> Fmi2Outcome {
        Common::exit_initialization_mode(self)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Fmi2Outcome {
        Common::set_real(self, vrs, values)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Fmi2Outcome {
        Common::set_integer(self, vrs, values)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Fmi2Outcome {
        Common::set_boolean(self, vrs, values)
    }
}

impl<'a> Unit<'a, InstanceME> {
    pub(super) fn model_exchange(import: &'a Fmi2Import, name: &str) -> Result<Self> {
        let instance = import.instantiate_me(name, false, false).map_err(|e| anyhow!("instantiating {name}: {e}"))?;
        Ok(Unit { import, instance })
    }
}

/// Sets up and initializes the four units of a run (law, master, slave, controller) with the scenario's
/// start values and the gain k: the same sequence for both interfaces.
pub(super) fn initialize<I: Setup>(
    units: [&mut Unit<I>; 4],
    scenario: &Scenario,
    k: &[f64; 3],
    stop: f64,
) -> Result<()> {
    let [law, master, slave, controller] = units;
    for unit in [&mut *law, &mut *master, &mut *slave, &mut *controller] {
        let who = unit.name();
        check("fmi2SetupExperiment", &who, unit.instance.setup_experiment(None, 0.0, Some(stop)))?;
        check("fmi2EnterInitializationMode", &who, unit.instance.enter_initialization_mode())?;
    }
    for (name, value) in &scenario.law {
        law.set_start(name, value).with_context(|| format!("scenario {}: [law] {name}", scenario.id))?;
    }
    master.set_reals(&["x0", "y0", "z0"], &scenario.master_ic)?;
    slave.set_reals(&["x0", "y0", "z0"], &scenario.slave_ic)?;
    controller.set_reals(&["k1", "k2", "k3"], k)?;
    for unit in [law, master, slave, controller] {
        let who = unit.name();
        check("fmi2ExitInitializationMode", &who, unit.instance.exit_initialization_mode())?;
    }
    Ok(())
}

impl<I: Setup> Unit<'_, I> {
    pub(super) fn vr(&self, name: &str) -> Result<u32> {
        let md = self.import.model_description();
        md.model_variable_by_name(name)
            .map(|v| v.value_reference)
            .map_err(|e| anyhow!("{}: no variable {name}: {e:?}", md.model_name))
    }
    pub(super) fn vrs(&self, names: &[&str]) -> Result<Vec<u32>> {
        names.iter().map(|n| self.vr(n)).collect()
    }
    pub(super) fn name(&self) -> String {
        self.instance.name()
    }
    fn set_start(&mut self, name: &str, value: &toml::Value) -> Result<()> {
        let vr = [self.vr(name)?];
        let who = self.name();
        match value {
            toml::Value::Integer(i) => {
                let Ok(i) = i32::try_from(*i) else {
                    bail!("{who}: parameter {name} = {i} does not fit an FMI 2.0 Integer (32 bits)")
                };
                check("fmi2SetInteger", &who, self.instance.set_integer(&vr, &[i])).map(|_| ())
            }
            toml::Value::Float(x) => check("fmi2SetReal", &who, self.instance.set_real(&vr, &[*x])).map(|_| ()),
            toml::Value::Boolean(b) => {
                check("fmi2SetBoolean", &who, self.instance.set_boolean(&vr, &[*b as i32])).map(|_| ())
            }
            other => bail!("{who}: parameter {name} = {other}: only integers, floats and booleans"),
        }
    }
    pub(super) fn set_reals(&mut self, names: &[&str], values: &[f64]) -> Result<()> {
        let vrs = self.vrs(names)?;
        let who = self.name();
        check("fmi2SetReal", &who, self.instance.set_real(&vrs, values)).map(|_| ())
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
    let h = rule.base();
    let fixed = rule.policy() == StepPolicy::Fixed;
    let n = (scenario.duration / h).round() as usize;
    let mut law = Unit::new(&fmus.law, "law")?;
    let mut master = Unit::new(&fmus.plant, "master")?;
    let mut slave = Unit::new(&fmus.plant, "slave")?;
    let mut controller = Unit::new(&fmus.controller, "controller")?;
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
    let mut passing = Passing::new(hold, &c_out[..3], &u_vrs, fmus.declared_order(), fmus.plant_interpolates())?;

    let mut rows = Vec::with_capacity(n + 1);
    let mut stopped = None;
    let (mut alpha, mut enable, mut m, mut s, mut y) = ([0.0], [0], [0.0; 3], [0.0; 3], [0.0; 7]);
    let mut t = 0.0;
    for i in 0.. {
        if fixed {
            t = i as f64 * h;
        }
        check("fmi2GetReal", "law", law.instance.get_real(&alpha_vr, &mut alpha))?;
        check("fmi2GetBoolean", "law", law.instance.get_boolean(&enable_vr, &mut enable))?;
        check("fmi2GetReal", "master", master.instance.get_real(&state_vrs, &mut m))?;
        check("fmi2GetReal", "slave", slave.instance.get_real(&state_vrs, &mut s))?;
        let states = [m[0], m[1], m[2], s[0], s[1], s[2]];
        check("fmi2SetReal", "controller", controller.instance.set_real(&c_states, &states))?;
        check("fmi2SetBoolean", "controller", controller.instance.set_boolean(&c_enable, &enable))?;
        check("fmi2SetReal", "controller", controller.instance.set_real(&c_alpha, &alpha))?;
        check("fmi2GetReal", "controller", controller.instance.get_real(&c_out, &mut y))?;
        let row = Row {
            time: t,
            alpha: alpha[0],
            enable: enable[0] != 0,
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
        check("fmi2SetReal", "slave", slave.instance.set_real(&u_vrs, &y[..3]))?;
        passing.pass(&mut controller.instance, &mut slave.instance)?;
        check("fmi2SetReal", "master", master.instance.set_real(&plant_alpha, &alpha))?;
        check("fmi2SetReal", "slave", slave.instance.set_real(&plant_alpha, &alpha))?;
        let mut failed = None;
        for unit in [&mut law, &mut master, &mut slave, &mut controller] {
            if let Err(e) = unit.instance.do_step(t, step, true) {
                failed = Some(format!("{}: fmi2DoStep at t = {t} failed: {e:?}", unit.name()));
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
