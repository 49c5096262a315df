//! `SwitchingLaw`: the switching signal of alpha and the controller's enable as an FMI 2.0 FMU with no
//! inputs, so that any FMI tool can run the paper's scenarios without a signal library. The laws are in
//! [`laws`]; this file is the variable table and the choice of law.
//!
//! Model exchange: steps, square-wave edges and sample instants are time events. The piecewise-constant
//! part is evaluated at the instant of the last event (`event_time`), so between events it keeps its
//! value and an integrator that stops at each announced event never sees a jump inside its step. In
//! co-simulation every communication point is such an instant, and the values are those of the law at t.

pub mod laws;

use fmu_runtime::{variables, Model, ModelInfo, StepFailure, Values, Variable};

/// Every parameter alpha may depend on during initialization.
const ALPHA_PARAMETERS: &[Var] = &[
    Var::Law,
    Var::Alpha0,
    Var::StepCount,
    Var::StepTime1,
    Var::StepLevel1,
    Var::StepTime2,
    Var::StepLevel2,
    Var::StepTime3,
    Var::StepLevel3,
    Var::SineOmega,
    Var::Amplitude,
    Var::Bias,
    Var::ChirpF0,
    Var::ChirpF1,
    Var::ChirpDuration,
    Var::Seed,
    Var::RandomLow,
    Var::RandomHigh,
    Var::SquarePeriod,
    Var::SquareDelay,
    Var::SquareDuty,
    Var::SquareLow,
    Var::SquareHigh,
    Var::SamplePeriod,
];
const ENABLE_PARAMETERS: &[Var] =
    &[Var::EnableLaw, Var::EnableConstant, Var::EnablePeriod, Var::EnableDelay, Var::EnableDuty];

