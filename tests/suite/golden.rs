//! Golden screens a reviewer can read: `screenshots/NAME.png` and its texts beside it as
//! `screenshots/NAME.texts.json` (what `javelin shot --texts` writes: each text drawn, its box, its ink and its
//! paper), both compared with today's render.
//!
//! The pictures are compared as decoded pixels, never as bytes: two PNG encoders (or two versions of one) write
//! the same pixels in different bytes, and two goldens here (`optimise`, `spread`) are such files, equal to
//! today's render pixel for pixel though not byte for byte. So an update rewrites a golden's PNG only when its
//! pixels changed, and its texts only when they changed: a golden's bytes never churn.
//!
//! - `UPDATE_SNAPSHOTS=map,isometric cargo test --test suite screens_golden::` updates the goldens named, and only
//!   those (the others are compared as always; a name that is no golden fails the test
//!   `screens_golden::update_snapshots_names_goldens`);
//! - `UPDATE_SNAPSHOTS=1` (or `all`) updates every golden that changed;
//! - each update prints on stderr what changed: how many pixels, and the texts gone (`-`) and new (`+`), or that
//!   nothing did (`NAME: unchanged`);
//! - a mismatch fails with the same account and writes `NAME.actual.png` and `NAME.diff.png` beside the golden
//!   (the changed pixels magenta on the picture dimmed), which git ignores.
//!
//! The README and the docs show no picture from `screenshots/`: a golden they show is copied, same bytes, to
//! `docs/images/NAME.png` (its name the golden's). An update of a golden rewrites its copy there too, and the test
//! `golden::every_docs_copy_of_a_golden_is_the_golden` fails when a copy differs from its golden in pixels.
use javelin::testing::fb::{Frame, H, Ink, W};
use javelin::testing::headless;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The folder of the goldens.
pub fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("screenshots")
}

/// The folder of the pictures the README and the docs show: the copies of goldens among them are named as
/// their goldens.
pub fn docs_images_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("docs").join("images")
}

/// What `UPDATE_SNAPSHOTS` asks for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Update {
    /// Compare only (the variable unset or empty).
    Nothing,
    /// Update every golden (`1` or `all`).
    All,
    /// Update the goldens of these names.
    Named(Vec<String>),
}

impl Update {
    /// What a value of `UPDATE_SNAPSHOTS` asks for.
    pub fn parse(value: Option<&str>) -> Update {
        match value.map(str::trim) {
            None | Some("") => Update::Nothing,
            Some(v) if v == "1" || v.eq_ignore_ascii_case("all") => Update::All,
            Some(v) => Update::Named(v.split(',').map(str::trim).filter(|n| !n.is_empty()).map(String::from).collect()),
        }
    }

    /// What the environment asks for.
    pub fn from_env() -> Update {
        Update::parse(std::env::var("UPDATE_SNAPSHOTS").ok().as_deref())
    }

    /// Whether the golden `name` is to be updated.
    pub fn covers(&self, name: &str) -> bool {
        match self {
            Update::Nothing => false,
            Update::All => true,
            Update::Named(names) => names.iter().any(|n| n == name),
        }
    }
}

/// How a render differs from its golden: the pixels that differ (`None`: no golden picture) and the texts gone
/// and new (`None`: no golden texts).
#[derive(Debug, Default)]
pub struct Change {
    /// Pixels that differ, or `None` when the golden PNG is missing.
    pub pixels: Option<usize>,
    /// The texts in the golden and not in the render, each as one line.
    pub gone: Vec<String>,
    /// The texts in the render and not in the golden.
    pub new: Vec<String>,
    /// The golden texts file is missing.
    pub no_texts: bool,
    /// The same texts, in another order (what is drawn over what changed).
    pub reordered: bool,
}

impl Change {
    /// True when the render is its golden.
    pub fn is_none(&self) -> bool {
        self.pixels == Some(0) && !self.no_texts && self.gone.is_empty() && self.new.is_empty() && !self.reordered
    }

    /// The account of it, one line a fact.
    pub fn account(&self, name: &str) -> String {
        let mut lines = vec![match self.pixels {
            None => format!("{name}: no golden picture {name}.png"),
            Some(n) => format!("{name}: {n} pixels differ"),
        }];
        if self.no_texts {
            lines.push(format!("{name}: no golden texts {name}.texts.json"));
        }
        lines.extend(self.gone.iter().map(|t| format!("  - {t}")));
        lines.extend(self.new.iter().map(|t| format!("  + {t}")));
        if self.reordered {
            lines.push("  the same texts, drawn in another order".into());
        }
        lines.join("\n")
    }
}

/// One text of a texts file as one line: its string, box, ink and paper.
fn text_line(t: &serde_json::Value) -> String {
    format!(
        "{} at ({}, {}) {}x{} ink {} paper {}",
        t["text"], t["x"], t["y"], t["w"], t["h"], t["ink_rgb"], t["paper_rgb"]
    )
}

