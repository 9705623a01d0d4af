//! The window: a macroquad loop that presents the framebuffer in the largest 5:4 box that fits (nearest
//! filtering at whole multiples, sharp bilinear between them), turns real keys and typed characters into the
//! app's events, advances it by real elapsed time, and draws the egui workshop panel beside it.
//!
//! This is the only module that knows macroquad. It owns the real clock, the keyboard, the dump folder and
//! the settings file; everything it shows comes from `crate::screens::App`.

use crate::driver::{Driver, Tick};
use crate::fb::{H, W};
use crate::files::{FileError, WriteError};
use crate::headless;
use crate::panel::{PANEL_W, Panel};
use crate::prefs::Prefs;
use crate::screens::{App, Compute, Event, Key, Session};
use crate::script::{self, FRAME_S, Script};
use macroquad::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What the binary passes in.
pub struct Options {
    /// Write one line per frame here.
    pub frame_log: Option<PathBuf>,
    /// Replay this script instead of reading the keyboard, on a virtual clock of 1/60 s a frame.
    pub replay: Option<PathBuf>,
    /// Where the replay's `dump NAME` writes the window's read-back.
    pub replay_out: Option<PathBuf>,
    /// Long jobs of a replay on worker threads, as in interactive use.
    pub replay_threads: bool,
    /// The replay's window size (default twice the frame).
    pub replay_size: Option<(u32, u32)>,
}

/// Why the window did not open, or did not run to the end: worded here, once (the command line prints it with
/// exit 1).
#[derive(Debug)]
pub enum WindowError {
    /// The frame log cannot be written where `--frame-log` names it (checked before the window opens).
    FrameLog(WriteError),
    /// The frame log could not be written at the end.
    FrameLogWrite(WriteError),
    /// The replay's folder, or a file its dumps write, cannot be written (`--replay-out`).
    ReplayOut(WriteError),
    /// The replay's folder could not be made.
    ReplayFolder(WriteError),
    /// A replay's dump: the window's read-back could not be written.
    ReadBack(ReadBackError),
    /// The replayed script could not be read.
    ReplayFile(FileError),
    /// The replayed script does not parse.
    ReplayScript {
        /// The script's file.
        path: PathBuf,
        /// Where and why.
        error: crate::script::ScriptError,
    },
    /// The replayed script stopped at a step: an `expect` that failed.
    Replay {
        /// The script's file, for the message.
        script: String,
        /// The step's line and what went wrong.
        error: headless::ScriptError,
    },
    /// The program quit at a line of the replayed script before its end.
    QuitEarly {
        /// The script's file, for the message.
        script: String,
        /// The line of the step that quit.
        line: usize,
        /// The steps after it, not run.
        steps_left: usize,
    },
    /// There is no display to open the window on.
    NoDisplay,
    /// The window could not start (no OpenGL or X11 at run time).
    NoOpenGl,
}

/// Why the window's read-back was not written as a PNG file.
#[derive(Debug)]
pub enum ReadBackError {
    /// The read-back's pixels do not fill its size.
    Size,
    /// The PNG encoder's error, and the file it was for.
    Encode(PathBuf, image::ImageError),
    /// The file could not be written.
    Write(WriteError),
}

impl std::fmt::Display for WindowError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WindowError::FrameLog(e) => write!(f, "--frame-log {e}"),
            WindowError::FrameLogWrite(e) => write!(f, "the frame log: {e}"),
            WindowError::ReplayOut(e) => write!(f, "--replay-out {e}"),
            WindowError::ReplayFolder(e) => write!(f, "--replay-out: {e}"),
            WindowError::ReadBack(e) => write!(f, "--replay-out {e}"),
            WindowError::ReplayFile(e) => e.fmt(f),
            WindowError::ReplayScript { path, error } => write!(f, "{}: {error}", path.display()),
            WindowError::Replay { script, error } => write!(f, "{script}: {error}"),
            WindowError::QuitEarly { script, line, steps_left } => write!(
                f,
                "{script}: replay line {line}: the program quit here; the {steps_left} steps after it were not run"
            ),
            WindowError::NoDisplay => f.write_str(
                "no display to open the window on (DISPLAY is not set): run it on a desktop, or under \
                 `xvfb-run -a -s \"-screen 0 1280x1024x24\" javelin`; the subcommands need no display",
            ),
            WindowError::NoOpenGl => f.write_str(
                "the window could not start: it needs OpenGL and X11 at run time \
                 (Debian/Ubuntu: apt-get install libgl1 libgl1-mesa-dri libx11-6 libxi6 libxcursor1)",
            ),
        }
    }
}

