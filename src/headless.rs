//! The headless host: what the window does with the app's requests, done without a window. Runs keystroke
//! scripts on the virtual clock (`javelin script`), sets screens up directly for screenshots (`javelin
//! shot`), serves the app's requests (screen dumps with names that never overwrite an earlier one, reading a
//! throws file) for the window and for scripts alike.
//!
//! *Architecture invariant*: the host is the edge; the driver and the screens hand their requests here and
//! do no IO themselves.

use crate::driver::{Driver, Tick};
use crate::fb::{Frame, Ink};
use crate::files::{Overwrite, WriteError};
use crate::inputs::Var;
use crate::screens::{
    App, CompareScreen, FlightScreen, GraphScreen, HelpScreen, InputScreen, Key, MapScreen, MapView, OptimiserScreen,
    PresetScreen, Request, ResultScreen, Screen, Session, TitleScreen,
};
use crate::script::{FRAME_S, Presence, Script};
use std::path::{Path, PathBuf};

/// The bundled javelins plus every model in the model folders that loads; the models that do not load are
/// named in the message line and in the returned note (for stderr: the message line shows at most 12
/// lines).
pub fn with_user_models(mut s: Session) -> (Session, Option<String>) {
    let (entries, mut failed) = crate::catalog::list_with_problems();
    let mut loaded = Vec::new();
    for e in entries {
        let Some(path) = e.source.path() else { continue };
        match crate::catalog::load_path(path) {
            Ok(m) => loaded.push(m),
            Err(err) => failed.push(format!("{}: {err}", e.key)),
        }
    }
    s.add_models(loaded);
    if failed.is_empty() {
        return (s, None);
    }
    let m = format!("Some models did not load: {}", failed.join("; "));
    s.say_problem(m.clone());
    (s, Some(m))
}

/// Selects a model by short name or path (a file read when it is not bundled), adding it when it is not in
/// the list yet.
pub fn select_model(s: &mut Session, name: &str) -> Result<(), crate::catalog::ModelError> {
    let m = crate::catalog::find(name)?;
    s.select_loaded(&m);
    Ok(())
}

/// Writes `bytes` to a new file at `path`: never over an existing file, and never through a symbolic link
/// (the exclusive create refuses any existing name, a link included).
pub fn write_new_file(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    crate::files::write_file(path, bytes, crate::files::Overwrite::Never)
}

/// Why a frame was not written as a PNG file.
#[derive(Debug)]
pub enum SaveError {
    /// The picture could not be encoded.
    Png(crate::fb::PngError),
    /// The file could not be written.
    Write(WriteError),
}