/// The texts of a texts file, each as one line (an unreadable file reads as none).
fn text_lines(json: &str) -> Vec<String> {
    let v: serde_json::Value = serde_json::from_str(json).unwrap_or_default();
    v["texts"].as_array().map(|a| a.iter().map(text_line).collect()).unwrap_or_default()
}

/// The texts of `golden` not in `actual` and those of `actual` not in `golden`, counted as a multiset, each in
/// its file's order.
fn texts_diff(golden: &[String], actual: &[String]) -> (Vec<String>, Vec<String>) {
    let minus = |a: &[String], b: &[String]| {
        let mut left: Vec<&String> = b.iter().collect();
        a.iter()
            .filter(|t| match left.iter().position(|u| u == t) {
                Some(k) => {
                    left.remove(k);
                    false
                }
                None => true,
            })
            .cloned()
            .collect::<Vec<_>>()
    };
    (minus(golden, actual), minus(actual, golden))
}

/// Writes on the terminal even while the test harness captures the test's output (an update says what it
/// changed however the tests are run).
fn tell(text: &str) {
    let _ = writeln!(std::io::stderr(), "{text}");
}

/// Compares a frame with `screenshots/NAME.png` pixel for pixel as `ink` prints it, and its texts with
/// `screenshots/NAME.texts.json`; updates both when `UPDATE_SNAPSHOTS` names the golden (see the module's
/// words), else panics on a difference with its account.
pub fn check(name: &str, frame: &Frame, ink: Ink) {
    check_in(&golden_dir(), &docs_images_dir(), name, frame, ink, &Update::from_env());
}

/// [`check`] against the goldens in `dir`, updating as `update` says; an update also makes `copies/NAME.png`, if
/// there is one, the golden's bytes again.
pub fn check_in(dir: &Path, copies: &Path, name: &str, frame: &Frame, ink: Ink, update: &Update) {
    let png = dir.join(format!("{name}.png"));
    let texts = dir.join(format!("{name}.texts.json"));
    let actual = frame.to_rgb(ink, 1);
    let actual_texts = headless::texts_json(frame, ink);
    // A golden of another size reads as one whose every pixel differs.
    let want = image::open(&png).ok().map(|g| g.to_rgb8());
    let same_size = |g: &image::RgbImage| (g.width() as usize, g.height() as usize) == (W, H);
    let golden_texts = std::fs::read_to_string(&texts).ok();
    let (golden_lines, actual_lines) = (text_lines(golden_texts.as_deref().unwrap_or("")), text_lines(&actual_texts));
    let (gone, new) = texts_diff(&golden_lines, &actual_lines);
    let change = Change {
        pixels: want.as_ref().map(|g| {
            if same_size(g) {
                actual.chunks(3).zip(g.as_raw().chunks(3)).filter(|(a, b)| a != b).count()
            } else {
                W * H
            }
        }),
        reordered: gone.is_empty() && new.is_empty() && golden_lines != actual_lines,
        gone,
        new,
        no_texts: golden_texts.is_none(),
    };
    // A texts file equal in its texts but not in its bytes (written by another serializer) is left alone too.
    if change.is_none() {
        if update.covers(name) {
            tell(&format!("{name}: unchanged (pixels and texts)"));
            renew_copy(&png, copies, name);
        }
        return;
    }
    if update.covers(name) {
        if change.pixels != Some(0) {
            headless::save_png(frame, &png, ink, 1, javelin::files::Overwrite::Allowed).unwrap();
        }
        if change.no_texts || golden_lines != actual_lines {
            std::fs::write(&texts, &actual_texts).unwrap();
        }
        tell(&format!("updated {}", change.account(name)));
        renew_copy(&png, copies, name);
        return;
    }
    let mut account = change.account(name);
    if let Some(g) = &want
        && same_size(g)
        && change.pixels != Some(0)
    {
        account += &write_actual_and_diff(dir, name, frame, ink, &actual, g.as_raw());
    }
    panic!("{account}\n(UPDATE_SNAPSHOTS={name} updates this golden after you have looked at it)");
}

/// Makes `copies/NAME.png`, when there is one, the golden `png`'s bytes (a copy is never made where there was
/// none: which goldens the docs show is the docs' choice), and says so when it changed.
fn renew_copy(png: &Path, copies: &Path, name: &str) {
    let copy = copies.join(format!("{name}.png"));
    if !copy.is_file() {
        return;
    }
    let golden = std::fs::read(png).unwrap();
    if std::fs::read(&copy).ok().as_deref() != Some(&golden[..]) {
        std::fs::write(&copy, &golden).unwrap();
        tell(&format!("{name}: its copy {} rewritten", copy.display()));
    }
}

