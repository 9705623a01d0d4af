//! The evaluate report (docs/reports.md): a prototype against a reference, thrower by thrower, as a
//! document a manufacturer can send. Also the one row model of the table of optima that the command line's
//! text prints too.

use super::figure::{ContourPanel, Figure, LineChart, Look, Outline, Plot, Series};
use super::{Block, Document};
use crate::aero::{AeroModel, Javelin};
use crate::catalog::Provenance;
use crate::evaluate::{self, AtSpeed, Evaluation, LandingGrid, Row, Side};
use crate::inputs::Var;
use crate::profile::{Profile, ShapeCheck};
use crate::rules::RulesReport;

/// The columns of the table of optima.
pub const OPTIMUM_HEADS: [&str; 11] = [
    "VN m/s",
    "javelin",
    "psi(0) deg",
    "alpha_K(0) deg",
    "q(0) deg/s",
    "range m",
    "landing theta deg",
    "attack margin down deg",
    "attack margin up deg",
    "score m",
    "P(valid)",
];

/// One VN's two lines of the table of optima (the prototype's, the reference's).
pub fn optimum_rows(r: &Row) -> [[String; 11]; 2] {
    [("prototype", &r.model), ("reference", &r.against)].map(|(label, a)| {
        [
            format!("{:.1}", r.speed_mps),
            label.to_string(),
            format!("{:.2}", a.angle_deg),
            format!("{:.2}", a.attack_deg),
            format!("{:.1}", a.pitch_rate_dps),
            format!("{:.2}", a.range_m),
            format!("{:.1}", a.landing_theta_deg),
            margin(a.attack_deg, -1.0, a.attack_margin_down_deg),
            margin(a.attack_deg, 1.0, a.attack_margin_up_deg),
            format!("{:.2}", a.score_m),
            format!("{:.3}", a.p_valid),
        ]
    })
}

/// An attack margin in words: "never" when the landing stays tip first to the hard limit, and "(at the
/// limit)" when the first tail-first release is the hard limit itself.
pub fn margin(attack_deg: f64, direction: f64, m: Option<f64>) -> String {
    let [lo, hi] = Var::Attack.spec().limits;
    match m {
        None => "never".into(),
        Some(m) if ((attack_deg + direction * m) - if direction > 0.0 { hi } else { lo }).abs() < 0.01 => {
            format!("{m:.2} (at the limit)")
        }
        Some(m) => format!("{m:.2}"),
    }
}

/// What the attack margins mean, said where they first appear (the text report and the page alike).
pub const MARGINS_MEANING: &str = "The attack margins are how far the angle of attack alpha_K(0) can move down \
     (nose lower) or up (nose higher) from the optimum, the other inputs held, before the javelin lands tail first \
     (a foul), to 0.01 deg: \"attack margin down 5.20\" means alpha_K(0) 5.20 deg below the optimum's is the first \
     tail-first release below it. \"never\" means it stays tip first all the way to the hard limit of alpha_K(0) \
     (-60 to 60 deg), and \"(at the limit)\" that the first tail-first release is the limit itself.";

/// One javelin as the report names it.
pub struct Entrant<'a> {
    /// The model flown (its javelin, its aerodynamics, and the profile it was computed from, if it was).
    pub model: &'a dyn AeroModel,
    /// Where it came from and its SHA-256.
    pub provenance: &'a Provenance,
    /// Its landing angles at the middle VN.
    pub grid: &'a LandingGrid,
}

