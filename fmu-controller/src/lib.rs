//! `SyncController`: the paper's synchronizing state feedback as an FMI 2.0 co-simulation FMU. Stateless:
//! its outputs follow its inputs at once (direct feedthrough). The law is in [`law`], u's time derivatives
//! along the continuous closed loop (fmi2GetRealOutputDerivatives, for a Taylor hold) in [`jet`]; this
//! file is the variable table and its evaluation.

pub mod jet;
pub mod law;

/// The gain baked in at build time (build.rs), and the declared maxOutputDerivativeOrder if not the jet's.
pub mod gains {
    include!(concat!(env!("OUT_DIR"), "/gains.rs"));
}

/// maxOutputDerivativeOrder: the jet's [`jet::MAX_ORDER`], or a lower order the packager chose (an importer
/// that passes the declared order alone, OMSimulator's `--inputExtrapolation`, gets a correct hold only at
/// order 1: docs/taylor-hold.md, "Other importers").
pub const DECLARED_ORDER: usize = match gains::DECLARED_OUTPUT_DERIVATIVE_ORDER {
    Some(p) => p,
    None => jet::MAX_ORDER,
};
const _: () = assert!(DECLARED_ORDER <= jet::MAX_ORDER, "the declared order is above the jet's MAX_ORDER");

use fmu_runtime::model::{Derivatives, Requests};
use fmu_runtime::{variables, Model, ModelInfo, StepFailure, Values, Variable};

const STATES: &[Var] = &[Var::Xm, Var::Ym, Var::Zm, Var::Xs, Var::Ys, Var::Zs];
/// u's value does not depend on alpha, its derivatives do (the closed loop's rates): alpha is listed so
/// that an importer that orders its connections by these dependencies (OMSimulator) sets alpha before it
/// reads u and its derivatives. Listing a dependency that is not there is allowed (du/dalpha = 0).
const U_DEPENDS: &[Var] = &[Var::Xm, Var::Ym, Var::Zm, Var::Xs, Var::Ys, Var::Zs, Var::Enable, Var::Alpha];
const U_INITIAL: &[Var] =
    &[Var::Xm, Var::Ym, Var::Zm, Var::Xs, Var::Ys, Var::Zs, Var::Enable, Var::Alpha, Var::K1, Var::K2, Var::K3];
const U: [Var; 3] = [Var::U1, Var::U2, Var::U3];

variables! {
    /// The controller's variables; the discriminant is the value reference.
    pub enum Var {
        Xm => Variable::real("xm").input(0.0).describe("Master state x"),
        Ym => Variable::real("ym").input(0.0).describe("Master state y"),
        Zm => Variable::real("zm").input(0.0).describe("Master state z"),
        Xs => Variable::real("xs").input(0.0).describe("Slave state x"),
        Ys => Variable::real("ys").input(0.0).describe("Slave state y"),
        Zs => Variable::real("zs").input(0.0).describe("Slave state z"),
        Enable => Variable::boolean("enable").input(1.0).describe("Controller on; false gives u = 0"),
        K1 => Variable::real("k1").parameter(gains::K[0]).tunable().describe("Gain on e1 (K = [k1, k2, k3], distributed by B = [1, 1, 1])"),
        K2 => Variable::real("k2").parameter(gains::K[1]).tunable().describe("Gain on e2"),
        K3 => Variable::real("k3").parameter(gains::K[2]).tunable().describe("Gain on e3"),
        U1 => Variable::real("u1").output(U_DEPENDS, U_INITIAL).describe("Control for dx/dt of the slave"),
        U2 => Variable::real("u2").output(U_DEPENDS, U_INITIAL).describe("Control for dy/dt of the slave"),
        U3 => Variable::real("u3").output(U_DEPENDS, U_INITIAL).describe("Control for dz/dt of the slave"),
        E1 => Variable::real("e1").output(&[Var::Xm, Var::Xs], &[Var::Xm, Var::Xs]).describe("Error xs - xm"),
        E2 => Variable::real("e2").output(&[Var::Ym, Var::Ys], &[Var::Ym, Var::Ys]).describe("Error ys - ym"),
        E3 => Variable::real("e3").output(&[Var::Zm, Var::Zs], &[Var::Zm, Var::Zs]).describe("Error zs - zm"),
        ENorm => Variable::real("e_norm").output(STATES, STATES).describe("Euclidean norm of the error"),
        Alpha => Variable::real("alpha").input(0.0).range(0.0, 1.0).unit("1")
            .describe("The plants' alpha (the switching law's): u's output derivatives follow the closed loop at this alpha, held over the step; u itself does not depend on it"),
    }
}

pub struct SyncController;

