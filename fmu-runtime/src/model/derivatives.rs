//! Time derivatives of inputs and outputs at a communication point (FMI 2.0 §4.2.1): which variables have
//! them and up to which order ([`Derivatives`], one declaration per direction on the [`Model`](super::Model),
//! which drives the capability flags of the XML and the checks of the calls), the input derivatives an
//! importer set for the next step ([`InputDerivatives`]), and an importer's checked request for output
//! derivatives ([`Requests`]). Standard-neutral: FMI 3.0 keeps output derivatives
//! (fmi3GetOutputDerivatives, the same vr[] and order[] arrays) and drops input derivatives.

use super::table::VariableSet;
use super::variable::{Causality, Type, Variability};

/// The variables that have time derivatives, up to `max_order` (orders 1..=max_order; 0 is the value).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Derivatives<V: 'static> {
    pub max_order: usize,
    pub variables: &'static [V],
}

impl<V> Derivatives<V> {
    /// No derivatives: canInterpolateInputs false, maxOutputDerivativeOrder 0.
    pub const NONE: Derivatives<V> = Derivatives { max_order: 0, variables: &[] };

    /// Whether any variable has derivatives.
    pub const fn any(&self) -> bool {
        self.max_order > 0 && !self.variables.is_empty()
    }
}

impl<V: VariableSet> Derivatives<V> {
    /// The position of `v` among the declared variables.
    #[inline]
    pub fn position(&self, v: V) -> Option<usize> {
        self.variables.iter().position(|&d| d == v)
    }

    /// The declaration's consistency: both or neither of an order and variables; inputs for input
    /// derivatives, outputs for output derivatives, each a continuous Real, none twice.
    pub fn check(&self, causality: Causality) -> Result<(), String> {
        if (self.max_order > 0) == self.variables.is_empty() {
            return Err(format!(
                "{} derivatives: order {} with {} variables (both or neither)",
                causality.fmi_name(),
                self.max_order,
                self.variables.len()
            ));
        }
        for (i, v) in self.variables.iter().enumerate() {
            let s = v.spec();
            if s.causality != causality || s.ty != Type::Real || s.variability != Variability::Continuous {
                return Err(format!("{}: derivatives are for continuous Real {}s", s.name, causality.fmi_name()));
            }
            if self.variables[..i].contains(v) {
                return Err(format!("{}: declared twice for derivatives", s.name));
            }
        }
        Ok(())
    }
}

/// The input derivatives set for the next communication step: `value(v, j)` is d^j v / dt^j at the step's
/// start for each input v of the model's declaration and j = 1..=max_order, 0 where none was set.
#[derive(Clone, Debug)]
pub struct InputDerivatives<V: 'static> {
    declared: Derivatives<V>,
    /// Row i holds the orders 1..=max_order of `declared.variables[i]`.
    values: Vec<f64>,
    /// Whether any slot may be nonzero: false lets the held step, every step of a master that passes no
    /// derivatives, skip reading and clearing them (a scan and a clear of 24 slots cost the plant's RK4 step
    /// about 14 ns, 20%: BENCHMARKS.md, "The Taylor hold's calls").
    set: bool,
}

/// Equal when they hold the same derivatives (`set` is a shortcut, not part of the value).
impl<V: VariableSet> PartialEq for InputDerivatives<V> {
    fn eq(&self, other: &Self) -> bool {
        self.declared == other.declared && self.values == other.values
    }
}

impl<V: VariableSet> InputDerivatives<V> {
    /// None set: every derivative 0.
    pub fn none(declared: Derivatives<V>) -> Self {
        InputDerivatives { declared, values: vec![0.0; declared.max_order * declared.variables.len()], set: false }
    }

    pub fn declared(&self) -> Derivatives<V> {
        self.declared
    }

    /// d^order v / dt^order; 0 for an undeclared variable or order.
    #[inline]
    pub fn value(&self, v: V, order: usize) -> f64 {
        match self.declared.position(v) {
            Some(i) if (1..=self.declared.max_order).contains(&order) => {
                self.values[i * self.declared.max_order + order - 1]
            }
            _ => 0.0,
        }
    }

    /// The highest order with a nonzero derivative among `vars` (0: held).
    #[inline]
    pub fn highest_order(&self, vars: &[V]) -> usize {
        let n = self.declared.max_order;
        vars.iter()
            .filter_map(|&v| self.declared.position(v))
            .filter_map(|i| self.values[i * n..(i + 1) * n].iter().rposition(|&d| d != 0.0))
            .map(|j| j + 1)
            .max()
            .unwrap_or(0)
    }

    /// Whether every derivative is 0 (the next step holds every input).
    #[inline]
    pub fn all_zero(&self) -> bool {
        !self.set || self.values.iter().all(|&d| d == 0.0)
    }

    /// Whether a derivative was set since the last clear (or came from a snapshot): false means all 0.
    #[inline]
    pub fn any_set(&self) -> bool {
        self.set
    }

    /// All back to 0.
    #[inline]
    pub fn clear(&mut self) {
        if self.set {
            self.values.fill(0.0);
            self.set = false;
        }
    }

    /// Sets one derivative of a declared variable and order (the caller checked both).
    pub(crate) fn set(&mut self, position: usize, order: usize, value: f64) {
        self.values[position * self.declared.max_order + order - 1] = value;
        self.set = true;
    }

    /// Every slot, in row order (a snapshot's byte format).
    pub fn as_slice(&self) -> &[f64] {
        &self.values
    }

    /// From the slots of [`InputDerivatives::as_slice`]; None if there are not as many as declared.
    pub fn from_slice(declared: Derivatives<V>, values: &[f64]) -> Option<Self> {
        (values.len() == declared.max_order * declared.variables.len()).then(|| InputDerivatives {
            declared,
            values: values.to_vec(),
            set: values.iter().any(|&d| d != 0.0),
        })
    }
}

/// An importer's request for output derivatives, checked by the runtime: the variables (each declared)
/// and their orders (each in 1..=max_order), pairwise.
#[derive(Clone, Copy, Debug)]
pub struct Requests<'a, V: 'static> {
    vars: &'a [u32],
    orders: &'a [i32],
    _table: std::marker::PhantomData<V>,
}

impl<'a, V: VariableSet> Requests<'a, V> {
    /// The caller has checked every pair against the declaration.
    pub(crate) fn checked(vars: &'a [u32], orders: &'a [i32]) -> Self {
        Requests { vars, orders, _table: std::marker::PhantomData }
    }

    pub fn len(&self) -> usize {
        self.vars.len()
    }

    pub fn is_empty(&self) -> bool {
        self.vars.is_empty()
    }

    /// The highest order asked for (0 for an empty request).
    pub fn max_order(&self) -> usize {
        self.orders.iter().map(|&j| j as usize).max().unwrap_or(0)
    }

    /// (variable, order) for each requested value, in the importer's order.
    pub fn iter(&self) -> impl Iterator<Item = (V, usize)> + 'a {
        self.vars.iter().zip(self.orders).map(|(&vr, &j)| (V::ALL[vr as usize], j as usize))
    }
}
