//! The DESIGN screen (docs/design.md): a javelin's profile drawn to scale with its CG and its centres of
//! pressure at 5 and 30 deg, the key numbers and the rules; a station chosen with Up/Down takes a new
//! diameter typed in mm and Enter, and everything is computed again from the outline; F flies the design.
//!
//! The screen is exact about what it makes: a diameter is taken as typed or refused with the reason (never a
//! string with characters dropped), an edit is taken only when the design is one a profile file could hold
//! (the file's own checks decide), and F flies the model on the screen, whose identity is its outline and
//! mass (two designs are never taken for one another).

use super::draw::{footer, header, wrap};
use super::{Command, Event, Key, Screen, Session};
use crate::aero::ModelSource;
use crate::fb::{Frame, W, colour as c};
use crate::profile::{CALIBRATED, CALIBRATION_SPEED_MPS, DragTerms, KeyNumbers, Profile, Stability};
use crate::text::{num, printable};
use std::sync::Arc;

/// The largest diameter a station takes, mm: a profile file's limit (docs/design.md), so that what the
/// screen makes is what a file could hold.
const MAX_DIAMETER_MM: f64 = 50.0;
/// The most characters a typed diameter may have (a diameter in mm needs a handful).
const MAX_TYPED: usize = 16;
/// What the DESIGN screen appends to the name of a javelin it has edited.
const DESIGN_MARK: &str = " (design)";

/// Why the DESIGN screen cannot open on the session's javelin.
#[derive(Debug, Clone, PartialEq)]
pub enum NoDesign {
    /// The javelin is a table (its name), not computed from a profile.
    Table(String),
    /// The javelin was computed from a profile whose text does not read back (its name, and why).
    Unreadable(String, String),
}

impl std::fmt::Display for NoDesign {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NoDesign::Table(name) => write!(f, "{} is a table", printable(name)),
            NoDesign::Unreadable(name, why) => {
                write!(f, "the profile of {} does not read back ({})", printable(name), printable(why))
            }
        }
    }
}

/// What the screen's outline computes to.
struct Computed {
    /// The model F flies: the one whose numbers are on the screen.
    model: crate::catalog::Model,
    key: KeyNumbers,
    stability: Stability,
    drag: DragTerms,
    broken: Vec<String>,
}

/// The design screen: the profile being edited and what it computes to.
pub struct DesignScreen {
    profile: Profile,
    computed: Computed,
    station: usize,
    typed: String,
    /// A character was refused for length: what is typed is not what was meant, and Enter takes nothing.
    overlong: bool,
}

impl DesignScreen {
    /// The design screen of `profile`, its largest-diameter station chosen.
    pub fn new(profile: Profile) -> DesignScreen {
        let station =
            profile.stations.iter().enumerate().max_by(|a, b| a.1[1].total_cmp(&b.1[1])).map_or(0, |(i, _)| i);
        let computed = computed(&profile);
        DesignScreen { computed, profile, station, typed: String::new(), overlong: false }
    }

    /// The design screen of the session's javelin, when it was computed from a profile; why not otherwise.
    pub fn of(s: &Session) -> Result<DesignScreen, NoDesign> {
        let name = || s.model().javelin().name.clone();
        let text = s.model().profile_text().ok_or_else(|| NoDesign::Table(name()))?;
        let p = Profile::from_toml(text, "the profile").map_err(|e| NoDesign::Unreadable(name(), first_problem(&e)))?;
        Ok(DesignScreen::new(p))
    }

