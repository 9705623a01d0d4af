//! A model's coefficient tables as data: CL, CD and CM against alpha at one or more air speeds, and their
//! lookup (linear in alpha, linear in speed between tables, clamped outside). The TOML reader
//! (`crate::table`) builds them; the flight's inline kernel (`crate::kernel`) reads them through
//! [`super::AeroModel::tables`], so neither the trait nor the flight names a model type.

use super::Coefficients;

/// The tables of a model: in increasing air speed, all on alpha >= 0 when `symmetric`.
#[derive(Debug, Clone, PartialEq)]
pub struct Tables {
    /// True when rows give alpha >= 0 and CL, CM are odd and CD even in alpha.
    pub symmetric: bool,
    /// The tables, in increasing air speed.
    tables: Vec<SpeedTable>,
    /// With exactly two tables of one length, each segment of both side by side (the slower first): the
    /// inline lookup's one contiguous row a lane. Empty otherwise.
    pub(crate) pairs: Vec<Row<16>>,
}

/// A row of the inline lookup's tables (`crate::kernel`) on cache lines of its own: a segment's six numbers,
/// or two tables' twelve side by side, then zeros to a whole number of 64-byte lines, so that none of a lane's
/// 32-byte loads straddles two lines (rows of 48 bytes end to end put a quarter of them across a line's end,
/// on the step's chain of dependent operations: `docs/performance-log.md`, sixth round).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct Row<const N: usize>(pub(crate) [f64; N]);

impl<const N: usize> Row<N> {
    /// A row of `first` and zeros after them.
    fn of(first: &[f64]) -> Row<N> {
        let mut r = [0.0; N];
        r[..first.len()].copy_from_slice(first);
        Row(r)
    }

    /// The rows as the arrays they are.
    pub(crate) fn arrays(rows: &[Row<N>]) -> &[[f64; N]] {
        // With N a multiple of eight a row is exactly its array: no padding after it.
        const { assert!(N.is_multiple_of(8) && size_of::<Row<N>>() == size_of::<[f64; N]>(), "a row is its array") };
        // SAFETY: `Row<N>` is `repr(C)` around one `[f64; N]` and no larger (above), so `rows.len()` rows are
        // as many arrays, end to end and more aligned than an array needs.
        unsafe { std::slice::from_raw_parts(rows.as_ptr().cast::<[f64; N]>(), rows.len()) }
    }
}

impl Tables {
    /// Tables in increasing air speed (the caller checks the order and the grids).
    pub fn new(symmetric: bool, tables: Vec<SpeedTable>) -> Tables {
        Tables { symmetric, pairs: pairs_of(&tables), tables }
    }

    /// The tables, in increasing air speed.
    pub fn tables(&self) -> &[SpeedTable] {
        &self.tables
    }

    /// A copy with CL and CD multiplied by `lift` and `drag` (CM unchanged).
    pub(crate) fn scaled(&self, lift: f64, drag: f64) -> Tables {
        let tables = self
            .tables
            .iter()
            .map(|t| {
                let c = t.coefficients.iter().map(|c| Coefficients { cl: c.cl * lift, cd: c.cd * drag, cm: c.cm });
                SpeedTable::new(t.airspeed_mps, t.alpha_rad.clone(), c.collect())
            })
            .collect();
        Tables::new(self.symmetric, tables)
    }

    /// The smallest and largest alpha the data cover, in radians (mirrored for a symmetric model).
    pub(crate) fn alpha_range_rad(&self) -> (f64, f64) {
        let Some(t) = self.tables.first() else { return (0.0, 0.0) };
        let hi = *t.alpha_rad.last().unwrap_or(&0.0);
        if self.symmetric { (-hi, hi) } else { (t.alpha_rad.first().copied().unwrap_or(0.0), hi) }
    }
}

impl Tables {
    /// The coefficients and whether alpha was clamped: linear in alpha, linear in speed between tables.
    #[inline]
    pub fn lookup(&self, alpha_rad: f64, airspeed_mps: f64) -> (Coefficients, bool) {
        let (a, sign) = if self.symmetric && alpha_rad < 0.0 { (-alpha_rad, -1.0) } else { (alpha_rad, 1.0) };
        let tables = &self.tables;
        let (mut c, clamped) = if tables.len() == 1 || airspeed_mps <= tables[0].airspeed_mps {
            tables[0].at(a)
        } else if airspeed_mps >= tables[tables.len() - 1].airspeed_mps {
            tables[tables.len() - 1].at(a)
        } else {
            let i = tables.partition_point(|t| t.airspeed_mps <= airspeed_mps);
            let (lo, hi) = (&tables[i - 1], &tables[i]);
            let s = (airspeed_mps - lo.airspeed_mps) / (hi.airspeed_mps - lo.airspeed_mps);
            let (cl, k) = lo.at(a);
            let (ch, _) = hi.at(a);
            (
                Coefficients {
                    cl: cl.cl + s * (ch.cl - cl.cl),
                    cd: cl.cd + s * (ch.cd - cl.cd),
                    cm: cl.cm + s * (ch.cm - cl.cm),
                },
                k,
            )
        };
        c.cl *= sign;
        c.cm *= sign;
        (c, clamped)
    }
}

