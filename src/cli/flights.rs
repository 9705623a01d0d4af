//! `fly`, `optimise` and `map`: one release, its optimum, and a grid of releases, with their reports.

use super::meta::Meta;
use super::{Format, Held, ReleaseArgs, ReportFormat, out, progress_bar, write_or_fail};
use crate::catalog::Model;
use crate::flight::{self, Flight, Release, SAMPLE_COLUMNS};
use crate::inputs::Var;
use crate::optimise::{self, Axis, OptimiseOptions};
use std::io::Write;
use std::path::PathBuf;

/// The readable summary of a flight.
pub fn summary_text(model: &Model, f: &Flight) -> String {
    let s = &f.summary;
    let r = &f.release;
    let landing = match s.first_contact {
        flight::End::Tip => "tip first (valid throw)",
        flight::End::Tail => "tail first (flat landing: a foul)",
    };
    let mut t = String::new();
    t += &format!("javelin        {}\n", model.javelin().name);
    t += &format!("release        {}\n", r.describe());
    t += &format!("distance       {:.2} m\n", s.range_m);
    t += &format!("landing        {landing}\n");
    t += &format!(
        "landing angle  theta {:.1} deg, gamma {:.1} deg, alpha {:.1} deg\n",
        s.landing_theta_deg, s.landing_gamma_deg, s.landing_alpha_deg
    );
    t += &format!("flight time    {:.3} s\n", s.flight_time_s);
    t += &format!("apex           {:.2} m at x = {:.1} m\n", s.apex_m, s.apex_x_m);
    if s.clamped_steps > 0 {
        t += &format!("note           alpha was outside the model's table in {} steps (clamped)\n", s.clamped_steps);
    }
    t
}

/// A sample column's CSV name: its name and unit (`u_mps`, `M_Nm`, `CL`).
pub fn column_name(name: &str, unit: &str) -> String {
    if unit.is_empty() || unit == "-" { name.to_string() } else { format!("{name}_{}", unit_key(unit)) }
}

pub fn fly(args: &ReleaseArgs, format: Format) -> Result<(), super::CliError> {
    let (model, release, env) = args.resolve()?;
    let settings = args.settings()?;
    let f = flight::simulate(&*model, &release, &env, &settings)?;
    let mut o = out();
    match format {
        Format::Text => write_or_fail(write!(o, "{}", summary_text(&model, &f))),
        Format::Json => {
            let report = FlyReport {
                model: &model.javelin().name,
                model_origin: model.source().to_string(),
                release: &f.release,
                summary: &f.summary,
                rho_kgm3: env.rho_kgm3,
                dt_s: settings.dt_s,
            };
            let meta = Meta::new(&*model, &env, Some(release)).with("dt_s", settings.dt_s);
            write_or_fail(writeln!(o, "{}", meta.json(&report)))
        }
        Format::Csv => {
            let header: Vec<String> = SAMPLE_COLUMNS.iter().map(|(n, u, _)| column_name(n, u)).collect();
            let rows: Vec<Vec<String>> = f
                .samples
                .iter()
                .map(|s| SAMPLE_COLUMNS.iter().map(|(_, _, get)| format!("{}", get(s))).collect())
                .collect();
            write_or_fail(o.write_all(csv_table(&header, &rows)?.as_bytes()))
        }
    }
}

/// `fly --format json`: the javelin, the release, the summary's fields and the settings, one object.
#[derive(serde::Serialize)]
struct FlyReport<'a> {
    model: &'a str,
    model_origin: String,
    release: &'a Release,
    #[serde(flatten)]
    summary: &'a flight::Summary,
    rho_kgm3: f64,
    dt_s: f64,
}

/// `optimise --format json`.
#[derive(serde::Serialize)]
struct OptimiseReport<'a> {
    model: &'a str,
    speed_mps: f64,
    height_m: f64,
    wind_mps: f64,
    input: &'a optimise::Point,
    optimum: &'a optimise::Point,
    gain_m: f64,
    evaluations: usize,
    held: &'a [Var],
    valid_only: bool,
    sensitivity: Sensitivities<'a>,
}

/// The sensitivities at both points.
#[derive(serde::Serialize)]
struct Sensitivities<'a> {
    input: &'a [optimise::Sensitivity],
    optimum: &'a [optimise::Sensitivity],
}

