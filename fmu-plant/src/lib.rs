//! `UnifiedChaoticSystem`: one unified chaotic system as an FMI 2.0 FMU for co-simulation (the FMU
//! integrates) and model exchange (x, y, z are continuous states, the importer integrates). One instance
//! is the master of a synchronization pair, another the slave (driven by u1..u3).
//!
//! The equations are in [`physics`], the integrators in [`ode`]; this file is the variable table and
//! the step that joins them.

pub mod ode;
pub mod physics;

use fmu_runtime::model::{Derivatives, InputDerivatives};
use fmu_runtime::{variables, Model, ModelInfo, StepFailure, Values, Variable};
use ode::dopri5::Tolerances;
use ode::input::{self, InputPolynomial, Solver};

variables! {
    /// The plant's variables; the discriminant is the value reference.
    pub enum Var {
        Alpha => Variable::real("alpha").input(0.0).range(0.0, 1.0).unit("1")
            .describe("Key parameter: Lorenz family below 0.8, Lü at 0.8, Chen family above"),
        U1 => Variable::real("u1").input(0.0).describe("Control added to dx/dt"),
        U2 => Variable::real("u2").input(0.0).describe("Control added to dy/dt"),
        U3 => Variable::real("u3").input(0.0).describe("Control added to dz/dt"),
        X0 => Variable::real("x0").parameter(15.0).describe("Initial value of x"),
        Y0 => Variable::real("y0").parameter(20.0).describe("Initial value of y"),
        Z0 => Variable::real("z0").parameter(10.0).describe("Initial value of z"),
        X => Variable::real("x").output(&[], &[Var::X0]).describe("State x"),
        Y => Variable::real("y").output(&[], &[Var::Y0]).describe("State y"),
        Z => Variable::real("z").output(&[], &[Var::Z0]).describe("State z"),
        Solver => Variable::integer("solver").parameter(0.0).range(0.0, 1.0)
            .describe("0: error-controlled Dormand-Prince 5(4) (default); 1: classic RK4 with substeps of fixed_step"),
        RelTol => Variable::real("rel_tol").parameter(1e-11).range(1e-14, 1e-2)
            .describe("Relative tolerance of the adaptive solver"),
        AbsTol => Variable::real("abs_tol").parameter(1e-12).range(1e-16, 1.0)
            .describe("Absolute tolerance of the adaptive solver"),
        FixedStep => Variable::real("fixed_step").parameter(1e-3).range(1e-9, 1.0).unit("s")
            .describe("RK4 substep; the last substep of a communication step is shortened to end at t+h"),
        DerX => Variable::real("der(x)")
            .derivative(Var::X, &[Var::Alpha, Var::U1, Var::X, Var::Y], &[Var::Alpha, Var::U1, Var::X0, Var::Y0])
            .describe("dx/dt (model exchange)"),
        DerY => Variable::real("der(y)")
            .derivative(
                Var::Y,
                &[Var::Alpha, Var::U2, Var::X, Var::Y, Var::Z],
                &[Var::Alpha, Var::U2, Var::X0, Var::Y0, Var::Z0],
            )
            .describe("dy/dt (model exchange)"),
        DerZ => Variable::real("der(z)")
            .derivative(
                Var::Z,
                &[Var::Alpha, Var::U3, Var::X, Var::Y, Var::Z],
                &[Var::Alpha, Var::U3, Var::X0, Var::Y0, Var::Z0],
            )
            .describe("dz/dt (model exchange)"),
    }
}

pub struct UnifiedChaoticSystem;

const STATE: [Var; 3] = [Var::X, Var::Y, Var::Z];
const INITIAL: [Var; 3] = [Var::X0, Var::Y0, Var::Z0];
const CONTROL: [Var; 3] = [Var::U1, Var::U2, Var::U3];
const DERIVATIVE: [Var; 3] = [Var::DerX, Var::DerY, Var::DerZ];

fn read(v: &Values<Var>, vars: [Var; 3]) -> [f64; 3] {
    vars.map(|var| v.real(var))
}

/// The step with u as this polynomial, alpha held, by the integrator the parameters choose; the state
/// is written only once the integrator succeeded.
fn step(v: &mut Values<Var>, t: f64, h: f64, u: InputPolynomial) -> Result<(), StepFailure> {
    let solver = match v.integer(Var::Solver) {
        1 => Solver::Rk4 { substep: v.real(Var::FixedStep) },
        _ => Solver::DormandPrince(Tolerances { rel_tol: v.real(Var::RelTol), abs_tol: v.real(Var::AbsTol) }),
    };
    let x =
        input::step(solver, v.real(Var::Alpha), read(v, STATE), t, h, &u).map_err(|e| StepFailure(e.to_string()))?;
    for (state, value) in STATE.into_iter().zip(x) {
        v.set_real(state, value);
    }
    Ok(())
}

