//! The library's one door to the screens, `javelin::screenshot`, through its public interface only: a screen it
//! renders is the golden `javelin shot` renders (screenshots/), pixel for pixel and text for text.

use javelin::flight::{Environment, Release};
use javelin::screenshot::{self, Ink, SHOT_SCREENS, ShotError, ShotOptions};
use std::path::PathBuf;

fn golden(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("screenshots").join(name)
}

fn pixels(png: &[u8]) -> image::RgbImage {
    image::load_from_memory(png).expect("a PNG").to_rgb8()
}

fn texts(json: &str) -> serde_json::Value {
    serde_json::from_str(json).expect("JSON")
}

fn render(screen: &str, opts: &ShotOptions) -> Result<screenshot::Screenshot, ShotError> {
    let model = javelin::catalog::bundled("apollo-men-800").expect("bundled");
    screenshot::render(&model, Release::default(), Environment::default(), screen, opts)
}

#[test]
fn a_screen_rendered_through_the_library_is_its_golden() {
    let colour = Ink::Colour { phase: 0 };
    for (name, screen, ink) in
        [("result", "result", colour), ("result-bw", "result", Ink::BlackAndWhite), ("title", "title", colour)]
    {
        let shot = render(screen, &ShotOptions::default()).unwrap();
        let want = std::fs::read(golden(&format!("{name}.png"))).unwrap();
        assert!(pixels(&shot.png(ink, 1).unwrap()) == pixels(&want), "{name}: the pixels differ from the golden");
        let want = std::fs::read_to_string(golden(&format!("{name}.texts.json"))).unwrap();
        assert_eq!(texts(&shot.texts_json(ink)), texts(&want), "{name}: the texts differ from the golden");
    }
}

#[test]
fn a_scale_makes_each_pixel_a_square_of_that_side() {
    let shot = render("title", &ShotOptions::default()).unwrap();
    let one = pixels(&shot.png(Ink::Colour { phase: 0 }, 1).unwrap());
    let three = pixels(&shot.png(Ink::Colour { phase: 0 }, 3).unwrap());
    assert_eq!((one.width(), one.height()), (640, 512));
    assert_eq!((three.width(), three.height()), (1920, 1536));
    for (x, y) in [(0, 0), (100, 37), (639, 511), (320, 256)] {
        assert_eq!(three.get_pixel(3 * x + 2, 3 * y + 1), one.get_pixel(x, y), "at ({x}, {y})");
    }
}

#[test]
fn a_screen_that_cannot_be_set_up_says_why() {
    let e = render("radar", &ShotOptions::default()).unwrap_err();
    assert_eq!(e, ShotError::UnknownScreen("radar".into()));
    assert!(e.to_string().contains(&SHOT_SCREENS.join(", ")), "{e}");
    assert_eq!(render("throws", &ShotOptions::default()).unwrap_err(), ShotError::ThrowsNeedsFile);
    let graph = ShotOptions { graph: Some("colour".into()), ..ShotOptions::default() };
    assert_eq!(render("graph", &graph).unwrap_err(), ShotError::UnknownGraph("colour".into()));
    assert!(matches!(render("design", &ShotOptions::default()), Err(ShotError::DesignNeedsProfile(_))));
}
