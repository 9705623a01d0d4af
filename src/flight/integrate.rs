//! The integrator: the classic RK4 step, the flight's loop from release to the step where it comes down
//! ([`simulate`]), the apex inside a step, and fixed-step propagation ([`propagate`]).

use super::contact::contact;
use super::record::sample;
use super::rhs::{Aux, Dynamics};
use super::{
    BadSetting, Contact, Environment, Flight, FlightError, MAX_TIME_S, Release, Settings, State, StepError, Summary,
    check_physical, end_heights, initial_state, landed_ahead, lowest_end, maybe_unphysical, start, wrap_deg,
};
use crate::aero::AeroModel;
use crate::kernel::RowGuess;

impl Dynamics<'_> {
    /// One classic RK4 step of size `h`; also returns what the first stage saw at `y` and whether any
    /// stage clamped alpha. `row` as for [`Dynamics::eval`].
    #[inline(always)]
    pub(super) fn rk4(&self, y: &State, h: f64, row: &RowGuess) -> Result<(State, Aux, bool), StepError> {
        let wind = self.wind_1m;
        let ua = self.air_u(y[3], y[1], wind);
        let (k1, aux) = self.eval_air(y, ua, row)?;
        let y2 = axpy(y, 0.5 * h, &k1);
        let (k2, a2) = self.eval_air(&y2, self.stage_air_u(ua, 0.5 * h, k1[3], (y2[3], y2[1], wind)), row)?;
        let y3 = axpy(y, 0.5 * h, &k2);
        let (k3, a3) = self.eval_air(&y3, self.stage_air_u(ua, 0.5 * h, k2[3], (y3[3], y3[1], wind)), row)?;
        let y4 = axpy(y, h, &k3);
        let (k4, a4) = self.eval_air(&y4, self.stage_air_u(ua, h, k3[3], (y4[3], y4[1], wind)), row)?;
        let mut out = *y;
        for i in 0..6 {
            out[i] = rk4_update(y[i], h / 6.0, k1[i], k2[i], k3[i], k4[i]);
        }
        Ok((out, aux, aux.clamped || a2.clamped || a3.clamped || a4.clamped))
    }
}

/// A stage's state y + h k, each component with one rounding (as the batch path's stages).
#[inline]
fn axpy(y: &State, h: f64, k: &State) -> State {
    let mut o = *y;
    for i in 0..6 {
        o[i] = h.mul_add(k[i], y[i]);
    }
    o
}

/// One component of an RK4 step, y + h/6 (k1 + 2 k2 + 2 k3 + k4), as both paths compute it (the same
/// bits): two fused multiply-adds and two adds.
#[inline(always)]
pub(crate) fn rk4_update(y: f64, h6: f64, k1: f64, k2: f64, k3: f64, k4: f64) -> f64 {
    h6.mul_add((k2 + k3).mul_add(2.0, k1 + k4), y)
}

/// The top of the CG's path inside a step, from the cubic Hermite through (z, w) at both ends; `None`
/// when w does not change sign from + to - in the step.
fn apex_in_step(y0: &State, y1: &State, h: f64) -> Option<(f64, f64)> {
    let (z0, w0, z1, w1) = (y0[1], y0[4], y1[1], y1[4]);
    if !(w0 > 0.0 && w1 <= 0.0) {
        return None;
    }
    // Hermite on s in [0, 1]: p(s) = h00 z0 + h10 h w0 + h01 z1 + h11 h w1. Solve p'(s) = 0.
    let (m0, m1) = (h * w0, h * w1);
    // p'(s) = a s^2 + b s + c
    let a = 6.0 * z0 + 3.0 * m0 - 6.0 * z1 + 3.0 * m1;
    let b = -6.0 * z0 - 4.0 * m0 + 6.0 * z1 - 2.0 * m1;
    let c = m0;
    let s = if a.abs() < 1e-14 {
        -c / b
    } else {
        let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
        let r1 = (-b + disc) / (2.0 * a);
        let r2 = (-b - disc) / (2.0 * a);
        if (0.0..=1.0).contains(&r1) { r1 } else { r2 }
    }
    .clamp(0.0, 1.0);
    let (s2, s3) = (s * s, s * s * s);
    let z = (2.0 * s3 - 3.0 * s2 + 1.0) * z0 + (s3 - 2.0 * s2 + s) * m0 + (-2.0 * s3 + 3.0 * s2) * z1 + (s3 - s2) * m1;
    let x = y0[0] + s * (y1[0] - y0[0]);
    Some((z, x))
}

/// The highest CG point so far, m: (height, x).
#[derive(Debug, Clone, Copy)]
struct Apex {
    z_m: f64,
    x_m: f64,
}

impl Apex {
    /// Takes in the top of the step from `y0` to `y1` of size `h`, if the CG passed one there.
    fn update(&mut self, y0: &State, y1: &State, h: f64) {
        if let Some((z, x)) = apex_in_step(y0, y1, h)
            && z > self.z_m
        {
            (self.z_m, self.x_m) = (z, x);
        }
    }
}

