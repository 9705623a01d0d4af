//! [`Lanes`](super::Lanes) in AVX2 registers: the batch path's number type on CPUs with AVX2 and FMA.
//!
//! The portable [`Lanes`](super::Lanes) is an array that every operation reads and writes through memory
//! (the compiler turns each loop into vector instructions, but keeps the arrays on the stack: measured, a
//! third of a batch's instructions were those loads and stores, and zeroing of arrays it did not see were
//! overwritten). [`Avx`] holds the same sixteen values as four `__m256d` values the compiler keeps in
//! registers, and each operation is the one instruction per register it names. The results are the same
//! bits as the portable lanes and as `f64` (tests below): the same IEEE operations, the same fused
//! multiply-add, min and max as `minpd`/`maxpd` (the other operand when one is NaN, as [`Real::min`] says).
//!
//! *Safety invariant*: an [`Avx`] value (or mask) is only made with an [`AvxToken`], which only
//! [`Wide::available`] makes, after the run-time check that the CPU has AVX2 and FMA; every other operation
//! takes values, so every `unsafe` intrinsic below runs on a CPU that has it. The batch path calls them inside
//! code compiled for AVX2 and FMA (`batch::fly_many`), and they are `#[inline(always)]`, so that they become
//! those instructions in their caller.

// Each operation is four intrinsic calls, one per register; the loops over the four are written out.
#![allow(clippy::needless_range_loop)]

use super::{Fused, L, LANES, Real, Wide, WideMask, at_segment, at_segments};
use std::arch::x86_64::*;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};
/// The proof that this CPU has AVX2 and FMA: zero-sized, and made only by [`Wide::available`] for [`Avx`]
/// after the run-time check (the private field keeps every other place from making one).
#[derive(Clone, Copy)]
pub(crate) struct AvxToken(());

/// Each lane's row for a gather from `len` rows, from the registers `k` of a lane type (lane 4 r + i at
/// 4 r + i): `k` clamped in floating point to the rows (a NaN to 0) and made an index by the magic-number
/// conversion (super::whole_to_index), in vector registers; `None` when there are no rows. (The registers
/// come from a lane type's value, made with its token: the type's invariant.)
#[inline(always)]
fn row_indices(k: &[__m256d], len: usize) -> Option<[u64; LANES]> {
    let last = len.checked_sub(1)?;
    let mut index = [0u64; LANES];
    for r in 0..k.len().min(LANES / 4) {
        // SAFETY: the type's invariant; `index` has room for the four lanes at 4 r.
        unsafe {
            let two_52 = _mm256_set1_pd(4_503_599_627_370_496.0);
            // (`last` through `i64`, one conversion instruction, where `usize` to `f64` is five without AVX-512.)
            let kr = _mm256_min_pd(_mm256_max_pd(k[r], _mm256_set1_pd(0.0)), _mm256_set1_pd(last as i64 as f64));
            let bits = _mm256_sub_epi64(bits_of(_mm256_add_pd(kr, two_52)), bits_of(two_52));
            _mm256_storeu_si256(index.as_mut_ptr().add(4 * r).cast(), bits);
        }
    }
    Some(index)
}

/// Where the rows of register `r`'s four lanes start: row `index[4 r + i]` of the rows of `n` at `base` for
/// lane `4 r + i`. (Plain pointer arithmetic, no closure: a closure is compiled without AVX, and its
/// intrinsics would be calls; this is written out for the same habit.)
///
/// # Safety
/// Every such row lies inside the rows at `base`.
#[inline(always)]
unsafe fn row_pointers(base: *const f64, index: &[u64; LANES], r: usize, n: usize) -> [*const f64; 4] {
    // SAFETY: the caller's promise.
    unsafe {
        [
            base.add(index[4 * r] as usize * n),
            base.add(index[4 * r + 1] as usize * n),
            base.add(index[4 * r + 2] as usize * n),
            base.add(index[4 * r + 3] as usize * n),
        ]
    }
}

