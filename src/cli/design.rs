//! `javelin design`: a javelin from its profile (docs/design.md): mass properties, the table's key
//! numbers, the calibration where the javelin has a bundled table, the optima at the evaluate VNs, the rules.

use super::{ReportFormat, out, write_or_fail};
use crate::aero::{AeroModel, ModelSource};
use crate::catalog;
use crate::flight::Environment;
use crate::profile::{self, Profile};
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// The flags of `javelin design`.
#[derive(clap::Args, Debug)]
pub struct DesignArgs {
    /// The profile: a file, or a bundled profile's name (apollo-men-800-profile, old-rules-men-800-profile,
    /// women-600).
    pub profile: String,
    /// Write the table computed from the profile to this new format-1 model file (TOML).
    #[arg(long)]
    pub write_table: Option<PathBuf>,
    /// Search the legal javelin with the best expected score over the evaluate VNs (the CG, the grip's
    /// place, the tail's diameter), and report it as a profile.
    #[arg(long)]
    pub optimise: bool,
    /// With --optimise: write the best design to this new profile file (TOML).
    #[arg(long)]
    pub write_design: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

/// The most designs `--optimise` scores.
const MAX_DESIGNS: usize = 300;

/// What `--optimise` found.
#[derive(Serialize)]
struct DesignReport {
    start_score_m: f64,
    score_m: f64,
    gain_m: f64,
    cg_from_tip_m: [f64; 2],
    grip_shift_m: f64,
    tail_scale: f64,
    binding: Vec<String>,
    stability: profile::Stability,
    designs: usize,
    draws_per_speed: usize,
    profile_toml: String,
}

/// Why `design --optimise` wrote nothing (exit 1), worded in its `Display`.
#[derive(Debug)]
pub enum OptimiseError {
    /// The search itself failed.
    Search(crate::design::DesignError),
    /// The design found reads back, but not as itself.
    NotItself,
    /// The design found does not read back.
    ReadBack(crate::table::DataErrors),
}

impl std::fmt::Display for OptimiseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OptimiseError::Search(e) => write!(f, "--optimise: {e}"),
            OptimiseError::NotItself => {
                f.write_str("--optimise: the design found does not read back as itself; nothing written")
            }
            OptimiseError::ReadBack(e) => {
                write!(f, "--optimise: the design found does not read back ({e}); nothing written")
            }
        }
    }
}

impl std::error::Error for OptimiseError {}

/// A profile that `design` cannot read, or flags and outputs of `design` that cannot be used (exit 1), worded
/// in its `Display`.
#[derive(Debug)]
pub enum DesignCliError {
    /// `--write-design` without `--optimise`.
    WriteDesignNeedsOptimise,
    /// A bundled name that is a table model, not a profile: the name, and the bundled profiles.
    TableNotProfile {
        /// The name given.
        name: String,
        /// The bundled profiles.
        profiles: Vec<&'static str>,
    },
    /// A file that is not a profile (no `[profile]` table).
    NotProfile(PathBuf),
    /// A profile that does not read.
    Profile(crate::table::DataErrors),
    /// An output that could not be written: its flag, what the writer said, and whether an output written
    /// before it was taken back.
    Write {
        /// The flag that named the file.
        flag: &'static str,
        /// What the writer said.
        error: crate::files::WriteError,
        /// Whether an output written before it was removed again.
        taken_back: bool,
    },
}

impl std::fmt::Display for DesignCliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DesignCliError::WriteDesignNeedsOptimise => {
                f.write_str("--write-design writes what --optimise finds: give --optimise")
            }
            DesignCliError::TableNotProfile { name, profiles } => write!(
                f,
                "{name} is a bundled table model, not a profile: design reads a javelin's outline (docs/design.md); \
                    the bundled profiles are {}",
                profiles.join(", ")
            ),
            DesignCliError::NotProfile(path) => {
                write!(f, "{}: not a profile (a profile has a [profile] table: docs/design.md)", path.display())
            }
            DesignCliError::Profile(e) => e.fmt(f),
            DesignCliError::Write { flag, error, taken_back } => {
                write!(f, "{flag} {error}{}", if *taken_back { " (nothing written)" } else { "" })
            }
        }
    }
}

impl std::error::Error for DesignCliError {}

