//! The graphs: the paper's "5-point, colour coded" plots of the last flight, with the previous flight
//! overlaid (dashed) when there is one.

use super::draw::{Curve, Stroke, footer, header, plot};
use super::{Command, Event, Key, Screen, Session};
use crate::fb::{Colour, Frame, colour as c};
use crate::flight::{Col, Flight, SAMPLE_COLUMNS};

/// A named graph: its title, x column and the y columns with their colours.
pub struct GraphDef {
    /// Short name for `shot --graph`.
    pub key: &'static str,
    /// Title.
    pub title: &'static str,
    /// Label of the y axis.
    pub y_label: &'static str,
    /// The x column.
    pub x: Col,
    /// The y columns.
    pub ys: &'static [Col],
}

/// The fixed graphs; the last screen is the "any variable" graph.
pub const GRAPHS: [GraphDef; 6] = [
    GraphDef {
        key: "forces",
        title: "LIFT, DRAG AND PITCHING MOMENT",
        y_label: "N, N m",
        x: Col::T,
        ys: &[Col::L, Col::D, Col::M],
    },
    GraphDef { key: "pitch-rate", title: "PITCH RATE", y_label: "q (deg/s)", x: Col::T, ys: &[Col::Q] },
    GraphDef { key: "speed", title: "AIR SPEED AND EARTH SPEED", y_label: "m/s", x: Col::T, ys: &[Col::V, Col::VK] },
    GraphDef {
        key: "angles",
        title: "ANGLES THETA, GAMMA, ALPHA",
        y_label: "deg",
        x: Col::T,
        ys: &[Col::Theta, Col::Gamma, Col::Alpha],
    },
    GraphDef { key: "height", title: "HEIGHT AGAINST DISTANCE", y_label: "z (m)", x: Col::X, ys: &[Col::Z] },
    GraphDef {
        key: "coefficients",
        title: "AERODYNAMIC COEFFICIENTS",
        y_label: "CL, CD, CM",
        x: Col::T,
        ys: &[Col::CL, Col::CD, Col::CM],
    },
];

const COLOURS: [Colour; 5] = [c::RED, c::GREEN, c::YELLOW, c::CYAN, c::MAGENTA];

fn points(f: &Flight, x: Col, y: Col) -> Vec<(f64, f64)> {
    f.samples.iter().map(|s| (x.of(s), y.of(s))).collect()
}

/// The graphs screen: one of [`GRAPHS`], or index 6: any variable against time or distance.
pub struct GraphScreen {
    index: usize,
    /// For the "any variable" graph: the column (index into SAMPLE_COLUMNS, from 1) and the x (t or x).
    any_column: usize,
    any_against_x: bool,
    overlay: bool,
    /// Other flights to overlay, with their names (an athlete's measured throws), instead of the previous.
    extra: Vec<(String, Flight)>,
}

/// The most flights overlaid at once (the key must fit in the plot).
pub const MAX_OVERLAID: usize = 10;

impl GraphScreen {
    /// Graph number `index` (0 to 6).
    pub fn new(index: usize) -> GraphScreen {
        GraphScreen {
            index: index.min(GRAPHS.len()),
            any_column: 3,
            any_against_x: false,
            overlay: true,
            extra: Vec::new(),
        }
    }

    /// Height against distance with these flights overlaid (at most `MAX_OVERLAID`), each in its colour:
    /// an athlete's throws. The other graphs show the first variable of each.
    pub fn with_flights(mut flights: Vec<(String, Flight)>) -> GraphScreen {
        flights.truncate(MAX_OVERLAID);
        GraphScreen { extra: flights, ..GraphScreen::new(4) }
    }

    /// A graph by its key (`forces`, `pitch-rate`, ... or `any:COLUMN[:x]`).
    pub fn by_key(key: &str) -> Option<GraphScreen> {
        if let Some(i) = GRAPHS.iter().position(|g| g.key == key) {
            return Some(GraphScreen::new(i));
        }
        let rest = key.strip_prefix("any:")?;
        let (name, against_x) = match rest.strip_suffix(":x") {
            Some(n) => (n, true),
            None => (rest, false),
        };
        let col = Col::by_name(name).map(|c| c as usize).filter(|&i| i > 0)?;
        Some(GraphScreen { any_column: col, any_against_x: against_x, ..GraphScreen::new(GRAPHS.len()) })
    }
}

/// Colours of overlaid flights, in order.
const OVERLAY_COLOURS: [Colour; MAX_OVERLAID] =
    [c::YELLOW, c::CYAN, c::MAGENTA, c::GREEN, c::RED, c::WHITE, c::BLUE, c::GREY, c::FLASH_RED_CYAN, c::DARK_GREY];

impl GraphScreen {
    /// The graph's title, y label, x column and y columns.
    fn what(&self) -> (String, String, Col, Vec<Col>) {
        match GRAPHS.get(self.index) {
            Some(g) => (g.title.into(), g.y_label.into(), g.x, g.ys.to_vec()),
            None => {
                let col = Col::ALL[self.any_column.min(Col::ALL.len() - 1)];
                let (name, unit) = (col.name(), col.unit());
                let x = if self.any_against_x { Col::X } else { Col::T };
                let label = if unit.is_empty() { name.to_string() } else { format!("{name} ({unit})") };
                (
                    format!("{} AGAINST {}", name.to_uppercase(), if x == Col::T { "TIME" } else { "DISTANCE" }),
                    label,
                    x,
                    vec![col],
                )
            }
        }
    }

