//! The consistency of a variable table: the rules a table must keep that the type system cannot express
//! ([`check_table`]), and the agreement of the compiled rules with the declarations ([`disagreement`]).

use super::rules::{is_calculated, type_range};
use super::table::{continuous_states, is_continuous_state, VariableSet};
use super::variable::{Causality, Initial, Phase, Type, Variability};

/// Consistency rules of a variable table that the type system cannot express; the description writer
/// and every model's tests call this.
pub fn check_table<V: VariableSet>() -> Result<(), String> {
    for v in V::ALL {
        let s = v.spec();
        let (low, high) = type_range(s.ty);
        let within = |bound: f64| (low..=high).contains(&bound);
        if !s.min.map_or(true, within) || !s.max.map_or(true, within) {
            return Err(format!(
                "{}: range [{:?}, {:?}] is not within [{low:?}, {high:?}] of its type",
                s.name, s.min, s.max
            ));
        }
    }
    if let Some(why) = disagreement::<V>() {
        return Err(why);
    }
    let mut names = std::collections::HashSet::new();
    for (i, &v) in V::ALL.iter().enumerate() {
        let s = v.spec();
        if v.vr() as usize != i {
            return Err(format!("{v:?}: value reference {} is not its position {i}", v.vr()));
        }
        if !names.insert(s.name) {
            return Err(format!("variable name {:?} is declared twice", s.name));
        }
        if s.is_settable() && s.start.is_none() {
            return Err(format!("{}: inputs and parameters need a start value", s.name));
        }
        if let (Some(start), Some(min), Some(max)) = (s.start, s.min, s.max) {
            if !(min <= start && start <= max) {
                return Err(format!("{}: start {start} outside [{min}, {max}]", s.name));
            }
        }
        if let Some(state) = s.derivative_of {
            let st = state.spec();
            if st.ty != Type::Real || st.variability != Variability::Continuous || st.derivative_of.is_some() {
                return Err(format!("{}: its state {} is not a continuous Real", s.name, st.name));
            }
            if continuous_states::<V>().filter(|(x, _)| *x == state).count() > 1 {
                return Err(format!("{}: state {} has two derivatives", s.name, st.name));
            }
        }
        for d in s.output_dependencies {
            // Outputs depend on inputs; derivatives on inputs and states (model exchange's knowns).
            let known =
                d.spec().causality == Causality::Input || (s.derivative_of.is_some() && is_continuous_state(*d));
            if !known {
                return Err(format!("{}: dependency {} is not an input or a state", s.name, d.spec().name));
            }
        }
        for d in s.initial_dependencies {
            if d.spec().initial != Initial::Exact {
                return Err(format!("{}: initial dependency {} is not exact", s.name, d.spec().name));
            }
        }
    }
    Ok(())
}

/// Where the compiled rules and the declarations disagree, if anywhere: for every variable, phase, type
/// and a value of every class (in and just outside each declared range, the type's limits, whole and
/// fractional, infinite, NaN), `admits` must be the setters' verdict and `holds` the value check's. The
/// hot path trusts the rules because of this; [`check_table`] runs it.
pub fn disagreement<V: VariableSet>() -> Option<String> {
    let mut probes = vec![0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 1e300, -1e300, f64::MAX, -f64::MAX];
    probes.extend([f64::INFINITY, f64::NEG_INFINITY, f64::NAN, f64::MIN_POSITIVE, 5e-324]);
    // A bound, and values just inside and outside it (a relative 1e-15 of its size, or 1e-300 at 0).
    let around = |x: f64| [x, x - x.abs() * 1e-15 - 1e-300, x + x.abs() * 1e-15 + 1e-300];
    for limit in [i32::MAX as f64, i32::MIN as f64] {
        probes.extend(around(limit).into_iter().chain([limit + 1.0, limit - 1.0]));
    }
    for v in V::ALL {
        for bound in [v.spec().min, v.spec().max].into_iter().flatten() {
            probes.extend(around(bound));
        }
    }
    let phases = [Phase::Setup, Phase::Event, Phase::ContinuousTime];
    for (&v, rule) in V::ALL.iter().zip(V::RULES) {
        let spec = v.spec();
        if rule.is_calculated() != is_calculated(spec) {
            return Some(format!("{}: the rule and the declaration disagree on whether it is calculated", spec.name));
        }
        for &x in &probes {
            if rule.holds(x) != spec.check_value(x).is_none() {
                return Some(format!("{}: the rule and the declaration judge the value {x:?} differently", spec.name));
            }
            for phase in phases {
                for ty in [Type::Real, Type::Integer, Type::Boolean] {
                    let declared = spec.ty == ty && spec.refusal(phase, x).is_none();
                    if rule.admits(ty, phase, x) != declared {
                        return Some(format!(
                            "{}: setting {x:?} as {} in phase {phase:?}: the declaration says {declared}, the rule not",
                            spec.name,
                            ty.fmi_name()
                        ));
                    }
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::variable::Variable;

    crate::variables! {
        /// One variable of every kind the rules distinguish.
        enum Kinds {
            RealInput => Variable::real("real_input").input(0.0),
            RangedInput => Variable::real("ranged_input").input(0.5).range(0.0, 1.0),
            IntegerInput => Variable::integer("integer_input").input(0.0),
            RangedInteger => Variable::integer("ranged_integer").parameter(1.0).range(-3.0, 7.0),
            BooleanInput => Variable::boolean("boolean_input").input(1.0),
            FixedParameter => Variable::real("fixed_parameter").parameter(2.0),
            TunableParameter => Variable::real("tunable_parameter").parameter(2.0).tunable(),
            Output => Variable::real("output").output(&[Kinds::RealInput], &[]),
            Derivative => Variable::real("derivative").derivative(Kinds::Output, &[], &[]),
            DiscreteLocal => Variable::real("discrete_local").discrete_local(),
        }
    }

    #[test]
    fn the_rules_give_the_declarations_verdict() {
        assert_eq!(disagreement::<Kinds>(), None);
    }

    #[test]
    fn the_calculated_variables_are_outputs_and_locals() {
        let expected = [Kinds::Output, Kinds::Derivative, Kinds::DiscreteLocal].map(|v| v as u32);
        assert_eq!(Kinds::CALCULATED, expected);
    }
}
