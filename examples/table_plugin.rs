//! A plugin that serves exactly the bundled men's table (apollo-men-800) through the C ABI: the tests fly
//! it against the TOML model and expect the same range to 1e-9 m. A template for a manufacturer whose
//! data are tables in another format: parse them once, then answer from memory.

use javelin::aero::Coefficients;
use javelin::catalog::{self, Model};
use std::sync::OnceLock;

fn table() -> &'static Model {
    static TABLE: OnceLock<Model> = OnceLock::new();
    TABLE.get_or_init(|| catalog::bundled("apollo-men-800").expect("bundled"))
}

fn coefficients(alpha_rad: f64, airspeed_mps: f64) -> Result<Coefficients, i32> {
    table().coefficients(alpha_rad, airspeed_mps).map(|l| l.coefficients).map_err(|_| 1)
}

javelin::export_javelin_model! {
    name: "Apollo 800 g new rules (men)", maker: "Apollo (reconstructed), via a plugin",
    mass_kg: 0.8, length_m: 2.7, diameter_m: 0.029, cg_from_tip_m: 0.99, pitch_inertia_kgm2: 0.42,
    reference_area_m2: 0.0783, reference_length_m: 2.7, moment_reference_from_tip_m: 0.99,
    pitch_damping_cmq: -0.15,
    coefficients: coefficients,
}
