//! Range maps: the grid of two release variables, every cell flown as given (a few whole rows a batch, the
//! batches on all cores) or with its best q(0) (row by row, each row's cells searched together: `qrow`).

use super::flights::landings_of;
use super::qrow::optimise_q_row;
use crate::aero::AeroModel;
use crate::flight::{End, Environment, Release};
use crate::inputs::{self, Var};
use rayon::prelude::*;
use serde::Serialize;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Why a range map could not be made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapError {
    /// Both axes are the same variable.
    SameAxes(Var),
    /// q(0) is an axis and also to be optimised at every point.
    PitchRateTwice,
    /// The map was no longer wanted and stopped.
    Cancelled,
}

impl std::fmt::Display for MapError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MapError::SameAxes(v) => write!(f, "the two axes must be different variables, both are {v}"),
            MapError::PitchRateTwice => f.write_str("q(0) cannot be both an axis and optimised at every point"),
            MapError::Cancelled => f.write_str("the map was cancelled"),
        }
    }
}

impl std::error::Error for MapError {}
/// One axis of a range map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Axis {
    /// The variable along it.
    pub var: Var,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of grid points (at least 2).
    pub n: usize,
}

impl Axis {
    /// The i-th grid value.
    pub fn value(&self, i: usize) -> f64 {
        self.from + (self.to - self.from) * i as f64 / (self.n.max(2) - 1) as f64
    }

    /// An axis of `n` points (2 to 1001) from `from` to `to` (different, both inside the variable's hard
    /// limits: every grid value is one that could be typed).
    pub fn new(var: Var, from: f64, to: f64, n: usize) -> Result<Axis, inputs::GridError> {
        if !(2..=1001).contains(&n) {
            return Err(inputs::GridError::Points { n, allowed: [2, 1001] });
        }
        inputs::grid_end(var, from)?;
        inputs::grid_end(var, to)?;
        if from == to {
            return Err(inputs::GridError::Order { from, to });
        }
        Ok(Axis { var, from, to, n })
    }
}

/// Range over a grid of two release variables.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RangeMap {
    /// Columns.
    pub x: Axis,
    /// Rows.
    pub y: Axis,
    /// Row-major (y outer, x inner) ranges in m; `None` where the release cannot be thrown.
    pub range_m: Vec<Option<f64>>,
    /// Which end landed first at each point.
    pub first_contact: Vec<Option<End>>,
    /// q(0) at each point when it was optimised there.
    pub pitch_rate_dps: Option<Vec<f64>>,
    /// The release the other variables were taken from.
    pub base: Release,
    /// Flights flown in all.
    pub flights: usize,
}

impl RangeMap {
    /// The range at column i, row j.
    pub fn at(&self, i: usize, j: usize) -> Option<f64> {
        self.range_m[j * self.x.n + i]
    }

    /// The largest range on the grid and its (i, j).
    pub fn best(&self) -> Option<(usize, usize, f64)> {
        let mut best: Option<(usize, usize, f64)> = None;
        for j in 0..self.y.n {
            for i in 0..self.x.n {
                if let Some(r) = self.at(i, j)
                    && best.is_none_or(|b| r > b.2)
                {
                    best = Some((i, j, r));
                }
            }
        }
        best
    }
}

/// How many independent chains of rows a q-optimised map is cut into (see [`range_map`]).
pub(crate) const MAP_BLOCKS: usize = 4;

/// One grid point: the range and first contact (None: cannot be thrown), and the q(0) used.
pub(super) type Cell = (Option<(f64, End)>, f64);

/// What a range map does with q(0) at each grid point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapPitchRate {
    /// The release's own q(0) (or the axis's, when q(0) is an axis): a few rows are one batch.
    AsGiven,
    /// The best q(0) of each point, by a one-variable search (row by row, each row's cells together).
    Optimised,
}

/// Computes a range map on all cores, with q(0) as `pitch_rate` says. `progress(done, total)` is called
/// from worker threads as rows finish.
pub fn range_map(
    model: &dyn AeroModel,
    env: &Environment,
    grid: &MapGrid,
    pitch_rate: MapPitchRate,
    progress: &dyn crate::progress::Progress,
) -> Result<RangeMap, MapError> {
    let MapGrid { base, x, y } = *grid;
    if x.var == y.var {
        return Err(MapError::SameAxes(x.var));
    }
    if pitch_rate == MapPitchRate::Optimised && (x.var == Var::PitchRate || y.var == Var::PitchRate) {
        return Err(MapError::PitchRateTwice);
    }
    let (cells, flights) = match pitch_rate {
        MapPitchRate::AsGiven => map_as_given(model, env, grid, progress),
        MapPitchRate::Optimised => map_optimising_q(model, env, grid, progress),
    };
    if progress.cancelled() {
        return Err(MapError::Cancelled);
    }
    Ok(RangeMap {
        x,
        y,
        range_m: cells.iter().map(|c| c.0.map(|v| v.0)).collect(),
        first_contact: cells.iter().map(|c| c.0.map(|v| v.1)).collect(),
        pitch_rate_dps: (pitch_rate == MapPitchRate::Optimised).then(|| cells.iter().map(|c| c.1).collect()),
        base,
        flights,
    })
}

