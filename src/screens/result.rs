//! The post-flight summary (the paper's Figure 2) and the options that follow a flight.

use super::draw::{Stroke, footer, header, javelin};
use super::flightview::field_for;
use super::{
    Command, CompareScreen, Event, FlightScreen, GraphScreen, Key, MapScreen, OptimiserScreen, Screen, Session,
};
use crate::fb::{Frame, W, colour as c};
use crate::flight::End;

/// The summary of the last flight.
#[derive(Default)]
pub struct ResultScreen;

impl ResultScreen {
    /// A new summary.
    pub fn new() -> ResultScreen {
        ResultScreen
    }
}

/// The options, as (key, label).
pub const OPTIONS: [(char, &str); 10] = [
    ('1', "dump screen, colour"),
    ('2', "dump screen, B&W"),
    ('3', "re-run in real time"),
    ('4', "new release data"),
    ('5', "optimum release"),
    ('6', "graphs"),
    ('7', "range map"),
    ('8', "compare javelins"),
    ('9', "spread of range"),
    ('Q', "quit"),
];

impl Screen for ResultScreen {
    fn id(&self) -> super::ScreenId {
        super::ScreenId::Result
    }

    fn event(&mut self, _s: &mut Session, ev: Event) -> Command {
        match ev {
            Event::Char('1') => Command::Dump { bw: false },
            Event::Char('2') => Command::Dump { bw: true },
            Event::Char('3') => Command::Replace(Box::new(FlightScreen::new())),
            Event::Char('4') => Command::EditRelease,
            Event::Key(Key::Escape) => Command::Pop,
            Event::Char('5') => Command::Push(Box::new(OptimiserScreen::new())),
            Event::Char('6') => Command::Push(Box::new(GraphScreen::new(0))),
            Event::Char('7') => Command::Push(Box::new(MapScreen::new())),
            Event::Char('8') => Command::Push(Box::new(CompareScreen::new())),
            Event::Char('9') => Command::Push(Box::new(super::SpreadScreen::new())),
            Event::Char('q' | 'Q') => Command::Quit,
            _ => Command::None,
        }
    }

    fn draw(&self, s: &Session, f: &mut Frame) {
        let m = s.model().javelin();
        header(f, "POST-FLIGHT SUMMARY", &m.name);
        let Some(flight) = s.flight() else {
            f.text(20, 40, "No flight yet.", c::RED, 1);
            return;
        };
        let sm = &flight.summary;
        let r = &flight.release;
        let field = field_for(flight, s.measured.as_ref(), [0, 150, 640, 330]);
        field.draw(f);
        if let Some(m) = &s.measured {
            super::flightview::mark_measured(f, &field, m);
        }
        field.trace(f, flight, sm.flight_time_s, c::YELLOW, Stroke::Solid);
        if let Some(last) = flight.samples.last() {
            let (px, py) = field.at(last.x_m, last.z_m);
            javelin(
                f,
                (px, py),
                last.theta_deg.to_radians(),
                (m.cg_to_tip_m(), m.cg_to_tail_m()),
                field.scale,
                c::WHITE,
            );
        }
        let (lx, ly) = field.at(sm.range_m, 0.0);
        f.line(lx as i32, ly as i32 - 10, lx as i32, ly as i32 + 5, c::RED);
        let (ax, ay) = field.at(sm.apex_x_m, sm.apex_m);
        f.dashed(ax as i32, ay as i32, ax as i32, field.ground_y as i32, c::DARK_GREY, (2, 3));
        f.text(ax as i32 + 4, ay as i32 - 10, &format!("apex {:.1} m", sm.apex_m), c::GREY, 1);

        distance_block(f, s, sm);
        let speed = if r.speed_kind == crate::flight::SpeedKind::Nominal {
            format!("VN {:.2} m/s (VK(0) {:.2})", r.speed_mps, sm.release_speed_mps)
        } else {
            format!("VK(0) {:.2} m/s", sm.release_speed_mps)
        };
        let rel = [
            speed,
            format!("psi(0) {:.1} deg", r.angle_deg),
            format!("alpha_K(0) {:.1} deg", r.attack_deg),
            format!("q(0) {:.1} deg/s", r.pitch_rate_dps),
            format!("z(0) {:.2} m", r.height_m),
            format!("wind {:+.1} m/s", r.wind_mps),
        ];
        f.text(340, 26, "RELEASE", c::WHITE, 1);
        for (i, t) in rel.iter().enumerate() {
            f.text(340, 40 + 11 * i as i32, t, c::CYAN, 1);
        }
        if sm.clamped_steps > 0 {
            f.text(340, 112, &format!("alpha beyond the table: {} steps", sm.clamped_steps), c::RED, 1);
        }
        if let Some(m) = &s.measured {
            let official = sm.range_m - m.behind_line_m;
            f.text(
                340,
                124,
                &format!("measured {:.2} m official ({:+.2} m)", m.distance_m, m.distance_m - official),
                c::GREEN,
                1,
            );
            f.text(340, 135, &format!("range {:.2} m (release {:.2} m back)", sm.range_m, m.behind_line_m), c::GREY, 1);
        } else if let Some(p) = s.previous() {
            let d = sm.range_m - p.summary.range_m;
            f.text(340, 124, &format!("previous flight {:.2} m ({:+.2} m)", p.summary.range_m, d), c::GREY, 1);
        }
        // The options.
        f.fill_rect(0, 344, W as i32 - 1, 346, c::BLUE);
        f.text(16, 356, "OPTIONS", c::YELLOW, 1);
        for (i, (k, label)) in OPTIONS.iter().enumerate() {
            let (col, row) = (i % 3, i / 3);
            let x = 16 + 208 * col as i32;
            let y = 374 + 26 * row as i32;
            f.text(x, y, &format!("{k}"), c::FLASH, 2);
            f.text(x + 22, y + 4, label, c::WHITE, 1);
        }
        footer(f, "1-9 choose   Q quit   F9 / F10 dump from any screen");
    }
}

/// The distance (the simulated official distance for a measured throw), which end landed first, and the
/// landing's numbers.
fn distance_block(f: &mut Frame, s: &Session, sm: &crate::flight::Summary) {
    // A measured throw is compared as the tape measures it: the official distance, from the foul line.
    match &s.measured {
        Some(m) => {
            f.text(16, 26, "SIMULATED OFFICIAL DISTANCE", c::WHITE, 1);
            f.text(16, 40, &format!("{:.2} m", sm.range_m - m.behind_line_m), c::YELLOW, 3);
        }
        None => {
            f.text(16, 26, "DISTANCE THROWN", c::WHITE, 1);
            f.text(16, 40, &format!("{:.2} m", sm.range_m), c::YELLOW, 3);
        }
    }
    let (verdict, col) = match sm.first_contact {
        End::Tip => ("tip first: a valid throw", c::GREEN),
        End::Tail => ("tail first: FLAT LANDING (foul)", c::RED),
    };
    f.text(16, 72, verdict, col, 1);
    let rows = [
        ("landing angle theta", format!("{:.1} deg", sm.landing_theta_deg)),
        ("path angle gamma", format!("{:.1} deg", sm.landing_gamma_deg)),
        ("angle of attack alpha", format!("{:.1} deg", sm.landing_alpha_deg)),
        ("flight time", format!("{:.2} s", sm.flight_time_s)),
        ("apex height", format!("{:.2} m", sm.apex_m)),
    ];
    for (i, (k, v)) in rows.iter().enumerate() {
        f.text(16, 88 + 11 * i as i32, k, c::GREY, 1);
        f.text_right(300, 88 + 11 * i as i32, v, c::WHITE);
    }
}