/// Columns `from` to `from + 3` of four lanes' rows, as four registers (register c: column `from + c` of
/// the four lanes; a [`Quad`] each, ready for the interpolation): a 4 x 4 transpose of whole-register loads.
///
/// # Safety
/// The type's invariant (AVX2 present), and each row has its columns `from` to `from + 3`.
#[inline(always)]
unsafe fn four_columns(p: &[*const f64; 4], from: usize) -> [Quad; 4] {
    // SAFETY: the caller's promises.
    let c = unsafe {
        transpose(
            _mm256_loadu_pd(p[0].add(from)),
            _mm256_loadu_pd(p[1].add(from)),
            _mm256_loadu_pd(p[2].add(from)),
            _mm256_loadu_pd(p[3].add(from)),
        )
    };
    [Quad(c[0]), Quad(c[1]), Quad(c[2]), Quad(c[3])]
}

/// Columns `from` to `from + 5` of four lanes' rows, as six registers: the first four by
/// [`four_columns`], the last two from pairs.
///
/// # Safety
/// The type's invariant (AVX2 present), and each row has its columns `from` to `from + 5`.
#[inline(always)]
unsafe fn six_columns(p: &[*const f64; 4], from: usize) -> [Quad; 6] {
    // SAFETY: the caller's promises.
    unsafe {
        let c = four_columns(p, from);
        let q02 = _mm256_set_m128d(_mm_loadu_pd(p[2].add(from + 4)), _mm_loadu_pd(p[0].add(from + 4)));
        let q13 = _mm256_set_m128d(_mm_loadu_pd(p[3].add(from + 4)), _mm_loadu_pd(p[1].add(from + 4)));
        [c[0], c[1], c[2], c[3], Quad(_mm256_unpacklo_pd(q02, q13)), Quad(_mm256_unpackhi_pd(q02, q13))]
    }
}

/// The 4 x 4 transpose: four rows of four in, four columns out.
///
/// # Safety
/// The type's invariant (AVX2 present).
#[inline(always)]
unsafe fn transpose(r0: __m256d, r1: __m256d, r2: __m256d, r3: __m256d) -> [__m256d; 4] {
    // SAFETY: the caller's promise.
    unsafe {
        let (t0, t1) = (_mm256_unpacklo_pd(r0, r1), _mm256_unpackhi_pd(r0, r1));
        let (t2, t3) = (_mm256_unpacklo_pd(r2, r3), _mm256_unpackhi_pd(r2, r3));
        [
            _mm256_permute2f128_pd::<0x20>(t0, t2),
            _mm256_permute2f128_pd::<0x20>(t1, t3),
            _mm256_permute2f128_pd::<0x31>(t0, t2),
            _mm256_permute2f128_pd::<0x31>(t1, t3),
        ]
    }
}

/// The bits of a register as integers.
#[inline(always)]
fn bits_of(x: __m256d) -> __m256i {
    // SAFETY: the type's invariant.
    unsafe { _mm256_castpd_si256(x) }
}

/// `[f(0), f(1), ...]` over the registers listed, written out (no loop: docs/performance-log.md, "Build
/// time"). SAFETY of the callers: the type's invariant (module docs): this code runs only where AVX2 and FMA
/// are.
macro_rules! each {
    ([$($i:literal),*], $k:ident => $e:expr) => {{
        // SAFETY: the type's invariant (module docs).
        #[allow(unused_unsafe)]
        let r = unsafe { [$({
            let $k = $i;
            $e
        }),*] };
        r
    }};
}

/// A binary operation of a lane type, register by register.
macro_rules! avx_op {
    ($ty:ident, [$($i:literal),*], $trait:ident, $method:ident, $intrinsic:ident) => {
        impl $trait for $ty {
            type Output = $ty;
            #[inline(always)]
            fn $method(self, o: $ty) -> $ty {
                $ty(each!([$($i),*], k => $intrinsic(self.0[k], o.0[k])))
            }
        }
    };
}

/// A binary operation of a lane type's mask, register by register.
macro_rules! mask_op {
    ($ty:ident, [$($i:literal),*], $trait:ident, $method:ident, $intrinsic:ident) => {
        impl $trait for $ty {
            type Output = $ty;
            #[inline(always)]
            fn $method(self, o: $ty) -> $ty {
                $ty(each!([$($i),*], k => $intrinsic(self.0[k], o.0[k])))
            }
        }
    };
}

