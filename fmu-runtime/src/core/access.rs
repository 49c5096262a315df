//! Get and set of variables by value reference: the compiled rules on the hot path, the declarations'
//! explanation when they refuse.

use super::instance::Instance;
use super::log::Sink;
use super::status::{error, Notice, Outcome};
use crate::model::{Model, Type, VariableSet};

impl<M: Model, S: Sink> Instance<M, S> {
    /// The variable behind a value reference, if it exists and has the type of the calling function.
    pub(super) fn variable(&self, vr: u32, ty: Type) -> Result<M::Var, Notice> {
        let v = M::Var::from_vr(vr).ok_or_else(|| error(format!("unknown value reference {vr}")))?;
        let spec = v.spec();
        if spec.ty != ty {
            return Err(error(format!(
                "value reference {vr} is {} ({}), not {}",
                spec.name,
                S::type_name(spec.ty),
                S::type_name(ty)
            )));
        }
        Ok(v)
    }

    /// Reads variables of one type into `out` (converted by `convert`). Nothing is written on error.
    #[inline]
    pub fn get<T>(&mut self, ty: Type, vrs: &[u32], out: &mut [T], convert: impl Fn(f64) -> T) -> Outcome {
        let rules = M::Var::RULES;
        if !vrs.iter().all(|&vr| rules.get(vr as usize).is_some_and(|rule| rule.is(ty))) {
            self.explain_get(ty, vrs)?;
        }
        // Only calculated values need the evaluation: a get of inputs, parameters or nothing answers while
        // the outputs cannot be computed (what an integrator that backs off from a trial step reads). Asked
        // only once the evaluation failed, so that the common get pays nothing for it.
        self.refresh().or_else(|refusal| if reads_calculated::<M::Var>(vrs) { Err(refusal) } else { Ok(()) })?;
        let values = self.values.as_slice();
        for (slot, &vr) in out.iter_mut().zip(vrs) {
            *slot = convert(values[vr as usize]);
        }
        Ok(())
    }

    /// The refusal of a get that the rules did not admit, from the declarations; off the hot path.
    #[cold]
    #[inline(never)]
    fn explain_get(&self, ty: Type, vrs: &[u32]) -> Outcome {
        vrs.iter().try_for_each(|&vr| self.variable(vr, ty).map(|_| ()))
    }

    /// Why this variable may not take this value now, if it may not.
    pub(super) fn reject(&self, v: M::Var, value: f64) -> Option<String> {
        v.spec().refusal(self.state.phase(), value)
    }

    /// Writes variables of one type, `value(i)` for `vrs[i]`: all of them or, if any is rejected, none.
    /// Two passes (check all, then write) keep the hot path free of allocations.
    #[inline]
    pub fn set(&mut self, ty: Type, vrs: &[u32], value: impl Fn(usize) -> f64) -> Outcome {
        let (rules, phase) = (M::Var::RULES, self.state.phase());
        let admitted = vrs
            .iter()
            .enumerate()
            .all(|(i, &vr)| rules.get(vr as usize).is_some_and(|rule| rule.admits(ty, phase, value(i))));
        if !admitted {
            return self.set_unless_changed(ty, vrs, &value);
        }
        let values = self.values.as_mut_slice();
        for (i, &vr) in vrs.iter().enumerate() {
            values[vr as usize] = value(i);
        }
        self.dirty = true;
        Ok(())
    }

    /// A set that the rules did not admit; off the hot path. Refused, with the declarations' reason,
    /// unless every value refused only because of the state (a discrete input or tunable parameter in
    /// continuous-time mode, a fixed parameter after initialization) is the one the variable holds: such
    /// a set changes nothing and is accepted, and the admitted values of the call are written (FMI 2.0
    /// forbids the change, and there is none; OMSimulator sets every connected input after the event
    /// iteration). The one place of this rule: the state tables admit the sets for it
    /// (fmi2/state_machine/model_exchange.rs), docs/fmu-contracts.md §6 states it.
    #[cold]
    #[inline(never)]
    fn set_unless_changed(&mut self, ty: Type, vrs: &[u32], value: &dyn Fn(usize) -> f64) -> Outcome {
        let (rules, phase) = (M::Var::RULES, self.state.phase());
        for (i, &vr) in vrs.iter().enumerate() {
            let v = self.variable(vr, ty)?;
            let x = value(i);
            if rules[vr as usize].admits(ty, phase, x) || (v.spec().is_settable() && self.values.real(v) == x) {
                continue;
            }
            return Err(error(self.reject(v, x).unwrap_or_else(|| format!("{} = {x:?} is refused", v.spec().name))));
        }
        let mut unchanged = 0;
        for (i, &vr) in vrs.iter().enumerate() {
            if rules[vr as usize].admits(ty, phase, value(i)) {
                *self.values.slot_mut(vr as usize) = value(i);
                self.dirty = true;
            } else {
                unchanged += 1;
            }
        }
        self.trace(|| format!("{unchanged} value(s) set in state {:?} to what they hold: unchanged", self.state));
        Ok(())
    }
}

/// Whether a get of these (known) variables reads a calculated one; off the hot path.
#[cold]
#[inline(never)]
fn reads_calculated<V: VariableSet>(vrs: &[u32]) -> bool {
    vrs.iter().any(|&vr| V::RULES[vr as usize].is_calculated())
}