variables! {
    /// The law's variables; the discriminant is the value reference.
    pub enum Var {
        Alpha => Variable::real("alpha").output(&[], ALPHA_PARAMETERS).range(0.0, 1.0)
            .describe("The key parameter for both plants"),
        Enable => Variable::boolean("enable").output(&[], ENABLE_PARAMETERS).describe("The controller's enable"),
        Law => Variable::integer("law").parameter(1.0).range(0.0, 5.0)
            .describe("Law of alpha: 0 constant, 1 steps, 2 sine, 3 chirp, 4 uniform random, 5 square wave"),
        Alpha0 => Variable::real("alpha0").parameter(0.0).range(0.0, 1.0)
            .describe("Constant law: the value; steps: the value before the first step"),
        StepCount => Variable::integer("step_count").parameter(2.0).range(0.0, 3.0).describe("Steps: how many of the three steps apply"),
        StepTime1 => Variable::real("step_time1").parameter(10.0).range(0.0, 1e9).unit("s").describe("Steps: time of step 1"),
        StepLevel1 => Variable::real("step_level1").parameter(0.8).range(0.0, 1.0).describe("Steps: value from step 1 on"),
        StepTime2 => Variable::real("step_time2").parameter(20.0).range(0.0, 1e9).unit("s").describe("Steps: time of step 2"),
        StepLevel2 => Variable::real("step_level2").parameter(1.0).range(0.0, 1.0).describe("Steps: value from step 2 on"),
        StepTime3 => Variable::real("step_time3").parameter(30.0).range(0.0, 1e9).unit("s").describe("Steps: time of step 3"),
        StepLevel3 => Variable::real("step_level3").parameter(0.0).range(0.0, 1.0).describe("Steps: value from step 3 on"),
        SineOmega => Variable::real("sine_omega").parameter(1.0).range(0.0, 1e6).unit("rad/s").describe("Sine: angular frequency"),
        Amplitude => Variable::real("amplitude").parameter(0.5).range(-1.0, 1.0).describe("Sine and chirp: amplitude"),
        Bias => Variable::real("bias").parameter(0.5).range(0.0, 1.0).describe("Sine and chirp: bias"),
        ChirpF0 => Variable::real("chirp_f0").parameter(0.1).range(0.0, 1e6).unit("Hz").describe("Chirp: start frequency"),
        ChirpF1 => Variable::real("chirp_f1").parameter(1.0).range(0.0, 1e6).unit("Hz").describe("Chirp: frequency reached at chirp_duration"),
        ChirpDuration => Variable::real("chirp_duration").parameter(30.0).range(1e-9, 1e9).unit("s")
            .describe("Chirp: duration of the sweep (the frequency stays at chirp_f1 after it)"),
        Seed => Variable::integer("seed").parameter(1.0).range(0.0, 2147483647.0)
            .describe("Random: seed of SplitMix64; sample k takes draw k"),
        RandomLow => Variable::real("random_low").parameter(0.0).range(0.0, 1.0).describe("Random: lower bound"),
        RandomHigh => Variable::real("random_high").parameter(1.0).range(0.0, 1.0).describe("Random: upper bound"),
        SquarePeriod => Variable::real("square_period").parameter(20.0).range(1e-9, 1e9).unit("s").describe("Square wave: period"),
        SquareDelay => Variable::real("square_delay").parameter(5.0).range(0.0, 1e9).unit("s").describe("Square wave: delay (low before it)"),
        SquareDuty => Variable::real("square_duty").parameter(0.5).range(0.0, 1.0).describe("Square wave: fraction of the period at high"),
        SquareLow => Variable::real("square_low").parameter(0.0).range(0.0, 1.0).describe("Square wave: low value"),
        SquareHigh => Variable::real("square_high").parameter(1.0).range(0.0, 1.0).describe("Square wave: high value"),
        SamplePeriod => Variable::real("sample_period").parameter(0.0).range(0.0, 1e9).unit("s")
            .describe("Sample and hold of alpha with this period (0: no sampling; the random law needs it)"),
        EnableLaw => Variable::integer("enable_law").parameter(0.0).range(0.0, 1.0).describe("Law of enable: 0 constant, 1 square wave"),
        EnableConstant => Variable::boolean("enable_constant").parameter(1.0).describe("Constant enable"),
        EnablePeriod => Variable::real("enable_period").parameter(10.0).range(1e-9, 1e9).unit("s").describe("Enable square wave: period"),
        EnableDelay => Variable::real("enable_delay").parameter(5.0).range(0.0, 1e9).unit("s").describe("Enable square wave: delay (off before it)"),
        EnableDuty => Variable::real("enable_duty").parameter(0.5).range(0.0, 1.0).describe("Enable square wave: fraction of the period on"),
        EventTime => Variable::real("event_time").discrete_local().unit("s")
            .describe("The instant of the last event, at which the piecewise-constant laws were evaluated"),
    }
}

pub struct SwitchingLaw;

/// The law of alpha at time t (before sample and hold).
fn alpha_law(v: &Values<Var>, t: f64) -> f64 {
    let r = |var| v.real(var);
    match v.integer(Var::Law) {
        0 => r(Var::Alpha0),
        1 => {
            let all = [
                (r(Var::StepTime1), r(Var::StepLevel1)),
                (r(Var::StepTime2), r(Var::StepLevel2)),
                (r(Var::StepTime3), r(Var::StepLevel3)),
            ];
            laws::steps(t, r(Var::Alpha0), &all[..v.integer(Var::StepCount) as usize])
        }
        2 => laws::sine(t, r(Var::SineOmega), r(Var::Amplitude), r(Var::Bias)),
        3 => laws::chirp(t, r(Var::ChirpF0), r(Var::ChirpF1), r(Var::ChirpDuration), r(Var::Amplitude), r(Var::Bias)),
        4 => {
            let k = laws::draw_index(laws::sample_index(t, r(Var::SamplePeriod)));
            let u = laws::splitmix64_uniform(v.integer(Var::Seed) as u64, k);
            r(Var::RandomLow) + (r(Var::RandomHigh) - r(Var::RandomLow)) * u
        }
        _ => laws::square(
            t,
            r(Var::SquarePeriod),
            r(Var::SquareDelay),
            r(Var::SquareDuty),
            r(Var::SquareLow),
            r(Var::SquareHigh),
        ),
    }
}

