//! One release, several javelins: trajectories overlaid and ranges side by side.

use super::draw::{Field, Stroke, footer, header};
use super::{Command, Event, Key, Screen, Session};
use crate::fb::{Colour, Frame, colour as c};
use crate::flight::{Flight, Release, Settings, simulate};

/// A colour a javelin: every ink that reads on black (docs/workshop.md), so that the seven bundled javelins
/// each have their own.
const COLOURS: [Colour; SHOWN] = [c::YELLOW, c::CYAN, c::MAGENTA, c::GREEN, c::WHITE, c::RED, c::GREY];

/// The name column's width in characters.
const NAME: usize = 40;

/// How many javelins the screen shows: a row each above the field, legibly.
const SHOWN: usize = 7;

/// One javelin's name and its flight (or why it could not fly).
type Entry = (String, Result<Flight, crate::flight::FlightError>);

/// The compare screen: every javelin of the session with the session's release, up to `SHOWN`; of more,
/// the chosen one and those after it in the title screen's list, the screen saying how many of how many.
#[derive(Default)]
pub struct CompareScreen {
    /// The flights, and the release, number of javelins and chosen one they were flown for.
    flights: Option<((Release, usize, usize), Vec<Entry>)>,
}

/// The javelins shown of `n`, `chosen` the title screen's choice: all of them when they fit, else the chosen
/// one and the next in the list (round to the start), in the list's order.
fn shown(n: usize, chosen: usize) -> Vec<usize> {
    if n <= SHOWN {
        return (0..n).collect();
    }
    let mut k: Vec<usize> = (0..SHOWN).map(|i| (chosen + i) % n).collect();
    k.sort_unstable();
    k
}

impl CompareScreen {
    /// A new comparison.
    pub fn new() -> CompareScreen {
        CompareScreen::default()
    }
}

impl Screen for CompareScreen {
    fn id(&self) -> super::ScreenId {
        super::ScreenId::Compare
    }

    fn event(&mut self, _s: &mut Session, ev: Event) -> Command {
        match ev {
            Event::Key(Key::Escape | Key::Enter) | Event::Char('q' | 'Q') => Command::Pop,
            Event::Char('e' | 'E') => Command::Push(Box::new(super::EvaluateScreen::new())),
            _ => Command::None,
        }
    }

    fn update(&mut self, s: &mut Session, _dt_s: f64) -> Command {
        // Flown once for the release shown, not on every frame.
        let key = (s.release, s.models.len(), s.model_index);
        if self.flights.as_ref().is_none_or(|(k, _)| *k != key) {
            let flights = shown(s.models.len(), s.model_index)
                .into_iter()
                .map(|k| &s.models[k])
                .map(|m| {
                    let r = simulate(&**m, &s.release, &s.env, &Settings::default());
                    (m.javelin().name.clone(), r)
                })
                .collect();
            self.flights = Some((key, flights));
        }
        Command::None
    }

    fn draw(&self, s: &Session, f: &mut Frame) {
        header(f, "COMPARE JAVELINS", "the same release for each");
        let Some((_, flights)) = &self.flights else { return };
        let ok = flights.iter().filter_map(|(_, r)| r.as_ref().ok());
        let x_max = ok.clone().map(|f| f.summary.range_m).fold(20.0, f64::max);
        let z_max = ok.map(|f| f.summary.apex_m).fold(5.0, f64::max);
        let more = s.models.len() > flights.len();
        let field = Field::fit(x_max, z_max + 2.0, [0, if more { 160 } else { 150 }, 640, 490]);
        field.draw(f);
        let r = &s.release;
        f.text(
            12,
            24,
            &format!(
                "VN {:.1} m/s  psi(0) {:.1}  alpha_K(0) {:.1}  q(0) {:.1}  z(0) {:.2}  Vw {:+.1}",
                r.speed_mps, r.angle_deg, r.attack_deg, r.pitch_rate_dps, r.height_m, r.wind_mps
            ),
            c::WHITE,
            1,
        );
        f.text(12, 42, "javelin                                     range    landing  time   apex", c::GREY, 1);
        for (i, (name, res)) in flights.iter().enumerate() {
            let col = COLOURS[i % COLOURS.len()];
            let y = 56 + 13 * i as i32;
            f.fill_rect(12, y + 2, 24, y + 5, col);
            // A name longer than its column ends in "..." (the bundled profiles' differ near their ends).
            let short: String = if name.chars().count() > NAME {
                name.chars().take(NAME - 3).chain("...".chars()).collect()
            } else {
                name.clone()
            };
            match res {
                Ok(fl) => {
                    let sm = &fl.summary;
                    f.text(
                        30,
                        y,
                        &format!(
                            "{short:<NAME$} {:>7.2} m  {:<5}  {:>4.2} s {:>5.1} m",
                            sm.range_m,
                            sm.first_contact.as_str(),
                            sm.flight_time_s,
                            sm.apex_m
                        ),
                        col,
                        1,
                    );
                    field.trace(f, fl, sm.flight_time_s, col, Stroke::Solid);
                    let (lx, ly) = field.at(sm.range_m, 0.0);
                    f.line(lx as i32, ly as i32 - 6, lx as i32, ly as i32 + 4, col);
                }
                Err(e) => f.text(
                    30,
                    y,
                    &format!("{short:<NAME$} {}", e.to_string().chars().take(34).collect::<String>()),
                    c::RED,
                    1,
                ),
            }
        }
        if more {
            let n = flights.len();
            let note = format!(
                "{n} of {} shown: the chosen javelin and the next {} (choose on the title",
                s.models.len(),
                n - 1
            );
            f.text(12, 56 + 13 * n as i32 + 2, &format!("{note} screen)"), c::GREY, 1);
        }
        footer(f, "E evaluate the chosen javelin against another, thrower by thrower   Esc back");
    }
}
