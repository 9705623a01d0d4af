//! The branch-free `atan2` and `sin_cos` of [`Real`] values (the module docs of `lanes` say how they are
//! built and how close to libm they are): one code for the single flight's `f64` and every lane type.

use super::{Real, Splat, Spread};

const PI: f64 = std::f64::consts::PI;
/// tan(pi / 8): atan2 reduces its argument to |u| <= this.
const TAN_PI_8: f64 = 0.414_213_562_373_095;
/// pi/4 as the double nearest and the rest: atan2's bases are whole multiples of it.
const PI_4: (f64, f64) = (std::f64::consts::FRAC_PI_4, 3.061_616_997_868_383e-17);
/// atan(u) = u + u z g(z), z = u^2 <= tan^2(pi/8): g by Chebyshev interpolation of degree 10 on [0, 0.172]
/// (nodes z_k = 0.086 (1 + cos((k + 1/2) pi / 11)), solved in 50-digit arithmetic with mpmath, then rounded:
/// g times z within 5e-18 of the exact, a fiftieth of an ulp of atan(u)).
const AT_G: [f64; 11] = [
    -0.333_333_333_333_333_3,
    0.199_999_999_999_954_16,
    -0.142_857_142_846_448_96,
    0.111_111_110_135_173_83,
    -0.090_909_045_075_538_4,
    0.076_921_815_534_322_91,
    -0.066_644_884_117_987_39,
    0.058_579_490_516_514_06,
    -0.050_844_051_701_967_326,
    0.039_201_518_733_558_92,
    -0.019_140_021_905_694_565,
];

/// g's coefficients as [`Real::constants`] takes them.
static AT_G_K: Spread<11> = Spread::of(AT_G);

/// atan2(y, x) in (-pi, pi], lane by lane; atan2(0, 0) = 0 (the flight never asks: it checks the speed).
///
/// The single flight's step is one chain of dependent operations and atan2 is most of it, so this one is
/// built for a short chain: one division, then a polynomial of depth four, then one add. Which octant (x, y)
/// is in is decided from |x| and |y| beside the division, not from its result: below the line |y| = tan(pi/8)
/// |x|, u = |y| / |x| and the base is 0; above |x| = tan(pi/8) |y|, u = -|x| / |y| and the base pi/2 (atan t =
/// pi/2 - atan 1/t); between, u = (|y| - |x|) / (|y| + |x|) and the base pi/4. For x < 0 the result is pi less
/// that, which is (pi - base) + atan(-u): the base is chosen before the division too, and u's sign after it,
/// an exact multiplication beside u^2 (so the division's operands wait only for |x| and |y|, shortening the
/// single flight's chain: `docs/performance-log.md`, tenth round). One `f64` divides for all three octants at
/// once and keeps its octant's quotient ([`Real::octant_quotient`]), so that it waits for no test either.
#[inline(always)]
pub fn atan2<T: Real>(y: T, x: T) -> T {
    let (base, rest) = atan2_parts(y, x);
    // base + rest is in [0, pi]; the sign is y's (-0 included, as libm: atan2(-0, x) is -0 for x > 0, -pi for
    // x < 0).
    (base + rest).copysign(y)
}

/// theta - atan2(y, x) with the subtraction inside: |atan2| = base + rest, so theta - atan2 is (theta -/+
/// base) -/+ rest, the first beside the polynomial and the second one fused multiply-add after it (three
/// operations fewer at the end of the single flight's chain than atan2 and then the subtraction).
#[inline(always)]
pub fn less_atan2<T: Real>(theta: T, y: T, x: T) -> T {
    let (base, rest) = atan2_parts(y, x);
    let minus = -(Splat::like(y).of(1.0).copysign(y));
    minus.mul_add(rest, minus.mul_add(base, theta))
}

/// |atan2(y, x)| as a constant base and the rest, the polynomial's (their sum is in [0, pi]).
#[inline(always)]
fn atan2_parts<T: Real>(y: T, x: T) -> (T, T) {
    let c = Splat::like(y);
    let (ax, ay) = (x.abs(), y.abs());
    let neg = x.lt(c.of(0.0));
    let low = ay.le(c.of(TAN_PI_8) * ax);
    let high = ax.le(c.of(TAN_PI_8) * ay);
    // The division's operands wait only for |x| and |y|: u0 is u for x >= 0 and -u for x < 0, and u = s u0 is
    // exact, the very quotient of the numerator negated for x < 0 (-a / b is -(a / b) in IEEE arithmetic).
    // 0 / 0 only at x = y = 0 (both lines hold there).
    let u0 = T::select(low & high, c.of(0.0), T::octant_quotient(low, high, ax, ay));
    let s = T::select(neg, c.of(-1.0), c.of(1.0));
    // The base is n pi/4, n = 0, 1 or 2 by the octant and 4 - n for x < 0: n times pi/4 as the double nearest
    // and its rest, the product's rounding error recovered by a fused multiply-add (n is a small whole number).
    let n = T::select(low, c.of(0.0), T::select(high, c.of(2.0), c.of(1.0)));
    let n = T::select(neg, c.of(4.0) - n, n);
    let base_hi = n * c.of(PI_4.0);
    let base_lo = n.mul_add(c.of(PI_4.1), n.mul_add(c.of(PI_4.0), -base_hi));
    let u = s * u0;
    let z = u0 * u0;
    // g by Estrin's scheme on fused multiply-adds: z, z^2, z^4 and z^8 beside four levels.
    let (z2, z4) = (z * z, z * z * (z * z));
    let z8 = z4 * z4;
    let kk = T::constants(y.token(), &AT_G_K);
    let k = |i: usize| kk[i];
    let l1 = [
        k(1).mul_add(z, k(0)),
        k(3).mul_add(z, k(2)),
        k(5).mul_add(z, k(4)),
        k(7).mul_add(z, k(6)),
        k(9).mul_add(z, k(8)),
    ];
    let l2 = [l1[1].mul_add(z2, l1[0]), l1[3].mul_add(z2, l1[2]), k(10).mul_add(z2, l1[4])];
    let g = l2[2].mul_add(z8, l2[1].mul_add(z4, l2[0]));
    (base_hi, (u * z).mul_add(g, u + base_lo))
}

