//! The flight in real time: the field with distance marks, the CG trace, the javelin at its true
//! inclination, and a zoom window that follows it with theta, the direction of VK and alpha.

use super::draw::{Field, Stroke, arrow, footer, header, javelin, sample_at};
use super::{Command, Event, Key, Measured, ResultScreen, Screen, Session};
use crate::fb::{Frame, colour as c};
use crate::flight::{End, Flight};

/// Seconds the landed javelin stays on screen before the summary.
const LINGER_S: f64 = 1.5;

/// The flight screen.
pub struct FlightScreen {
    t_s: f64,
    paused: bool,
    slow: bool,
    landed_for_s: f64,
}

impl FlightScreen {
    /// From release.
    pub fn new() -> FlightScreen {
        FlightScreen { t_s: 0.0, paused: false, slow: false, landed_for_s: 0.0 }
    }

    /// At time `t_s` of the flight, paused (for screenshots).
    pub fn at(t_s: f64) -> FlightScreen {
        FlightScreen { t_s, paused: true, ..FlightScreen::new() }
    }
}

impl Default for FlightScreen {
    fn default() -> Self {
        FlightScreen::new()
    }
}

fn end_time(s: &Session) -> f64 {
    s.flight().map_or(0.0, |f| f.summary.flight_time_s)
}

/// The field box used by the flight and result screens: the whole flight, and the measured landing when
/// the flight is of a measured throw.
pub(super) fn field_for(f: &Flight, measured: Option<&Measured>, bx: [i32; 4]) -> Field {
    let x = f.summary.range_m.max(f.samples.iter().map(|s| s.x_m).fold(0.0, f64::max));
    Field::fit(x.max(measured.map_or(0.0, |m| m.x_m())), f.summary.apex_m + 2.0, bx)
}

/// The measured landing of a throw on the field (green, labelled), and the foul line it is measured from.
pub(super) fn mark_measured(f: &mut Frame, field: &Field, m: &Measured) {
    let (mx, my) = field.at(m.x_m(), 0.0);
    let (mx, my) = (mx as i32, my as i32);
    f.fill_rect(mx - 1, my - 14, mx + 1, my + 6, c::GREEN);
    let label = format!("measured {:.2} m", m.distance_m);
    f.text((mx - 8 * label.len() as i32).max(2), my - 24, &label, c::GREEN, 1);
    if m.behind_line_m > 0.0 {
        let (lx, ly) = field.at(m.behind_line_m, 0.0);
        f.line(lx as i32, ly as i32 - 6, lx as i32, ly as i32 + 6, c::WHITE);
    }
}

impl Screen for FlightScreen {
    fn id(&self) -> super::ScreenId {
        super::ScreenId::Flight
    }

    fn event(&mut self, s: &mut Session, ev: Event) -> Command {
        match ev {
            Event::Char(' ') => self.paused = !self.paused,
            Event::Char('s' | 'S') => self.slow = !self.slow,
            Event::Key(Key::Enter) => {
                if self.t_s >= end_time(s) {
                    return Command::Replace(Box::new(ResultScreen::new()));
                }
                self.t_s = end_time(s);
            }
            Event::Key(Key::Escape) => return Command::Pop,
            _ => {}
        }
        Command::None
    }

    fn update(&mut self, s: &mut Session, dt_s: f64) -> Command {
        let end = end_time(s);
        if self.paused && self.t_s < end {
            return Command::None;
        }
        if self.t_s >= end {
            self.landed_for_s += dt_s;
            if self.landed_for_s >= LINGER_S && !self.paused {
                return Command::Replace(Box::new(ResultScreen::new()));
            }
            return Command::None;
        }
        // Real time: flight time on screen = flight time in the air (a quarter of it in slow motion).
        self.t_s = (self.t_s + dt_s * if self.slow { 0.25 } else { 1.0 }).min(end);
        Command::None
    }