/// Coefficients at one air speed, against alpha.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedTable {
    /// The air speed of this table in m/s (NaN-free; the only table's speed is 0 when none was given).
    pub airspeed_mps: f64,
    /// Angles of attack in radians, strictly increasing.
    pub alpha_rad: Vec<f64>,
    /// Coefficients at each alpha.
    pub coefficients: Vec<Coefficients>,
    /// 1 / the spacing of alpha when it is uniform (to 1e-12 relative): a direct index instead of a search.
    pub inv_uniform_step: Option<f64>,
    /// Segment k (alpha k to k + 1) as CL, its rise, CD, its rise, CM, its rise: the inline lookup's one
    /// contiguous row a segment (the rises are the differences the interpolation takes), after a row of the
    /// first angle's values with no rise and before one of the last angle's; each padded to a cache line
    /// ([`Row`]).
    pub(crate) segments: Vec<Row<8>>,
}

impl SpeedTable {
    /// Builds a table, noticing a uniform alpha spacing.
    pub fn new(airspeed_mps: f64, alpha_rad: Vec<f64>, coefficients: Vec<Coefficients>) -> SpeedTable {
        let n = alpha_rad.len();
        let step = if n >= 2 { (alpha_rad[n - 1] - alpha_rad[0]) / (n - 1) as f64 } else { 0.0 };
        let uniform = n >= 2 && alpha_rad.windows(2).all(|w| ((w[1] - w[0]) - step).abs() <= 1e-12 * step.abs());
        // Between a row for below the first angle and one for above the last, each with no rise: the inline
        // lookup clamps alpha by clamping the row (no clamp of the fraction along it, on the single flight's
        // chain), and gives the ends' values exactly.
        let flat = |c: &Coefficients| Row::of(&[c.cl, 0.0, c.cd, 0.0, c.cm, 0.0]);
        let segments = coefficients
            .first()
            .map(flat)
            .into_iter()
            .chain(coefficients.windows(2).map(|w| {
                let (lo, hi) = (w[0], w[1]);
                Row::of(&[lo.cl, hi.cl - lo.cl, lo.cd, hi.cd - lo.cd, lo.cm, hi.cm - lo.cm])
            }))
            .chain(coefficients.last().map(flat))
            .collect();
        SpeedTable { airspeed_mps, alpha_rad, coefficients, inv_uniform_step: uniform.then_some(1.0 / step), segments }
    }
}

impl SpeedTable {
    #[inline]
    fn at(&self, alpha_rad: f64) -> (Coefficients, bool) {
        let a = &self.alpha_rad;
        let c = &self.coefficients;
        let last = a.len() - 1;
        if alpha_rad <= a[0] {
            return (c[0], alpha_rad < a[0]);
        }
        if alpha_rad >= a[last] {
            return (c[last], alpha_rad > a[last]);
        }
        // a[0] < alpha < a[last]: the segment k from a[k] to a[k + 1], and the fraction t along it. A uniform
        // grid gives both from one multiplication (no search, no division).
        let (k, t) = match self.inv_uniform_step {
            Some(inv_step) => {
                let pos = (alpha_rad - a[0]) * inv_step;
                let k = (pos as usize).min(last - 1);
                (k, pos - k as f64)
            }
            None => {
                let k = a.partition_point(|&x| x <= alpha_rad) - 1;
                (k, (alpha_rad - a[k]) / (a[k + 1] - a[k]))
            }
        };
        let (lo, hi) = (c[k], c[k + 1]);
        (
            Coefficients {
                cl: lo.cl + t * (hi.cl - lo.cl),
                cd: lo.cd + t * (hi.cd - lo.cd),
                cm: lo.cm + t * (hi.cm - lo.cm),
            },
            false,
        )
    }
}

/// [`Tables::pairs`] of these tables.
fn pairs_of(tables: &[SpeedTable]) -> Vec<Row<16>> {
    match tables {
        [lo, hi] if lo.segments.len() == hi.segments.len() => lo
            .segments
            .iter()
            .zip(&hi.segments)
            .map(|(a, b)| {
                let mut r = [0.0; 16];
                r[..6].copy_from_slice(&a.0[..6]);
                r[6..12].copy_from_slice(&b.0[..6]);
                Row(r)
            })
            .collect(),
        _ => Vec::new(),
    }
}
