//! Reports a federation would accept (docs/reports.md): `evaluate --format html|md`, read as their reader
//! would: what they hold (provenance checked against `sha256sum`, the specification, "never" written out, the
//! settings), figures drawn by plotters at 1600 px on white paper, a page with nothing outside it, and the
//! page in a real browser (headless Chromium) to PNG and to A4 PDF.
use crate::common::{bundled_file, fails, run_javelin, sha256sum};
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    crate::common::fresh("reports", name)
}

/// Runs `evaluate` of the Apollo against the pre-1986 javelin into `dir` in `format`, which must succeed.
fn evaluate_into(dir: &Path, format: &str) {
    let args = [
        "evaluate",
        "--model",
        "apollo-men-800",
        "--against",
        "old-rules-men-800",
        "--speeds",
        "26:30:3",
        "--format",
        format,
        "--out-dir",
        dir.to_str().unwrap(),
    ];
    let o = run_javelin(&args, 180);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// What both forms of the report must say.
fn holds_what_section_15_lists(text: &str) {
    let apollo = sha256sum(&bundled_file("apollo-men-800"));
    let old = sha256sum(&bundled_file("old-rules-men-800"));
    for must in [
        "Apollo 800 g new rules (men) against Old rules 800 g (men, pre-1986)",
        &format!("by javelin {}", env!("CARGO_PKG_VERSION")),
        " UTC ",
        apollo.as_str(),
        old.as_str(),
        "models/apollo-men-800.toml",
        "mass (g)",
        "tip to CG (m)",
        "pitch inertia (kg m^2)",
        "largest diameter (mm)",
        "What differs",
        "tip to CG: 0.990 against 1.040 m (-0.050)",
        "release height z(0): 1.80 m; air density 1.20 kg/m^3; no wind",
        "2000 draws per optimum with seed 1",
        "never",
        "attack margin down",
        "before the javelin lands tail first",
        "a reconstruction",
        "men-800",
        "conforms",
        "tip-first boundary",
    ] {
        assert!(text.contains(must), "the report lacks {must:?}");
    }
    assert!(!text.contains("-/-"), "margins are words, not the screen's -/-");
}

#[test]
fn the_markdown_report_holds_the_provenance_and_figures_at_print_resolution() {
    let dir = scratch("md");
    evaluate_into(&dir, "md");
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    holds_what_section_15_lists(&md);
    for figure in ["range", "gain", "landing", "contours"] {
        assert!(md.contains(&format!("]({figure}.png)")), "report.md links {figure}.png");
        let img = image::open(dir.join(format!("{figure}.png"))).unwrap().to_rgb8();
        assert!(img.width() >= 1600, "{figure}.png is {} px wide", img.width());
        // White paper: the corners are white, and there is ink (more than a few lines' worth) in between.
        assert_eq!(img.get_pixel(0, 0).0, [255, 255, 255], "{figure}.png's paper");
        let ink = img.pixels().filter(|p| p.0.iter().all(|c| *c < 128)).count();
        assert!(ink > 5000, "{figure}.png has text and axes ({ink} dark pixels)");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_html_report_is_one_self_contained_page() {
    let dir = scratch("html");
    evaluate_into(&dir, "html");
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    holds_what_section_15_lists(&html);
    assert_eq!(html.matches("<svg").count(), 4, "the four figures inline");
    for outside in ["<script", "<link", "src=", "href=", "@import", "url("] {
        assert!(!html.contains(outside), "the page reaches outside itself: {outside}");
    }
    assert!(html.contains("@page { size: A4"), "printable on A4");
    // A second run into the same folder refuses before writing anything.
    fails(
        &[
            "evaluate",
            "--model",
            "apollo-men-800",
            "--against",
            "old-rules-men-800",
            "--format",
            "html",
            "--out-dir",
            dir.to_str().unwrap(),
        ],
        "holds report.html already",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn workshop() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/throws/workshop.csv").display().to_string()
}

#[test]
fn the_throws_report_has_a_page_per_athlete_and_the_model_check() {
    let dir = scratch("throws");
    let file = workshop();
    let o = run_javelin(&["throws", &file, "--report", dir.to_str().unwrap()], 120);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for text in [&html, &md] {
        for must in [
            "Anna Example: 8 throws",
            "Ben Sample: 8 throws",
            "standard deviation",
            "the best release is psi(0)",
            "The one change that gains most:",
            "lift factor is",
            "days since 2026-06-10",
            "2026-06-10",
        ] {
            assert!(text.contains(must) || must.starts_with("days") && text == &md, "the throws report lacks {must:?}");
        }
    }
    let athletes = html.matches("<h2>").count() - 1;
    assert_eq!(athletes, 3, "three athletes and the model check");
    assert_eq!(
        html.matches("<div class=\"page\">").count(),
        athletes - 1,
        "each athlete after the first starts a page"
    );
    assert_eq!(html.matches("<svg").count(), 2 * athletes, "VN by date and measured against simulated, inline");
    for k in 1..=athletes {
        for figure in [format!("vn-by-date-{k}.png"), format!("measured-{k}.png")] {
            assert!(md.contains(&format!("]({figure})")), "report.md links {figure}");
            assert!(image::open(dir.join(&figure)).unwrap().width() >= 1600, "{figure}");
        }
    }
    // A folder holding a report is refused before a throw is flown.
    fails(&["throws", &file, "--report", dir.to_str().unwrap()], "holds report.html, report.md already");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs `evaluate` of `model` against `against` at the default speeds into `dir` in `format`, which must
/// succeed.
fn evaluate_default(model: &str, against: &str, dir: &Path, format: &str) {
    let args =
        ["evaluate", "--model", model, "--against", against, "--format", format, "--out-dir", dir.to_str().unwrap()];
    let o = run_javelin(&args, 300);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn a_javelin_made_from_its_profile_is_shown_as_one() {
    let dir = scratch("profile");
    let args = [
        "evaluate",
        "--model",
        "women-600",
        "--against",
        "aerodyne-ladies-600",
        "--speeds",
        "24:26:2",
        "--format",
        "md",
        "--out-dir",
        dir.to_str().unwrap(),
    ];
    let o = run_javelin(&args, 180);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for must in [
        "computed from its profile",
        "calibration constants",
        "a reconstruction",
        "rules of shape",
        "150 mm from the tail",
        "The outline of the prototype",
        "diameters magnified",
        "centres of pressure",
    ] {
        assert!(md.contains(must), "the report of a profile lacks {must:?}");
    }
    // The rules of shape as a table: rule, value, limit, kept; the tail's diameter in mm.
    assert!(md.contains("| rule of shape | value | limit | kept |"), "{md}");
    let tail = md.lines().find(|l| l.starts_with('|') && l.contains("150 mm from the tail")).unwrap();
    assert!(tail.contains(" mm |"), "the value in mm: {tail}");
    // The outline drawn at print resolution, with ink: the body, the grip, the marks.
    let img = image::open(dir.join("outline-1.png")).unwrap().to_rgb8();
    assert!(img.width() >= 1600);
    let red = img.pixels().filter(|p| p.0 == [190, 0, 0]).count();
    let grip = img.pixels().filter(|p| p.0 == [70, 70, 70]).count();
    assert!(red > 50 && grip > 200, "the CG ({red} px) and the grip ({grip} px) are drawn");
    // A user's table is the manufacturer's data, with its file's SHA-256.
    let mine = dir.join("mine.toml");
    std::fs::copy(bundled_file("aerodyne-ladies-600"), &mine).unwrap();
    let dir2 = scratch("profile-user");
    let args = ["evaluate", "--model", mine.to_str().unwrap(), "--against", "women-600", "--speeds", "24:26:2"];
    let o = run_javelin(&[&args[..], &["--format", "md", "--out-dir", dir2.to_str().unwrap()]].concat(), 180);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(dir2.join("report.md")).unwrap();
    assert!(md.contains("the manufacturer's data"), "a user's table");
    assert!(md.contains(&sha256sum(&mine)));
    assert!(md.contains("The outline of the reference"), "the reference made from its profile has its outline");
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&dir2);
}

/// Names and notes that Markdown or HTML would run: a script, an image with a handler, a link, a remote image.
const HOSTILE: [&str; 4] = [
    "<script>alert(1)</script>",
    "<img src=x onerror=alert(2)>",
    "[x](javascript:alert(3))",
    "![t](http://example.com/t.png)",
];

/// What a report must never hold, whatever the names: markup from a name.
fn holds_no_markup_from_names(text: &str, html: bool) {
    // In HTML the markup must be gone; in Markdown it may stand only escaped (a backslash before it).
    let live = |bad: &str| text.match_indices(bad).any(|(k, _)| html || k == 0 || !text[..k].ends_with('\\'));
    // A link or an image in Markdown's syntax is plain text in HTML.
    let patterns: &[&str] = if html { &["<script", "<img"] } else { &["<script", "<img", "](javascript:", "](http:"] };
    for bad in patterns {
        assert!(!live(bad), "a name became markup: {bad} in\n{text}");
    }
    if !html {
        // A name's image or link is escaped: the only images are the report's own figures.
        for line in text.lines().filter(|l| l.contains("![")) {
            assert!(line.starts_with("![") && line.ends_with(".png)"), "an image from a name: {line}");
        }
        assert!(!text.contains("http://example.com"), "a bare address GitHub would link");
    }
}

#[test]
fn names_and_notes_are_text_in_both_reports_never_markup() {
    let dir = scratch("inject");
    std::fs::create_dir_all(&dir).unwrap();
    // A javelin named and noted with markup.
    let model = std::fs::read_to_string(bundled_file("apollo-men-800")).unwrap();
    let name_line = model.lines().find(|l| l.starts_with("name")).unwrap();
    let source_line = model.lines().find(|l| l.starts_with("source")).unwrap();
    let hostile = model
        .replace(name_line, &format!("name = {:?}", HOSTILE[0].to_string() + HOSTILE[2]))
        .replace(source_line, &format!("source = {:?}", HOSTILE[1].to_string() + " " + HOSTILE[3]));
    let file = dir.join("hostile.toml");
    std::fs::write(&file, hostile).unwrap();
    for format in ["md", "html"] {
        let out = dir.join(format!("evaluate-{format}"));
        let args = ["evaluate", "--model", file.to_str().unwrap(), "--against", "old-rules-men-800"];
        let o = run_javelin(
            &[&args[..], &["--speeds", "28:30:2", "--format", format, "--out-dir", out.to_str().unwrap()]].concat(),
            180,
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(out.join(format!("report.{format}"))).unwrap();
        holds_no_markup_from_names(&text, format == "html");
        assert!(text.contains("alert(1)"), "the name is still there, as text");
    }
    // Athletes named with markup, in the throws report.
    let csv = std::fs::read_to_string(workshop()).unwrap();
    let csv = csv.replace("Anna Example", HOSTILE[1]).replace("Ben Sample", &(HOSTILE[2].to_string() + HOSTILE[3]));
    let throws = dir.join("throws.csv");
    std::fs::write(&throws, csv).unwrap();
    let out = dir.join("throws-report");
    let o = run_javelin(&["throws", throws.to_str().unwrap(), "--report", out.to_str().unwrap()], 120);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    holds_no_markup_from_names(&std::fs::read_to_string(out.join("report.md")).unwrap(), false);
    holds_no_markup_from_names(&std::fs::read_to_string(out.join("report.html")).unwrap(), true);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn markdown_escapes_what_it_would_read_as_markup_and_reads_the_same() {
    use javelin::report::md_escape;
    assert_eq!(md_escape("<script>"), "\\<script\\>");
    assert_eq!(md_escape("[x](javascript:y)"), "\\[x\\](javascript:y)");
    assert_eq!(md_escape("![t](u)"), "\\!\\[t\\](u)");
    assert_eq!(md_escape("see https://x.org or www.x.org, a@b.c"), "see https\\://x.org or www\\.x.org, a\\@b.c");
    assert_eq!(md_escape("- not a list"), "\\- not a list");
    assert_eq!(md_escape("1. not a list"), "1\\. not a list");
    assert_eq!(md_escape("alpha_K(0) *bold* _em_ a|b &amp;"), "alpha_K(0) \\*bold\\* \\_em\\_ a\\|b \\&amp;");
    assert_eq!(
        md_escape("psi(0) 35 deg: 0.990 against 1.040 m (-0.050)"),
        "psi(0) 35 deg: 0.990 against 1.040 m (-0.050)"
    );
}

#[test]
fn a_legend_wraps_a_long_name_inside_the_figure() {
    use javelin::report::figure::{Figure, LineChart, Look, Plot, Series};
    let long = "Prototype ".repeat(20).trim().to_string() + &"X".repeat(10);
    let one_word = "Y".repeat(200);
    let figure = Figure {
        plot: Plot::Lines(LineChart {
            x_label: "VN (m/s)".into(),
            y_label: "range (m)".into(),
            series: vec![
                Series { name: long, points: vec![(24.0, 70.0), (32.0, 95.0)], look: Look::First },
                Series { name: one_word, points: vec![(24.0, 68.0), (32.0, 93.0)], look: Look::Second },
            ],
            reference_y: None,
        }),
        aspect: 0.42,
    };
    let img = image::load_from_memory(&figure.png().unwrap()).unwrap().to_rgb8();
    let (w, h) = img.dimensions();
    // Nothing drawn in the right tenth above the data (the legend stays in its half), and the box has text.
    let right_ink = (w * 9 / 10..w)
        .flat_map(|x| (0..h / 3).map(move |y| (x, y)))
        .filter(|&(x, y)| img.get_pixel(x, y).0.iter().all(|c| *c < 100))
        .count();
    assert!(right_ink < 50, "the legend runs to the figure's edge ({right_ink} dark px)");
    let svg = figure.svg().unwrap();
    assert!(svg.matches("Prototype").count() >= 20, "every word of the name is drawn");
    assert!(svg.matches('Y').count() >= 200, "every letter of the one-word name is drawn");
}

/// The headless browser of this machine, if there is one.
fn browser() -> Option<&'static str> {
    ["chromium-headless-shell", "chromium", "chromium-browser"]
        .into_iter()
        .find(|b| std::process::Command::new(b).arg("--version").output().is_ok_and(|o| o.status.success()))
}

/// The number of pages of a PDF: the largest `/Count N` of its page trees.
fn pdf_pages(pdf: &[u8]) -> usize {
    let text = String::from_utf8_lossy(pdf);
    text.match_indices("/Count ")
        .filter_map(|(k, _)| {
            let digits: String = text[k + 7..].chars().take_while(char::is_ascii_digit).collect();
            digits.parse().ok()
        })
        .max()
        .unwrap_or(0)
}

/// Page `k` (from 1) of a PDF as text (`pdftotext`, Debian's poppler-utils).
fn pdf_page_text(pdf: &Path, k: usize) -> String {
    let k = k.to_string();
    let o = std::process::Command::new("pdftotext").args(["-layout", "-f", &k, "-l", &k]).arg(pdf).arg("-").output();
    String::from_utf8_lossy(&o.expect("pdftotext runs (apt-get install poppler-utils)").stdout).into_owned()
}

/// How far down page `k` of a PDF its ink goes, as a share of the page's height (`pdftoppm`).
fn pdf_page_ink_depth(pdf: &Path, k: usize, png_stem: &Path) -> f64 {
    let k = k.to_string();
    let o = std::process::Command::new("pdftoppm")
        .args(["-r", "40", "-png", "-singlefile", "-f", &k, "-l", &k])
        .arg(pdf)
        .arg(png_stem)
        .output()
        .expect("pdftoppm runs");
    assert!(o.status.success(), "pdftoppm: {}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(png_stem.with_extension("png")).unwrap().to_rgb8();
    let last =
        (0..img.height()).rev().find(|&y| (0..img.width()).any(|x| img.get_pixel(x, y).0.iter().any(|c| *c < 200)));
    last.map_or(0.0, |y| f64::from(y + 1) / f64::from(img.height()))
}

/// The program's own PDF (`evaluate --format pdf`), A4, two or three pages at the default VNs with no page
/// nearly empty and no browser header or footer; the page also in a real browser to PNG; the throws report
/// printed a page per athlete. Skipped without a browser unless `JAVELIN_REQUIRE_BROWSER_TEST` is set (CI
/// sets it).
#[test]
fn the_reports_print_on_a4_in_a_real_browser_without_a_nearly_empty_page() {
    let Some(b) = browser() else {
        assert!(std::env::var_os("JAVELIN_REQUIRE_BROWSER_TEST").is_none(), "no headless Chromium found");
        eprintln!("skipped: no headless Chromium (apt-get install chromium-headless-shell)");
        return;
    };
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    // Two tables, and a profile against a table: two or three pages. Two profiles carry two outlines and two
    // tables of the rules of shape: at most four, the last not nearly empty.
    for (model, against, stem, most) in [
        ("apollo-men-800", "old-rules-men-800", "tables", 3),
        ("women-600", "aerodyne-ladies-600", "profile", 3),
        ("apollo-men-800-profile", "old-rules-men-800-profile", "profiles", 4),
    ] {
        let dir = scratch(&format!("pdf-{stem}"));
        evaluate_default(model, against, &dir, "pdf");
        let pdf = dir.join("report.pdf");
        let bytes = std::fs::read(&pdf).unwrap();
        assert!(bytes.starts_with(b"%PDF"), "{stem}: a PDF");
        let pages = pdf_pages(&bytes);
        assert!((2..=most).contains(&pages), "{stem}: report.pdf has {pages} pages");
        let info = std::process::Command::new("pdfinfo").arg(&pdf).output().expect("pdfinfo runs");
        assert!(String::from_utf8_lossy(&info.stdout).contains("(A4)"), "{stem}: A4");
        for k in 1..=pages {
            let text = pdf_page_text(&pdf, k);
            assert!(
                !text.contains("file://") && !text.contains("report.html"),
                "{stem} page {k}: the browser's footer"
            );
            let depth = pdf_page_ink_depth(&pdf, k, &tmp.join(format!("report-{stem}-page-{k}")));
            assert!(depth > 1.0 / 3.0, "{stem} page {k} is nearly empty (ink to {:.0}% of it)", depth * 100.0);
        }
        assert!(pdf_page_text(&pdf, 1).contains("against"), "{stem}: the title on page 1");
        let _ = std::fs::remove_dir_all(&dir);
    }
    // The page in the browser as a screen shows it (kept under the tests' folder to be looked at).
    let dir = scratch("browser");
    evaluate_into(&dir, "html");
    let page = format!("file://{}", dir.join("report.html").display());
    let png = tmp.join("report-in-browser.png");
    let base = ["--no-sandbox", "--disable-gpu", "--hide-scrollbars"];
    let shot = format!("--screenshot={}", png.display());
    let o = std::process::Command::new(b)
        .args(base)
        .args([shot.as_str(), "--window-size=1000,3200"])
        .arg(&page)
        .output()
        .unwrap();
    assert!(o.status.success(), "{b}: {}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&png).unwrap().to_rgb8();
    let ink = img.pixels().filter(|p| p.0.iter().all(|c| *c < 100)).count();
    assert!(ink > 20_000, "the browser drew the page ({ink} dark pixels)");
    let blue = img.pixels().filter(|p| p.0 == [0, 70, 160]).count();
    assert!(blue > 500, "the range figure's blue line ({blue} pixels)");
    // The throws report: each athlete's page prints on one page, the model check after the last.
    let throws_dir = scratch("browser-throws");
    let o = run_javelin(&["throws", &workshop(), "--report", throws_dir.to_str().unwrap()], 120);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let throws_pdf = throws_dir.join("report.pdf");
    let page = format!("file://{}", throws_dir.join("report.html").display());
    let print = format!("--print-to-pdf={}", throws_pdf.display());
    let o =
        std::process::Command::new(b).args(base).args([print.as_str(), "--no-pdf-header-footer"]).arg(&page).output();
    assert!(o.is_ok_and(|o| o.status.success()), "{b} prints the throws report");
    let pages = pdf_pages(&std::fs::read(&throws_pdf).unwrap());
    assert!((3..=4).contains(&pages), "the throws report of three athletes has {pages} pages");
    for (k, athlete) in ["Anna Example", "Ben Sample", "Carl Madeup"].iter().enumerate() {
        let text = pdf_page_text(&throws_pdf, k + 1);
        assert!(text.contains(athlete), "page {} is {athlete}'s", k + 1);
        assert!(text.contains("Each throw's measured"), "{athlete}'s page holds all of it, to its last caption");
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&throws_dir);
}

#[test]
fn a_pdf_without_a_browser_names_the_package_and_writes_nothing() {
    let dir = scratch("no-browser");
    let empty = scratch("empty-path");
    std::fs::create_dir_all(&empty).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_javelin"))
        .args([
            "evaluate",
            "--model",
            "apollo-men-800",
            "--against",
            "old-rules-men-800",
            "--format",
            "pdf",
            "--out-dir",
        ])
        .arg(&dir)
        .env("PATH", &empty)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("chromium-headless-shell") && e.contains("nothing written"), "{e}");
    assert!(!dir.exists(), "nothing written, not even the folder");
    let _ = std::fs::remove_dir_all(&empty);
}
