//! The optimum release for this thrower: the DSC search's progress stage by stage, then the optimum beside
//! the input, the range gained, and the sensitivities; the optimum can be flown.

use super::draw::{Curve, Stroke, footer, header, plot};
use super::{Command, Event, Job, Key, Screen, Session};
use crate::fb::{Frame, W, colour as c};
use crate::inputs::Var;
use crate::optimise::{OptimiseOptions, Optimum, optimise};
use crate::spread::{self, Objective, RobustOptimum};

/// Seconds between two stages of the search on screen.
const STAGE_S: f64 = 0.15;

/// The optimiser screen.
pub struct OptimiserScreen {
    job: Option<Job<Result<Optimum, crate::optimise::OptimiseError>>>,
    shown_s: f64,
    opts: OptimiseOptions,
    /// The robust optimum under the session's standard deviations (key R).
    robust: Option<Job<Result<RobustOptimum, spread::SpreadError>>>,
}

/// Draws per candidate of the screen's robust search.
pub const ROBUST_DRAWS: usize = 2000;

impl OptimiserScreen {
    /// What the search holds and what it frees.
    fn draw_settings(&self, s: &Session, f: &mut Frame) {
        let r = &s.release;
        f.text(
            12,
            24,
            &format!(
                "VN {:.2} m/s, z(0) {:.2} m, wind {:+.1} m/s held; speed/angle relation on",
                r.speed_mps, r.height_m, r.wind_mps
            ),
            c::WHITE,
            1,
        );
        let held: Vec<&str> = self.opts.hold.iter().map(|v| v.spec().symbol.as_str()).collect();
        f.text(
            12,
            36,
            &format!(
                "free: {}   held: {}   landings: {}",
                ["psi(0)", "alpha_K(0)", "q(0)"]
                    .iter()
                    .filter(|x| !held.contains(x))
                    .copied()
                    .collect::<Vec<_>>()
                    .join(", "),
                if held.is_empty() { "none".to_string() } else { held.join(", ") },
                if self.opts.valid_only { "tip first only" } else { "any" }
            ),
            c::GREY,
            1,
        );
    }

    /// The keys, and the robust optimum when asked for.
    fn draw_robust(&self, s: &Session, f: &mut Frame) {
        f.fill_rect(0, 400, W as i32 - 1, 401, c::BLUE);
        f.text(12, 412, "F", c::FLASH, 2);
        f.text(34, 416, "fly the optimum", c::WHITE, 1);
        f.text(190, 416, "A / K / Q hold psi(0) / alpha_K(0) / q(0)", c::WHITE, 1);
        f.text(190, 430, "V valid (tip-first) landings only", c::WHITE, 1);
        match self.robust.as_ref().map(|j| (j.value.as_ref(), j.progress())) {
            None => f.text(190, 444, "R robust optimum under the SPREAD scatter", c::WHITE, 1),
            Some((None, _)) => f.text(12, 448, "Robust search: 2000 draws a candidate...", c::FLASH, 1),
            Some((Some(Err(e)), _)) => f.text(12, 448, &format!("No robust optimum: {e}"), c::RED, 1),
            Some((Some(Ok(r)), _)) => {
                let line = |j: &spread::Judged| {
                    format!(
                        "psi {:>5.1} aK {:>5.1} q {:>6.1}: R {:>6.2} score {:>6.2} P(valid) {:.3}",
                        j.angle_deg, j.attack_deg, j.pitch_rate_dps, j.range_m, j.score_m, j.p_valid
                    )
                };
                f.text(12, 446, &format!("nominal {}", line(&r.nominal)), c::WHITE, 1);
                f.text(12, 458, &format!("robust  {}", line(&r.robust)), c::GREEN, 1);
                let sds: Vec<String> =
                    s.sd.positive().iter().map(|(v, x)| format!("{} {}", v.key(), crate::text::num(x))).collect();
                f.text(12, 472, &format!("under sd {} ({} draws, common)", sds.join(", "), ROBUST_DRAWS), c::GREY, 1);
            }
        }
    }

    /// Runs the search from the session's release.
    pub fn new() -> OptimiserScreen {
        OptimiserScreen { job: None, shown_s: 0.0, opts: OptimiseOptions::default(), robust: None }
    }

