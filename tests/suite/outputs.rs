//! Outputs a researcher can cite (docs/reports.md): `meta` in every JSON output, checked against the
//! model file's own SHA-256 (computed by `sha256sum`, not by the program), the spread's p10 and raw draws,
//! and the dictionary of `fly --format csv`'s columns.
use crate::common::{bundled_file, run_javelin, sha256sum};
use serde_json::Value;
use std::path::PathBuf;

fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("outputs", name)
}

/// The JSON a command prints, which must succeed.
fn json(args: &[&str]) -> Value {
    let o = run_javelin(args, 120);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e})"))
}

/// The common part of every `meta`: the program, its version, the model's identity and the air.
fn check_meta(v: &Value, model: &str, args: &[&str]) {
    let m = &v["meta"];
    assert_eq!(m["program"], "javelin", "{args:?}: {m}");
    assert_eq!(m["version"], env!("CARGO_PKG_VERSION"), "{args:?}");
    assert_eq!(m["model"]["origin"], "bundled", "{args:?}");
    assert_eq!(m["model"]["path"], format!("models/{model}.toml"), "{args:?}");
    assert_eq!(m["model"]["sha256"], sha256sum(&bundled_file(model)), "{args:?}: the bundled text's SHA-256");
    assert!(m["model"]["name"].as_str().is_some_and(|n| !n.is_empty()), "{args:?}");
    assert!(is_rfc3339_utc(m["created"].as_str().unwrap_or("")), "{args:?}: created {}", m["created"]);
    match &m["commit"] {
        Value::Null => {}
        Value::String(c) => {
            let hash = c.strip_suffix("-dirty").unwrap_or(c);
            assert!(hash.len() == 40 && hash.chars().all(|c| c.is_ascii_hexdigit()), "{args:?}: commit {c}");
        }
        other => panic!("{args:?}: commit {other}"),
    }
    if args.first() == Some(&"models") {
        // A model has no air.
        assert!(m.get("air").is_none(), "{args:?}: models show carries air: {m}");
    } else {
        assert!(m["air"]["rho_kgm3"].as_f64().is_some(), "{args:?}: {m}");
        assert_eq!(m["air"]["g_mps2"], 9.81, "{args:?}: {m}");
        assert!(m["air"].get("wind_mps").is_some() && m["air"].get("wind_exponent").is_some(), "{args:?}");
    }
    assert!(m["settings"].is_object(), "{args:?}");
}

/// `YYYY-MM-DDTHH:MM:SSZ`.
fn is_rfc3339_utc(t: &str) -> bool {
    let b = t.as_bytes();
    b.len() == 20
        && b.iter().enumerate().all(|(k, c)| match k {
            4 | 7 => *c == b'-',
            10 => *c == b'T',
            13 | 16 => *c == b':',
            19 => *c == b'Z',
            _ => c.is_ascii_digit(),
        })
}