impl Model for UnifiedChaoticSystem {
    type Var = Var;
    const INFO: ModelInfo = ModelInfo {
        identifier: "UnifiedChaoticSystem",
        description: "Unified chaotic system (Lorenz / Lü / Chen family) with additive control inputs",
        documentation_html: include_str!("documentation.html"),
        default_stop_time: fmu_runtime::model::PAPER_STOP_TIME,
        default_step_size: fmu_runtime::model::PAPER_STEP_SIZE,
    };
    /// The importer's tolerance (fmi2SetupExperiment) is the adaptive solver's relative tolerance.
    const TOLERANCE: Option<Var> = Some(Var::RelTol);
    /// The Jacobian of the derivatives is analytic (physics::jacobian).
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    fn initialize(v: &mut Values<Var>, _t: f64) {
        for (state, initial) in STATE.into_iter().zip(INITIAL) {
            v.set_real(state, v.real(initial));
        }
    }

    /// The step integrates into a local state and writes it only after the integrator succeeded.
    const STEP_WRITES_ONLY_ON_SUCCESS: bool = true;

    /// The derivatives of the states at the current inputs (model exchange reads them; in co-simulation
    /// they are the rates at the communication point).
    fn evaluate(v: &mut Values<Var>, _t: f64) {
        let rates = physics::derivatives(v.real(Var::Alpha), &read(v, STATE), &read(v, CONTROL));
        for (derivative, rate) in DERIVATIVE.into_iter().zip(rates) {
            v.set_real(derivative, rate);
        }
    }

    /// With no input derivatives set: u held over the step (zero-order hold).
    fn do_step(v: &mut Values<Var>, t: f64, h: f64) -> Result<(), StepFailure> {
        step(v, t, h, InputPolynomial::held(read(v, CONTROL)))
    }

    /// canInterpolateInputs: u1..u3 take derivatives up to the controller's order; alpha takes them too (an
    /// importer that interpolates every continuous input is not refused) and is held all the same, as the
    /// controller's derivatives assume (ode/input.rs says why).
    const INPUT_DERIVATIVES: Derivatives<Var> =
        Derivatives { max_order: input::MAX_INPUT_ORDER, variables: &[Var::U1, Var::U2, Var::U3, Var::Alpha] };

    /// u over the step as the Taylor polynomial of the derivatives set for it, up to the highest order
    /// set (the coefficients above it are 0): with none set, the held step, bit for bit.
    fn do_step_with_derivatives(
        v: &mut Values<Var>,
        t: f64,
        h: f64,
        derivatives: &InputDerivatives<Var>,
    ) -> Result<(), StepFailure> {
        let order = derivatives.highest_order(&CONTROL);
        let mut rows = [[0.0; 3]; input::MAX_INPUT_ORDER];
        for (j, row) in rows.iter_mut().enumerate().take(order) {
            *row = CONTROL.map(|u| derivatives.value(u, j + 1));
        }
        let u = InputPolynomial::from_derivatives(read(v, CONTROL), &rows[..order]).expect("declared orders only");
        step(v, t, h, u)
    }

    /// Derivatives with respect to states, controls and alpha; the states (outputs) with respect to
    /// themselves. Everything else is zero: no output depends on an input directly. During
    /// initialization (the only time the runtime asks about a parameter) the states are x0, y0, z0, so a
    /// partial with respect to one of those is the one with respect to its state.
    fn partial_derivative(v: &Values<Var>, unknown: Var, known: Var) -> Option<f64> {
        let known = INITIAL.iter().position(|&p| p == known).map_or(known, |i| STATE[i]);
        let column = |vars: [Var; 3]| vars.iter().position(|&k| k == known);
        let alpha = v.real(Var::Alpha);
        if let Some(row) = DERIVATIVE.iter().position(|&d| d == unknown) {
            return Some(if let Some(col) = column(STATE) {
                physics::jacobian(alpha, &read(v, STATE))[row][col]
            } else if let Some(col) = column(CONTROL) {
                if row == col {
                    1.0
                } else {
                    0.0
                }
            } else if known == Var::Alpha {
                physics::d_dalpha(&read(v, STATE))[row]
            } else {
                return None;
            });
        }
        let row = STATE.iter().position(|&s| s == unknown)?;
        Some(if column(STATE) == Some(row) { 1.0 } else { 0.0 })
    }
}

#[cfg(feature = "fmi-export")]
fmu_runtime::export_fmi2!(crate::UnifiedChaoticSystem);
#[cfg(feature = "fmi-export")]
fmu_runtime::export_fmi3!(crate::UnifiedChaoticSystem);
