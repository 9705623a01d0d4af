//! `javelin evaluate`: a prototype against a reference, thrower by thrower, and the rules (SPEC.md
//! section 12); `--format md --out-dir DIR` writes a report with PNG plots drawn by the framebuffer.

use super::{out, write_or_fail};
use clap::ValueEnum;
use javelin::catalog;
use javelin::evaluate::{self, Evaluation, Speeds};
use javelin::fb::{Frame, Ink};
use javelin::screens::evaluate::{Regions, draw_evaluation, draw_regions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Output formats of `evaluate`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum EvaluateFormat {
    /// A readable report.
    Text,
    /// One JSON object.
    Json,
    /// `report.md` and PNG plots in --out-dir.
    Md,
}

/// The flags of `javelin evaluate`.
#[derive(clap::Args, Debug)]
pub struct EvaluateArgs {
    /// The prototype: a name or path.
    #[arg(long)]
    pub model: String,
    /// The reference javelin: a name or path.
    #[arg(long)]
    pub against: String,
    /// The throwers' VN: FROM:TO:N.
    #[arg(long, default_value = "24:32:5", allow_hyphen_values = true, value_parser = super::parse_speeds)]
    pub speeds: Speeds,
    /// Release height z(0), m.
    #[arg(long, default_value_t = 1.8)]
    pub height: f64,
    /// Output format (md: DIR/report.md with its plots).
    #[arg(long, value_enum, default_value_t = EvaluateFormat::Text)]
    pub format: EvaluateFormat,
    /// Where --format md writes the report (a new or empty folder).
    #[arg(long)]
    pub out_dir: Option<PathBuf>,
}

pub fn run(a: EvaluateArgs) -> Result<(), String> {
    let speeds = a.speeds;
    if a.format == EvaluateFormat::Md && a.out_dir.is_none() {
        return Err("--format md writes DIR/report.md and its plots: give --out-dir DIR".into());
    }
    if a.format != EvaluateFormat::Md && a.out_dir.is_some() {
        return Err("--out-dir applies to --format md".into());
    }
    let model = catalog::find(&a.model).map_err(|e| e.to_string())?;
    let against = catalog::find(&a.against).map_err(|e| e.to_string())?;
    let bar = super::progress_bar(1, "evaluate");
    bar.set_message(format!("{} speeds x 2 javelins", speeds.n));
    let env = javelin::flight::Environment::default();
    let e = evaluate::evaluate(&*model, &*against, &speeds, a.height, &env).map_err(|e| match e {
        evaluate::EvaluateError::Height(p) => format!("--height: {p}"),
        other => other.to_string(),
    })?;
    bar.finish_and_clear();
    let mut o = out();
    match a.format {
        EvaluateFormat::Json => {
            let mut meta = super::meta::Meta::new(&*model, &env, None)
                .with("dt_s", javelin::flight::DT_DEFAULT_S)
                .with("speeds", speeds)
                .with("height_m", a.height)
                .with("sd", super::meta::sds(&javelin::spread::DEFAULT_SD))
                .with("draws", evaluate::DRAWS)
                .with("seed", evaluate::SEED);
            meta.against = Some(catalog::provenance(&*against));
            write_or_fail(writeln!(o, "{}", meta.json(&e)))
        }
        EvaluateFormat::Text => write_or_fail(o.write_all(text(&e).as_bytes())),
        EvaluateFormat::Md => {
            let dir = a.out_dir.unwrap_or_default();
            let mid = e.rows.get(e.rows.len() / 2).map_or(a.height, |r| r.speed_mps);
            let regions = Regions::compute(&*model, &*against, mid, a.height);
            let written = report(&e, &regions, &a.model, &a.against, &dir)?;
            for p in written {
                let _ = writeln!(o, "{}", p.display());
            }
            Ok(())
        }
    }
}

/// The columns of the table of optima, in the text and in the Markdown report.
const OPTIMUM_HEADS: [&str; 11] = [
    "VN m/s",
    "javelin",
    "psi(0) deg",
    "alpha_K(0) deg",
    "q(0) deg/s",
    "range m",
    "landing theta deg",
    "margin down deg",
    "margin up deg",
    "score m",
    "P(valid)",
];

/// One VN's two lines of the table of optima (the prototype's, the reference's): the one row model the text
/// and the Markdown report both print.
fn optimum_rows(r: &evaluate::Row) -> [[String; 11]; 2] {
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
fn margin(attack_deg: f64, direction: f64, m: Option<f64>) -> String {
    let [lo, hi] = javelin::inputs::Var::Attack.spec().limits;
    match m {
        None => "never".into(),
        Some(m) if ((attack_deg + direction * m) - if direction > 0.0 { hi } else { lo }).abs() < 0.01 => {
            format!("{m:.2} (at the limit)")
        }
        Some(m) => format!("{m:.2}"),
    }
}

/// The readable report.
pub fn text(e: &Evaluation) -> String {
    let mut t = format!(
        "prototype {}\nreference {}\nrelease height {:.2} m, no wind; each optimum by DSC from psi(0) 35, alpha_K(0) 0, q(0) 0;\nscore and P(valid) under sd speed 0.3 m/s, angle 2 deg, attack 3 deg, pitch rate 5 deg/s ({} draws)\n\n",
        e.model_name,
        e.against_name,
        e.height_m,
        evaluate::DRAWS
    );
    let widths: Vec<usize> = OPTIMUM_HEADS
        .iter()
        .enumerate()
        .map(|(k, h)| e.rows.iter().flat_map(optimum_rows).map(|c| c[k].len()).chain([h.len()]).max().unwrap_or(0))
        .collect();
    let line = |cells: &[String]| -> String {
        let padded: Vec<String> = cells
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(k, (c, w))| if k == 1 { format!("{c:<w$}") } else { format!("{c:>w$}") })
            .collect();
        padded.join("  ") + "\n"
    };
    t += &line(&OPTIMUM_HEADS.map(String::from));
    for r in &e.rows {
        for cells in optimum_rows(r) {
            t += &line(&cells);
        }
        t += &format!("      gain {:+.2} m\n", r.gain_m);
        for (label, a) in [("prototype", &r.model), ("reference", &r.against)] {
            if let Some(f) = super::spread::failures(a.p_failed, evaluate::DRAWS, a.first_failure.as_ref()) {
                t += &format!("      {label}: {f}\n");
            }
        }
    }
    t += &format!("\nrules: prototype {}\n       reference {}\n", e.rules.model.summary(), e.rules.against.summary());
    t
}

/// Writes `DIR/report.md`, `DIR/range.png` and `DIR/regions.png`; returns the files written. Nothing is
/// overwritten: a folder that has them already is an error.
fn report(e: &Evaluation, regions: &Regions, model: &str, against: &str, dir: &Path) -> Result<Vec<PathBuf>, String> {
    javelin::files::report_folder(dir, &["report.md", "range.png", "regions.png"]).map_err(|e| e.to_string())?;
    let mut written = Vec::new();
    let mut picture = |name: &str, draw: &dyn Fn(&mut Frame)| -> Result<(), String> {
        let mut f = Frame::new();
        f.clear(javelin::fb::colour::BLACK);
        draw(&mut f);
        let path = dir.join(name);
        javelin::headless::save_png(&f, &path, Ink::Colour { phase: 0 }, 1, javelin::files::Overwrite::Never)
            .map_err(|e| e.to_string())?;
        written.push(path);
        Ok(())
    };
    picture("range.png", &|f| {
        javelin::screens::evaluate::header_for_report(f, "OPTIMUM RANGE AND GAIN AGAINST VN");
        draw_evaluation(f, e)
    })?;
    picture("regions.png", &|f| {
        javelin::screens::evaluate::header_for_report(f, "TIP-FIRST REGIONS");
        draw_regions(f, e, regions)
    })?;
    let md = markdown(e, regions, model, against);
    let path = dir.join("report.md");
    javelin::headless::write_new_file(&path, md.as_bytes()).map_err(|e| e.to_string())?;
    written.push(path);
    Ok(written)
}

/// The report as Markdown: readable as it is sent.
pub fn markdown(e: &Evaluation, regions: &Regions, model: &str, against: &str) -> String {
    let mut t = format!("# {} against {}\n\n", e.model_name, e.against_name);
    t += &format!(
        "Made by `javelin evaluate --model {model} --against {against}` (javelin {}). Each thrower is a nominal \
         speed VN (the release speed at 35 deg, with the speed/angle relation); for each VN and javelin the \
         optimum release (psi(0), alpha_K(0), q(0)) is found by the Davies-Swann-Campey search from psi(0) 35 deg, \
         alpha_K(0) 0, q(0) 0, released at {:.2} m with no wind, in air of 1.20 kg/m^3.\n\n",
        env!("CARGO_PKG_VERSION"),
        e.height_m
    );
    t += "## Summary\n\n| VN (m/s) | prototype (m) | reference (m) | gain (m) | P(valid) prototype | P(valid) reference |\n|---:|---:|---:|---:|---:|---:|\n";
    for r in &e.rows {
        t += &format!(
            "| {:.1} | {:.2} | {:.2} | {:+.2} | {:.3} | {:.3} |\n",
            r.speed_mps, r.model.range_m, r.against.range_m, r.gain_m, r.model.p_valid, r.against.p_valid
        );
    }
    t += "\n![Optimum range and gain against VN](range.png)\n\n## The optimum of each thrower\n\n";
    t += &format!(
        "| {} |\n|{}\n",
        OPTIMUM_HEADS.join(" | "),
        OPTIMUM_HEADS.map(|h| if h == "javelin" { "---|" } else { "---:|" }).concat()
    );
    for r in &e.rows {
        for cells in optimum_rows(r) {
            t += &format!("| {} |\n", cells.join(" | "));
        }
    }
    t += &format!(
        "\nThe attack margins are how far alpha_K(0) can move down or up from the optimum before the javelin \
         lands tail first (a foul), to 0.01 deg; \"never\" means it stays tip first to the hard limit \
         (-60 to 60 deg). The score is the mean distance over {} releases scattered around the optimum (sd: \
         speed 0.3 m/s, angle 2 deg, attack 3 deg, pitch rate 5 deg/s), a flat landing scoring 0; P(valid) is the \
         share of them that land tip first.\n\n## Where each lands tip first\n\n![Tip-first regions at VN {:.1} m/s](regions.png)\n\n",
        evaluate::DRAWS,
        regions.vn
    );
    t += &format!(
        "Releases on the psi(0)/alpha_K(0) plane at VN {:.1} m/s, q(0) 0: green both javelins land tip first, \
         yellow only the prototype, cyan only the reference, grey neither. The circles are the optima.\n\n",
        regions.vn
    );
    t += "## Rules\n\n| javelin | rule set | conforms | violations |\n|---|---|---|---|\n";
    for (label, r) in [("prototype", &e.rules.model), ("reference", &e.rules.against)] {
        let v: Vec<String> = r.violations.iter().map(|v| v.to_string()).collect();
        t += &format!(
            "| {label} | {} | {} | {} |\n",
            r.rule_set.as_deref().unwrap_or("none named"),
            r.conforms.map_or("-", |c| if c { "yes" } else { "no" }),
            if v.is_empty() { "none".to_string() } else { v.join("; ") }
        );
    }
    t += "\nOnly mass, overall length, tip to centre of gravity and the largest diameter are checked (help/rules.toml, \
          after World Athletics Technical Rule 32); the shape of the javelin is not. The aerodynamic data of the \
          bundled javelins are reconstructions, not measurements.\n";
    t
}
