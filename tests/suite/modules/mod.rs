//! Each module's own tests, kept beside the integration tests so that `cargo test` builds the crate once
//! (a library's unit tests compile the whole crate a second time).

mod batch;
mod dsc;
mod fb;
mod files;
mod flight;
mod inputs;
mod kernel;
mod lanes;
mod prefs;
mod report;
mod report_contour;
mod rules;
mod screens_draw;
mod screens_title;
mod sha256;
mod spread;
mod text;
mod throws;