    /// The diameter typed, in mm, set at the chosen station: taken as typed, or refused with the reason (and
    /// the outline left as it was).
    fn enter(&mut self, s: &mut Session) {
        let typed = std::mem::take(&mut self.typed);
        if std::mem::take(&mut self.overlong) {
            return s.say_problem(format!(
                "'{}...' was longer than a diameter in mm ({MAX_TYPED} characters at most): not taken; type it again",
                printable(&typed)
            ));
        }
        let shown = printable(typed.trim()).into_owned();
        let mm = match diameter_mm(&typed) {
            Ok(mm) => mm,
            Err(why) => return s.say_problem(why.to_string()),
        };
        let x = self.profile.stations[self.station][0];
        let mut edited = self.profile.clone();
        edited.stations[self.station][1] = mm / 1000.0;
        if !edited.name.ends_with(DESIGN_MARK)
            && edited.name.chars().count() + DESIGN_MARK.len() <= crate::text::MAX_TEXT_CHARS
        {
            edited.name += DESIGN_MARK;
        }
        // The design must be one a profile file could hold: the file's own checks, on what it would write.
        if let Err(e) = Profile::from_toml(&edited.to_toml(), "the design") {
            return s.say_problem(format!(
                "{shown} mm at {} m not taken: the design would not be a profile ({}); the outline is as it was",
                num(x),
                first_problem(&e)
            ));
        }
        self.profile = edited;
        self.computed = computed(&self.profile);
        s.say_done(format!("the station {x:.3} m from the tip is {} mm: computed again", num(mm)));
    }

    /// A character typed: part of the diameter being typed (every character is kept, so that what Enter
    /// reads is what was typed); past [`MAX_TYPED`] the entry is marked too long, and Enter refuses it whole.
    fn type_char(&mut self, s: &mut Session, ch: char) {
        if self.overlong || self.typed.chars().count() >= MAX_TYPED {
            self.overlong = true;
            s.say_problem(format!(
                "longer than a diameter in mm ({MAX_TYPED} characters at most): Enter takes nothing; Backspace or \
                    Esc to type it again"
            ));
            return;
        }
        self.typed.push(ch);
    }

    /// Backspace: one character off, or the whole of an entry that was too long.
    fn backspace(&mut self) {
        if std::mem::take(&mut self.overlong) {
            self.typed.clear();
        } else {
            self.typed.pop();
        }
    }
}

/// Why a diameter typed is not taken.
#[derive(Debug, Clone, PartialEq)]
enum Entry {
    /// Nothing was typed.
    Empty,
    /// It does not read as a number.
    NotANumber(String),
    /// It reads as infinity or NaN.
    NotFinite(String),
    /// A number outside a profile file's diameters.
    OutOfRange(String),
}

impl std::fmt::Display for Entry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Entry::Empty => write!(f, "nothing typed: type the new diameter in mm (for example 28.5), then Enter"),
            Entry::NotANumber(s) => write!(f, "'{s}' is not a diameter: type it in mm, for example 28.5, then Enter"),
            Entry::NotFinite(s) => {
                write!(f, "'{s}' is not a finite number: a station's diameter is 0 to {MAX_DIAMETER_MM} mm")
            }
            Entry::OutOfRange(s) => write!(
                f,
                "{s} mm is outside 0 to {MAX_DIAMETER_MM} mm, a station's diameter in a profile file: not taken"
            ),
        }
    }
}

/// The diameter typed, mm, as typed: a finite number from 0 to [`MAX_DIAMETER_MM`], or the reason it is not.
fn diameter_mm(typed: &str) -> Result<f64, Entry> {
    let t = typed.trim();
    let shown = printable(t).into_owned();
    if t.is_empty() {
        return Err(Entry::Empty);
    }
    let Ok(mm) = t.parse::<f64>() else {
        return Err(Entry::NotANumber(shown));
    };
    if !mm.is_finite() {
        return Err(Entry::NotFinite(shown));
    }
    if !(0.0..=MAX_DIAMETER_MM).contains(&mm) {
        return Err(Entry::OutOfRange(shown));
    }
    // -0 is 0.
    Ok(if mm == 0.0 { 0.0 } else { mm })
}

/// The first problem of a profile's checks, without the file and line (the screen has no file).
fn first_problem(e: &crate::table::DataErrors) -> String {
    e.0.first().map_or_else(|| e.to_string(), |p| format!("{}: {}", p.field, p.kind))
}

