//! The variable table compiled, at build time, into what every get, set and evaluation tests: one small
//! [`Rule`] per variable and the list of the calculated variables. The declarations ([`Variable`]) stay
//! the authority: a value the rule refuses is explained by them (the message names variable and value),
//! and a test (model/check.rs) holds the two to the same verdict for every variable, phase and value
//! class (docs/speed.md, "The runtime around every call").

use super::variable::{Causality, Phase, Type, Variability, Variable};

/// A variable's declaration reduced to the hot path's questions: may this call touch it, may it be set in
/// this state, may it hold this value. Built by [`rules`] from the table; 24 bytes instead of the
/// declaration's 136, so a model's rules share a few cache lines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rule {
    /// The lowest and highest value allowed: the declared range, within the type's own (the finite Reals,
    /// the i32 range, 0 and 1). A NaN fails both comparisons.
    low: f64,
    high: f64,
    /// The type's code (`Type as u8`, bits 0-1), the [`Phase`]s in which the variable may be set
    /// (`Phase as u8` shifted by 2, one bit each: what a call asks of a variable is one masked compare)
    /// and, in bit 5, whether the model calculates it ([`is_calculated`]).
    key: u8,
}

impl Rule {
    pub const fn of<V: 'static>(v: &Variable<V>) -> Rule {
        // check_table holds declared ranges within the type's, so the declared bound is the rule's.
        let (type_low, type_high) = type_range(v.ty);
        let low = match v.min {
            Some(min) => min,
            None => type_low,
        };
        let high = match v.max {
            Some(max) => max,
            None => type_high,
        };
        let input = matches!(v.causality, Causality::Input);
        let parameter = matches!(v.causality, Causality::Parameter);
        let fixed = matches!(v.variability, Variability::Fixed);
        let continuous = matches!(v.variability, Variability::Continuous);
        let mut settable = 0;
        if input || parameter {
            settable |= Phase::Setup as u8;
        }
        if input || (parameter && !fixed) {
            settable |= Phase::Event as u8;
        }
        if input && continuous {
            settable |= Phase::ContinuousTime as u8;
        }
        let calculated = if is_calculated(v) { CALCULATED_BIT } else { 0 };
        Rule { low, high, key: v.ty as u8 | settable << 2 | calculated }
    }

    /// Whether the model calculates this variable (an output or a local): a get of it needs the values
    /// brought up to date.
    #[inline(always)]
    pub fn is_calculated(&self) -> bool {
        self.key & CALCULATED_BIT != 0
    }

    #[inline(always)]
    pub fn ty(&self) -> Type {
        match self.key & TYPE_BITS {
            0 => Type::Real,
            1 => Type::Integer,
            _ => Type::Boolean,
        }
    }

    /// Whether the declaration allows this value: of its type, finite, in range.
    #[inline(always)]
    pub fn holds(&self, value: f64) -> bool {
        self.holds_as(self.ty(), value)
    }

    /// [`Rule::holds`] for a variable known to be of type `ty` (where `ty` is a constant, as in every
    /// fmi2Set function, the test for a whole number folds away for Reals).
    #[inline(always)]
    fn holds_as(&self, ty: Type, value: f64) -> bool {
        value >= self.low && value <= self.high && (ty == Type::Real || value.fract() == 0.0)
    }

    /// Whether the variable has this type.
    #[inline(always)]
    pub fn is(&self, ty: Type) -> bool {
        self.key & TYPE_BITS == ty as u8
    }

    /// Whether a variable of this type may be set to this value in this phase.
    #[inline(always)]
    pub fn admits(&self, ty: Type, phase: Phase, value: f64) -> bool {
        let wanted = ty as u8 | (phase as u8) << 2;
        self.key & (TYPE_BITS | (phase as u8) << 2) == wanted && self.holds_as(ty, value)
    }
}

/// The values a type can hold, as a range: the finite Reals, the i32 range, 0 to 1. Literals, not
/// `-f64::MAX` or `i32::MIN as f64`: float arithmetic in a const fn needs a newer Rust than the MSRV.
pub const fn type_range(ty: Type) -> (f64, f64) {
    match ty {
        Type::Real => (f64::MIN, f64::MAX),
        Type::Integer => (-2147483648.0, 2147483647.0),
        Type::Boolean => (0.0, 1.0),
    }
}

/// The bits of [`Rule::key`] that hold the type, and the one that marks a calculated variable.
const TYPE_BITS: u8 = 3;
const CALCULATED_BIT: u8 = 1 << 5;

/// The rules of a table, in value-reference order.
pub const fn rules<V: 'static, const N: usize>(table: &[Variable<V>; N]) -> [Rule; N] {
    let mut out = [Rule { low: 0.0, high: 0.0, key: 0 }; N];
    let mut i = 0;
    while i < N {
        out[i] = Rule::of(&table[i]);
        i += 1;
    }
    out
}

/// A variable the model calculates (an output, or a local such as a state derivative or a discrete
/// local): the only kind a model's equations write, so the only kind an evaluation checks and puts back.
pub const fn is_calculated<V: 'static>(v: &Variable<V>) -> bool {
    matches!(v.causality, Causality::Output | Causality::Local)
}

pub const fn count_calculated<V: 'static, const N: usize>(table: &[Variable<V>; N]) -> usize {
    let (mut i, mut n) = (0, 0);
    while i < N {
        if is_calculated(&table[i]) {
            n += 1;
        }
        i += 1;
    }
    n
}

/// The value references of the calculated variables, in table order; `C` is [`count_calculated`].
pub const fn calculated<V: 'static, const N: usize, const C: usize>(table: &[Variable<V>; N]) -> [u32; C] {
    let mut out = [0; C];
    let (mut i, mut n) = (0, 0);
    while i < N {
        if is_calculated(&table[i]) {
            out[n] = i as u32;
            n += 1;
        }
        i += 1;
    }
    out
}
