//! TRACKED FLIGHT (docs/track.md; key K on the THROWS screen): the points tracked on a video or a
//! motion capture drawn over the flight simulated from the release fitted to them, so that a coach sees on
//! the projector that the two agree. The whole flight above, the tracked stretch below at a larger scale
//! (the tracked javelin in yellow, the simulated one in white at the same instants), the release with its
//! standard errors and the track's notes at the foot. The file's path is typed here; reading it is the
//! host's job ([`super::Request::OpenTrack`]).

use super::draw::{Curve, Stroke, footer, header, plot, sample_at};
use super::{Command, Event, Key, Screen, Session};
use crate::fb::{Colour, Frame, W, colour as c};
use crate::track::Shown;
use std::sync::Arc;

/// The tracked-flight screen.
pub struct TrackScreen {
    /// The path being typed (Some: the prompt is open).
    typing: Option<String>,
    /// The track shown, to notice a new one.
    shown: Option<Arc<Shown>>,
}

impl TrackScreen {
    /// The screen; it asks for a file when the session has no track.
    pub fn new(s: &Session) -> TrackScreen {
        TrackScreen { typing: s.track.is_none().then(|| s.track_path.clone()), shown: s.track.clone() }
    }
}

impl Screen for TrackScreen {
    fn id(&self) -> super::ScreenId {
        super::ScreenId::Track
    }

    fn update(&mut self, s: &mut Session, _dt_s: f64) -> Command {
        let same = match (&self.shown, &s.track) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        };
        if !same {
            self.shown = s.track.clone();
            if self.shown.is_some() {
                self.typing = None;
            }
        }
        Command::None
    }

    fn event(&mut self, s: &mut Session, ev: Event) -> Command {
        if let Some(t) = &mut self.typing {
            match ev {
                Event::Char(ch) if !ch.is_control() && t.chars().count() < 200 => t.push(ch),
                Event::Key(Key::Backspace) => {
                    t.pop();
                }
                Event::Key(Key::Enter) if !t.trim().is_empty() => return Command::OpenTrack(t.trim().to_string()),
                Event::Key(Key::Escape) if s.track.is_some() => self.typing = None,
                Event::Key(Key::Escape) => return Command::Pop,
                _ => {}
            }
            return Command::None;
        }
        match ev {
            Event::Key(Key::Enter) => {
                if let Some(t) = &s.track {
                    s.release = t.fitted.flight_release();
                    return Command::FlyHere;
                }
            }
            Event::Char('o' | 'O') => self.typing = Some(s.track_path.clone()),
            Event::Key(Key::Escape) | Event::Char('q' | 'Q') => return Command::Pop,
            _ => {}
        }
        Command::None
    }

    fn draw(&self, s: &Session, f: &mut Frame) {
        let name = s.track.as_ref().map_or(String::new(), |t| t.name.clone());
        header(f, "TRACKED FLIGHT", &short(&name, 44));
        if let Some(t) = &self.typing {
            draw_prompt(t, f);
            return;
        }
        let Some(t) = &s.track else { return };
        draw_whole(t, f, [16, 26, W as i32 - 16, 196]);
        draw_stretch(t, f, 206);
        draw_numbers(t, f, 388);
        footer(f, "yellow: tracked  white: flown from the fitted release  Enter fly  O file  Esc");
    }
}

fn short(s: &str, n: usize) -> String {
    let count = s.chars().count();
    if count <= n { s.to_string() } else { format!("...{}", s.chars().skip(count + 3 - n).collect::<String>()) }
}

/// The prompt for a track file's path, with what it may be.
fn draw_prompt(t: &str, f: &mut Frame) {
    f.text(16, 40, "Track file (CSV of tracked points, or C3D motion capture):", c::WHITE, 1);
    let shown = short(t, 74);
    f.text(16, 58, &shown, c::YELLOW, 1);
    f.text(16 + 8 * shown.chars().count() as i32, 58, "_", c::FLASH, 1);
    let help = [
        "CSV columns: time_s, point, x_m, y_m (points tip, tail, and hand if",
        "tracked; x along the throw, y up from the ground; a line",
        "# release_s = T gives the release). Pixels: see docs/track.md.",
        "C3D: markers tip, tail and hand (any case), Z up.",
        "",
        "The javelin is the one chosen on the title screen.",
    ];
    for (i, h) in help.iter().enumerate() {
        f.text(16, 84 + 12 * i as i32, h, c::GREY, 1);
    }
    footer(f, "type the path   Enter read   Esc back");
}

