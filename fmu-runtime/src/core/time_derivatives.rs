//! The time derivatives of inputs and outputs at a communication point (co-simulation, FMI 2.0 §4.2.1):
//! input derivatives set for the next step, output derivatives got at the current time, both checked
//! against the model's declarations ([`Model::INPUT_DERIVATIVES`], [`Model::OUTPUT_DERIVATIVES`]).
//!
//! What the standard leaves open, decided here (docs/taylor-hold.md, "What the plant takes"): input
//! derivatives describe the input from the start of the *next* fmi2DoStep ("Inputs and their derivatives
//! are set with respect to the beginning of a communication time step") and are used by that step only: a
//! step that succeeds clears them, so a master that stops setting them gets the held input again, not a
//! stale polynomial. fmi2SetReal of an input leaves its derivatives alone (value and derivatives may come
//! in either order). They belong to the FMU state (fmi2GetFMUstate keeps them, as it keeps the inputs) and
//! fmi2Reset clears them. A refused call changes nothing: every pair is checked before any is written.

use super::instance::Instance;
use super::log::Sink;
use super::status::{error, Notice, Outcome};
use crate::model::{Derivatives, Model, Requests, VariableSet};

/// The names of the declared variables, for a refusal: "u1, u2, u3".
fn names<V: VariableSet>(declared: &Derivatives<V>) -> String {
    declared.variables.iter().map(|v| v.spec().name).collect::<Vec<_>>().join(", ")
}

/// The declared variable and order of one (value reference, order) pair, or why it has none.
fn find<V: VariableSet>(declared: &Derivatives<V>, what: &str, vr: u32, order: i32) -> Result<(V, usize), Notice> {
    let v = V::from_vr(vr).ok_or_else(|| error(format!("unknown value reference {vr} (order {order})")))?;
    let name = v.spec().name;
    let position = declared.position(v).ok_or_else(|| {
        error(format!("{name} (value reference {vr}, order {order}) has no {what} derivatives; {}", names(declared)))
    })?;
    let max = declared.max_order;
    if !(1..=max as i64).contains(&i64::from(order)) {
        return Err(error(format!(
            "{name}: order {order} is not in 1..={max} (order 0 is the value itself, fmi2SetReal and fmi2GetReal)"
        )));
    }
    Ok((declared.variables[position], order as usize))
}

impl<M: Model, S: Sink> Instance<M, S> {
    /// fmi2SetRealInputDerivatives: `values[i]` is the `orders[i]`-th derivative of input `vrs[i]` at the
    /// start of the next step. All of them or, if any is refused, none.
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Outcome {
        let declared = M::INPUT_DERIVATIVES;
        if !declared.any() {
            return Err(error("not supported: canInterpolateInputs is false, inputs are held over each step"));
        }
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            let (v, _) = find(&declared, "input", vr, order)?;
            if !value.is_finite() {
                return Err(error(format!("{}, order {order}: {value:?} is not a finite number", v.spec().name)));
            }
        }
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            let position = declared.position(M::Var::ALL[vr as usize]).expect("checked above");
            self.input_derivatives.set(position, order as usize, value);
        }
        self.trace(|| format!("input derivatives {vrs:?}, orders {orders:?}: {values:?}"));
        Ok(())
    }

    /// fmi2GetRealOutputDerivatives: `out[i]` = the `orders[i]`-th derivative of output `vrs[i]` at the
    /// FMU's time, from the outputs brought up to date. Nothing is written on refusal.
    pub fn get_output_derivatives(&mut self, vrs: &[u32], orders: &[i32], out: &mut [f64]) -> Outcome {
        let declared = M::OUTPUT_DERIVATIVES;
        if !declared.any() {
            return Err(error("not supported: maxOutputDerivativeOrder is 0"));
        }
        for (&vr, &order) in vrs.iter().zip(orders) {
            find(&declared, "output", vr, order)?;
        }
        let was_dirty = self.dirty;
        self.refresh()?;
        let requests = Requests::checked(vrs, orders);
        // Computed aside and copied out only if every value is finite; on the stack for any request of up
        // to 32 values (u1..u3 to order 6 is 18).
        let (mut stack, mut heap) = ([0.0; 32], Vec::new());
        let result: &mut [f64] = if vrs.len() <= stack.len() {
            &mut stack[..vrs.len()]
        } else {
            heap.resize(vrs.len(), 0.0);
            &mut heap
        };
        let outcome =
            M::output_derivatives(&self.values, self.time, requests, result).map_err(error).and_then(
                |()| match requests.iter().zip(result.iter()).find(|(_, d)| !d.is_finite()) {
                    Some(((v, order), d)) => Err(error(format!(
                        "{}, order {order} = {d:?} at t = {:?} is not a finite number",
                        v.spec().name,
                        self.time
                    ))),
                    None => Ok(()),
                },
            );
        match outcome {
            Ok(()) => {
                out.copy_from_slice(result);
                Ok(())
            }
            Err(refusal) => {
                // A refused call changes nothing: not even the outputs refresh brought up to date.
                if was_dirty {
                    self.undo_evaluation();
                }
                Err(refusal)
            }
        }
    }
}
