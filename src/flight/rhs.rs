//! The right-hand side xi' = f(xi): the air-relative velocity and the angle of attack ([`Air`]), the forces and
//! the rates ([`Dynamics::rates`]), written once over [`Real`] for the single flight and the batch's lanes.

use super::{Environment, State, StepError, WindProfile};
use crate::aero::{AeroModel, Coefficients, Lookup};
use crate::kernel::RowGuess;
use crate::lanes::{self, Real, Splat};
use std::f64::consts::PI;

/// Everything the right-hand side computes on the way, for the samples.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Aux {
    pub(super) v: f64,
    /// Air-relative horizontal velocity; psi_a = atan2(w, ua) is computed only for samples.
    pub(super) ua: f64,
    pub(super) alpha: f64,
    pub(super) lift: f64,
    pub(super) drag: f64,
    pub(super) moment: f64,
    pub(super) c: Coefficients,
    pub(super) clamped: bool,
}

/// The air-relative velocity of one flight (or of each lane of a batch) and the angle of attack: what the
/// model is asked at.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Air<T> {
    /// Air-relative horizontal velocity, m/s; psi_a = atan2(w, ua).
    pub(crate) ua: T,
    /// V^2.
    pub(crate) v2: T,
    /// Air speed V, m/s.
    pub(crate) v: T,
    /// alpha = theta - psi_a in (-pi, pi], rad.
    pub(crate) alpha: T,
    /// V sin alpha and V cos alpha, from theta and the air velocity (sin(theta - psi_a) with cos psi_a = ua / V
    /// and sin psi_a = w / V): they wait for sin and cos of the stage's theta, not for atan2 and alpha.
    pub(crate) v_sin: T,
    pub(crate) v_cos: T,
}

impl<T: Real> Air<T> {
    /// From the air-relative velocity and the attitude; theta - psi_a is brought to (-pi, pi] as `wrap` says.
    #[inline(always)]
    pub(crate) fn new(ua: T, w: T, theta: T, wrap: Wrap) -> Air<T> {
        let v2 = ua * ua + w * w;
        // theta - atan2 in one (crate::lanes: atan2 within a few ulp of libm, without its branches, the
        // subtraction fused into its last operation). atan2(0, 0) = 0, so a javelin at rest in the air has
        // alpha = theta.
        let a = lanes::less_atan2(theta, w, ua);
        let alpha = match wrap {
            Wrap::Near => {
                let c = Splat::like(theta);
                T::select(c.of(PI).lt(a), a - c.of(2.0 * PI), T::select(a.le(c.of(-PI)), a + c.of(2.0 * PI), a))
            }
            Wrap::Any => a.map_each(wrap_angle),
        };
        let (st, ct) = lanes::sin_cos(theta);
        let v_sin = st.mul_add(ua, -(ct * w));
        let v_cos = ct.mul_add(ua, st * w);
        Air { ua, v2, v: v2.sqrt(), alpha, v_sin, v_cos }
    }

    /// Too slow for air forces (and for the direction of the air velocity to mean anything).
    #[inline(always)]
    pub(crate) fn slow(&self) -> T::Mask {
        self.v.le(Splat::like(self.v).of(1e-9))
    }
}

/// The rates of u, w and q of one flight (or of each lane), and what was computed on the way.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rates<T> {
    pub(crate) du: T,
    pub(crate) dw: T,
    pub(crate) dq: T,
    lift: T,
    drag: T,
    moment: T,
}

/// How [`Air::new`] wraps theta - psi_a to (-pi, pi].
#[derive(Debug, Clone, Copy)]
pub(crate) enum Wrap {
    /// One add or subtract of a turn, without a branch: right when |theta| <= 2 pi (psi_a is in (-pi, pi],
    /// so theta - psi_a is within a turn of the range). The batch path's usual case.
    Near,
    /// [`wrap_angle`], any angle.
    Any,
}

/// Wraps an angle to (-pi, pi].
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    // theta - psi_a is within a turn of the range almost always: one add instead of a remainder.
    if a > -PI && a <= PI {
        a
    } else if a > PI && a <= 3.0 * PI {
        a - 2.0 * PI
    } else if a <= -PI && a > -3.0 * PI {
        a + 2.0 * PI
    } else {
        let r = a.rem_euclid(2.0 * PI);
        if r > PI { r - 2.0 * PI } else { r }
    }
}

