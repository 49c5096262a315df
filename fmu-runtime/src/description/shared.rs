//! What the FMI 2.0 and FMI 3.0 descriptions write alike, from the same table: the unit definitions, the
//! log categories, the default experiment, the set of initial unknowns, a dependency list's text, the
//! rendering, the token of a description and the check that the table may be described at all.

use super::guid::name_based;
use super::starts::Starts;
use crate::core::log::CATEGORIES;
use crate::model::{check_table, is_continuous_state, Causality, Initial, Model, VariableSet};
use serde::Serialize;

#[derive(Serialize)]
pub(super) struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<Unit>,
}

impl UnitDefinitions {
    pub(super) fn is_empty(&self) -> bool {
        self.units.is_empty()
    }

    /// Every unit a variable of the table names, once, sorted; the second with its SI base.
    pub(super) fn of<V: VariableSet>() -> Self {
        let mut names: Vec<&'static str> = V::ALL.iter().filter_map(|v| v.spec().unit).collect();
        names.sort_unstable();
        names.dedup();
        let units = names
            .into_iter()
            .map(|name| Unit { name, base: (name == "s").then_some(BaseUnit { s: Some(1) }) })
            .collect();
        UnitDefinitions { units }
    }

    /// A unit the writer itself names (FMI 3.0's `time` is in seconds), if not there yet.
    pub(super) fn add(&mut self, name: &'static str) {
        if !self.units.iter().any(|u| u.name == name) {
            self.units.push(Unit { name, base: (name == "s").then_some(BaseUnit { s: Some(1) }) });
            self.units.sort_by_key(|u| u.name);
        }
    }
}

#[derive(Serialize)]
struct Unit {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "BaseUnit", skip_serializing_if = "Option::is_none")]
    base: Option<BaseUnit>,
}

#[derive(Serialize)]
struct BaseUnit {
    #[serde(rename = "@s", skip_serializing_if = "Option::is_none")]
    s: Option<i32>,
}

#[derive(Serialize)]
pub(super) struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<Category>,
}

impl LogCategories {
    /// The runtime's categories (core/log.rs).
    pub(super) fn all() -> Self {
        LogCategories {
            categories: CATEGORIES.iter().map(|&(name, description)| Category { name, description }).collect(),
        }
    }
}

#[derive(Serialize)]
struct Category {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
pub(super) struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start: f64,
    #[serde(rename = "@stopTime")]
    stop: f64,
    #[serde(rename = "@stepSize")]
    step: f64,
}

impl DefaultExperiment {
    pub(super) fn of<M: Model>() -> Self {
        DefaultExperiment { start: 0.0, stop: M::INFO.default_stop_time, step: M::INFO.default_step_size }
    }
}

/// A Real's shortest round-trip text (`1e-10`, `15.0`): exact and readable.
pub(super) fn real_text(x: Option<f64>) -> Option<String> {
    x.map(|x| format!("{x:?}"))
}

/// The outputs, in table order.
pub(super) fn outputs<V: VariableSet>() -> Vec<V> {
    V::ALL.iter().copied().filter(|v| v.spec().causality == Causality::Output).collect()
}

/// The initial unknowns (FMI 2.0 §2.2.8, FMI 3.0 §2.4.8 alike for these tables): the calculated outputs,
/// the calculated continuous states and every state derivative, in table order.
pub(super) fn initial_unknowns<V: VariableSet>() -> Vec<V> {
    V::ALL
        .iter()
        .copied()
        .filter(|&v| {
            let s = v.spec();
            let calculated = s.initial == Initial::Calculated;
            (calculated && (s.causality == Causality::Output || is_continuous_state(v))) || s.derivative_of.is_some()
        })
        .collect()
}

/// A dependency list as the attribute's text: the numbers sorted, space-separated; empty for none (a
/// missing list would mean "depends on everything", and tools such as OMSimulator then see algebraic
/// loops in a feedback loop that has none).
pub(super) fn dependency_text(mut numbers: Vec<usize>) -> String {
    numbers.sort_unstable();
    numbers.iter().map(usize::to_string).collect::<Vec<_>>().join(" ")
}

/// The document as XML text, indented, with its declaration.
pub(super) fn render(doc: &impl Serialize) -> String {
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut serializer = quick_xml::se::Serializer::new(&mut xml);
    serializer.indent(' ', 2);
    doc.serialize(serializer).expect("a model description always serializes");
    xml.push('\n');
    xml
}

/// Panics if the table (or its declared input and output derivatives) breaks a rule of [`check_table`]:
/// that is a bug of the model, found by its tests.
fn check<M: Model>() {
    let checked = check_table::<M::Var>()
        .and_then(|()| M::INPUT_DERIVATIVES.check(Causality::Input))
        .and_then(|()| M::OUTPUT_DERIVATIVES.check(Causality::Output));
    if let Err(e) = checked {
        panic!("{}: invalid variable table: {e}", M::INFO.identifier);
    }
}

/// A standard's document of a model, written with this token and these start values.
pub(super) type Document<M, D> = fn(String, Starts<<M as Model>::Var>) -> D;

/// The token (GUID) of a description: the name-based UUID of the document written with an empty token.
pub(super) fn token_with<M: Model, D: Serialize>(starts: Starts<M::Var>, document: Document<M, D>) -> String {
    name_based(&render(&document(String::new(), starts)))
}

/// The complete description, naming its own token; the table checked first ([`check`]).
pub(super) fn described_with<M: Model, D: Serialize>(starts: Starts<M::Var>, document: Document<M, D>) -> String {
    check::<M>();
    render(&document(token_with::<M, D>(starts, document), starts))
}