impl std::fmt::Display for ReadBackError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadBackError::Size => f.write_str("read-back size mismatch"),
            ReadBackError::Encode(path, e) => write!(f, "{}: cannot encode PNG: {e}", path.display()),
            ReadBackError::Write(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for WindowError {}

/// Every file the window run writes, checked before it opens: the frame log (a new CSV file) and the
/// replay's folder with the files its `dump NAME` steps write (a run that fails writes nothing).
fn check_outputs(opts: &Options, replay: Option<&Script>) -> Result<(), WindowError> {
    if let Some(path) = &opts.frame_log {
        crate::files::check_extension(path, &["csv"], "the frame log").map_err(WindowError::FrameLog)?;
        crate::files::check_writable(path, crate::files::Overwrite::Never).map_err(WindowError::FrameLog)?;
    }
    if let Some(script) = replay {
        let out = opts.replay_out.clone().unwrap_or_else(|| PathBuf::from("replay"));
        let names = script.dump_files();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        crate::files::check_folder(&out, &names).map_err(WindowError::ReplayOut)?;
    }
    Ok(())
}

/// Opens the window and runs until the user quits.
pub fn run(opts: Options) -> Result<(), WindowError> {
    let replay = match &opts.replay {
        Some(p) => {
            let text = crate::files::read_text(p).map_err(WindowError::ReplayFile)?;
            Some(script::parse(&text).map_err(|error| WindowError::ReplayScript { path: p.clone(), error })?)
        }
        None => None,
    };
    check_outputs(&opts, replay.as_ref())?;
    let (prefs, note) = if replay.is_some() { (Prefs::default(), None) } else { Prefs::load_default() };
    // A replay opens at twice the frame (or its --replay-size); a window for use at its saved size, bounded.
    let (window_width, window_height) = match (&replay, opts.replay_size) {
        (Some(_), Some((w, h))) => (w as i32, h as i32),
        (Some(_), None) => (2 * W as i32, 2 * H as i32),
        (None, _) => crate::fb::start_size((prefs.window_width, prefs.window_height)),
    };
    let conf = Conf {
        window_title: "Javelin flight simulation".into(),
        window_width,
        window_height,
        high_dpi: false,
        window_resizable: replay.is_none(),
        ..Default::default()
    };
    #[cfg(all(unix, not(target_os = "macos")))]
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        return Err(WindowError::NoDisplay);
    }
    let result = std::rc::Rc::new(std::cell::RefCell::new(Ok(())));
    let out = result.clone();
    // miniquad panics when it cannot open the display or load libGL; say what is missing instead.
    let started = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        macroquad::Window::from_config(conf, async move {
            *out.borrow_mut() = main_loop(opts, replay, prefs, note).await;
        });
    }));
    if started.is_err() {
        return Err(WindowError::NoOpenGl);
    }
    result.replace(Ok(()))
}

fn key_of(k: KeyCode) -> Option<Key> {
    Some(match k {
        KeyCode::Enter | KeyCode::KpEnter => Key::Enter,
        KeyCode::Escape => Key::Escape,
        KeyCode::Backspace => Key::Backspace,
        KeyCode::Up => Key::Up,
        KeyCode::Down => Key::Down,
        KeyCode::Left => Key::Left,
        KeyCode::Right => Key::Right,
        KeyCode::Tab => Key::Tab,
        KeyCode::F1 => Key::F(1),
        KeyCode::F2 => Key::F(2),
        KeyCode::F3 => Key::F(3),
        KeyCode::F4 => Key::F(4),
        KeyCode::F5 => Key::F(5),
        KeyCode::F6 => Key::F(6),
        KeyCode::F7 => Key::F(7),
        KeyCode::F8 => Key::F(8),
        KeyCode::F9 => Key::F(9),
        KeyCode::F10 => Key::F(10),
        _ => return None,
    })
}

/// What a run of the window gives.
type Ran = Result<(), WindowError>;