impl Model for SwitchingLaw {
    type Var = Var;
    const INFO: ModelInfo = ModelInfo {
        identifier: "SwitchingLaw",
        description:
            "Switching laws of the unified system's alpha and of the controller's enable (Pan, Das & Routh, §4)",
        documentation_html: include_str!("documentation.html"),
        default_stop_time: fmu_runtime::model::PAPER_STOP_TIME,
        default_step_size: fmu_runtime::model::PAPER_STEP_SIZE,
    };

    fn validate(v: &Values<Var>) -> Result<(), String> {
        let r = |var| v.real(var);
        let law = v.integer(Var::Law);
        if law == 4 && r(Var::SamplePeriod) <= 0.0 {
            return Err("law = 4 (random) needs sample_period > 0 (it is 0)".into());
        }
        if (law == 2 || law == 3)
            && (r(Var::Bias) - r(Var::Amplitude).abs() < 0.0 || r(Var::Bias) + r(Var::Amplitude).abs() > 1.0)
        {
            return Err(format!(
                "bias = {} and amplitude = {} take alpha outside [0, 1]",
                r(Var::Bias),
                r(Var::Amplitude)
            ));
        }
        if law == 4 && r(Var::RandomLow) > r(Var::RandomHigh) {
            return Err(format!("random_low = {} is above random_high = {}", r(Var::RandomLow), r(Var::RandomHigh)));
        }
        Ok(())
    }

    fn update_discrete(v: &mut Values<Var>, t: f64) {
        v.set_real(Var::EventTime, t);
    }

    fn evaluate(v: &mut Values<Var>, t: f64) {
        let period = v.real(Var::SamplePeriod);
        let law = v.integer(Var::Law);
        // Sine and chirp without sampling are continuous in t; every other law jumps only at events.
        let t_alpha = if period > 0.0 || !(law == 2 || law == 3) { v.real(Var::EventTime) } else { t };
        let held = if period > 0.0 { laws::held_instant(t_alpha, period) } else { t_alpha };
        // The random law is indexed by sample; the others are evaluated at the held instant.
        let alpha = alpha_law(v, if law == 4 { t_alpha } else { held });
        v.set_real(Var::Alpha, alpha.clamp(0.0, 1.0));
        let t_enable = v.real(Var::EventTime);
        let enable = match v.integer(Var::EnableLaw) {
            1 => {
                laws::square(
                    t_enable,
                    v.real(Var::EnablePeriod),
                    v.real(Var::EnableDelay),
                    v.real(Var::EnableDuty),
                    0.0,
                    1.0,
                ) == 1.0
            }
            _ => v.boolean(Var::EnableConstant),
        };
        v.set_boolean(Var::Enable, enable);
    }

    /// Steps, square-wave edges, sample instants and the enable's edges after t.
    fn next_time_event(v: &Values<Var>, t: f64) -> Option<f64> {
        let r = |var| v.real(var);
        let period = r(Var::SamplePeriod);
        let alpha_event = if period > 0.0 {
            Some(laws::next_sample(t, period))
        } else {
            match v.integer(Var::Law) {
                1 => {
                    let times = [r(Var::StepTime1), r(Var::StepTime2), r(Var::StepTime3)];
                    laws::next_instant(t, times.into_iter().take(v.integer(Var::StepCount) as usize))
                }
                5 => Some(laws::next_square_edge(t, r(Var::SquarePeriod), r(Var::SquareDelay), r(Var::SquareDuty))),
                _ => None,
            }
        };
        let enable_event = (v.integer(Var::EnableLaw) == 1)
            .then(|| laws::next_square_edge(t, r(Var::EnablePeriod), r(Var::EnableDelay), r(Var::EnableDuty)));
        // (An instant past the largest double is no time event: there is no time to announce.)
        [alpha_event, enable_event].into_iter().flatten().filter(|t| t.is_finite()).min_by(f64::total_cmp)
    }

    /// A function of time only: a step only moves the time.
    fn do_step(_v: &mut Values<Var>, _t: f64, _h: f64) -> Result<(), StepFailure> {
        Ok(())
    }
}

#[cfg(feature = "fmi-export")]
fmu_runtime::export_fmi2!(crate::SwitchingLaw);
#[cfg(feature = "fmi-export")]
fmu_runtime::export_fmi3!(crate::SwitchingLaw);
