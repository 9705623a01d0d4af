//! The numbers the flight's arithmetic is written in ([`Real`]): one `f64` for the single flight, or a group
//! of [`LANES`] independent values ([`Lanes`], one per flight of a batch). The right-hand side, the table
//! lookup, `atan2` and `sin_cos` are written once, generically, so the batch path computes what the single
//! flight computes by construction.
//!
//! A [`Lanes`] operation is a loop over a fixed-size array that the compiler turns into vector instructions
//! (every operation alone, so none is left scalar by a neighbour that does not vectorise); comparisons give
//! all-ones masks and `select` is a blend, so there is no branch per lane. On CPUs with AVX2 and FMA the
//! batch path uses `avx::Avx` instead: the same sixteen values in four registers, the same bits (tested),
//! without the arrays' loads and stores; with AVX-512 F and DQ, `avx512::Avx512`, two 512-bit registers. All
//! three are [`Wide`], the batch path's number type.
//!
//! `atan2` reduces to |u| <= tan(pi/8) with one division and takes atan(u) from a degree-10 polynomial in u^2
//! (fitted for this crate: Chebyshev interpolation, see [`atan2`]); `sin` and `cos` are Cephes' (Moshier)
//! polynomials on [-pi/4, pi/4] after a three-part Cody-Waite reduction by pi/2. Both are within a few ulp
//! of libm over the whole range (tests below). They are evaluated by Estrin's scheme on fused
//! multiply-adds, which keeps the chain of dependent operations short: every caller is compiled with FMA
//! where the CPU has it (the single flight and the batch path check at run time); without FMA, `mul_add` is
//! a correct but slow call into libm.

// Loops over lane indices are the form the compiler vectorises (several arrays indexed alike).
#![allow(clippy::needless_range_loop)]

use std::ops::{Add, BitAnd, BitOr, Div, Index, IndexMut, Mul, Neg, Not, Sub};

#[cfg(target_arch = "x86_64")]
pub(crate) mod avx;
mod trig;
use trig::to_quadrant_by_selects;
pub use trig::{atan2, less_atan2, sin_cos};
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx512;

/// Flights flown side by side in one lane group: four AVX2 registers of doubles. A step is a chain of
/// dependent operations (square root, division, atan2, sine): four independent registers in flight hide its
/// latency where two could not (eight lanes were slower and 32 no better: `docs/performance-log.md`). The AVX2
/// build takes a step's right-hand sides in two halves of eight one after the other (`Parts`), so that a
/// value is two of the sixteen registers, and the out-of-order core overlaps the halves.
pub const LANES: usize = 16;

/// Every lane's bit set (lane i at bit i), as the lanes' masks give their bits.
pub(crate) const ALL_LANE_BITS: u32 = u32::MAX >> (32 - LANES);

/// One value per lane, as plain arrays (the batch path's state, the models' lane interface).
pub type L = [f64; LANES];

