//! The README and the guide in `docs/` work as written: every `$ javelin ...` example in a fenced block of
//! README.md or of a `docs/*.md` page is run with the one binary the suite built, and every line it shows
//! below the command is a line of what the program prints (stdout and stderr; a page may show only some of
//! the lines, and `...` for lines left out). An example that shows no error must succeed (issue 27, item 6;
//! issue 39).
use crate::common::run_javelin;
use std::path::{Path, PathBuf};

/// The words of a command line, with "double quotes" keeping spaces.
fn words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ' ' if !quoted => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
            }
            _ => cur.push(c),
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// One `$ javelin ...` example: the page and line it is on, the arguments, and the lines it shows.
struct Example {
    page: String,
    line: usize,
    command: String,
    shown: Vec<String>,
}

/// Every example of one page, in order.
fn examples_of(page: &str, text: &str) -> Vec<Example> {
    let mut all = Vec::new();
    let mut in_block = false;
    let mut current: Option<Example> = None;
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            all.extend(current.take());
            in_block = !in_block;
            continue;
        }
        if !in_block {
            continue;
        }
        if let Some(cmd) = line.trim_start().strip_prefix("$ javelin ") {
            all.extend(current.take());
            current = Some(Example { page: page.to_string(), line: i + 1, command: cmd.to_string(), shown: vec![] });
        } else if let Some(ex) = current.as_mut()
            && !line.trim().is_empty()
            && line.trim() != "..."
        {
            ex.shown.push(line.trim_end().to_string());
        }
    }
    all.extend(current);
    all
}

/// README.md and every page of `docs/`, by path from the repository's root, sorted.
fn pages() -> Vec<(String, PathBuf)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = vec![("README.md".to_string(), root.join("README.md"))];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .expect("docs/ is readable")
        .map(|e| e.expect("a docs/ entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    for p in docs {
        let name = format!("docs/{}", p.file_name().unwrap().to_string_lossy());
        out.push((name, p));
    }
    out
}

/// Whether a line the page shows is one of the program's words about bad input (then the example may fail).
fn is_error_line(s: &str) -> bool {
    let s = s.trim_start();
    s.starts_with("error:") || s.starts_with("javelin:") || s.starts_with("Error:")
}

fn check(ex: &Example) -> Result<(), String> {
    let args = words(&ex.command);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = run_javelin(&args, 120);
    let printed = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    let lines: Vec<&str> = printed.lines().map(str::trim_end).collect();
    let at = format!("{}:{}: `javelin {}`", ex.page, ex.line, ex.command);
    if printed.contains("panicked") {
        return Err(format!("{at} panicked:\n{printed}"));
    }
    if !o.status.success() && !ex.shown.iter().any(|s| is_error_line(s)) {
        return Err(format!("{at} shows no error but exited with {}:\n{printed}", o.status));
    }
    match ex.shown.iter().find(|s| !lines.contains(&s.as_str())) {
        Some(s) => Err(format!("{at} shows\n{s}\nbut the program printed\n{printed}")),
        None => Ok(()),
    }
}

#[test]
fn every_javelin_example_in_the_readme_and_the_docs_runs_and_prints_what_it_shows() {
    let mut examples = Vec::new();
    for (name, path) in pages() {
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        examples.extend(examples_of(&name, &text));
    }
    let failures: Vec<String> = examples.iter().filter_map(|ex| check(ex).err()).collect();
    assert!(
        failures.is_empty(),
        "{} of {} examples fail:\n\n{}",
        failures.len(),
        examples.len(),
        failures.join("\n\n")
    );
    let on = |page: &str| examples.iter().filter(|e| e.page == page).count();
    assert!(on("README.md") >= 2, "only {} examples in the README", on("README.md"));
    assert!(examples.len() >= 20, "only {} examples in the README and docs/", examples.len());
}

#[test]
fn the_example_reader_finds_commands_and_their_lines_and_skips_prose() {
    let page = "$ javelin fly\n```text\n$ javelin fly --speed 25\ndistance 1 m\n...\n\n$ javelin help\n```\n\
                ```sh\n  $ javelin models list\n```\n";
    let found = examples_of("p.md", page);
    let got: Vec<(usize, &str, Vec<String>)> =
        found.iter().map(|e| (e.line, e.command.as_str(), e.shown.clone())).collect();
    assert_eq!(
        got,
        vec![(3, "fly --speed 25", vec!["distance 1 m".to_string()]), (7, "help", vec![]), (10, "models list", vec![]),]
    );
    assert_eq!(words("throws a.csv --athlete \"Ben Sample\""), ["throws", "a.csv", "--athlete", "Ben Sample"]);
}

