//! A prototype javelin as a Rust plugin (crate-type cdylib), exported through the C ABI version 1.
//!
//! Build: `cargo build --release --example rust_plugin`, then
//! `javelin fly --model target/release/examples/librust_plugin.so`.
//! The model: a slender body whose normal force grows linearly and then with the cross-flow, whose drag is
//! skin friction plus the normal force's share, and whose centre of pressure moves aft with incidence.

use javelin::aero::Coefficients;

fn coefficients(alpha_rad: f64, airspeed_mps: f64) -> Result<Coefficients, i32> {
    // Skin friction falls slowly with Reynolds number (air speed).
    let cf = 0.017 * (25.0 / airspeed_mps.max(5.0)).powf(0.2);
    let (s, c) = alpha_rad.sin_cos();
    let cn = 0.05 * s * c + 0.28 * s * s.abs();
    let ca = cf * c * c.abs();
    // Centre of pressure: 3 cm behind the CG at small alpha, 12 cm at 90 deg.
    let lever_m = 0.03 + 0.09 * s.abs();
    Ok(Coefficients { cl: cn * c - ca * s, cd: (cn * s + ca * c).abs(), cm: -cn * lever_m / 2.6 })
}

javelin::export_javelin_model! {
    name: "Prototype R-2 (men, Rust plugin)", maker: "Example Javelins Ltd",
    mass_kg: 0.8, length_m: 2.6, diameter_m: 0.03, cg_from_tip_m: 0.98, pitch_inertia_kgm2: 0.40,
    reference_area_m2: 0.078, reference_length_m: 2.6, moment_reference_from_tip_m: 0.98,
    pitch_damping_cmq: -0.2,
    coefficients: coefficients,
}