impl std::fmt::Display for SaveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SaveError::Png(e) => write!(f, "cannot make the picture: {e}"),
            SaveError::Write(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SaveError {}

impl From<WriteError> for SaveError {
    fn from(e: WriteError) -> Self {
        SaveError::Write(e)
    }
}

impl From<crate::fb::PngError> for SaveError {
    fn from(e: crate::fb::PngError) -> Self {
        SaveError::Png(e)
    }
}

/// Writes a dump into `dir` as `javelin-NNNN.png` (or `-bw`), never overwriting: the number after the
/// highest in the folder. The folder is listed once a process; after that the next number is remembered, so
/// a dump costs the same after 99 999 dumps as after one.
pub fn dump_to_dir(frame: &Frame, dir: &Path, ink: Ink) -> Result<PathBuf, SaveError> {
    use std::collections::HashMap;
    use std::sync::Mutex;
    static NEXT: Mutex<Option<HashMap<(PathBuf, bool), u32>>> = Mutex::new(None);
    crate::files::make_folder(dir)?;
    let bytes = frame.png(ink, 1)?;
    let bw = ink == Ink::BlackAndWhite;
    let suffix = if bw { "-bw.png" } else { ".png" };
    let mut next = NEXT.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let slot = next.get_or_insert_with(HashMap::new).entry((dir.to_path_buf(), bw)).or_insert_with(|| {
        // The highest number of this kind already in the folder.
        crate::files::entries(dir)
            .into_iter()
            .filter_map(|p| {
                let name = p.file_name()?.to_str()?.to_string();
                let n = name.strip_prefix("javelin-")?.strip_suffix(suffix)?;
                n.chars().all(|c| c.is_ascii_digit()).then(|| n.parse::<u32>().ok()).flatten()
            })
            .max()
            .unwrap_or(0)
            + 1
    });
    // A name taken meanwhile (another program) moves on to the next; never over a file.
    for _ in 0..1000 {
        let path = dir.join(format!("javelin-{:04}{suffix}", *slot));
        *slot += 1;
        match crate::files::write_file(&path, &bytes, crate::files::Overwrite::Never) {
            Ok(()) => return Ok(path),
            Err(crate::files::WriteError::Exists(_)) => continue,
            Err(e) => return Err(e.into()),
        }
    }
    Err(WriteError::NoFreeName(dir.to_path_buf()).into())
}

/// Serves the app's requests that only a host can (a driver's [`Tick::Serve`]): dumps go to `dump_dir` and
/// are announced on screen, a throws file is read. Returns true when one of them asked to quit.
pub fn serve_requests(app: &mut App, requests: Vec<Request>, dump_dir: &Path) -> bool {
    let mut quit = false;
    for r in requests {
        match r {
            Request::Dump { bw } => {
                let frame = app.render_screen();
                let phase = app.session.phase();
                let ink = if bw { Ink::BlackAndWhite } else { Ink::Colour { phase } };
                match dump_to_dir(&frame, dump_dir, ink) {
                    Ok(p) => app.session.say_done(format!("Screen dumped to {}", p.display())),
                    Err(e) => app.session.say_problem(format!("Cannot write the screen dump: {e}")),
                }
            }
            Request::Quit => quit = true,
            Request::OpenThrows(path) if app.session.compute() == crate::screens::Compute::Background => {
                open_throws_in_background(&mut app.session, &path)
            }
            Request::OpenThrows(path) => open_throws(&mut app.session, &path),
            Request::OpenTrack(path) => open_track(&mut app.session, &path),
        }
    }
    quit
}

/// Writes a frame as a PNG file (`shot --out`, golden images): over an existing file only when `overwrite`
/// allows it; the message names the file when it cannot be written.
pub fn save_png(frame: &Frame, path: &Path, ink: Ink, scale: usize, overwrite: Overwrite) -> Result<(), SaveError> {
    crate::files::check_extension(path, &["png"], "a screen")?;
    let bytes = frame.png(ink, scale)?;
    Ok(crate::files::write_file(path, &bytes, overwrite)?)
}

/// Reads a throws file for the screens (the driver's IO) and flies it, the throws of rows that name none with
/// `default`; `stage` hears what it is doing.
pub fn read_throws(
    path: &str,
    default: &str,
    stage: &(dyn Fn(&str) + Sync),
) -> Result<crate::throws::Loaded, crate::throws::LoadError> {
    let text = crate::files::read_text(Path::new(path)).map_err(crate::throws::LoadError::File)?;
    // The javelins the rows name are read from the file's own folder; the default is the session's model,
    // found by its key as the session found it.
    let folder = Path::new(path).parent().unwrap_or(Path::new("")).to_path_buf();
    let find = |k: &str| if k == default { crate::catalog::find(k) } else { crate::catalog::find_beside(k, &folder) };
    crate::throws::Loaded::from_text_with(&text, path, default, &find, stage).map_err(crate::throws::LoadError::Rows)
}

/// Reads a throws file for the screens, here and now (scripts and tests: deterministic): on success the
/// session has it, the path is remembered, and the message line says what was left out; on failure the
/// message says why.
pub fn open_throws(s: &mut crate::screens::Session, path: &str) {
    s.throws_path = path.to_string();
    let read = read_throws(path, &s.model().source().key(), &|_| {});
    s.take_throws(path, read);
}

/// Reads a track file for the screens (the host's IO), fits its release for the session's javelin and flies
/// it (a fit takes milliseconds: here and now, in the window too); the session has it, or the message says
/// why not.
pub fn open_track(s: &mut crate::screens::Session, path: &str) {
    let read = read_track(path, &**s.model());
    s.take_track(path, read);
}

/// Reads, fits and flies a track file for `model`.
pub fn read_track(
    path: &str,
    model: &dyn crate::aero::AeroModel,
) -> Result<crate::track::Shown, crate::track::LoadError> {
    use crate::track::LoadError;
    let p = Path::new(path);
    let most = 8 * crate::files::MAX_TEXT_BYTES;
    let bytes = crate::files::read_bytes_at_most(p, most, "a track").map_err(LoadError::File)?;
    let track = crate::track::read::from_bytes(&bytes, path, &crate::track::ReadOptions::default())
        .map_err(LoadError::Track)?;
    let name = p.file_name().map_or_else(|| path.to_string(), |n| n.to_string_lossy().into_owned());
    crate::track::Shown::of(&track, model, &name).map_err(LoadError::Track)
}

/// Reads a throws file on a worker thread (the window): the THROWS screen shows its stage and keeps
/// drawing; Esc cancels (the worker's result is dropped); the session takes it when it is there.
pub fn open_throws_in_background(s: &mut crate::screens::Session, path: &str) {
    use std::sync::{Arc, Mutex, atomic::AtomicBool};
    s.throws_path = path.to_string();
    let (tx, rx) = std::sync::mpsc::channel();
    let stage = Arc::new(Mutex::new(format!("reading {path}")));
    let cancelled = Arc::new(AtomicBool::new(false));
    let (p, default, st) = (path.to_string(), s.model().source().key(), stage.clone());
    let spawned = std::thread::Builder::new().name("throws".into()).stack_size(crate::batch::WORKER_STACK_BYTES).spawn(
        move || {
            let tell = |what: &str| *st.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = what.to_string();
            let _ = tx.send(read_throws(&p, &default, &tell));
        },
    );
    match spawned {
        Ok(_) => {
            s.throws_loading = Some(crate::screens::ThrowsLoading { path: path.to_string(), stage, cancelled, rx })
        }
        Err(e) => s.say_problem(format!("Throws file not read: cannot start the worker: {e}")),
    }
}

/// Why a script run stopped before its end.
#[derive(Debug)]
pub enum ScriptError {
    /// The output folder could not be made.
    Folder(WriteError),
    /// A `dump` step's file could not be written.
    Dump {
        /// The script line.
        line: usize,
        /// Why.
        error: SaveError,
    },
    /// An `expect` (or `expect-not`) step failed: its line, the text, which it wanted, and the texts drawn.
    Expect {
        /// The script line.
        line: usize,
        /// What was looked for.
        text: String,
        /// Shown (`expect`) or not (`expect-not`).
        want: Presence,
        /// The texts on screen in that frame.
        on_screen: Vec<String>,
    },
    /// The program quit at `line` with steps left: they would silently not run.
    QuitEarly {
        /// The script line.
        line: usize,
        /// The steps after it.
        steps_left: usize,
    },
}

impl std::fmt::Display for ScriptError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ScriptError::Folder(e) => write!(f, "the script's output folder: {e}"),
            ScriptError::Dump { line, error } => write!(f, "script line {line}: {error}"),
            ScriptError::Expect { line, text, want, on_screen } => {
                let what = match want {
                    Presence::Shown => "no text on the screen contains",
                    Presence::Absent => "a text on the screen contains",
                };
                let shown: Vec<String> = on_screen.iter().map(|t| format!("{:?}", crate::text::printable(t))).collect();
                write!(f, "script line {line}: {what} {text:?}; the texts on screen: {}", shown.join(", "))
            }
            ScriptError::QuitEarly { line, steps_left } => {
                write!(f, "script line {line}: the program quit here; the {steps_left} steps after it were not run")
            }
        }
    }
}

