//! The batch path (docs/performance.md): many independent releases flown together, `LANES` at a time in
//! structure-of-arrays lanes, for maps, sensitivities and everything else that flies many flights.
//!
//! The right-hand side of one flight is a chain of dependent operations (air velocity, `atan2`, table,
//! forces, next stage): one flight cannot keep the machine busy. Sixteen flights side by side can: the
//! right-hand side is the single flight's own code on a lane type (`crate::lanes::Wide`: AVX2 registers
//! where the CPU has them), every operation vector instructions over all the lanes, `atan2` and `sin_cos` the
//! branch-free polynomials of `crate::lanes`, a uniform table looked up inline and any other model asked
//! for all the lanes in one call ([`crate::aero::AeroModel::coefficients_lanes`]). A lane whose flight has
//! landed (or failed) is refilled with the next release at once, so the lanes stay full.
//!
//! The landing is found as the single flight finds it (`flight::ContactSearch` inside the last step), a
//! search a flight; the flights that come down wait until sixteen have, and each round of their searches'
//! trial steps is one RK4 step of the lane type. The same arithmetic on the same numbers: the batch gives
//! the single flight's range and first contact (tests: 10 000 random releases on every bundled model and a
//! plugin, where they agree to the bit).
//!
//! *Architecture invariant*: same physics, same checks. Every rule of [`flight::simulate`] holds here too
//! (settings checked, unphysical and non-finite states end a flight, the time limit), with the same errors.

// Loops over lane indices are the form the compiler vectorises (several arrays indexed alike).
#![allow(clippy::needless_range_loop)]

use crate::aero::{AeroModel, Coefficients, LaneCoefficients};
use crate::flight::{
    self, Air, ContactSearch, Dynamics, Environment, FlightError, Release, Settings, State, StepError, Wrap, rk4_update,
};
use crate::lanes::{self, L, LANES, Lanes, Parts, Real, Splat, Split, Whole, Wide, WideMask};
use rayon::prelude::*;
use std::f64::consts::PI;

mod outcome;
pub use outcome::{Landing, LanePath, Outcome};

/// The six states of every lane, structure of arrays.
type Soa = [L; 6];

/// A value that starts a cache line (64 bytes): the lanes' states, for the steps' 32-byte loads and stores.
/// On 8-byte boundaries (the arrays' own), a quarter of those straddle two lines, and a load of the rates a
/// right-hand side has just stored there waited for the store to be written instead of taking it from the
/// store buffer (`docs/performance-log.md`, sixth round).
#[repr(align(64))]
struct Lines<T>(T);

/// The constant part of the right-hand side, the wind of each lane, and the token of the lane type `V` (proof
/// that this CPU has its instructions: what every lane value is made with).
struct Rhs<'a, V: Call> {
    d: Dynamics<'a>,
    /// Wind at 1 m, lane by lane (its profile is `d`'s).
    wind: L,
    tk: V::Token,
}