/// A lane type of `$n` AVX2 registers (4 `$n` lanes) with its mask: the struct, its operations and its
/// [`Real`] implementation, the same for every width (each operation written out register by register).
macro_rules! avx_lanes {
    ($(#[$doc:meta])* $name:ident, $mask:ident, $n:literal, [$($idx:literal),*]) => {
$(#[$doc])*
    #[derive(Clone, Copy)]
    pub(crate) struct $name([__m256d; $n]);

    /// A comparison of its values: all ones where it holds, as doubles' bits (what `blendvpd` reads).
    #[derive(Clone, Copy)]
    pub(crate) struct $mask([__m256d; $n]);

    avx_op!($name, [$($idx),*], Add, add, _mm256_add_pd);
    avx_op!($name, [$($idx),*], Sub, sub, _mm256_sub_pd);
    avx_op!($name, [$($idx),*], Mul, mul, _mm256_mul_pd);
    avx_op!($name, [$($idx),*], Div, div, _mm256_div_pd);

    impl Neg for $name {
        type Output = $name;
        #[inline(always)]
        fn neg(self) -> $name {
            $name(each!([$($idx),*], k => _mm256_xor_pd(self.0[k], _mm256_set1_pd(-0.0))))
        }
    }

    mask_op!($mask, [$($idx),*], BitAnd, bitand, _mm256_and_pd);
    mask_op!($mask, [$($idx),*], BitOr, bitor, _mm256_or_pd);

    impl Not for $mask {
        type Output = $mask;
        #[inline(always)]
        fn not(self) -> $mask {
            $mask(each!([$($idx),*], k => _mm256_xor_pd(self.0[k], _mm256_castsi256_pd(_mm256_set1_epi64x(-1)))))
        }
    }

    impl Real for $name {
        type Mask = $mask;
        type Token = AvxToken;
        #[inline(always)]
        fn all(m: $mask) -> bool {
            m.all_lanes()
        }
        #[inline(always)]
        fn splat(_: AvxToken, x: f64) -> $name {
            $name(each!([$($idx),*], _k => _mm256_set1_pd(x)))
        }
        #[inline(always)]
        fn token(self) -> AvxToken {
            AvxToken(())
        }
        #[inline(always)]
        fn constants<const N: usize>(_: AvxToken, k: &'static super::Spread<N>) -> [$name; N] {
            let p: *const super::Spread<N> = std::hint::black_box(k);
            let mut out = [$name(each!([$($idx),*], _k => _mm256_setzero_pd())); N];
            for i in 0..N {
                // SAFETY: the type's invariant; each row of `k` has sixteen numbers.
                out[i] = $name(each!([$($idx),*], r => _mm256_loadu_pd((*p).0[i].as_ptr().add(4 * r))));
            }
            out
        }
        #[inline(always)]
        fn mul_add(self, a: $name, b: $name) -> $name {
            $name(each!([$($idx),*], k => _mm256_fmadd_pd(self.0[k], a.0[k], b.0[k])))
        }
        #[inline(always)]
        fn sqrt(self) -> $name {
            $name(each!([$($idx),*], k => _mm256_sqrt_pd(self.0[k])))
        }
        #[inline(always)]
        fn abs(self) -> $name {
            $name(each!([$($idx),*], k => _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0[k])))
        }
        #[inline(always)]
        fn floor(self) -> $name {
            $name(each!([$($idx),*], k => _mm256_floor_pd(self.0[k])))
        }
        #[inline(always)]
        fn round_ties_even(self) -> $name {
            const NEAREST: i32 = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
            $name(each!([$($idx),*], k => _mm256_round_pd::<NEAREST>(self.0[k])))
        }
        #[inline(always)]
        fn lt(self, o: $name) -> $mask {
            $mask(each!([$($idx),*], k => _mm256_cmp_pd::<_CMP_LT_OQ>(self.0[k], o.0[k])))
        }
        #[inline(always)]
        fn le(self, o: $name) -> $mask {
            $mask(each!([$($idx),*], k => _mm256_cmp_pd::<_CMP_LE_OQ>(self.0[k], o.0[k])))
        }
        #[inline(always)]
        fn eq(self, o: $name) -> $mask {
            $mask(each!([$($idx),*], k => _mm256_cmp_pd::<_CMP_EQ_OQ>(self.0[k], o.0[k])))
        }
        #[inline(always)]
        fn copysign(self, sign: $name) -> $name {
            $name(each!([$($idx),*], k => _mm256_or_pd(
                _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0[k]),
                _mm256_and_pd(_mm256_set1_pd(-0.0), sign.0[k])
            )))
        }
        #[inline(always)]
        fn flip_sign(self, by: $name) -> $name {
            $name(each!([$($idx),*], k => _mm256_xor_pd(self.0[k], _mm256_and_pd(_mm256_set1_pd(-0.0), by.0[k]))))
        }
        #[inline(always)]
        fn to_quadrant(j: $name, sin_r: $name, cos_r: $name) -> ($name, $name) {
            // j's low bits as an integer (the magic-number conversion: j + 1.5 2^52 lies in [2^52, 2^53) for
            // |j| < 2^51, where the spacing is 1, so its low bits are those of j + 2^51, and 2^51 is 0 mod 4),
            // and the quadrant's bits moved to the sign: bit 0 chooses (blendvpd reads the sign bit), bit 1
            // negates the sine, bit 1 of j + 1 the cosine.
            let magic = $name::splat(j.token(), 6_755_399_441_055_744.0).0[0];
            let sign = bits_of($name::splat(j.token(), -0.0).0[0]);
            let (mut s, mut c) = ([sin_r.0[0]; $n], [cos_r.0[0]; $n]);
            for k in 0..$n {
                // SAFETY: the type's invariant.
                unsafe {
                    let q = bits_of(_mm256_add_pd(j.0[k], magic));
                    let swap = _mm256_castsi256_pd(_mm256_slli_epi64::<63>(q));
                    let a = _mm256_blendv_pd(sin_r.0[k], cos_r.0[k], swap);
                    let b = _mm256_blendv_pd(cos_r.0[k], sin_r.0[k], swap);
                    let sin_neg = _mm256_and_si256(_mm256_slli_epi64::<62>(q), sign);
                    let cos_neg =
                        _mm256_and_si256(_mm256_slli_epi64::<62>(_mm256_add_epi64(q, _mm256_set1_epi64x(1))), sign);
                    s[k] = _mm256_xor_pd(a, _mm256_castsi256_pd(sin_neg));
                    c[k] = _mm256_xor_pd(b, _mm256_castsi256_pd(cos_neg));
                }
            }
            ($name(s), $name(c))
        }
        #[inline(always)]
        fn map_each(self, f: impl Fn(f64) -> f64) -> $name {
            let mut a = [0.0; 4 * $n];
            for k in 0..$n {
                // SAFETY: the type's invariant; `a` has room for the four lanes at 4 k.
                unsafe { _mm256_storeu_pd(a.as_mut_ptr().add(4 * k), self.0[k]) };
            }
            let a = a.map(f);
            $name(each!([$($idx),*], k => _mm256_loadu_pd(a.as_ptr().add(4 * k))))
        }
        #[inline(always)]
        fn zero_where(self, m: $mask) -> $name {
            $name(each!([$($idx),*], k => _mm256_andnot_pd(m.0[k], self.0[k])))
        }
        #[inline(always)]
        fn select(m: $mask, a: $name, b: $name) -> $name {
            $name(each!([$($idx),*], k => _mm256_blendv_pd(b.0[k], a.0[k], m.0[k])))
        }
        #[inline(always)]
        fn min(self, o: $name) -> $name {
            // minpd gives its second operand when either is NaN: `o` when self is NaN, as the trait says.
            $name(each!([$($idx),*], k => _mm256_min_pd(self.0[k], o.0[k])))
        }
        #[inline(always)]
        fn max(self, o: $name) -> $name {
            $name(each!([$($idx),*], k => _mm256_max_pd(self.0[k], o.0[k])))
        }
        type Row = $name;
        #[inline(always)]
        fn row_number(k: $name) -> $name {
            k
        }
        #[inline(always)]
        fn segment(pos: $name, _rows: usize) -> $name {
            super::float_segment(pos)
        }
        #[inline(always)]
        fn gather6<const N: usize>(k: $name, rows: &[[f64; N]], from: usize) -> [$name; 6] {
            assert!(from + 6 <= N, "columns {from} to {} of rows of {N}", from + 6);
            let zero = $name::splat(k.token(), 0.0);
            let Some(index) = k.row_indices(rows.len()) else { return [zero; 6] };
            let base = rows.as_ptr().cast::<f64>();
            let mut out = [zero.0; 6];
            for r in 0..$n {
                // SAFETY: the type's invariant; every index is at most the last row and from + 6 <= N, so each
                // row's six numbers lie inside `rows`.
                let c = unsafe { six_columns(&row_pointers(base, &index, r, N), from) };
                for j in 0..6 {
                    out[j][r] = c[j].0;
                }
            }
            [$name(out[0]), $name(out[1]), $name(out[2]), $name(out[3]), $name(out[4]), $name(out[5])]
        }
        #[inline(always)]
        fn interpolate6<const N: usize>(k: $name, t: $name, rows: &[[f64; N]]) -> [$name; 3] {
            assert!(N >= 6, "rows of {N}");
            let zero = $name::splat(k.token(), 0.0);
            let Some(index) = k.row_indices(rows.len()) else { return at_segment(t, [zero; 6]) };
            let base = rows.as_ptr().cast::<f64>();
            let mut out = [zero.0; 3];
            for r in 0..$n {
                // Each four lanes' rows loaded, transposed and interpolated before the next four's: eight
                // registers live, not twenty-four. (Loops, no closures: a closure is compiled without AVX, and
                // its intrinsics would be calls.)
                // SAFETY: the type's invariant; every index is at most the last row, so each row's six numbers
                // lie inside `rows`.
                let c = unsafe { six_columns(&row_pointers(base, &index, r, N), 0) };
                let [cl, cd, cm] = at_segment(Quad(t.0[r]), c);
                (out[0][r], out[1][r], out[2][r]) = (cl.0, cd.0, cm.0);
            }
            [$name(out[0]), $name(out[1]), $name(out[2])]
        }
        #[inline(always)]
        fn interpolate12<const N: usize>(k: $name, t: $name, s: $name, rows: &[[f64; N]]) -> [$name; 3] {
            assert!(N >= 12, "rows of {N}");
            let zero = $name::splat(k.token(), 0.0);
            let Some(index) = k.row_indices(rows.len()) else { return at_segments(t, s, [zero; 12]) };
            let base = rows.as_ptr().cast::<f64>();
            let mut out = [zero.0; 3];
            for r in 0..$n {
                // As `interpolate6`: each four lanes' twelve columns (three 4 x 4 transposes) interpolated at once.
                // SAFETY: the type's invariant; every index is at most the last row, so each row's twelve numbers
                // lie inside `rows`.
                let (a, b, c) = unsafe {
                    let p = row_pointers(base, &index, r, N);
                    (four_columns(&p, 0), four_columns(&p, 4), four_columns(&p, 8))
                };
                let q = [a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3], c[0], c[1], c[2], c[3]];
                let [cl, cd, cm] = at_segments(Quad(t.0[r]), Quad(s.0[r]), q);
                (out[0][r], out[1][r], out[2][r]) = (cl.0, cd.0, cm.0);
            }
            [$name(out[0]), $name(out[1]), $name(out[2])]
        }
    }

    impl $name {
        /// Each lane's row for a gather from `len` rows (lane i at i): as [`row_indices`].
        #[inline(always)]
        fn row_indices(self, len: usize) -> Option<[u64; LANES]> {
            row_indices(&self.0, len)
        }
    }

    impl $mask {
        /// Whether it holds, lane by lane: lane i is bit i.
        #[inline(always)]
        pub(crate) fn lane_bits(self) -> u32 {
            let m = each!([$($idx),*], k => _mm256_movemask_pd(self.0[k]) as u32);
            let mut b = 0;
            for k in 0..$n {
                b |= m[k] << (4 * k);
            }
            b
        }
        /// Whether it holds in every lane: the registers and-ed, one `movmskpd`.
        #[inline(always)]
        pub(crate) fn all_lanes(self) -> bool {
            let mut a = self.0[0];
            for k in 1..$n {
                // SAFETY: the type's invariant.
                a = unsafe { _mm256_and_pd(a, self.0[k]) };
            }
            // SAFETY: the type's invariant.
            unsafe { _mm256_movemask_pd(a) == 0xf }
        }
        /// Whether it holds in any lane: the registers or-ed, one `movmskpd`.
        #[inline(always)]
        pub(crate) fn any_lane(self) -> bool {
            let mut a = self.0[0];
            for k in 1..$n {
                // SAFETY: the type's invariant.
                a = unsafe { _mm256_or_pd(a, self.0[k]) };
            }
            // SAFETY: the type's invariant.
            unsafe { _mm256_movemask_pd(a) != 0 }
        }
    }
    };
}

