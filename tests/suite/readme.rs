//! The README's guide works as written: every `$ javelin ...` example in it is run, and every line it shows
//! of the output is a line of what the program prints (issue 27, item 6).
use crate::common::run_javelin;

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

#[test]
fn every_javelin_example_in_the_readme_runs_and_prints_what_it_shows() {
    let readme = include_str!("../../README.md");
    let mut examples = 0;
    let mut in_block = false;
    let mut current: Option<(String, Vec<String>)> = None;
    let mut all: Vec<(String, Vec<String>)> = Vec::new();
    for line in readme.lines() {
        if line.starts_with("```") {
            if in_block && let Some(c) = current.take() {
                all.push(c);
            }
            in_block = !in_block;
            continue;
        }
        if !in_block {
            continue;
        }
        if let Some(cmd) = line.strip_prefix("$ javelin ") {
            if let Some(c) = current.take() {
                all.push(c);
            }
            current = Some((cmd.to_string(), Vec::new()));
        } else if let Some((_, shown)) = current.as_mut()
            && !line.trim().is_empty()
        {
            shown.push(line.trim_end().to_string());
        }
    }
    for (cmd, shown) in all {
        examples += 1;
        let args = words(&cmd);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = run_javelin(&args, 120);
        let printed = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
        let lines: Vec<&str> = printed.lines().map(str::trim_end).collect();
        for s in &shown {
            assert!(
                lines.contains(&s.as_str()),
                "README `javelin {cmd}` shows\n{s}\nbut the program printed\n{printed}"
            );
        }
    }
    assert!(examples >= 5, "only {examples} examples found");
}
