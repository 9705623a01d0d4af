//! `kernel`'s own tests.

use javelin::aero::{Coefficients, Tables};
use javelin::testing::kernel::*;
use std::cell::Cell;

/// A bundled model's tables.
fn bundled_tables(name: &str) -> Tables {
    javelin::catalog::bundled(name).expect("bundled").tables().expect("a table model").clone()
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
                        // (A guess beyond the rows, which no lookup leaves, may stand: the gathers clamp it to
                        // the last row, whose rise is 0.)
                        // The rows: one for below the first angle, one a segment, one for above the last.
                        let rows = grid.len() + 1;
                        if guess.0.get() < rows {
                            assert_eq!(guess.0.get(), inline.row_of(a), "{name}: the row of alpha {a}");
                        }
                    }
                }
                carried.0.set(guess.0.get());
            }
        }
    }
}
