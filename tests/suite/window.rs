//! The real window under Xvfb: the binary replays a keystroke script through its event path, and each screen
//! read back from the window (`get_screen_data`) equals the headless render of the same state, scaled 2x.
//! Needs a display (`.ci/run` runs the tests under `xvfb-run`); without one it says so and passes, unless
//! `JAVELIN_REQUIRE_WINDOW_TEST` is set.

use std::path::Path;
use std::process::Command;

/// The window tests share one display: xdotool types into whichever window has the focus, so they take
/// turns.
static DISPLAY_LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// xdotool is there, or the test says so and passes (unless the window test is required).
fn xdotool_or_skip() -> bool {
    if Command::new("xdotool").arg("version").output().is_ok() {
        return true;
    }
    assert!(
        std::env::var_os("JAVELIN_REQUIRE_WINDOW_TEST").is_none(),
        "JAVELIN_REQUIRE_WINDOW_TEST is set but xdotool is missing (apt-get install xdotool)"
    );
    eprintln!("xdotool test skipped: no xdotool");
    false
}

/// One key sent to the focused window, then time for the window to take it.
fn key(k: &str) {
    let st = Command::new("xdotool").args(["key", k]).status().unwrap();
    assert!(st.success(), "xdotool key {k}");
    std::thread::sleep(std::time::Duration::from_millis(400));
}