async fn main_loop(opts: Options, replay: Option<Script>, prefs: Prefs, note: Option<String>) -> Ran {
    prevent_quit();
    let replaying = replay.is_some();
    let start = match (replaying, opts.replay_threads) {
        (false, _) => Start::User,
        (true, true) => Start::Replay(Compute::Background),
        (true, false) => Start::Replay(Compute::Inline),
    };
    let mut app = App::new(start_session(start, &prefs, note));
    let out = opts.replay_out.clone().unwrap_or_else(|| PathBuf::from("replay"));
    if replaying {
        crate::files::make_folder(&out).map_err(WindowError::ReplayFolder)?;
    }
    let texture = Texture2D::from_rgba8(W as u16, H as u16, &app.render().to_rgba(0));
    texture.set_filter(FilterMode::Nearest);
    let mut panel = Panel::new();
    let mut presenter = Presenter::new();
    let mut fullscreen = false;
    let mut log: Vec<(f32, f32)> = Vec::with_capacity(1 << 16);
    let mut events: Vec<Event> = Vec::with_capacity(64);
    // The library's driver: the same frame for keys and for a replayed script, the same requests served.
    let dump_dir = PathBuf::from(&prefs.dump_dir);
    let mut driver = Driver::new(&mut app, replay);
    loop {
        let started = Instant::now();
        events.clear();
        if !replaying {
            read_keys(&mut panel, &mut fullscreen, &mut events);
        }
        let dt = if replaying { FRAME_S } else { f64::from(get_frame_time()).min(0.25) };
        let tick = driver.frame(&events, dt);
        if std::mem::take(&mut driver.panel_toggled) {
            panel.open = !panel.open;
        }
        let dump = match tick {
            Tick::ExpectFailed { line, text, want, on_screen } => {
                let error = headless::ScriptError::Expect { line, text, want, on_screen };
                return Err(WindowError::Replay { script: script_name(&opts), error });
            }
            Tick::Quit { line, steps_left } if steps_left > 0 => {
                return Err(WindowError::QuitEarly { script: script_name(&opts), line, steps_left });
            }
            Tick::Quit { .. } | Tick::Done => break,
            Tick::Dump { name, ink, .. } => Some((name, ink)),
            Tick::Serve(requests) => {
                headless::serve_requests(driver.app(), requests, &dump_dir);
                None
            }
            Tick::Frame => None,
        };
        if is_quit_requested() {
            break;
        }
        match &dump {
            // A replay's dump shows the screen in the dump's own flash phase, as the headless dump writes it.
            Some((_, ink)) => {
                let phase = match ink.ink() {
                    crate::fb::Ink::Colour { phase } => phase,
                    crate::fb::Ink::BlackAndWhite => driver.app().session.phase(),
                };
                texture.update_from_bytes(W as u32, H as u32, &driver.screen().to_rgba(phase));
            }
            None => texture.update_from_bytes(W as u32, H as u32, driver.rgba()),
        }
        let ppp = panel_scale();
        presenter.present(&texture, if panel.open { PANEL_W * ppp } else { 0.0 });
        if panel.open {
            egui_macroquad::cfg(|ctx| ctx.set_pixels_per_point(ppp));
            panel.show(driver.app());
            egui_macroquad::draw();
        }
        // A replay's dump: read back what this frame drew (get_screen_data flushes the batched draws).
        if let Some((name, _)) = dump {
            save_read_back(&out.join(format!("{name}.png"))).map_err(WindowError::ReadBack)?;
        }
        log.push((get_frame_time() * 1000.0, started.elapsed().as_secs_f32() * 1000.0));
        next_frame().await;
    }
    drop(driver);
    if let Some(path) = &opts.frame_log {
        write_frame_log(path, &log)?;
    }
    if !replaying {
        save_prefs(&app, prefs);
    }
    Ok(())
}

/// How the window starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Start {
    /// For a person: the user's models, the last settings, long jobs on workers.
    User,
    /// For a replay: the bundled models and the defaults, long jobs where the replay asks.
    Replay(Compute),
}