impl<V: Call> Rhs<'_, V> {
    /// The rates of u, w and q of part `p`'s lanes (`lanes::Parts`; the rates of x, z and theta are u, w and
    /// q themselves) into those lanes of `out`, and where alpha was clamped (a mask: the step makes bits of
    /// the four stages' masks once, 0.85% of a flight's instructions against bits a stage).
    ///
    /// This is the single flight's right-hand side ([`Air::new`], the model, [`Dynamics::rates`]) on the
    /// part's lane type instead of `f64`: the same code, each operation vector instructions over the part's
    /// lanes (`docs/performance-log.md` has the measurements of the lane groups).
    ///
    /// Inlined only into the lane type's [`Call::eval`], which the steps call.
    #[inline(always)]
    fn eval_inline<S: Parts, H: Steps>(
        &self,
        s: S,
        y: &Soa,
        st: &mut Stage<'_, H>,
        p: usize,
        out: &mut [L; 3],
    ) -> PartRates<S> {
        let d = &self.d;
        let wind = s.load(&self.wind, p);
        let (theta, w, q, ua) = match st {
            Stage::First { ua: ua_out } => {
                let ua = d.air_u(s.load(&y[3], p), s.load(&y[1], p), wind);
                s.store(ua, ua_out, p);
                (s.load(&y[2], p), s.load(&y[4], p), s.load(&y[5], p), ua)
            }
            Stage::Next { h, from, a, ua, into } => {
                // The stage's state y + h k, k = (u, w, q of `from`, the rates `a`), one rounding a component
                // as the single flight's stages; x is not needed (nothing depends on it, and the step's update
                // takes the stages' velocities).
                let hp = h.part(s, p);
                let z = hp.mul_add(s.load(&from[4], p), s.load(&y[1], p));
                let theta = hp.mul_add(s.load(&from[5], p), s.load(&y[2], p));
                let du = s.load(&a[0], p);
                let u = hp.mul_add(du, s.load(&y[3], p));
                let w = hp.mul_add(s.load(&a[1], p), s.load(&y[4], p));
                let q = hp.mul_add(s.load(&a[2], p), s.load(&y[5], p));
                // Only the velocities are read again: by the next stage (w and q, for its z and theta) and by
                // the step's update (u, w and q).
                for (i, v) in [(3, u), (4, w), (5, q)] {
                    s.store(v, &mut into[i], p);
                }
                (theta, w, q, d.stage_air_u(s.load(ua, p), hp, du, (u, z, wind)))
            }
        };
        // |theta| <= 2 pi and psi_a in (-pi, pi]: theta - psi_a is within a turn of the range, one add wraps it.
        let near = <S::P as Real>::all(theta.abs().le(Splat::like(theta).of(2.0 * PI)));
        let air = Air::new(ua, w, theta, if near { Wrap::Near } else { Wrap::Any });
        let bad = !lanes::all_finite(&[air.v2, theta]);
        if s.any(bad) {
            // The model is never asked about a non-finite state.
            return Err((s.bits(bad, p).trailing_zeros() as usize, StepError::NotFinite));
        }
        let (c, look_clamped) = match &d.table {
            Some(t) => t.lookup(air.alpha, air.v),
            None => {
                // Any other model answers all lanes at once; the lanes of other parts (none when the lanes are
                // taken whole, as `rk4` takes them for such a model) ask what the part's first lane asks, and
                // their answers are ignored.
                let n = LANES / S::N;
                let (mut alpha, mut v) = ([0.0; LANES], [0.0; LANES]);
                s.store(air.alpha, &mut alpha, p);
                s.store(air.v, &mut v, p);
                for i in 0..LANES {
                    if i / n != p {
                        (alpha[i], v[i]) = (alpha[p * n], v[p * n]);
                    }
                }
                let mut c = LaneCoefficients::default();
                let mut look_clamped = [false; LANES];
                d.model
                    .coefficients_lanes(&alpha, &v, &mut c, &mut look_clamped)
                    .map_err(|(i, e)| (if i / n == p { i } else { p * n }, StepError::Aero(e)))?;
                (
                    Coefficients { cl: s.load(&c.cl, p), cd: s.load(&c.cd, p), cm: s.load(&c.cm, p) },
                    s.mask_of(&look_clamped, p),
                )
            }
        };
        let r = d.rates(&air, w, q, c);
        s.store(r.du, &mut out[0], p);
        s.store(r.dw, &mut out[1], p);
        s.store(r.dq, &mut out[2], p);
        Ok(look_clamped & !air.slow())
    }

    /// One RK4 step for every lane, of size `h[i]` in lane i, as [`flight`] takes it, into `out`; and where
    /// any stage clamped alpha (lane i at bit i). (`out` is written in place: a step returned by value was two
    /// copies of the state.) A table model's right-hand side runs on the lane type's parts (`lanes::Split`:
    /// two of eight lanes for AVX2), any other model's on all the lanes at once (it answers them in one call).
    #[inline(always)]
    fn rk4<H: Steps>(&self, y: &Soa, h: H, out: &mut Soa, w: &mut Work) -> Result<u32, (usize, StepError)> {
        match self.d.table {
            Some(_) => self.rk4_by(V::parts(self.tk), y, h, out, w),
            None => self.rk4_by(Whole::<V>(self.tk), y, h, out, w),
        }
    }

    /// [`Rhs::rk4`] with the right-hand side on the parts `s`, and `w` for the stages.
    #[inline(always)]
    fn rk4_by<S: Parts, H: Steps>(
        &self,
        s: S,
        y: &Soa,
        h: H,
        out: &mut Soa,
        w: &mut Work,
    ) -> Result<u32, (usize, StepError)> {
        let half = h.half();
        let Work { ua, a: [a1, a2, a3, a4], s: [s2, s3, s4] } = w;
        // Stage i's derivative is (u, w, q of its state, a_i): the state's own velocities are not copied.
        // Each stage's state made by its right-hand side (`Stage`), and its air-relative u as the single
        // flight's (`Dynamics::stage_air_u`).
        // Each part's clamping masks or-ed as registers, and made bits once a step.
        const { assert!(S::N <= 2, "at most two parts") };
        let none = s.mask_of(&[false; LANES], 0);
        let mut clamped = [none; 2];
        let mut st: Stage<'_, H> = Stage::First { ua };
        for p in 0..S::N {
            clamped[p] = V::eval(self, s, y, &mut st, p, a1)?;
        }
        let ua = &*ua;
        let mut st = Stage::Next { h: half, from: y, a: a1, ua, into: s2 };
        for p in 0..S::N {
            clamped[p] = clamped[p] | V::eval(self, s, y, &mut st, p, a2)?;
        }
        let mut st = Stage::Next { h: half, from: s2, a: a2, ua, into: s3 };
        for p in 0..S::N {
            clamped[p] = clamped[p] | V::eval(self, s, y, &mut st, p, a3)?;
        }
        let mut st = Stage::Next { h, from: s3, a: a3, ua, into: s4 };
        for p in 0..S::N {
            clamped[p] = clamped[p] | V::eval(self, s, y, &mut st, p, a4)?;
        }
        for s in 0..3 {
            for i in 0..LANES {
                let h6 = h.at(i) / 6.0;
                out[s][i] = rk4_update(y[s][i], h6, y[s + 3][i], s2[s + 3][i], s3[s + 3][i], s4[s + 3][i]);
                out[s + 3][i] = rk4_update(y[s + 3][i], h6, a1[s][i], a2[s][i], a3[s][i], a4[s][i]);
            }
        }
        let mut bits = 0;
        for p in 0..S::N {
            bits |= s.bits(clamped[p], p);
        }
        Ok(bits)
    }
}

