//! The best q(0) of every cell of a map's row, all cells searched together: each round one batch.

use super::flights::{Accept, landings_of, range_of};
use super::map::Cell;
use super::search::search;
use crate::aero::AeroModel;
use crate::flight::{End, Environment, Release};
use crate::inputs::Var;

/// The best q(0) of every cell of a grid row, and the flights used. All cells are searched together, so
/// each round is one batch: from a start (the optimum of the cell above, or for a first row the best of a
/// coarse scan from -40 to 40 deg/s), three points `h` apart; while the middle one is not
/// the best, the three move by `h` towards the better side; then the vertex of the parabola through them, and
/// `h` shrinks from 8 to 2 deg/s (the range is flat at its optimum: a vertex within 0.2 deg/s of it is within
/// 0.1 mm in range). A cell where a point cannot be flown falls back to [`search`].
pub(super) fn optimise_q_row(
    model: &dyn AeroModel,
    row: &[Release],
    above: Option<&[f64]>,
    env: &Environment,
) -> (Vec<Cell>, usize) {
    let mut s = QRow { model, row, env, flights: 0, failed: vec![false; row.len()], best: vec![None; row.len()] };
    // The start: the optimum of the cell above, or for a first row the best of a coarse scan of q(0).
    let starts: Vec<f64> = match above {
        Some(a) => a.to_vec(),
        None => s.scan(),
    };
    let mut q = starts.clone();
    for h in [8.0, 2.0] {
        s.walk(&mut q, h);
    }
    // The final q of each cell, flown; the best point seen wins if it is further.
    let finals: Vec<(usize, f64)> = (0..row.len()).filter(|&i| !s.failed[i]).map(|i| (i, q[i])).collect();
    let got = s.fly(&finals);
    for (&(i, qi), g) in finals.iter().zip(got) {
        match g {
            Some(r) if s.best[i].is_none_or(|b| r.0 >= b.0) => s.best[i] = Some((r.0, r.1, qi)),
            Some(_) => {}
            None => s.failed[i] = true,
        }
    }
    let cells = (0..row.len())
        .map(|i| match s.best[i] {
            Some((r, e, qi)) if !s.failed[i] => (Some((r, e)), qi),
            _ => {
                let start = Release { pitch_rate_dps: starts[i], ..row[i] };
                let (best, used, _) = search(model, &start, env, &[Var::PitchRate], Accept::Any, 60);
                s.flights += used + 1;
                (range_of(model, &best, env), best.pitch_rate_dps)
            }
        })
        .collect();
    (cells, s.flights)
}

/// The search of one map row's best q(0): the row, the flights so far, the cells that failed, and the best
/// point seen in each cell (range, first contact, q).
struct QRow<'a> {
    model: &'a dyn AeroModel,
    row: &'a [Release],
    env: &'a Environment,
    flights: usize,
    failed: Vec<bool>,
    best: Vec<Option<(f64, End, f64)>>,
}

impl QRow<'_> {
    /// Flies cell `i` of the row with q(0) `q`, for every `(i, q)`, as one batch.
    fn fly(&mut self, qs: &[(usize, f64)]) -> Vec<Option<(f64, End)>> {
        let releases: Vec<Release> = qs.iter().map(|&(i, q)| Release { pitch_rate_dps: q, ..self.row[i] }).collect();
        self.flights += releases.len();
        landings_of(self.model, &releases, self.env)
            .iter()
            .map(|o| o.landing().map(|l| (l.range_m, l.first_contact)))
            .collect()
    }

    /// Each cell's best q(0) of a coarse scan from -40 to 40 deg/s (its own q(0) where none flies).
    fn scan(&mut self) -> Vec<f64> {
        const SCAN: [f64; 5] = [-40.0, -20.0, 0.0, 20.0, 40.0];
        let n = self.row.len();
        let points: Vec<(usize, f64)> = (0..n).flat_map(|i| SCAN.map(|q| (i, q))).collect();
        let got = self.fly(&points);
        (0..n)
            .map(|i| {
                let scan = &got[SCAN.len() * i..SCAN.len() * (i + 1)];
                let k = (0..SCAN.len())
                    .filter(|&k| scan[k].is_some())
                    .max_by(|&a, &b| scan[a].map_or(f64::MIN, |r| r.0).total_cmp(&scan[b].map_or(f64::MIN, |r| r.0)));
                k.map_or(self.row[i].pitch_rate_dps, |k| SCAN[k])
            })
            .collect()
    }

    /// Three points `h` apart around each cell's q, moved by `h` towards the better side while the middle
    /// one is not the best, then the vertex of the parabola through them (at most 16 rounds, a batch each).
    fn walk(&mut self, q: &mut [f64], h: f64) {
        let [lo, hi] = Var::PitchRate.spec().limits;
        let mut active: Vec<usize> = (0..self.row.len()).filter(|&i| !self.failed[i]).collect();
        for _ in 0..16 {
            if active.is_empty() {
                break;
            }
            let points: Vec<(usize, f64)> =
                active.iter().flat_map(|&i| [-h, 0.0, h].map(|d| (i, (q[i] + d).clamp(lo, hi)))).collect();
            let got = self.fly(&points);
            let mut still = Vec::new();
            for (k, &i) in active.iter().enumerate() {
                let (Some(a), Some(b), Some(c)) = (got[3 * k], got[3 * k + 1], got[3 * k + 2]) else {
                    self.failed[i] = true;
                    continue;
                };
                for (p, r) in [(points[3 * k].1, a), (points[3 * k + 1].1, b), (points[3 * k + 2].1, c)] {
                    if self.best[i].is_none_or(|x| r.0 > x.0) {
                        self.best[i] = Some((r.0, r.1, p));
                    }
                }
                let (ra, rb, rc) = (a.0, b.0, c.0);
                if ra > rb && q[i] - h >= lo {
                    q[i] -= h;
                    still.push(i);
                } else if rc > rb && q[i] + h <= hi {
                    q[i] += h;
                    still.push(i);
                } else {
                    let curve = ra - 2.0 * rb + rc;
                    if curve < 0.0 {
                        q[i] = (q[i] + (h * 0.5 * (ra - rc) / curve).clamp(-h, h)).clamp(lo, hi);
                    }
                }
            }
            active = still;
        }
    }
}
