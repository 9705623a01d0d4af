//! The integration tests, as modules of one test crate: one binary to link instead of eight, which is most
//! of what a fresh `cargo test` costs on a small machine (docs/performance.md). Run one part with a filter,
//! e.g. `cargo test --test suite screens_golden::`.

mod architecture;
mod batch;
mod cli;
mod cli_errors;
mod common;
mod design_exact;
mod evaluate;
mod flight_physics;
mod golden;
mod hardening;
mod hardening3;
mod jobs;
mod modules;
mod optimiser;
mod outputs;
#[cfg(feature = "gui")]
mod panel;
mod plugins;
mod profile_physics;
mod profiles;
mod readme;
mod reports;
mod robustness;
mod screens_behaviour;
mod screens_golden;
mod screenshot;
mod spread;
mod throws;
mod toml_models;
mod track;
#[cfg(feature = "gui")]
mod window;
#[cfg(unix)]
mod yardstick;