/// The right-hand side xi' = f(xi) for one model, release wind and environment.
#[derive(Clone)]
pub(crate) struct Dynamics<'a> {
    pub(crate) model: &'a dyn AeroModel,
    /// A table model's tables, looked up inline instead of through the trait (same answers, to rounding).
    pub(crate) table: Option<crate::kernel::UniformTables<'a>>,
    pub(crate) ref_len: f64,
    pub(crate) cg_minus_ref: f64,
    pub(crate) g: f64,
    pub(crate) wind_1m: f64,
    pub(crate) profile: WindProfile,
    /// The rates' constant factors, formed once here (the same expressions, so the same bits): rho S / 2,
    /// the damping's rho S l Cmq l / 4, and rho S / 2m. Formed in the right-hand side, they were scalar
    /// multiplications a stage that the compiler did not hoist.
    half_rho_s: f64,
    damping_k: f64,
    half_rho_s_per_m: f64,
    /// The pitch rate's factors (over the inertia): rho S (cg - ref) / 2I on CL V cos alpha and CD V sin alpha,
    /// rho S l / 2I on CM V^2, and the damping's over I on V q.
    arm_k: f64,
    pitch_k: f64,
    damping_i: f64,
}

impl<'a> Dynamics<'a> {
    pub(crate) fn new(model: &'a dyn AeroModel, wind_1m: f64, env: &Environment) -> Self {
        let j = model.javelin();
        let r = model.reference();
        let (rho, area, ref_len, cmq, inv_mass) =
            (env.rho_kgm3, r.reference_area_m2, r.reference_length_m, r.pitch_damping_cmq, 1.0 / j.mass_kg);
        let inv_inertia = 1.0 / j.pitch_inertia_kgm2;
        let cg_minus_ref = j.cg_from_tip_m - r.moment_reference_from_tip_m;
        let damping_k = 0.5 * rho * area * ref_len * cmq * 0.5 * ref_len;
        Dynamics {
            model,
            table: crate::kernel::UniformTables::new(model),
            ref_len: r.reference_length_m,
            cg_minus_ref,
            g: env.g_mps2,
            wind_1m,
            profile: env.wind_profile,
            half_rho_s: 0.5 * rho * area,
            damping_k,
            half_rho_s_per_m: 0.5 * rho * area * inv_mass,
            arm_k: 0.5 * rho * area * cg_minus_ref * inv_inertia,
            pitch_k: 0.5 * rho * area * ref_len * inv_inertia,
            damping_i: damping_k * inv_inertia,
        }
    }

    /// The right-hand side at one state: the derivatives and what was computed on the way. `row` is the
    /// flight's guess of its table row (`kernel::RowGuess`: a hint, never an answer), the flight's own state
    /// beside the shared `Dynamics`.
    #[inline(always)]
    pub(super) fn eval(&self, y: &State, row: &RowGuess) -> Result<(State, Aux), StepError> {
        self.eval_air(y, self.air_u(y[3], y[1], self.wind_1m), row)
    }

    /// [`Dynamics::eval`] with the air-relative horizontal velocity `ua` given (an RK4 stage's, from
    /// [`Dynamics::stage_air_u`]).
    #[inline(always)]
    pub(super) fn eval_air(&self, y: &State, ua: f64, row: &RowGuess) -> Result<(State, Aux), StepError> {
        let [_, _, theta, u, w, q] = *y;
        let air = Air::new(ua, w, theta, Wrap::Any);
        if !lanes::all_finite(&[air.v2, theta]) {
            // Checked here so that the model is never asked about a non-finite state (and not blamed for it).
            return Err(StepError::NotFinite);
        }
        let (c, clamped) = match (&self.table, air.slow()) {
            (_, true) => (Coefficients { cl: 0.0, cd: 0.0, cm: 0.0 }, false),
            (Some(t), false) => t.lookup_guessed(air.alpha, air.v, row),
            (None, false) => {
                let Lookup { coefficients, clamped_alpha } = self.model.coefficients(air.alpha, air.v)?;
                (coefficients, clamped_alpha)
            }
        };
        let r = self.rates(&air, w, q, c);
        let aux =
            Aux { v: air.v, ua: air.ua, alpha: air.alpha, lift: r.lift, drag: r.drag, moment: r.moment, c, clamped };
        Ok(([u, w, q, r.du, r.dw, r.dq], aux))
    }