/// True once `p` exists, waiting at most `secs`.
fn wait_for(p: &Path, secs: u64) -> bool {
    let until = std::time::Instant::now() + std::time::Duration::from_secs(secs);
    while !p.exists() && std::time::Instant::now() < until {
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    p.exists()
}

/// Replays the walk of every screen (`tests/window/walk.txt`) in the window with `extra` flags, its dumps
/// read back into `dir/window`, and runs it headless into `dir/headless`: the headless dumps (each has its
/// window twin of the same name).
fn walk_in_window_and_headless(dir: &Path, extra: &[&std::ffi::OsStr]) -> Vec<std::path::PathBuf> {
    let _ = std::fs::remove_dir_all(dir);
    // The frame log goes into this folder, and an output's folder must exist before the run (nothing is made
    // half-way): the replay's own folder the window makes itself.
    std::fs::create_dir_all(dir).unwrap();
    let script_path = Path::new("tests/window/walk.txt");
    let st = Command::new(env!("CARGO_BIN_EXE_javelin"))
        .arg("--replay")
        .arg(script_path)
        .arg("--replay-out")
        .arg(dir.join("window"))
        .args(extra)
        .status()
        .unwrap();
    assert!(st.success(), "the window run failed");
    let steps = javelin::testing::script::parse(&std::fs::read_to_string(script_path).unwrap()).unwrap();
    let mut app = javelin::testing::screens::App::new(javelin::testing::screens::Session::bundled());
    javelin::testing::headless::run(&mut app, &steps, &dir.join("headless")).unwrap()
}

fn display_or_skip() -> bool {
    if std::env::var_os("DISPLAY").is_some() {
        return true;
    }
    assert!(
        std::env::var_os("JAVELIN_REQUIRE_WINDOW_TEST").is_none(),
        "JAVELIN_REQUIRE_WINDOW_TEST is set but there is no DISPLAY"
    );
    eprintln!("window test skipped: no DISPLAY (run under xvfb-run, as .ci/run does)");
    false
}

#[test]
fn the_window_shows_exactly_the_headless_screens() {
    let _turn = DISPLAY_LOCK.lock().unwrap_or_else(|p| p.into_inner());
    if !display_or_skip() {
        return;
    }
    let dir = crate::common::tmp().join(format!("javelin-window-{}", std::process::id()));
    let frames = dir.join("frames.csv");
    let written = walk_in_window_and_headless(&dir, &["--frame-log".as_ref(), frames.as_os_str()]);
    assert_eq!(written.len(), 8);
    for path in written {
        let name = path.file_name().unwrap();
        let small = image::open(&path).unwrap().to_rgb8();
        let big = image::open(dir.join("window").join(name)).unwrap().to_rgb8();
        assert_eq!((big.width(), big.height()), (2 * small.width(), 2 * small.height()), "{name:?}");
        let mut differ = 0usize;
        for (x, y, p) in big.enumerate_pixels() {
            if p != small.get_pixel(x / 2, y / 2) {
                differ += 1;
            }
        }
        assert_eq!(differ, 0, "{name:?}: {differ} of {} window pixels differ", big.width() * big.height());
    }
    // The frame log has one line per frame with the frame time and the loop's own work.
    let log = std::fs::read_to_string(&frames).unwrap();
    let work: Vec<f64> = log.lines().skip(1).map(|l| l.split(',').nth(2).unwrap().parse().unwrap()).collect();
    assert!(work.len() > 300, "{} frames", work.len());
    std::fs::remove_dir_all(&dir).ok();
}

/// Issue 10: the window as a person meets it on a bad day. A settings file with values no release can have
/// and a broken model whose file name has non-ASCII letters in `./models`; keys sent by xdotool. The window
/// must start, say what was wrong, keep the bad settings file, fly after Enter and F5, and still answer F9
/// with a dump.
#[test]
fn the_window_survives_bad_settings_and_a_broken_non_ascii_model() {
    let _turn = DISPLAY_LOCK.lock().unwrap_or_else(|p| p.into_inner());
    if !display_or_skip() {
        return;
    }
    if !xdotool_or_skip() {
        return;
    }
    let dir = crate::common::tmp().join(format!("javelin-xdotool-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let config = dir.join("config");
    std::fs::create_dir_all(config.join("javelin")).unwrap();
    std::fs::create_dir_all(dir.join("models")).unwrap();
    let settings = config.join("javelin").join("settings.toml");
    let bad_settings = "format = 1\nmodel = \"apollo-men-800\"\nwindow_width = 1280\nwindow_height = 1024\n\
        dump_dir = \"dumps\"\n\n[release]\nspeed_mps = nan\nspeed_is_nominal = true\nangle_deg = 1000.0\n\
        attack_deg = 1e300\npitch_rate_dps = 0.0\nheight_m = -5.0\nwind_mps = 0.0\n";
    std::fs::write(&settings, bad_settings).unwrap();
    let broken =
        std::fs::read_to_string("models/apollo-men-800.toml").unwrap().replace("mass_kg = 0.8", "mass_kg = -8");
    std::fs::write(dir.join("models").join("prototype-légère.toml"), broken).unwrap();

    let mut child = Command::new(env!("CARGO_BIN_EXE_javelin"))
        .current_dir(&dir)
        .env("XDG_CONFIG_HOME", &config)
        .env("XDG_DATA_HOME", dir.join("data"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let dump = dir.join("dumps").join("javelin-0001.png");
    // The window is up when it answers: F9 on the title screen dumps it.
    std::thread::sleep(std::time::Duration::from_secs(4));
    key("F9");
    let up = wait_for(&dump, 20);
    if !up {
        let _ = child.kill();
        let out = child.wait_with_output().unwrap();
        panic!("the window never answered F9: {}", String::from_utf8_lossy(&out.stderr));
    }
    key("Return");
    key("F5");
    std::thread::sleep(std::time::Duration::from_secs(1));
    key("F9");
    let second = dir.join("dumps").join("javelin-0002.png");
    let answered = wait_for(&second, 10);
    let _ = child.kill();
    let out = child.wait_with_output().unwrap();
    assert!(answered, "no dump after Enter, F5 and F9: {}", String::from_utf8_lossy(&out.stderr));
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"), "{}", String::from_utf8_lossy(&out.stderr));
    // The bad settings were kept beside, byte for byte, and replaced by checked ones.
    assert_eq!(std::fs::read_to_string(config.join("javelin").join("settings.toml.bad")).unwrap(), bad_settings);
    let (now, problems) =
        javelin::testing::prefs::Prefs::from_toml_checked(&std::fs::read_to_string(&settings).unwrap());
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(now.release, javelin::flight::Release::default());
    // The first dump is the title screen; a dump holds the screen without the message line (the message about
    // the settings and the broken model is on the window and, whole, on stderr).
    let title = image::open(&dump).unwrap().to_rgb8();
    assert_eq!((title.width(), title.height()), (640, 512));
    let red = title.pixels().filter(|p| p.0 == [255, 0, 0]).count();
    assert!(red < 2_000, "a dump holds no message line: {red} red pixels");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("settings.toml") && err.contains("prototype-l"), "the start-up notes on stderr: {err}");
    let _ = std::fs::copy(&dump, crate::common::tmp().join("javelin-xdotool-title.png"));
    let _ = std::fs::copy(&second, crate::common::tmp().join("javelin-xdotool-flight.png"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Issue 27: with the F12 panel open and one of its widgets focused (Tab), the program's own keys still
/// work: F9 and F10 dump, Esc takes the focus out of the panel and goes back a screen.
#[test]
fn the_panels_focus_leaves_the_function_keys_and_esc_to_the_program() {
    let _turn = DISPLAY_LOCK.lock().unwrap_or_else(|p| p.into_inner());
    if !display_or_skip() || !xdotool_or_skip() {
        return;
    }
    let dir = crate::common::tmp().join(format!("javelin-panel-keys-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("config")).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_javelin"))
        .current_dir(&dir)
        .env("XDG_CONFIG_HOME", dir.join("config"))
        .env("XDG_DATA_HOME", dir.join("data"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let dump = |n: u32, bw: bool| dir.join("dumps").join(format!("javelin-{n:04}{}.png", if bw { "-bw" } else { "" }));
    std::thread::sleep(std::time::Duration::from_secs(4));
    key("F9");
    let up = wait_for(&dump(1, false), 20);
    let steps_answered = up && {
        key("Return");
        key("F12");
        std::thread::sleep(std::time::Duration::from_secs(1));
        key("Tab");
        key("Tab");
        key("F9");
        let f9 = wait_for(&dump(2, false), 10);
        key("F10");
        // Black-and-white dumps are numbered on their own.
        let f10 = wait_for(&dump(1, true), 10);
        key("Escape");
        key("F9");
        f9 && f10 && wait_for(&dump(3, false), 10)
    };
    let _ = child.kill();
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(up, "the window never answered F9: {err}");
    assert!(steps_answered, "a key was swallowed by the panel's focus: {err}");
    // Esc went back from the release data to the title: the last dump is the first one again.
    let (first, last) =
        (image::open(dump(1, false)).unwrap().to_rgb8(), image::open(dump(3, false)).unwrap().to_rgb8());
    assert!(first == last, "after Esc the screen is not the title");
    assert!(image::open(dump(2, false)).unwrap().to_rgb8() != first, "F9 in the panel dumped the release data");
    std::fs::remove_dir_all(&dir).ok();
}

/// The frame as the sharp-bilinear presenter draws it into a `w` x `h` box (docs/workshop.md): each
/// frame pixel flat over its middle, blended with its neighbour over the outer 1/(2k) of its width (k the
/// next whole multiple), the GPU's bilinear lookup written out. The window's read-back must match it.
fn sharp_bilinear(src: &image::RgbImage, w: u32, h: u32) -> image::RgbImage {
    let (sw, sh) = (src.width() as f64, src.height() as f64);
    let k = (f64::from(w) / sw).ceil();
    let region = 0.5 - 0.5 / k;
    let sharpen = |t: f64| {
        let (fl, c) = (t.floor(), t.fract() - 0.5);
        fl + (c - c.clamp(-region, region)) * k + 0.5 - 0.5
    };
    let at = |i: f64, j: f64| src.get_pixel(i.clamp(0.0, sw - 1.0) as u32, j.clamp(0.0, sh - 1.0) as u32).0;
    image::RgbImage::from_fn(w, h, |x, y| {
        let cu = sharpen((f64::from(x) + 0.5) / f64::from(w) * sw);
        let cv = sharpen((f64::from(y) + 0.5) / f64::from(h) * sh);
        let (i, j, tu, tv) = (cu.floor(), cv.floor(), cu - cu.floor(), cv - cv.floor());
        let mut out = [0u8; 3];
        for (c, o) in out.iter_mut().enumerate() {
            let v = f64::from(at(i, j)[c]) * (1.0 - tu) * (1.0 - tv)
                + f64::from(at(i + 1.0, j)[c]) * tu * (1.0 - tv)
                + f64::from(at(i, j + 1.0)[c]) * (1.0 - tu) * tv
                + f64::from(at(i + 1.0, j + 1.0)[c]) * tu * tv;
            *o = v.round() as u8;
        }
        image::Rgb(out)
    })
}

/// Issue 28: a window that is not a whole multiple of the frame (1000 x 800, 1.5625 times) shows every
/// screen sharp-bilinear: the read-back equals the reference above to within the GPU's rounding, where a
/// plain nearest upscale would differ on thousands of pixels.
#[test]
fn a_window_between_whole_multiples_shows_the_frame_sharp_bilinear() {
    let _turn = DISPLAY_LOCK.lock().unwrap_or_else(|p| p.into_inner());
    if !display_or_skip() {
        return;
    }
    let dir = crate::common::tmp().join(format!("javelin-sharp-{}", std::process::id()));
    for path in walk_in_window_and_headless(&dir, &["--replay-size".as_ref(), "1000x800".as_ref()]) {
        let name = path.file_name().unwrap();
        let small = image::open(&path).unwrap().to_rgb8();
        let shown = image::open(dir.join("window").join(name)).unwrap().to_rgb8();
        assert_eq!((shown.width(), shown.height()), (1000, 800), "{name:?}");
        let reference = sharp_bilinear(&small, 1000, 800);
        let (mut worst, mut nearest_differs) = (0u8, 0usize);
        for (x, y, p) in shown.enumerate_pixels() {
            let r = reference.get_pixel(x, y);
            worst = worst.max((0..3).map(|c| p[c].abs_diff(r[c])).max().unwrap_or(0));
            let n = small.get_pixel(x * 640 / 1000, y * 512 / 800);
            nearest_differs += usize::from((0..3).any(|c| p[c].abs_diff(n[c]) > 8));
        }
        assert!(worst <= 3, "{name:?}: a pixel differs from sharp bilinear by {worst}");
        assert!(nearest_differs > 1000, "{name:?}: only {nearest_differs} pixels differ from nearest");
    }
    std::fs::remove_dir_all(&dir).ok();
}
