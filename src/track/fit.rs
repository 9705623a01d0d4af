//! The release fitted to a track: over [`WINDOW_S`](super::WINDOW_S) of flight after the release instant,
//! quadratics in the throwing plane, their values and slopes the release, their covariance its standard errors;
//! and the [`Note`]s that say when the track is not a javelin in free flight.

use super::parting::{HandRelease, hand_release};
use super::{MIN_SAMPLES, P3, Place, Problem, Track, TrackError, TrackSample, WINDOW_S};
use crate::flight::{G_MPS2, Release, SpeedKind, wrap_angle};
use serde::Serialize;
use std::fmt;

/// Where the release instant came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReleaseFrom {
    /// Given by the user.
    Given,
    /// Stated in the file (`# release_s = T`).
    File,
    /// Where the hand marker parted from the grip.
    Hand,
    /// The track's first sample (no hand marker, no release given).
    FirstSample,
}

impl ReleaseFrom {
    /// In words.
    pub fn as_str(self) -> &'static str {
        match self {
            ReleaseFrom::Given => "given",
            ReleaseFrom::File => "stated in the file",
            ReleaseFrom::Hand => "where the hand parts from the grip",
            ReleaseFrom::FirstSample => "the first sample",
        }
    }
}

/// The five release values (or their standard errors), with the JSON keys of docs/track.md.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct ReleaseValues {
    /// VK(0), the CG's speed, m/s.
    pub vk_mps: f64,
    /// psi(0), the CG's path angle above the horizontal, deg.
    pub psi_deg: f64,
    /// alpha_K(0) = theta(0) - psi(0), deg.
    pub alpha_k_deg: f64,
    /// q(0), the pitch rate, nose-up positive, deg/s.
    pub q_dps: f64,
    /// z(0), the CG's height, m.
    pub z_m: f64,
}

/// One tracked sample in the throwing plane, as drawn over the simulated flight: time from release and
/// positions from the CG's place at release (x along the throw, z the height), m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlanePoint {
    /// Time from release, s.
    pub t_s: f64,
    /// The CG, (x, z).
    pub cg: [f64; 2],
    /// The tip.
    pub tip: [f64; 2],
    /// The tail.
    pub tail: [f64; 2],
    /// Inside the fit window.
    pub fitted: bool,
}

/// Why the track may not be a javelin in free flight, or what else a coach should know of it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Note {
    /// The fitted CG acceleration is not that of a javelin in air.
    NotFreeFlight {
        /// Horizontal, m/s^2.
        ax_mps2: f64,
        /// Vertical, m/s^2.
        az_mps2: f64,
    },
    /// The residuals are far above the tracking noise.
    Residuals {
        /// The fit's RMS residual, m.
        residual_m: f64,
        /// What the noise alone explains, m.
        noise_m: f64,
    },
    /// Tip and tail change places between two samples.
    Swapped {
        /// The sample after the jump.
        at: Place,
    },
    /// The javelin flies tail first: tip and tail are swapped throughout.
    TailFirst,
    /// Tip to tail is not the model's length.
    Length {
        /// As tracked, m.
        tracked_m: f64,
        /// The model's, m.
        model_m: f64,
    },
    /// The hand never leaves the grip by more than a few centimetres.
    HandStays,
    /// The hand had already left the grip at the first sample.
    HandGone,
    /// The window is shorter than [`WINDOW_S`] (the track ends).
    ShortWindow {
        /// The window's length, s.
        window_s: f64,
    },
    /// The throw goes towards -x in the file (a video filmed from the other side): x was turned round.
    Reversed,
}

