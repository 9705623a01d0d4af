//! The state vector, the release state, the heights of the javelin's ends, and the checks a state must pass.

use super::{BadRelease, End, FlightError, MAX_PITCH_RATE_DPS, MAX_SPEED_MPS, Release, Unphysical};
use crate::aero::AeroModel;
use crate::lanes::{self, Real, Splat};

/// The state vector (x, z, theta, u, w, q), SI units and radians.
pub type State = [f64; 6];

/// The release state xi(0).
#[inline]
pub fn initial_state(release: &Release) -> Result<State, FlightError> {
    let fields = [
        ("speed", release.speed_mps),
        ("release angle", release.angle_deg),
        ("attack angle", release.attack_deg),
        ("pitch rate", release.pitch_rate_dps),
        ("release height", release.height_m),
        ("wind", release.wind_mps),
    ];
    if let Some((name, v)) = fields.iter().find(|(_, v)| !v.is_finite()) {
        return Err(FlightError::BadRelease(BadRelease::NotFinite { what: name, value: *v }));
    }
    let vk = release.release_speed_mps();
    if vk <= 0.0 {
        return Err(FlightError::BadRelease(BadRelease::NoSpeed { vk_mps: vk }));
    }
    let psi = release.angle_deg.to_radians();
    let theta = psi + release.attack_deg.to_radians();
    Ok([0.0, release.height_m, theta, vk * psi.cos(), vk * psi.sin(), release.pitch_rate_dps.to_radians()])
}

/// The release state, refused when part of the javelin is at or below the ground.
#[inline(always)]
pub fn start(model: &dyn AeroModel, release: &Release) -> Result<State, FlightError> {
    let j = model.javelin();
    let y = initial_state(release)?;
    let (tip0, tail0) = end_heights(&y, j.cg_to_tip_m(), j.cg_to_tail_m());
    if tip0 <= 0.0 || tail0 <= 0.0 {
        let (end, height_m) = if tip0 <= tail0 { (End::Tip, tip0) } else { (End::Tail, tail0) };
        return Err(FlightError::BelowGround { end, height_m });
    }
    Ok(y)
}

/// The state's speed and pitch rate checked against [`MAX_SPEED_MPS`] and [`MAX_PITCH_RATE_DPS`].
pub(crate) fn check_physical(y: &State, t_s: f64) -> Result<(), FlightError> {
    if !y.iter().all(|v| v.is_finite()) {
        return Err(FlightError::NotFinite { t_s });
    }
    let speed = (y[3] * y[3] + y[4] * y[4]).sqrt();
    if speed > MAX_SPEED_MPS {
        return Err(FlightError::Unphysical { t_s, quantity: Unphysical::Speed, value: speed });
    }
    let q = y[5].to_degrees().abs();
    if q > MAX_PITCH_RATE_DPS {
        return Err(FlightError::Unphysical { t_s, quantity: Unphysical::PitchRate, value: q });
    }
    Ok(())
}

/// Where a state after a step may not pass [`check_physical`] (not finite, or a speed or pitch rate within a
/// hair of its limit or past it), for one flight or lane by lane: a few vector operations, so that both paths
/// call the check, which gives the error, only there (it decides every case near the limits).
#[inline(always)]
pub(crate) fn maybe_unphysical<T: Real>([x, z, theta, u, w, q]: [T; 6]) -> T::Mask {
    let c = Splat::like(x);
    let (max_v2, max_q) = (MAX_SPEED_MPS * MAX_SPEED_MPS, MAX_PITCH_RATE_DPS.to_radians());
    !lanes::all_finite(&[x, z, theta, u, w, q])
        | u.mul_add(u, w * w).gt(c.of(max_v2 * (1.0 - 1e-9)))
        | q.abs().gt(c.of(max_q * (1.0 - 1e-9)))
}

/// Heights of the tip and tail for a state.
#[inline(always)]
pub(crate) fn end_heights(y: &State, to_tip: f64, to_tail: f64) -> (f64, f64) {
    // The lanes' sine, not libm's: the batch path takes it on all its lanes at once, and finds the same heights.
    end_heights_at(y[1], lanes::sin_cos(y[2]).0, to_tip, to_tail)
}

/// Heights of the tip and tail from the CG height and sin(theta).
#[inline(always)]
pub(crate) fn end_heights_at(z: f64, sin_theta: f64, to_tip: f64, to_tail: f64) -> (f64, f64) {
    (z + to_tip * sin_theta, z - to_tail * sin_theta)
}

/// The height of the lower end, from the heights of the tip and tail: what the landing search drives to 0
/// (every path takes it here; the batch's check after a step is its lane-type twin).
#[inline(always)]
pub(crate) fn lowest_end((tip, tail): (f64, f64)) -> f64 {
    tip.min(tail)
}

/// An angle in degrees within -180 to 180 (the same bits when it is already there): a tumbling javelin's
/// inclination has turned many times by the time it lands.
pub fn wrap_deg(deg: f64) -> f64 {
    if (-180.0..=180.0).contains(&deg) { deg } else { deg - 360.0 * (deg / 360.0).round() }
}
