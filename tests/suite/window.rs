//! The real window under Xvfb: the binary replays a keystroke script through its event path, and each screen
//! read back from the window (`get_screen_data`) equals the headless render of the same state, scaled 2x.
//! Needs a display (`.ci/run` runs the tests under `xvfb-run`); without one it says so and passes, unless
//! `JAVELIN_REQUIRE_WINDOW_TEST` is set.

use std::path::Path;
use std::process::Command;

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
    if !display_or_skip() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("javelin-window-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let script_path = Path::new("tests/window/walk.txt");
    let frames = dir.join("frames.csv");
    let st = Command::new(env!("CARGO_BIN_EXE_javelin"))
        .arg("--replay")
        .arg(script_path)
        .arg("--replay-out")
        .arg(dir.join("window"))
        .arg("--frame-log")
        .arg(&frames)
        .status()
        .unwrap();
    assert!(st.success(), "the window run failed");
    // The same script headless.
    let steps = javelin::script::parse(&std::fs::read_to_string(script_path).unwrap()).unwrap();
    let mut app = javelin::screens::App::new(javelin::screens::Session::bundled());
    let written = javelin::script::run(&mut app, &steps, &dir.join("headless")).unwrap();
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