const PIO2_1: f64 = 1.570_796_326_734_125_6e0;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;
const SIN_C: [f64; 6] = [
    1.589_623_015_765_465_7e-10,
    -2.505_074_776_285_780_7e-8,
    2.755_731_362_138_572_5e-6,
    -1.984_126_982_958_954e-4,
    8.333_333_333_322_118e-3,
    -1.666_666_666_666_663e-1,
];
const COS_C: [f64; 6] = [
    -1.135_853_652_138_768_2e-11,
    2.087_570_084_197_473e-9,
    -2.755_731_417_929_674e-7,
    2.480_158_728_885_170_5e-5,
    -1.388_888_888_887_305_6e-3,
    4.166_666_666_666_659e-2,
];

/// sin_cos's kernel's constants as [`Real::constants`] takes them: the sine's and the cosine's coefficients,
/// then -0.5 and 1.
static SIN_COS_K: Spread<14> = Spread::of([
    SIN_C[0], SIN_C[1], SIN_C[2], SIN_C[3], SIN_C[4], SIN_C[5], COS_C[0], COS_C[1], COS_C[2], COS_C[3], COS_C[4],
    COS_C[5], -0.5, 1.0,
]);

/// The polynomial k0 z^5 + ... + k5 by Estrin's scheme, from z, z^2 and z^4 (a function, not a closure, so
/// that it is always inlined into its caller and compiled with its caller's FMA).
#[inline(always)]
fn estrin<T: Real>(k: &[T], z: T, z2: T, z4: T) -> T {
    let hi = k[0].mul_add(z, k[1]);
    let mid = k[2].mul_add(z, k[3]);
    let lo = k[4].mul_add(z, k[5]);
    hi.mul_add(z4, mid.mul_add(z2, lo))
}

/// (sin x, cos x) lane by lane, for |x| up to about 1e9 (the flight keeps angles far below that).
#[inline(always)]
pub fn sin_cos<T: Real>(x: T) -> (T, T) {
    let c = Splat::like(x);
    let quarters = x * c.of(2.0 / PI);
    // Where every lane's quadrant is 0 (|x| within about pi/4: a flight's angle of attack, mostly), the
    // reduction and the quadrant's selects change nothing and are skipped; x + 0 is what the reduction gives
    // there (-0 becomes +0), so both ways give the same bits.
    if T::all(quarters.abs().le(c.of(0.5))) {
        return sin_cos_kernel(x + c.of(0.0));
    }
    let j = quarters.round_ties_even();
    let r = (-j).mul_add(c.of(PIO2_3), (-j).mul_add(c.of(PIO2_2), (-j).mul_add(c.of(PIO2_1), x)));
    let (sr, cr) = sin_cos_kernel(r);
    T::to_quadrant(j, sr, cr)
}

/// sin r and cos r for |r| <= pi/4.
#[inline(always)]
fn sin_cos_kernel<T: Real>(r: T) -> (T, T) {
    let k = T::constants(r.token(), &SIN_COS_K);
    let z = r * r;
    let (z2, z4) = (z * z, z * z * (z * z));
    let (sp, cp) = (estrin(&k[0..6], z, z2, z4), estrin(&k[6..12], z, z2, z4));
    let sr = (r * z).mul_add(sp, r);
    let cr = z2.mul_add(cp, k[12].mul_add(z, k[13]));
    (sr, cr)
}

/// [`Real::to_quadrant`] in floating point, for any [`Real`].
#[inline(always)]
pub(super) fn to_quadrant_by_selects<T: Real>(j: T, sr: T, cr: T) -> (T, T) {
    let c = Splat::like(j);
    // The quadrant, j mod 4, kept in floating point (j is a whole number; j / 4, its floor and the difference
    // are exact), so that the lanes stay in vector registers. Selects, not a branch: odd quadrants swap sine
    // and cosine, quadrants 2 and 3 negate the sine, 1 and 2 the cosine.
    let q = j - c.of(4.0) * (j * c.of(0.25)).floor();
    let odd = q.eq(c.of(1.0)) | q.eq(c.of(3.0));
    let (a, b) = (T::select(odd, cr, sr), T::select(odd, sr, cr));
    let s = T::select(c.of(2.0).le(q), -a, a);
    let co = T::select(q.eq(c.of(1.0)) | q.eq(c.of(2.0)), -b, b);
    (s, co)
}