    /// Already finished (for screenshots): the whole progress shown.
    pub fn finished() -> OptimiserScreen {
        OptimiserScreen { shown_s: 1e9, ..OptimiserScreen::new() }
    }

    fn start(&mut self, s: &Session) {
        let model = s.model().clone();
        let (release, env, opts) = (s.release, s.env, self.opts.clone());
        self.job = Some(Job::start(s.compute, 1, move |_| optimise(&*model, &release, &env, &opts)));
    }

    fn result(&self) -> Option<&Result<Optimum, crate::optimise::OptimiseError>> {
        self.job.as_ref().and_then(|j| j.value.as_ref())
    }
}

impl Default for OptimiserScreen {
    fn default() -> Self {
        OptimiserScreen::new()
    }
}

impl Screen for OptimiserScreen {
    fn id(&self) -> super::ScreenId {
        super::ScreenId::Optimise
    }

    fn event(&mut self, s: &mut Session, ev: Event) -> Command {
        let held = match ev {
            Event::Char('f' | 'F') | Event::Key(Key::Enter) => {
                if let Some(Ok(o)) = self.result() {
                    s.release.angle_deg = o.optimum.angle_deg;
                    s.release.attack_deg = o.optimum.attack_deg;
                    s.release.pitch_rate_dps = o.optimum.pitch_rate_dps;
                    return Command::Fly;
                }
                return Command::None;
            }
            Event::Key(Key::Escape) => return Command::Pop,
            Event::Char('r' | 'R') => {
                let sd = s.sd.positive();
                if sd.is_empty() {
                    s.say_note(
                        "No scatter to be robust against: set standard deviations on the SPREAD screen (summary 9)",
                    );
                    return Command::None;
                }
                let model = s.model().clone();
                let (release, env, opts) = (s.release, s.env, self.opts.clone());
                self.robust = Some(Job::start(s.compute, 1, move |_| {
                    spread::robust_optimum(
                        &*model,
                        &release,
                        &env,
                        &spread::RobustSearch { sd: &sd, n: ROBUST_DRAWS, seed: 1, objective: Objective::Score },
                        &opts,
                    )
                }));
                return Command::None;
            }
            Event::Char('v' | 'V') => None,
            Event::Char('a' | 'A') => Some(Var::Angle),
            Event::Char('k' | 'K') => Some(Var::Attack),
            Event::Char('q' | 'Q') => Some(Var::PitchRate),
            _ => return Command::None,
        };
        // A changed option: toggle it and search again from the start.
        match held {
            None => self.opts.valid_only = !self.opts.valid_only,
            Some(v) => match self.opts.hold.iter().position(|h| *h == v) {
                Some(i) => {
                    self.opts.hold.remove(i);
                }
                None => self.opts.hold.push(v),
            },
        }
        self.job = None;
        self.robust = None;
        self.shown_s = 0.0;
        Command::None
    }

    fn update(&mut self, s: &mut Session, dt_s: f64) -> Command {
        if self.job.is_none() {
            self.start(s);
        }
        if let Some(r) = &mut self.robust {
            r.poll();
        }
        if let Some(job) = &mut self.job
            && let Some(Ok(o)) = job.poll()
        {
            if s.optimum.as_ref() != Some(o) {
                s.optimum = Some(o.clone());
            }
            self.shown_s += dt_s;
        }
        Command::None
    }

    fn draw(&self, s: &Session, f: &mut Frame) {
        header(f, "OPTIMUM RELEASE FOR THIS THROWER", &s.model().javelin().name);
        self.draw_settings(s, f);
        let Some(res) = self.result() else {
            let p = self.job.as_ref().map_or(0.0, |j| j.progress());
            f.text(12, 80, "Searching (Davies-Swann-Campey)...", c::FLASH, 1);
            f.rect(12, 96, 412, 108, c::WHITE);
            f.fill_rect(14, 98, 14 + (396.0 * p) as i32, 106, c::GREEN);
            footer(f, "Esc back");
            return;
        };
        let o = match res {
            Ok(o) => o,
            Err(e) => {
                super::draw::paragraph(f, 12, 80, 76, &e.to_string(), c::RED);
                footer(f, "Esc back");
                return;
            }
        };
        let stages = o.path.len();
        let shown = ((self.shown_s / STAGE_S) as usize + 1).min(stages);
        draw_stages(o, shown, f);
        if shown < stages {
            // The path holds the input (stage 0) and each stage after it.
            f.text(12, 230, &format!("Searching... stage {} of {}", shown - 1, stages - 1), c::FLASH, 1);
            footer(f, "Esc back");
            return;
        }
        draw_result(o, f);
        self.draw_robust(s, f);
        footer(f, "F fly the optimum   A K Q hold   V valid only   R robust   Esc back");
    }
}

