//! `javelin spread` and `javelin optimise --robust` (docs/variability.md).

use super::{ReleaseArgs, ReportFormat, out, write_or_fail};
use crate::batch::Outcome;
use crate::inputs::{PerVar, Var};
use crate::optimise::OptimiseOptions;
use crate::spread::{self, Objective, RobustOptimum, Spread};
use std::io::Write;
use std::path::PathBuf;

/// Parses `VAR=SD` (clap's value parser of `--sd`: its error is worded after the flag's name).
pub fn parse_sd(s: &str) -> Result<(Var, f64), String> {
    let (var, sd) = s.split_once('=').ok_or_else(|| format!("'{s}': expected VAR=SD, e.g. angle=2"))?;
    let var: Var = var.trim().parse().map_err(|e| format!("'{s}': {e}"))?;
    let sd: f64 = sd.trim().parse().map_err(|_| format!("'{s}': '{sd}' is not a number"))?;
    Ok((var, sd))
}

/// The variability of `spread` or `optimise --robust` that cannot be used, or a spread that could not be
/// drawn (exit 1), worded in its `Display`: the flag that gave the value.
#[derive(Debug)]
pub enum VariabilityError {
    /// `--from-throws` without `--athlete`.
    NeedsAthlete,
    /// `--athlete` without `--from-throws`.
    NeedsThrows,
    /// The athlete's throws in the file could none of them be flown.
    NoneFlown {
        /// The throws file as named.
        file: String,
        /// The athlete.
        athlete: String,
    },
    /// The athlete has too few throws for a standard deviation.
    TooFew {
        /// The throws file as named.
        file: String,
        /// The athlete.
        athlete: String,
        /// The throws flown.
        throws: usize,
    },
    /// The athlete's throws could not be flown.
    Scatter(crate::throws::ThrowsError),
    /// `--sd` given twice for one variable.
    Twice(Var),
    /// Neither `--sd` nor `--from-throws`.
    None,
    /// The spread refused its standard deviations, its draws or its centre.
    Spread(spread::SpreadError),
}

impl std::fmt::Display for VariabilityError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use spread::SpreadError as E;
        match self {
            VariabilityError::NeedsAthlete => f.write_str("--from-throws needs --athlete NAME (whose scatter to take)"),
            VariabilityError::NeedsThrows => f.write_str("--athlete applies with --from-throws FILE"),
            VariabilityError::NoneFlown { file, athlete } => {
                write!(f, "{file}: no throws by '{athlete}' could be flown")
            }
            VariabilityError::TooFew { file, athlete, throws } => {
                write!(f, "{file}: '{athlete}' has {throws} throw; a standard deviation needs 2 or more")
            }
            VariabilityError::Scatter(e) => e.fmt(f),
            VariabilityError::Twice(var) => write!(f, "--sd {var} is given twice"),
            VariabilityError::None => f.write_str(
                "no variability given: --sd VAR=SD (e.g. --sd angle=2 --sd attack=3) or --from-throws FILE --athlete \
                 NAME",
            ),
            VariabilityError::Spread(E::BadSd { var, sd, most }) => write!(
                f,
                "--sd {var}={}: a standard deviation of 0 to {} {} is expected",
                crate::text::num(*sd),
                crate::text::num(*most),
                var.spec().unit
            ),
            VariabilityError::Spread(E::BadDraws { n, allowed: [lo, hi] }) if *lo > 1 => {
                write!(f, "--n {n}: the robust search needs {lo} to {hi} draws")
            }
            VariabilityError::Spread(E::BadDraws { n, allowed: [lo, hi] }) => {
                write!(f, "--n {n}: expected {lo} to {hi} draws")
            }
            VariabilityError::Spread(other) => other.fmt(f),
        }
    }
}

impl std::error::Error for VariabilityError {}

/// An athlete's measured throws as the centre of a spread: the release, the javelin, and a line saying so.
pub struct Centre {
    /// The athlete's mean release.
    pub release: crate::flight::Release,
    /// The athlete's javelin.
    pub model: crate::catalog::Model,
    /// What the spread is centred on, in words.
    pub words: String,
}

