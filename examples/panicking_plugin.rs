//! A Rust plugin that panics above 30 deg angle of attack: the export macro catches the panic and returns
//! -99, so the host reports an error instead of unwinding across the C boundary. Used by the tests.

use javelin::aero::Coefficients;

fn coefficients(alpha_rad: f64, _airspeed_mps: f64) -> Result<Coefficients, i32> {
    if alpha_rad.abs() > 30f64.to_radians() {
        panic!("this prototype has no data above 30 deg");
    }
    Ok(Coefficients { cl: 0.2 * alpha_rad, cd: 0.02, cm: -0.01 * alpha_rad })
}

javelin::export_javelin_model! {
    name: "Panicking prototype", maker: "tests",
    mass_kg: 0.8, length_m: 2.7, diameter_m: 0.029, cg_from_tip_m: 0.99, pitch_inertia_kgm2: 0.42,
    reference_area_m2: 0.0783, reference_length_m: 2.7, moment_reference_from_tip_m: 0.99,
    pitch_damping_cmq: 0.0,
    coefficients: coefficients,
}