/// What the screen shows of `p`: its table (the model F flies), its key numbers and the rules it breaks.
fn computed(p: &Profile) -> Computed {
    // The model's identity is the design itself (every number of the outline and the mass, exactly): the
    // session keeps the models it has flown by their source, so two designs of one name must differ there.
    let exact = format!("{p:?}");
    let id = crate::sha256::hex(&crate::sha256::digest(exact.as_bytes()));
    let origin = format!("the DESIGN screen's {} (design {})", p.name, &id[..12]);
    let model = p.model(&CALIBRATED, ModelSource::Made { origin });
    let key = KeyNumbers::of(&model);
    let stability = Stability::of(&model);
    let drag = p.drag_terms(CALIBRATION_SPEED_MPS);
    Computed { model: Arc::new(model), key, stability, drag, broken: crate::design::broken_rules(p) }
}

/// The key numbers that are not numbers (an outline that gives no normal force at an angle has no centre of
/// pressure there), by name.
fn not_numbers(k: &KeyNumbers) -> Vec<&'static str> {
    [
        ("CL at 10 deg", k.cl_10deg),
        ("CM at 10 deg", k.cm_10deg),
        ("CD at 0 deg", k.cd_0deg),
        ("the centre of pressure at 5 deg", k.cp_5deg_from_tip_m),
        ("the centre of pressure at 30 deg", k.cp_30deg_from_tip_m),
        ("the static margin", k.static_margin_m),
    ]
    .into_iter()
    .filter(|(_, v)| !v.is_finite())
    .map(|(n, _)| n)
    .collect()
}

/// The stability in a line, "stable" only where it holds (docs/design.md), and its colour.
fn stability_words(s: &Stability) -> (String, crate::fb::Colour) {
    match s.unstable_below_deg {
        None => ("stable from 0 to 10 deg (the moment about the CG nose-down)".into(), c::GREEN),
        Some(a) if a >= 10.0 => ("UNSTABLE from 0 to 10 deg (the moment about the CG nose-up)".into(), c::RED),
        Some(a) => (format!("UNSTABLE below {a:.2} deg (nose-up about the CG), stable from {a:.2} to 10 deg"), c::RED),
    }
}

/// A term of the drag: four decimals, or two significant figures when it is smaller than that shows (a tip
/// or a base of a few millionths is not nothing).
fn cd_term(v: f64) -> String {
    if v == 0.0 || v.abs() >= 1e-3 { format!("{v:.4}") } else { format!("{v:.1e}") }
}

/// A number for the screen, or "none" when it is not one.
fn shown(v: f64, text: impl FnOnce(f64) -> String) -> String {
    if v.is_finite() { text(v) } else { "none".into() }
}

impl Screen for DesignScreen {
    fn id(&self) -> super::ScreenId {
        super::ScreenId::Design
    }

    fn event(&mut self, s: &mut Session, ev: Event) -> Command {
        let n = self.profile.stations.len();
        let typing = !self.typed.is_empty();
        match ev {
            Event::Key(Key::Up) => self.station = (self.station + n - 1) % n,
            Event::Key(Key::Down) => self.station = (self.station + 1) % n,
            Event::Key(Key::Backspace) => self.backspace(),
            Event::Key(Key::Enter) => self.enter(s),
            // Esc clears what is being typed first; then it leaves.
            Event::Key(Key::Escape) if typing => {
                s.say_note(format!("'{}' cleared: nothing taken", printable(&self.typed)));
                self.typed.clear();
                self.overlong = false;
            }
            Event::Key(Key::Escape) => return Command::Pop,
            // F and Q are keys only when nothing is being typed ("inf" is typed, and refused at Enter).
            Event::Char('f' | 'F') if !typing => {
                // The model on the screen, the very one whose numbers are shown.
                s.select_loaded(&self.computed.model);
                return Command::Fly;
            }
            Event::Char('q' | 'Q') if !typing => return Command::Pop,
            Event::Char(ch) if !ch.is_control() => self.type_char(s, ch),
            _ => {}
        }
        Command::None
    }

    fn draw(&self, _s: &Session, f: &mut Frame) {
        header(f, "DESIGN A JAVELIN", "from its profile");
        f.text(16, 24, &self.computed.model.javelin().name, c::YELLOW, 1);
        self.draw_outline(f);
        self.draw_numbers(f);
        self.draw_stations(f);
        footer(f, "Up/Down station   type mm + Enter diameter   F fly it   Esc clear/back");
    }
}