/// The range after each stage as far as shown, plotted and tabled (the last 12 stages).
fn draw_stages(o: &Optimum, shown: usize, f: &mut Frame) {
    let stages = o.path.len();
    // Progress: the range after each stage, as far as shown.
    let pts: Vec<(f64, f64)> = o.path.iter().take(shown).enumerate().map(|(i, p)| (i as f64, p[3])).collect();
    plot(
        f,
        [60, 62, 300, 186],
        "stage",
        "range (m)",
        &[Curve { name: "best R".into(), colour: c::YELLOW, points: &pts, stroke: Stroke::Solid }],
    );
    f.text(330, 56, "stage  psi(0)  alpha_K  q(0)    R (m)", c::YELLOW, 1);
    let first = shown.saturating_sub(12);
    for (k, p) in o.path.iter().enumerate().take(shown).skip(first) {
        let y = 68 + 11 * (k - first) as i32;
        let col = if k + 1 == shown && shown < stages { c::FLASH } else { c::WHITE };
        f.text(330, y, &format!("{k:>5} {:>7.2} {:>8.2} {:>6.1} {:>8.2}", p[0], p[1], p[2], p[3]), col, 1);
    }
}

/// The result table (input against optimum), the gain, and the sensitivities.
fn draw_result(o: &Optimum, f: &mut Frame) {
    let stages = o.path.len();
    // The result table.
    let y0 = 226;
    f.text(12, y0, "                   input    optimum", c::YELLOW, 1);
    let rows = [
        ("psi(0)     deg", o.input.angle_deg, o.optimum.angle_deg),
        ("alpha_K(0) deg", o.input.attack_deg, o.optimum.attack_deg),
        ("q(0)     deg/s", o.input.pitch_rate_dps, o.optimum.pitch_rate_dps),
        ("range        m", o.input.range_m, o.optimum.range_m),
    ];
    for (i, (k, a, b)) in rows.iter().enumerate() {
        f.text(12, y0 + 14 + 12 * i as i32, &format!("{k} {a:>9.2} {b:>10.2}"), c::WHITE, 1);
    }
    f.text(
        12,
        y0 + 66,
        &format!("landing        {:>9} {:>10}", o.input.first_contact.as_str(), o.optimum.first_contact.as_str()),
        c::WHITE,
        1,
    );
    f.text(12, y0 + 86, &format!("gain {:+.2} m", o.gain_m), c::GREEN, 2);
    f.text(12, y0 + 106, &format!("in {} flights, {} stages", o.evaluations, stages.saturating_sub(1)), c::GREY, 1);
    // Sensitivities.
    let sx = 330;
    f.text(sx, y0, "dR/dx, m per unit  input  optimum", c::YELLOW, 1);
    let tidy = |v: f64| if v.abs() < 0.0005 { 0.0 } else { v };
    for (i, (a, b)) in o.input.sensitivity.iter().zip(&o.optimum.sensitivity).enumerate() {
        let sp = a.var.spec();
        let line = format!("{:<10} {:<5} {:>7.3} {:>8.3}", sp.symbol, a.unit, tidy(a.m_per_unit), tidy(b.m_per_unit));
        f.text(sx, y0 + 14 + 12 * i as i32, &line, c::WHITE, 1);
    }
    super::draw::paragraph(
        f,
        sx,
        y0 + 96,
        37,
        "At the optimum the free variables' sensitivities are close to zero: small errors there cost little.",
        c::GREY,
    );
}
