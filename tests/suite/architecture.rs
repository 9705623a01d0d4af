//! The architecture invariants of ARCHITECTURE.md that a reading of the source can check: layers without
//! cycles, no IO in the core, errors as types, no flag names in the core's messages, functions that do one job.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every Rust source file under `src/`, with its path relative to `src/`.
fn source_files() -> Vec<(PathBuf, String)> {
    rust_files("src")
}

/// Every Rust file under the folder `dir` of the repository, with its path relative to that folder.
fn rust_files(dir: &str) -> Vec<(PathBuf, String)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut out = Vec::new();
    let mut stack = vec![src.clone()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().and_then(|x| x.to_str()) == Some("rs") {
                let text = std::fs::read_to_string(&p).unwrap();
                out.push((p.strip_prefix(&src).unwrap().to_path_buf(), text));
            }
        }
    }
    out
}

/// The library's top-level modules and the source of each (a module's submodules count as the module).
fn modules() -> BTreeMap<String, String> {
    let mut out: BTreeMap<String, String> = BTreeMap::new();
    for (rel, text) in source_files() {
        let top = rel.components().next().unwrap().as_os_str().to_string_lossy().trim_end_matches(".rs").to_string();
        out.entry(top).or_default().push_str(&text);
    }
    // The edge, not the core: the binary's entry (`main`), the crate root (`lib`), and the command line and the
    // window, crate-private modules of the library that only the binary runs (with the window's panel).
    for bin in ["main", "lib", "cli", "window", "panel"] {
        out.remove(bin);
    }
    out
}

