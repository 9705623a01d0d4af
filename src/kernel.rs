//! The flight's inner table kernel: a model's tables ([`crate::aero::Tables`]) on one uniform alpha grid,
//! looked up inline and without a branch, for one flight (`f64`) or every lane of a batch, by the same code;
//! and the single flight's guess of its next row. Built from what [`AeroModel::scaled_tables`] offers, so it
//! never names a model type.

use crate::aero::{AeroModel, Coefficients, Tables};
use crate::lanes::Real;
use std::cell::Cell;

/// The tables of a table model whose speed tables share one uniform alpha grid (the bundled ones do), with
/// the factors on CL and CD of a scaled model: looked up inline and without a branch, for one flight (`f64`)
/// or every lane of a batch (`Lanes`), by the same code. Other tables go through [`AeroModel::coefficients`]
/// and [`AeroModel::coefficients_lanes`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct UniformTables<'a> {
    /// The segments of the only table, or of both tables side by side (`Tables::pairs`).
    t0: &'a [[f64; 6]],
    pairs: Option<&'a [[f64; 12]]>,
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
}

impl<'a> UniformTables<'a> {
    /// The model's tables when they can be looked up this way: one table, or two on one uniform grid
    /// (linear in speed between them, clamped outside).
    pub(crate) fn new(model: &'a dyn AeroModel) -> Option<UniformTables<'a>> {
        let (t, lift, drag) = model.scaled_tables()?;
        UniformTables::of(t, lift, drag)
    }

    /// `tables` with CL times `lift` and CD times `drag`, when they can be looked up this way.
    pub(crate) fn of(t: &'a Tables, lift: f64, drag: f64) -> Option<UniformTables<'a>> {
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
            t0: &first.segments,
            pairs: t1.map(|_| &t.pairs[..]),
            v0: first.airspeed_mps,
            inv_dv,
            symmetric: t.symmetric,
            a0: first.alpha_rad[0],
            inv_step,
            pos0: 1.0 - first.alpha_rad[0] * inv_step,
            a_last: first.alpha_rad[n - 1],
            lift,
            drag,
        })
    }

    /// CL, CD, CM and whether alpha was clamped, for one flight or every lane of a batch (the same code): as
    /// [`crate::aero::Tables::lookup`], to rounding. No branch per lane (one on the number of tables); each lane
    /// loads one contiguous row a table.
    #[inline(always)]
    pub(crate) fn lookup<T: Real>(&self, alpha_rad: T, airspeed_mps: T) -> (Coefficients<T>, T::Mask) {
        self.lookup_by(alpha_rad, airspeed_mps, &Fresh)
    }

    /// [`UniformTables::lookup`] for one flight, the row guessed from its last lookup (`guess`): the same bits
    /// as `lookup`, whatever the guess.
    #[inline(always)]
    pub(crate) fn lookup_guessed(
        &self,
        alpha_rad: f64,
        airspeed_mps: f64,
        guess: &RowGuess,
    ) -> (Coefficients<f64>, bool) {
        self.lookup_by(alpha_rad, airspeed_mps, guess)
    }

    /// The lookup, with `segment` for the row and the fraction along it.
    #[inline(always)]
    fn lookup_by<T: Real>(
        &self,
        alpha_rad: T,
        airspeed_mps: T,
        segment: &impl Segment<T>,
    ) -> (Coefficients<T>, T::Mask) {
        let c = T::splat;
        let (a, sign) = if self.symmetric {
            (alpha_rad.abs(), T::select(alpha_rad.lt(c(0.0)), c(-1.0), c(1.0)))
        } else {
            (alpha_rad, c(1.0))
        };
        let clamped = a.lt(c(self.a0)) | a.gt(c(self.a_last));
        // The position among the rows, whose first is for below the table (`SpeedTable::segments`): 1 + (alpha -
        // alpha 0) / step, one fused multiply-add. Its row and the fraction along it: outside the table the
        // row is an end's, with no rise, so the fraction needs no clamp.
        let pos = a.mul_add(c(self.inv_step), c(self.pos0));
        let rows = self.pairs.map_or(self.t0.len(), <[_]>::len);
        let (kf, t) = segment.segment(pos, rows);
        let [cl, cd, cm] = match self.pairs {
            // One table: a row of six a lane.
            None => T::interpolate6(kf, t, self.t0),
            // Two: linear in speed between them, clamped outside.
            Some(pairs) => {
                let s = ((airspeed_mps - c(self.v0)) * c(self.inv_dv)).max(c(0.0)).min(c(1.0));
                T::interpolate12(kf, t, s, pairs)
            }
        };
        let coef = Coefficients { cl: cl * (sign * c(self.lift)), cd: cd * c(self.drag), cm: cm * sign };
        (coef, clamped)
    }
}