/// A real number type: `f64`, or [`Lanes`] of them. `min` and `max` give the other operand when `self` is
/// NaN (so a NaN clamps to the bound, as x86's `minpd`/`maxpd` do); everything else is IEEE as `f64`.
pub trait Real:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// The result of a comparison.
    type Mask: Copy + BitAnd<Output = Self::Mask> + BitOr<Output = Self::Mask> + Not<Output = Self::Mask>;
    /// The proof that this CPU has the type's instructions, which every constructor takes (pulp's habit):
    /// `()` for `f64` and the portable [`Lanes`]; for a wide type a zero-sized type that only its detection,
    /// [`Wide::available`], makes. So no safe call issues an instruction the CPU lacks.
    type Token: Copy;
    /// `x` in every lane.
    fn splat(token: Self::Token, x: f64) -> Self;
    /// The constants `k` as values of the type: by default each splat; the AVX2 types load each register's
    /// copy from its own place in `k`, so that each load is one operation's memory operand.
    #[inline(always)]
    fn constants<const N: usize>(token: Self::Token, k: &'static Spread<N>) -> [Self; N] {
        let mut out = [Self::splat(token, 0.0); N];
        for i in 0..N {
            out[i] = Self::splat(token, k.0[i][0]);
        }
        out
    }
    /// The token this value was made with (every value was made from one, so it proves the CPU has them).
    fn token(self) -> Self::Token;
    /// self * a + b with one rounding.
    fn mul_add(self, a: Self, b: Self) -> Self;
    /// The square root.
    fn sqrt(self) -> Self;
    /// The absolute value.
    fn abs(self) -> Self;
    /// The largest whole number not above.
    fn floor(self) -> Self;
    /// The nearest whole number, ties to even.
    fn round_ties_even(self) -> Self;
    /// self < o.
    fn lt(self, o: Self) -> Self::Mask;
    /// self <= o.
    fn le(self, o: Self) -> Self::Mask;
    /// self == o.
    fn eq(self, o: Self) -> Self::Mask;
    /// The magnitude of `self` with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
    /// `self` with its sign bit flipped where `by`'s sign bit is set (-0 included): -self there, exactly (a
    /// bitwise and and an exclusive or, where a product by -1 or 1 would be three cycles).
    fn flip_sign(self, by: Self) -> Self;
    /// `a` where `m` holds, `b` elsewhere.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// +0 where `m` holds, `self` elsewhere: `select(m, 0, self)`, which the vector types do as a bitwise
    /// and-not (any of the core's vector pipes) instead of a blend (only the two that multiply).
    #[inline(always)]
    fn zero_where(self, m: Self::Mask) -> Self {
        Self::select(m, Splat::like(self).of(0.0), self)
    }
    /// `f` of each lane (for what has no lane form: the rare cases).
    fn map_each(self, f: impl Fn(f64) -> f64) -> Self;
    /// Whether `m` holds in every lane (a branch for all the lanes at once).
    fn all(m: Self::Mask) -> bool;
    /// atan2's quotient for its octant (`trig`): |y| / |x| where `low`, -|x| / |y| where `high` (and not
    /// `low`), (|y| - |x|) / (|y| + |x|) elsewhere. By default one division of selected operands, which wait
    /// for the octant's tests; `f64` divides all three at once and selects the quotient, so that the single
    /// flight's chain does not wait for the tests (the same quotients, so the same bits; in the lanes the three
    /// divisions a register were 5% slower: the divider is shared, `docs/performance-log.md`, eighth round).
    #[inline(always)]
    fn octant_quotient(low: Self::Mask, high: Self::Mask, ax: Self, ay: Self) -> Self {
        Self::select(low, ay, Self::select(high, -ax, ay - ax)) / Self::select(low, ax, Self::select(high, ay, ay + ax))
    }
    /// (sin x, cos x) from x's quadrant `j` (a whole number, |j| < 2^51: x = j pi/2 + r) and sin r, cos r:
    /// odd quadrants swap them, quadrants 2 and 3 (mod 4) negate the sine, 1 and 2 the cosine.
    #[inline(always)]
    fn to_quadrant(j: Self, sin_r: Self, cos_r: Self) -> (Self, Self) {
        to_quadrant_by_selects(j, sin_r, cos_r)
    }
    /// A row's number for [`Real::gather6`]: a whole number of `Self` in each lane for the lane types, a
    /// `usize` for one `f64` (one conversion instead of a floor, two clamps and a conversion; and the single
    /// flight's guess of its row, `kernel::RowGuess`, is a `usize` its loads need not wait for).
    type Row: Copy;
    /// The row `pos` falls in among `rows` rows: floor(pos), clamped to them (a NaN to the first) for `f64`;
    /// the lane types leave the clamp to their gathers, which clamp every row they read (the fraction along
    /// the row comes from alpha itself, `kernel::UniformTables`, and where a row is clamped to an end's,
    /// which has no rise, the fraction changes nothing).
    fn segment(pos: Self, rows: usize) -> Self::Row;
    /// A row's number as a value of the type (exact: rows are far fewer than 2^53).
    fn row_number(k: Self::Row) -> Self;
    /// Columns `from` to `from + 5` of `rows[k]` for each lane's row `k` (clamped to the rows, a NaN to the
    /// first; zeros when there are none): `from` is 0 or 6, the first or the second table of a pair. Panics
    /// unless `from` is one of them and `from + 6 <= N`.
    fn gather6<const N: usize>(k: Self::Row, rows: &[[f64; N]], from: usize) -> [Self; 6];
    /// All twelve columns of `rows[k]` for each lane's whole number `k`, clamped as [`Real::gather6`] (the
    /// two speed tables' segments side by side).
    #[inline(always)]
    fn gather12<const N: usize>(k: Self::Row, rows: &[[f64; N]]) -> [Self; 12] {
        let (a, b) = (Self::gather6(k, rows, 0), Self::gather6(k, rows, 6));
        std::array::from_fn(|j| if j < 6 { a[j] } else { b[j - 6] })
    }
    /// CL, CD and CM at `t` in the segments `rows[k]` of one table (each row: a value and its rise for each,
    /// `at_segment`), `k` clamped as [`Real::gather6`]. A method so that a lane type can interpolate each
    /// register's lanes as soon as they are loaded (`avx`: not all sixteen lanes' rows are live at once, which
    /// spilled them); the same operations, so the same bits.
    #[inline(always)]
    fn interpolate6<const N: usize>(k: Self::Row, t: Self, rows: &[[f64; N]]) -> [Self; 3] {
        at_segment(t, Self::gather6(k, rows, 0))
    }
    /// CL, CD and CM at `t` in the segments `rows[k]` of two speed tables side by side, and at `s` between
    /// the tables (`at_segments`); as [`Real::interpolate6`].
    #[inline(always)]
    fn interpolate12<const N: usize>(k: Self::Row, t: Self, s: Self, rows: &[[f64; N]]) -> [Self; 3] {
        at_segments(t, s, Self::gather12(k, rows))
    }
    /// self > o.
    #[inline(always)]
    fn gt(self, o: Self) -> Self::Mask {
        o.lt(self)
    }
    /// The smaller; `o` when `self` is NaN.
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Self::select(self.lt(o), self, o)
    }
    /// The larger; `o` when `self` is NaN.
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Self::select(o.lt(self), self, o)
    }
}