avx_lanes! {
    /// Sixteen doubles in four AVX registers: the batch's lane type on CPUs with AVX2 and FMA.
    Avx, AvxMask, 4, [0, 1, 2, 3]
}

avx_lanes! {
    /// Eight doubles in two AVX registers: half of an [`Avx`], what the batch's right-hand side runs on
    /// (`Halves`): a value is two of the sixteen registers instead of four, so fewer spill.
    Avx8, Avx8Mask, 2, [0, 1]
}

/// One register of four lanes, for the table interpolation between a gather's loads
/// ([`Real::interpolate6`], [`Real::interpolate12`]): the same fused multiply-add and subtraction as [`Avx`].
#[derive(Clone, Copy)]
struct Quad(__m256d);

impl Sub for Quad {
    type Output = Quad;
    #[inline(always)]
    fn sub(self, o: Quad) -> Quad {
        // SAFETY: the type's invariant (a `Quad` is only made from an `Avx`'s register).
        Quad(unsafe { _mm256_sub_pd(self.0, o.0) })
    }
}

impl Fused for Quad {
    #[inline(always)]
    fn fma(self, a: Quad, b: Quad) -> Quad {
        // SAFETY: as `sub`.
        Quad(unsafe { _mm256_fmadd_pd(self.0, a.0, b.0) })
    }
}

