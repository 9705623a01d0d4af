//! `lanes`'s own tests.

// Loops over lane indices, as in the module (several arrays indexed alike).
#![allow(clippy::needless_range_loop)]

use javelin::testing::lanes::*;
use std::f64::consts::PI;

fn ulps(a: f64, b: f64) -> f64 {
    if a == b {
        return 0.0;
    }
    (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
}

/// A deterministic spread of values: a little linear congruential generator.
pub fn values(n: usize, scale: f64) -> Vec<f64> {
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
        let got = atan2(Lanes(y), Lanes(x));
        for i in 0..LANES {
            // One lane of a group and one f64 are the same code: the same bits.
            assert_eq!(got[i].to_bits(), atan2(y[i], x[i]).to_bits(), "atan2({}, {})", y[i], x[i]);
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
fn theta_less_atan2_is_the_difference_to_rounding() {
    // theta - atan2(y, x) fused: within a few ulp of the larger of theta and atan2 (the difference is
    // rounded once where the two are computed apart), the lanes' bits those of each f64.
    let thetas = values(40_000, 7.0);
    let mut ys = values(40_000, 50.0);
    ys.rotate_left(3);
    let mut xs = values(40_000, 50.0);
    xs.rotate_left(11);
    xs.extend([0.0, -0.0, 1.0, -1.0, 0.0, 5.0].map(|v| v * 3.0));
    ys.extend([0.0, 0.0, -0.0, 0.0, -2.0, -0.0]);
    let thetas: Vec<f64> = thetas.iter().cycle().take(xs.len()).copied().collect();
    for ((t, y), x) in thetas.chunks(LANES).zip(ys.chunks(LANES)).zip(xs.chunks(LANES)) {
        if t.len() < LANES {
            continue;
        }
        let [t, y, x]: [L; 3] = [t.try_into().unwrap(), y.try_into().unwrap(), x.try_into().unwrap()];
        let got = less_atan2(Lanes(t), Lanes(y), Lanes(x));
        for i in 0..LANES {
            let one = less_atan2(t[i], y[i], x[i]);
            assert_eq!(got[i].to_bits(), one.to_bits(), "lane {i}");
            let want = t[i] - atan2(y[i], x[i]);
            let scale = t[i].abs().max(atan2(y[i], x[i]).abs()).max(f64::MIN_POSITIVE);
            assert!(
                (one - want).abs() <= 2.0 * f64::EPSILON * scale,
                "{} - atan2({}, {}): {one} vs {want}",
                t[i],
                y[i],
                x[i]
            );
        }
    }
    assert_eq!(less_atan2(0.5, 0.0, 0.0), 0.5, "atan2(0, 0) = 0");
}

#[test]
fn lane_operations_agree_with_f64() {
    let xs = values(LANES, 10.0);
    let ys = values(2 * LANES, 3.0);
    let x: Lanes = Lanes(xs.clone().try_into().unwrap());
    let y: Lanes = Lanes(ys[LANES..].try_into().unwrap());
    let nan: Lanes = Lanes([f64::NAN; LANES]);
    for i in 0..LANES {
        let (a, b) = (x[i], y[i]);
        assert_eq!(x.min(y)[i], a.min(b));
        assert_eq!(x.max(y)[i], a.max(b));
        assert_eq!(x.floor()[i], a.floor());
        assert_eq!((x * y + x / y - x.mul_add(y, y))[i], a * b + a / b - a.mul_add(b, b));
        assert_eq!(Real::select(x.lt(y), x, y)[i], if a < b { a } else { b });
        assert_eq!(x.copysign(y)[i].to_bits(), a.copysign(b).to_bits());
        // A NaN clamps to the bound (the tables' index relies on it).
        assert_eq!(nan.max(Lanes::splat(0.0))[i], 0.0);
        assert_eq!(nan.min(Lanes::splat(5.0))[i], 5.0);
    }
    let odd = Lanes([
        1.0,
        f64::INFINITY,
        -f64::INFINITY,
        f64::NAN,
        0.0,
        -0.0,
        1e308,
        -5.0,
        1.0,
        1.0,
        1.0,
        1.0,
        1.0,
        1.0,
        1.0,
        1.0,
    ]);
    for i in 0..LANES {
        assert_eq!(all_finite(&[odd]).bits() >> i & 1 == 1, odd[i].is_finite(), "{}", odd[i]);
        assert_eq!(all_finite(&[odd, x]).bits() >> i & 1 == 1, odd[i].is_finite() && x[i].is_finite());
        assert_eq!(all_finite(&[odd[i], x[i]]), odd[i].is_finite() && x[i].is_finite(), "{}", odd[i]);
    }
    for k in [0.0, 1.0, 17.0, 4095.0, 4_503_599_627_370_495.0] {
        assert_eq!(whole_to_index(k), k as usize);
    }
}

#[test]
fn sin_cos_are_within_a_few_ulp_of_libm_over_the_flights_range() {
    for scale in [1.0, PI, 100.0, 1e4] {
        let xs = values(40_000, scale);
        for chunk in xs.chunks_exact(LANES) {
            let x: L = chunk.try_into().unwrap();
            let (s, c) = sin_cos(Lanes(x));
            for i in 0..LANES {
                let (s1, c1) = sin_cos(x[i]);
                assert_eq!((s[i].to_bits(), c[i].to_bits()), (s1.to_bits(), c1.to_bits()), "sin_cos({})", x[i]);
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

#[test]
fn the_shortcut_for_quadrant_zero_gives_the_reductions_bits() {
    // Sixteen lanes all within quadrant 0 take the shortcut; the same values beside one lane far out
    // (3 rad) take the reduction. Both must give the same bits, signed zeros and the edges included.
    let q = std::f64::consts::FRAC_PI_4;
    let mut xs = vec![0.0, -0.0, 1e-300, -1e-300, 1e-9, -1e-9, q, -q, q * (1.0 + 1e-15), -q * (1.0 + 1e-15)];
    xs.extend([q.next_up(), q.next_down(), (-q).next_up(), (-q).next_down()]);
    xs.extend(values(4_000, 0.8));
    for chunk in xs.chunks(LANES - 1) {
        let mut fast = [0.0; LANES];
        fast[..chunk.len()].copy_from_slice(chunk);
        let mut slow = fast;
        slow[LANES - 1] = 3.0;
        let small = fast.iter().all(|x| (x * (2.0 / PI)).abs() <= 0.5);
        let (sf, cf) = sin_cos(Lanes(fast));
        let (ss, cs) = sin_cos(Lanes(slow));
        for i in 0..chunk.len() {
            assert_eq!((sf[i].to_bits(), cf[i].to_bits()), (ss[i].to_bits(), cs[i].to_bits()), "x {}", fast[i]);
        }
        if !small {
            continue;
        }
        // And the scalar shortcut is the same again.
        for i in 0..chunk.len() {
            let (s1, c1) = sin_cos(fast[i]);
            assert_eq!((s1.to_bits(), c1.to_bits()), (sf[i].to_bits(), cf[i].to_bits()), "x {}", fast[i]);
        }
    }
}

// What every vector lane type (`avx`, `avx512`) must do: the portable lanes' bits in every operation,
// gather and interpolation.

fn same<V: Wide>(a: V, b: Lanes, what: &str) {
    let a = a.store();
    for i in 0..LANES {
        assert_eq!(a[i].to_bits(), b.0[i].to_bits(), "{what}, lane {i}: {} vs {}", a[i], b.0[i]);
    }
}

/// Sixteen lanes of awkward values: the signs, zeros, infinities, NaN, the extremes, then ordinary ones.
fn odd(k: usize) -> L {
    let v = values(LANES * 3, 10.0);
    let mut a: L = std::array::from_fn(|i| v[k * LANES + i]);
    let specials = [0.0, -0.0, f64::INFINITY, -f64::INFINITY, f64::NAN, 1e308, -1e-310, 0.5, -2.5];
    a[..specials.len()].copy_from_slice(&specials);
    a.rotate_left(k * 3);
    a
}

/// Every operation of the lane type `V` gives the portable lanes' bits, on awkward values.
pub fn every_operation<V: Wide>(tk: V::Token) {
    for k in 0..3 {
        let (x, y) = (odd(k), odd((k + 1) % 3));
        let (ax, ay, px, py) = (V::load(tk, &x), V::load(tk, &y), Lanes(x), Lanes(y));
        same(ax + ay, px + py, "add");
        same(ax - ay, px - py, "sub");
        same(ax * ay, px * py, "mul");
        same(ax / ay, px / py, "div");
        same(-ax, -px, "neg");
        same(ax.mul_add(ay, ax), px.mul_add(py, px), "mul_add");
        same(ax.sqrt(), px.sqrt(), "sqrt");
        same(ax.abs(), px.abs(), "abs");
        same(ax.floor(), px.floor(), "floor");
        same(ax.round_ties_even(), px.round_ties_even(), "round_ties_even");
        same(ax.min(ay), px.min(py), "min");
        same(ax.max(ay), px.max(py), "max");
        same(ax.copysign(ay), px.copysign(py), "copysign");
        same(ax.map_each(|v| v * 3.0), px.map_each(|v| v * 3.0), "map_each");
        same(V::splat(tk, 2.5), Lanes::splat(2.5), "splat");
        same(ax.flip_sign(ay), px.flip_sign(py), "flip_sign");
        for i in 0..LANES {
            // -x exactly where y's sign bit is set (-0 and a negative NaN included), x elsewhere.
            let want = if y[i].is_sign_negative() { -x[i] } else { x[i] };
            assert_eq!(px.flip_sign(py).0[i].to_bits(), want.to_bits(), "flip_sign lane {i}");
            assert_eq!(x[i].flip_sign(y[i]).to_bits(), want.to_bits(), "f64 flip_sign lane {i}");
        }
        static K: Spread<3> = Spread::of([1.5, -0.0, f64::NAN]);
        let (ak, pk) = (V::constants(tk, &K), Lanes::constants((), &K));
        for j in 0..3 {
            same(ak[j], pk[j], "constants");
            assert_eq!(pk[j].0.map(f64::to_bits), [K.0[j][0].to_bits(); LANES], "constants {j}");
        }
        for (m, n, what) in [
            (ax.lt(ay), px.lt(py), "lt"),
            (ax.le(ay), px.le(py), "le"),
            (ax.eq(ay), px.eq(py), "eq"),
            (all_finite(&[ax]), all_finite(&[px]), "all_finite"),
            (all_finite(&[ax, ay]), all_finite(&[px, py]), "all_finite of two"),
            (!(ax.lt(ay) & all_finite(&[ax])) | ay.eq(ax), !(px.lt(py) & all_finite(&[px])) | py.eq(px), "mask ops"),
        ] {
            assert_eq!(m.bits(), n.bits(), "{what}");
            assert_eq!((m.any(), m.all()), (WideMask::any(n), WideMask::all(n)), "{what}");
            same(V::select(m, ax, ay), Lanes::select(n, px, py), what);
            same(ax.zero_where(m), px.zero_where(n), what);
            same(px.zero_where(n), Lanes::select(n, Lanes::splat(0.0), px), "zero_where is select of +0");
        }
        let b: [bool; LANES] = std::array::from_fn(|i| (i * 7 + k) % 3 == 0);
        assert_eq!(V::from_bools(tk, &b).bits(), Mask::from_bools(&b).bits());
        assert_eq!(Mask::from_bools(&b).bits(), (0..LANES).map(|i| u32::from(b[i]) << i).sum::<u32>());
        assert!(V::from_bools(tk, &[true; LANES]).all() && !V::from_bools(tk, &[false; LANES]).any());
        same(atan2(ay, ax), atan2(py, px), "atan2");
        same(less_atan2(ax, ay, ax), less_atan2(px, py, px), "less_atan2");
        let (sa, ca) = sin_cos(ax.min(V::splat(tk, 1e6)).max(V::splat(tk, -1e6)));
        let (sp, cp) = sin_cos(px.min(Lanes::splat(1e6)).max(Lanes::splat(-1e6)));
        same(sa, sp, "sin");
        same(ca, cp, "cos");
    }
}

/// The lane type `V`'s gathers and interpolation take each lane's row, clamped, as the portable ones.
pub fn gathers_and_interpolation<V: Wide>(tk: V::Token) {
    let rows: Vec<[f64; 12]> = (0..9).map(|r| std::array::from_fn(|c| (r * 100 + c) as f64)).collect();
    let mut k: L = std::array::from_fn(|i| (i % 9) as f64);
    // Past either end, and NaN: clamped to the rows, NaN to the first.
    k[3] = -4.0;
    k[7] = 40.0;
    k[11] = f64::NAN;
    for from in [0, 6] {
        let a: [V; 6] = V::gather6(V::load(tk, &k), &rows, from);
        let p: [Lanes; 6] = Lanes::gather6(Lanes(k), &rows, from);
        for j in 0..6 {
            same(a[j], p[j], "gather6");
            let row = |i: usize| {
                if i == 3 || i == 11 {
                    0
                } else if i == 7 {
                    8
                } else {
                    i % 9
                }
            };
            for i in 0..LANES {
                assert_eq!(a[j].store()[i], (row(i) * 100 + from + j) as f64, "lane {i} column {}", from + j);
            }
        }
    }
    let (a, p): ([V; 12], [Lanes; 12]) = (V::gather12(V::load(tk, &k), &rows), Lanes::gather12(Lanes(k), &rows));
    for j in 0..12 {
        same(a[j], p[j], "gather12");
        let six = Lanes::gather6(Lanes(k), &rows, 6 * (j / 6));
        same(a[j], six[j % 6], "gather12 against gather6");
    }
    // The interpolation between the loads: the portable lanes' and each lane's f64 bits, rows of six and
    // of twelve, t and s anywhere in [0, 1] (and a row with no rise).
    let t: L = std::array::from_fn(|i| (i as f64 * 0.37).fract());
    let s: L = std::array::from_fn(|i| (i as f64 * 0.61 + 0.1).fract());
    let six: Vec<[f64; 6]> = rows.iter().map(|r| std::array::from_fn(|c| r[c] * 1e-3 - 0.2)).collect();
    let twelve: Vec<[f64; 12]> = rows.iter().map(|r| r.map(|x| (x * 0.731).sin())).collect();
    let (at, as_, ak) = (V::load(tk, &t), V::load(tk, &s), V::load(tk, &k));
    let a6 = V::interpolate6(ak, at, &six);
    let p6 = Lanes::interpolate6(Lanes(k), Lanes(t), &six);
    let a12 = V::interpolate12(ak, at, as_, &twelve);
    let p12 = Lanes::interpolate12(Lanes(k), Lanes(t), Lanes(s), &twelve);
    for j in 0..3 {
        same(a6[j], p6[j], "interpolate6");
        same(a12[j], p12[j], "interpolate12");
        for i in 0..LANES {
            let row = f64::segment(k[i], six.len());
            let one = f64::interpolate6(row, t[i], &six)[j];
            assert_eq!(a6[j].store()[i].to_bits(), one.to_bits(), "interpolate6 lane {i}");
            let one = f64::interpolate12(row, t[i], s[i], &twelve)[j];
            assert_eq!(a12[j].store()[i].to_bits(), one.to_bits(), "interpolate12 lane {i}");
        }
    }
    // The kernel's rows are padded to whole cache lines (`aero::Row`: eight and sixteen numbers): the same
    // numbers read from them.
    let pad8: Vec<[f64; 8]> =
        six.iter().map(|r| std::array::from_fn(|c| if c < 6 { r[c] } else { f64::NAN })).collect();
    let pad16: Vec<[f64; 16]> =
        twelve.iter().map(|r| std::array::from_fn(|c| if c < 12 { r[c] } else { f64::NAN })).collect();
    let (b6, b12) = (V::interpolate6(ak, at, &pad8), V::interpolate12(ak, at, as_, &pad16));
    for j in 0..3 {
        same(b6[j], p6[j], "interpolate6, rows of eight");
        same(b12[j], p12[j], "interpolate12, rows of sixteen");
    }
    assert!(V::interpolate6::<6>(ak, at, &[]).iter().all(|c| c.store() == [0.0; LANES]), "no rows: zeros");
    assert!(V::interpolate12::<12>(ak, at, as_, &[]).iter().all(|c| c.store() == [0.0; LANES]), "no rows: zeros");
    assert!(V::gather6::<6>(V::splat(tk, 1.0), &[], 0).iter().all(|c| c.store() == [0.0; LANES]));
    assert!(V::gather12::<12>(V::splat(tk, 1.0), &[]).iter().all(|c| c.store() == [0.0; LANES]));
}

/// Runs the two comparisons with each wide lane type this CPU has.
struct Compare;

impl EachWide for Compare {
    fn run<V: Wide>(&mut self, tk: V::Token, _name: &'static str) {
        every_operation::<V>(tk);
        gathers_and_interpolation::<V>(tk);
    }
}

/// The AVX2 and AVX-512 lanes (where this CPU has them) give the portable lanes' bits in every operation,
/// and their gathers and interpolation take each lane's row and clamp as the portable ones do.
#[test]
fn the_wide_lanes_give_the_portable_lanes_bits() {
    struct Names(Vec<&'static str>);
    impl EachWide for Names {
        fn run<V: Wide>(&mut self, _: V::Token, name: &'static str) {
            self.0.push(name);
        }
    }
    let mut names = Names(Vec::new());
    for_each_wide(&mut names);
    #[cfg(target_arch = "x86_64")]
    let avx = std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma");
    #[cfg(not(target_arch = "x86_64"))]
    let avx = false;
    assert_eq!(names.0.contains(&"AVX2"), avx, "{:?}", names.0);
    assert_eq!(names.0[0], "portable");
    for_each_wide(&mut Compare);
}