/// A header and rows as CSV text (the csv crate: quoting where a field needs it), every cell made inert
/// to a spreadsheet ([`crate::report::csv_inert`]).
pub fn csv_table(header: &[String], rows: &[Vec<String>]) -> Result<String, CsvError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let inert = |r: &[String]| r.iter().map(|c| crate::report::csv_inert(c).into_owned()).collect::<Vec<_>>();
    w.write_record(inert(header))?;
    for r in rows {
        w.write_record(inert(r))?;
    }
    Ok(String::from_utf8(w.into_inner().map_err(|e| CsvError::Flush(e.into_error()))?)?)
}

/// A CSV text that could not be made (the csv crate's error, worded in [`CsvError`]'s `Display`).
#[derive(Debug)]
pub enum CsvError {
    /// A record the writer or the reader refused.
    Record(csv::Error),
    /// The writer's buffer that could not be flushed.
    Flush(std::io::Error),
    /// Text that is not UTF-8.
    Utf8(std::string::FromUtf8Error),
}

impl std::fmt::Display for CsvError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CsvError::Record(e) => write!(f, "cannot write CSV: {e}"),
            CsvError::Flush(e) => write!(f, "cannot write CSV: {e}"),
            CsvError::Utf8(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for CsvError {}

impl From<csv::Error> for CsvError {
    fn from(e: csv::Error) -> CsvError {
        CsvError::Record(e)
    }
}

impl From<std::string::FromUtf8Error> for CsvError {
    fn from(e: std::string::FromUtf8Error) -> CsvError {
        CsvError::Utf8(e)
    }
}

/// A unit as it appears in a CSV column name: `m/s` -> `mps`, `deg/s` -> `dps`.
fn unit_key(u: &str) -> String {
    match u {
        "m/s" => "mps".into(),
        "deg/s" => "dps".into(),
        "N m" => "Nm".into(),
        other => other.to_string(),
    }
}

pub fn held_var(h: Held) -> Var {
    match h {
        Held::Angle => Var::Angle,
        Held::Attack => Var::Attack,
        Held::PitchRate => Var::PitchRate,
    }
}

pub fn optimise_cmd(args: &ReleaseArgs, opts: &OptimiseOptions, format: ReportFormat) -> Result<(), super::CliError> {
    let (model, release, env) = args.resolve()?;
    let valid_only = opts.valid_only;
    let o = optimise::optimise(&*model, &release, &env, opts).map_err(super::CliError::Search)?;
    let mut w = out();
    match format {
        ReportFormat::Json => {
            let report = OptimiseReport {
                model: &model.javelin().name,
                speed_mps: release.speed_mps,
                height_m: release.height_m,
                wind_mps: release.wind_mps,
                input: &o.input,
                optimum: &o.optimum,
                gain_m: o.gain_m,
                evaluations: o.evaluations,
                held: &o.held,
                valid_only,
                sensitivity: Sensitivities { input: &o.input.sensitivity, optimum: &o.optimum.sensitivity },
            };
            let meta = Meta::new(&*model, &env, Some(release))
                .with("dt_s", crate::flight::DT_DEFAULT_S)
                .with("max_flights", opts.max_flights)
                .with("valid_only", opts.valid_only)
                .with("hold", opts.hold.iter().map(|v| v.key()).collect::<Vec<_>>());
            write_or_fail(writeln!(w, "{}", meta.json(&report)))
        }
        ReportFormat::Text => {
            let mut t = format!(
                "javelin {}: VN {:.2} m/s, z(0) {:.2} m, wind {:.1} m/s\n\n",
                model.javelin().name,
                release.speed_mps,
                release.height_m,
                release.wind_mps
            );
            t += "                      input    optimum\n";
            t += &format!("psi(0)     deg    {:>9.2}  {:>9.2}\n", o.input.angle_deg, o.optimum.angle_deg);
            t += &format!("alpha_K(0) deg    {:>9.2}  {:>9.2}\n", o.input.attack_deg, o.optimum.attack_deg);
            t += &format!("q(0)       deg/s  {:>9.2}  {:>9.2}\n", o.input.pitch_rate_dps, o.optimum.pitch_rate_dps);
            t += &format!("range      m      {:>9.2}  {:>9.2}\n", o.input.range_m, o.optimum.range_m);
            t += &format!(
                "landing            {:>9}  {:>9}\n",
                o.input.first_contact.as_str(),
                o.optimum.first_contact.as_str()
            );
            t += &format!(
                "\ngain {:+.2} m in {} flights\n\nsensitivity dR/dx     input    optimum\n",
                o.gain_m, o.evaluations
            );
            for (a, b) in o.input.sensitivity.iter().zip(&o.optimum.sensitivity) {
                t += &format!("{:<11} m per {:<5} {:>8.3}  {:>9.3}\n", a.var.key(), a.unit, a.m_per_unit, b.m_per_unit);
            }
            write_or_fail(w.write_all(t.as_bytes()))
        }
    }
}

pub fn map_cmd(
    x: Axis,
    y: Axis,
    args: &ReleaseArgs,
    opt_q: bool,
    out: Option<(PathBuf, crate::files::Overwrite)>,
) -> Result<(), super::CliError> {
    let out_path = out.as_ref().map(|(p, _)| p.clone());
    let json = match out_path.as_ref().map(|p| p.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase)) {
        None => false,
        Some(Some(e)) if e == "csv" => false,
        Some(Some(e)) if e == "json" => true,
        Some(_) => return Err(super::CliError::MapOut(out_path.unwrap_or_default())),
    };
    if let Some((path, overwrite)) = &out {
        super::check_out_files(&[super::OutFile::forced("--out", path, "the map", &["csv", "json"], *overwrite)])?;
    }
    let (model, release, env) = args.resolve()?;
    let bar = progress_bar(y.n as u64, "map");
    bar.set_message("rows");
    let progress = |done: usize, _total: usize| bar.set_position(done as u64);
    let q = if opt_q { optimise::MapPitchRate::Optimised } else { optimise::MapPitchRate::AsGiven };
    let map = optimise::range_map(&*model, &env, &optimise::MapGrid { base: release, x, y }, q, &progress)?;
    bar.finish_and_clear();
    let text = if json {
        Meta::new(&*model, &env, Some(release))
            .with("dt_s", crate::flight::DT_DEFAULT_S)
            .with("optimise_pitch_rate", opt_q)
            .json(&MapJson::of(&map))
    } else {
        map_csv(&map, x, y, opt_q)?
    };
    match out_path {
        Some(p) => crate::files::write_file(&p, text.as_bytes(), out.map_or(crate::files::Overwrite::Never, |o| o.1))
            .map_err(|error| match error {
            crate::files::WriteError::Exists(_) => {
                super::CliError::Exists { flag: "--out", error, force: Some("--force") }
            }
            error => super::CliError::write("--out", error),
        })?,
        None => write_or_fail(super::out().write_all(text.as_bytes()))?,
    }
    if let Some((i, j, r)) = map.best() {
        eprintln!(
            "best on the grid: {} = {}, {} = {} -> {r:.2} m ({} flights)",
            x.var,
            num_plain(x.value(i)),
            y.var,
            num_plain(y.value(j)),
            map.flights
        );
    }
    Ok(())
}