// SAFETY: `available` makes the token only where the CPU has AVX2 and FMA, all the operations use, and
// nothing else makes one.
unsafe impl Wide for Avx {
    #[inline(always)]
    fn available() -> Option<AvxToken> {
        (std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")).then_some(AvxToken(()))
    }
    #[inline(always)]
    fn load(_: AvxToken, a: &L) -> Avx {
        Avx(each!([0, 1, 2, 3], k => _mm256_loadu_pd(a.as_ptr().add(4 * k))))
    }
    #[inline(always)]
    fn store(self) -> L {
        let mut a = [0.0; LANES];
        for k in 0..4 {
            // SAFETY: the type's invariant; `a` has room for the four lanes at 4 k.
            unsafe { _mm256_storeu_pd(a.as_mut_ptr().add(4 * k), self.0[k]) };
        }
        a
    }
    #[inline(always)]
    fn from_bools(_: AvxToken, b: &[bool; LANES]) -> AvxMask {
        let mut m = [0i64; LANES];
        for i in 0..LANES {
            m[i] = -i64::from(b[i]);
        }
        AvxMask(each!([0, 1, 2, 3], k => _mm256_loadu_pd(m.as_ptr().add(4 * k).cast())))
    }
}

/// [`Avx`]'s sixteen lanes as two [`Avx8`] of eight (lanes 0 to 7, 8 to 15).
#[derive(Clone, Copy)]
pub(crate) struct Halves(AvxToken);

impl super::Split for Avx {
    type Parts = Halves;
    #[inline(always)]
    fn parts(token: AvxToken) -> Halves {
        Halves(token)
    }
}

impl super::Parts for Halves {
    type P = Avx8;
    const N: usize = 2;
    #[inline(always)]
    fn token(self) -> AvxToken {
        self.0
    }
    #[inline(always)]
    fn load(self, a: &L, p: usize) -> Avx8 {
        let a = &a[8 * p..8 * p + 8];
        Avx8(each!([0, 1], k => _mm256_loadu_pd(a.as_ptr().add(4 * k))))
    }
    #[inline(always)]
    fn store(self, x: Avx8, a: &mut L, p: usize) {
        let a = &mut a[8 * p..8 * p + 8];
        for k in 0..2 {
            // SAFETY: the type's invariant; `a` has room for the four lanes at 4 k.
            unsafe { _mm256_storeu_pd(a.as_mut_ptr().add(4 * k), x.0[k]) };
        }
    }
    #[inline(always)]
    fn bits(self, m: Avx8Mask, p: usize) -> u32 {
        m.lane_bits() << (8 * p)
    }
    #[inline(always)]
    fn any(self, m: Avx8Mask) -> bool {
        m.any_lane()
    }
    #[inline(always)]
    fn mask_of(self, b: &[bool; LANES], p: usize) -> Avx8Mask {
        let mut m = [0i64; 8];
        for i in 0..8 {
            m[i] = -i64::from(b[8 * p + i]);
        }
        Avx8Mask(each!([0, 1], k => _mm256_loadu_pd(m.as_ptr().add(4 * k).cast())))
    }
}

impl WideMask for AvxMask {
    #[inline(always)]
    fn bits(self) -> u32 {
        self.lane_bits()
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.any_lane()
    }
    #[inline(always)]
    fn all(self) -> bool {
        self.all_lanes()
    }
}