/// Constants of the lane type of a value at hand, made with the token it carries ([`Real::token`]): what
/// generic code writes `c.of(pi)` for.
#[derive(Clone, Copy)]
pub struct Splat<T: Real>(T::Token);

impl<T: Real> Splat<T> {
    /// The constants of `v`'s type.
    #[inline(always)]
    pub fn like(v: T) -> Splat<T> {
        Splat(v.token())
    }
    /// `x` in every lane.
    #[inline(always)]
    pub fn of(self, x: f64) -> T {
        T::splat(self.0, x)
    }
}

/// Constants each stored sixteen times, for [`Real::constants`].
pub struct Spread<const N: usize>(pub [[f64; LANES]; N]);

impl<const N: usize> Spread<N> {
    /// Each of `k` sixteen times.
    pub const fn of(k: [f64; N]) -> Spread<N> {
        let mut out = [[0.0; LANES]; N];
        let mut i = 0;
        while i < N {
            out[i] = [k[i]; LANES];
            i += 1;
        }
        Spread(out)
    }
}

/// What a table segment's arithmetic needs: a fused multiply-add and a difference. Every [`Real`], and
/// `avx`'s single registers of four lanes, so that the interpolation is one piece of code for all of them.
pub(crate) trait Fused: Copy + Sub<Output = Self> {
    /// self * a + b with one rounding.
    fn fma(self, a: Self, b: Self) -> Self;
}

