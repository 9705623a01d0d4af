//! `models` and `help`: the javelins that can be found, shown and checked, and the inputs' HELP.

use super::{ModelsAction, ReportFormat, out, write_or_fail};
use crate::catalog::{self, Model};
use crate::inputs::{self, Var};
use crate::text::printable;
use std::io::Write;

/// `models show --format json`: the model as it was read.
#[derive(serde::Serialize)]
struct ModelShow<'a> {
    kind: &'static str,
    javelin: &'a crate::aero::Javelin,
    reference: &'a crate::aero::AeroReference,
    notes: Vec<String>,
    rules: String,
}

pub fn models(action: ModelsAction) -> Result<(), super::CliError> {
    let mut o = out();
    match action {
        ModelsAction::List => {
            let (entries, problems) = catalog::list_with_problems();
            for p in problems {
                eprintln!("javelin: not listed: {}", catalog::one_line(&p));
            }
            // Key, name, where from: the columns as wide as their longest entry.
            let mut rows: Vec<[String; 3]> = Vec::new();
            for e in entries {
                let loaded = match e.source.path() {
                    None => catalog::bundled(&e.key).ok_or_else(|| "not bundled".to_string()),
                    Some(path) => catalog::load_path(path).map_err(|e| e.to_string()),
                };
                let shadows = e.source.path().is_some() && catalog::bundled(&e.key).is_some();
                let mut origin = match e.source.path() {
                    None => "bundled".to_string(),
                    Some(path) => catalog::one_line(&path.display().to_string()),
                };
                if shadows {
                    origin += &format!(" (the name {} loads this file, not the bundled one)", e.key);
                }
                // Each row is one line: a name or an error of several lines is escaped onto it.
                match loaded {
                    Ok(m) => rows.push([catalog::one_line(&e.key), catalog::one_line(&m.javelin().name), origin]),
                    Err(err) => rows.push([
                        catalog::one_line(&e.key),
                        "?".into(),
                        format!("{origin} (broken: {})", catalog::one_line(&err.to_string().replace('\n', "; "))),
                    ]),
                }
            }
            let width = |k: usize| rows.iter().map(|r| r[k].chars().count()).max().unwrap_or(0);
            let (wk, wn) = (width(0), width(1));
            let t: String = rows.iter().map(|[k, n, o]| format!("{k:<wk$}  {n:<wn$}  {o}\n")).collect();
            write_or_fail(o.write_all(printable(&t).as_bytes()))
        }
        ModelsAction::Show { name, format: ReportFormat::Text } => {
            let m = catalog::find(&name)?;
            write_or_fail(o.write_all(printable(&describe(&m)).as_bytes()))
        }
        ModelsAction::Show { name, format: ReportFormat::Json } => {
            let m = catalog::find(&name)?;
            let show = ModelShow {
                kind: m.kind(),
                javelin: m.javelin(),
                reference: m.reference(),
                notes: m.notes(),
                rules: crate::rules::check(m.javelin()).summary(),
            };
            let meta = super::meta::Meta::of_model(&*m);
            write_or_fail(writeln!(o, "{}", meta.json(&show)))
        }
        ModelsAction::Check { files } => {
            let mut failed = 0;
            for f in &files {
                let started = std::time::Instant::now();
                match catalog::load_path(&catalog::resolve_file(f)) {
                    Ok(m) => check_one(&mut o, f, &m, started),
                    Err(e) => {
                        failed += 1;
                        eprintln!("{}", printable(&e.to_string()));
                    }
                }
            }
            if failed > 0 { Err(super::CliError::InvalidModels { failed, files: files.len() }) } else { Ok(()) }
        }
    }
}

/// What `models check` says of one file that reads: ok (or the rules of shape it breaks), the rules of size,
/// each rule of shape broken with its value and limit and what is not checked, and a plugin's probe time.
fn check_one(o: &mut impl Write, f: &std::path::Path, m: &Model, started: std::time::Instant) {
    // A profile: its rules of shape too, each broken one with its value and limit.
    let shape = shape_checks(&catalog::resolve_file(f));
    let broken = shape.iter().flatten().filter(|c| !c.kept).count();
    let head = if broken == 0 { "ok".to_string() } else { format!("read, but it breaks {broken} rule(s) of shape") };
    let _ = writeln!(o, "{}", printable(&format!("{}: {head}: {}", f.display(), describe_short(m))));
    // The rules: reported, not an error (a non-conforming prototype still flies).
    let rules = crate::rules::check(m.javelin());
    let _ = writeln!(o, "{}", printable(&format!("{}: rules: {}", f.display(), rules.summary())));
    if let Some(checks) = &shape {
        let kept = checks.len() - broken;
        let _ = writeln!(o, "{}: rules of shape: {kept} of {} kept", f.display(), checks.len());
        for c in checks.iter().filter(|c| !c.kept) {
            let line = format!(
                "{}: rules of shape: broken: {} {:.2} {}: allowed {} ({})",
                f.display(),
                c.rule,
                c.value,
                c.unit,
                c.limit,
                c.citation
            );
            let _ = writeln!(o, "{}", printable(&line));
        }
        let _ = writeln!(o, "{}: rules of shape: {}", f.display(), crate::profile::NOT_CHECKED);
    }
    if m.kind() == "plugin" {
        // The probe is 365 calls; a flight makes about 350. Timed here, in the binary: the
        // library reads no clock.
        let per_call_us = started.elapsed().as_secs_f64() * 1e6 / 365.0;
        let _ = writeln!(o, "{}: probe: {per_call_us:.2} us a call", f.display());
        if per_call_us > SLOW_PLUGIN_US {
            eprintln!(
                "warning: {}: the plugin takes {per_call_us:.1} us a call: a flight would take \
                    about {:.1} ms and a map minutes (a table lookup takes under 0.1 us)",
                f.display(),
                per_call_us * 350.0 / 1000.0
            );
        }
    }
}

