//! One declaration per model variable. A model's table of these is the single source of truth for
//! value references, get/set dispatch and checking, modelDescription.xml, ModelStructure and the GUID;
//! and the declarations' verdict on a value ([`Variable::check_value`]) and on a set ([`Variable::refusal`]).

/// FMI 2.0 causality, restricted to what co-simulation models here use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    Local,
}

impl Causality {
    pub const fn fmi_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub const fn fmi_name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Calculated,
}

/// The FMI base type of a variable. Every value is held as an `f64` in the instance (Booleans as 0/1,
/// Integers exactly); the type decides which fmi2Get/Set function may touch it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Type {
    Real = 0,
    Integer = 1,
    Boolean = 2,
}

impl Type {
    /// FMI 2.0's name of the type.
    pub const fn fmi_name(self) -> &'static str {
        match self {
            Type::Real => "Real",
            Type::Integer => "Integer",
            Type::Boolean => "Boolean",
        }
    }

    /// FMI 3.0's name of the type (its element in modelDescription.xml, its fmi3Get and fmi3Set functions).
    pub const fn fmi3_name(self) -> &'static str {
        match self {
            Type::Real => "Float64",
            Type::Integer => "Int32",
            Type::Boolean => "Boolean",
        }
    }
}

/// When a variable may be set: the three cases of FMI 2.0 §2.2.7 (and §3.2.3 for continuous-time mode),
/// named as phases of an instance's life, not as the states of one standard's machine (core/state.rs
/// maps each state to its phase). A [`Rule`](super::rules::Rule) holds one bit per phase.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Phase {
    /// Before initialization ends: inputs and every parameter.
    Setup = 1,
    /// After initialization, at a communication point or an event: inputs and tunable parameters.
    Event = 2,
    /// Model exchange between events: continuous inputs only.
    ContinuousTime = 4,
}

/// A variable's declaration. `V` is the model's variable enum, so dependency lists name variables,
/// not indices, and a typo is a compile error.
#[derive(Clone, Copy, Debug)]
pub struct Variable<V: 'static> {
    pub name: &'static str,
    pub ty: Type,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Initial,
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub unit: Option<&'static str>,
    pub description: &'static str,
    /// ModelStructure/Outputs: the inputs an output depends on at communication points
    /// (empty: no direct feedthrough).
    pub output_dependencies: &'static [V],
    /// ModelStructure/InitialUnknowns: the inputs and exact parameters a calculated output
    /// depends on during initialization.
    pub initial_dependencies: &'static [V],
    /// Model exchange: this variable is the time derivative of that continuous state (`derivative=`
    /// in the XML, an entry of ModelStructure/Derivatives).
    pub derivative_of: Option<V>,
}