/// A box's mapping from metres to pixels: x along the throw, z up, one scale for both.
struct View {
    x0_m: f64,
    z0_m: f64,
    px_per_m: f64,
    left: f64,
    bottom: f64,
}

impl View {
    fn fit(x: [f64; 2], z: [f64; 2], bx: [i32; 4]) -> View {
        let [l, t, r, b] = bx;
        let (w, h) = (f64::from(r - l), f64::from(b - t));
        let (dx, dz) = ((x[1] - x[0]).max(1e-3), (z[1] - z[0]).max(1e-3));
        let px_per_m = (w / dx).min(h / dz);
        // Centred in the box along the axis with room to spare.
        let (left, bottom) = (f64::from(l) + 0.5 * (w - dx * px_per_m), f64::from(b) - 0.5 * (h - dz * px_per_m));
        View { x0_m: x[0], z0_m: z[0], px_per_m, left, bottom }
    }

    fn at(&self, p: [f64; 2]) -> (i32, i32) {
        let x = self.left + (p[0] - self.x0_m) * self.px_per_m;
        let y = self.bottom - (p[1] - self.z0_m) * self.px_per_m;
        (x.clamp(-1e4, 1e4) as i32, y.clamp(-1e4, 1e4) as i32)
    }
}

/// The whole flight from the fitted release, the tracked CG points on it, and the ground.
fn draw_whole(t: &Shown, f: &mut Frame, bx: [i32; 4]) {
    let Ok(fl) = &t.flight else {
        f.text(bx[0], bx[1] + 20, "The fitted release cannot be flown:", c::RED, 1);
        if let Err(e) = &t.flight {
            f.text(bx[0], bx[1] + 32, &short(&e.to_string(), 76), c::RED, 1);
        }
        return;
    };
    let range = fl.summary.range_m.max(5.0);
    let top = fl.summary.apex_m.max(2.0);
    let v = View::fit([-2.0, range * 1.05], [0.0, top * 1.15], [bx[0], bx[1] + 10, bx[2], bx[3] - 12]);
    let (gl, gy) = v.at([-2.0, 0.0]);
    let (gr, _) = v.at([range * 1.05, 0.0]);
    f.line(gl, gy, gr, gy, c::GREEN);
    let mut m = 0.0;
    while m <= range * 1.05 {
        let (x, y) = v.at([m, 0.0]);
        f.line(x, y, x, y + 3, c::GREEN);
        if (m as i64) % 20 == 0 {
            f.text_centred(x, y + 5, &format!("{m:.0}"), c::GREY, 1);
        }
        m += 10.0;
    }
    let mut last = None;
    for s in &fl.samples {
        let p = v.at([s.x_m, s.z_m]);
        if let Some((x, y)) = last {
            f.line(x, y, p.0, p.1, c::WHITE);
        }
        last = Some(p);
    }
    for p in t.fitted.points.iter().step_by(2) {
        let (x, y) = v.at(p.cg);
        f.plot(x, y, c::YELLOW);
    }
    f.text(
        bx[0],
        bx[1],
        &format!("flown: {:.2} m, {} first", fl.summary.range_m, fl.summary.first_contact.as_str()),
        c::WHITE,
        1,
    );
}