fma_dispatch! {
    /// Flies one release. The flight ends at the first contact of tip or tail with the ground, located
    /// inside the last step to better than a micrometre.
    pub fn simulate(
        model: &dyn AeroModel,
        release: &Release,
        env: &Environment,
        settings: &Settings,
    ) -> Result<Flight, FlightError> => simulate_generic
}

/// [`simulate`]: the loop below only steps (the state before the step, the step, the checks, the
/// bookkeeping). The landing is found once, after the loop, inside the step where the lower end went below
/// the ground.
#[inline(always)]
fn simulate_generic(
    model: &dyn AeroModel,
    release: &Release,
    env: &Environment,
    settings: &Settings,
) -> Result<Flight, FlightError> {
    settings.check()?;
    let dt = settings.dt_s;
    let j = model.javelin();
    let (to_tip, to_tail) = (j.cg_to_tip_m(), j.cg_to_tail_m());
    let mut y = start(model, release)?;
    let dynamics = Dynamics::new(model, release.wind_mps, env);
    let row = RowGuess::default();
    let mut samples = Vec::new();
    if settings.record_samples {
        samples.reserve(((8.0 / dt) as usize).min(1 << 16) + 2);
    }
    let mut apex = Apex { z_m: y[1], x_m: 0.0 };
    let mut steps = 0usize;
    let mut clamped_steps = 0usize;
    let max_steps = (settings.max_time_s / dt).ceil() as usize;
    // Above an arm's length neither end can touch, whatever theta is (|sin theta| <= 1): the ends' heights,
    // a sine, only below it (the batch's habit, `batch::step_checks`; the same steps end the loop).
    let arm = to_tip.max(to_tail);
    // Step until the lower end is at or below the ground after a step; `y1` is the state after that step.
    let y1 = loop {
        if steps >= max_steps {
            return Err(FlightError::NoLanding { max_time_s: settings.max_time_s });
        }
        let t = steps as f64 * dt;
        let (y1, aux, clamped) = dynamics.rk4(&y, dt, &row).map_err(|e| e.at(t))?;
        if settings.record_samples {
            samples.push(sample(t, &y, &aux));
        }
        // The check, which gives the error, only where a few operations find the state may fail it.
        if maybe_unphysical(y1) {
            check_physical(&y1, t + dt)?;
        }
        clamped_steps += usize::from(clamped);
        if y1[1] <= arm && lowest_end(end_heights(&y1, to_tip, to_tail)) <= 0.0 {
            break y1;
        }
        apex.update(&y, &y1, dt);
        y = y1;
        steps += 1;
    };
    let t = steps as f64 * dt;
    let Contact { h, state: yc, end, range_m } = contact(&dynamics, &row, (&y, &y1), (t, dt), (to_tip, to_tail))?;
    landed_ahead(end, range_m)?;
    apex.update(&y, &yc, h);
    let (_, aux_c) = dynamics.eval(&yc, &row).map_err(|e| e.at(t + h))?;
    let last = sample(t + h, &yc, &aux_c);
    if settings.record_samples {
        samples.push(last);
    }
    Ok(Flight {
        release: *release,
        summary: Summary {
            release_speed_mps: release.release_speed_mps(),
            range_m,
            first_contact: end,
            flight_time_s: t + h,
            landing_theta_deg: wrap_deg(last.theta_deg),
            landing_gamma_deg: last.gamma_deg,
            landing_alpha_deg: last.alpha_deg,
            apex_m: apex.z_m,
            apex_x_m: apex.x_m,
            steps: steps + 1,
            clamped_steps,
        },
        samples,
    })
}

fma_dispatch! {
    /// Integrates with fixed steps to `t_end` (a whole number of steps) without looking for the ground: for
    /// convergence checks and for screens that show the state at a given time. The step is checked as
    /// [`Settings::check`] does, and `t_end_s` must be 0 to [`MAX_TIME_S`].
    pub fn propagate(
        model: &dyn AeroModel,
        release: &Release,
        env: &Environment,
        t_end_s: f64,
        dt_s: f64,
    ) -> Result<State, FlightError> => propagate_generic
}

#[inline(always)]
fn propagate_generic(
    model: &dyn AeroModel,
    release: &Release,
    env: &Environment,
    t_end_s: f64,
    dt_s: f64,
) -> Result<State, FlightError> {
    Settings { dt_s, ..Settings::default() }.check()?;
    if !(t_end_s.is_finite() && (0.0..=MAX_TIME_S).contains(&t_end_s)) {
        return Err(FlightError::BadSettings(BadSetting {
            what: "end time",
            value_s: t_end_s,
            allowed_s: [0.0, MAX_TIME_S],
        }));
    }
    let (d, row) = (Dynamics::new(model, release.wind_mps, env), RowGuess::default());
    let mut y = initial_state(release)?;
    let n = (t_end_s / dt_s).round() as usize;
    for i in 0..n {
        y = d.rk4(&y, dt_s, &row).map_err(|e| e.at(i as f64 * dt_s))?.0;
    }
    Ok(y)
}