impl std::error::Error for ScriptError {}

/// Runs a script on `app`; its `dump NAME` steps write `out_dir/NAME.png` (never over an existing file), and
/// the program's own dumps (option 1 and 2, F9, F10) go to `out_dir/dumps`. Returns the files written. A
/// program that quits before the script's last step is an error naming the line: the steps after it would
/// silently not run.
pub fn run(app: &mut App, script: &Script, out_dir: &Path) -> Result<Vec<PathBuf>, ScriptError> {
    // Every file the steps write is checked before the first step, each with its line: a run that fails
    // writes nothing.
    crate::files::check_folder(out_dir, &[]).map_err(ScriptError::Folder)?;
    crate::files::check_folder(&out_dir.join("dumps"), &[]).map_err(ScriptError::Folder)?;
    if crate::files::is_there(out_dir) {
        for (step, &line) in script.steps.iter().zip(&script.lines) {
            if let crate::script::Step::Dump { name, .. } = step {
                crate::files::check_writable(&out_dir.join(format!("{name}.png")), Overwrite::Never)
                    .map_err(|e| ScriptError::Dump { line, error: e.into() })?;
            }
        }
    }
    crate::files::make_folder(out_dir).map_err(ScriptError::Folder)?;
    let mut written = Vec::new();
    let dump_dir = out_dir.join("dumps");
    let mut driver = Driver::new(app, Some(script.clone()));
    loop {
        match driver.frame(&[], FRAME_S) {
            Tick::Frame => {}
            Tick::Serve(requests) => {
                serve_requests(driver.app(), requests, &dump_dir);
            }
            Tick::Dump { name, ink, line } => {
                let path = out_dir.join(format!("{name}.png"));
                save_png(driver.screen(), &path, ink.ink(), 1, Overwrite::Never)
                    .map_err(|error| ScriptError::Dump { line, error })?;
                written.push(path);
            }
            Tick::ExpectFailed { line, text, want, on_screen } => {
                return Err(ScriptError::Expect { line, text, want, on_screen });
            }
            Tick::Quit { line, steps_left } if steps_left > 0 => {
                return Err(ScriptError::QuitEarly { line, steps_left });
            }
            Tick::Quit { .. } | Tick::Done => return Ok(written),
        }
    }
}