/// The standard deviations: the athlete's from a throws file (speed, angle, attack, pitch rate, height),
/// then each `--sd` (which wins for its variable); with a throws file, the athlete's mean release and
/// javelin too, to centre the spread on.
pub fn sds(
    given: &[(Var, f64)],
    from_throws: Option<&PathBuf>,
    athlete: Option<&str>,
    model: &str,
) -> Result<(PerVar, Option<Centre>), super::CliError> {
    let mut sd = PerVar::new();
    let mut centre = None;
    match (from_throws, athlete) {
        (Some(file), Some(a)) => {
            let opts = crate::throws::ReadOptions { skip_bad: true, ..Default::default() };
            let (list, javelins, warnings) = super::throws::load(file, model, Some(a), &opts)?;
            warnings.print();
            let name = file.display().to_string();
            // Only the scatter: the throws flown (to leave out those that cannot be), not optimised or fitted.
            let scatter =
                crate::throws::athlete_scatter(&list, &javelins, model, &name, a, crate::throws::BadRows::Skip)
                    .map_err(VariabilityError::Scatter)?
                    .ok_or_else(|| VariabilityError::NoneFlown { file: name.clone(), athlete: a.to_string() })?;
            if scatter.throws < 2 {
                let throws = scatter.throws;
                return Err(VariabilityError::TooFew { file: name, athlete: a.to_string(), throws }.into());
            }
            for v in [Var::Speed, Var::Angle, Var::Attack, Var::PitchRate, Var::Height] {
                // To a thousandth, as measured numbers are worth (not 1.2454918707081155).
                sd.insert(v, (scatter.sd.get(v) * 1000.0).round() / 1000.0);
            }
            let r = scatter.centre;
            let m = javelins.models[scatter.javelin].1.clone();
            let words = format!(
                "centred on {a}'s mean release over {} throws: VN {:.2} m/s, psi(0) {:.1} deg, alpha_K(0) {:.1} deg, \
                    q(0) {:.1} deg/s, z(0) {:.2} m, with {}",
                scatter.throws,
                r.speed_mps,
                r.angle_deg,
                r.attack_deg,
                r.pitch_rate_dps,
                r.height_m,
                m.javelin().name
            );
            centre = Some(Centre { release: r, model: m, words });
        }
        (Some(_), None) => return Err(VariabilityError::NeedsAthlete.into()),
        (None, Some(_)) => return Err(VariabilityError::NeedsThrows.into()),
        (None, None) => {}
    }
    let mut seen = PerVar::new();
    for &(var, s) in given {
        if seen.insert(var, s).is_some() {
            return Err(VariabilityError::Twice(var).into());
        }
        sd.insert(var, s);
    }
    if sd.is_empty() {
        return Err(VariabilityError::None.into());
    }
    spread::check_sd(&sd).map_err(VariabilityError::Spread)?;
    Ok((sd, centre))
}

/// The release flags that `--from-throws` replaces by the athlete's mean, when one was given a value of
/// its own (the flags' defaults cannot be told from their absence; a default value is the same release).
/// `--model` stays: it is the javelin of the rows that name none.
fn release_flags_given(r: &super::ReleaseArgs) -> Vec<&'static str> {
    let d = super::ReleaseArgs::defaults();
    let mut given = Vec::new();
    for (flag, v, dv) in [
        ("--speed", r.speed, d.speed),
        ("--angle", r.angle, d.angle),
        ("--attack", r.attack, d.attack),
        ("--pitch-rate", r.pitch_rate, d.pitch_rate),
        ("--height", r.height, d.height),
    ] {
        if v != dv {
            given.push(flag);
        }
    }
    if r.fixed_speed {
        given.push("--fixed-speed");
    }
    given
}

