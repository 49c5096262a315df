//! A model's variable table as a type: the [`VariableSet`] trait, the [`variables!`](crate::variables)
//! macro that implements it from one list of declarations, and what the runtime asks of a table as a
//! whole (its continuous states).

use super::rules::Rule;
use super::variable::Variable;

/// A model's set of variables: an enum whose discriminants are the value references. Implemented by
/// the [`variables!`](crate::variables) macro, which keeps enum, order and declarations in one list.
/// Send + Sync: an FMU state holds variables (the input derivatives' keys) and may be shared by instances on
/// several threads (ffi/handles.rs).
pub trait VariableSet: Copy + Eq + std::fmt::Debug + Send + Sync + 'static {
    /// Every variable, in value-reference order (`ALL[i].vr() == i`).
    const ALL: &'static [Self];
    fn vr(self) -> u32;
    fn spec(self) -> &'static Variable<Self>;
    /// The storage of one value per variable: `[f64; N]` for a table of N.
    type Slots: Copy + AsRef<[f64]> + AsMut<[f64]> + std::fmt::Debug + PartialEq + Send + 'static;
    /// Slots all 0.
    fn zeroed() -> Self::Slots;
    /// The table compiled for the hot path, in value-reference order (`RULES[i]` is `ALL[i]`'s).
    const RULES: &'static [Rule];
    /// The value references of the variables the model calculates (outputs and locals), in table order.
    const CALCULATED: &'static [u32];
    fn from_vr(vr: u32) -> Option<Self> {
        Self::ALL.get(vr as usize).copied()
    }
    fn index(self) -> usize {
        self.vr() as usize
    }
}

/// Declares a model's variables: one line each, `Name => Variable::real("name")...`. Generates the enum
/// (discriminant = value reference) and its [`VariableSet`] implementation.
#[macro_export]
macro_rules! variables {
    ($(#[$meta:meta])* $vis:vis enum $name:ident { $($(#[$vmeta:meta])* $var:ident => $spec:expr),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[repr(u32)]
        $vis enum $name { $($(#[$vmeta])* $var),+ }

        impl $name {
            const TABLE: &'static [$crate::model::variable::Variable<$name>; [$(stringify!($var)),+].len()] = &[$($spec),+];
        }

        impl $crate::model::table::VariableSet for $name {
            const ALL: &'static [Self] = &[$($name::$var),+];
            type Slots = [f64; [$(stringify!($var)),+].len()];
            #[inline(always)]
            fn zeroed() -> Self::Slots {
                [0.0; [$(stringify!($var)),+].len()]
            }
            const RULES: &'static [$crate::model::rules::Rule] = &$crate::model::rules::rules($name::TABLE);
            const CALCULATED: &'static [u32] = &{
                const CALCULATED: usize = $crate::model::rules::count_calculated($name::TABLE);
                $crate::model::rules::calculated::<$name, { [$(stringify!($var)),+].len() }, CALCULATED>($name::TABLE)
            };
            #[inline(always)]
            fn vr(self) -> u32 {
                self as u32
            }
            #[inline(always)]
            fn spec(self) -> &'static $crate::model::variable::Variable<Self> {
                &$name::TABLE[self as usize]
            }
        }
    };
}

/// The continuous states of a table and their derivatives, as (state, derivative) in the order of the
/// derivatives in the table: the order of fmi2GetContinuousStates and of ModelStructure/Derivatives.
pub fn continuous_states<V: VariableSet>() -> impl Iterator<Item = (V, V)> {
    V::ALL.iter().filter_map(|&d| d.spec().derivative_of.map(|state| (state, d)))
}

/// The number of continuous states (nx of the model exchange functions).
pub fn number_of_states<V: VariableSet>() -> usize {
    continuous_states::<V>().count()
}

/// Whether this variable is a continuous state (some variable is its derivative).
pub fn is_continuous_state<V: VariableSet>(v: V) -> bool {
    continuous_states::<V>().any(|(state, _)| state == v)
}