/// The session the window starts with: with the user's models and the last settings, or for a replay the
/// bundled models and the defaults (so that a replay is the same everywhere).
fn start_session(start: Start, prefs: &Prefs, note: Option<String>) -> Session {
    let mut session = Session::bundled();
    session.set_compute(match start {
        Start::User => Compute::Background,
        Start::Replay(jobs) => jobs,
    });
    if start == Start::User {
        let (s, failed) = headless::with_user_models(session);
        session = s;
        if let Some(m) = failed {
            eprintln!("javelin: {}", crate::text::printable(&m));
        }
        if let Err(e) = headless::select_model(&mut session, &prefs.model) {
            session.say_also(format!("The last javelin '{}' did not load ({e}); using the first", prefs.model));
        }
        session.set_release(prefs.release);
        session.remember_throws_path(&prefs.throws_file);
    }
    if let Some(n) = note {
        eprintln!("javelin: {}", crate::text::printable(&n));
        session.say_also(n);
    }
    session
}

/// The keys and characters of this frame as the app's events; F11 (full screen) and F12 (the panel) are
/// the window's own. What the panel's focused widget takes (characters, Enter, arrows, Tab) is not the
/// app's; the function keys always are, and Esc takes the focus out of the panel and is the app's too, so
/// one Tab into the panel never leaves F9, F10 or Esc dead.
fn read_keys(panel: &mut Panel, fullscreen: &mut bool, events: &mut Vec<Event>) {
    let panel_has_keys = panel.wants_keyboard();
    while let Some(ch) = get_char_pressed() {
        if !ch.is_control() && !panel_has_keys {
            events.push(Event::Char(ch));
        }
    }
    for k in get_keys_pressed() {
        match k {
            KeyCode::F11 => {
                *fullscreen = !*fullscreen;
                set_fullscreen(*fullscreen);
            }
            KeyCode::F12 => panel.open = !panel.open,
            other => match key_of(other) {
                Some(key @ Key::F(_)) => events.push(Event::Key(key)),
                Some(Key::Escape) => {
                    if panel_has_keys {
                        panel.release_focus();
                    }
                    events.push(Event::Key(Key::Escape));
                }
                Some(key) if !panel_has_keys => events.push(Event::Key(key)),
                _ => {}
            },
        }
    }
}

/// Draws the frame into the largest 5:4 box of the window: nearest at whole multiples; between them "sharp
/// bilinear" in one pass (a shader that samples as a nearest upscale to the next whole multiple, then a
/// linear downscale to the box, would: the 8x8 font stays crisp and even). Where the shader cannot be
/// made, the same picture through a render target at that multiple (two passes).
struct Presenter {
    sharp: Option<Material>,
    target: Option<(u32, RenderTarget)>,
}

/// The one-pass sharp bilinear sampler (after the well-known "sharp-bilinear-simple" shader): each texel is
/// flat over its middle and blends with its neighbour only over the outer 1/(2k) of its width, as a k-times
/// nearest upscale filtered linearly down to the box. Needs the texture linearly filtered.
const SHARP_FRAGMENT: &str = r#"#version 100
precision highp float;
varying vec2 uv;
uniform sampler2D Texture;
uniform vec2 texture_size;
uniform float prescale;
void main() {
    vec2 texel = uv * texture_size;
    vec2 floored = floor(texel);
    vec2 centre = fract(texel) - 0.5;
    float region = 0.5 - 0.5 / prescale;
    vec2 f = (centre - clamp(centre, -region, region)) * prescale + 0.5;
    gl_FragColor = texture2D(Texture, (floored + f) / texture_size);
}"#;

const SHARP_VERTEX: &str = r#"#version 100
attribute vec3 position;
attribute vec2 texcoord;
varying vec2 uv;
uniform mat4 Model;
uniform mat4 Projection;
void main() {
    gl_Position = Projection * Model * vec4(position, 1);
    uv = texcoord;
}"#;

impl Presenter {
    fn new() -> Presenter {
        let params = MaterialParams {
            uniforms: vec![
                UniformDesc::new("texture_size", UniformType::Float2),
                UniformDesc::new("prescale", UniformType::Float1),
            ],
            ..Default::default()
        };
        let sharp = load_material(ShaderSource::Glsl { vertex: SHARP_VERTEX, fragment: SHARP_FRAGMENT }, params).ok();
        Presenter { sharp, target: None }
    }