#[test]
fn every_json_output_has_its_meta_with_the_model_files_sha256() {
    let d = scratch("meta");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["fly", "--format", "json", "--rho", "1.1", "--wind", "2", "--wind-exponent", "0.14"], "apollo-men-800"),
        (vec!["optimise", "--format", "json", "--model", "aerodyne-ladies-600"], "aerodyne-ladies-600"),
        (vec!["spread", "--format", "json", "--sd", "angle=2", "--n", "500"], "apollo-men-800"),
        (vec!["optimise", "--robust", "--format", "json", "--n", "200"], "apollo-men-800"),
        (vec!["throws", "examples/throws/workshop.csv", "--format", "json"], "apollo-men-800"),
        (
            vec![
                "evaluate",
                "--model",
                "old-rules-men-800",
                "--against",
                "apollo-men-800",
                "--speeds",
                "28:30:2",
                "--format",
                "json",
            ],
            "old-rules-men-800",
        ),
        (vec!["models", "show", "apollo-men-800", "--format", "json"], "apollo-men-800"),
    ];
    for (args, model) in &cases {
        let v = json(args);
        check_meta(&v, model, args);
    }
    // The air and the settings as given.
    let fly = json(&cases[0].0);
    assert_eq!(fly["meta"]["air"]["rho_kgm3"], 1.1);
    assert_eq!(fly["meta"]["air"]["wind_mps"], 2.0);
    assert_eq!(fly["meta"]["air"]["wind_exponent"], 0.14);
    assert_eq!(fly["meta"]["settings"]["dt_s"], 0.05);
    assert_eq!(fly["meta"]["release"]["angle_deg"], 35.0);
    let spread = json(&cases[2].0);
    assert_eq!(spread["meta"]["settings"]["n"], 500);
    assert_eq!(spread["meta"]["settings"]["seed"], 1);
    assert_eq!(spread["meta"]["settings"]["sd"]["angle_deg"], 2.0);
    assert_eq!(spread["sd"]["angle_deg"], 2.0, "the spread's own sd, by key and unit");
    assert_eq!(spread["meta"]["release"]["speed_mps"], 30.0);
    let evaluate = json(&cases[5].0);
    assert_eq!(evaluate["meta"]["against"]["sha256"], sha256sum(&bundled_file("apollo-men-800")));
    // The map writes its JSON to a file.
    let out = d.join("map.json");
    let o = run_javelin(
        &["map", "--x", "angle:30:40:3", "--y", "attack:-2:2:3", "--rho", "1.0", "--out", out.to_str().unwrap()],
        60,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let map: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    check_meta(&map, "apollo-men-800", &["map"]);
    assert_eq!(map["meta"]["air"]["rho_kgm3"], 1.0);
    // A model file's SHA-256 is that of its bytes.
    let copy = d.join("mine.toml");
    std::fs::write(&copy, std::fs::read_to_string(bundled_file("apollo-men-800")).unwrap() + "# mine\n").unwrap();
    let v = json(&["fly", "--format", "json", "--model", copy.to_str().unwrap()]);
    assert_eq!(v["meta"]["model"]["origin"], "file");
    assert_eq!(v["meta"]["model"]["path"], copy.to_str().unwrap());
    assert_eq!(v["meta"]["model"]["sha256"], sha256sum(&copy));
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn the_spread_gives_its_p10_and_writes_every_draw() {
    let d = scratch("draws");
    let csv = d.join("draws.csv");
    let o = run_javelin(
        &[
            "spread",
            "--sd",
            "angle=3",
            "--sd",
            "speed=12",
            "--n",
            "300",
            "--format",
            "json",
            "--draws",
            csv.to_str().unwrap(),
        ],
        60,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let p10 = v["p10_m"].as_f64().expect("p10_m");
    assert!(p10 >= 0.0 && p10 <= v["score_m"].as_f64().unwrap() + 100.0);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("index,speed_mps,angle_deg,attack_deg,pitch_rate_dps,height_m,wind_mps,range_m,first_contact,status")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 300);
    let refused = rows.iter().filter(|r| r[9] == "refused").count();
    // A speed sd of 12 m/s around 30 m/s draws speeds past the 50 m/s limit and below 0: refused, with no range.
    assert!(refused > 0, "some draws are refused");
    // The JSON's p_refused counts every draw with no landing: refused, and failed (landed behind the release).
    let none = rows.iter().filter(|r| r[9] == "refused" || r[9] == "failed").count();
    assert!((none as f64 / 300.0 - v["p_refused"].as_f64().unwrap()).abs() < 1e-9, "the CSV's draws are the JSON's");
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[0], i.to_string());
        match r[9] {
            "tip" | "tail" => assert!(r[7].parse::<f64>().unwrap() > 0.0 && r[8] == r[9]),
            "refused" | "failed" => assert!(r[7].is_empty()),
            other => panic!("status {other}"),
        }
    }
    // Never over an existing file; only .csv.
    let o = run_javelin(&["spread", "--sd", "angle=3", "--n", "10", "--draws", csv.to_str().unwrap()], 60);
    assert!(o.status.code() == Some(1) && String::from_utf8_lossy(&o.stderr).contains("exists already"));
    crate::common::fails(&["spread", "--sd", "angle=3", "--draws", "d.txt"], "FILE.csv");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn help_columns_explains_every_column_of_the_flight_csv() {
    let o = run_javelin(&["fly", "--format", "csv"], 30);
    let csv = String::from_utf8_lossy(&o.stdout);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(header.len(), 19);
    let o = run_javelin(&["help", "columns"], 30);
    assert!(o.status.success());
    let help = String::from_utf8_lossy(&o.stdout);
    for col in &header {
        let line = help.lines().find(|l| l.split_whitespace().next() == Some(col));
        let line = line.unwrap_or_else(|| panic!("help columns lacks {col}:\n{help}"));
        assert!(line.contains("earth") || line.contains("air") || line.contains("body") || *col == "t_s", "{line}");
    }
    assert!(help.lines().any(|l| l.starts_with("u_mps") && l.contains("earth") && l.contains("ground")));
    assert!(help.lines().any(|l| l.starts_with("M_Nm") && l.contains("damping")));
    assert!(help.lines().any(|l| l.starts_with("psi_a_deg") && l.contains("relative to the air")));
}

