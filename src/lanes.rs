//! Arithmetic on groups of [`LANES`] independent values (one per flight of a batch), written as plain loops
//! over fixed-size arrays that the compiler turns into vector instructions: the batch path's `atan2` and
//! `sin_cos`, branch-free, to a few ulp of libm over the whole range (tests below).
//!
//! The polynomials are Cephes' (Moshier): `atan` with the reduction at tan(pi/8)-like 0.66 and a rational
//! approximation, `sin` and `cos` on [-pi/4, pi/4] after a three-part Cody-Waite reduction by pi/2. They are
//! evaluated by Estrin's scheme on fused multiply-adds (`mul_add`), which keeps the chain of dependent
//! operations short: every caller is compiled with FMA where the CPU has it (the single flight and the
//! batch path check at run time); without FMA, `mul_add` is a correct but slow call into libm.

// Loops over lane indices are the form the compiler vectorises (several arrays indexed alike).
#![allow(clippy::needless_range_loop)]

/// Flights flown side by side in one lane group: four AVX2 registers of doubles. A step is a chain of
/// dependent operations (square root, division, atan2, sine): four independent registers in flight hide its
/// latency where two could not (measured: 7.6 us a flight with 8 lanes, 6.4 with 16, no better with 32).
pub const LANES: usize = 16;

/// One value per lane.
pub type L = [f64; LANES];

const PI: f64 = std::f64::consts::PI;
const FRAC_PI_2: f64 = std::f64::consts::FRAC_PI_2;
const FRAC_PI_4: f64 = std::f64::consts::FRAC_PI_4;
const MOREBITS: f64 = 6.123_233_995_736_766e-17;
const AT_P: [f64; 5] = [
    -8.750_608_600_031_904e-1,
    -1.615_753_718_733_365e1,
    -7.500_855_792_314_705e1,
    -1.228_866_684_490_136e2,
    -6.485_021_904_942_025e1,
];
const AT_Q: [f64; 5] = [
    2.485_846_490_142_306e1,
    1.650_270_098_316_988_5e2,
    4.328_810_604_912_903e2,
    4.853_903_996_359_137e2,
    1.945_506_571_482_614e2,
];

