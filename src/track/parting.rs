//! Where the hand parts from the grip: a change-point fit of the hand marker's offset from the CG.

use super::fit::{Quadratic, dist3};
use super::{MIN_SAMPLES, P3, TrackSample, WINDOW_S};

/// How far the hand marker must move from its place on the grip before it has parted, m.
const PARTED_M: f64 = 0.05;

/// What the hand marker says of the release.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum HandRelease {
    /// No hand marker.
    NoHand,
    /// It parts from the grip at this instant, s.
    Parted(f64),
    /// It never parts.
    Stays,
    /// It had parted before the track starts.
    Gone,
}

/// Where the hand parts from the grip. While the hand holds the javelin, the hand marker keeps its place
/// relative to the CG (the grip is over it): r(t) = hand - CG is constant; after the release the hand falls
/// behind and r moves away from that place. A change-point fit (least squares of each component of r as
/// r0 before tau and r0 + c (t - tau)^2 after, tau scanned at a fiftieth of a frame; the two-phase
/// regression of Hudson 1966) places the instant between frames; a second pass takes the CG after it from
/// its free-flight fit.
pub(super) fn hand_release(s: &[TrackSample], cg: &[P3]) -> HandRelease {
    let offsets = |cg: &[P3]| s.iter().zip(cg).map(|(p, c)| p.hand.map(|h| sub3(&h, c))).collect::<Option<Vec<_>>>();
    let r = match offsets(cg) {
        Some(r) if r.len() >= 4 => r,
        _ => return HandRelease::NoHand,
    };
    let HandRelease::Parted(tau) = parting(s, &r) else { return parting(s, &r) };
    // Again with the CG after the release from its free-flight fit (a quadratic a coordinate over the
    // window): that takes the CG's share of the tracking noise out of the hand's offset.
    let after: Vec<usize> = (0..s.len()).filter(|&i| (tau..=tau + WINDOW_S).contains(&s[i].t_s)).collect();
    if after.len() < MIN_SAMPLES {
        return HandRelease::Parted(tau);
    }
    let t: Vec<f64> = after.iter().map(|&i| s[i].t_s - tau).collect();
    let span = t[t.len() - 1];
    let fits: Vec<Quadratic> =
        (0..3).filter_map(|k| Quadratic::fit(&t, &after.iter().map(|&i| cg[i][k]).collect::<Vec<_>>(), span)).collect();
    if fits.len() < 3 {
        return HandRelease::Parted(tau);
    }
    let frame = (span / (after.len() - 1) as f64).max(1e-9);
    let smooth: Vec<P3> = (0..s.len())
        .map(|i| {
            let dt = s[i].t_s - tau;
            if dt >= -frame { [0, 1, 2].map(|k| fits[k].at(dt)) } else { cg[i] }
        })
        .collect();
    match offsets(&smooth) {
        Some(r) => match parting(s, &r) {
            HandRelease::Parted(t2) => HandRelease::Parted(t2),
            _ => HandRelease::Parted(tau),
        },
        None => HandRelease::Parted(tau),
    }
}

/// The scan of [`hand_release`] over the hand's offsets `r` from the CG.
fn parting(s: &[TrackSample], r: &[P3]) -> HandRelease {
    // The hand's place on the grip: the median of the first three samples, component by component.
    let r0: P3 = [0, 1, 2].map(|k| {
        let mut v = [r[0][k], r[1][k], r[2][k]];
        v.sort_by(f64::total_cmp);
        v[1]
    });
    let off = |i: usize| dist3(&r[i], &r0);
    let Some(first) = (0..r.len()).find(|&i| off(i) > PARTED_M) else { return HandRelease::Stays };
    if first < 3 {
        return HandRelease::Gone;
    }
    // The data: from well before the parting to where the hand is 50 cm off (the square's reach).
    let end = (first..r.len()).find(|&i| off(i) > 10.0 * PARTED_M).map_or(r.len(), |k| k + 1);
    let end = end.min(first + 80).max(first + 2).min(r.len());
    let start = first.saturating_sub(60);
    let t: Vec<f64> = s[start..end].iter().map(|p| p.t_s).collect();
    let lo = first.saturating_sub(30).max(start + 1);
    let (t_lo, t_hi) = (s[lo].t_s, s[first].t_s);
    let frame = (t_hi - s[first - 1].t_s).max(1e-9);
    let steps = (((t_hi - t_lo) / frame) * 50.0).ceil().clamp(1.0, 2000.0) as usize;
    let ys: Vec<Vec<f64>> = (0..3).map(|k| r[start..end].iter().map(|p| p[k]).collect()).collect();
    let mut best = (f64::INFINITY, t_hi);
    for k in 0..=steps {
        let tau = t_lo + (t_hi - t_lo) * k as f64 / steps as f64;
        let rss: Option<f64> = ys.iter().map(|y| broken_stick_rss(&t, y, tau)).sum();
        if let Some(rss) = rss
            && rss < best.0
        {
            best = (rss, tau);
        }
    }
    HandRelease::Parted(best.1)
}

fn sub3(a: &P3, b: &P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// The residual sum of squares of y0 + c r^2 with r = max(t - tau, 0), fitted to (t, y): the hand and the
/// javelin have one velocity at the instant they part, so the hand's offset grows from there as a square.
fn broken_stick_rss(t: &[f64], y: &[f64], tau: f64) -> Option<f64> {
    let scale = 0.05;
    let (mut n, mut sr, mut srr, mut sy, mut sry) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&ti, &yi) in t.iter().zip(y) {
        let r = ((ti - tau) / scale).max(0.0).powi(2);
        n += 1.0;
        sr += r;
        srr += r * r;
        sy += yi;
        sry += r * yi;
    }
    let det = n * srr - sr * sr;
    if !det.is_finite() || det.abs() <= 1e-12 {
        return None;
    }
    let c = (n * sry - sr * sy) / det;
    let y0 = (sy - c * sr) / n;
    Some(
        t.iter()
            .zip(y)
            .map(|(&ti, &yi)| {
                let r = ((ti - tau) / scale).max(0.0).powi(2);
                (yi - y0 - c * r).powi(2)
            })
            .sum(),
    )
}