impl fmt::Display for Note {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Note::NotFreeFlight { ax_mps2, az_mps2 } => write!(
                f,
                "not a javelin in free flight: the CG accelerates at {ax_mps2:.1} m/s^2 along and {az_mps2:.1} \
                 m/s^2 up, where flight in air gives a few m/s^2 along and about -{G_MPS2} up (still in the \
                 hand after the release instant? a bounce?)"
            ),
            Note::Residuals { residual_m, noise_m } => write!(
                f,
                "not one smooth free flight: the points lie {:.1} mm from the fitted flight where the tracking \
                 noise explains {:.1} mm (a bounce, a marker swapped, a point tracked on something else?)",
                residual_m * 1e3,
                noise_m * 1e3
            ),
            Note::Swapped { at } => write!(f, "tip and tail change places at {at}: a marker swapped?"),
            Note::TailFirst => write!(f, "the javelin flies tail first: are tip and tail swapped?"),
            Note::Length { tracked_m, model_m } => write!(
                f,
                "tip to tail measures {tracked_m:.3} m where the model's javelin is {model_m:.3} m (markers not \
                 at the ends, another javelin, or the scale?)"
            ),
            Note::HandStays => {
                write!(f, "the hand never leaves the grip: still in the hand? the release is the first sample")
            }
            Note::HandGone => write!(f, "the hand had left the grip before the first sample"),
            Note::ShortWindow { window_s } => write!(
                f,
                "the track ends {window_s:.3} s after the release: the fit has less than {WINDOW_S} s (see the \
                 standard errors)"
            ),
            Note::Reversed => write!(f, "the throw goes towards -x in the file: x is taken the other way round"),
        }
    }
}

/// The release fitted to a track.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fitted {
    /// The release values.
    pub release: ReleaseValues,
    /// Their standard errors.
    pub sd: ReleaseValues,
    /// The release instant, s (the file's clock).
    pub release_s: f64,
    /// Where the release instant came from.
    pub release_from: ReleaseFrom,
    /// Samples in the fit.
    pub samples: usize,
    /// Samples in the track.
    pub track_samples: usize,
    /// The fit's window, s.
    pub window_s: f64,
    /// RMS distance of the tracked tip and tail from the fitted javelin's, m.
    pub residual_m: f64,
    /// The fitted CG acceleration in the throwing plane (along, up), m/s^2.
    pub accel_mps2: [f64; 2],
    /// What a coach should know (words when the track is not a javelin in free flight).
    pub notes: Vec<Note>,
    /// Every sample in the throwing plane (for the screen).
    #[serde(skip)]
    pub points: Vec<PlanePoint>,
    /// The javelin's CG to its tip and to its tail, m (for the screen).
    #[serde(skip)]
    pub cg_to_ends_m: [f64; 2],
}

impl Fitted {
    /// The release to fly: VK(0) as measured (the speed/angle relation off), no wind.
    pub fn flight_release(&self) -> Release {
        Release {
            speed_mps: self.release.vk_mps,
            speed_kind: SpeedKind::AtRelease,
            angle_deg: self.release.psi_deg,
            attack_deg: self.release.alpha_k_deg,
            pitch_rate_dps: self.release.q_dps,
            height_m: self.release.z_m,
            wind_mps: 0.0,
        }
    }
}

/// The geometry of the javelin tracked: its length and where its CG is, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Tip to tail, m.
    pub length_m: f64,
    /// Tip to CG, m.
    pub cg_from_tip_m: f64,
}

impl Geometry {
    /// A model's javelin.
    pub fn of(j: &crate::aero::Javelin) -> Geometry {
        Geometry { length_m: j.length_m, cg_from_tip_m: j.cg_from_tip_m }
    }

    /// The CG of a tracked javelin: on the line from tip to tail, the model's tip-to-CG share of the way.
    fn cg(&self, tip: &P3, tail: &P3) -> P3 {
        let f = self.cg_from_tip_m / self.length_m;
        [0, 1, 2].map(|k| tip[k] + f * (tail[k] - tip[k]))
    }
}