/// atan2(y, x) lane by lane (any number of lanes: one is the single flight's), in (-pi, pi]; atan2(0, 0) = 0 (the batch never asks: it checks the speed first).
#[inline(always)]
pub fn atan2<const N: usize>(y: &[f64; N], x: &[f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    for i in 0..N {
        let (ax, ay) = (x[i].abs(), y[i].abs());
        let (mx, mn) = (ax.max(ay), ax.min(ay));
        // atan(t) for t = mn / mx in [0, 1]: above 0.66, atan(t) = pi/4 + atan((t - 1) / (t + 1)), and
        // (t - 1) / (t + 1) = (mn - mx) / (mn + mx): one division either way (the divider is the step's
        // bottleneck in the batch path).
        let big = mn > 0.66 * mx;
        let (num, den) = if big { (mn - mx, mn + mx) } else { (mn, mx) };
        let u = if mx > 0.0 { num / den } else { 0.0 };
        let base = if big { FRAC_PI_4 } else { 0.0 };
        let more = if big { 0.5 * MOREBITS } else { 0.0 };
        let z = u * u;
        // P and Q by Estrin's scheme on fused multiply-adds: three levels deep instead of five (the step is
        // a chain of dependent operations, and atan2 is on it).
        let (z2, z4) = (z * z, z * z * z * z);
        let p = AT_P[0].mul_add(z4, AT_P[1].mul_add(z, AT_P[2]).mul_add(z2, AT_P[3].mul_add(z, AT_P[4])));
        let q = (z + AT_Q[0]).mul_add(z4, AT_Q[1].mul_add(z, AT_Q[2]).mul_add(z2, AT_Q[3].mul_add(z, AT_Q[4])));
        let r = base + (z * p / q).mul_add(u, u + more);
        // Back to the octant and quadrant of (x, y).
        let r = if ay > ax { FRAC_PI_2 - r + MOREBITS } else { r };
        let r = if x[i] < 0.0 { PI - r } else { r };
        out[i] = if y[i] < 0.0 || (y[i] == 0.0 && y[i].is_sign_negative() && x[i] < 0.0) { -r } else { r };
    }
    out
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

/// (sin x, cos x) lane by lane, for |x| up to about 1e9 (the flight keeps angles far below that).
#[inline(always)]
pub fn sin_cos<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    let (mut s, mut c) = ([0.0; N], [0.0; N]);
    for i in 0..N {
        let j = (x[i] * (2.0 / PI)).round_ties_even();
        let r = (-j).mul_add(PIO2_3, (-j).mul_add(PIO2_2, (-j).mul_add(PIO2_1, x[i])));
        let z = r * r;
        let (z2, z4) = (z * z, z * z * z * z);
        let estrin = |c: &[f64; 6]| {
            let hi = c[0].mul_add(z, c[1]);
            let mid = c[2].mul_add(z, c[3]);
            let lo = c[4].mul_add(z, c[5]);
            hi.mul_add(z4, mid.mul_add(z2, lo))
        };
        let (sp, cp) = (estrin(&SIN_C), estrin(&COS_C));
        let sr = (r * z).mul_add(sp, r);
        let cr = z2.mul_add(cp, (-0.5f64).mul_add(z, 1.0));
        // The quadrant, j mod 4, kept in floating point (j is a whole number; j / 4, its floor and the
        // difference are exact), so that the lanes stay in vector registers: there is no vector conversion of
        // doubles to 64-bit integers before AVX-512. Selects, not a branch: odd quadrants swap sine and cosine,
        // quadrants 2 and 3 negate the sine, 1 and 2 the cosine.
        let q = j - 4.0 * (j * 0.25).floor();
        let odd = q == 1.0 || q == 3.0;
        let (a, b) = if odd { (cr, sr) } else { (sr, cr) };
        s[i] = if q >= 2.0 { -a } else { a };
        c[i] = if q == 1.0 || q == 2.0 { -b } else { b };
    }
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
    }

    /// A deterministic spread of values: a little linear congruential generator.
    fn values(n: usize, scale: f64) -> Vec<f64> {
        let mut s = 0x2545_f491_4f6c_dd1du64;
        (0..n)
            .map(|_| {
                s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                ((s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * scale
            })
            .collect()
    }

    #[test]
    fn atan2_is_within_a_few_ulp_of_libm_everywhere() {
        let mut worst = 0.0f64;
        let mut ys = values(40_000, 1.0);
        let mut xs = values(40_000, 1.0);
        xs.rotate_left(7);
        // Scales from tiny to huge, both signs, the axes and the diagonals.
        let specials = [0.0, -0.0, 1.0, -1.0, 1e-300, 1e300, 0.66, 0.4142, 2.414];
        for &a in &specials {
            for &b in &specials {
                ys.push(a);
                xs.push(b);
            }
        }
        for (k, chunk) in ys.chunks_exact(LANES).enumerate() {
            let y: L = chunk.try_into().unwrap();
            let mut x: L = xs[k * LANES..(k + 1) * LANES].try_into().unwrap();
            for (i, v) in x.iter_mut().enumerate() {
                *v *= [1.0, 1e-3, 1e3, 1e-8, 1e8, 1.0, 3.0, 0.5][i % 8];
            }
            let got = atan2(&y, &x);
            for i in 0..LANES {
                let want = y[i].atan2(x[i]);
                if y[i] == 0.0 && x[i] == 0.0 {
                    continue;
                }
                let e = ulps(got[i], want);
                assert!(
                    e <= 4.0 || (got[i] - want).abs() < 1e-300,
                    "atan2({}, {}) = {} vs {want}: {e} ulp",
                    y[i],
                    x[i],
                    got[i]
                );
                worst = worst.max(e);
            }
        }
        assert!(worst <= 4.0, "{worst}");
    }

    #[test]
    fn sin_cos_are_within_a_few_ulp_of_libm_over_the_flights_range() {
        for scale in [1.0, PI, 100.0, 1e4] {
            let xs = values(40_000, scale);
            for chunk in xs.chunks_exact(LANES) {
                let x: L = chunk.try_into().unwrap();
                let (s, c) = sin_cos(&x);
                for i in 0..LANES {
                    // Relative to 1 near the zeros of sin and cos: an absolute error of a few ulp of 1.
                    let (es, ec) = ((s[i] - x[i].sin()).abs(), (c[i] - x[i].cos()).abs());
                    assert!(es <= 4.0 * f64::EPSILON && ec <= 4.0 * f64::EPSILON, "x {}: {es:e} {ec:e}", x[i]);
                    if x[i].sin().abs() > 0.1 {
                        assert!(ulps(s[i], x[i].sin()) <= 4.0, "sin {}", x[i]);
                    }
                }
            }
        }
    }
}