    fn draw(&self, s: &Session, f: &mut Frame) {
        let m = s.model().javelin();
        header(f, "FLIGHT", &m.name);
        let Some(flight) = s.flight() else {
            f.text(20, 40, "No flight yet.", c::RED, 1);
            return;
        };
        let t = self.t_s.min(flight.summary.flight_time_s);
        let now = sample_at(flight, t).unwrap_or_default();
        let field = field_for(flight, s.measured.as_ref(), [0, 196, 640, 494]);
        field.draw(f);
        field.heights(f, flight.summary.apex_m + 1.0);
        if let Some(m) = &s.measured {
            mark_measured(f, &field, m);
        }
        if let Some(prev) = s.previous() {
            field.trace(f, prev, prev.summary.flight_time_s, c::DARK_GREY, Stroke::Dashed);
        }
        field.trace(f, flight, t, c::YELLOW, Stroke::Solid);
        let (px, py) = field.at(now.x_m, now.z_m);
        javelin(f, (px, py), now.theta_deg.to_radians(), (m.cg_to_tip_m(), m.cg_to_tail_m()), field.scale, c::WHITE);
        // The readouts.
        let rows = [
            ("time", format!("{:6.2} s", now.t_s)),
            ("distance x", format!("{:6.2} m", now.x_m)),
            ("height z", format!("{:6.2} m", now.z_m)),
            ("speed VK", format!("{:6.2} m/s", now.vk_mps)),
            ("air speed V", format!("{:6.2} m/s", now.v_mps)),
            ("pitch rate q", format!("{:6.1} deg/s", now.q_dps)),
        ];
        for (i, (k, v)) in rows.iter().enumerate() {
            f.text(12, 26 + 13 * i as i32, k, c::GREY, 1);
            f.text(120, 26 + 13 * i as i32, v, c::WHITE, 1);
        }
        let state = if t >= flight.summary.flight_time_s {
            match flight.summary.first_contact {
                End::Tip => ("LANDED: tip first".to_string(), c::GREEN),
                End::Tail => ("LANDED FLAT: tail first".to_string(), c::RED),
            }
        } else if self.paused {
            ("PAUSED".to_string(), c::FLASH)
        } else if self.slow {
            ("SLOW MOTION x1/4".to_string(), c::CYAN)
        } else {
            ("REAL TIME".to_string(), c::GREEN)
        };
        f.text(12, 112, &state.0, state.1, 1);
        if t >= flight.summary.flight_time_s {
            f.text(12, 126, &format!("distance {:.2} m", flight.summary.range_m), c::YELLOW, 2);
            let (lx, ly) = field.at(flight.summary.range_m, 0.0);
            f.line(lx as i32, ly as i32 - 8, lx as i32, ly as i32 + 6, c::RED);
        }
        zoom_window(f, &now, m.cg_to_tip_m(), m.cg_to_tail_m(), field.scale, [388, 20, 632, 190]);
        footer(f, "Space pause  S slow motion  Enter skip to landing, summary  Esc release data");
    }
}

/// The zoom window: the javelin magnified at the CG, theta, the VK direction (gamma), the air-relative
/// direction and alpha between the axis and it.
fn zoom_window(f: &mut Frame, s: &crate::flight::Sample, to_tip: f64, to_tail: f64, field_scale: f64, bx: [i32; 4]) {
    let [x0, y0, x1, y1] = bx;
    f.fill_rect(x0, y0, x1, y1, c::BLACK);
    f.rect(x0, y0, x1, y1, c::CYAN);
    let scale = 60.0;
    f.text(x0 + 6, y0 + 4, &format!("ZOOM x{:.0}", scale / field_scale), c::CYAN, 1);
    let (cx, cy) = (((x0 + x1) / 2) as f64, (y0 + 70) as f64);
    f.dashed(x0 + 4, cy as i32, x1 - 4, cy as i32, c::DARK_GREY, (2, 3));
    let th = s.theta_deg.to_radians();
    javelin(f, (cx, cy), th, (to_tip, to_tail), scale, c::WHITE);
    let g = s.gamma_deg.to_radians();
    let len = 80.0;
    arrow(f, cx, cy, cx + len * g.cos(), cy - len * g.sin(), c::YELLOW);
    let pa = s.psi_a_deg.to_radians();
    if (pa - g).abs() > 1e-3 {
        f.dashed(cx as i32, cy as i32, (cx + len * pa.cos()) as i32, (cy - len * pa.sin()) as i32, c::CYAN, (3, 2));
    }
    f.arc(cx as i32, cy as i32, 50.0, pa, th, c::MAGENTA);
    f.arc(cx as i32, cy as i32, 51.0, pa, th, c::MAGENTA);
    f.arc(cx as i32, cy as i32, 24.0, 0.0, th, c::GREEN);
    let rows = [
        (format!("theta {:6.1}", s.theta_deg), c::GREEN),
        (format!("gamma {:6.1}", s.gamma_deg), c::YELLOW),
        (format!("alpha {:6.1}", s.alpha_deg), c::MAGENTA),
    ];
    for (i, (t, col)) in rows.iter().enumerate() {
        f.text(x0 + 6, y1 - 38 + 12 * i as i32, t, *col, 1);
    }
    f.text(x0 + 118, y1 - 38, "VK ->", c::YELLOW, 1);
    f.text(x0 + 118, y1 - 26, "air - -", c::CYAN, 1);
    f.text(x0 + 118, y1 - 14, "deg", c::GREY, 1);
}
