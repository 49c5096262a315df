//! What an FMU says about itself, written from its variable table: the GUID, the start values of a build,
//! one description writer per standard (FMI 2.0's and FMI 3.0's modelDescription.xml) and the documentation page.
//! Imports [`model`](crate::model) and [`core`](crate::core) (the log categories).
//!
//! | file | holds | imports |
//! |---|---|---|
//! | guid.rs | the name-based UUID of a description, cached per model and standard | - |
//! | starts.rs | [`Starts`]: start values fixed when a binary is built | model |
//! | shared.rs | what both descriptions write alike: units, log categories, default experiment, initial unknowns, rendering | core, model |
//! | fmi2_xml.rs | FMI 2.0's modelDescription.xml and GUID | guid, shared, starts, model |
//! | fmi3_xml.rs | FMI 3.0's modelDescription.xml and instantiation token | guid, shared, starts, model |
//! | html.rs | documentation/index.html, in each standard's words | fmi2_xml, fmi3_xml, starts, core, model |

mod fmi2_xml;
mod fmi3_xml;
mod guid;
mod html;
mod shared;
mod starts;

pub use fmi2_xml::{guid, guid_of, guid_with, model_description, model_description_with};
pub use fmi3_xml::{model_description3, model_description3_with, token, token_of, token_with};
pub use html::{escape, index_html, index_html3, index_html3_with, index_html_with};
pub use starts::{declared, Starts};