/// Fits the release to `track` for a javelin of `geometry`; `release_s` given overrides the file's and the
/// hand's.
pub fn fit(track: &Track, geometry: Geometry, release_s: Option<f64>) -> Result<Fitted, TrackError> {
    let fail = |at: Option<Place>, problem| TrackError { file: track.file.clone(), at, problem };
    let s = &track.samples;
    let (Some(first), Some(last)) = (s.first(), s.last()) else {
        return Err(fail(None, Problem::TooFewSamples { release_s: 0.0, found: 0 }));
    };
    let cg: Vec<P3> = s.iter().map(|p| geometry.cg(&p.tip, &p.tail)).collect();
    let mut notes = Vec::new();
    let (tau, from) = match (release_s, track.release_s) {
        (Some(t), _) => (t, ReleaseFrom::Given),
        (None, Some(t)) => (t, ReleaseFrom::File),
        (None, None) => match hand_release(s, &cg) {
            HandRelease::Parted(t) => (t, ReleaseFrom::Hand),
            HandRelease::NoHand => (first.t_s, ReleaseFrom::FirstSample),
            HandRelease::Stays => {
                notes.push(Note::HandStays);
                (first.t_s, ReleaseFrom::FirstSample)
            }
            HandRelease::Gone => {
                notes.push(Note::HandGone);
                (first.t_s, ReleaseFrom::FirstSample)
            }
        },
    };
    // Half a frame of slack at either end: a release stated to the nearest frame is still in the track.
    let half = if s.len() > 1 { 0.5 * (last.t_s - first.t_s) / (s.len() - 1) as f64 } else { 0.0 };
    if !(tau.is_finite() && (first.t_s - half..=last.t_s).contains(&tau)) {
        let p = Problem::ReleaseOutside { release_s: tau, first_s: first.t_s, last_s: last.t_s };
        return Err(fail(None, p));
    }
    let window: Vec<usize> = (0..s.len()).filter(|&i| (tau - 1e-9..=tau + WINDOW_S).contains(&s[i].t_s)).collect();
    if window.len() < MIN_SAMPLES {
        return Err(fail(None, Problem::TooFewSamples { release_s: tau, found: window.len() }));
    }
    let plane = Plane::of(&window.iter().map(|&i| cg[i]).collect::<Vec<_>>());
    if plane.reversed {
        notes.push(Note::Reversed);
    }
    let at = |i: usize| s[i].at;
    let fit = fit_window(s, &cg, &window, &plane, tau, geometry).map_err(|p| fail(Some(at(window[0])), p))?;
    notes.extend(judge(s, &window, &fit, geometry));
    let span = s[*window.last().unwrap_or(&0)].t_s - tau;
    if span < WINDOW_S - 0.01 {
        notes.push(Note::ShortWindow { window_s: span });
    }
    let points = plane_points(s, &cg, &plane, &fit, &window, tau);
    Ok(Fitted {
        release: fit.release,
        sd: fit.sd,
        release_s: tau,
        release_from: from,
        samples: window.len(),
        track_samples: s.len(),
        window_s: span,
        residual_m: fit.residual_m,
        accel_mps2: fit.accel,
        notes,
        points,
        cg_to_ends_m: [geometry.cg_from_tip_m, geometry.length_m - geometry.cg_from_tip_m],
    })
}

/// The throwing plane: the horizontal direction the CG moves in over the window (the principal axis of its
/// horizontal positions, pointed the way it goes), and the origin of x.
#[derive(Debug, Clone, Copy)]
struct Plane {
    /// The unit horizontal direction of the throw, (x, y) in the lab.
    e: [f64; 2],
    /// The horizontal point x is measured from (the first CG of the window).
    origin: [f64; 2],
    /// The throw goes towards -x in a 2-D track.
    reversed: bool,
}