/// A map's grid: the release the other variables come from, and the axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapGrid {
    /// The release the other variables come from.
    pub base: Release,
    /// Columns.
    pub x: Axis,
    /// Rows.
    pub y: Axis,
}

impl MapGrid {
    /// The releases of row `j`.
    fn row(&self, j: usize) -> Vec<Release> {
        (0..self.x.n)
            .map(|i| {
                let mut r = self.base;
                self.x.var.set(&mut r, self.x.value(i));
                self.y.var.set(&mut r, self.y.value(j));
                r
            })
            .collect()
    }
}

/// About how many flights a batch of the q-fixed map flies: whole rows, enough of them that the lanes left
/// idle at a batch's end (its last flights finishing one by one) are few against the flights, and few enough
/// that a cancel is seen within a few rows.
const MAP_BATCH_FLIGHTS: usize = 512;

/// Every cell of the grid as given, a few whole rows a batch ([`MAP_BATCH_FLIGHTS`]), the batches on all
/// cores; and the flights.
fn map_as_given(
    model: &dyn AeroModel,
    env: &Environment,
    grid: &MapGrid,
    progress: &dyn crate::progress::Progress,
) -> (Vec<Cell>, usize) {
    let (done, flights) = (crate::progress::Tally::new(), AtomicUsize::new(0));
    let per = (MAP_BATCH_FLIGHTS / grid.x.n.max(1)).clamp(1, grid.y.n.max(1));
    let chunks: Vec<Vec<Cell>> = (0..grid.y.n)
        .step_by(per)
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|first| {
            if progress.cancelled() {
                return Vec::new();
            }
            // The rows are one batch: the lanes stay full across the rows, idle only at the batch's end.
            let rows = first..(first + per).min(grid.y.n);
            let releases: Vec<Release> = rows.clone().flat_map(|j| grid.row(j)).collect();
            flights.fetch_add(releases.len(), Ordering::Relaxed);
            let cells: Vec<Cell> = landings_of(model, &releases, env)
                .into_iter()
                .zip(&releases)
                .map(|(l, r)| (l.landing().map(|l| (l.range_m, l.first_contact)), r.pitch_rate_dps))
                .collect();
            done.add(rows.len(), grid.y.n, progress);
            cells
        })
        .collect();
    (chunks.into_iter().flatten().collect(), flights.into_inner())
}

/// Every cell with its best q(0): row by row, each row's cells searched together in batches, starting from
/// the row above. The rows are cut into [`MAP_BLOCKS`] blocks, each a chain of rows on a thread of its own
/// (no waiting between threads until the end); each block's first row starts from a coarse scan. A fixed
/// number of blocks, not one a thread, so that the map is the same on any number of threads.
fn map_optimising_q(
    model: &dyn AeroModel,
    env: &Environment,
    grid: &MapGrid,
    progress: &dyn crate::progress::Progress,
) -> (Vec<Cell>, usize) {
    let (done, flights) = (crate::progress::Tally::new(), AtomicUsize::new(0));
    let n = grid.y.n;
    let per = n.div_ceil(MAP_BLOCKS.clamp(1, n));
    let chains: Vec<Vec<Cell>> = (0..n)
        .step_by(per)
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|first| {
            let mut cells: Vec<Cell> = Vec::with_capacity(grid.x.n * per);
            let mut above: Option<Vec<f64>> = None;
            for j in first..(first + per).min(n) {
                if progress.cancelled() {
                    break;
                }
                let (row, used) = optimise_q_row(model, &grid.row(j), above.as_deref(), env);
                flights.fetch_add(used, Ordering::Relaxed);
                above = Some(row.iter().map(|c| c.1).collect());
                cells.extend(row);
                done.add(1, n, progress);
            }
            cells
        })
        .collect();
    (chains.into_iter().flatten().collect(), flights.into_inner())
}