/// The map as CSV: a row a cell, the axes' values, the range, the first contact (and q(0) when optimised).
fn map_csv(map: &optimise::RangeMap, x: Axis, y: Axis, opt_q: bool) -> Result<String, CsvError> {
    let mut header = vec![
        format!("{}_{}", x.var, unit_key(optimise::unit_of(x.var))),
        format!("{}_{}", y.var, unit_key(optimise::unit_of(y.var))),
        "range_m".to_string(),
        "first_contact".to_string(),
    ];
    if opt_q {
        header.push("pitch_rate_dps".into());
    }
    // Each axis value written once, not once a cell: its shortest form costs a formatting and a parse
    // (docs/performance-log.md has what that was of a map's time). The cells are numbers and `tip`/`tail`,
    // which the CSV writer would leave as they are (no quoting, nothing for `csv_inert` to do), so the rows are
    // written straight into one string (the same bytes, without a string a cell).
    let (xs, ys): (Vec<String>, Vec<String>) =
        ((0..x.n).map(|i| num_plain(x.value(i))).collect(), (0..y.n).map(|j| num_plain(y.value(j))).collect());
    let mut text = csv_table(&header, &[])?;
    text.reserve(x.n * y.n * 32);
    for (j, y_text) in ys.iter().enumerate() {
        for (i, x_text) in xs.iter().enumerate() {
            let k = j * x.n + i;
            for (cell, sep) in [(x_text.as_str(), ','), (y_text.as_str(), ',')] {
                text.push_str(cell);
                text.push(sep);
            }
            if let Some(v) = map.range_m[k] {
                push_fixed(&mut text, v, 4);
            }
            text.push(',');
            text.push_str(map.first_contact[k].map_or("", |e| e.as_str()));
            if let Some(q) = &map.pitch_rate_dps {
                text.push(',');
                push_fixed(&mut text, q[k], 3);
            }
            text.push('\n');
        }
    }
    Ok(text)
}