/// The texts a frame drew, as `shot --texts` writes them: each string, the box it covers in pixels of the
/// 640 x 512 frame, its ink and the paper under it in RGB, as `ink` prints them ([`Frame::text_inks`]).
pub fn texts_json(frame: &Frame, ink: Ink) -> String {
    let texts: Vec<serde_json::Value> = frame
        .texts()
        .map(|(s, t)| {
            let (ink_rgb, paper_rgb) = Frame::text_inks(t, ink);
            serde_json::json!({
                "text": s, "x": t.x, "y": t.y, "w": t.w, "h": t.h,
                "ink_rgb": ink_rgb, "paper_rgb": paper_rgb,
            })
        })
        .collect();
    serde_json::to_string_pretty(&serde_json::json!({ "texts": texts })).unwrap_or_default()
}

/// The screens `shot` can render.
pub const SHOT_SCREENS: [&str; 16] = [
    "title",
    "input",
    "help",
    "presets",
    "flight",
    "result",
    "optimise",
    "graph",
    "map",
    "isometric",
    "compare",
    "caution",
    "throws",
    "spread",
    "evaluate",
    "design",
];

/// Options of a shot.
#[derive(Debug, Clone, Default)]
pub struct ShotOptions {
    /// Flight time for the flight screen (None: at landing).
    pub time_s: Option<f64>,
    /// Graph key (see [`crate::screens::GRAPHS`], or `any:COLUMN[:x]`).
    pub graph: Option<String>,
    /// The variable flashing on the input screen or explained on the help screen.
    pub var: Option<Var>,
    /// The throws file of the throws screen.
    pub throws: Option<String>,
}

/// Why a screen could not be set up for a shot.
#[derive(Debug, Clone, PartialEq)]
pub enum ShotError {
    /// The screen shows a flight, and the release does not fly.
    Flight(crate::flight::FlightError),
    /// No screen of that name.
    UnknownScreen(String),
    /// No graph of that key.
    UnknownGraph(String),
    /// The design screen, with a javelin that is a table, not computed from a profile (or whose profile does
    /// not read back).
    DesignNeedsProfile(crate::screens::NoDesign),
    /// The throws screen, with no throws file named.
    ThrowsNeedsFile,
    /// The throws screen's file was not read.
    Throws(crate::throws::LoadError),
}