/// How a lane type's batch calls its right-hand side ([`Rhs::eval_inline`]): as one function compiled for the
/// type (with its target features), called at each stage of each kind of step, instead of inlined into every
/// one of them. Inlined, the portable lanes' right-hand sides were 2.4 MB of code and a third of the crate's
/// build, the AVX2 kernel 443 KB; called, the build takes half the time, and the two-airspeed batch is faster
/// and the one-airspeed batch no slower (`docs/performance-log.md`, fourth round).
trait Call: Split {
    /// [`Rhs::eval_inline`], called.
    fn eval<S: Parts, H: Steps>(
        rhs: &Rhs<'_, Self>,
        s: S,
        y: &Soa,
        st: &mut Stage<'_, H>,
        p: usize,
        out: &mut [L; 3],
    ) -> PartRates<S>;
}

/// Where a right-hand side's state comes from: the step's own (the first stage, whose air-relative u it
/// writes into `ua` for the later stages), or y + h k from the stage before (`from`, with its rates `a`),
/// which the right-hand side makes itself and writes into `into` (the step's update and the next stage read
/// it): so a stage's state is not stored and loaded again on its way in (docs/performance-log.md, sixth round).
enum Stage<'b, H> {
    First { ua: &'b mut L },
    Next { h: H, from: &'b Soa, a: &'b [L; 3], ua: &'b L, into: &'b mut Soa },
}

impl Call for Lanes {
    #[inline(never)]
    fn eval<S: Parts, H: Steps>(
        rhs: &Rhs<'_, Lanes>,
        s: S,
        y: &Soa,
        st: &mut Stage<'_, H>,
        p: usize,
        out: &mut [L; 3],
    ) -> PartRates<S> {
        rhs.eval_inline(s, y, st, p, out)
    }
}

/// [`Call`] for a lane type whose instructions need target features: the called function is compiled with
/// them (the token in `rhs` proves the CPU has them).
macro_rules! call_with_features {
    ($ty:ty, $features:literal) => {
        impl Call for $ty {
            #[inline(always)]
            fn eval<S: Parts, H: Steps>(
                rhs: &Rhs<'_, $ty>,
                s: S,
                y: &Soa,
                st: &mut Stage<'_, H>,
                p: usize,
                out: &mut [L; 3],
            ) -> PartRates<S> {
                #[target_feature(enable = $features)]
                #[inline(never)]
                fn called<S: Parts, H: Steps>(
                    rhs: &Rhs<'_, $ty>,
                    s: S,
                    y: &Soa,
                    st: &mut Stage<'_, H>,
                    p: usize,
                    out: &mut [L; 3],
                ) -> PartRates<S> {
                    rhs.eval_inline(s, y, st, p, out)
                }
                // SAFETY: `rhs.tk` is the type's token, which only its detection makes where the CPU has
                // every one of these features.
                unsafe { called(rhs, s, y, st, p, out) }
            }
        }
    };
}

