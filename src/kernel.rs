//! The flight's inner table kernel: a model's tables ([`crate::aero::Tables`]) on one uniform alpha grid,
//! looked up inline and without a branch, for one flight (`f64`) or every lane of a batch, by the same code;
//! and the single flight's guess of its next row. Built from what [`AeroModel::scaled_tables`] offers, so it
//! never names a model type.

use crate::aero::{AeroModel, Coefficients, Row, Tables};
use crate::lanes::{Real, Splat};
use std::cell::Cell;

/// The tables of a table model whose speed tables share one uniform alpha grid (the bundled ones do), with
/// the factors on CL and CD of a scaled model: looked up inline and without a branch, for one flight (`f64`)
/// or every lane of a batch (`Lanes`), by the same code. Other tables go through [`AeroModel::coefficients`]
/// and [`AeroModel::coefficients_lanes`].
#[derive(Debug, Clone, Copy)]
pub struct UniformTables<'a> {
    /// The first table's segments (`SpeedTable::segments`), and with two tables both side by side (`Tables::pairs`):
    /// rows padded to whole cache lines (`aero::Row`), six or twelve numbers of each read.
    t0: &'a [[f64; 8]],
    pairs: Option<&'a [[f64; 16]]>,
    symmetric: bool,
    a0: f64,
    inv_step: f64,
    /// The position of alpha = 0 among the rows: 1 - alpha 0 / step.
    pos0: f64,
    a_last: f64,
    /// The slowest table's speed, and 1 / the difference of the two speeds (0 with one table).
    v0: f64,
    inv_dv: f64,
    lift: f64,
    drag: f64,
    /// Whether both factors are 1.
    unit_factors: bool,
    /// Whether a symmetric table starts at alpha 0 or below, so that |alpha| is never below it.
    from_zero: bool,
}

