//! HELP for each input (plain words, the science, typical values, the diagram) and the sets of realistic
//! inputs, all from `help/`.

use super::draw::{footer, header, paragraph, release_diagram};
use super::{Command, Event, Key, Screen, Session};
use crate::fb::{Frame, W, colour as c};
use crate::inputs::{self, Var};

/// HELP for one input.
pub struct HelpScreen {
    var: Var,
}

impl HelpScreen {
    /// HELP on `var`.
    pub fn new(var: Var) -> HelpScreen {
        HelpScreen { var }
    }
}

impl Screen for HelpScreen {
    fn id(&self) -> super::ScreenId {
        super::ScreenId::Help
    }

    fn event(&mut self, _s: &mut Session, ev: Event) -> Command {
        let i = Var::ALL.iter().position(|v| *v == self.var).unwrap_or(0);
        match ev {
            Event::Key(Key::Right | Key::Tab | Key::Down) => self.var = Var::ALL[(i + 1) % 6],
            Event::Key(Key::Left | Key::Up) => self.var = Var::ALL[(i + 5) % 6],
            Event::Char('p' | 'P') => return Command::Replace(Box::new(PresetScreen::new())),
            Event::Key(Key::Escape | Key::Enter) | Event::Char('q' | 'Q' | ' ') => return Command::Pop,
            _ => {}
        }
        Command::None
    }

    fn draw(&self, s: &Session, f: &mut Frame) {
        let sp = self.var.spec();
        header(f, &format!("HELP: {} {}", sp.name.to_uppercase(), sp.symbol), &format!("unit: {}", sp.unit));
        f.text(12, 26, "In plain words", c::YELLOW, 1);
        let y = paragraph(f, 12, 40, 48, &sp.plain, c::WHITE);
        f.text(12, y + 8, "The science", c::YELLOW, 1);
        let y = paragraph(f, 12, y + 22, 48, &sp.science, c::CYAN);
        f.text(12, y + 8, "Typical values", c::YELLOW, 1);
        let y = paragraph(f, 12, y + 22, 48, &sp.typical, c::WHITE);
        f.text(12, y + 8, "Ranges", c::YELLOW, 1);
        f.text(12, y + 22, &format!("usual {} to {} {}", sp.usual[0], sp.usual[1], sp.unit), c::WHITE, 1);
        f.text(12, y + 32, "(a caution outside)", c::GREY, 1);
        f.text(12, y + 44, &format!("limits {}", sp.limits_text()), c::WHITE, 1);
        f.text(12, y + 54, "(refused outside)", c::GREY, 1);
        let j = s.model().javelin();
        release_diagram(f, &s.release, j.cg_to_tip_m(), j.cg_to_tail_m(), Some(self.var), [404, 24, W as i32 - 6, 250]);
        f.text(410, 258, &format!("{} flashes above", sp.symbol), c::FLASH, 1);
        // The other inputs, for orientation.
        f.text(410, 280, "All inputs (Left/Right):", c::WHITE, 1);
        for (i, v) in Var::ALL.iter().enumerate() {
            let col = if *v == self.var { c::FLASH } else { c::GREY };
            let vs = v.spec();
            f.text(418, 294 + 12 * i as i32, &format!("{:<10} {}", vs.symbol, vs.name.to_lowercase()), col, 1);
        }
        f.text(410, 380, "Realistic input sets: P", c::WHITE, 1);
        footer(f, "Left/Right other inputs   P realistic inputs   Esc back");
    }
}

/// The sets of realistic inputs to choose from.
pub struct PresetScreen {
    index: usize,
}

impl PresetScreen {
    /// The list, first entry selected.
    pub fn new() -> PresetScreen {
        PresetScreen { index: 0 }
    }
}

impl Default for PresetScreen {
    fn default() -> Self {
        PresetScreen::new()
    }
}

impl Screen for PresetScreen {
    fn id(&self) -> super::ScreenId {
        super::ScreenId::Presets
    }

    fn event(&mut self, s: &mut Session, ev: Event) -> Command {
        let n = inputs::presets().len();
        match ev {
            Event::Key(Key::Up) => self.index = (self.index + n - 1) % n,
            Event::Key(Key::Down) => self.index = (self.index + 1) % n,
            Event::Key(Key::Enter) => {
                let p = &inputs::presets()[self.index];
                s.release = p.release();
                if !s.select_bundled(&p.model) {
                    s.say_problem(format!("The set's javelin '{}' is not a bundled one", p.model));
                }
                s.say_done(format!("Using '{}'", p.name));
                return Command::Pop;
            }
            Event::Key(Key::Escape) | Event::Char('q' | 'Q') => return Command::Pop,
            _ => {}
        }
        Command::None
    }

    fn draw(&self, _s: &Session, f: &mut Frame) {
        header(f, "SETS OF REALISTIC INPUTS", "a guide to typical throws");
        f.text(12, 28, "name                    VN    psi(0) alpha_K(0) q(0)   z(0)  Vw", c::YELLOW, 1);
        f.text(12, 38, "                        m/s   deg    deg        deg/s  m     m/s", c::GREY, 1);
        for (i, p) in inputs::presets().iter().enumerate() {
            let y = 58 + 46 * i as i32;
            let sel = i == self.index;
            if sel {
                f.fill_rect(6, y - 4, W as i32 - 6, y + 34, c::BLUE);
            }
            let row = format!(
                "{:<22} {:>5.1} {:>6.1} {:>7.1} {:>9.1} {:>6.2} {:>5.1}",
                p.name, p.speed_mps, p.angle_deg, p.attack_deg, p.pitch_rate_dps, p.height_m, p.wind_mps
            );
            f.text(12, y, &row, if sel { c::YELLOW } else { c::WHITE }, 1);
            // On the blue bar of the selected set, white: grey on blue reads at 2.9:1 only.
            let note = if sel { c::WHITE } else { c::GREY };
            f.text(20, y + 11, &p.note, note, 1);
            f.text(20, y + 22, &format!("javelin: {}", p.model), note, 1);
        }
        footer(f, "Up/Down choose   Enter use this set   Esc back");
    }
}