/// The text of a page without its fenced blocks and inline code (where `](...)` is an example, not a link).
fn prose(text: &str) -> String {
    let mut out = String::new();
    let mut in_block = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_block = !in_block;
            continue;
        }
        if !in_block {
            // Every other piece between backticks is code.
            out.extend(line.split('`').step_by(2));
            out.push('\n');
        }
    }
    out
}

/// Every relative link of the front page, CONTRIBUTING.md, ARCHITECTURE.md and the guide leads to a file of the
/// repository, none into screenshots/ (the goldens), and every picture they show is in docs/images/; the project
/// stands on its own: the licences Cargo.toml names are there, the citation gives the package's version, and the
/// README is a front page (at most 250 lines, none over 120 characters).
#[test]
fn the_documents_links_licences_and_citation_hold() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut pages = pages();
    pages.extend(["CONTRIBUTING.md", "ARCHITECTURE.md"].map(|n| (n.to_string(), root.join(n))));
    let mut broken = Vec::new();
    let (screenshots, images) = (root.join("screenshots"), root.join("docs").join("images"));
    let (mut to_goldens, mut pictures_elsewhere, mut pictures) = (Vec::new(), Vec::new(), 0);
    for (name, path) in &pages {
        let text = prose(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{name}: {e}")));
        // Each link's start, and whether it is a picture: `![...](...)` or `<img src="...">`.
        let links = text
            .match_indices("](")
            .map(|(i, _)| (i + 2, text[..i].rfind('[').is_some_and(|o| text[..o].ends_with('!'))));
        let imgs = text.match_indices("<img src=\"").map(|(i, _)| (i + 10, true));
        for (at, picture) in links.chain(imgs) {
            let link: String = text[at..].chars().take_while(|&c| c != ')' && c != '"' && !c.is_whitespace()).collect();
            let file = link.split('#').next().unwrap_or_default();
            if file.is_empty() || file.contains(':') {
                if picture {
                    pictures_elsewhere.push(format!("{name}: ({link})"));
                }
                continue;
            }
            let Ok(target) = path.parent().unwrap().join(file).canonicalize() else {
                broken.push(format!("{name}: ({link})"));
                continue;
            };
            if target.starts_with(screenshots.canonicalize().unwrap()) {
                to_goldens.push(format!("{name}: ({link})"));
            }
            if picture {
                pictures += 1;
                if !target.starts_with(images.canonicalize().unwrap()) {
                    pictures_elsewhere.push(format!("{name}: ({link})"));
                }
            }
        }
    }
    assert!(broken.is_empty(), "links to nothing:\n{}", broken.join("\n"));
    // The goldens are the tests'; a document shows their copies in docs/images (see tests/suite/golden.rs).
    assert!(to_goldens.is_empty(), "links into screenshots/ (link docs/images/ instead):\n{}", to_goldens.join("\n"));
    assert!(pictures_elsewhere.is_empty(), "pictures not in docs/images/:\n{}", pictures_elsewhere.join("\n"));
    assert!(pictures >= 15, "only {pictures} pictures found in the documents");

    assert_eq!(env!("CARGO_PKG_LICENSE"), "MIT OR Apache-2.0");
    let read = |n: &str| std::fs::read_to_string(root.join(n)).unwrap_or_else(|e| panic!("{n}: {e}"));
    assert!(read("LICENSE-MIT").starts_with("MIT License"));
    assert!(read("LICENSE-APACHE").contains("Apache License\n                        Version 2.0, January 2004"));
    let cff = read("CITATION.cff");
    assert!(cff.contains(&format!("\nversion: {}\n", env!("CARGO_PKG_VERSION"))), "CITATION.cff's version");
    for key in ["cff-version: 1.2.0", "\ntitle: ", "\nauthors:", "\nreferences:"] {
        assert!(cff.contains(key), "CITATION.cff lacks {key:?}");
    }
    for name in ["Best", "Bartlett", "Sawyer"] {
        assert!(cff.contains(&format!("family-names: {name}\n")), "CITATION.cff's reference lacks {name}");
    }
    let readme = read("README.md");
    assert!(readme.lines().count() <= 250, "the README has {} lines", readme.lines().count());
    let long: Vec<&str> = readme.lines().filter(|l| l.chars().count() > 120).collect();
    assert!(long.is_empty(), "README lines over 120 characters:\n{}", long.join("\n"));
}