impl Entrant<'_> {
    fn javelin(&self) -> &Javelin {
        self.model.javelin()
    }

    /// The profile the model was computed from, when it was.
    fn profile(&self) -> Option<Profile> {
        let text = self.model.profile_text()?;
        Profile::from_toml(text, self.provenance.path.as_deref().unwrap_or(&self.javelin().name)).ok()
    }

    /// Where its aerodynamics came from, in words: computed from its profile (the model, its version and its
    /// calibration), a bundled table (a reconstruction), a user's table (the manufacturer's data, with its
    /// SHA-256), a plugin, or made in the program.
    fn aerodynamics(&self) -> String {
        let p = self.provenance;
        let file = p.path.as_deref().unwrap_or("no file");
        let sha = p.sha256.as_deref().map_or_else(String::new, |h| format!(", SHA-256 {h}"));
        let note = self.model.source_note().filter(|n| !n.is_empty());
        let note = note.map_or_else(String::new, |n| format!(" Its note: {n}."));
        if self.model.profile_text().is_some() {
            return format!(
                "computed from its profile ({file}{sha}) by {} in javelin {}, with the calibration constants {} \
                 (fitted once on the bundled Apollo profile against the bundled Apollo table, and kept for every \
                 profile; docs/design.md).",
                crate::profile::AERO_MODEL,
                env!("CARGO_PKG_VERSION"),
                calibration()
            );
        }
        match p.origin {
            "bundled" => format!(
                "the bundled table {file}{sha}: a reconstruction from published figures, not a measurement.{note}"
            ),
            "file" => format!("the manufacturer's data: the table in {file}{sha}.{note}"),
            "plugin" => {
                format!("computed by the plugin library {file}{sha}, which this report cannot look inside.{note}")
            }
            _ => format!("made in the program ({}), with no file behind it.{note}", self.model.source()),
        }
    }

    /// A second javelin computed from its profile, its model and calibration those said for the first.
    fn same_model_as_first(&self) -> String {
        let p = self.provenance;
        let sha = p.sha256.as_deref().map_or_else(String::new, |h| format!(", SHA-256 {h}"));
        format!(
            "computed from its profile ({}{sha}) by the same model and calibration as the prototype.",
            p.path.as_deref().unwrap_or("no file")
        )
    }
}

/// The rules of shape of a profile as rows: the rule and its place in the rules, the javelin's value, the
/// limit, kept or broken.
fn shape_rows(p: &Profile) -> Vec<Vec<String>> {
    p.shape_checks().iter().map(|c| vec![rule_cell(c), value_cell(c), c.limit.clone(), kept_word(c).into()]).collect()
}

/// The rules of shape of two profiles as one table's rows: the rule, its limit (each javelin's where they
/// differ), and each javelin's value with kept or broken ("-" where the rule is not one of its rules).
fn shape_rows_of_two(a: &Profile, b: &Profile) -> Vec<Vec<String>> {
    let (ca, cb) = (a.shape_checks(), b.shape_checks());
    let mut rules: Vec<String> = ca.iter().map(|c| rule_key(&c.rule)).collect();
    rules.extend(cb.iter().map(|c| rule_key(&c.rule)).filter(|r| !ca.iter().any(|c| rule_key(&c.rule) == *r)));
    rules
        .into_iter()
        .map(|rule| {
            let [x, y] = [&ca, &cb].map(|cs| cs.iter().find(|c| rule_key(&c.rule) == rule));
            let limit = match (x, y) {
                (Some(x), Some(y)) if x.limit != y.limit => {
                    format!("prototype: {}; reference: {}", x.limit, y.limit)
                }
                (Some(c), _) | (_, Some(c)) => c.limit.clone(),
                (None, None) => String::new(),
            };
            let cell = |c: Option<&ShapeCheck>| {
                c.map_or_else(|| "-".into(), |c| format!("{}, {}", value_cell(c), kept_word(c)))
            };
            // Where the rule names each javelin's own place (its grip's front), the rule without it.
            let first = match (x, y) {
                (Some(x), Some(y)) if x.rule != y.rule => rule_cell(&ShapeCheck { rule: rule.clone(), ..x.clone() }),
                _ => x.or(y).map_or_else(|| rule.clone(), rule_cell),
            };
            vec![first, limit, cell(x), cell(y)]
        })
        .collect()
}

/// A rule of shape without the places in it that are one javelin's own ("(0.920 m from the tip)"): what
/// matches the same rule of two javelins.
fn rule_key(rule: &str) -> String {
    let mut out = String::new();
    let mut rest = rule;
    while let Some(open) = rest.find('(') {
        let Some(close) = rest[open..].find(')').map(|c| open + c) else { break };
        let inner = &rest[open + 1..close];
        out += &rest[..open];
        if !inner.chars().any(|c| c.is_ascii_digit()) {
            out += &rest[open..=close];
        }
        rest = &rest[close + 1..];
    }
    out += rest;
    out.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A rule of shape with its place in the rules.
fn rule_cell(c: &ShapeCheck) -> String {
    match short_citation(&c.citation) {
        Some(cite) => format!("{} [{cite}]", c.rule),
        None => c.rule.clone(),
    }
}

/// A javelin's value for a rule of shape, with its unit.
fn value_cell(c: &ShapeCheck) -> String {
    match c.unit {
        "mm" | "deg" => format!("{:.1} {}", c.value, c.unit),
        unit => format!("{:.3} {unit}", c.value),
    }
}

fn kept_word(c: &ShapeCheck) -> &'static str {
    if c.kept { "kept" } else { "BROKEN" }
}

