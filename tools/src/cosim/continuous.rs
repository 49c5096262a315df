//! The continuous master in Rust (docs/model-exchange.md §5), the twin of `run(..., interface="me")` in
//! python/src/syncfmu/cosim.py: the four FMUs as model exchange, one ODE for [xm, ym, zm, xs, ys, zs] whose right-hand
//! side goes through the FMUs (set time and states, read alpha, set the controller's inputs and alpha, read u,
//! set the slave's u and both plants' alpha, read both plants' derivatives), integrated by the error-controlled
//! Dormand-Prince 5(4) of fmu-plant from one output point or time event of the law to the next. u is never
//! held. At each time event every FMU goes through event mode, where alpha and enable take their new values.

use super::fmus::{Import, Set};
use super::master::{initialize, model_exchange, Fmus, Unit};
use super::scenario::Scenario;
use super::slave::{ModelExchange, Slave};
use super::trajectory::{Row, Trajectory};
use anyhow::{anyhow, Result};
use fmu_plant::ode::dopri5::{self, Tolerances};
use std::cell::RefCell;

/// The tolerances of the continuous master: tight, as for the fmpy master's DOP853 (rtol = atol = 1e-12).
pub const TOLERANCES: Tolerances = Tolerances { rel_tol: 1e-12, abs_tol: 1e-12 };

struct Loop<'a, S> {
    law: Unit<'a, S>,
    master: Unit<'a, S>,
    slave: Unit<'a, S>,
    controller: Unit<'a, S>,
    alpha: Vec<u32>,
    enable: Vec<u32>,
    plant_alpha: Vec<u32>,
    u: Vec<u32>,
    c_states: Vec<u32>,
    c_enable: Vec<u32>,
    c_out: Vec<u32>,
}

/// What the loop gives at one (t, y): alpha, enable, the controller's outputs and the state's rates.
struct Evaluation {
    alpha: f64,
    enable: bool,
    out: [f64; 7],
    rates: [f64; 6],
}

impl<'a, S: ModelExchange> Loop<'a, S> {
    fn units(&mut self) -> [&mut Unit<'a, S>; 4] {
        [&mut self.law, &mut self.master, &mut self.slave, &mut self.controller]
    }

    fn evaluate(&mut self, t: f64, y: &[f64; 6]) -> Result<Evaluation> {
        for unit in self.units() {
            unit.instance.set_time(t)?;
        }
        let (mut alpha, mut enable) = ([0.0], [false]);
        self.law.instance.get_real(&self.alpha, &mut alpha)?;
        self.law.instance.get_boolean(&self.enable, &mut enable)?;
        self.master.instance.set_states(&y[..3])?;
        self.slave.instance.set_states(&y[3..])?;
        self.master.instance.set_real(&self.plant_alpha, &alpha)?;
        self.slave.instance.set_real(&self.plant_alpha, &alpha)?;
        let inputs = [y[0], y[1], y[2], y[3], y[4], y[5], alpha[0]];
        self.controller.instance.set_real(&self.c_states, &inputs)?;
        let mut out = [0.0; 7];
        self.controller.instance.get_real(&self.c_out, &mut out)?;
        self.slave.instance.set_real(&self.u, &out[..3])?;
        let mut rates = [0.0; 6];
        self.master.instance.get_derivatives(&mut rates[..3])?;
        self.slave.instance.get_derivatives(&mut rates[3..])?;
        Ok(Evaluation { alpha: alpha[0], enable: enable[0], out, rates })
    }

    /// One event iteration of every FMU at t (in event mode); the next time event, if any.
    fn event(&mut self, t: f64) -> Result<Option<f64>> {
        let mut next: Option<f64> = None;
        for unit in self.units() {
            unit.instance.set_time(t)?;
            if let Some(at) = unit.instance.update_discrete_states()? {
                next = Some(next.map_or(at, |n| n.min(at)));
            }
        }
        let mut enable = [false];
        self.law.instance.get_boolean(&self.enable, &mut enable)?;
        self.controller.instance.set_boolean(&self.c_enable, &enable)?;
        for unit in self.units() {
            unit.instance.enter_continuous_time_mode()?;
        }
        Ok(next)
    }

    fn enter_event_mode(&mut self) -> Result<()> {
        for unit in self.units() {
            unit.instance.enter_event_mode()?;
        }
        Ok(())
    }
}