    /// The rates of u, w and q of one flight, or of every lane of a batch (the same code), from the air-relative
    /// velocity and the model's coefficients there; no air forces below 1e-9 m/s.
    #[inline(always)]
    pub(crate) fn rates<T: Real>(&self, air: &Air<T>, w: T, q: T, c: Coefficients<T>) -> Rates<T> {
        let k = Splat::like(w);
        let Air { ua, v2, v, v_sin, v_cos, .. } = *air;
        // Below 1e-9 m/s the air exerts nothing: the dynamic pressure and the speed the forces see are 0.
        let slow = air.slow();
        let (vf, v2f) = (v.zero_where(slow), v2.zero_where(slow));
        let qs = k.of(self.half_rho_s) * v2f;
        let lift = qs * c.cl;
        let drag = qs * c.cd;
        // The normal force L cos alpha + D sin alpha is q S V (CL V cos alpha + CD V sin alpha) / V^2 = rho S V / 2
        // (CL V cos alpha + CD V sin alpha): no sin_cos of alpha, no division.
        let half_rho_s_v = k.of(self.half_rho_s) * vf;
        // The damping q S l Cmq (q l / 2V) with q S / V = rho S V / 2: no division by V.
        let damping = k.of(self.damping_k) * vf;
        let normal = c.cl.mul_add(half_rho_s_v * v_cos, c.cd * (half_rho_s_v * v_sin));
        let moment = qs * k.of(self.ref_len) * c.cm + normal * k.of(self.cg_minus_ref) + damping * q;
        // The pitch rate's derivative is the moment over the inertia: written as three fused multiply-adds from
        // the coefficients, each of CM, CD and CL times its factor (all known before the model answers, each
        // one product of V, V^2 or V q by a constant formed once, `Dynamics::new`), on the step's chain of
        // dependent operations. (The moment and the forces above are the samples'; the batch does not use
        // them, and the compiler leaves them out of its right-hand side.)
        let arm = k.of(self.arm_k) * vf;
        let dq = c.cl.mul_add(
            arm * v_cos,
            c.cd.mul_add(arm * v_sin, c.cm.mul_add(k.of(self.pitch_k) * v2f, k.of(self.damping_i) * vf * q)),
        );
        // du = (-D cos psi_a - L sin psi_a) / m and dw = (L cos psi_a - D sin psi_a) / m - g, with cos psi_a =
        // ua / V and sin psi_a = w / V: q S / m times them is rho S V / 2m times ua and w, no division by V
        // either. Those factors do not wait for the model: the rates are then two fused multiply-adds from
        // the coefficients, on the step's chain of dependent operations.
        let qm = k.of(self.half_rho_s_per_m) * vf;
        let (fc, fs) = (qm * ua, qm * w);
        Rates {
            du: (-c.cd).mul_add(fc, -(c.cl * fs)),
            dw: c.cl.mul_add(fc, (-c.cd).mul_add(fs, k.of(-self.g))),
            dq,
            lift,
            drag,
            moment,
        }
    }

    /// The air-relative horizontal velocity of a state with horizontal velocity `u` at height `z`, in a wind
    /// of `wind` at 1 m (one flight's, or each lane's).
    #[inline(always)]
    pub(crate) fn air_u<T: Real>(&self, u: T, z: T, wind: T) -> T {
        match self.profile {
            WindProfile::Uniform => u - wind,
            WindProfile::PowerLaw { exponent } => u - wind * z.map_each(|z| z.max(0.1).powf(exponent)),
        }
    }

    /// [`Dynamics::air_u`] at an RK4 stage y + c k, whose own u and z are `u` and `z`, from `ua`, y's: in a
    /// uniform wind (u - wind) + c du, so that the wind's subtraction is not on the step's chain of dependent
    /// operations (`docs/performance-log.md`, tenth round). The batch's stages are the same code.
    #[inline(always)]
    pub(crate) fn stage_air_u<T: Real>(&self, ua: T, c: T, du: T, (u, z, wind): (T, T, T)) -> T {
        match self.profile {
            WindProfile::Uniform => c.mul_add(du, ua),
            WindProfile::PowerLaw { .. } => self.air_u(u, z, wind),
        }
    }
}
