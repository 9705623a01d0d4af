//! A screen of the program rendered without a window, to PNG: the pictures of `javelin shot`, for a library
//! user (a report, a web page, a check of one's own models). The screens themselves are not the library's
//! interface; this is their one door: a screen by name ([`SHOT_SCREENS`]), set up with a model, a release and
//! the air, drawn once into a 640 x 512 frame of 16 colours, written as PNG and its texts as JSON.
//!
//! ```ignore
//! let model = javelin::catalog::find("apollo-men-800")?;
//! let shot = javelin::screenshot::render(&model, Release::default(), Environment::default(), "result",
//!     &ShotOptions::default())?;
//! let png: Vec<u8> = shot.png(Ink::Colour { phase: 0 }, 2)?;
//! ```

use crate::catalog::Model;
use crate::fb::Frame;
use crate::flight::{Environment, Release};

pub use crate::fb::{Ink, PngError};
pub use crate::headless::{SHOT_SCREENS, ShotError, ShotOptions};
pub use crate::screens::NoDesign;

/// A screen drawn: 640 x 512 pixels of the 16 colours, and the texts drawn on them.
#[derive(Debug)]
pub struct Screenshot {
    frame: Frame,
}

/// Sets up `screen` (one of [`SHOT_SCREENS`]) as `javelin shot` does, on the bundled models with `model`
/// selected, the release and the air given (the screens that show a flight fly it), and draws it.
pub fn render(
    model: &Model,
    release: Release,
    env: Environment,
    screen: &str,
    opts: &ShotOptions,
) -> Result<Screenshot, ShotError> {
    let mut session = crate::screens::Session::bundled();
    session.select_loaded(model);
    session.set_release(release);
    session.set_env(env);
    let app = crate::headless::shot(session, screen, opts)?;
    Ok(Screenshot { frame: app.render() })
}

impl Screenshot {
    /// The picture as PNG bytes in `ink`, each pixel `scale` x `scale` (at least 1).
    pub fn png(&self, ink: Ink, scale: usize) -> Result<Vec<u8>, PngError> {
        self.frame.png(ink, scale)
    }

    /// The texts the screen drew, as JSON (what `javelin shot --texts` writes): each string, the box it covers
    /// in pixels of the 640 x 512 frame, its ink and the paper under it in RGB as `ink` prints them.
    pub fn texts_json(&self, ink: Ink) -> String {
        crate::headless::texts_json(&self.frame, ink)
    }
}