    fn present(&mut self, texture: &Texture2D, panel_w: f32) {
        clear_background(BLACK);
        let (x, y, w, h, s) = crate::fb::fit_box(((screen_width() - panel_w).max(1.0), screen_height()));
        let whole = (s - s.round()).abs() < 1e-4 && s >= 1.0;
        let params = DrawTextureParams { dest_size: Some(vec2(w, h)), ..Default::default() };
        if whole || s < 1.0 {
            // A whole multiple (or a shrink): the texture's own nearest filtering is exact.
            texture.set_filter(FilterMode::Nearest);
            draw_texture_ex(texture, x, y, WHITE, params);
            return;
        }
        let k = s.ceil() as u32;
        if let Some(m) = &self.sharp {
            texture.set_filter(FilterMode::Linear);
            m.set_uniform("texture_size", vec2(W as f32, H as f32));
            m.set_uniform("prescale", k as f32);
            gl_use_material(m);
            draw_texture_ex(texture, x, y, WHITE, params);
            gl_use_default_material();
            return;
        }
        texture.set_filter(FilterMode::Nearest);
        if self.target.as_ref().is_none_or(|(m, _)| *m != k) {
            let rt = render_target(W as u32 * k, H as u32 * k);
            rt.texture.set_filter(FilterMode::Linear);
            self.target = Some((k, rt));
        }
        let Some((_, rt)) = &self.target else { return };
        let (tw, th) = ((W as u32 * k) as f32, (H as u32 * k) as f32);
        let mut camera = Camera2D::from_display_rect(Rect::new(0.0, 0.0, tw, th));
        camera.render_target = Some(rt.clone());
        set_camera(&camera);
        clear_background(BLACK);
        draw_texture_ex(
            texture,
            0.0,
            0.0,
            WHITE,
            DrawTextureParams { dest_size: Some(vec2(tw, th)), ..Default::default() },
        );
        set_default_camera();
        let params = DrawTextureParams { dest_size: Some(vec2(w, h)), flip_y: true, ..Default::default() };
        draw_texture_ex(&rt.texture, x, y, WHITE, params);
    }
}

/// egui's points per pixel: the panel's text grows with the window's height (1 at 768 pixels).
fn panel_scale() -> f32 {
    (screen_height() / 768.0).clamp(0.75, 3.0)
}

/// Saves the settings: the javelin, the release, the throws file and the window's size.
fn save_prefs(app: &App, prefs: Prefs) {
    let p = Prefs {
        model: app.session.model().source().key(),
        release: app.session.release(),
        throws_file: app.session.throws_path().to_string(),
        window_width: screen_width().round().max(320.0) as u32,
        window_height: screen_height().round().max(256.0) as u32,
        ..prefs
    };
    if let Err(e) = p.save_default() {
        eprintln!("javelin: cannot save the settings: {e}");
    }
}

/// The replayed script's file, for messages.
fn script_name(opts: &Options) -> String {
    opts.replay.as_ref().map_or_else(|| "the replay".into(), |p| p.display().to_string())
}

/// Saves the window's contents (rows come bottom-up from `get_screen_data`) as a PNG.
fn save_read_back(path: &Path) -> Result<(), ReadBackError> {
    let img = get_screen_data();
    let (w, h) = (img.width as usize, img.height as usize);
    let mut rgb = Vec::with_capacity(w * h * 3);
    for row in (0..h).rev() {
        for px in img.bytes[row * w * 4..(row + 1) * w * 4].chunks(4) {
            rgb.extend_from_slice(&px[..3]);
        }
    }
    let img = image::RgbImage::from_raw(w as u32, h as u32, rgb).ok_or(ReadBackError::Size)?;
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .map_err(|e| ReadBackError::Encode(path.to_path_buf(), e))?;
    crate::files::write_file(path, &bytes, crate::files::Overwrite::Never).map_err(ReadBackError::Write)
}

fn write_frame_log(path: &Path, log: &[(f32, f32)]) -> Result<(), WindowError> {
    let mut text = String::from("frame,dt_ms,work_ms\n");
    for (i, (dt, work)) in log.iter().enumerate() {
        text += &format!("{i},{dt:.3},{work:.3}\n");
    }
    crate::files::write_file(path, text.as_bytes(), crate::files::Overwrite::Never).map_err(WindowError::FrameLogWrite)
}
