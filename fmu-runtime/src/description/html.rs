//! documentation/index.html of an FMU: the model's own text plus the variable table, from the table.

use super::fmi2_xml::guid_with;
use super::fmi3_xml::token_with;
use super::starts::{declared, Starts};
use crate::core::log::CATEGORIES;
use crate::model::{Model, Type, VariableSet};

/// Text for HTML, inside elements and inside double-quoted attributes alike (the one escaper of the project).
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// What the page says differently for each standard.
struct Standard {
    version: &'static str,
    /// `fmi2` or `fmi3`: the prefix of the status names.
    prefix: &'static str,
    /// "GUID" or "instantiation token", and its value.
    token_name: &'static str,
    token: String,
    type_name: fn(Type) -> &'static str,
}

pub fn index_html<M: Model>() -> String {
    index_html_with::<M>(&[])
}

/// The page of a binary built with these start values (see [`model_description_with`](super::model_description_with)).
pub fn index_html_with<M: Model>(starts: Starts<M::Var>) -> String {
    let token = guid_with::<M>(starts);
    page::<M>(starts, Standard { version: "2.0", prefix: "fmi2", token_name: "GUID", token, type_name: Type::fmi_name })
}

/// The page of the FMI 3.0 FMU (the same binary's), with FMI 3.0's names.
pub fn index_html3<M: Model>() -> String {
    index_html3_with::<M>(&[])
}

/// [`index_html3`] of a binary built with these start values.
pub fn index_html3_with<M: Model>(starts: Starts<M::Var>) -> String {
    let token = token_with::<M>(starts);
    let standard = Standard {
        version: "3.0",
        prefix: "fmi3",
        token_name: "instantiation token",
        token,
        type_name: Type::fmi3_name,
    };
    page::<M>(starts, standard)
}

fn page<M: Model>(starts: Starts<M::Var>, standard: Standard) -> String {
    let info = &M::INFO;
    let mut rows = String::new();
    for &v in M::Var::ALL {
        let spec = declared(v, starts);
        let s = &spec;
        let show = |x: Option<f64>| x.map_or(String::new(), |x| s.format_value(x));
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(s.name),
            v.vr(),
            (standard.type_name)(s.ty),
            s.causality.fmi_name(),
            s.variability.fmi_name(),
            show(s.start),
            show(s.min),
            show(s.max),
            s.unit.unwrap_or(""),
            escape(s.description),
        ));
    }
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{id}</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}}
table{{border-collapse:collapse}}td,th{{border:1px solid #999;padding:.2em .5em;text-align:left}}
pre{{background:#f4f4f4;padding:.5em}}</style></head>
<body>
<h1>{id}</h1>
<p>{description}</p>
{body}
<h2>Variables</h2>
<table><tr><th>name</th><th>value reference</th><th>type</th><th>causality</th><th>variability</th><th>start</th><th>min</th><th>max</th><th>unit</th><th>description</th></tr>
{rows}</table>
<h2>FMI behaviour</h2>
<p>FMI {version}, co-simulation and model exchange; {token_name} <code>{guid}</code>. Values are checked when set: a value outside its range,
a non-finite number, an unknown value reference or a variable of another type is refused with
<code>{prefix}Error</code> and a log message naming the variable and the value, and nothing is changed.
A step whose result is not finite returns <code>{prefix}Discard</code> and keeps the state at its start.
FMU states can be saved, restored and serialized. Log categories: {categories}.</p>
</body></html>
"#,
        id = escape(info.identifier),
        description = escape(info.description),
        body = info.documentation_html,
        guid = standard.token,
        version = standard.version,
        token_name = standard.token_name,
        prefix = standard.prefix,
        categories = CATEGORIES.iter().map(|(name, _)| format!("<code>{name}</code>")).collect::<Vec<_>>().join(", "),
    )
}