#[cfg(target_arch = "x86_64")]
call_with_features!(lanes::avx::Avx, "avx2,fma");
#[cfg(target_arch = "x86_64")]
call_with_features!(lanes::avx512::Avx512, "avx512f,avx512dq,avx2,fma");

/// What a part's right-hand side gives: where alpha was clamped, or the first lane that failed and why.
type PartRates<S> = Result<Clamped<S>, (usize, StepError)>;

/// A part's mask of where alpha was clamped.
type Clamped<S> = <<S as Parts>::P as Real>::Mask;

/// The scratch of an RK4 step: y's air-relative u, the four stages' rates and the velocities of stages 2 to 4
/// (their other components are not written: `Stage`).
/// Kept from step to step, so that no step zeroes or copies arrays (a stage's state returned by value was a
/// call to `memcpy` a stage).
/// (On a cache line's boundary, as [`Lines`].)
#[repr(align(64))]
struct Work {
    ua: L,
    a: [[L; 3]; 4],
    s: [Soa; 3],
}

impl Work {
    fn new() -> Work {
        Work { ua: [0.0; LANES], a: [[[0.0; LANES]; 3]; 4], s: [[[0.0; LANES]; 6]; 3] }
    }
}

/// The step sizes of an RK4 step of all the lanes: one for all (`f64`, the flights' steps) or one a lane
/// (`L`, the contact searches' trial steps). Two types, not always an array, so that the flights' steps
/// compile as they did with one number.
trait Steps: Copy {
    fn half(self) -> Self;
    fn at(&self, i: usize) -> f64;
    /// Part `p`'s steps as the part's lane type (made with its token).
    fn part<S: Parts>(self, s: S, p: usize) -> S::P;
}

impl Steps for f64 {
    #[inline(always)]
    fn half(self) -> f64 {
        0.5 * self
    }
    #[inline(always)]
    fn part<S: Parts>(self, s: S, _: usize) -> S::P {
        <S::P as Real>::splat(s.token(), self)
    }
    #[inline(always)]
    fn at(&self, _: usize) -> f64 {
        *self
    }
}

impl Steps for L {
    #[inline(always)]
    fn half(self) -> L {
        self.map(|h| 0.5 * h)
    }
    #[inline(always)]
    fn part<S: Parts>(self, s: S, p: usize) -> S::P {
        s.load(&self, p)
    }
    #[inline(always)]
    fn at(&self, i: usize) -> f64 {
        self[i]
    }
}

fn lane(y: &Soa, i: usize) -> State {
    [y[0][i], y[1][i], y[2][i], y[3][i], y[4][i], y[5][i]]
}

fn set_lane(y: &mut Soa, i: usize, s: &State) {
    for (k, v) in s.iter().enumerate() {
        y[k][i] = *v;
    }
}

/// What each lane is flying: the release's index (`None` when idle), and its steps and clamped steps so
/// far, as arrays so that a step counts them for every lane at once.
struct Slots {
    index: [Option<usize>; LANES],
    /// The lanes whose `index` is `Some`, lane i at bit i: what a step tests instead of the sixteen options.
    busy: u32,
    steps: [usize; LANES],
    clamped_steps: [usize; LANES],
}

// The AVX2 build's lanes (only x86-64 has that build: elsewhere the name is never looked up).
#[cfg(target_arch = "x86_64")]
use lanes::avx::Avx as Fast;

/// Flies every release on this thread, `LANES` at a time; one result per release, in order, each the
/// single flight's range and first contact or its error. The lanes are `lanes::avx512::Avx512` (two
/// AVX-512 registers) where the CPU has AVX-512 F and DQ, `lanes::avx::Avx` (four AVX2 registers) where it
/// has AVX2 and FMA, the portable `Lanes` elsewhere: the same bits on each (tests: [`fly_many_on`]).
pub fn fly_many(
    model: &dyn AeroModel,
    releases: &[Release],
    env: &Environment,
    settings: &Settings,
) -> Vec<Result<Landing, FlightError>> {
    let widest = [LanePath::Avx512, LanePath::Avx2].into_iter().find(|p| p.available());
    fly_many_on(widest.unwrap_or(LanePath::Portable), model, releases, env, settings)
        .unwrap_or_else(|| fly_many_portable(model, releases, env, settings))
}