fn design(p: &Profile) -> Result<DesignReport, OptimiseError> {
    let bar = super::progress_bar(MAX_DESIGNS as u64, "design");
    bar.set_message("designs scored");
    let progress = |done: usize, _total: usize| bar.set_position(done as u64);
    let d = crate::design::optimise_design(p, &profile::CALIBRATED, &SPEEDS, MAX_DESIGNS, &progress)
        .map_err(OptimiseError::Search)?;
    bar.finish_and_clear();
    let mut toml = format!(
        "# The best design found by `javelin design --optimise` from {}: expected score {:.2} m over VN 24 to 32 \
            m/s\n# ({:+.2} m over the start).\n",
        p.name,
        d.score_m,
        d.score_m - d.start_score_m
    );
    let mut designed = d.profile.clone();
    let named = format!("{} (optimised design)", p.name);
    if named.chars().count() <= crate::text::MAX_TEXT_CHARS {
        designed.name = named;
    }
    toml += &designed.to_toml();
    // What is written reads back as the design, or nothing is written.
    match Profile::from_toml(&toml, "the design") {
        Ok(back) if back == designed => {}
        Ok(_) => return Err(OptimiseError::NotItself),
        Err(e) => return Err(OptimiseError::ReadBack(e)),
    }
    Ok(DesignReport {
        start_score_m: d.start_score_m,
        score_m: d.score_m,
        gain_m: d.score_m - d.start_score_m,
        cg_from_tip_m: [d.start_knobs.cg_from_tip_m, d.knobs.cg_from_tip_m],
        grip_shift_m: d.knobs.grip_shift_m,
        tail_scale: d.knobs.tail_scale,
        binding: d.binding,
        stability: profile::Stability::of(
            &d.profile.model(&profile::CALIBRATED, ModelSource::Made { origin: format!("the design from {}", p.name) }),
        ),
        designs: d.designs,
        draws_per_speed: crate::design::DESIGN_DRAWS,
        profile_toml: toml,
    })
}

/// The VNs the optima are found at (the evaluate default).
const SPEEDS: [f64; 5] = [24.0, 26.0, 28.0, 30.0, 32.0];

/// CD at 0 deg term by term at the key numbers' speed, on the model's reference area (length x largest
/// diameter): where the drag is.
#[derive(Serialize)]
struct Drag {
    friction: f64,
    grip: f64,
    tip: f64,
    base: f64,
    total: f64,
}

impl Drag {
    fn of(p: &Profile) -> Drag {
        let d = p.drag_terms(profile::CALIBRATION_SPEED_MPS);
        Drag { friction: d.friction, grip: d.grip, tip: d.tip, base: d.base, total: d.total() }
    }
}

#[derive(Serialize)]
struct Calibration {
    against: String,
    cl_rms: f64,
    cd_rms: f64,
    cm_rms: f64,
}

/// The optimum at one VN; the range and first contact are null, and `no_flight` says why, where the javelin
/// gives no flight there.
#[derive(Serialize)]
struct Optimum {
    speed_mps: f64,
    range_m: Option<f64>,
    first_contact: Option<&'static str>,
    no_flight: Option<String>,
}

#[derive(Serialize)]
struct Report {
    mass_kg: f64,
    cg_from_tip_m: f64,
    pitch_inertia_kgm2: f64,
    key: profile::KeyNumbers,
    stability: profile::Stability,
    drag: Drag,
    calibration: Option<Calibration>,
    optima: Vec<Optimum>,
    rules: crate::rules::RulesReport,
    #[serde(skip_serializing_if = "Option::is_none")]
    design: Option<DesignReport>,
}

/// Reads the profile: a bundled one by name, else a file (in the model folders by its name, or a path).
fn read(name: &str) -> Result<(Profile, String, Option<String>), super::CliError> {
    if let Some(text) = catalog::bundled_text(name) {
        if !profile::is_profile(text) {
            let profiles = bundled_profiles();
            return Err(DesignCliError::TableNotProfile { name: name.to_string(), profiles }.into());
        }
        let p = Profile::from_toml(text, &format!("bundled:{name}")).map_err(DesignCliError::Profile)?;
        return Ok((p, format!("bundled:{name}"), Some(name.to_string())));
    }
    let path = catalog::resolve_file(std::path::Path::new(name));
    let text = crate::files::read_text(&path)?;
    if !profile::is_profile(&text) {
        // A file that is not TOML at all is said to be that, at its line, rather than "not a profile".
        if let Err(e) = text.parse::<toml::Table>() {
            let errors = crate::table::syntax_error(&text, &path.display().to_string(), &e);
            return Err(DesignCliError::Profile(errors).into());
        }
        return Err(DesignCliError::NotProfile(path).into());
    }
    let stem = path.file_stem().and_then(|s| s.to_str()).map(str::to_string);
    let p = Profile::from_toml(&text, &path.display().to_string()).map_err(DesignCliError::Profile)?;
    Ok((p, path.display().to_string(), stem))
}