impl Plane {
    fn of(cg: &[P3]) -> Plane {
        let n = cg.len() as f64;
        let (mx, my) = (cg.iter().map(|p| p[0]).sum::<f64>() / n, cg.iter().map(|p| p[1]).sum::<f64>() / n);
        let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
        for p in cg {
            let (dx, dy) = (p[0] - mx, p[1] - my);
            sxx += dx * dx;
            sxy += dx * dy;
            syy += dy * dy;
        }
        // The principal axis of the 2x2 scatter: angle 0.5 atan2(2 sxy, sxx - syy).
        let a = 0.5 * (2.0 * sxy).atan2(sxx - syy);
        let mut e = [a.cos(), a.sin()];
        let (p0, p1) = (cg[0], cg[cg.len() - 1]);
        let along = (p1[0] - p0[0]) * e[0] + (p1[1] - p0[1]) * e[1];
        if along < 0.0 {
            e = [-e[0], -e[1]];
        }
        let flat = cg.iter().all(|p| p[1] == 0.0);
        Plane { e, origin: [p0[0], p0[1]], reversed: flat && e[0] < 0.0 }
    }

    /// A lab point in the plane: (along the throw from the origin, up).
    fn project(&self, p: &P3) -> [f64; 2] {
        [(p[0] - self.origin[0]) * self.e[0] + (p[1] - self.origin[1]) * self.e[1], p[2]]
    }
}

/// A second-order polynomial fitted by least squares in s = t - release: its coefficients (value, slope,
/// half the curvature) and their covariance.
#[derive(Debug, Clone, Copy)]
pub(super) struct Quadratic {
    c: [f64; 3],
    cov: [[f64; 3]; 3],
}

impl Quadratic {
    /// The least-squares quadratic through (s, y), with `span` the length of s's range (for conditioning).
    pub(super) fn fit(s: &[f64], y: &[f64], span: f64) -> Option<Quadratic> {
        let n = s.len();
        let span = span.max(1e-6);
        let mut m = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        for (&si, &yi) in s.iter().zip(y) {
            let u = si / span;
            let phi = [1.0, u, u * u];
            for (j, pj) in phi.iter().enumerate() {
                b[j] += pj * yi;
                for (k, pk) in phi.iter().enumerate() {
                    m[j][k] += pj * pk;
                }
            }
        }
        let inv = invert3(&m)?;
        let cu: [f64; 3] = [0, 1, 2].map(|j| (0..3).map(|k| inv[j][k] * b[k]).sum());
        let rss: f64 = s
            .iter()
            .zip(y)
            .map(|(&si, &yi)| {
                let u = si / span;
                let e = yi - (cu[0] + cu[1] * u + cu[2] * u * u);
                e * e
            })
            .sum();
        let sigma2 = rss / (n.saturating_sub(3).max(1)) as f64;
        let scale = [1.0, span, span * span];
        let c = [0, 1, 2].map(|j| cu[j] / scale[j]);
        let cov = [0, 1, 2].map(|j| [0, 1, 2].map(|k| sigma2 * inv[j][k] / (scale[j] * scale[k])));
        Some(Quadratic { c, cov })
    }

    pub(super) fn at(&self, s: f64) -> f64 {
        self.c[0] + self.c[1] * s + self.c[2] * s * s
    }
}

/// The inverse of a symmetric 3x3 matrix, `None` when it is singular.
fn invert3(m: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let c = |r0: usize, r1: usize, c0: usize, c1: usize| m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
    let cof = [
        [c(1, 2, 1, 2), -c(1, 2, 0, 2), c(1, 2, 0, 1)],
        [-c(0, 2, 1, 2), c(0, 2, 0, 2), -c(0, 2, 0, 1)],
        [c(0, 1, 1, 2), -c(0, 1, 0, 2), c(0, 1, 0, 1)],
    ];
    let det = m[0][0] * cof[0][0] + m[0][1] * cof[0][1] + m[0][2] * cof[0][2];
    if !det.is_finite() || det.abs() <= 1e-12 {
        return None;
    }
    // The inverse is the transposed cofactors over the determinant.
    Some([0, 1, 2].map(|j| [0, 1, 2].map(|k| cof[k][j] / det)))
}