impl<T: Real> Fused for T {
    #[inline(always)]
    fn fma(self, a: T, b: T) -> T {
        self.mul_add(a, b)
    }
}

/// CL, CD and CM at `t` (0 to 1) along a segment's row `[cl, cl rise, cd, cd rise, cm, cm rise]`.
#[inline(always)]
pub(crate) fn at_segment<T: Fused>(t: T, r: [T; 6]) -> [T; 3] {
    [t.fma(r[1], r[0]), t.fma(r[3], r[2]), t.fma(r[5], r[4])]
}

/// CL, CD and CM at `t` along two speed tables' rows side by side (twelve numbers, [`at_segment`]'s six of
/// each), and at `s` (0 to 1) from the first table's values to the second's: lo + s (hi - lo).
#[inline(always)]
pub(crate) fn at_segments<T: Fused>(t: T, s: T, r: [T; 12]) -> [T; 3] {
    let lo = at_segment(t, [r[0], r[1], r[2], r[3], r[4], r[5]]);
    let hi = at_segment(t, [r[6], r[7], r[8], r[9], r[10], r[11]]);
    [s.fma(hi[0] - lo[0], lo[0]), s.fma(hi[1] - lo[1], lo[1]), s.fma(hi[2] - lo[2], lo[2])]
}

/// [`Real::segment`] for the lane types, whose rows are whole numbers in floating point: the floor (their gathers
/// clamp it to the rows).
#[inline(always)]
pub(crate) fn float_segment<T: Real>(pos: T) -> T {
    pos.floor()
}

/// Six numbers of a row from column `from`, which is 0 or 6 (the first or the second table of a pair): a
/// constant index each after inlining, so no bounds check is left in the gather's inner loop (a check there
/// kept the gather from being inlined: measured 1.6 times slower).
#[inline(always)]
fn six_of<const N: usize>(r: &[f64; N], from: usize) -> [f64; 6] {
    match from {
        0 => six_at::<0, N>(r),
        _ => six_at::<6, N>(r),
    }
}

/// Columns `FROM` to `FROM + 5` of a row.
#[inline(always)]
fn six_at<const FROM: usize, const N: usize>(r: &[f64; N]) -> [f64; 6] {
    [r[FROM], r[FROM + 1], r[FROM + 2], r[FROM + 3], r[FROM + 4], r[FROM + 5]]
}

/// The batch path's number type: [`LANES`] flights as one [`Real`], loaded from and stored to plain arrays
/// (the state and the models' lane interface). [`Lanes`] everywhere; `avx::Avx` on CPUs with AVX2 and FMA,
/// `avx512::Avx512` on CPUs with AVX-512 F and DQ.
///
/// Every constructor ([`Real::splat`], [`Wide::load`], [`Wide::from_bools`]) takes the type's
/// [`Real::Token`], which only [`Wide::available`] makes, on a CPU that has the instructions (as pulp's
/// `V3::try_new`); every other operation takes values, made with a token. So no safe call reaches an
/// instruction this CPU lacks: code generic over `Wide` asks `available` for the token first (the batch
/// entry does, and falls back to the portable lanes without one).
///
/// # Safety
/// An implementation's operations may use instructions that not every CPU has: `available` must make a
/// token only on a CPU that has every one of them, and nothing else may make one.
pub unsafe trait Wide: Real<Mask: WideMask, Row = Self> {
    /// The token, when this CPU has every instruction the type's operations use (checked at run time; an
    /// atomic load once the standard library has looked); `None` otherwise.
    fn available() -> Option<Self::Token>;
    /// The lanes of `a`.
    fn load(token: Self::Token, a: &L) -> Self;
    /// The lanes as an array.
    fn store(self) -> L;
    /// The mask that holds where `b` is true.
    fn from_bools(token: Self::Token, b: &[bool; LANES]) -> Self::Mask;
}