/// The bundled profiles' names (what `design` reads by name).
fn bundled_profiles() -> Vec<&'static str> {
    catalog::BUNDLED
        .iter()
        .chain(&catalog::BUNDLED_PROFILES)
        .filter(|(_, text)| profile::is_profile(text))
        .map(|(name, _)| *name)
        .collect()
}

/// The optimum range at each of the evaluate VNs, or why there is no flight: the searches stepped together
/// through the batch (`optimise_many`: the optima of a search each), without the sensitivities (the report
/// shows none).
fn optima_of(model: &dyn crate::aero::AeroModel) -> Vec<Optimum> {
    use crate::optimise::{self, OptimiseOptions, Sensitivities};
    let env = Environment::default();
    let starts: Vec<_> = SPEEDS.iter().map(|&vn| crate::evaluate::start(vn, 1.8)).collect();
    let found = optimise::optimise_many_with(model, &starts, &env, &OptimiseOptions::default(), Sensitivities::Skipped);
    SPEEDS
        .iter()
        .zip(found)
        .map(|(&vn, found)| match found {
            Ok(o) => Optimum {
                speed_mps: vn,
                range_m: Some(o.optimum.range_m),
                first_contact: Some(o.optimum.first_contact.as_str()),
                no_flight: None,
            },
            Err(e) => Optimum { speed_mps: vn, range_m: None, first_contact: None, no_flight: Some(e.to_string()) },
        })
        .collect()
}

/// The rule set's fields and the profile's rules of shape, one report.
fn rules_of(j: &crate::aero::Javelin, p: &Profile) -> crate::rules::RulesReport {
    let mut r = crate::rules::check(j);
    r.violations.extend(p.shape_violations());
    if r.conforms.is_some() {
        r.conforms = Some(r.violations.is_empty());
    }
    r
}

pub fn run(a: DesignArgs) -> Result<(), super::CliError> {
    // Every output is checked before the first is written: a refused --write-design leaves no table behind.
    if a.write_design.is_some() && !a.optimise {
        return Err(DesignCliError::WriteDesignNeedsOptimise.into());
    }
    let new = |flag, path, what| super::OutFile::new(flag, path, what, &["toml"]);
    let table = a.write_table.as_deref().map(|p| new("--write-table", p, "the table (a format-1 model)"));
    let design_out = a.write_design.as_deref().map(|p| new("--write-design", p, "the design (a profile)"));
    super::check_out_files(&table.into_iter().chain(design_out).collect::<Vec<_>>())?;
    let (p, file, stem) = read(&a.profile)?;
    let source = if file.starts_with("bundled:") {
        ModelSource::Bundled { name: a.profile.clone() }
    } else {
        ModelSource::File { path: PathBuf::from(&file) }
    };
    let model = p.model(&profile::CALIBRATED, source);
    let j = model.javelin().clone();
    let key = profile::KeyNumbers::of(&model);
    // Against the bundled table of the same javelin, where there is one (NAME-profile against NAME).
    let calibration = stem.as_deref().and_then(|s| s.strip_suffix("-profile")).and_then(catalog::bundled).map(|t| {
        let [cl_rms, cd_rms, cm_rms] = profile::rms_against(&model, &*t, profile::CALIBRATION_SPEED_MPS);
        Calibration { against: t.javelin().name.clone(), cl_rms, cd_rms, cm_rms }
    });
    let optima = optima_of(&model);
    let report = Report {
        mass_kg: j.mass_kg,
        cg_from_tip_m: j.cg_from_tip_m,
        pitch_inertia_kgm2: j.pitch_inertia_kgm2,
        key,
        stability: profile::Stability::of(&model),
        drag: Drag::of(&p),
        calibration,
        optima,
        rules: rules_of(&j, &p),
        design: if a.optimise { Some(design(&p)?) } else { None },
    };
    // The outputs, all or none: a second that fails takes back the first (written new a moment ago).
    let mut writes: Vec<(&str, &std::path::Path, String)> = Vec::new();
    if let Some(path) = &a.write_table {
        let text = format!(
            "# The table of {} computed from its profile ({file}) by `javelin design`.\n{}",
            j.name,
            model.to_toml()
        );
        writes.push(("--write-table", path, text));
    }
    if let (Some(path), Some(d)) = (&a.write_design, &report.design) {
        writes.push(("--write-design", path, d.profile_toml.clone()));
    }
    let mut written: Vec<&std::path::Path> = Vec::new();
    for (flag, path, text) in &writes {
        if let Err(error) = crate::files::write_file(path, text.as_bytes(), crate::files::Overwrite::Never) {
            for w in &written {
                let _ = std::fs::remove_file(w);
            }
            return Err(DesignCliError::Write { flag, error, taken_back: !written.is_empty() }.into());
        }
        written.push(path);
    }
    for path in &written {
        eprintln!("wrote {}", path.display());
    }
    let mut o = out();
    match a.format {
        ReportFormat::Json => {
            let meta = super::meta::Meta::new(&model, &Environment::default(), None)
                .with("profile", &file)
                .with("constants", "calibrated on apollo-men-800-profile");
            write_or_fail(writeln!(o, "{}", meta.json(&report)))
        }
        ReportFormat::Text => write_or_fail(o.write_all(text(&j.name, &file, &report).as_bytes())),
    }
}