impl<V: 'static> Variable<V> {
    const fn new(name: &'static str, ty: Type) -> Self {
        Variable {
            name,
            ty,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: Initial::Calculated,
            start: None,
            min: None,
            max: None,
            unit: None,
            description: "",
            output_dependencies: &[],
            initial_dependencies: &[],
            derivative_of: None,
        }
    }
    pub const fn real(name: &'static str) -> Self {
        Self::new(name, Type::Real)
    }
    pub const fn integer(name: &'static str) -> Self {
        Self::new(name, Type::Integer)
    }
    pub const fn boolean(name: &'static str) -> Self {
        Self::new(name, Type::Boolean)
    }

    /// Non-Real variables cannot be continuous (FMI 2.0 §2.2.7).
    const fn time_variability(ty: Type) -> Variability {
        match ty {
            Type::Real => Variability::Continuous,
            _ => Variability::Discrete,
        }
    }

    /// An input with a start value (Booleans: 0 = false, 1 = true).
    pub const fn input(mut self, start: f64) -> Self {
        self.causality = Causality::Input;
        self.variability = Self::time_variability(self.ty);
        self.initial = Initial::Exact;
        self.start = Some(start);
        self
    }
    /// A fixed parameter: set before or during initialization only.
    pub const fn parameter(mut self, start: f64) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self.initial = Initial::Exact;
        self.start = Some(start);
        self
    }
    /// A tunable parameter: may also change between communication steps.
    pub const fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }
    /// An output calculated by the model. `now` lists the inputs it depends on at communication points,
    /// `initially` the inputs and parameters it depends on during initialization.
    pub const fn output(mut self, now: &'static [V], initially: &'static [V]) -> Self {
        self.causality = Causality::Output;
        self.variability = Self::time_variability(self.ty);
        self.initial = Initial::Calculated;
        self.start = None;
        self.output_dependencies = now;
        self.initial_dependencies = initially;
        self
    }
    /// A discrete local the model keeps for itself between events (for example the instant of the last
    /// event), calculated by the model.
    pub const fn discrete_local(mut self) -> Self {
        self.causality = Causality::Local;
        self.variability = Variability::Discrete;
        self.initial = Initial::Calculated;
        self.start = None;
        self
    }
    pub const fn range(mut self, min: f64, max: f64) -> Self {
        self.min = Some(min);
        self.max = Some(max);
        self
    }
    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }
    pub const fn describe(mut self, description: &'static str) -> Self {
        self.description = description;
        self
    }

    /// May this variable be written by the importer at all (FMI 2.0 §2.2.7: inputs and exact parameters)?
    pub fn is_settable(&self) -> bool {
        matches!(self.causality, Causality::Input | Causality::Parameter)
    }

    /// Why this variable may not be set to `value` in this phase, if it may not: the declarations'
    /// verdict, which the compiled rules ([`Rule::admits`](super::rules::Rule::admits)) must reproduce
    /// (model/check.rs holds the two to it). The messages name no standard's calls: both standards
    /// exported give them.
    pub fn refusal(&self, phase: Phase, value: f64) -> Option<String> {
        if !self.is_settable() {
            return Some(format!("{} cannot be set: its causality is {}", self.name, self.causality.fmi_name()));
        }
        if phase != Phase::Setup && self.causality == Causality::Parameter && self.variability == Variability::Fixed {
            return Some(format!(
                "{} is a fixed parameter: it can only be set until initialization mode is left (value {})",
                self.name,
                self.format_value(value)
            ));
        }
        let continuous_input = self.causality == Causality::Input && self.variability == Variability::Continuous;
        if phase == Phase::ContinuousTime && !continuous_input {
            return Some(format!(
                "{} = {} cannot be set in continuous-time mode: only continuous inputs can, the rest at events",
                self.name,
                self.format_value(value)
            ));
        }
        self.check_value(value)
    }

    /// Why this variable cannot hold `value`, if it cannot: not of its type (an Integer not whole or
    /// outside i32, a Boolean not 0 or 1), a Real not finite, or outside its declared range. The one
    /// check of a value against its declaration: the setters, a restored FMU state and the outputs after
    /// an evaluation all use it. It runs on every set value and every output of every evaluation, so the
    /// test is inlined and the message is built only on failure.
    #[inline]
    pub fn check_value(&self, value: f64) -> Option<String> {
        if self.holds(value) {
            None
        } else {
            Some(self.why_not(value))
        }
    }

    #[inline]
    fn holds(&self, value: f64) -> bool {
        let of_type = match self.ty {
            Type::Real => value.is_finite(),
            Type::Integer => value.fract() == 0.0 && (i32::MIN as f64..=i32::MAX as f64).contains(&value),
            Type::Boolean => value == 0.0 || value == 1.0,
        };
        of_type && !self.min.is_some_and(|min| value < min) && !self.max.is_some_and(|max| value > max)
    }

    #[cold]
    fn why_not(&self, value: f64) -> String {
        let name = self.name;
        match self.ty {
            Type::Real if !value.is_finite() => format!("{name} = {} is not a finite number", self.format_value(value)),
            Type::Integer if !(value.fract() == 0.0 && (i32::MIN as f64..=i32::MAX as f64).contains(&value)) => {
                format!("{name} = {value:?} is not an Integer")
            }
            Type::Boolean if value != 0.0 && value != 1.0 => format!("{name} = {value:?} is not a Boolean"),
            _ => {
                let min = self.min.map_or("-inf".into(), |m| self.format_value(m));
                let max = self.max.map_or("inf".into(), |m| self.format_value(m));
                format!("{name} = {} is outside its range [{min}, {max}]", self.format_value(value))
            }
        }
    }

    /// The value's textual form in log messages and XML (a Real in its shortest exact form: 1e300, not
    /// 301 digits).
    pub fn format_value(&self, value: f64) -> String {
        match self.ty {
            Type::Real => format!("{value:?}"),
            Type::Integer => format!("{}", value as i64),
            Type::Boolean => (if value != 0.0 { "true" } else { "false" }).to_string(),
        }
    }
}

impl<V: Copy + 'static> Variable<V> {
    /// The time derivative of the continuous state `state` (model exchange), calculated by the model.
    /// `now` lists the inputs and states it depends on (ModelStructure/Derivatives), `initially` the
    /// inputs and parameters it depends on during initialization.
    pub const fn derivative(mut self, state: V, now: &'static [V], initially: &'static [V]) -> Self {
        self.causality = Causality::Local;
        self.variability = Variability::Continuous;
        self.initial = Initial::Calculated;
        self.start = None;
        self.derivative_of = Some(state);
        self.output_dependencies = now;
        self.initial_dependencies = initially;
        self
    }
}