/// How the batch's right-hand side takes a [`Wide`] type's lanes: all at once ([`Whole`]) or in equal parts
/// one after the other (AVX2: two parts of eight, whose values are two registers each instead of four, so
/// that fewer spill; `docs/performance-log.md`). Each part's lanes are `N` consecutive lanes of an [`L`].
pub(crate) trait Parts: Copy {
    /// The number type of one part.
    type P: Real;
    /// How many parts (of `LANES / N` lanes each).
    const N: usize;
    /// The token the part's values are made with.
    fn token(self) -> <Self::P as Real>::Token;
    /// Part `p`'s lanes of `a`.
    fn load(self, a: &L, p: usize) -> Self::P;
    /// Writes `x` into part `p`'s lanes of `a`.
    fn store(self, x: Self::P, a: &mut L, p: usize);
    /// Where `m` holds, lane i of the whole at bit i (lanes outside part `p` clear).
    fn bits(self, m: <Self::P as Real>::Mask, p: usize) -> u32;
    /// Whether `m` holds in any lane.
    fn any(self, m: <Self::P as Real>::Mask) -> bool;
    /// The mask of part `p`'s lanes of `b`.
    fn mask_of(self, b: &[bool; LANES], p: usize) -> <Self::P as Real>::Mask;
}

/// A [`Wide`] type's lanes taken all at once: one part.
#[derive(Clone, Copy)]
pub(crate) struct Whole<V: Wide>(pub(crate) V::Token);

impl<V: Wide> Parts for Whole<V> {
    type P = V;
    const N: usize = 1;
    #[inline(always)]
    fn token(self) -> V::Token {
        self.0
    }
    #[inline(always)]
    fn load(self, a: &L, _: usize) -> V {
        V::load(self.0, a)
    }
    #[inline(always)]
    fn store(self, x: V, a: &mut L, _: usize) {
        *a = x.store();
    }
    #[inline(always)]
    fn bits(self, m: V::Mask, _: usize) -> u32 {
        m.bits()
    }
    #[inline(always)]
    fn any(self, m: V::Mask) -> bool {
        m.any()
    }
    #[inline(always)]
    fn mask_of(self, b: &[bool; LANES], _: usize) -> V::Mask {
        V::from_bools(self.0, b)
    }
}

/// The parts a [`Wide`] type's right-hand side runs in (crate-private: the part types are).
pub(crate) trait Split: Wide {
    /// The parts.
    type Parts: Parts;
    /// The parts, from the type's token.
    fn parts(token: Self::Token) -> Self::Parts;
}

impl Split for Lanes {
    type Parts = Whole<Lanes>;
    #[inline(always)]
    fn parts((): ()) -> Whole<Lanes> {
        Whole(())
    }
}

