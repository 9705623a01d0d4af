//! [`Lanes`](super::Lanes) in two AVX-512 registers: the batch path's number type on CPUs with AVX-512 F
//! and DQ (faster than [`super::avx`]'s four AVX2 registers, as `docs/performance-log.md` measures: the
//! same instructions a register, half as many registers, comparisons into mask registers, and a gather
//! instruction a table column instead of transposes). The results are the
//! same bits as the portable lanes and as `f64` (tests: the same IEEE operations, the same fused
//! multiply-add, `vminpd`/`vmaxpd` giving the other operand when one is NaN, as [`Real::min`] says).
//!
//! *Safety invariant*: as [`super::avx`]'s: an [`Avx512`] value (or mask) is only made with an
//! [`Avx512Token`], which only [`Wide::available`] makes, after the run-time check that the CPU has AVX-512
//! F and DQ, AVX2 and FMA ([`available`]); the batch path calls the operations inside code compiled for them
//! (`batch::fly_many`), and they are `#[inline(always)]`.
#![allow(clippy::needless_range_loop)]

use super::{L, LANES, Real, Wide, WideMask};
use std::arch::x86_64::*;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// Whether this CPU has what code using [`Avx512`] is compiled for (`avx512f,avx512dq,avx2,fma`: the
/// AVX2 helpers of the shared lane code come along), checked at run time.
fn available() -> bool {
    std::is_x86_feature_detected!("avx512f")
        && std::is_x86_feature_detected!("avx512dq")
        && std::is_x86_feature_detected!("avx2")
        && std::is_x86_feature_detected!("fma")
}

/// The proof that this CPU has what [`Avx512`] uses: zero-sized, made only by [`Wide::available`] for
/// [`Avx512`] after [`available`] (the private field keeps every other place from making one).
#[derive(Clone, Copy)]
pub(crate) struct Avx512Token(());

/// Sixteen doubles in two AVX-512 registers.
#[derive(Clone, Copy)]
pub(crate) struct Avx512([__m512d; 2]);

/// A comparison of [`Avx512`] values: a mask register's eight bits a register.
#[derive(Clone, Copy)]
pub(crate) struct Avx512Mask([__mmask8; 2]);

/// The two registers of `f(register index)`, written out (no loop: ARCHITECTURE.md, "Build time").
macro_rules! two {
    ($k:ident => $e:expr) => {{
        // SAFETY: the type's invariant (module docs): this code runs only where AVX-512 F and DQ are.
        #[allow(unused_unsafe)]
        let r = unsafe {
            [
                {
                    let $k = 0;
                    $e
                },
                {
                    let $k = 1;
                    $e
                },
            ]
        };
        r
    }};
}

/// The bits of a register as integers.
#[inline(always)]
fn si(x: __m512d) -> __m512i {
    // SAFETY: the type's invariant.
    unsafe { _mm512_castpd_si512(x) }
}

/// Integers' bits as doubles.
#[inline(always)]
fn pd(x: __m512i) -> __m512d {
    // SAFETY: the type's invariant.
    unsafe { _mm512_castsi512_pd(x) }
}

macro_rules! op {
    ($trait:ident, $method:ident, $intrinsic:ident) => {
        impl $trait for Avx512 {
            type Output = Avx512;
            #[inline(always)]
            fn $method(self, o: Avx512) -> Avx512 {
                Avx512(two!(k => $intrinsic(self.0[k], o.0[k])))
            }
        }
    };
}
op!(Add, add, _mm512_add_pd);
op!(Sub, sub, _mm512_sub_pd);
op!(Mul, mul, _mm512_mul_pd);
op!(Div, div, _mm512_div_pd);

impl Neg for Avx512 {
    type Output = Avx512;
    #[inline(always)]
    fn neg(self) -> Avx512 {
        Avx512(two!(k => pd(_mm512_xor_si512(si(self.0[k]), _mm512_set1_epi64(i64::MIN)))))
    }
}
impl BitAnd for Avx512Mask {
    type Output = Avx512Mask;
    #[inline(always)]
    fn bitand(self, o: Avx512Mask) -> Avx512Mask {
        Avx512Mask([self.0[0] & o.0[0], self.0[1] & o.0[1]])
    }
}
impl BitOr for Avx512Mask {
    type Output = Avx512Mask;
    #[inline(always)]
    fn bitor(self, o: Avx512Mask) -> Avx512Mask {
        Avx512Mask([self.0[0] | o.0[0], self.0[1] | o.0[1]])
    }
}
impl Not for Avx512Mask {
    type Output = Avx512Mask;
    #[inline(always)]
    fn not(self) -> Avx512Mask {
        Avx512Mask([!self.0[0], !self.0[1]])
    }
}