/// `v` with `decimals` decimals, as `format!("{v:.decimals$}")` writes it, appended to `text`. Most values
/// are written from the integer nearest to v x 10^decimals: exact when that product is not within a
/// millionth of a half (its rounding error is far smaller), which is when `format!`'s correctly rounded
/// decimal is the same digits; the rest (ties, negative, huge or not finite) through `format!` itself.
fn push_fixed(text: &mut String, v: f64, decimals: usize) {
    use std::fmt::Write;
    let scale = [1.0, 10.0, 100.0, 1e3, 1e4, 1e5, 1e6][decimals.min(6)];
    let scaled = v * scale;
    let nearest = scaled.round();
    let fast = decimals <= 6 && v > 0.0 && scaled < 1e9 && ((scaled - scaled.trunc()) - 0.5).abs() > 1e-6;
    if !fast {
        let _ = write!(text, "{v:.decimals$}");
        return;
    }
    let n = nearest as u64;
    let unit = 10u64.pow(decimals as u32);
    let _ = write!(text, "{}", n / unit);
    if decimals > 0 {
        let _ = write!(text, ".{:0decimals$}", n % unit);
    }
}

/// `map --out FILE.json` (docs/json.md): each axis with its unit and values, and the grid as rows of y, each a
/// row of x (`range_m[j][i]` at `x.values[i]`, `y.values[j]`).
#[derive(serde::Serialize)]
struct MapJson<'a> {
    x: AxisJson,
    y: AxisJson,
    range_m: Vec<Vec<Option<f64>>>,
    first_contact: Vec<Vec<Option<flight::End>>>,
    pitch_rate_dps: Option<Vec<Vec<f64>>>,
    base: &'a Release,
    flights: usize,
}

/// One axis of the map's JSON.
#[derive(serde::Serialize)]
struct AxisJson {
    var: Var,
    unit: &'static str,
    from: f64,
    to: f64,
    n: usize,
    values: Vec<f64>,
}

impl AxisJson {
    fn of(a: &Axis) -> AxisJson {
        let values = (0..a.n).map(|i| num_plain(a.value(i)).parse().unwrap_or(a.value(i))).collect();
        AxisJson { var: a.var, unit: optimise::unit_of(a.var), from: a.from, to: a.to, n: a.n, values }
    }
}

impl<'a> MapJson<'a> {
    fn of(m: &'a optimise::RangeMap) -> MapJson<'a> {
        fn rows<T: Clone>(v: &[T], nx: usize) -> Vec<Vec<T>> {
            v.chunks(nx.max(1)).map(<[T]>::to_vec).collect()
        }
        MapJson {
            x: AxisJson::of(&m.x),
            y: AxisJson::of(&m.y),
            range_m: rows(&m.range_m, m.x.n),
            first_contact: rows(&m.first_contact, m.x.n),
            pitch_rate_dps: m.pitch_rate_dps.as_deref().map(|q| rows(q, m.x.n)),
            base: &m.base,
            flights: m.flights,
        }
    }
}

/// A grid value as a person would write it: -3.4, not -3.4000000000000004 (10 significant digits).
fn num_plain(v: f64) -> String {
    let s = format!("{v:.10e}");
    let back: f64 = s.parse().unwrap_or(v);
    let t = format!("{back}");
    if t.len() > 20 { s } else { t }
}
