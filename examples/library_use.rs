//! Using the simulator as a library: fly a release, optimise it, and print what a coach would want.
//! Run: `cargo run --example library_use`

use javelin::catalog;
use javelin::flight::{Environment, Release, Settings, simulate};
use javelin::optimise::{OptimiseOptions, optimise};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = catalog::find("aerodyne-ladies-600")?;
    let release = Release { speed_mps: 25.0, angle_deg: 37.0, attack_deg: 6.0, height_m: 1.7, ..Release::default() };
    let env = Environment::default();
    let flight = simulate(&*model, &release, &env, &Settings::default())?;
    println!(
        "{}: {:.2} m, {} first",
        model.javelin().name,
        flight.summary.range_m,
        flight.summary.first_contact.as_str()
    );
    let best = optimise(&*model, &release, &env, &OptimiseOptions::default())?;
    println!(
        "best: psi(0) {:.1} deg, alpha_K(0) {:.1} deg, q(0) {:.1} deg/s -> {:.2} m ({:+.2} m)",
        best.optimum.angle_deg, best.optimum.attack_deg, best.optimum.pitch_rate_dps, best.optimum.range_m, best.gain_m
    );
    Ok(())
}