/// The fit over the window: the three quadratics and what they give.
struct WindowFit {
    x: Quadratic,
    release: ReleaseValues,
    sd: ReleaseValues,
    residual_m: f64,
    accel: [f64; 2],
}

/// The javelin's inclination in the plane at each sample of the window, unwrapped (no 2 pi jumps), rad.
fn inclinations(tip: &[[f64; 2]], tail: &[[f64; 2]]) -> Result<Vec<f64>, Problem> {
    let mut out: Vec<f64> = Vec::with_capacity(tip.len());
    for (a, b) in tip.iter().zip(tail) {
        let (dx, dz) = (a[0] - b[0], a[1] - b[1]);
        if dx == 0.0 && dz == 0.0 {
            return Err(Problem::NoLength);
        }
        let mut th = dz.atan2(dx);
        if let Some(&prev) = out.last() {
            th = prev + wrap_angle(th - prev);
        }
        out.push(th);
    }
    Ok(out)
}

fn fit_window(
    s: &[TrackSample],
    cg: &[P3],
    window: &[usize],
    plane: &Plane,
    tau: f64,
    geometry: Geometry,
) -> Result<WindowFit, Problem> {
    let t: Vec<f64> = window.iter().map(|&i| s[i].t_s - tau).collect();
    let span = t.last().copied().unwrap_or(0.0) - t[0].min(0.0);
    let c: Vec<[f64; 2]> = window.iter().map(|&i| plane.project(&cg[i])).collect();
    let tip: Vec<[f64; 2]> = window.iter().map(|&i| plane.project(&s[i].tip)).collect();
    let tail: Vec<[f64; 2]> = window.iter().map(|&i| plane.project(&s[i].tail)).collect();
    let th = inclinations(&tip, &tail)?;
    let xs: Vec<f64> = c.iter().map(|p| p[0]).collect();
    let zs: Vec<f64> = c.iter().map(|p| p[1]).collect();
    let singular = || Problem::TooFewSamples { release_s: tau, found: window.len() };
    let x = Quadratic::fit(&t, &xs, span).ok_or_else(singular)?;
    let z = Quadratic::fit(&t, &zs, span).ok_or_else(singular)?;
    let theta = Quadratic::fit(&t, &th, span).ok_or_else(singular)?;
    let (u, w) = (x.c[1], z.c[1]);
    let vk = u.hypot(w);
    let (vu, vw) = (x.cov[1][1], z.cov[1][1]);
    let psi = w.atan2(u);
    let v2 = (vk * vk).max(1e-12);
    let var_vk = (u * u * vu + w * w * vw) / v2;
    let var_psi = (w * w * vu + u * u * vw) / (v2 * v2);
    let theta0 = theta.c[0];
    let release = ReleaseValues {
        vk_mps: vk,
        psi_deg: psi.to_degrees(),
        alpha_k_deg: wrap_angle(theta0 - psi).to_degrees(),
        q_dps: theta.c[1].to_degrees(),
        z_m: z.c[0],
    };
    let sd = ReleaseValues {
        vk_mps: var_vk.sqrt(),
        psi_deg: var_psi.sqrt().to_degrees(),
        alpha_k_deg: (theta.cov[0][0] + var_psi).sqrt().to_degrees(),
        q_dps: theta.cov[1][1].sqrt().to_degrees(),
        z_m: z.cov[0][0].sqrt(),
    };
    // The residual: the tracked ends from the fitted javelin's ends.
    let (to_tip, to_tail) = (geometry.cg_from_tip_m, geometry.length_m - geometry.cg_from_tip_m);
    let mut sum = 0.0;
    for (k, &tk) in t.iter().enumerate() {
        let (cx, cz, a) = (x.at(tk), z.at(tk), theta.at(tk));
        let fit_tip = [cx + to_tip * a.cos(), cz + to_tip * a.sin()];
        let fit_tail = [cx - to_tail * a.cos(), cz - to_tail * a.sin()];
        sum += dist2(&tip[k], &fit_tip) + dist2(&tail[k], &fit_tail);
    }
    let residual_m = (sum / (2 * t.len()) as f64).sqrt();
    Ok(WindowFit { x, release, sd, residual_m, accel: [2.0 * x.c[2], 2.0 * z.c[2]] })
}