/// A plugin slower than this a call (us) gets a warning from `models check`.
pub const SLOW_PLUGIN_US: f64 = 20.0;

fn describe_short(m: &Model) -> String {
    let j = m.javelin();
    let mut s = format!("'{}' by {} ({}, {:.3} kg, {:.2} m)", j.name, j.maker, m.kind(), j.mass_kg, j.length_m);
    for n in m.notes() {
        s += &format!("; {n}");
    }
    s
}

fn describe(m: &Model) -> String {
    let j = m.javelin();
    let r = m.reference();
    let mut t = format!(
        "name                 {}\nmaker                {}\nrules                {}\n",
        j.name, j.maker, j.rules
    );
    t += &format!("kind                 {}\norigin               {}\n", m.kind(), m.source());
    for n in m.notes() {
        t += &format!("note                 {n}\n");
    }
    t += &format!(
        "mass                 {} kg\nlength               {} m\ndiameter             {} m\n",
        j.mass_kg, j.length_m, j.diameter_m
    );
    t += &format!("CG from tip          {} m\npitch inertia        {} kg m^2\n", j.cg_from_tip_m, j.pitch_inertia_kgm2);
    t +=
        &format!("reference area       {} m^2\nreference length     {} m\n", r.reference_area_m2, r.reference_length_m);
    t += &format!(
        "moment reference     {} m from tip\npitch damping Cmq    {}\n",
        r.moment_reference_from_tip_m, r.pitch_damping_cmq
    );
    t += "\nalpha_deg      CL        CD        CM    (at 25 m/s)\n";
    for a in (-2..=18).map(|i| f64::from(i) * 5.0) {
        match m.coefficients(a.to_radians(), 25.0) {
            Ok(l) => {
                t += &format!(
                    "{a:>9.1} {:>9.5} {:>9.5} {:>9.5}\n",
                    l.coefficients.cl, l.coefficients.cd, l.coefficients.cm
                )
            }
            Err(e) => t += &format!("{a:>9.1} error: {e}\n"),
        }
    }
    t
}

/// `javelin help columns`: every column of `fly --format csv` with its unit, frame and meaning.
pub fn columns() -> Result<(), super::CliError> {
    let mut t =
        String::from("The columns of `javelin fly --format csv` (one row per RK4 step, the last at contact):\n\n");
    t += &format!("{:<14} {:<6} {:<6} meaning\n", "column", "unit", "frame");
    for ((name, unit, _), (_, frame, meaning)) in crate::flight::SAMPLE_COLUMNS.iter().zip(crate::flight::COLUMN_HELP) {
        let unit = if unit.is_empty() { "-" } else { unit };
        t += &format!("{:<14} {:<6} {:<6} {meaning}\n", super::flights::column_name(name, unit), unit, frame);
    }
    t += "\nFrames: earth = axes fixed to the ground (x forward, z up, from the release point); air = relative to \
        the\nmoving air, wind included; body = about the javelin's own axis and its CG.\n";
    write_or_fail(out().write_all(t.as_bytes()))
}

pub fn help(var: Option<Var>) -> Result<(), super::CliError> {
    let vars: Vec<Var> = match var {
        Some(v) => vec![v],
        None => Var::ALL.to_vec(),
    };
    let mut t = String::new();
    for v in &vars {
        let s = v.spec();
        t += &format!("{} {} ({}), --{}\n", s.name, s.symbol, s.unit, s.key);
        t += &format!("  {}\n", s.plain);
        t += &format!("  Science: {}\n", s.science);
        t += &format!("  Typical: {}\n", s.typical);
        t += &format!(
            "  Usual range {} to {} {} (a caution outside); limits {}\n\n",
            s.usual[0],
            s.usual[1],
            s.unit,
            s.limits_text()
        );
    }
    if var.is_none() {
        t += "Sets of realistic inputs (VN, psi(0), alpha_K(0), q(0), z(0), Vw):\n";
        for p in inputs::presets() {
            t += &format!(
                "  {:<22} {:<20} {:>5.1} {:>5.1} {:>5.1} {:>6.1} {:>5.2} {:>5.1}  {}\n",
                p.name,
                p.model,
                p.speed_mps,
                p.angle_deg,
                p.attack_deg,
                p.pitch_rate_dps,
                p.height_m,
                p.wind_mps,
                p.note
            );
        }
    }
    write_or_fail(out().write_all(t.as_bytes()))
}

/// The rules of shape tried on a profile file (None for a model file or one that cannot be read).
fn shape_checks(path: &std::path::Path) -> Option<Vec<crate::profile::ShapeCheck>> {
    let text = crate::files::read_text(path).ok()?;
    if !crate::profile::is_profile(&text) {
        return None;
    }
    crate::profile::Profile::from_toml(&text, &path.display().to_string()).ok().map(|p| p.shape_checks())
}
