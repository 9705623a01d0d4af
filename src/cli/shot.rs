//! `javelin shot` and `javelin script`: a screen set up directly and written as a PNG, and a keystroke script
//! run headless, both on the session the window would have.

use super::CliError;
use super::args::{ScriptArgs, ShotArgs};
use super::out::{OutFile, check_out_files};

/// The session of `shot` and `script`: the bundled and user models, as the window has them. Models that do not
/// load are said on stderr, and kept off the screen's message line (a shot is of the screen, not of the folder).
fn user_session() -> crate::screens::Session {
    let (mut session, failed) = crate::headless::with_user_models(crate::screens::Session::bundled());
    if let Some(m) = failed {
        eprintln!("javelin: {}", crate::text::printable(&m));
    }
    session.take_message();
    session
}

/// `javelin shot`: checks which flags apply to the screen, sets it up and writes the PNG.
pub fn shot(a: ShotArgs) -> Result<(), CliError> {
    let ShotArgs { screen, release, time, graph, var, throws, bw, flash_phase, scale, out, force, texts } = a;
    release.no_dt("shot")?;
    let overwrite = if force { crate::files::Overwrite::Allowed } else { crate::files::Overwrite::Never };
    let mut outputs = vec![OutFile {
        flag: "--out",
        path: &out,
        what: "a screen",
        extensions: &["png"],
        overwrite,
        force: Some("--force"),
    }];
    if let Some(t) = &texts {
        outputs.push(OutFile {
            flag: "--texts",
            path: t,
            what: "the texts",
            extensions: &["json"],
            overwrite,
            force: Some("--force"),
        });
    }
    let uses = |flag: &str, given: bool, screens: &[&str]| {
        if given && !screens.contains(&screen.as_str()) {
            Err(CliError::usage(format!("--{flag} applies to the {} screen(s), not to '{screen}'", screens.join(", "))))
        } else {
            Ok(())
        }
    };
    uses("time", time.is_some(), &["flight"])?;
    uses("graph", graph.is_some(), &["graph"])?;
    uses("var", var.is_some(), &["input", "help", "caution"])?;
    uses("throws", throws.is_some(), &["throws"])?;
    if let Some(t) = time
        && !(t.is_finite() && t >= 0.0)
    {
        return Err(CliError::Time(t));
    }
    check_out_files(&outputs)?;
    let (_, r, env) = release.resolve()?;
    let mut session = user_session();
    crate::headless::select_model(&mut session, &release.model)?;
    session.set_release(r);
    session.set_env(env);
    let opts = crate::headless::ShotOptions { time_s: time, graph, var, throws };
    let app = crate::headless::shot(session, &screen, &opts).map_err(CliError::Shot)?;
    let ink = if bw { crate::fb::Ink::BlackAndWhite } else { crate::fb::Ink::Colour { phase: flash_phase.into() } };
    let frame = app.render();
    if let Some(t) = &texts {
        let json = crate::headless::texts_json(&frame, ink);
        crate::files::write_file(t, json.as_bytes(), overwrite).map_err(|e| CliError::write("--texts", e))?;
    }
    crate::headless::save_png(&frame, &out, ink, scale.into(), overwrite).map_err(|e| match e {
        crate::headless::SaveError::Write(error @ crate::files::WriteError::Exists(_)) if !force => {
            CliError::Exists { flag: "--out", error, force: Some("--force") }
        }
        crate::headless::SaveError::Write(e) => CliError::write("--out", e),
        error => CliError::Save { flag: "--out", error },
    })
}

/// `javelin script`: runs a keystroke script headless and prints the files it wrote.
pub fn script(a: ScriptArgs) -> Result<(), CliError> {
    let text = crate::files::read_text(&a.file)?;
    let steps = crate::script::parse(&text).map_err(|error| CliError::ScriptFile { file: a.file.clone(), error })?;
    let mut session = user_session();
    if let Some(m) = a.model {
        crate::headless::select_model(&mut session, &m)?;
    }
    let mut app = crate::screens::App::new(session);
    let written = crate::headless::run(&mut app, &steps, &a.out_dir).map_err(|e| match e {
        crate::headless::ScriptError::Folder(e) => CliError::write("--out-dir", e),
        error => CliError::Script { file: a.file.clone(), error },
    })?;
    for p in written {
        println!("{}", p.display());
    }
    Ok(())
}