/// One flight's guess of the row its next table lookup falls in: the row of its last lookup (alpha moves
/// little from one stage to the next, and the rows are a degree or more apart).
///
/// The single flight's step is one chain of dependent operations, and a row's loads that wait for its number
/// (a conversion, a clamp, an address) put about 16 cycles a right-hand side on it. With the guess the loads
/// do not wait: whether the guess is right is a branch, which the CPU predicts and checks beside the chain,
/// and the fraction along the row is one subtraction. A wrong guess takes the cold path, `Real::segment`,
/// and guesses that row next time. A hint, never an answer: any guess gives the bits of no guess. (Measured,
/// the default flight: 11.46 -> 9.95 us, best of four alternated.) The lane types gather each lane's row as
/// before: the batch's chains are many, and a guess a lane would be a branch a lane.
#[derive(Debug, Clone, Default)]
pub(crate) struct RowGuess(Cell<usize>);

/// How a lookup finds its row and the fraction along it (a trait, not a closure, so that it is always
/// inlined: a closure here was a call a right-hand side).
trait Segment<T: Real> {
    /// The row `pos` falls in among `rows` rows and `pos` less its number, as [`Real::segment`] gives them.
    fn segment(&self, pos: T, rows: usize) -> (T::Row, T);
}

/// [`Real::segment`] itself.
struct Fresh;

impl<T: Real> Segment<T> for Fresh {
    #[inline(always)]
    fn segment(&self, pos: T, rows: usize) -> (T::Row, T) {
        T::segment(pos, rows)
    }
}

impl Segment<f64> for RowGuess {
    #[inline(always)]
    fn segment(&self, pos: f64, rows: usize) -> (usize, f64) {
        let k = self.0.get();
        // For pos in [k, k + 1), pos - k is exact (Sterbenz, or k = 0), and it is what `segment` gives: the
        // truncation of pos is k, within the rows (k came from `segment`, or is 0). A NaN fails both tests.
        let t = pos - k as f64;
        if (0.0..1.0).contains(&t) {
            return (k, t);
        }
        let (k, t) = anew(pos, rows);
        self.0.set(k);
        (k, t)
    }
}