fn states(v: &Values<Var>) -> (law::State, law::State) {
    let r = |var| v.real(var);
    ([r(Var::Xm), r(Var::Ym), r(Var::Zm)], [r(Var::Xs), r(Var::Ys), r(Var::Zs)])
}

fn gain(v: &Values<Var>) -> [f64; 3] {
    [v.real(Var::K1), v.real(Var::K2), v.real(Var::K3)]
}

impl Model for SyncController {
    type Var = Var;
    const INFO: ModelInfo = ModelInfo {
        identifier: "SyncController",
        description: "Nonlinear state-feedback synchronization of two unified chaotic systems (Pan, Das & Routh)",
        documentation_html: include_str!("documentation.html"),
        default_stop_time: fmu_runtime::model::PAPER_STOP_TIME,
        default_step_size: fmu_runtime::model::PAPER_STEP_SIZE,
    };
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    fn evaluate(v: &mut Values<Var>, _t: f64) {
        let (m, s) = states(v);
        let u = if v.boolean(Var::Enable) { law::control(&gain(v), &m, &s) } else { [0.0; 3] };
        let e = law::error(&m, &s);
        for (var, x) in U.into_iter().zip(u) {
            v.set_real(var, x);
        }
        for (var, x) in [Var::E1, Var::E2, Var::E3].into_iter().zip(e) {
            v.set_real(var, x);
        }
        v.set_real(Var::ENorm, law::norm(&e));
    }

    /// Stateless: a step only moves the time.
    fn do_step(_v: &mut Values<Var>, _t: f64, _h: f64) -> Result<(), StepFailure> {
        Ok(())
    }

    /// maxOutputDerivativeOrder: u1..u3 to [`DECLARED_ORDER`] (why 6: docs/taylor-hold.md).
    const OUTPUT_DERIVATIVES: Derivatives<Var> =
        if DECLARED_ORDER == 0 { Derivatives::NONE } else { Derivatives { max_order: DECLARED_ORDER, variables: &U } };

    /// u^(j) at the current inputs along the continuous closed loop, alpha held ([`jet`]); all 0 when the
    /// controller is off (u is 0 then, whatever the states do). The jet is computed once, to the highest
    /// order asked for.
    fn output_derivatives(
        v: &Values<Var>,
        _t: f64,
        requests: Requests<'_, Var>,
        out: &mut [f64],
    ) -> Result<(), String> {
        if !v.boolean(Var::Enable) {
            out.fill(0.0);
            return Ok(());
        }
        let (m, s) = states(v);
        let d = jet::control_derivatives_to(requests.max_order(), &gain(v), v.real(Var::Alpha), &m, &s);
        for (slot, (var, order)) in out.iter_mut().zip(requests.iter()) {
            let i = U.iter().position(|&u| u == var).expect("the runtime asks for declared outputs only");
            *slot = d[order - 1][i];
        }
        Ok(())
    }

    fn partial_derivative(v: &Values<Var>, unknown: Var, known: Var) -> Option<f64> {
        // u's value does not depend on alpha (U_DEPENDS lists it for its derivatives' sake).
        if known == Var::Alpha && U.contains(&unknown) {
            return Some(0.0);
        }
        let (m, s) = states(v);
        let e = law::error(&m, &s);
        // The gains, knowns during initialization (the runtime asks only for the u they are declared for):
        // u = ... + (k . e) [1, 1, 1] gives d u_i/d k_j = e_j.
        if let Some(j) = [Var::K1, Var::K2, Var::K3].iter().position(|&k| k == known) {
            return Some(if v.boolean(Var::Enable) { e[j] } else { 0.0 });
        }
        let column = STATES.iter().position(|&s| s == known)?;
        // +1 for the slave's component, -1 for the master's.
        let sign = if column < 3 { -1.0 } else { 1.0 };
        let component = column % 3;
        match unknown {
            Var::U1 | Var::U2 | Var::U3 => {
                let row = unknown as usize - Var::U1 as usize;
                Some(if v.boolean(Var::Enable) { law::control_jacobian(&gain(v), &m, &s)[row][column] } else { 0.0 })
            }
            Var::E1 | Var::E2 | Var::E3 => {
                Some(if unknown as usize - Var::E1 as usize == component { sign } else { 0.0 })
            }
            // Not differentiable where e = 0.
            Var::ENorm => {
                let n = law::norm(&e);
                (n > 0.0).then(|| sign * e[component] / n)
            }
            _ => None,
        }
    }
}

#[cfg(feature = "fmi-export")]
fmu_runtime::export_fmi2!(crate::SyncController);
#[cfg(feature = "fmi-export")]
fmu_runtime::export_fmi3!(crate::SyncController);