impl Real for Avx512 {
    type Mask = Avx512Mask;
    type Token = Avx512Token;
    #[inline(always)]
    fn all(m: Avx512Mask) -> bool {
        m.0[0] & m.0[1] == 0xff
    }
    #[inline(always)]
    fn token(self) -> Avx512Token {
        Avx512Token(())
    }
    #[inline(always)]
    fn splat(_: Avx512Token, x: f64) -> Avx512 {
        Avx512(two!(_k => _mm512_set1_pd(x)))
    }
    #[inline(always)]
    fn mul_add(self, a: Avx512, b: Avx512) -> Avx512 {
        Avx512(two!(k => _mm512_fmadd_pd(self.0[k], a.0[k], b.0[k])))
    }
    #[inline(always)]
    fn sqrt(self) -> Avx512 {
        Avx512(two!(k => _mm512_sqrt_pd(self.0[k])))
    }
    #[inline(always)]
    fn abs(self) -> Avx512 {
        Avx512(two!(k => _mm512_abs_pd(self.0[k])))
    }
    #[inline(always)]
    fn floor(self) -> Avx512 {
        Avx512(two!(k => _mm512_roundscale_pd::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(self.0[k])))
    }
    #[inline(always)]
    fn round_ties_even(self) -> Avx512 {
        Avx512(two!(k => _mm512_roundscale_pd::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(self.0[k])))
    }
    #[inline(always)]
    fn lt(self, o: Avx512) -> Avx512Mask {
        Avx512Mask(two!(k => _mm512_cmp_pd_mask::<_CMP_LT_OQ>(self.0[k], o.0[k])))
    }
    #[inline(always)]
    fn le(self, o: Avx512) -> Avx512Mask {
        Avx512Mask(two!(k => _mm512_cmp_pd_mask::<_CMP_LE_OQ>(self.0[k], o.0[k])))
    }
    #[inline(always)]
    fn eq(self, o: Avx512) -> Avx512Mask {
        Avx512Mask(two!(k => _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(self.0[k], o.0[k])))
    }
    #[inline(always)]
    fn copysign(self, sign: Avx512) -> Avx512 {
        Avx512(two!(k => {
            let s = _mm512_set1_epi64(i64::MIN);
            pd(_mm512_or_si512(_mm512_andnot_si512(s, si(self.0[k])), _mm512_and_si512(s, si(sign.0[k]))))
        }))
    }
    #[inline(always)]
    fn flip_sign(self, by: Avx512) -> Avx512 {
        Avx512(two!(k => {
            let s = _mm512_set1_epi64(i64::MIN);
            pd(_mm512_xor_si512(si(self.0[k]), _mm512_and_si512(s, si(by.0[k]))))
        }))
    }
    #[inline(always)]
    fn map_each(self, f: impl Fn(f64) -> f64) -> Avx512 {
        Avx512::load(self.token(), &self.store().map(f))
    }
    #[inline(always)]
    fn select(m: Avx512Mask, a: Avx512, b: Avx512) -> Avx512 {
        Avx512(two!(k => _mm512_mask_blend_pd(m.0[k], b.0[k], a.0[k])))
    }
    #[inline(always)]
    fn min(self, o: Avx512) -> Avx512 {
        Avx512(two!(k => _mm512_min_pd(self.0[k], o.0[k])))
    }
    #[inline(always)]
    fn max(self, o: Avx512) -> Avx512 {
        Avx512(two!(k => _mm512_max_pd(self.0[k], o.0[k])))
    }
    type Row = Avx512;
    #[inline(always)]
    fn row_number(k: Avx512) -> Avx512 {
        k
    }
    #[inline(always)]
    fn segment(pos: Avx512, _rows: usize) -> Avx512 {
        super::float_segment(pos)
    }
    #[inline(always)]
    fn gather6<const N: usize>(k: Avx512, rows: &[[f64; N]], from: usize) -> [Avx512; 6] {
        assert!(from + 6 <= N, "columns {from} to {} of rows of {N}", from + 6);
        let tk = k.token();
        let Some(last) = rows.len().checked_sub(1) else { return [Avx512::splat(tk, 0.0); 6] };
        let k = k.max(Avx512::splat(tk, 0.0)).min(Avx512::splat(tk, last as f64));
        // The offset of each lane's first number, row * N + from: exact in floating point (whole numbers far
        // below 2^52), then an integer by the magic-number conversion (super::whole_to_index). One gather
        // instruction a column and register.
        let two_52 = Avx512::splat(tk, 4_503_599_627_370_496.0);
        let at = k.mul_add(Avx512::splat(tk, N as f64), Avx512::splat(tk, from as f64) + two_52);
        let idx = two!(r => _mm512_sub_epi64(si(at.0[r]), si(two_52.0[r])));
        let base = rows.as_ptr().cast::<f64>();
        let mut out = [Avx512::splat(tk, 0.0); 6];
        for j in 0..6 {
            // SAFETY: every offset is a row's start plus from + j < N, inside `rows`.
            out[j] = Avx512(two!(r => _mm512_i64gather_pd::<8>(
                _mm512_add_epi64(idx[r], _mm512_set1_epi64(j as i64)),
                base
            )));
        }
        out
    }
}

// SAFETY: `available` makes the token only where the CPU has every feature the operations use, and nothing
// else makes one.
impl super::Split for Avx512 {
    type Parts = super::Whole<Avx512>;
    #[inline(always)]
    fn parts(token: Avx512Token) -> super::Whole<Avx512> {
        super::Whole(token)
    }
}

unsafe impl Wide for Avx512 {
    #[inline(always)]
    fn available() -> Option<Avx512Token> {
        available().then_some(Avx512Token(()))
    }
    #[inline(always)]
    fn load(_: Avx512Token, a: &L) -> Avx512 {
        Avx512(two!(k => _mm512_loadu_pd(a.as_ptr().add(8 * k))))
    }
    #[inline(always)]
    fn store(self) -> L {
        let mut a = [0.0; LANES];
        two!(k => _mm512_storeu_pd(a.as_mut_ptr().add(8 * k), self.0[k]));
        a
    }
    #[inline(always)]
    fn from_bools(_: Avx512Token, b: &[bool; LANES]) -> Avx512Mask {
        let mut m = [0u8; 2];
        for i in 0..LANES {
            m[i / 8] |= u8::from(b[i]) << (i % 8);
        }
        Avx512Mask(m)
    }
}

impl WideMask for Avx512Mask {
    #[inline(always)]
    fn bits(self) -> u32 {
        u32::from(self.0[0]) | u32::from(self.0[1]) << 8
    }
}