/// The copies in `copies` of the goldens in `dir` (the PNGs named as a golden) that differ from their golden in
/// pixels, each with how; and how many copies there are.
pub fn stale_copies(dir: &Path, copies: &Path) -> (Vec<String>, usize) {
    let names = golden_names(dir);
    let mut stale = Vec::new();
    let mut count = 0;
    for n in golden_names(copies).into_iter().filter(|n| names.contains(n)) {
        count += 1;
        let rgb = |p: PathBuf| image::open(&p).map(|i| i.to_rgb8());
        match (rgb(dir.join(format!("{n}.png"))), rgb(copies.join(format!("{n}.png")))) {
            (Ok(g), Ok(c)) if g == c => {}
            (Ok(g), Ok(c)) if g.dimensions() == c.dimensions() => {
                let differ = g.as_raw().chunks(3).zip(c.as_raw().chunks(3)).filter(|(a, b)| a != b).count();
                stale.push(format!("{n}: {differ} pixels differ"));
            }
            (Ok(g), Ok(c)) => stale.push(format!("{n}: {:?} pixels, the golden {:?}", c.dimensions(), g.dimensions())),
            (g, c) => stale.push(format!("{n}: unreadable ({:?}, {:?})", g.err(), c.err())),
        }
    }
    (stale, count)
}

/// Every picture in docs/images named as a golden is a copy of it, pixel for pixel (`UPDATE_SNAPSHOTS=NAME`
/// rewrites both); and the comparison sees a copy that differs.
#[test]
fn every_docs_copy_of_a_golden_is_the_golden() {
    let (stale, count) = stale_copies(&golden_dir(), &docs_images_dir());
    assert!(
        stale.is_empty(),
        "docs/images copies that are not their golden in screenshots/:\n{}\n(UPDATE_SNAPSHOTS=NAME rewrites a copy)",
        stale.join("\n")
    );
    assert!(count >= 10, "only {count} copies of goldens in docs/images (the README shows ten)");

    let scratch = crate::common::tmp().join(format!("javelin-golden-copies-{}", std::process::id()));
    let (goldens, copies) = (scratch.join("goldens"), scratch.join("copies"));
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&goldens).unwrap();
    std::fs::create_dir_all(&copies).unwrap();
    let mut f = Frame::new();
    f.text(8, 8, "COPY", javelin::testing::fb::colour::WHITE, 1);
    let ink = Ink::Colour { phase: 0 };
    let named = Update::Named(vec!["c".into()]);
    check_in(&goldens, &copies, "c", &f, ink, &named);
    assert!(!copies.join("c.png").exists(), "an update makes no copy where there was none");
    std::fs::copy(goldens.join("c.png"), copies.join("c.png")).unwrap();
    assert_eq!(stale_copies(&goldens, &copies), (vec![], 1));
    f.text(8, 24, "MORE", javelin::testing::fb::colour::WHITE, 1);
    check_in(&goldens, &scratch, "c", &f, ink, &named);
    let (stale, _) = stale_copies(&goldens, &copies);
    assert!(stale.len() == 1 && stale[0].starts_with("c: ") && stale[0].ends_with(" pixels differ"), "{stale:?}");
    check_in(&goldens, &copies, "c", &f, ink, &named);
    assert_eq!(std::fs::read(copies.join("c.png")).unwrap(), std::fs::read(goldens.join("c.png")).unwrap());
    assert_eq!(stale_copies(&goldens, &copies), (vec![], 1));
    std::fs::remove_dir_all(&scratch).ok();
}

/// Writes NAME.actual.png and NAME.diff.png beside the golden; says where (or why not).
fn write_actual_and_diff(dir: &Path, name: &str, frame: &Frame, ink: Ink, actual: &[u8], want: &[u8]) -> String {
    let actual_path = dir.join(format!("{name}.actual.png"));
    let diff_path = dir.join(format!("{name}.diff.png"));
    let diff: Vec<u8> = actual
        .chunks(3)
        .zip(want.chunks(3))
        .flat_map(|(a, b)| if a == b { [a[0] / 4, a[1] / 4, a[2] / 4] } else { [255, 0, 255] })
        .collect();
    let wrote = headless::save_png(frame, &actual_path, ink, 1, javelin::files::Overwrite::Allowed)
        .map_err(|e| e.to_string())
        .and_then(|()| {
            image::RgbImage::from_raw(W as u32, H as u32, diff)
                .ok_or_else(|| "the diff is not a whole picture".to_string())?
                .save(&diff_path)
                .map_err(|e| e.to_string())
        });
    match wrote {
        Ok(()) => format!("\nsee {} and {}", actual_path.display(), diff_path.display()),
        Err(e) => format!("\n(the actual picture and the diff were not written: {e})"),
    }
}

/// Every golden in the folder: the names of its PNGs (the failures' `.actual.png` and `.diff.png` aside).
pub fn golden_names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|f| f.strip_suffix(".png").map(String::from))
        .filter(|n| !n.ends_with(".actual") && !n.ends_with(".diff"))
        .collect();
    names.sort();
    names
}