/// [`fly_many`] on one lane path, to compare the paths (they give the same bits); `None` for a path this
/// CPU does not have.
pub fn fly_many_on(
    path: LanePath,
    model: &dyn AeroModel,
    releases: &[Release],
    env: &Environment,
    settings: &Settings,
) -> Option<Vec<Result<Landing, FlightError>>> {
    if !path.available() {
        return None;
    }
    Some(match path {
        LanePath::Portable => fly_many_portable(model, releases, env, settings),
        LanePath::Avx2 => fly_many_avx2(model, releases, env, settings),
        #[cfg(target_arch = "x86_64")]
        LanePath::Avx512 => {
            #[target_feature(enable = "avx512f,avx512dq,avx2,fma")]
            fn wide(
                model: &dyn AeroModel,
                releases: &[Release],
                env: &Environment,
                settings: &Settings,
            ) -> Vec<Result<Landing, FlightError>> {
                fly_many_checked::<lanes::avx512::Avx512>(model, releases, env, settings)
            }
            // SAFETY: the CPU has every feature `wide` is compiled for (`available` checks that list).
            unsafe { wide(model, releases, env, settings) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        LanePath::Avx512 => return None,
    })
}

fma_dispatch! {
    /// [`fly_many`] without AVX-512: `lanes::avx::Avx` where the CPU has AVX2 and FMA, the portable
    /// [`Lanes`] elsewhere.
    fn fly_many_avx2(
        model: &dyn AeroModel,
        releases: &[Release],
        env: &Environment,
        settings: &Settings,
    ) -> Vec<Result<Landing, FlightError>> => fly_many_checked::<Fast>, fly_many_portable
}

/// `fly_many` on the portable [`Lanes`], whatever the CPU: its build for CPUs without AVX2, and what the
/// tests compare the AVX lanes with. One function, so that the crate compiles the flight's few
/// thousand inlined lane operations once for these lanes.
fn fly_many_portable(
    model: &dyn AeroModel,
    releases: &[Release],
    env: &Environment,
    settings: &Settings,
) -> Vec<Result<Landing, FlightError>> {
    fly_many_checked::<Lanes>(model, releases, env, settings)
}

#[inline(always)]
fn fly_many_checked<V: Call>(
    model: &dyn AeroModel,
    releases: &[Release],
    env: &Environment,
    settings: &Settings,
) -> Vec<Result<Landing, FlightError>> {
    if let Err(e) = settings.check() {
        return vec![Err(e); releases.len()];
    }
    let Some(tk) = V::available() else {
        // A lane type this CPU lacks: no value of it can be made, its instructions are never reached.
        return fly_many_portable(model, releases, env, settings);
    };
    fly_many_generic::<V>(tk, model, releases, env, settings)
}

#[inline(always)]
fn fly_many_generic<V: Call>(
    tk: V::Token,
    model: &dyn AeroModel,
    releases: &[Release],
    env: &Environment,
    settings: &Settings,
) -> Vec<Result<Landing, FlightError>> {
    let dt = settings.dt_s;
    let j = model.javelin();
    let mut b = Batch {
        model,
        releases,
        next: 0,
        results: vec![None; releases.len()],
        rhs: Rhs::<V> { d: Dynamics::new(model, 0.0, env), wind: [0.0; LANES], tk },
        slots: Slots { index: [None; LANES], busy: 0, steps: [0; LANES], clamped_steps: [0; LANES] },
        coming_down: Vec::with_capacity(LANES),
        // On the heap: on the stack its place against the right-hand side's own frame moved with the caller's
        // depth, and on one caller's path (the q-optimised map) the same steps ran 15% slower
        // (docs/performance-log.md, sixth round).
        work: Box::new(Work::new()),
        dt,
        max_steps: (settings.max_time_s / dt).ceil() as usize,
        max_time_s: settings.max_time_s,
        to_tip: j.cg_to_tip_m(),
        to_tail: j.cg_to_tail_m(),
    };
    // The state before a step (`y`) and after it (`y1`): two buffers whose roles swap after each step, so
    // the state is never copied.
    let (mut y_a, mut y_b) = (Lines([[0.0; LANES]; 6]), Lines([[0.0; LANES]; 6]));
    let (mut y, mut y1) = (&mut y_a.0, &mut y_b.0);
    for i in 0..LANES {
        b.fill(i, y);
    }
    // Idle lanes fly a copy of the first busy lane (harmless, ignored), so they never fail on their own.
    while b.slots.busy != 0 {
        let src = b.slots.busy.trailing_zeros() as usize;
        // The idle lanes' bits, lowest first (none, and no work, in all but a batch's last steps).
        let mut idle = !b.slots.busy & lanes::ALL_LANE_BITS;
        while idle != 0 {
            let i = idle.trailing_zeros() as usize;
            idle &= idle - 1;
            let s = lane(y, src);
            set_lane(y, i, &s);
            b.rhs.wind[i] = b.rhs.wind[src];
            b.slots.steps[i] = 0;
        }
        let clamped = match b.rhs.rk4::<f64>(y, dt, y1, &mut b.work) {
            Ok(c) => c,
            Err((i, e)) => {
                let i = if b.slots.index[i].is_some() { i } else { src };
                if let Some(index) = b.slots.index[i] {
                    b.results[index] = Some(Err(e.at(b.slots.steps[i] as f64 * dt)));
                }
                b.fill(i, y);
                continue;
            }
        };
        let (suspect, down) = step_checks::<V>(tk, y1, b.to_tip, b.to_tail);
        let mut late = false;
        for i in 0..LANES {
            b.slots.steps[i] += 1;
            b.slots.clamped_steps[i] += ((clamped >> i) & 1) as usize;
            late |= b.slots.steps[i] >= b.max_steps;
        }
        // Every lane steps on; the few that landed, failed or ran out of time are handled one by one (and
        // refilled into y1, the next step's state).
        if suspect | down != 0 || late {
            for i in 0..LANES {
                b.settle(i, y, y1, Signs { suspect: (suspect >> i) & 1 != 0, down: (down >> i) & 1 != 0 });
            }
        }
        std::mem::swap(&mut y, &mut y1);
    }
    if !b.coming_down.is_empty() {
        land::<V>(tk, &b.rhs.d, &mut b.coming_down, b.to_tip, b.to_tail, &mut b.results, &mut b.work);
    }
    b.results.into_iter().map(|r| r.unwrap_or(Err(FlightError::BadRelease(flight::BadRelease::NotFlown)))).collect()
}

/// The checks of every lane after a step at once: where the state may be non-finite or unphysical (as
/// `flight::check_physical`, which gives the error; a hair inside the limits, so that the scalar check
/// decides every case near them), and where the lower end is at or below the ground (as
/// `flight::end_heights`, with the lanes' sine). Lane i is bit i of each.
#[inline(always)]
fn step_checks<V: Wide>(tk: V::Token, y1: &Soa, to_tip: f64, to_tail: f64) -> (u32, u32) {
    let [x1, z1, theta1] = [V::load(tk, &y1[0]), V::load(tk, &y1[1]), V::load(tk, &y1[2])];
    let [u1, w1, q1] = [V::load(tk, &y1[3]), V::load(tk, &y1[4]), V::load(tk, &y1[5])];
    let suspect = flight::maybe_unphysical([x1, z1, theta1, u1, w1, q1]).bits();
    // Far enough up, neither end can touch whatever theta is: the sine only when some lane is within an
    // arm's length of the ground (elsewhere 0, so that the "lowest end" is z, above an arm).
    let zero = V::splat(tk, 0.0);
    let sin_theta = if z1.le(V::splat(tk, to_tip.max(to_tail))).any() { lanes::sin_cos(theta1).0 } else { zero };
    // (flight::end_heights_at and flight::lowest_end on the lanes.)
    let lowest = (z1 + V::splat(tk, to_tip) * sin_theta).min(z1 - V::splat(tk, to_tail) * sin_theta);
    (suspect, lowest.le(zero).bits())
}

/// A batch being flown: the releases and the next to start, the results so far, the lanes' right-hand side
/// and slots, the flights waiting for their contact search, and the settings.
struct Batch<'a, V: Call> {
    model: &'a dyn AeroModel,
    releases: &'a [Release],
    next: usize,
    results: Vec<Option<Result<Landing, FlightError>>>,
    rhs: Rhs<'a, V>,
    slots: Slots,
    coming_down: Vec<Down>,
    /// The RK4 steps' scratch, the flights' and the contact searches'.
    work: Box<Work>,
    dt: f64,
    max_steps: usize,
    max_time_s: f64,
    to_tip: f64,
    to_tail: f64,
}

impl<V: Call> Batch<'_, V> {
    /// Puts the next flyable release into lane i of `y` (releases that cannot be thrown get their error at
    /// once); the lane is idle when none is left.
    #[inline(always)]
    fn fill(&mut self, i: usize, y: &mut Soa) {
        (self.slots.index[i], self.slots.steps[i], self.slots.clamped_steps[i]) = (None, 0, 0);
        self.slots.busy &= !(1 << i);
        while self.next < self.releases.len() {
            let index = self.next;
            self.next += 1;
            match flight::start(self.model, &self.releases[index]) {
                Ok(s) => {
                    set_lane(y, i, &s);
                    self.rhs.wind[i] = self.releases[index].wind_mps;
                    self.slots.index[i] = Some(index);
                    self.slots.busy |= 1 << i;
                    return;
                }
                Err(e) => self.results[index] = Some(Err(e)),
            }
        }
    }

    /// Lane i after a step from `y` to `y1`, when it may have failed (`suspect`), come down (`down`) or run
    /// out of time: its error, or its contact search queued (and run with fifteen others' when the queue is
    /// full), and the lane refilled in `y1`.
    #[inline(always)]
    fn settle(&mut self, i: usize, y: &Soa, y1: &mut Soa, Signs { suspect, down }: Signs) {
        let Some(index) = self.slots.index[i] else { return };
        let steps = self.slots.steps[i];
        if !(suspect | down | (steps >= self.max_steps)) {
            return;
        }
        // The step just taken started at t.
        let t = (steps - 1) as f64 * self.dt;
        let (y0i, y1i) = (lane(y, i), lane(y1, i));
        if suspect && let Err(e) = flight::check_physical(&y1i, t + self.dt) {
            self.results[index] = Some(Err(e));
            self.fill(i, y1);
            return;
        }
        if down {
            // The contact is searched for later, with fifteen other flights' (`land`).
            let search = ContactSearch::new(&y0i, &y1i, self.dt, self.to_tip, self.to_tail);
            let (wind, clamped_steps) = (self.rhs.wind[i], self.slots.clamped_steps[i]);
            self.coming_down.push(Down { index, start: y0i, t, wind, search, steps, clamped_steps });
            self.fill(i, y1);
            if self.coming_down.len() == LANES {
                land::<V>(
                    self.rhs.tk,
                    &self.rhs.d,
                    &mut self.coming_down,
                    self.to_tip,
                    self.to_tail,
                    &mut self.results,
                    &mut self.work,
                );
            }
            return;
        }
        if steps >= self.max_steps {
            self.results[index] = Some(Err(FlightError::NoLanding { max_time_s: self.max_time_s }));
            self.fill(i, y1);
        }
    }
}

