//! What each standard declares of its functions that take an instance, written once: [`calls!`] makes the
//! standard's `Call` enum (a code per call, kept in the slot while it runs, and the standard's name of
//! it), [`slot_call!`] hands that enum and the standard's state tables to the slot
//! ([`Call`](super::slot::Call)). Which state allows which call is each standard's state tables'.

/// Declares a standard's `Call` enum and `Call::ALL` from one list, so the two cannot drift apart, with
/// the call's code (its position in `ALL` plus one, nonzero) and its name (`$prefix` and the variant's
/// name: `fmi2DoStep`, `fmi3DoStep`).
macro_rules! calls {
    ($prefix:literal; $($(#[$doc:meta])* $call:ident,)+) => {
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[repr(u8)]
        pub enum Call {
            $($(#[$doc])* $call,)+
        }

        impl Call {
            /// Every call, in declaration order.
            pub const ALL: &'static [Call] = &[$(Call::$call,)+];

            /// A nonzero code for the call, kept in an atomic while the call runs.
            pub fn code(self) -> u8 {
                self as u8 + 1
            }

            pub fn from_code(code: u8) -> Option<Call> {
                Self::ALL.get(usize::from(code).checked_sub(1)?).copied()
            }

            /// The standard's name of the function, for log messages.
            pub fn name(self) -> String {
                format!(concat!($prefix, "{:?}"), self)
            }
        }
    };
}

/// Implements the slot's [`Call`](super::slot::Call) for a standard's `Call` enum (made by [`calls!`]),
/// given its state tables' `allows(call, interface, state)`, its `state_name(state)` and the enum's own
/// `refusal_note`.
macro_rules! slot_call {
    ($call:ty, $allows:path, $state_name:path) => {
        impl $crate::ffi::slot::Call for $call {
            #[inline(always)]
            fn code(self) -> u8 {
                <$call>::code(self)
            }
            fn name_of_code(code: u8) -> Option<String> {
                <$call>::from_code(code).map(<$call>::name)
            }
            fn name(self) -> String {
                <$call>::name(self)
            }
            #[inline(always)]
            fn is_allowed(self, interface: $crate::core::Interface, state: $crate::core::State) -> bool {
                $allows(self, interface, state)
            }
            fn refusal_note(self) -> &'static str {
                <$call>::refusal_note(self)
            }
            fn state_name(state: $crate::core::State) -> &'static str {
                $state_name(state)
            }
        }
    };
}

pub(crate) use {calls, slot_call};