/// The flags of `javelin spread`.
#[derive(clap::Args, Debug)]
pub struct SpreadArgs {
    #[command(flatten)]
    pub release: ReleaseArgs,
    /// A standard deviation, VAR=SD (repeatable), e.g. --sd angle=2 --sd attack=3.
    #[arg(long, value_parser = parse_sd)]
    pub sd: Vec<(Var, f64)>,
    /// Draws.
    #[arg(long, default_value_t = 10_000, value_parser = super::parse_whole::<usize>)]
    pub n: usize,
    /// The seed: the same seed gives the same numbers on any number of threads.
    #[arg(long, default_value_t = 1, value_parser = super::parse_whole::<u64>)]
    pub seed: u64,
    /// Take the standard deviations of an athlete's measured throws (with --athlete).
    #[arg(long)]
    pub from_throws: Option<PathBuf>,
    /// The athlete of --from-throws.
    #[arg(long)]
    pub athlete: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
    /// Write the SPREAD screen (histogram, statistics, scatter) to this PNG.
    #[arg(long)]
    pub hist: Option<PathBuf>,
    /// Write every draw to this new CSV file: index, the drawn release, range, first contact, status.
    #[arg(long)]
    pub draws: Option<PathBuf>,
}

/// The draws of a spread as CSV: one row a draw, with the release as drawn, its range and first contact
/// (empty when it has none) and its status: `tip` or `tail` (flown), `refused` (outside the inputs' hard
/// limits, part of the javelin at or below the ground, or a throw that comes down behind the thrower) or
/// `failed` (the flight itself failed: the model's error).
pub fn draws_csv(s: &Spread) -> String {
    let mut t = String::from(
        "index,speed_mps,angle_deg,attack_deg,pitch_rate_dps,height_m,wind_mps,range_m,first_contact,status\n",
    );
    for (i, d) in s.draws.iter().enumerate() {
        let r = &d.release;
        let (range, contact, status) = match d.outcome {
            Outcome::Landed(l) => (format!("{}", l.range_m), l.first_contact.as_str(), l.first_contact.as_str()),
            Outcome::Refused => (String::new(), "", "refused"),
            Outcome::Failed => (String::new(), "", "failed"),
        };
        // Numbers and fixed words only, made inert all the same: no cell of any CSV output is a formula.
        let cells = [
            i.to_string(),
            r.speed_mps.to_string(),
            r.angle_deg.to_string(),
            r.attack_deg.to_string(),
            r.pitch_rate_dps.to_string(),
            r.height_m.to_string(),
            r.wind_mps.to_string(),
            range,
            contact.to_string(),
            status.to_string(),
        ];
        t += &cells.iter().map(|c| crate::report::csv_inert(c)).collect::<Vec<_>>().join(",");
        t.push('\n');
    }
    t
}