#[test]
fn every_sample_column_has_its_help_in_the_same_order() {
    let names: Vec<&str> = javelin::flight::SAMPLE_COLUMNS.iter().map(|c| c.0).collect();
    let helped: Vec<&str> = javelin::flight::COLUMN_HELP.iter().map(|c| c.0).collect();
    assert_eq!(names, helped);
}

/// Runs the binary with `env` set, for its JSON.
fn json_with_env(args: &[&str], env: &[(&str, &str)]) -> Value {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_javelin")).args(args).envs(env.iter().copied()).output();
    let o = o.expect("runs");
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e})"))
}

#[test]
fn meta_created_honours_source_date_epoch() {
    let v = json_with_env(&["fly", "--format", "json"], &[("SOURCE_DATE_EPOCH", "1797465600")]);
    assert_eq!(v["meta"]["created"], "2026-12-17T00:00:00Z");
    // 2000-02-29 12:34:56, a leap day of a century year.
    let v = json_with_env(&["models", "show", "women-600", "--format", "json"], &[("SOURCE_DATE_EPOCH", "951827696")]);
    assert_eq!(v["meta"]["created"], "2000-02-29T12:34:56Z");
}

/// Every key of every JSON output is snake_case, and named in its section of docs/json.md (meta's in `meta`).
#[test]
fn every_json_key_is_snake_case_and_named_in_docs_json_md() {
    let d = scratch("snake");
    let map = d.join("map.json");
    let o =
        run_javelin(&["map", "--x", "angle:30:40:3", "--y", "pitch-rate:-5:5:2", "--out", map.to_str().unwrap()], 60);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let outputs = [
        ("fly --format json", json(&["fly", "--format", "json"])),
        ("optimise --format json", json(&["optimise", "--format", "json", "--hold", "pitch-rate"])),
        (
            "spread --format json",
            json(&["spread", "--format", "json", "--sd", "pitch-rate=5", "--sd", "speed=0.3", "--n", "200"]),
        ),
        (
            "optimise --robust --format json",
            json(&["optimise", "--robust", "--format", "json", "--n", "100", "--sd", "pitch-rate=5"]),
        ),
        ("throws FILE --format json", json(&["throws", "examples/throws/workshop.csv", "--format", "json"])),
        (
            "evaluate --format json",
            json(&[
                "evaluate",
                "--model",
                "women-600",
                "--against",
                "aerodyne-ladies-600",
                "--speeds",
                "25:27:2",
                "--format",
                "json",
            ]),
        ),
        ("models show NAME --format json", json(&["models", "show", "women-600", "--format", "json"])),
        ("design FILE --format json", json(&["design", "models/women-600.toml", "--format", "json"])),
        ("map --out FILE.json", serde_json::from_str(&std::fs::read_to_string(&map).unwrap()).unwrap()),
    ];
    let mut undocumented = Vec::new();
    for (section, v) in &outputs {
        for path in crate::common::json_key_paths(v) {
            let last = path.last().map_or("", String::as_str);
            let snake = !last.is_empty()
                && last.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
                && !last.starts_with('_');
            assert!(snake, "the key {} is not snake_case", path.join("."));
        }
        let missing = crate::common::keys_not_in_docs_json_md(v, section);
        undocumented.extend(missing.into_iter().map(|k| format!("{section}: {k}")));
    }
    assert!(undocumented.is_empty(), "keys docs/json.md does not name:\n{}", undocumented.join("\n"));
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn the_map_json_gives_each_axis_its_unit_and_values_and_the_ranges_as_rows_of_y() {
    let d = scratch("map-axes");
    let (json_path, csv_path) = (d.join("map.json"), d.join("map.csv"));
    for out in [&json_path, &csv_path] {
        let args = ["map", "--x", "angle:30:40:3", "--y", "attack:-4:4:5", "--out", out.to_str().unwrap()];
        let o = run_javelin(&args, 60);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    assert_eq!(v["x"]["unit"], "deg");
    assert_eq!(v["y"]["unit"], "deg");
    assert_eq!(v["x"]["values"], serde_json::json!([30.0, 35.0, 40.0]));
    assert_eq!(v["y"]["values"], serde_json::json!([-4.0, -2.0, 0.0, 2.0, 4.0]));
    let rows = v["range_m"].as_array().unwrap();
    assert_eq!(rows.len(), 5, "a row per y value");
    assert!(rows.iter().all(|r| r.as_array().unwrap().len() == 3), "each row a value per x");
    // range_m[j][i] is the CSV's range at (x_i, y_j).
    let csv = std::fs::read_to_string(&csv_path).unwrap();
    for line in csv.lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        let (x, y, r): (f64, f64, f64) = (c[0].parse().unwrap(), c[1].parse().unwrap(), c[2].parse().unwrap());
        let i = ((x - 30.0) / 5.0).round() as usize;
        let j = ((y + 4.0) / 2.0).round() as usize;
        let from_json = rows[j][i].as_f64().unwrap();
        assert!((from_json - r).abs() < 1e-3, "range at x {x}, y {y}: JSON {from_json}, CSV {r}");
    }
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn the_throws_json_names_the_file_it_read_by_its_sha256() {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/throws/workshop.csv");
    let v = json(&["throws", file.to_str().unwrap(), "--format", "json"]);
    assert_eq!(v["meta"]["input"]["path"], file.to_str().unwrap());
    assert_eq!(v["meta"]["input"]["sha256"], sha256sum(&file));
    // The spread whose scatter comes from the throws names them too.
    let args = ["spread", "--from-throws", file.to_str().unwrap(), "--athlete", "Anna Example", "--n", "100"];
    let v = json(&[&args[..], &["--format", "json"]].concat());
    assert_eq!(v["meta"]["input"]["sha256"], sha256sum(&file));
    for key in ["speed_mps", "angle_deg", "attack_deg", "pitch_rate_dps", "height_m"] {
        assert!(v["meta"]["settings"]["sd"][key].is_number(), "sd {key}: {}", v["meta"]["settings"]["sd"]);
    }
    // A command that reads no data file has no input.
    assert!(json(&["fly", "--format", "json"])["meta"].get("input").is_none());
}

#[test]
fn csv_cells_a_spreadsheet_would_run_are_made_inert() {
    use javelin::report::csv_inert;
    for (cell, out) in [
        ("=HYPERLINK(\"http://x\")", "'=HYPERLINK(\"http://x\")"),
        ("+1+2", "'+1+2"),
        ("@SUM(A1)", "'@SUM(A1)"),
        ("-2+3", "'-2+3"),
        ("-cmd|' /C calc'!A0", "'-cmd|' /C calc'!A0"),
        ("\t=1", "'\t=1"),
        ("-inf", "'-inf"),
        ("-3.25", "-3.25"),
        ("-.5", "-.5"),
        ("+1e3", "+1e3"),
        ("Anna Example", "Anna Example"),
        ("", ""),
    ] {
        assert_eq!(csv_inert(cell), out, "{cell:?}");
    }
    // Through the command: athletes and javelins named as formulas come out as text.
    let d = scratch("csv-inert");
    let src =
        std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/throws/workshop.csv"));
    let text =
        src.unwrap().replace("Anna Example", "=HYPERLINK(\"http://evil\";\"x\")").replace("Ben Sample", "@SUM(1+1)");
    let file = d.join("throws.csv");
    std::fs::write(&file, text).unwrap();
    let o = run_javelin(&["throws", file.to_str().unwrap(), "--format", "csv"], 120);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = String::from_utf8_lossy(&o.stdout);
    let mut r = csv::ReaderBuilder::new().has_headers(false).from_reader(csv.as_bytes());
    let cells: Vec<String> =
        r.records().flat_map(|r| r.unwrap().iter().map(String::from).collect::<Vec<_>>()).collect();
    assert!(cells.iter().any(|c| c.starts_with("'=HYPERLINK")), "the formula athlete is text: {csv}");
    assert!(cells.iter().any(|c| c == "'@SUM(1+1)"), "{csv}");
    for c in &cells {
        let first = c.chars().next();
        let number = c.parse::<f64>().is_ok();
        assert!(number || !matches!(first, Some('=' | '+' | '-' | '@')), "a live formula cell: {c:?}");
    }
    std::fs::remove_dir_all(&d).ok();
}