/// What the group's step checks saw of one lane's step.
#[derive(Clone, Copy)]
struct Signs {
    /// A state that may not be physical (not finite, or out of bounds): checked one by one.
    suspect: bool,
    /// The tip or the tail at or below the ground.
    down: bool,
}

/// A flight that has come down in its last step, waiting for its contact search: the searches are done
/// [`LANES`] flights at a time.
struct Down {
    index: usize,
    /// The state at the start of the last step, and the time then.
    start: State,
    t: f64,
    wind: f64,
    search: ContactSearch,
    steps: usize,
    clamped_steps: usize,
}

/// Finds the contacts of up to [`LANES`] flights that have come down and writes their landings (or their
/// errors) to `results`; empties `down`. A search a lane, as the single flight searches ([`ContactSearch`]),
/// and every round's trial steps one RK4 step of the lane type for all the lanes at once: the rounds last as
/// long as the slowest of the searches. (Measured over 200 releases: 1.44 trial steps a search, most searches
/// done by the Hermite's root, the first trial.)
#[inline(always)]
fn land<V: Call>(
    tk: V::Token,
    d: &Dynamics<'_>,
    down: &mut Vec<Down>,
    to_tip: f64,
    to_tail: f64,
    results: &mut [Option<Result<Landing, FlightError>>],
    work: &mut Work,
) {
    let n = down.len();
    if n == 0 {
        return;
    }
    let mut rhs = Rhs::<V> { d: d.clone(), wind: [0.0; LANES], tk };
    let mut open = [false; LANES];
    open[..n].fill(true);
    let mut failed: [Option<StepError>; LANES] = std::array::from_fn(|_| None);
    let (mut start_line, mut end_line) = (Lines([[0.0; LANES]; 6]), Lines([[0.0; LANES]; 6]));
    let (start, end) = (&mut start_line.0, &mut end_line.0);
    let mut trial = [0.0; LANES];
    'rounds: loop {
        // Each open search's next trial step.
        for i in 0..n {
            if open[i] {
                match down[i].search.trial() {
                    Some(c) => trial[i] = c,
                    None => open[i] = false,
                }
            }
        }
        // Lane i takes search i's trial when that search is open, and a copy of the first open search's
        // otherwise (ignored): every lane's step is a step some search needs.
        let mut source = [0usize; LANES];
        let point = |source: &mut [usize; LANES], open: &[bool; LANES]| {
            let Some(first) = open.iter().position(|&o| o) else { return false };
            for i in 0..LANES {
                source[i] = if open[i] { i } else { first };
            }
            true
        };
        if !point(&mut source, &open) {
            break;
        }
        // A search whose trial step fails has that error; the round is taken again without it.
        let mut h = [0.0; LANES];
        loop {
            for i in 0..LANES {
                set_lane(start, i, &down[source[i]].start);
                (rhs.wind[i], h[i]) = (down[source[i]].wind, trial[source[i]]);
            }
            match rhs.rk4::<L>(start, h, end, work) {
                Ok(_) => break,
                Err((i, e)) => {
                    (open[source[i]], failed[source[i]]) = (false, Some(e));
                    if !point(&mut source, &open) {
                        break 'rounds;
                    }
                }
            }
        }
        let sin = lanes::sin_cos(V::load(tk, &end[2])).0.store();
        for i in 0..n {
            if open[i] {
                let lowest = flight::lowest_end(flight::end_heights_at(end[1][i], sin[i], to_tip, to_tail));
                if let Err(e) = down[i].search.told(h[i], &lane(end, i), lowest) {
                    (open[i], failed[i]) = (false, Some(e));
                }
            }
        }
    }
    for (f, failed) in down.drain(..).zip(failed) {
        results[f.index] = Some(match failed {
            Some(e) => Err(e.at(f.t)),
            None => {
                let c = f.search.contact(to_tip, to_tail);
                flight::landed_ahead(c.end, c.range_m).map(|()| Landing {
                    range_m: c.range_m,
                    first_contact: c.end,
                    flight_time_s: f.t + c.h,
                    landing_theta_deg: flight::wrap_deg(c.state[2].to_degrees()),
                    steps: f.steps,
                    clamped_steps: f.clamped_steps,
                })
            }
        });
    }
}