    fn draw_extra(&self, s: &Session, f: &mut Frame) {
        let (title, y_label, x, ys) = self.what();
        header(f, &format!("GRAPH {}: {title}", self.index + 1), &format!("{} throws", self.extra.len()));
        let y = ys[0];
        let data: Vec<Vec<(f64, f64)>> = self.extra.iter().map(|(_, fl)| points(fl, x, y)).collect();
        let curves: Vec<Curve<'_>> = self
            .extra
            .iter()
            .zip(&data)
            .enumerate()
            .map(|(i, ((name, _), pts))| Curve {
                name: name.clone(),
                colour: OVERLAY_COLOURS[i],
                points: pts,
                stroke: Stroke::Solid,
            })
            .collect();
        let x_label = if x == Col::T { "time t (s)" } else { "distance x (m)" };
        plot(f, [72, 44, 616, 420], x_label, &y_label, &curves);
        f.text(
            12,
            452,
            &format!("{} of each measured throw, flown by the model ({})", y.name(), s.model().javelin().name),
            c::GREY,
            1,
        );
        let names: Vec<String> = (1..=7).map(|i| i.to_string()).collect();
        f.text(12, 468, &format!("graphs {}", names.join(" ")), c::WHITE, 1);
        let hi = 12 + 8 * (7 + 2 * self.index as i32);
        f.text(hi, 468, &names[self.index], c::FLASH, 1);
        footer(f, "Left/Right or 1-7 graph   Esc back to the throws");
    }
}

impl Screen for GraphScreen {
    fn id(&self) -> super::ScreenId {
        super::ScreenId::Graph
    }

    fn event(&mut self, _s: &mut Session, ev: Event) -> Command {
        let n = GRAPHS.len() + 1;
        match ev {
            Event::Key(Key::Right | Key::Tab) => self.index = (self.index + 1) % n,
            Event::Key(Key::Left) => self.index = (self.index + n - 1) % n,
            Event::Char(d @ '1'..='7') => self.index = d as usize - '1' as usize,
            Event::Char('o' | 'O') => self.overlay = !self.overlay,
            Event::Key(Key::Up) if self.index == GRAPHS.len() => {
                self.any_column = if self.any_column <= 1 { SAMPLE_COLUMNS.len() - 1 } else { self.any_column - 1 }
            }
            Event::Key(Key::Down) if self.index == GRAPHS.len() => {
                self.any_column = if self.any_column + 1 >= SAMPLE_COLUMNS.len() { 1 } else { self.any_column + 1 }
            }
            Event::Char('x' | 'X') if self.index == GRAPHS.len() => self.any_against_x = !self.any_against_x,
            Event::Key(Key::Escape) | Event::Char('q' | 'Q') => return Command::Pop,
            _ => {}
        }
        Command::None
    }

    fn draw(&self, s: &Session, f: &mut Frame) {
        if !self.extra.is_empty() {
            return self.draw_extra(s, f);
        }
        let Some(flight) = s.flight() else {
            header(f, "GRAPHS", "");
            f.text(20, 40, "No flight yet.", c::RED, 1);
            return;
        };
        let (title, y_label, x, ys) = self.what();
        header(f, &format!("GRAPH {}: {title}", self.index + 1), &s.model().javelin().name);
        let data: Vec<Vec<(f64, f64)>> = ys.iter().map(|y| points(flight, x, *y)).collect();
        let prev: Vec<Vec<(f64, f64)>> = match (s.previous(), self.overlay) {
            (Some(p), true) => ys.iter().map(|y| points(p, x, *y)).collect(),
            _ => Vec::new(),
        };
        let mut curves: Vec<Curve<'_>> = Vec::new();
        for (i, (y, pts)) in ys.iter().zip(&data).enumerate() {
            let (n, unit) = (y.name(), y.unit());
            let name = if unit.is_empty() { n.to_string() } else { format!("{n} ({unit})") };
            curves.push(Curve { name, colour: COLOURS[i % 5], points: pts, stroke: Stroke::Solid });
        }
        for (i, (y, pts)) in ys.iter().zip(&prev).enumerate() {
            curves.push(Curve {
                name: format!("{} previous", y.name()),
                colour: COLOURS[i % 5],
                points: pts,
                stroke: Stroke::Dashed,
            });
        }
        let x_label = if x == Col::T { "time t (s)" } else { "distance x (m)" };
        plot(f, [72, 44, 616, 420], x_label, &y_label, &curves);
        let r = &flight.release;
        f.text(
            12,
            452,
            &format!(
                "VN {:.1} psi(0) {:.1} alpha_K(0) {:.1} q(0) {:.1} z(0) {:.2} Vw {:+.1}  R {:.2} m",
                r.speed_mps,
                r.angle_deg,
                r.attack_deg,
                r.pitch_rate_dps,
                r.height_m,
                r.wind_mps,
                flight.summary.range_m
            ),
            c::GREY,
            1,
        );
        let names: Vec<String> = (1..=7).map(|i| i.to_string()).collect();
        f.text(12, 468, &format!("graphs {}", names.join(" ")), c::WHITE, 1);
        let hi = 12 + 8 * (7 + 2 * self.index as i32);
        f.text(hi, 468, &names[self.index], c::FLASH, 1);
        let keys = if self.index == GRAPHS.len() {
            "Left/Right graph  Up/Down variable  X against t or x  O overlay  Esc back"
        } else {
            "Left/Right or 1-7 graph   O overlay previous flight   Esc back"
        };
        footer(f, keys);
    }
}