impl DesignScreen {
    /// The outline to scale along the javelin (diameters drawn 10 times larger), the grip, the CG and the
    /// centres of pressure.
    fn draw_outline(&self, f: &mut Frame) {
        let p = &self.profile;
        let l = p.length_m().max(1e-3);
        let (x0, x1, axis) = (20.0, W as f64 - 20.0, 110.0);
        let sx = (x1 - x0) / l;
        let sy = sx * 10.0 / 2.0;
        let at = |x: f64| x0 + x * sx;
        let upper: Vec<(f64, f64)> = p.stations.iter().map(|s| (at(s[0]), axis - s[1] * sy)).collect();
        let lower: Vec<(f64, f64)> = p.stations.iter().rev().map(|s| (at(s[0]), axis + s[1] * sy)).collect();
        let outline: Vec<(f64, f64)> = upper.iter().chain(&lower).copied().collect();
        f.fill_polygon(&outline, c::WHITE);
        // The grip's cord over the shaft (its thickness drawn 10 x like the diameters).
        let g = p.grip;
        let half = (p.diameter_at((g.from_tip_m + g.to_tip_m) / 2.0) / 2.0 + g.over_shaft_m) * sy * 2.0;
        let (gx0, gx1) = (at(g.from_tip_m) as i32, at(g.to_tip_m) as i32);
        f.rect(gx0, (axis - half) as i32, gx1, (axis + half) as i32, c::GREEN);
        f.rect(gx0 + 1, (axis - half) as i32 + 1, gx1 - 1, (axis + half) as i32 - 1, c::GREEN);
        f.text_centred((gx0 + gx1) / 2, (axis - half) as i32 - 12, "grip", c::GREEN, 1);
        for (i, s) in p.stations.iter().enumerate() {
            let x = at(s[0]) as i32;
            if i == self.station {
                // The chosen station: a tick twice as long and an arrow under it, flashing.
                f.line(x, (axis + 30.0) as i32, x, (axis + 42.0) as i32, c::FLASH);
                let (xf, y) = (f64::from(x), axis + 42.0);
                f.fill_polygon(&[(xf, y), (xf - 5.0, y + 8.0), (xf + 5.0, y + 8.0)], c::FLASH);
            } else {
                f.line(x, (axis + 30.0) as i32, x, (axis + 36.0) as i32, c::GREY);
            }
        }
        let marks = [
            (self.computed.model.javelin().cg_from_tip_m, "CG", c::YELLOW, 54),
            (self.computed.key.cp_5deg_from_tip_m, "CP 5", c::CYAN, 66),
            (self.computed.key.cp_30deg_from_tip_m, "CP 30", c::MAGENTA, 78),
        ];
        // A mark that is not a number (no centre of pressure) is not drawn; the numbers say why.
        for (x, label, colour, dy) in marks.into_iter().filter(|m| m.0.is_finite()) {
            let px = at(x.clamp(0.0, l)) as i32;
            f.line(px, (axis - 20.0) as i32, px, axis as i32 + dy - 2, colour);
            f.text_centred(px, axis as i32 + dy, label, colour, 1);
        }
        f.text(20, 200, "diameters drawn 10 x; stations ticked below the javelin", c::GREY, 1);
    }