/// [`Real::segment`] of one `f64`, out of line: a call, so that the guess's test stays a branch (a select
/// would make the loads wait for it).
#[cold]
#[inline(never)]
fn anew(pos: f64, rows: usize) -> (usize, f64) {
    <f64 as Real>::segment(pos, rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::SpeedTable;

    /// A bundled model's tables, read from its TOML text here (the model reader is a layer above).
    fn bundled_tables(name: &str) -> Tables {
        let text = match name {
            "apollo-men-800" => include_str!("../models/apollo-men-800.toml"),
            "aerodyne-ladies-600" => include_str!("../models/aerodyne-ladies-600.toml"),
            _ => include_str!("../models/old-rules-men-800.toml"),
        };
        let v: toml::Value = toml::from_str(text).expect("bundled TOML");
        let aero = &v["aero"];
        let symmetric = aero.get("symmetric").and_then(toml::Value::as_bool).unwrap_or(false);
        let tables = aero["table"]
            .as_array()
            .expect("tables")
            .iter()
            .map(|t| {
                let speed = t.get("airspeed_mps").and_then(toml::Value::as_float).unwrap_or(0.0);
                let rows: Vec<Vec<f64>> = t["points"]
                    .as_array()
                    .expect("points")
                    .iter()
                    .map(|r| r.as_array().expect("row").iter().map(|x| x.as_float().expect("number")).collect())
                    .collect();
                let alpha = rows.iter().map(|r| r[0].to_radians()).collect();
                let c = rows.iter().map(|r| Coefficients { cl: r[1], cd: r[2], cm: r[3] }).collect();
                SpeedTable::new(speed, alpha, c)
            })
            .collect();
        Tables::new(symmetric, tables)
    }

    /// The inline lookup gives the model's own coefficients to rounding at every angle, inside the table,
    /// on its grid points, at and beyond both ends (where alpha is clamped), for negative angles of the
    /// symmetric tables, and between and beyond two speed tables; and it says where alpha was clamped.
    #[test]
    fn the_inline_lookup_gives_the_models_coefficients() {
        for name in ["apollo-men-800", "aerodyne-ladies-600", "old-rules-men-800"] {
            let table = bundled_tables(name);
            let inline = UniformTables::of(&table, 1.0, 1.0).expect("a uniform table");
            let grid = &table.tables()[0].alpha_rad;
            let (first, last) = (grid[0], grid[grid.len() - 1]);
            let mut alphas: Vec<f64> = (0..=4000).map(|i| -3.2 + 6.4 * f64::from(i) / 4000.0).collect();
            alphas.extend(grid.iter().flat_map(|&a| [a, -a, a.next_up(), a.next_down()]));
            for &a in &alphas {
                for v in [5.0, 20.0, 24.0, 30.0, 45.0] {
                    let (w, want_clamped) = table.lookup(a, v);
                    let (got, clamped) = inline.lookup(a, v);
                    for (g, w, what) in [(got.cl, w.cl, "cl"), (got.cd, w.cd, "cd"), (got.cm, w.cm, "cm")] {
                        assert!((g - w).abs() <= 1e-14, "{name}: {what} at alpha {a}, {v} m/s: {g} vs {w}");
                    }
                    assert_eq!(clamped, want_clamped, "{name}: clamped at alpha {a}");
                    let a_abs = if table.symmetric { a.abs() } else { a };
                    if a_abs >= last || a_abs <= first {
                        // Clamped to an end: that end's values exactly.
                        assert_eq!((got.cl, got.cd, got.cm), (w.cl, w.cd, w.cm));
                    }
                }
            }
        }
    }

    /// The guessed row changes no bit, whatever the guess: every row, the rows beyond the table, and the
    /// guess the lookups leave; at angles in every row, at and beside the grid points, beyond both ends, and
    /// a NaN. And a lookup leaves its own row as the guess.
    #[test]
    fn a_guessed_row_gives_the_bits_of_no_guess() {
        for name in ["apollo-men-800", "aerodyne-ladies-600", "old-rules-men-800"] {
            let table = bundled_tables(name);
            let inline = UniformTables::of(&table, 1.0, 1.0).expect("a uniform table");
            let grid = &table.tables()[0].alpha_rad;
            let mut alphas: Vec<f64> = (0..=800).map(|i| -3.2 + 6.4 * f64::from(i) / 800.0).collect();
            alphas.extend(grid.iter().flat_map(|&a| [a, -a, a.next_up(), a.next_down()]));
            alphas.push(f64::NAN);
            let bits = |c: Coefficients<f64>| [c.cl.to_bits(), c.cd.to_bits(), c.cm.to_bits()];
            let carried = RowGuess::default();
            for guess in (0..grid.len() + 4).map(Some).chain([None]) {
                for &a in &alphas {
                    let guess = guess.map_or_else(|| carried.clone(), |k| RowGuess(Cell::new(k)));
                    for v in [20.0, 24.0, 30.0] {
                        let (want, want_clamped) = inline.lookup(a, v);
                        let (got, clamped) = inline.lookup_guessed(a, v, &guess);
                        assert_eq!(bits(got), bits(want), "{name}: alpha {a}, {v} m/s, guess {:?}", guess.0);
                        assert_eq!(clamped, want_clamped);
                        if !a.is_nan() {
                            let a_t = if inline.symmetric { a.abs() } else { a };
                            let pos = a_t.mul_add(inline.inv_step, inline.pos0);
                            let last = inline.pairs.map_or(inline.t0.len(), <[_]>::len) - 1;
                            let row = (pos.floor().max(0.0) as usize).min(last);
                            // (A guess beyond the rows, which no lookup leaves, may stand: the gathers clamp it to
                            // the last row, whose rise is 0.)
                            if guess.0.get() <= last {
                                assert_eq!(guess.0.get(), row, "{name}: the row of alpha {a}");
                            }
                        }
                    }
                    carried.0.set(guess.0.get());
                }
            }
        }
    }
}
