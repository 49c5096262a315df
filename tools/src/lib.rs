//! The offline side of the project: gain design and its certificates ([`design`]), packaging FMUs
//! ([`package`]) and checking their descriptions ([`models`]), the
//! experiment as an SSP archive ([`ssp`]). The command line over these (`src/cli/`, the binary) parses
//! arguments and prints; these modules do neither.

pub mod cosim;
pub mod design;
pub mod models;
pub mod package;
pub mod platform;
pub mod report;
pub mod ssp;