/// Code generic over the lane type, to run with each [`Wide`] type this CPU has ([`for_each_wide`]).
pub trait EachWide {
    /// Runs with the lane type `V` and its token (this CPU has its instructions); `name` says which
    /// ("portable", "AVX2", "AVX-512").
    fn run<V: Wide>(&mut self, token: V::Token, name: &'static str);
}

/// Runs `f` with each lane type this CPU has: the portable [`Lanes`] always, the AVX2 and AVX-512 types
/// where the CPU has their instructions. The wide types are not public: this is the only way to reach them
/// from outside the crate, so no safe code outside it can make one on a CPU that lacks what it uses.
pub fn for_each_wide(f: &mut impl EachWide) {
    f.run::<Lanes>((), "portable");
    #[cfg(target_arch = "x86_64")]
    {
        if let Some(token) = avx::Avx::available() {
            f.run::<avx::Avx>(token, "AVX2");
        }
        if let Some(token) = avx512::Avx512::available() {
            f.run::<avx512::Avx512>(token, "AVX-512");
        }
    }
}

/// The comparisons of a [`Wide`] type, lane by lane.
pub trait WideMask: Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> {
    /// Whether it holds, lane by lane: lane i is bit i.
    fn bits(self) -> u32;
    /// Whether it holds in any lane.
    #[inline(always)]
    fn any(self) -> bool {
        self.bits() != 0
    }
    /// Whether it holds in every lane.
    #[inline(always)]
    fn all(self) -> bool {
        self.bits() == ALL_LANE_BITS
    }
}

/// Where every one of `xs` is finite (neither infinite nor NaN), for one flight or lane by lane: each
/// times 0 is then a zero and so is their sum, which is NaN otherwise (one fused multiply-add a value, and
/// one comparison for them all).
#[inline(always)]
pub fn all_finite<T: Real, const N: usize>(xs: &[T; N]) -> T::Mask {
    const { assert!(N > 0, "all_finite of no values") };
    let zero = Splat::like(xs[0]).of(0.0);
    let mut probe = zero;
    for &x in xs {
        probe = x.mul_add(zero, probe);
    }
    probe.eq(zero)
}

/// A whole number from 0 to 2^52 as an index, exactly: its bits after adding 2^52 (the magic-number
/// conversion). The same as `as usize` for these numbers, without the saturating checks of `as`, and a
/// vector integer subtraction in the batch path, where AVX2 has no conversion of doubles to 64-bit integers
/// (`as usize` there was a measurable part of a batch: `docs/performance-log.md`).
#[inline(always)]
pub fn whole_to_index(k: f64) -> usize {
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    (k + TWO_52).to_bits().wrapping_sub(TWO_52.to_bits()) as usize
}

impl Real for f64 {
    type Mask = bool;
    type Token = ();
    #[inline(always)]
    fn octant_quotient(low: bool, high: bool, ax: f64, ay: f64) -> f64 {
        let (q_low, q_mid, q_high) = (ay / ax, (ay - ax) / (ay + ax), -ax / ay);
        if low {
            q_low
        } else if high {
            q_high
        } else {
            q_mid
        }
    }
    #[inline(always)]
    fn all(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn splat((): (), x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn token(self) {}
    #[inline(always)]
    fn mul_add(self, a: f64, b: f64) -> f64 {
        f64::mul_add(self, a, b)
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn floor(self) -> f64 {
        f64::floor(self)
    }
    #[inline(always)]
    fn round_ties_even(self) -> f64 {
        f64::round_ties_even(self)
    }
    #[inline(always)]
    fn lt(self, o: f64) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: f64) -> bool {
        self <= o
    }
    #[inline(always)]
    fn eq(self, o: f64) -> bool {
        self == o
    }
    #[inline(always)]
    fn copysign(self, sign: f64) -> f64 {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn flip_sign(self, by: f64) -> f64 {
        f64::from_bits(self.to_bits() ^ (by.to_bits() & (1 << 63)))
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m { a } else { b }
    }
    #[inline(always)]
    fn map_each(self, f: impl Fn(f64) -> f64) -> f64 {
        f(self)
    }
    type Row = usize;
    #[inline(always)]
    fn row_number(k: usize) -> f64 {
        // Through `i64`: one conversion instruction, where `usize` to `f64` is five without AVX-512.
        k as i64 as f64
    }
    #[inline(always)]
    fn segment(pos: f64, rows: usize) -> usize {
        // One saturating conversion and an integer clamp (a NaN gives 0): truncation is the floor from 0 up,
        // and below 0 both clamp to row 0: the lane types' row.
        (pos as i64).min(rows as i64 - 1).max(0) as usize
    }
    #[inline(always)]
    fn gather6<const N: usize>(k: usize, rows: &[[f64; N]], from: usize) -> [f64; 6] {
        assert!((from == 0 || from == 6) && from + 6 <= N, "columns {from} to {} of rows of {N}", from + 6);
        let Some(last) = rows.len().checked_sub(1) else { return [0.0; 6] };
        // SAFETY: the index is at most `last` (the min).
        six_of(unsafe { rows.get_unchecked(k.min(last)) }, from)
    }
}

/// [`LANES`] values, one per flight of a batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lanes(pub L);

/// A comparison of [`Lanes`]: all ones where it holds, lane by lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mask(pub [u64; LANES]);

/// `[$e; LANES]` with `$i` bound to each lane's index, written out lane by lane. Not a loop: the batch
/// flight inlines a few thousand of these operations into one function, and LLVM's loop passes (rotation,
/// full unrolling) over that many small loops took minutes of each test build (the portable build of
/// `batch::fly_many` alone took 147 s at opt-level 2; straight-line code is what they became anyway).
macro_rules! unrolled {
    ($i:ident => $e:expr) => {
        [
            { let $i = 0usize; $e }, { let $i = 1usize; $e }, { let $i = 2usize; $e }, { let $i = 3usize; $e },
            { let $i = 4usize; $e }, { let $i = 5usize; $e }, { let $i = 6usize; $e }, { let $i = 7usize; $e },
            { let $i = 8usize; $e }, { let $i = 9usize; $e }, { let $i = 10usize; $e }, { let $i = 11usize; $e },
            { let $i = 12usize; $e }, { let $i = 13usize; $e }, { let $i = 14usize; $e }, { let $i = 15usize; $e },
        ]
    };
}
const _: () = assert!(LANES == 16, "unrolled! writes out sixteen lanes");

/// `Lanes` of `$e` for each lane `$i`.
macro_rules! each {
    ($i:ident => $e:expr) => {
        Lanes(unrolled!($i => $e))
    };
}

/// The `Mask` that holds where `$e` does.
macro_rules! each_mask {
    ($i:ident => $e:expr) => {
        Mask(unrolled!($i => if $e { !0u64 } else { 0 }))
    };
}

/// The `Mask` of `$e` (bits) for each lane.
macro_rules! each_bits {
    ($i:ident => $e:expr) => {
        Mask(unrolled!($i => $e))
    };
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $method(self, o: Lanes) -> Lanes {
                each!(i => self.0[i] $op o.0[i])
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for Lanes {
    type Output = Lanes;
    #[inline(always)]
    fn neg(self) -> Lanes {
        each!(i => -self.0[i])
    }
}

impl BitAnd for Mask {
    type Output = Mask;
    #[inline(always)]
    fn bitand(self, o: Mask) -> Mask {
        each_bits!(i => self.0[i] & o.0[i])
    }
}

impl BitOr for Mask {
    type Output = Mask;
    #[inline(always)]
    fn bitor(self, o: Mask) -> Mask {
        each_bits!(i => self.0[i] | o.0[i])
    }
}

impl Not for Mask {
    type Output = Mask;
    #[inline(always)]
    fn not(self) -> Mask {
        each_bits!(i => !self.0[i])
    }
}

impl Index<usize> for Lanes {
    type Output = f64;
    #[inline(always)]
    fn index(&self, i: usize) -> &f64 {
        &self.0[i]
    }
}

impl IndexMut<usize> for Lanes {
    #[inline(always)]
    fn index_mut(&mut self, i: usize) -> &mut f64 {
        &mut self.0[i]
    }
}

impl Lanes {
    /// `x` in every lane (the portable lanes need no token: every CPU has them).
    #[inline(always)]
    pub fn splat(x: f64) -> Lanes {
        Lanes([x; LANES])
    }
}

impl Mask {
    /// Holds where `b` is true (the portable lanes need no token).
    #[inline(always)]
    pub fn from_bools(b: &[bool; LANES]) -> Mask {
        each_bits!(i => if b[i] { !0 } else { 0 })
    }
}

impl Real for Lanes {
    type Mask = Mask;
    type Token = ();
    #[inline(always)]
    fn all(m: Mask) -> bool {
        m.all()
    }
    #[inline(always)]
    fn splat((): (), x: f64) -> Lanes {
        Lanes([x; LANES])
    }
    #[inline(always)]
    fn token(self) {}
    #[inline(always)]
    fn mul_add(self, a: Lanes, b: Lanes) -> Lanes {
        each!(i => self.0[i].mul_add(a.0[i], b.0[i]))
    }
    #[inline(always)]
    fn sqrt(self) -> Lanes {
        each!(i => self.0[i].sqrt())
    }
    #[inline(always)]
    fn abs(self) -> Lanes {
        each!(i => self.0[i].abs())
    }
    #[inline(always)]
    fn floor(self) -> Lanes {
        each!(i => self.0[i].floor())
    }
    #[inline(always)]
    fn round_ties_even(self) -> Lanes {
        each!(i => self.0[i].round_ties_even())
    }
    #[inline(always)]
    fn lt(self, o: Lanes) -> Mask {
        each_mask!(i => self.0[i] < o.0[i])
    }
    #[inline(always)]
    fn le(self, o: Lanes) -> Mask {
        each_mask!(i => self.0[i] <= o.0[i])
    }
    #[inline(always)]
    fn eq(self, o: Lanes) -> Mask {
        each_mask!(i => self.0[i] == o.0[i])
    }
    #[inline(always)]
    fn copysign(self, sign: Lanes) -> Lanes {
        each!(i => self.0[i].copysign(sign.0[i]))
    }
    #[inline(always)]
    fn flip_sign(self, by: Lanes) -> Lanes {
        each!(i => f64::from_bits(self.0[i].to_bits() ^ (by.0[i].to_bits() & (1 << 63))))
    }
    #[inline(always)]
    fn map_each(self, f: impl Fn(f64) -> f64) -> Lanes {
        each!(i => f(self.0[i]))
    }
    #[inline(always)]
    fn zero_where(self, m: Mask) -> Lanes {
        each!(i => f64::from_bits(self.0[i].to_bits() & !m.0[i]))
    }
    #[inline(always)]
    fn select(m: Mask, a: Lanes, b: Lanes) -> Lanes {
        each!(i => f64::from_bits((a.0[i].to_bits() & m.0[i]) | (b.0[i].to_bits() & !m.0[i])))
    }
    type Row = Lanes;
    #[inline(always)]
    fn row_number(k: Lanes) -> Lanes {
        k
    }
    #[inline(always)]
    fn segment(pos: Lanes, _rows: usize) -> Lanes {
        float_segment(pos)
    }
    #[inline(always)]
    fn gather6<const N: usize>(k: Lanes, rows: &[[f64; N]], from: usize) -> [Lanes; 6] {
        assert!((from == 0 || from == 6) && from + 6 <= N, "columns {from} to {} of rows of {N}", from + 6);
        let Some(last) = rows.len().checked_sub(1) else { return [Lanes([0.0; LANES]); 6] };
        let k = k.max(Lanes::splat(0.0)).min(Lanes::splat(last as f64));
        // Written in place (`from_fn`), not into zeroed arrays: a loop this long is not unrolled, and the
        // zeroing stayed (measured: a memset of the six a call).
        let six: [[f64; 6]; LANES] = std::array::from_fn(|i| {
            // SAFETY: the index is at most `last` (`min`).
            six_of(unsafe { rows.get_unchecked(whole_to_index(k.0[i]).min(last)) }, from)
        });
        std::array::from_fn(|j| Lanes(std::array::from_fn(|i| six[i][j])))
    }
}

// SAFETY: plain arrays and the operations of `f64`: every CPU has them.
unsafe impl Wide for Lanes {
    #[inline(always)]
    fn available() -> Option<()> {
        Some(())
    }
    #[inline(always)]
    fn load((): (), a: &L) -> Lanes {
        Lanes(*a)
    }
    #[inline(always)]
    fn store(self) -> L {
        self.0
    }
    #[inline(always)]
    fn from_bools((): (), b: &[bool; LANES]) -> Mask {
        Mask::from_bools(b)
    }
}

impl WideMask for Mask {
    #[inline(always)]
    fn bits(self) -> u32 {
        unrolled!(i => u32::from(self.0[i] != 0) << i).into_iter().fold(0, |b, x| b | x)
    }
}