/// Runs a scenario continuously with gain k, output rows every `h` (the values right after any event at
/// that instant, as in co-simulation).
pub fn run(fmus: &Fmus, scenario: &Scenario, k: &[f64; 3], h: f64, tol: Tolerances) -> Result<Trajectory> {
    match fmus {
        Fmus::Fmi2(set) => run_loop(set, scenario, k, h, tol),
        Fmus::Fmi3(set) => run_loop(set, scenario, k, h, tol),
    }
}

/// [`run`] in one version: the loop, written once.
fn run_loop<I: Import>(
    fmus: &Set<I>,
    scenario: &Scenario,
    k: &[f64; 3],
    h: f64,
    tol: Tolerances,
) -> Result<Trajectory> {
    let n = (scenario.duration / h).round() as usize;
    let mut law = model_exchange(&fmus.law, "law")?;
    let mut master = model_exchange(&fmus.plant, "master")?;
    let mut slave = model_exchange(&fmus.plant, "slave")?;
    let mut controller = model_exchange(&fmus.controller, "controller")?;
    initialize([&mut law, &mut master, &mut slave, &mut controller], scenario, k, n as f64 * h)?;
    let mut l = Loop {
        alpha: law.vrs(&["alpha"])?,
        enable: law.vrs(&["enable"])?,
        plant_alpha: master.vrs(&["alpha"])?,
        u: slave.vrs(&["u1", "u2", "u3"])?,
        // The states and alpha (u does not depend on alpha; its output derivatives, unused here, do).
        c_states: controller.vrs(&["xm", "ym", "zm", "xs", "ys", "zs", "alpha"])?,
        c_enable: controller.vrs(&["enable"])?,
        c_out: controller.vrs(&["u1", "u2", "u3", "e1", "e2", "e3", "e_norm"])?,
        law,
        master,
        slave,
        controller,
    };
    let [m, s] = [scenario.master_ic, scenario.slave_ic];
    let mut y = [m[0], m[1], m[2], s[0], s[1], s[2]];
    let mut next_event = l.event(0.0)?;
    let tolerance = 1e-9 * scenario.duration.max(1.0);
    let mut rows = Vec::with_capacity(n + 1);
    let mut t = 0.0;
    for i in 0..=n {
        let point = i as f64 * h;
        // Integrate up to the output point, stopping at every time event on the way.
        while t < point - tolerance || next_event.is_some_and(|e| e <= t + tolerance) {
            if let Some(e) = next_event.filter(|&e| e <= t + tolerance) {
                l.enter_event_mode()?;
                next_event = l.event(e.max(t))?;
                continue;
            }
            let end = next_event.map_or(point, |e| e.min(point));
            y = integrate(&mut l, t, y, end, tol)?;
            t = end;
        }
        let v = l.evaluate(point, &y)?;
        rows.push(Row {
            time: point,
            alpha: v.alpha,
            enable: v.enable,
            master: [y[0], y[1], y[2]],
            slave: [y[3], y[4], y[5]],
            u: [v.out[0], v.out[1], v.out[2]],
            e: [v.out[3], v.out[4], v.out[5]],
            e_norm: v.out[6],
        });
    }
    for unit in l.units() {
        unit.instance.terminate()?;
    }
    Ok(Trajectory { rows, stopped: None, comm_step: h })
}

/// y(t1) from y(t0) through the FMUs. The right-hand side cannot return an error to the integrator: a
/// failed FMI call is kept and turns the rates into NaN, which ends the integration; it is reported then.
fn integrate<S: ModelExchange>(l: &mut Loop<S>, t0: f64, y0: [f64; 6], t1: f64, tol: Tolerances) -> Result<[f64; 6]> {
    let cell = RefCell::new((l, None::<anyhow::Error>));
    let f = |t: f64, y: &[f64; 6]| -> [f64; 6] {
        let mut guard = cell.borrow_mut();
        let (l, failure) = &mut *guard;
        match l.evaluate(t, y) {
            Ok(v) => v.rates,
            Err(e) => {
                failure.get_or_insert(e);
                [f64::NAN; 6]
            }
        }
    };
    let result = dopri5::integrate(f, t0, y0, t1, tol);
    let (_, failure) = cell.into_inner();
    if let Some(e) = failure {
        return Err(e);
    }
    result.map(|(y, _)| y).map_err(|e| anyhow!("integrating from t = {t0} to {t1}: {e}"))
}
