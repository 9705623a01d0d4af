//! The workshop panel headless (issue 26): egui runs on raw input without a window, so the panel is laid
//! out, read and clicked as a person would use it, and what it changes in the session is checked.
use egui_macroquad::egui;
use javelin::flight::{Settings, simulate};
use javelin::testing::panel::Panel;
use javelin::testing::screens::{App, ScreenId, Session};

/// The panel beside a 1280 x 800 window, and what a frame of it shows.
struct Headless {
    ctx: egui::Context,
    panel: Panel,
    app: App,
}

impl Headless {
    fn new() -> Headless {
        let mut panel = Panel::new();
        panel.open = true;
        Headless { ctx: egui::Context::default(), panel, app: App::new(Session::bundled()) }
    }

    /// One frame with these input events: every text drawn, with the box it covers.
    fn frame(&mut self, events: Vec<egui::Event>) -> Vec<(String, egui::Rect)> {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1280.0, 800.0))),
            events,
            ..Default::default()
        };
        let (ctx, panel, app) = (&self.ctx, &mut self.panel, &mut self.app);
        let out = ctx.run(input, |ctx| panel.ui(ctx, app));
        let mut texts = Vec::new();
        for clipped in &out.shapes {
            collect_texts(&clipped.shape, &mut texts);
        }
        texts
    }

    /// A click (press and release) at `at`, then a frame to let the panel act on it.
    fn click(&mut self, at: egui::Pos2) -> Vec<(String, egui::Rect)> {
        let button = |pressed| egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        };
        self.frame(vec![egui::Event::PointerMoved(at)]);
        self.frame(vec![button(true)]);
        self.frame(vec![button(false)]);
        self.frame(vec![])
    }
}

fn collect_texts(shape: &egui::Shape, out: &mut Vec<(String, egui::Rect)>) {
    match shape {
        egui::Shape::Text(t) => out.push((t.galley.text().to_string(), t.galley.rect.translate(t.pos.to_vec2()))),
        egui::Shape::Vec(v) => v.iter().for_each(|s| collect_texts(s, out)),
        _ => {}
    }
}

/// The box of the first text that contains `what`.
fn find(texts: &[(String, egui::Rect)], what: &str) -> egui::Rect {
    let names: Vec<&str> = texts.iter().map(|t| t.0.as_str()).collect();
    texts.iter().find(|t| t.0.contains(what)).map(|t| t.1).unwrap_or_else(|| panic!("no {what:?} in {names:?}"))
}

#[test]
fn the_panel_shows_the_sessions_flight_and_its_fly_button_flies_it() {
    let mut h = Headless::new();
    let texts = h.frame(vec![]);
    let texts = if texts.is_empty() { h.frame(vec![]) } else { texts };
    find(&texts, "Workshop panel");
    let s = &h.app.session;
    let f = simulate(&**s.model(), &s.release(), s.env(), &Settings::summary_only()).unwrap();
    find(&texts, &format!("Range {:.2} m, tip first", f.summary.range_m));
    find(&texts, "P(valid) ");
    assert_eq!(h.app.screen_id(), Some(ScreenId::Title));
    let button = find(&texts, "Fly on the retro screen");
    h.click(button.center());
    assert_eq!(h.app.screen_id(), Some(ScreenId::Flight), "the button did not fly");
}

#[test]
fn a_slider_moved_in_the_panel_is_the_sessions_release_and_the_range_follows() {
    let mut h = Headless::new();
    h.frame(vec![]);
    let texts = h.frame(vec![]);
    let before = h.app.session.release().speed_mps;
    // The VN slider lies left of its label: a click near its right end sets a high VN.
    let label = find(&texts, "VN m/s");
    let texts = h.click(egui::pos2(label.left() - 75.0, label.center().y));
    let after = h.app.session.release().speed_mps;
    assert!(after > before + 5.0, "VN {before} -> {after}");
    let s = &h.app.session;
    let f = simulate(&**s.model(), &s.release(), s.env(), &Settings::summary_only()).unwrap();
    find(&texts, &format!("Range {:.2} m", f.summary.range_m));
}

#[test]
fn a_throws_path_typed_into_the_panel_is_kept_and_opened() {
    let mut h = Headless::new();
    h.app.session.remember_throws_path("e");
    h.frame(vec![]);
    let texts = h.frame(vec![]);
    // Into the field, to its end, and the rest of the path typed.
    let field = find(&texts, "Open");
    h.click(egui::pos2(field.left() - 40.0, field.center().y));
    let end = egui::Event::Key {
        key: egui::Key::End,
        physical_key: None,
        pressed: true,
        repeat: false,
        modifiers: egui::Modifiers::NONE,
    };
    h.frame(vec![end, egui::Event::Text("xamples/throws/workshop.csv".into())]);
    assert_eq!(h.app.session.throws_path(), "examples/throws/workshop.csv");
    let texts = h.frame(vec![]);
    h.click(find(&texts, "Open").center());
    // Opened on a worker: the panel polls nothing itself, the session does.
    for _ in 0..600 {
        h.app.session.poll_throws();
        if h.app.session.throws().is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert!(h.app.session.throws().is_some(), "the throws file was not opened");
    let texts = h.frame(vec![]);
    find(&texts, "Ben Sample: 8 throws");
}