/// The code of a source file without comments (line comments, doc comments) and without string literals.
fn code(text: &str) -> String {
    text.lines()
        .map(|l| {
            let t = l.trim_start();
            if t.starts_with("//") { "" } else { l }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The string literals of the non-comment code (escapes kept as written).
fn literals(text: &str) -> Vec<String> {
    let code = code(text);
    let mut out = Vec::new();
    let mut chars = code.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\'' {
            // A char literal or a lifetime: skip `'x'` and `'\x'`.
            let mut ahead = chars.clone();
            match (ahead.next(), ahead.next(), ahead.next()) {
                (Some('\\'), Some(_), Some('\'')) => {
                    chars.nth(2);
                }
                (Some(_), Some('\''), _) => {
                    chars.nth(1);
                }
                _ => {}
            }
            continue;
        }
        if c != '"' {
            continue;
        }
        let mut s = String::new();
        while let Some(c) = chars.next() {
            match c {
                '\\' => {
                    s.push(c);
                    if let Some(n) = chars.next() {
                        s.push(n);
                    }
                }
                '"' => break,
                _ => s.push(c),
            }
        }
        out.push(s);
    }
    out
}

/// Which crate modules a module's code names (`crate::x`).
fn uses(text: &str, names: &BTreeSet<String>) -> BTreeSet<String> {
    let code = code(text);
    let mut out = BTreeSet::new();
    for (i, _) in code.match_indices("crate::") {
        let rest = &code[i + 7..];
        let name: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
        if names.contains(&name) {
            out.insert(name);
        }
    }
    out
}

#[test]
fn the_library_modules_form_layers_without_cycles() {
    let mods = modules();
    let names: BTreeSet<String> = mods.keys().cloned().collect();
    let deps: BTreeMap<&String, BTreeSet<String>> =
        mods.iter().map(|(m, t)| (m, uses(t, &names).into_iter().filter(|d| d != m).collect())).collect();
    // A cycle is a module that reaches itself: report the path.
    for start in deps.keys() {
        let mut seen = BTreeSet::new();
        let mut stack: Vec<(String, Vec<String>)> = vec![((*start).clone(), vec![(*start).clone()])];
        while let Some((m, path)) = stack.pop() {
            for d in deps.get(&m).into_iter().flatten() {
                if d == *start {
                    panic!("module cycle: {} -> {d}", path.join(" -> "));
                }
                if seen.insert(d.clone()) {
                    let mut p = path.clone();
                    p.push(d.clone());
                    stack.push((d.clone(), p));
                }
            }
        }
    }
    // And the layers ARCHITECTURE.md draws: nothing at the bottom uses anything of the crate.
    for bottom in ["text", "lanes", "dsc", "progress", "fb", "files"] {
        assert!(deps[&bottom.to_string()].is_empty(), "{bottom} uses {:?}", deps[&bottom.to_string()]);
    }
    for core in ["aero", "kernel", "flight", "table"] {
        for above in ["catalog", "batch", "optimise", "screens", "headless", "driver"] {
            assert!(!deps[&core.to_string()].contains(above), "{core} uses {above}, a layer above it");
        }
    }
}

/// The core: every module but the edges that read and write files (ARCHITECTURE.md, invariants).
const CORE: [&str; 17] = [
    "aero", "kernel", "flight", "table", "dsc", "optimise", "batch", "throws", "spread", "evaluate", "inputs", "fb",
    "screens", "script", "driver", "report", "design",
];

#[test]
fn the_core_does_no_io() {
    let mods = modules();
    for m in CORE {
        let code = code(&mods[m]);
        for io in ["std::fs", "println!", "eprintln!", "print!(", "File::", "read_dir", "catalog::find"] {
            assert!(!code.contains(io), "the core module {m} does IO: it has {io}");
        }
    }
}

/// Every module of the library reaches the file system through `files` alone, where the rules for user
/// files are (regular files, bounded sizes, no writing through links); the binary's command line and
/// window are the edge outside the library.
#[test]
fn the_library_reaches_the_file_system_only_through_files() {
    for (m, text) in modules() {
        if m == "files" {
            continue;
        }
        let code = code(&text);
        // Path's own questions of the file system count too (ARCHITECTURE.md: "file access only through files").
        for io in [
            "std::fs",
            "File::open",
            "read_dir",
            "create_dir",
            ".exists()",
            ".is_file()",
            ".is_dir()",
            ".canonicalize(",
            ".metadata(",
            ".symlink_metadata(",
            ".read_link(",
        ] {
            assert!(!code.contains(io), "the module {m} reaches the file system itself: it has {io}");
        }
    }
}

/// Errors are types with their data in every module of the library, the core and the host alike; only the
/// binary's command line and window word them as strings for the terminal.
#[test]
fn library_errors_are_types_not_strings() {
    for (m, text) in modules() {
        // Whitespace aside, so that a signature rustfmt breaks over lines is read as one.
        let code: String = code(&text).chars().filter(|c| !c.is_whitespace()).collect();
        for (i, _) in code.match_indices("Result<") {
            let mut depth = 0;
            let end = code[i..]
                .char_indices()
                .find(|&(_, c)| {
                    depth += match c {
                        '<' => 1,
                        '>' => -1,
                        _ => 0,
                    };
                    depth == 0
                })
                .map_or(code.len(), |(k, _)| i + k);
            let ty = &code[i..=end.min(code.len() - 1)];
            assert!(!ty.ends_with(",String>"), "the module {m} has a String error: {ty}");
        }
        for s in ["Err(format!", "Err(String", "Err((String"] {
            assert!(!code.contains(s), "the module {m} has a String error: {s}");
        }
    }
}

/// Only the command line names its flags: no message of the library (the host's `shot` and `script` too)
/// does.
#[test]
fn no_library_message_names_a_command_line_flag() {
    for (m, text) in modules() {
        for s in literals(&text) {
            let flag = s.match_indices("--").any(|(i, _)| {
                s[i + 2..].chars().next().is_some_and(|c| c.is_ascii_lowercase()) && (i == 0 || !s[..i].ends_with('-'))
            });
            assert!(!flag, "the module {m} words a message with a flag: {s:?}");
        }
    }
}

#[test]
fn no_function_is_longer_than_90_lines() {
    let mut long = Vec::new();
    for (p, text) in source_files() {
        let lines: Vec<&str> = text.lines().collect();
        for (i, l) in lines.iter().enumerate() {
            let t = l.trim_start();
            let is_fn = ["fn ", "pub fn ", "pub(crate) fn ", "unsafe fn ", "async fn ", "const fn "]
                .iter()
                .any(|p| t.starts_with(p));
            if !is_fn || t.ends_with(';') {
                continue;
            }
            let indent = l.len() - t.len();
            let end = lines[i..]
                .iter()
                .position(|m| m.len() - m.trim_start().len() == indent && m.trim_start().starts_with('}'))
                .unwrap_or(0);
            if end + 1 > 90 {
                long.push(format!("src/{}:{}: {} lines", p.display(), i + 1, end + 1));
            }
        }
    }
    assert!(long.is_empty(), "functions over 90 lines:\n{}", long.join("\n"));
}

/// rustfmt leaves a statement it cannot fit in `max_width` as it was written, silently: no line of the
/// code (comments and string literals included; a long literal is split with `\` at the line's end) is
/// longer than rustfmt.toml's 120 characters, so that rustfmt formats every function.
#[test]
fn rustfmt_can_format_every_line() {
    let mut long = Vec::new();
    for dir in ["src", "tests", "benches", "examples"] {
        for (p, text) in rust_files(dir) {
            for (i, l) in text.lines().enumerate() {
                if l.chars().count() > 120 {
                    long.push(format!("{dir}/{}:{}: {} characters", p.display(), i + 1, l.chars().count()));
                }
            }
        }
    }
    assert!(long.is_empty(), "lines longer than rustfmt's max_width:\n{}", long.join("\n"));
}

#[test]
fn architecture_md_is_a_map_of_at_most_250_lines() {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("ARCHITECTURE.md")).unwrap();
    assert!(text.lines().count() <= 250, "ARCHITECTURE.md has {} lines", text.lines().count());
    for m in modules().keys() {
        assert!(text.contains(&format!("src/{m}")), "ARCHITECTURE.md's code map lacks src/{m}");
    }
}

/// The library's interface (ARCHITECTURE.md, the public surface): the modules a user reaches from the crate root.
const PUBLIC: [&str; 19] = [
    "aero",
    "batch",
    "catalog",
    "design",
    "evaluate",
    "files",
    "flight",
    "inputs",
    "optimise",
    "plugin",
    "profile",
    "progress",
    "report",
    "rules",
    "screenshot",
    "spread",
    "table",
    "throws",
    "track",
];

/// The internals: private to the crate, reached by the tests only through `javelin::testing`.
const INTERNAL: [&str; 14] = [
    "cli", "driver", "dsc", "fb", "headless", "kernel", "lanes", "panel", "prefs", "screens", "script", "sha256",
    "text", "window",
];

/// The crate root declares the public modules `pub mod` and the internals plain `mod`, never public again (nor
/// re-exported whole, `pub use`): a module made public by a keyword would widen the library's interface unseen.
#[test]
fn the_internal_modules_stay_private_and_the_public_ones_are_the_interface() {
    let lib = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs")).unwrap();
    let lib = code(&lib);
    let declared = |prefix: &str| -> BTreeSet<String> {
        lib.lines().filter_map(|l| l.trim().strip_prefix(prefix)?.strip_suffix(';').map(str::to_string)).collect()
    };
    let public = declared("pub mod ");
    assert_eq!(public, PUBLIC.iter().map(|m| m.to_string()).collect(), "the crate root's public modules");
    let private = declared("mod ");
    for m in INTERNAL {
        assert!(private.contains(m), "the internal module {m} is not declared `mod {m};` in src/lib.rs");
        for widened in [format!("pub use {m};"), format!("pub use crate::{m};")] {
            assert!(!lib.contains(&widened), "src/lib.rs has `{widened}`: {m} is internal");
        }
        assert!(
            !lib.contains(&format!("pub use self::{m}")) && !lib.contains(&format!("pub use {m}::")),
            "src/lib.rs re-exports from the internal module {m} at the crate root"
        );
    }
    // Every module of src/ is one or the other.
    for m in modules().keys().chain(["cli", "window", "panel"].map(String::from).iter()) {
        assert!(
            PUBLIC.contains(&m.as_str()) || INTERNAL.contains(&m.as_str()),
            "src/{m} is neither public nor internal"
        );
    }
}