    /// The chosen station, the mass and the key numbers, and the rules.
    fn draw_numbers(&self, f: &mut Frame) {
        let s = self.profile.stations[self.station];
        let j = self.computed.model.javelin();
        let k = &self.computed.key;
        let typed = format!("{}{}_", printable(&self.typed), if self.overlong { "..." } else { "" });
        f.text(
            20,
            218,
            &format!("station {} of {}: {:.3} m from the tip", self.station + 1, self.profile.stations.len(), s[0]),
            c::WHITE,
            1,
        );
        f.text(20, 230, &format!("diameter {:.1} mm   new diameter (mm): {typed}", s[1] * 1000.0), c::FLASH, 1);
        let lines = [
            format!(
                "mass {:.0} g   CG {:.3} m from the tip   pitch inertia {:.4} kg m^2",
                j.mass_kg * 1000.0,
                j.cg_from_tip_m,
                j.pitch_inertia_kgm2
            ),
            format!("length {:.3} m   largest diameter {:.1} mm", j.length_m, j.diameter_m * 1000.0),
            format!(
                "CL at 10 deg {}   CM at 10 deg {}   CD at 0 deg {}",
                shown(k.cl_10deg, |v| format!("{v:.4}")),
                shown(k.cm_10deg, |v| format!("{v:+.5}")),
                shown(k.cd_0deg, |v| format!("{v:.4}"))
            ),
            format!(
                "centre of pressure {} at 5 deg, {} at 30 deg",
                shown(k.cp_5deg_from_tip_m, |v| format!("{v:.3} m")),
                shown(k.cp_30deg_from_tip_m, |v| format!("{v:.3} m"))
            ),
            {
                let each: Vec<String> = self
                    .computed
                    .stability
                    .margins
                    .iter()
                    .map(|m| format!("{} at {} deg", shown(m.static_margin_m, |v| format!("{v:+.3} m")), m.alpha_deg))
                    .collect();
                format!("static margin {}", each.join(", "))
            },
        ];
        for (i, t) in lines.iter().enumerate() {
            f.text(20, 250 + 13 * i as i32, t, c::WHITE, 1);
        }
        let (said, colour) = stability_words(&self.computed.stability);
        f.text(20, 315, &said, colour, 1);
        let d = &self.computed.drag;
        let drag = format!(
            "CD0 at {} m/s: friction {}, grip {}, tip {}, base {}",
            num(CALIBRATION_SPEED_MPS),
            shown(d.friction, cd_term),
            shown(d.grip, cd_term),
            shown(d.tip, cd_term),
            shown(d.base, cd_term)
        );
        f.text(20, 328, &drag, c::WHITE, 1);
        let missing = not_numbers(k);
        if !missing.is_empty() {
            // Why a number is "none": the outline gives no normal force there.
            let why = format!("no {}: the outline gives no normal force there", missing.join(", "));
            f.text(20, 341, wrap(&why, 76).first().map_or("", String::as_str), c::RED, 1);
        }
        let rule_set = self.profile.rule_set.as_deref().unwrap_or("no rule set");
        if self.computed.broken.is_empty() {
            let said =
                if self.profile.rule_set.is_some() { "keeps every rule" } else { "keeps the rules of construction" };
            f.text(20, 354, &format!("rules ({rule_set}): {said}"), c::GREEN, 1);
            return;
        }
        f.text(20, 354, &format!("rules ({rule_set}): {} broken", self.computed.broken.len()), c::RED, 1);
        let lines: Vec<String> = self.computed.broken.iter().flat_map(|b| wrap(b, 74)).collect();
        for (i, t) in lines.iter().take(4).enumerate() {
            f.text(28, 366 + 12 * i as i32, t, c::RED, 1);
        }
        if lines.len() > 4 {
            f.text(
                28,
                366 + 12 * 4,
                &format!("... and {} more lines (javelin models check)", lines.len() - 4),
                c::RED,
                1,
            );
        }
    }

    /// The stations, six a row, eighteen at a time (the page of the chosen one), the chosen one flashing.
    fn draw_stations(&self, f: &mut Frame) {
        let n = self.profile.stations.len();
        let first = self.station / 18 * 18;
        let heading = if n > 18 {
            format!("stations {} to {} of {n} (from the tip m, diameter mm):", first + 1, (first + 18).min(n))
        } else {
            "stations (from the tip m, diameter mm):".into()
        };
        f.text(20, 430, &heading, c::GREY, 1);
        for (i, st) in self.profile.stations.iter().enumerate().skip(first).take(18) {
            let k = i - first;
            let (x, y) = (20 + 100 * (k % 6) as i32, 444 + 12 * (k / 6) as i32);
            let colour = if i == self.station { c::FLASH } else { c::WHITE };
            f.text(x, y, &format!("{:.3} {:.1}", st[0], st[1] * 1000.0), colour, 1);
        }
    }
}