pub fn run(a: SpreadArgs) -> Result<(), super::CliError> {
    a.release.no_dt("spread")?;
    let never = crate::files::Overwrite::Never;
    let mut outputs = Vec::new();
    if let Some(h) = &a.hist {
        outputs.push(super::OutFile {
            flag: "--hist",
            path: h,
            what: "the histogram",
            extensions: &["png"],
            overwrite: never,
            force: None,
        });
    }
    if let Some(d) = &a.draws {
        let what = "the draws";
        outputs.push(super::OutFile {
            flag: "--draws",
            path: d,
            what,
            extensions: &["csv"],
            overwrite: never,
            force: None,
        });
    }
    super::check_out_files(&outputs)?;
    let (sd, centre) = sds(&a.sd, a.from_throws.as_ref(), a.athlete.as_deref(), &a.release.model)?;
    let (model, release, env) = match centre {
        None => a.release.resolve()?,
        Some(c) => {
            let given = release_flags_given(&a.release);
            if !given.is_empty() {
                return Err(super::CliError::usage(format!(
                    "with --from-throws the spread is centred on the athlete's mean release: leave out {} (or use --sd \
                        alone)",
                    given.join(", ")
                )));
            }
            eprintln!("{}", c.words);
            let release = crate::flight::Release { wind_mps: a.release.wind, ..c.release };
            (c.model, release, a.release.environment()?)
        }
    };
    let bar = super::progress_bar(a.n as u64, "spread");
    let show = |done: usize, _total: usize| bar.set_position(done as u64);
    let s = spread::spread(&*model, &release, &env, spread::Draws { sd: &sd, n: a.n, seed: a.seed }, &show)
        .map_err(VariabilityError::Spread)?;
    bar.finish_and_clear();
    if let Some(f) = failures(s.p_failed, s.n, s.first_failure.as_ref()) {
        eprintln!("javelin: {f}");
    }
    let mut o = out();
    match a.format {
        ReportFormat::Json => {
            let mut meta = super::meta::Meta::new(&*model, &env, Some(release))
                .with("dt_s", crate::flight::DT_DEFAULT_S)
                .with("n", a.n)
                .with("seed", a.seed)
                .with("sd", super::meta::sds(&sd));
            // The throws file the standard deviations were taken from, by its SHA-256.
            if let Some(file) = &a.from_throws {
                meta = meta.with_input(super::meta::input(file)?);
            }
            let mut value = serde_json::to_value(&s).unwrap_or_default();
            if let Some(o) = value.as_object_mut() {
                o.insert("p10_m".into(), serde_json::Value::from(s.p10_m()));
                // The standard deviations by their keys with units (`pitch_rate_dps`), as in `meta`.
                o.insert("sd".into(), serde_json::Value::Object(super::meta::sds(&sd)));
            }
            write_or_fail(writeln!(o, "{}", meta.json(&value)))?
        }
        ReportFormat::Text => write_or_fail(o.write_all(text(&s, &model.javelin().name).as_bytes()))?,
    }
    if let Some(d) = &a.draws {
        crate::headless::write_new_file(d, draws_csv(&s).as_bytes())?;
    }
    if let Some(h) = &a.hist {
        let mut session = crate::screens::Session::bundled();
        session.select_loaded(&model);
        session.set_release(release);
        session.set_env(env);
        session.set_sd(Var::ALL.iter().map(|v| (*v, sd.get_or_zero(*v))).collect());
        session.show_spread(s);
        let app = crate::screens::App::with_screen(session, Box::new(crate::screens::SpreadScreen::new()));
        let png = app.render().png(crate::fb::Ink::Colour { phase: 0 }, 1)?;
        crate::headless::write_new_file(h, &png)?;
        eprintln!("wrote {}", h.display());
    }
    Ok(())
}

fn stats_line(label: &str, s: &Option<spread::Stats>) -> String {
    match s {
        Some(s) => format!(
            "{label:<14} mean {:>6.2}  sd {:>5.2}  p05 {:>6.2}  p25 {:>6.2}  p50 {:>6.2}  p75 {:>6.2}  p95 {:>6.2}\n",
            s.mean, s.sd, s.p05, s.p25, s.p50, s.p75, s.p95
        ),
        None => format!("{label:<14} no draws\n"),
    }
}

/// The line that says how many draws failed in the model and why the first did; `None` when none did.
pub fn failures(p_failed: f64, n: usize, first: Option<&crate::flight::FlightError>) -> Option<String> {
    if p_failed <= 0.0 {
        return None;
    }
    let count = (p_failed * n as f64).round() as usize;
    let why = first.map_or_else(String::new, |e| format!("; the first: {e}"));
    Some(format!(
        "FAILED: {count} of {n} draws ({:.1}%) were thrown but their flight failed (the model's error, not a refused \
            release){why}",
        100.0 * p_failed
    ))
}

/// The readable spread.
pub fn text(s: &Spread, javelin: &str) -> String {
    let sd: Vec<String> = s.sd.iter().map(|(k, v)| format!("{k} {v}")).collect();
    let mut t = format!("javelin {javelin}: {} draws, seed {}, sd {}\n\n", s.n, s.seed, sd.join(", "));
    t += &stats_line("range m", &s.range_m);
    t += &stats_line("tip first m", &s.valid_range_m);
    t += &format!(
        "\nP(valid) {:.4}   refused {:.4}   score {:.2} m (mean over all draws, a foul scoring 0)   p10 {:.2} m\n",
        s.p_valid,
        s.p_refused,
        s.score_m,
        s.p10_m()
    );
    if let Some(f) = failures(s.p_failed, s.n, s.first_failure.as_ref()) {
        t += &format!("{f}\n");
    }
    t
}