/// A rule's place in the rules for a table's cell: the paragraph (what comes before the citation's quotation
/// of the rule) and whether its wording was checked against the rule's text.
fn short_citation(citation: &str) -> Option<String> {
    let place = citation.split([':', ',']).next().map(str::trim).filter(|p| !p.is_empty())?;
    let checked = if citation.contains("(wording checked)") { ", wording checked" } else { "" };
    Some(format!("{place}{checked}"))
}

/// `text` with its first letter a capital.
fn capitalised(text: &str) -> String {
    let mut c = text.chars();
    c.next().map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

/// The calibration constants of the model from the outline, each by its name: read from the constants'
/// own description, so that a constant added or renamed is listed as it is.
fn calibration() -> String {
    let debug = format!("{:?}", crate::profile::CALIBRATED);
    let inner = debug.split_once('{').and_then(|(_, r)| r.rsplit_once('}')).map_or(debug.as_str(), |(i, _)| i);
    inner
        .split(',')
        .filter_map(|kv| {
            let (k, v) = kv.split_once(':')?;
            let v: f64 = v.trim().parse().ok()?;
            Some(format!("{} {}", k.trim(), significant(v, 4)))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// `v` to `digits` significant digits, without a trailing zero after the point.
fn significant(v: f64, digits: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (digits - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    let t = format!("{v:.decimals$}");
    if t.contains('.') { t.trim_end_matches('0').trim_end_matches('.').to_string() } else { t }
}

/// Everything the report is made from.
pub struct EvaluateReport<'a> {
    /// The comparison.
    pub evaluation: &'a Evaluation,
    /// The prototype and the reference.
    pub entrants: [Entrant<'a>; 2],
    /// The line under the title: when, by which version, with which command.
    pub made: String,
}

const ROLES: [&str; 2] = ["prototype", "reference"];

impl EvaluateReport<'_> {
    /// The document.
    pub fn document(&self) -> Document {
        let e = self.evaluation;
        let mut blocks = vec![Block::Para(self.summary())];
        blocks.push(Block::Heading("The javelins".into()));
        blocks.extend(self.specification());
        blocks.push(Block::Para("Where each javelin's aerodynamics come from:".into()));
        let both = self.entrants.iter().all(|en| en.model.profile_text().is_some());
        blocks.push(Block::List(
            self.entrants
                .iter()
                .zip(ROLES)
                .enumerate()
                .map(|(k, (en, role))| {
                    // Two profiles: the model and its calibration are said once, for the prototype.
                    let words = if both && k == 1 { en.same_model_as_first() } else { en.aerodynamics() };
                    format!("{role}: {words}")
                })
                .collect(),
        ));
        blocks.push(Block::Heading("Settings".into()));
        blocks.push(Block::List(settings(e)));
        blocks.push(Block::Heading("The optimum of each thrower".into()));
        blocks.push(Block::Para(format!(
            "Each thrower is a nominal speed VN (the release speed at psi(0) 35 deg, with the speed/angle relation); \
             the optimum release of each javelin is found by the Davies-Swann-Campey search from psi(0) 35 deg, \
             alpha_K(0) 0, q(0) 0. {MARGINS_MEANING} The score is the mean distance over {} releases scattered \
             around the optimum, a tail-first landing scoring 0; P(valid) is the share of them that land tip first.",
            evaluate::DRAWS
        )));
        blocks.push(Block::Table {
            head: OPTIMUM_HEADS.map(String::from).to_vec(),
            rows: e.rows.iter().flat_map(optimum_rows).map(|r| r.to_vec()).collect(),
            text_columns: vec![1],
        });
        blocks.push(Block::Heading("Figures".into()));
        blocks.extend(self.figures());
        blocks.extend(self.profiles());
        Document { title: format!("{} against {}", e.model_name, e.against_name), made: self.made.clone(), blocks }
    }

    /// For each javelin made from its profile: its outline to scale and its rules of shape (two profiles'
    /// rules in one table, a column each).
    fn profiles(&self) -> Vec<Block> {
        let made: Vec<(usize, &Entrant, &str, Profile)> = self
            .entrants
            .iter()
            .zip(ROLES)
            .enumerate()
            .filter_map(|(k, (en, role))| en.profile().map(|p| (k, en, role, p)))
            .collect();
        let mut out = match made.as_slice() {
            [] => return Vec::new(),
            [(_, _, role, _)] => vec![Block::Heading(format!("The {role} made from its profile"))],
            _ => vec![Block::Heading("The javelins made from their profiles".into())],
        };
        // Two outlines side by side, each drawn for half the width.
        let aspect = if made.len() == 1 { 0.17 } else { 0.3 };
        let outlines: Vec<Block> =
            made.iter().map(|(k, en, role, p)| outline_figure(*k, en, role, p, aspect)).collect();
        if outlines.len() == 1 {
            out.extend(outlines)
        } else {
            out.push(Block::Row(outlines))
        }
        let said: Vec<String> = made.iter().map(|(_, _, role, p)| rules_said(role, p)).collect();
        let rows = match made.as_slice() {
            [(_, _, _, p)] => shape_rows(p),
            [(_, _, _, a), (_, _, _, b), ..] => shape_rows_of_two(a, b),
            [] => Vec::new(),
        };
        out.push(Block::Para(if rows.is_empty() {
            "No rule of shape could be tried (the rules file could not be read).".into()
        } else {
            format!(
                "The rules of shape, each with its paragraph of the World Athletics Technical Rules (TR 38, the \
                 javelin; TR 38.10, its table of dimensions; \"wording checked\" where the rule's text was read), \
                 the limit, the javelin's value and whether it keeps it: {}. {}.",
                said.join("; "),
                capitalised(crate::profile::NOT_CHECKED)
            )
        }));
        if !rows.is_empty() {
            let head: &[&str] = if made.len() == 1 {
                &["rule of shape", "value", "limit", "kept"]
            } else {
                &["rule of shape", "limit", "prototype", "reference"]
            };
            // Two javelins' values each on one line ("0.990 m, kept"), the rule and the limit wrapped.
            let text_columns = if made.len() == 1 { vec![0, 2, 3] } else { vec![0, 1] };
            out.push(Block::Table { head: head.iter().map(|h| h.to_string()).collect(), rows, text_columns });
        }
        out
    }

    /// The opening paragraph: what was compared and what came out.
    fn summary(&self) -> String {
        let e = self.evaluation;
        let (Some(first), Some(last)) = (e.rows.first(), e.rows.last()) else {
            return "No thrower was evaluated.".into();
        };
        let best = e.rows.iter().max_by(|a, b| a.gain_m.total_cmp(&b.gain_m)).unwrap_or(first);
        let worst = e.rows.iter().min_by(|a, b| a.gain_m.total_cmp(&b.gain_m)).unwrap_or(first);
        format!(
            "The prototype against the reference (the title names them, in that order), for throwers of VN {:.1} to \
             {:.1} m/s released at {:.2} m with no wind: at each thrower's own optimum the prototype flies {:+.2} m at \
             VN {:.1} m/s (its best gain) and {:+.2} m at VN {:.1} m/s (its worst).",
            first.speed_mps, last.speed_mps, e.height_m, best.gain_m, best.speed_mps, worst.gain_m, worst.speed_mps
        )
    }

    /// The table of both javelins' specification and a list of what differs.
    fn specification(&self) -> Vec<Block> {
        let [a, b] = [self.entrants[0].javelin(), self.entrants[1].javelin()];
        let rules = [&self.evaluation.rules.model, &self.evaluation.rules.against];
        let rows: Vec<Vec<String>> = SHEET_ROWS
            .iter()
            .map(|(name, unit, get, digits)| {
                let cell = |j: &Javelin| format!("{:.*}", *digits, get(j));
                vec![format!("{name} ({unit})"), cell(a), cell(b)]
            })
            .chain([
                text_row("rule set", |k| rules[k].rule_set.clone().unwrap_or_else(|| "none named".into())),
                text_row("status", |k| match rules[k].conforms {
                    // What was checked, and where the rules are (a profile's rules of shape have their table).
                    Some(_) => {
                        format!("{} (mass, length, tip to CG, largest diameter: help/rules.toml)", status(rules[k]))
                    }
                    None => status(rules[k]),
                }),
                text_row("violations", |k| {
                    let v: Vec<String> = rules[k].violations.iter().map(|v| v.to_string()).collect();
                    if v.is_empty() { "none".into() } else { v.join("; ") }
                }),
                text_row("file", |k| {
                    let p = self.entrants[k].provenance;
                    format!("{} ({})", p.path.as_deref().unwrap_or("made in the program"), p.origin)
                }),
                text_row("SHA-256", |k| self.entrants[k].provenance.sha256.clone().unwrap_or_else(|| "-".into())),
            ])
            .collect();
        let differs: Vec<String> = SHEET_ROWS
            .iter()
            .filter(|(_, _, get, digits)| (get(a) - get(b)).abs() >= 0.5 * 10f64.powi(-(*digits as i32)))
            .map(|(name, unit, get, digits)| {
                let (x, y) = (get(a), get(b));
                format!("{name}: {x:.*} against {y:.*} {unit} ({:+.*})", *digits, *digits, *digits, x - y)
            })
            .collect();
        let mut out = vec![Block::Table {
            head: vec!["".into(), format!("prototype: {}", a.name), format!("reference: {}", b.name)],
            rows,
            text_columns: vec![0, 1, 2],
        }];
        out.push(Block::Para(if differs.is_empty() {
            "The two javelins have the same mass, length, diameter, centre of gravity and inertia: only their \
             aerodynamics differ."
                .into()
        } else {
            format!("What differs (prototype against reference, and the difference): {}.", differs.join("; "))
        }));
        out
    }

    fn figures(&self) -> Vec<Block> {
        let e = self.evaluation;
        // A javelin made from its profile brings its outline and its rules of shape: the figures are made
        // lower to keep the report on two or three pages; without one they take the room the pages have.
        // With a profile, the range and the landing angle are printed side by side.
        let with_profile = self.entrants.iter().any(|en| en.profile().is_some());
        let (chart_aspect, contour_aspect) = if with_profile { (0.23, 0.30) } else { (0.32, 0.46) };
        let half_aspect = 0.62;
        let names = [&e.model_name, &e.against_name];
        let per_vn = |get: fn(&AtSpeed) -> f64| -> Vec<Series> {
            [(|r: &Row| &r.model) as fn(&Row) -> &AtSpeed, |r: &Row| &r.against]
                .iter()
                .zip([Look::First, Look::Second])
                .zip(names)
                .map(|((side, look), name)| Series {
                    name: name.clone(),
                    points: e.rows.iter().map(|r| (r.speed_mps, get(side(r)))).collect(),
                    look,
                })
                .collect()
        };
        let chart = |y_label: &str, series, reference_y, aspect| Figure {
            plot: Plot::Lines(LineChart { x_label: "VN (m/s)".into(), y_label: y_label.into(), series, reference_y }),
            aspect,
        };
        let paired = if with_profile { half_aspect } else { chart_aspect };
        let gain = Series {
            name: "gain of the prototype over the reference".into(),
            points: e.rows.iter().map(|r| (r.speed_mps, r.gain_m)).collect(),
            look: Look::First,
        };
        let vn = self.entrants[0].grid.vn;
        let range = Block::figure(
            "range",
            "The optimum range of each javelin against the thrower's VN.",
            chart("optimum range R (m)", per_vn(|a| a.range_m), None, paired),
        );
        let gain = Block::figure(
            "gain",
            "The prototype's gain over the reference at each thrower's optimum (prototype minus reference).",
            chart("gain (m)", vec![gain], Some(0.0), chart_aspect),
        );
        let landing = |aspect| {
            Block::figure(
                "landing",
                "The landing angle theta at contact at each javelin's optimum against VN (negative: tip down).",
                chart("landing angle theta (deg)", per_vn(|a| a.landing_theta_deg), Some(0.0), aspect),
            )
        };
        // With a profile the two figures of both javelins side by side (their legends have the room of a
        // taller figure), the gain's low one under them.
        let mut out = if with_profile {
            vec![Block::Row(vec![range, landing(paired)]), gain]
        } else {
            vec![range, gain, landing(chart_aspect)]
        };
        out.extend([Block::figure(
            "contours",
            &self.contour_caption(vn),
            Figure {
                plot: Plot::Contours(
                    self.entrants
                        .iter()
                        .zip([Side::Prototype, Side::Reference])
                        .map(|(en, side)| contour_panel(en, e, side))
                        .collect(),
                ),
                aspect: contour_aspect,
            },
        )]);
        out
    }

    /// The contour figure's caption, saying what the figure shows for these two javelins: where the
    /// tip-first boundary crosses the plane shown and how much of it lands tail first.
    fn contour_caption(&self, vn: f64) -> String {
        let panels: Vec<String> = self
            .entrants
            .iter()
            .zip(ROLES)
            .map(|(en, role)| {
                let g = en.grid;
                let xs: Vec<f64> = (0..g.angles.n).map(|i| g.angles.value(i)).collect();
                let ys: Vec<f64> = (0..g.attacks.n).map(|j| g.attacks.value(j)).collect();
                let boundary = super::contour::segments(&xs, &ys, &g.theta_deg, 0.0);
                let share = tail_first_share(g);
                if boundary.is_empty() && share == 0.0 {
                    format!("the {role} lands tip first over the whole plane shown (no heavy line, no grey)")
                } else if share == 0.0 {
                    format!("for the {role} theta = 0 is only touched, nowhere crossed")
                } else {
                    format!("for the {role} the grey side covers {} of the plane shown", percent(share))
                }
            })
            .collect();
        let [a0, a1] = [self.entrants[0].grid.angles.from, self.entrants[0].grid.angles.to];
        let [b0, b1] = [self.entrants[0].grid.attacks.from, self.entrants[0].grid.attacks.to];
        format!(
            "The landing angle theta at contact (deg; thin lines every 10 deg) over the release angle psi(0), {a0:.0} \
             to {a1:.0} deg, and the angle of attack alpha_K(0), {b0:.0} to {b1:.0} deg, at VN {vn:.1} m/s with q(0) \
             0. The heavy black line is theta = 0, the tip-first boundary; on its grey side (theta above 0) the \
             javelin lands tail first, a foul: {}. The panels are the prototype's (left) and the reference's (right), \
             each titled with its name; the red cross is each javelin's optimum at this VN (its own q(0)).",
            panels.join("; ")
        )
    }
}

/// A javelin's outline to scale, its diameters magnified, the grip, the CG and the centres of pressure.
fn outline_figure(k: usize, en: &Entrant<'_>, role: &str, p: &Profile, aspect: f64) -> Block {
    let cps: Vec<(String, f64)> =
        [5.0, 30.0].iter().map(|a| (format!("{a:.0} deg"), crate::profile::centre_of_pressure(en.model, *a))).collect();
    let cg = en.javelin().cg_from_tip_m;
    Block::figure(
        &format!("outline-{}", k + 1),
        &format!(
            "The outline of the {role} from its profile: to scale along its length, its diameters magnified (the \
             factor is written on the figure); the grip dark, the CG a red dot ({cg:.3} m from the tip), the centres \
             of pressure at 5 and 30 deg open blue triangles ({:.3} and {:.3} m from the tip).",
            cps[0].1, cps[1].1
        ),
        Figure {
            plot: Plot::Outline(Outline {
                stations: p.stations.iter().map(|s| (s[0], s[1])).collect(),
                grip: (p.grip.from_tip_m, p.grip.to_tip_m, p.grip.over_shaft_m),
                cg_m: cg,
                pressure: cps,
            }),
            aspect,
        },
    )
}

/// Under which rules a profile's rules of shape were tried, and how many it keeps.
fn rules_said(role: &str, p: &Profile) -> String {
    let checks = p.shape_checks();
    let broken = checks.iter().filter(|c| !c.kept).count();
    let set = p.rule_set.as_deref().map_or_else(
        || "the rules of construction every javelin keeps (its profile names no rule set)".to_string(),
        |r| format!("the rules of construction and the table of dimensions of {r}"),
    );
    let broken = if broken == 0 { String::new() } else { format!(", {broken} broken") };
    format!(
        "the {role} under {set}, {} of {} kept{broken}",
        checks.len() - checks.iter().filter(|c| !c.kept).count(),
        checks.len()
    )
}

/// The rows of the specification: name, unit, value, decimals.
type SheetRow = (&'static str, &'static str, fn(&Javelin) -> f64, usize);
const SHEET_ROWS: [SheetRow; 5] = [
    ("mass", "g", |j| j.mass_kg * 1000.0, 0),
    ("length", "m", |j| j.length_m, 3),
    ("largest diameter", "mm", |j| j.diameter_m * 1000.0, 1),
    ("tip to CG", "m", |j| j.cg_from_tip_m, 3),
    ("pitch inertia", "kg m^2", |j| j.pitch_inertia_kgm2, 4),
];

fn text_row(name: &str, cell: impl Fn(usize) -> String) -> Vec<String> {
    vec![name.to_string(), cell(0), cell(1)]
}

fn status(r: &RulesReport) -> String {
    match r.conforms {
        None => "not checked".into(),
        Some(true) => "conforms".into(),
        Some(false) => format!("{} violation{}", r.violations.len(), if r.violations.len() == 1 { "" } else { "s" }),
    }
}

fn settings(e: &Evaluation) -> Vec<String> {
    let speeds: Vec<String> = e.rows.iter().map(|r| format!("{:.1}", r.speed_mps)).collect();
    let sd = &crate::spread::DEFAULT_SD;
    vec![
        format!("throwers' VN: {} m/s", speeds.join(", ")),
        format!("release height z(0): {:.2} m; air density 1.20 kg/m^3; no wind", e.height_m),
        format!(
            "variability of the release (standard deviations): speed {} m/s, angle {} deg, attack {} deg, pitch rate \
                {} deg/s",
            sd.get_or_zero(Var::Speed),
            sd.get_or_zero(Var::Angle),
            sd.get_or_zero(Var::Attack),
            sd.get_or_zero(Var::PitchRate)
        ),
        format!(
            "{} draws per optimum with seed {} (common random numbers: both javelins meet the same draws)",
            evaluate::DRAWS,
            evaluate::SEED
        ),
        format!("time step {} s (RK4), landing found within the step", crate::flight::DT_DEFAULT_S),
    ]
}

/// The share of a grid's cells the contour figure shades: those whose known corners' mean theta is above 0.
fn tail_first_share(g: &LandingGrid) -> f64 {
    let (nx, ny) = (g.angles.n, g.attacks.n);
    if nx < 2 || ny < 2 || g.theta_deg.len() != nx * ny {
        return 0.0;
    }
    let at = |i: usize, j: usize| g.theta_deg[j * nx + i];
    let (mut shaded, mut cells) = (0usize, 0usize);
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let v = [at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)];
            let known: Vec<f64> = v.iter().flatten().copied().collect();
            if known.is_empty() {
                continue;
            }
            cells += 1;
            if known.iter().sum::<f64>() / known.len() as f64 > 0.0 {
                shaded += 1;
            }
        }
    }
    if cells == 0 { 0.0 } else { shaded as f64 / cells as f64 }
}

/// A share as a percentage a reader can trust: "under 1%" rather than "0%" for a sliver.
fn percent(share: f64) -> String {
    match share * 100.0 {
        p if p < 1.0 => "under 1%".into(),
        p => format!("{p:.0}%"),
    }
}

/// One javelin's contour panel: levels every 10 deg over the grid's range, theta = 0 heavy.
fn contour_panel(en: &Entrant<'_>, e: &Evaluation, side: Side) -> ContourPanel {
    let g = en.grid;
    let (lo, hi) =
        g.theta_deg.iter().flatten().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
    let levels = if lo.is_finite() {
        ((lo / 10.0).ceil() as i64..=(hi / 10.0).floor() as i64)
            .map(|k| k as f64 * 10.0)
            .filter(|l| *l != 0.0)
            .collect()
    } else {
        Vec::new()
    };
    let row = e.rows.iter().min_by(|a, b| (a.speed_mps - g.vn).abs().total_cmp(&(b.speed_mps - g.vn).abs()));
    let mark = row.map(|r| {
        let a = r.at(side);
        (a.angle_deg, a.attack_deg)
    });
    ContourPanel {
        title: en.javelin().name.clone(),
        x_label: "release angle psi(0) (deg)".into(),
        xs: (0..g.angles.n).map(|i| g.angles.value(i)).collect(),
        y_label: "angle of attack alpha_K(0) (deg)".into(),
        ys: (0..g.attacks.n).map(|j| g.attacks.value(j)).collect(),
        values: g.theta_deg.clone(),
        levels,
        boundary: 0.0,
        shade_above: true,
        mark,
    }
}