fn dist2(a: &[f64; 2], b: &[f64; 2]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// The words the fit earns: accelerations, residuals, markers swapped, the javelin's length.
fn judge(s: &[TrackSample], window: &[usize], fit: &WindowFit, geometry: Geometry) -> Vec<Note> {
    let mut notes = Vec::new();
    let [ax, az] = fit.accel;
    // Air gives a javelin a few m/s^2 along its path and the lift a few up; a hand gives tens or hundreds.
    if ax.abs() > 8.0 || (az + G_MPS2).abs() > 5.0 {
        notes.push(Note::NotFreeFlight { ax_mps2: ax, az_mps2: az });
    }
    // The tracking noise, from the second differences of the ends (6 sigma^2 each, for white noise): what
    // a smooth flight's residual would be.
    let mut sum = 0.0;
    let mut n = 0usize;
    for w in window.windows(3) {
        for k in [0, 2] {
            let d = |f: fn(&TrackSample) -> P3| f(&s[w[0]])[k] - 2.0 * f(&s[w[1]])[k] + f(&s[w[2]])[k];
            sum += d(|p| p.tip).powi(2) + d(|p| p.tail).powi(2);
            n += 2;
        }
    }
    let sigma = (sum / (6 * n.max(1)) as f64).sqrt();
    let noise_m = sigma * std::f64::consts::SQRT_2;
    if fit.residual_m > 0.005 && fit.residual_m > 3.0 * noise_m {
        notes.push(Note::Residuals { residual_m: fit.residual_m, noise_m });
    }
    // Markers swapped: the javelin's axis turns round between two samples, or it flies tail first.
    for w in s.windows(2) {
        let (a, b) = ([0, 1, 2].map(|k| w[0].tip[k] - w[0].tail[k]), [0, 1, 2].map(|k| w[1].tip[k] - w[1].tail[k]));
        // No javelin turns through a right angle between two frames.
        if a[0] * b[0] + a[1] * b[1] + a[2] * b[2] < 0.0 {
            notes.push(Note::Swapped { at: w[1].at });
            break;
        }
    }
    if fit.release.alpha_k_deg.abs() > 90.0 {
        notes.push(Note::TailFirst);
    }
    let mut lengths: Vec<f64> = window.iter().map(|&i| dist3(&s[i].tip, &s[i].tail)).collect();
    lengths.sort_by(f64::total_cmp);
    let tracked_m = lengths[lengths.len() / 2];
    if (tracked_m / geometry.length_m - 1.0).abs() > 0.05 {
        notes.push(Note::Length { tracked_m, model_m: geometry.length_m });
    }
    notes
}

pub(super) fn dist3(a: &P3, b: &P3) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Every sample in the throwing plane, x from the fitted CG's place at release.
fn plane_points(
    s: &[TrackSample],
    cg: &[P3],
    plane: &Plane,
    fit: &WindowFit,
    window: &[usize],
    tau: f64,
) -> Vec<PlanePoint> {
    let x0 = fit.x.c[0];
    let (lo, hi) = (window[0], window[window.len() - 1]);
    let shift = |p: [f64; 2]| [p[0] - x0, p[1]];
    (0..s.len())
        .map(|i| PlanePoint {
            t_s: s[i].t_s - tau,
            cg: shift(plane.project(&cg[i])),
            tip: shift(plane.project(&s[i].tip)),
            tail: shift(plane.project(&s[i].tail)),
            fitted: (lo..=hi).contains(&i),
        })
        .collect()
}