impl<'a> UniformTables<'a> {
    /// The model's tables when they can be looked up this way: one table, or two on one uniform grid
    /// (linear in speed between them, clamped outside).
    pub fn new(model: &'a dyn AeroModel) -> Option<UniformTables<'a>> {
        let (t, lift, drag) = model.scaled_tables()?;
        UniformTables::of(t, lift, drag)
    }

    /// `tables` with CL times `lift` and CD times `drag`, when they can be looked up this way.
    pub fn of(t: &'a Tables, lift: f64, drag: f64) -> Option<UniformTables<'a>> {
        let first = t.tables().first()?;
        let inv_step = first.inv_uniform_step?;
        let n = first.alpha_rad.len();
        // The same grid, and a row for every angle: `lookup` relies on it.
        let same_grid = t.tables().iter().all(|s| s.alpha_rad == first.alpha_rad && s.coefficients.len() == n)
            && (t.tables().len() == 1 || t.pairs.len() == n + 1);
        if !same_grid || t.tables().len() > 2 || n < 2 {
            return None;
        }
        let t1 = t.tables().get(1);
        let inv_dv = t1.map_or(0.0, |t1| 1.0 / (t1.airspeed_mps - first.airspeed_mps));
        Some(UniformTables {
            t0: Row::arrays(&first.segments),
            pairs: t1.map(|_| Row::arrays(&t.pairs)),
            v0: first.airspeed_mps,
            inv_dv,
            symmetric: t.symmetric,
            a0: first.alpha_rad[0],
            inv_step,
            pos0: 1.0 - first.alpha_rad[0] * inv_step,
            a_last: first.alpha_rad[n - 1],
            lift,
            drag,
            unit_factors: lift == 1.0 && drag == 1.0,
            from_zero: t.symmetric && first.alpha_rad[0] <= 0.0,
        })
    }

    /// CL, CD, CM and whether alpha was clamped, for one flight or every lane of a batch (the same code): as
    /// [`crate::aero::Tables::lookup`], to rounding. No branch per lane (one on the number of tables); each lane
    /// loads one contiguous row a table.
    #[inline(always)]
    pub fn lookup<T: Real>(&self, alpha_rad: T, airspeed_mps: T) -> (Coefficients<T>, T::Mask) {
        self.lookup_by(alpha_rad, airspeed_mps, &Fresh)
    }

    /// [`UniformTables::lookup`] for one flight, the row guessed from its last lookup (`guess`): the same bits
    /// as `lookup`, whatever the guess.
    #[inline(always)]
    pub fn lookup_guessed(&self, alpha_rad: f64, airspeed_mps: f64, guess: &RowGuess) -> (Coefficients<f64>, bool) {
        self.lookup_by(alpha_rad, airspeed_mps, guess)
    }

    /// The row a lookup at `alpha_rad` reads (the guess it leaves): the angle's position among the rows,
    /// clamped to them. For a NaN, the first row.
    pub fn row_of(&self, alpha_rad: f64) -> usize {
        let a = if self.symmetric { alpha_rad.abs() } else { alpha_rad };
        let last = self.pairs.map_or(self.t0.len(), <[_]>::len) - 1;
        let pos = a.mul_add(self.inv_step, self.pos0);
        if pos.is_nan() { 0 } else { (pos.floor().max(0.0) as usize).min(last) }
    }

    /// The lookup, with `segment` for the row and the fraction along it.
    #[inline(always)]
    fn lookup_by<T: Real>(
        &self,
        alpha_rad: T,
        airspeed_mps: T,
        segment: &impl Segment<T>,
    ) -> (Coefficients<T>, T::Mask) {
        let c = Splat::like(alpha_rad);
        let a = if self.symmetric { alpha_rad.abs() } else { alpha_rad };
        // Below the table only where it can be: not for |alpha| when the table starts at 0 or below.
        let clamped =
            if self.from_zero { a.gt(c.of(self.a_last)) } else { a.lt(c.of(self.a0)) | a.gt(c.of(self.a_last)) };
        // The position among the rows, whose first is for below the table (`SpeedTable::segments`): 1 + (alpha -
        // alpha 0) / step, one fused multiply-add. Its row and the fraction along it: outside the table the
        // row is an end's, with no rise, so the fraction needs no clamp.
        let pos = a.mul_add(c.of(self.inv_step), c.of(self.pos0));
        let rows = self.pairs.map_or(self.t0.len(), <[_]>::len);
        // The fraction along the row from alpha itself, one fused multiply-add, not pos less the row: the
        // row's number is known before alpha (the single flight's guess), so the step's chain of dependent
        // operations does not wait for pos (docs/performance-log.md, fifth round).
        let (kf, k) = segment.segment(pos, rows);
        let t = a.mul_add(c.of(self.inv_step), c.of(self.pos0) - k);
        let [cl, cd, cm] = match self.pairs {
            // One table: a row of six a lane.
            None => T::interpolate6(kf, t, self.t0),
            // Two: linear in speed between them, clamped outside.
            Some(pairs) => {
                let s = ((airspeed_mps - c.of(self.v0)) * c.of(self.inv_dv)).max(c.of(0.0)).min(c.of(1.0));
                T::interpolate12(kf, t, s, pairs)
            }
        };
        // A symmetric table's CL and CM are odd in alpha: alpha's sign bit flipped into them, an exclusive or
        // (exactly the product by -1 for alpha < 0, and one cycle on the step's chain where a product is
        // three; -0 counts as below 0, as an odd function's f(-0) = -f(0)).
        let (cl, cm) = if self.symmetric { (cl.flip_sign(alpha_rad), cm.flip_sign(alpha_rad)) } else { (cl, cm) };
        // A model's factors on CL and CD; none to apply where both are 1 (x 1 is x: the same bits).
        let coef = if self.unit_factors {
            Coefficients { cl, cd, cm }
        } else {
            Coefficients { cl: cl * c.of(self.lift), cd: cd * c.of(self.drag), cm }
        };
        (coef, clamped)
    }
}

/// One flight's guess of the row its next table lookup falls in: the row of its last lookup (alpha moves
/// little from one stage to the next, and the rows are a degree or more apart).
///
/// The single flight's step is one chain of dependent operations, and a row's loads that wait for its number
/// (a conversion, a clamp, an address) put about 16 cycles a right-hand side on it. With the guess the loads
/// do not wait: whether the guess is right is a branch, which the CPU predicts and checks beside the chain,
/// and the row's number is known before alpha, so the fraction along the row is one fused multiply-add from
/// alpha (`lookup_by`). A wrong guess takes the cold path, `Real::segment`,
/// and guesses that row next time. A hint, never an answer: any guess gives the bits of no guess. (Measured,
/// the default flight: 11.46 -> 9.95 us, best of four alternated.) The lane types gather each lane's row as
/// before: the batch's chains are many, and a guess a lane would be a branch a lane.
#[derive(Debug, Clone, Default)]
pub struct RowGuess(pub Cell<usize>);

/// How a lookup finds its row and the fraction along it (a trait, not a closure, so that it is always
/// inlined: a closure here was a call a right-hand side).
trait Segment<T: Real> {
    /// The row `pos` falls in among `rows` rows, as [`Real::segment`] gives it, and its number as a `T`.
    fn segment(&self, pos: T, rows: usize) -> (T::Row, T);
}

/// [`Real::segment`] itself, with the row's number.
struct Fresh;

impl<T: Real> Segment<T> for Fresh {
    #[inline(always)]
    fn segment(&self, pos: T, rows: usize) -> (T::Row, T) {
        let k = T::segment(pos, rows);
        (k, T::row_number(k))
    }
}

impl Segment<f64> for RowGuess {
    #[inline(always)]
    fn segment(&self, pos: f64, rows: usize) -> (usize, f64) {
        let k = self.0.get();
        // For pos - k in [0, 1) (exact: Sterbenz, or k = 0) the truncation of pos is k, within the rows (k came
        // from `segment`, or is 0): the row `segment` gives. A NaN fails both tests. (k through `i64`: one
        // conversion instruction, where `usize` to `f64` is five without AVX-512; a k past `i64` becomes
        // negative, and pos - k then fails the test.)
        let kf = k as i64 as f64;
        if (0.0..1.0).contains(&(pos - kf)) {
            return (k, kf);
        }
        let k = anew(pos, rows);
        self.0.set(k);
        (k, <f64 as Real>::row_number(k))
    }
}

/// [`Real::segment`] of one `f64`, out of line: a call, so that the guess's test stays a branch (a select
/// would make the loads wait for it).
#[cold]
#[inline(never)]
fn anew(pos: f64, rows: usize) -> usize {
    <f64 as Real>::segment(pos, rows)
}
