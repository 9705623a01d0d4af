//! Contour lines by marching squares: for each grid cell whose four corners are known, the segments where
//! the bilinear surface crosses a level, the crossings found by linear interpolation along the cell's edges.
//! A saddle (opposite corners on the same side) is split by the cell's mean, as is usual.

/// A line segment in the grid's own units.
pub(crate) type Segment = ((f64, f64), (f64, f64));

/// The segments where `values` crosses `level` over the grid `xs` by `ys` (`values[j * xs.len() + i]` at
/// `(xs[i], ys[j])`). Cells with a corner missing have none.
pub fn segments(xs: &[f64], ys: &[f64], values: &[Option<f64>], level: f64) -> Vec<Segment> {
    let nx = xs.len();
    let mut out = Vec::new();
    if nx < 2 || ys.len() < 2 || values.len() != nx * ys.len() {
        return out;
    }
    for j in 0..ys.len() - 1 {
        for i in 0..nx - 1 {
            let corner = |di: usize, dj: usize| values[(j + dj) * nx + i + di];
            let (Some(a), Some(b), Some(c), Some(d)) = (corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)) else {
                continue;
            };
            let cell = Cell { x: (xs[i], xs[i + 1]), y: (ys[j], ys[j + 1]), v: [a, b, c, d] };
            out.extend(cell.segments(level));
        }
    }
    out
}

/// One grid cell: corners counter-clockwise from (x0, y0): a (x0,y0), b (x1,y0), c (x1,y1), d (x0,y1).
struct Cell {
    x: (f64, f64),
    y: (f64, f64),
    v: [f64; 4],
}

impl Cell {
    /// Corner k's position.
    fn corner(&self, k: usize) -> (f64, f64) {
        [(self.x.0, self.y.0), (self.x.1, self.y.0), (self.x.1, self.y.1), (self.x.0, self.y.1)][k]
    }

    /// Where edge k (corner k to corner k+1) crosses `level`, if it does.
    fn crossing(&self, k: usize, level: f64) -> Option<(f64, f64)> {
        let (va, vb) = (self.v[k], self.v[(k + 1) % 4]);
        if (va >= level) == (vb >= level) {
            return None;
        }
        let t = (level - va) / (vb - va);
        let (pa, pb) = (self.corner(k), self.corner((k + 1) % 4));
        Some((pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1)))
    }

    fn segments(&self, level: f64) -> Vec<Segment> {
        let hits: Vec<(usize, (f64, f64))> = (0..4).filter_map(|k| self.crossing(k, level).map(|p| (k, p))).collect();
        match hits.as_slice() {
            [(_, p), (_, q)] => vec![(*p, *q)],
            [h0, h1, h2, h3] => {
                // A saddle: the mean decides which corners the level encloses.
                let mean = self.v.iter().sum::<f64>() / 4.0;
                if (mean >= level) == (self.v[0] >= level) {
                    vec![(h0.1, h1.1), (h2.1, h3.1)]
                } else {
                    vec![(h3.1, h0.1), (h1.1, h2.1)]
                }
            }
            _ => Vec::new(),
        }
    }
}

/// Where a level's label goes: the midpoint of its segment nearest the grid's centre, kept away from the
/// edges (a tenth of each axis) so that the text stays inside the plot.
pub(crate) fn label_point(segments: &[Segment], xs: &[f64], ys: &[f64]) -> Option<(f64, f64)> {
    let (x0, x1) = (*xs.first()?, *xs.last()?);
    let (y0, y1) = (*ys.first()?, *ys.last()?);
    let (mx, my) = ((x1 - x0) * 0.1, (y1 - y0) * 0.1);
    let centre = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    segments
        .iter()
        .map(|(a, b)| ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0))
        .filter(|p| p.0 > x0 + mx && p.0 < x1 - mx && p.1 > y0 + my && p.1 < y1 - my)
        .min_by(|p, q| {
            let d = |p: &(f64, f64)| ((p.0 - centre.0) / (x1 - x0)).powi(2) + ((p.1 - centre.1) / (y1 - y0)).powi(2);
            d(p).total_cmp(&d(q))
        })
}