/// The stack a thread that flies batches is given, bytes: an unoptimised build (`cargo build`) keeps every
/// temporary of the thousands of inlined lane operations on the stack, far past the 2 MiB of a default
/// thread (an optimised build needs a few KiB). Reserved address space, not memory: only what is touched is.
pub(crate) const WORKER_STACK_BYTES: usize = 256 << 20;

/// Sets up the global thread pool of [`fly_many_par`] with threads of [`WORKER_STACK_BYTES`]; the binary
/// calls it at start. Without it (a library user's own pool) optimised builds need nothing more.
pub(crate) fn init_thread_pool() {
    let _ = rayon::ThreadPoolBuilder::new().stack_size(WORKER_STACK_BYTES).build_global();
}

/// [`fly_many`] on all cores: the releases in chunks, each chunk a batch on one thread. The results are
/// the same as on one thread, in the same order.
pub fn fly_many_par(
    model: &dyn AeroModel,
    releases: &[Release],
    env: &Environment,
    settings: &Settings,
) -> Vec<Result<Landing, FlightError>> {
    // At least two chunks a thread when there are enough flights, so that a few hundred flights (a grid row,
    // a round of a search) still keep every core busy, and at most 64 lane groups a chunk: each chunk ends with
    // lanes idle while its last flights come down (docs/performance-log.md, fourth round: 1 024 flights a
    // chunk fly 2 % faster than 256).
    let threads = rayon::current_num_threads().max(1);
    let chunk = releases.len().div_ceil(2 * threads).next_multiple_of(LANES).clamp(4 * LANES, 64 * LANES);
    if releases.len() <= chunk {
        return fly_many(model, releases, env, settings);
    }
    releases.par_chunks(chunk).flat_map_iter(|c| fly_many(model, c, env, settings)).collect()
}