/// The tracked stretch against the flight: the CG's height and the javelin's inclination over the time
/// the track covers after the release, tracked (yellow) and flown from the fitted release (white).
fn draw_stretch(t: &Shown, f: &mut Frame, y0: i32) {
    let Ok(fl) = &t.flight else { return };
    let pts: Vec<_> = t.fitted.points.iter().filter(|p| p.t_s >= -1e-9).collect();
    let end = pts.last().map_or(0.0, |p| p.t_s).min(fl.summary.flight_time_s);
    if end <= 0.0 {
        return;
    }
    let title = format!("after the release: {end:.2} s tracked, the fit over the first {:.2} s", t.fitted.window_s);
    f.text(16, y0, &short(&title, 76), c::GREY, 1);
    let flown: Vec<_> = (0..=40).filter_map(|k| sample_at(fl, end * f64::from(k) / 40.0)).collect();
    let height: Vec<(f64, f64)> = pts.iter().map(|p| (p.t_s, p.cg[1])).collect();
    let height_flown: Vec<(f64, f64)> = flown.iter().map(|s| (s.t_s, s.z_m)).collect();
    let incl = |p: &&crate::track::PlanePoint| (p.tip[1] - p.tail[1]).atan2(p.tip[0] - p.tail[0]).to_degrees();
    let theta: Vec<(f64, f64)> = pts.iter().map(|p| (p.t_s, incl(p))).collect();
    let theta_flown: Vec<(f64, f64)> = flown.iter().map(|s| (s.t_s, s.theta_deg)).collect();
    let (top, bottom) = (y0 + 30, y0 + 130);
    plot(f, [64, top, 296, bottom], "time after release, s", "CG height, m", &curves(&height, &height_flown));
    plot(f, [384, top, 616, bottom], "time after release, s", "inclination, deg", &curves(&theta, &theta_flown));
}

/// The tracked (yellow) and the flown (white) curves of one quantity.
fn curves<'a>(tracked: &'a [(f64, f64)], flown: &'a [(f64, f64)]) -> [Curve<'a>; 2] {
    [
        Curve { name: "tracked".into(), colour: c::YELLOW, points: tracked, stroke: Stroke::Solid },
        Curve { name: "flown".into(), colour: c::WHITE, points: flown, stroke: Stroke::Solid },
    ]
}

/// The release with its standard errors, the fit, and the notes.
fn draw_numbers(t: &Shown, f: &mut Frame, y: i32) {
    let (r, sd) = (&t.fitted.release, &t.fitted.sd);
    let line = |f: &mut Frame, i: i32, s: &str, col: Colour| f.text(16, y + 11 * i, s, col, 1);
    line(
        f,
        0,
        &format!(
            "VK(0) {:.2}+-{:.2} m/s  psi(0) {:.2}+-{:.2}  alpha_K(0) {:.2}+-{:.2} deg",
            r.vk_mps, sd.vk_mps, r.psi_deg, sd.psi_deg, r.alpha_k_deg, sd.alpha_k_deg
        ),
        c::WHITE,
    );
    line(
        f,
        1,
        &format!(
            "q(0) {:.1}+-{:.1} deg/s  z(0) {:.3}+-{:.3} m  residual {:.1} mm",
            r.q_dps,
            sd.q_dps,
            r.z_m,
            sd.z_m,
            t.fitted.residual_m * 1e3
        ),
        c::WHITE,
    );
    // The screen's short words for where the release came from (the command line's are longer): the line
    // fits the 76 columns inside the frame's margins with any release time and sample count.
    let from = match t.fitted.release_from {
        crate::track::ReleaseFrom::Given => "given",
        crate::track::ReleaseFrom::File => "from the file",
        crate::track::ReleaseFrom::Hand => "hand leaves grip",
        crate::track::ReleaseFrom::FirstSample => "first sample",
    };
    let when = format!("release at {:.4} s ({from}), fit over {} samples", t.fitted.release_s, t.fitted.samples);
    line(f, 2, &short(&when, 76), c::GREY);
    let mut row = 3;
    for n in &t.fitted.notes {
        for l in super::draw::wrap(&n.to_string(), 76) {
            if row > 8 {
                return;
            }
            line(f, row, &l, c::RED);
            row += 1;
        }
    }
    if t.fitted.notes.is_empty() {
        line(f, row, "a javelin in free flight: the residuals are the tracking noise", c::GREEN);
    }
}
