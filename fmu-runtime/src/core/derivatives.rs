//! Directional derivatives (fmi2GetDirectionalDerivative): the Jacobian of the model's partials times
//! the importer's seed, checked like any output.

use super::instance::Instance;
use super::log::Sink;
use super::state::{Interface, State};
use super::status::{error, Notice, Outcome};
use crate::model::{is_continuous_state, Causality, Initial, Model, Type, Variable, VariableSet};

impl<M: Model, S: Sink> Instance<M, S> {
    /// dv_unknown = J dv_known, J of outputs with respect to inputs and, in model exchange, of outputs and
    /// state derivatives with respect to inputs and continuous states. During initialization the knowns
    /// are also the exact parameters, which ModelStructure's InitialUnknowns depend on (FMI 2.0 §2.1.9: a
    /// state from its start parameter, an output from a gain).
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Outcome {
        if !M::PROVIDES_DIRECTIONAL_DERIVATIVE {
            return Err(error("not provided by this model (providesDirectionalDerivative is false)"));
        }
        let me = self.interface == Interface::ModelExchange;
        let initializing = self.state == State::InitializationMode;
        let find = |vr: u32, causality: Causality| -> Result<M::Var, Notice> {
            let v = self.variable(vr, Type::Real)?;
            let s = v.spec();
            let extra = match causality {
                Causality::Output => me && s.derivative_of.is_some(),
                _ => (me && is_continuous_state(v)) || (initializing && is_exact_parameter(s)),
            };
            if s.causality != causality && !extra {
                let also = match (me, causality, initializing) {
                    (true, Causality::Output, _) => " or a state derivative",
                    (true, _, true) => ", a continuous state or an exact parameter",
                    (true, _, false) => " or a continuous state",
                    (false, Causality::Input, true) => " or an exact parameter",
                    _ => "",
                };
                return Err(error(format!("{} is not an {}{also}", s.name, causality.fmi_name())));
            }
            Ok(v)
        };
        let unknowns = unknowns.iter().map(|&vr| find(vr, Causality::Output)).collect::<Result<Vec<_>, _>>()?;
        let knowns = knowns.iter().map(|&vr| find(vr, Causality::Input)).collect::<Result<Vec<_>, _>>()?;
        if let Some(bad) = dv_known.iter().find(|d| !d.is_finite()) {
            return Err(error(format!("dvKnown contains {bad:?}")));
        }
        let was_dirty = self.dirty;
        self.refresh()?;
        match self.combine_partials(&unknowns, &knowns, dv_known) {
            Ok(result) => {
                dv_unknown.copy_from_slice(&result);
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

    /// J dv_known for the given outputs and inputs, each entry finite. A parameter (a known during
    /// initialization only) that an unknown's InitialUnknowns entry does not list is one it does not
    /// depend on: 0, without asking the model.
    fn combine_partials(&self, unknowns: &[M::Var], knowns: &[M::Var], dv_known: &[f64]) -> Result<Vec<f64>, Notice> {
        let mut result = vec![0.0; unknowns.len()];
        for (r, &u) in result.iter_mut().zip(unknowns) {
            for (&k, &dk) in knowns.iter().zip(dv_known) {
                if k.spec().causality == Causality::Parameter && !u.spec().initial_dependencies.contains(&k) {
                    continue;
                }
                let d = M::partial_derivative(&self.values, u, k)
                    .ok_or_else(|| error(format!("d{}/d{} is not available", u.spec().name, k.spec().name)))?;
                *r += d * dk;
            }
            if !r.is_finite() {
                return Err(error(format!("dvUnknown for {} = {r:?} is not a finite number", u.spec().name)));
            }
        }
        Ok(result)
    }
}

/// A parameter whose value the importer gives exactly (initial = exact): a known of the InitialUnknowns.
fn is_exact_parameter<V>(s: &Variable<V>) -> bool {
    s.causality == Causality::Parameter && s.initial == Initial::Exact
}
