//! A model small enough to check by hand: x' = -rate x (exact step in co-simulation, der(x) in model
//! exchange), y = flag ? gain rate : 0, and a time event every `tick` seconds that stamps its instant.

use fmu_runtime::{variables, Model, ModelInfo, StepFailure, Values, Variable};

variables! {
    pub enum Var {
        Rate => Variable::real("rate").input(1.0).range(-10.0, 10.0).describe("decay rate"),
        Gain => Variable::real("gain").parameter(2.0).tunable(),
        Start => Variable::real("x_start").parameter(1.0),
        Mode => Variable::integer("mode").parameter(0.0).tunable().range(0.0, 2.0)
            .describe("1: the next step goes non-finite; 2: the next step panics"),
        Flag => Variable::boolean("flag").input(1.0),
        X => Variable::real("x").output(&[], &[Var::Start]),
        Y => Variable::real("y").output(&[Var::Rate, Var::Flag], &[Var::Rate, Var::Flag, Var::Gain]),
        DerX => Variable::real("der(x)").derivative(Var::X, &[Var::Rate, Var::X], &[Var::Rate, Var::Start]),
        Tick => Variable::real("tick").parameter(0.5).range(1e-3, 10.0).describe("period of the time events"),
        Stamp => Variable::real("stamp").discrete_local().describe("instant of the last event"),
    }
}

pub struct Toy;

impl Model for Toy {
    type Var = Var;
    const INFO: ModelInfo = ModelInfo {
        identifier: "Toy",
        description: "test model",
        documentation_html: "<p>toy</p>",
        default_stop_time: 1.0,
        default_step_size: 0.1,
    };
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    fn initialize(v: &mut Values<Var>, _t: f64) {
        v.set_real(Var::X, v.real(Var::Start));
    }
    fn evaluate(v: &mut Values<Var>, _t: f64) {
        let y = if v.boolean(Var::Flag) { v.real(Var::Gain) * v.real(Var::Rate) } else { 0.0 };
        v.set_real(Var::Y, y);
        v.set_real(Var::DerX, -v.real(Var::Rate) * v.real(Var::X));
    }
    fn update_discrete(v: &mut Values<Var>, t: f64) {
        v.set_real(Var::Stamp, t);
    }
    fn next_time_event(v: &Values<Var>, t: f64) -> Option<f64> {
        let tick = v.real(Var::Tick);
        Some(((t / tick).floor() + 1.0) * tick)
    }
    fn do_step(v: &mut Values<Var>, _t: f64, h: f64) -> Result<(), StepFailure> {
        match v.integer(Var::Mode) {
            1 => {
                v.set_real(Var::X, f64::NAN); // a half-done step the runtime must undo
                Err(StepFailure("x became NaN".into()))
            }
            2 => panic!("toy model asked to panic"),
            _ => {
                v.set_real(Var::X, v.real(Var::X) * (-v.real(Var::Rate) * h).exp());
                Ok(())
            }
        }
    }
    fn partial_derivative(v: &Values<Var>, unknown: Var, known: Var) -> Option<f64> {
        match (unknown, known) {
            // Switched off, y is treated as not differentiable (as e_norm is where e = 0).
            (Var::Y, Var::Rate) => v.boolean(Var::Flag).then(|| v.real(Var::Gain)),
            (Var::X, Var::Rate) => Some(0.0),
            (Var::X, Var::X) => Some(1.0),
            (Var::DerX, Var::X) => Some(-v.real(Var::Rate)),
            (Var::DerX, Var::Rate) => Some(-v.real(Var::X)),
            // During initialization x = x_start: through x.
            (Var::X, Var::Start) => Some(1.0),
            (Var::DerX, Var::Start) => Some(-v.real(Var::Rate)),
            (Var::Y, Var::Gain) => Some(if v.boolean(Var::Flag) { v.real(Var::Rate) } else { 0.0 }),
            _ => None,
        }
    }
}

pub fn vr(v: Var) -> u32 {
    v as u32
}