impl std::fmt::Display for ShotError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ShotError::Flight(e) => write!(f, "{e}"),
            ShotError::UnknownScreen(s) => {
                write!(f, "unknown screen '{s}': expected one of {}", SHOT_SCREENS.join(", "))
            }
            ShotError::UnknownGraph(key) => {
                let names: Vec<&str> = crate::screens::GRAPHS.iter().map(|g| g.key).collect();
                write!(f, "unknown graph '{key}': expected one of {}, or any:COLUMN[:x]", names.join(", "))
            }
            ShotError::DesignNeedsProfile(why) => write!(
                f,
                "the design screen needs a javelin computed from a profile, such as women-600 or \
                 apollo-men-800-profile ({why})"
            ),
            ShotError::ThrowsNeedsFile => write!(f, "the throws screen needs a throws file"),
            ShotError::Throws(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ShotError {}

/// Sets up the app at a screen, with the session's release flown where the screen needs a flight.
pub fn shot(mut session: Session, screen: &str, opts: &ShotOptions) -> Result<App, ShotError> {
    let needs_flight = matches!(screen, "flight" | "result" | "graph" | "optimise");
    if needs_flight {
        session.fly().map_err(ShotError::Flight)?;
    }
    let var = opts.var.unwrap_or(Var::Angle);
    let s: Box<dyn Screen> = match screen {
        "title" => Box::new(TitleScreen::new()),
        "input" => Box::new(InputScreen::at(var)),
        "caution" => Box::new(InputScreen::at(var)),
        "help" => Box::new(HelpScreen::new(var)),
        "presets" => Box::new(PresetScreen::new()),
        "flight" => {
            let end = session.flight().map_or(0.0, |f| f.summary.flight_time_s);
            Box::new(FlightScreen::at(opts.time_s.unwrap_or(end).clamp(0.0, end)))
        }
        "result" => Box::new(ResultScreen::new()),
        "optimise" => Box::new(OptimiserScreen::finished()),
        "graph" => {
            let key = opts.graph.as_deref().unwrap_or("forces");
            Box::new(GraphScreen::by_key(key).ok_or_else(|| ShotError::UnknownGraph(key.to_string()))?)
        }
        "map" => Box::new(MapScreen::with_view(MapView::Contour)),
        "isometric" => Box::new(MapScreen::with_view(MapView::Isometric)),
        "compare" => Box::new(CompareScreen::new()),
        "spread" => Box::new(crate::screens::SpreadScreen::new()),
        "evaluate" => Box::new(crate::screens::EvaluateScreen::new()),
        "design" => Box::new(crate::screens::DesignScreen::of(&session).map_err(ShotError::DesignNeedsProfile)?),
        "throws" => {
            let path = opts.throws.as_deref().ok_or(ShotError::ThrowsNeedsFile)?;
            let read = read_throws(path, &session.model().source().key(), &|_| {}).map_err(ShotError::Throws)?;
            session.remember_throws_path(path);
            session.take_throws(path, Ok(read));
            session.take_message();
            Box::new(crate::screens::ThrowsScreen::new(&session))
        }
        other => return Err(ShotError::UnknownScreen(other.to_string())),
    };
    let mut app = App::with_screen(session, s);
    if screen == "caution" {
        // A value outside the usual range, typed and entered: the caution box.
        let spec = var.spec();
        let unusual = spec.usual[1] + (spec.limits[1] - spec.usual[1]) / 2.0;
        for ch in format!("{unusual}").chars() {
            app.event(crate::screens::Event::Char(ch));
        }
        app.event(crate::screens::Event::Key(Key::Enter));
    }
    // One update with no time passing, so that screens that compute (optimiser, maps) do so.
    app.advance(0.0);
    Ok(app)
}