/// The static margins at their incidences: "+0.050 m at 2 deg, +0.055 m at 5 deg, +0.070 m at 10 deg".
fn margins(s: &profile::Stability) -> String {
    let each: Vec<String> =
        s.margins.iter().map(|m| format!("{:+.3} m at {} deg", m.static_margin_m, m.alpha_deg)).collect();
    each.join(", ")
}

fn text(name: &str, file: &str, r: &Report) -> String {
    let k = &r.key;
    let mut t = format!("{name} ({file})\n\n");
    t += &format!(
        "mass {:.3} kg, CG {:.3} m from the tip, pitch inertia {:.4} kg m^2\n",
        r.mass_kg, r.cg_from_tip_m, r.pitch_inertia_kgm2
    );
    t += &format!(
        "CL at 10 deg {:.4}, CM at 10 deg {:.5}, CD at 0 deg {:.4}\ncentre of pressure {:.3} m from the tip at 5 deg, \
            {:.3} m at 30 deg\n",
        k.cl_10deg, k.cm_10deg, k.cd_0deg, k.cp_5deg_from_tip_m, k.cp_30deg_from_tip_m,
    );
    t += &format!("static margin {}: {}\n", margins(&r.stability), r.stability.words());
    let d = &r.drag;
    t += &format!(
        "drag at 0 deg and {} m/s (CD on length x largest diameter): friction {:.6}, grip {:.6}, tip {:.6}, base \
            {:.6}; total {:.6}\n",
        profile::CALIBRATION_SPEED_MPS,
        d.friction,
        d.grip,
        d.tip,
        d.base,
        d.total
    );
    match &r.calibration {
        Some(c) => {
            t += &format!(
                "against the bundled table of {}: RMS CL {:.4}, CD {:.4}, CM {:.5} over alpha 0 to 40 deg\n",
                c.against, c.cl_rms, c.cd_rms, c.cm_rms
            )
        }
        None => t += "no bundled table of this javelin to compare with\n",
    }
    t += "\noptimum range (DSC from psi(0) 35, alpha_K(0) 0, q(0) 0; z(0) 1.80 m, no wind)\n";
    for o in &r.optima {
        t += &match (o.range_m, o.first_contact, &o.no_flight) {
            (Some(range), Some(end), _) => format!("  VN {:>4.1} m/s  {range:>6.2} m  {end}\n", o.speed_mps),
            (_, _, why) => format!(
                "  VN {:>4.1} m/s  no flight: {}\n",
                o.speed_mps,
                why.as_deref().unwrap_or("no optimum was found")
            ),
        };
    }
    t += &format!("\nrules: {}\n", r.rules.summary());
    if let Some(d) = &r.design {
        t += &format!(
            "\nthe best legal design ({} designs scored, {} draws a VN, the same for each): expected score {:.2} m, \
             {:+.2} m over the start's {:.2} m\n  CG {:.3} -> {:.3} m from the tip (mass moved between head and tail); \
             grip moved {:+.3} m; tail diameter x {:.3} at the tail\n  static margin {}: {}\n  rules that bind: \
             {}\n\n{}",
            d.designs,
            d.draws_per_speed,
            d.score_m,
            d.gain_m,
            d.start_score_m,
            d.cg_from_tip_m[0],
            d.cg_from_tip_m[1],
            d.grip_shift_m,
            d.tail_scale,
            margins(&d.stability),
            d.stability.words(),
            if d.binding.is_empty() {
                "none (the search stopped inside the rules)".into()
            } else {
                d.binding.join("; ")
            },
            d.profile_toml
        );
    }
    t
}