/// `optimise --robust --format json`: the thrower, the scatter, both optima judged under it.
#[derive(serde::Serialize)]
struct RobustReport<'a> {
    model: &'a str,
    speed_mps: f64,
    height_m: f64,
    wind_mps: f64,
    sd: std::collections::BTreeMap<&'static str, f64>,
    n: usize,
    seed: u64,
    objective: Objective,
    robust: &'a spread::Judged,
    nominal: &'a spread::Judged,
    candidates: usize,
}

/// A line of the robust table: label, value, decimals.
type Row = (&'static str, fn(&spread::Judged) -> f64, usize);

/// `optimise --robust`: the robust optimum beside the nominal one.
pub fn robust(
    args: &ReleaseArgs,
    opts: &OptimiseOptions,
    draws: spread::Draws<'_>,
    objective: Objective,
    format: ReportFormat,
) -> Result<(), super::CliError> {
    let spread::Draws { sd, n, seed } = draws;
    let (model, release, env) = args.resolve()?;
    let r: RobustOptimum =
        spread::robust_optimum(&*model, &release, &env, &spread::RobustSearch { sd, n, seed, objective }, opts)
            .map_err(VariabilityError::Spread)?;
    for (which, j) in [("nominal", &r.nominal), ("robust", &r.robust)] {
        if let Some(f) = failures(j.p_failed, n, j.first_failure.as_ref()) {
            eprintln!("javelin: the {which} release: {f}");
        }
    }
    let mut o = out();
    match format {
        ReportFormat::Json => {
            let report = RobustReport {
                model: &model.javelin().name,
                speed_mps: release.speed_mps,
                height_m: release.height_m,
                wind_mps: release.wind_mps,
                sd: sd.iter().map(|(v, s)| (super::meta::var_key(v), s)).collect(),
                n,
                seed,
                objective,
                robust: &r.robust,
                nominal: &r.nominal,
                candidates: r.candidates,
            };
            let meta = super::meta::Meta::new(&*model, &env, Some(release))
                .with("dt_s", crate::flight::DT_DEFAULT_S)
                .with("n", n)
                .with("seed", seed)
                .with("sd", super::meta::sds(sd))
                .with("max_flights", opts.max_flights)
                .with("hold", opts.hold.iter().map(|v| v.key()).collect::<Vec<_>>());
            write_or_fail(writeln!(o, "{}", meta.json(&report)))
        }
        ReportFormat::Text => {
            let sds: Vec<String> = sd.iter().map(|(v, s)| format!("{v} {s}")).collect();
            let mut t = format!(
                "javelin {}: VN {:.2} m/s, z(0) {:.2} m, wind {:.1} m/s; scatter sd {} ({n} draws, seed {seed})\n\n",
                model.javelin().name,
                release.speed_mps,
                release.height_m,
                release.wind_mps,
                sds.join(", ")
            );
            t += "                     nominal     robust\n";
            let rows: [Row; 7] = [
                ("psi(0)       deg ", |j| j.angle_deg, 2),
                ("alpha_K(0)   deg ", |j| j.attack_deg, 2),
                ("q(0)       deg/s ", |j| j.pitch_rate_dps, 2),
                ("nominal range  m ", |j| j.range_m, 2),
                ("score          m ", |j| j.score_m, 2),
                ("P(valid)         ", |j| j.p_valid, 4),
                ("p10            m ", |j| j.p10_m, 2),
            ];
            for (label, get, d) in rows {
                t += &format!("{label}  {:>9.d$}  {:>9.d$}\n", get(&r.nominal), get(&r.robust));
            }
            let what = match objective {
                Objective::Score => "expected score",
                Objective::P10 => "10th percentile of the score",
            };
            t += &format!(
                "\nthe robust release maximises the {what}: {:+.2} m of score for {:+.2} m of nominal range ({} \
                    candidates x {n} draws)\n",
                r.robust.score_m - r.nominal.score_m,
                r.robust.range_m - r.nominal.range_m,
                r.candidates
            );
            write_or_fail(o.write_all(t.as_bytes()))
        }
    }
}
