//! The outline as segments, and the integrals over it, exact on each segment.
//!
//! A segment runs from `x0` to `x1` (m from the tip) with the diameter linear from `d0` to `d1`; a vertical
//! segment (`x0 == x1`) is a step, such as the grip cord's front and rear faces or a flat nose. A polynomial
//! in x and d of degree five or less is integrated exactly by three-point Gauss-Legendre quadrature on each
//! segment, which is every integrand of the mass properties and of the aerodynamic loads; so the result
//! depends on the shape, not on how many stations describe it.

use std::f64::consts::PI;

/// One piece of the outline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Segment {
    /// Its front end from the tip, m.
    pub x0: f64,
    /// Its rear end from the tip, m (equal to `x0` for a step).
    pub x1: f64,
    /// The diameter at its front end, m.
    pub d0: f64,
    /// The diameter at its rear end, m.
    pub d1: f64,
}

impl Segment {
    /// The change of the cross-section's area along it (positive where the outline widens), m^2.
    pub(crate) fn area_change(&self) -> f64 {
        PI / 4.0 * (self.d1 * self.d1 - self.d0 * self.d0)
    }

    /// Its lateral (wetted) area: a frustum's, m^2 (an annulus's for a step).
    pub(crate) fn wetted_area(&self) -> f64 {
        let slant = (self.x1 - self.x0).hypot(0.5 * (self.d1 - self.d0));
        PI * 0.5 * (self.d0 + self.d1) * slant
    }

    /// The half-angle of its surface to the axis, rad (pi/2 for a step; negative where it narrows).
    pub(crate) fn half_angle(&self) -> f64 {
        (0.5 * (self.d1 - self.d0)).atan2(self.x1 - self.x0)
    }
}

/// The segments between consecutive stations.
pub(crate) fn segments(stations: &[[f64; 2]]) -> Vec<Segment> {
    let mut out: Vec<Segment> = Vec::with_capacity(stations.len());
    if let Some(first) = stations.first()
        && first[1] > 0.0
    {
        // A nose that starts with a diameter is a flat face at the tip.
        out.push(Segment { x0: first[0], x1: first[0], d0: 0.0, d1: first[1] });
    }
    out.extend(stations.windows(2).map(|w| Segment { x0: w[0][0], x1: w[1][0], d0: w[0][1], d1: w[1][1] }));
    out
}

/// The segments of the shaft with a sleeve `over` thicker in diameter from `from` to `to` (the grip's cord),
/// its front and rear faces as steps.
pub(crate) fn with_sleeve(stations: &[[f64; 2]], from: f64, to: f64, over: f64) -> Vec<Segment> {
    let shaft = segments(stations);
    if over <= 0.0 || to <= from {
        return shaft;
    }
    let (d_from, d_to) = (diameter(&shaft, from), diameter(&shaft, to));
    let mut out = Vec::with_capacity(shaft.len() + 4);
    for s in shaft {
        // Cut each segment at the sleeve's ends and thicken what lies under it.
        let cuts: Vec<f64> = [s.x0, from, to, s.x1].into_iter().filter(|&x| x >= s.x0 && x <= s.x1).collect();
        let mut cuts = cuts;
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        if s.x0 == s.x1 {
            out.push(s);
            continue;
        }
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let inside = a >= from && b <= to;
            let extra = if inside { over } else { 0.0 };
            let (da, db) = if a == s.x0 && b == s.x1 { (s.d0, s.d1) } else { (lerp(&s, a), lerp(&s, b)) };
            out.push(Segment { x0: a, x1: b, d0: da + extra, d1: db + extra });
        }
    }
    // The sleeve's faces, where its ends lie on the shaft.
    let mut with_steps = Vec::with_capacity(out.len() + 2);
    for s in out {
        if s.x0 == from && s.x1 > s.x0 {
            with_steps.push(Segment { x0: from, x1: from, d0: d_from, d1: d_from + over });
        }
        with_steps.push(s);
        if s.x1 == to && s.x1 > s.x0 {
            with_steps.push(Segment { x0: to, x1: to, d0: d_to + over, d1: d_to });
        }
    }
    with_steps
}

fn lerp(s: &Segment, x: f64) -> f64 {
    s.d0 + (s.d1 - s.d0) * (x - s.x0) / (s.x1 - s.x0)
}

/// The diameter of an outline at `x` (the rear value at a step; 0 outside).
pub(crate) fn diameter(segs: &[Segment], x: f64) -> f64 {
    segs.iter().rev().find(|s| s.x0 <= x && x <= s.x1 && s.x1 > s.x0).map_or(0.0, |s| lerp(s, x))
}

/// Three-point Gauss-Legendre nodes and weights on [-1, 1].
const GAUSS: [(f64, f64); 3] =
    [(-0.774_596_669_241_483_4, 5.0 / 9.0), (0.0, 8.0 / 9.0), (0.774_596_669_241_483_4, 5.0 / 9.0)];

/// The integral of `f(x, d)` along the outline (steps add nothing): exact for polynomials of degree five or
/// less in x and d.
pub(crate) fn integral(segs: &[Segment], f: impl Fn(f64, f64) -> f64) -> f64 {
    segs.iter()
        .filter(|s| s.x1 > s.x0)
        .map(|s| {
            let (h, m) = (0.5 * (s.x1 - s.x0), 0.5 * (s.x1 + s.x0));
            GAUSS
                .iter()
                .map(|&(t, w)| {
                    let x = m + h * t;
                    w * f(x, lerp(s, x))
                })
                .sum::<f64>()
                * h
        })
        .sum()
}

/// The integral of `g(x) dA/dx` along the outline, each segment weighted by `w(segment)`, the steps' area
/// changes counted at their place: exact for `g` a polynomial of degree three or less.
pub(crate) fn area_change_integral(segs: &[Segment], w: impl Fn(&Segment) -> f64, g: impl Fn(f64) -> f64) -> f64 {
    segs.iter()
        .map(|s| {
            let weight = w(s);
            if s.x1 == s.x0 {
                return weight * s.area_change() * g(s.x0);
            }
            let slope = (s.d1 - s.d0) / (s.x1 - s.x0);
            let (h, m) = (0.5 * (s.x1 - s.x0), 0.5 * (s.x1 + s.x0));
            // dA/dx = (pi / 2) d d' on a segment where d is linear.
            let i: f64 = GAUSS
                .iter()
                .map(|&(t, wt)| {
                    let x = m + h * t;
                    wt * PI * 0.5 * lerp(s, x) * slope * g(x)
                })
                .sum();
            weight * i * h
        })
        .sum()
}
