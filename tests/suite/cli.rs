//! The `javelin` command line as a script would use it.
use crate::common::{fails, fails_usage};
use std::process::{Command, Output};

fn javelin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_javelin")).args(args).output().expect("runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn fly_json_has_the_documented_keys() {
    let o = javelin(&["fly", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for key in [
        "model",
        "release_speed_mps",
        "range_m",
        "first_contact",
        "flight_time_s",
        "landing_theta_deg",
        "landing_gamma_deg",
        "apex_m",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!((v["range_m"].as_f64().unwrap() - 90.614).abs() < 1.5e-3);
    assert_eq!(v["first_contact"], "tip");
}

#[test]
fn negative_values_parse_and_fixed_speed_means_release_speed() {
    let o = javelin(&[
        "fly",
        "--attack",
        "-5",
        "--pitch-rate",
        "-20",
        "--wind",
        "-2",
        "--angle",
        "40",
        "--fixed-speed",
        "--speed",
        "28",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["release"]["attack_deg"], -5.0);
    assert_eq!(v["release"]["wind_mps"], -2.0);
    assert_eq!(v["release_speed_mps"], 28.0);
}

#[test]
fn fly_csv_has_a_header_with_units_and_one_row_per_sample() {
    let o = javelin(&["fly", "--format", "csv", "--model", "aerodyne-ladies-600", "--speed", "25", "--height", "1.7"]);
    assert!(o.status.success());
    let text = stdout(&o);
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert_eq!(header.split(',').count(), 19);
    for col in [
        "t_s",
        "x_m",
        "z_m",
        "theta_deg",
        "q_dps",
        "V_mps",
        "VK_mps",
        "alpha_deg",
        "alpha_K_deg",
        "L_N",
        "D_N",
        "M_Nm",
        "CL",
        "CD",
        "CM",
    ] {
        assert!(header.split(',').any(|h| h == col), "column {col} in {header}");
    }
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert!(rows.len() > 50);
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]), "time increases");
    assert_eq!(rows[0][0], 0.0);
}

#[test]
fn text_summary_reads_well() {
    let o = javelin(&["fly"]);
    let t = stdout(&o);
    for s in ["distance       90.61 m", "tip first", "flight time", "apex"] {
        assert!(t.contains(s), "{s} in {t}");
    }
}

#[test]
fn bad_input_is_a_message_not_a_panic() {
    fails(&["fly", "--speed", "60"], "outside the limits");
    fails_usage(&["fly", "--speed", "fast"], "invalid value 'fast'");
    fails(&["fly", "--height", "0.3", "--angle", "60"], "at or below the ground");
    fails(&["fly", "--model", "nope"], "no javelin model named 'nope'");
    fails(&["fly", "--rho", "-1"], "--rho -1 kg/m^3 is outside 0.5 to 1.6");
    fails_usage(&["map", "--x", "angle:20:50", "--y", "attack:0:10:3"], "expected VAR:FROM:TO:N");
    fails_usage(&["help", "colour"], "unknown variable 'colour'");
}

/// `shot`'s refusals: the screen's words from the library, the flag to use from the command line.
#[test]
fn shot_says_what_a_screen_needs_and_which_flag_gives_it() {
    let out = crate::common::tmp().join(format!("javelin-shot-needs-{}.png", std::process::id()));
    let out = out.to_str().unwrap();
    fails(
        &["shot", "--screen", "design", "--out", out],
        "the design screen needs a javelin computed from a profile, such as women-600 or apollo-men-800-profile \
         (Apollo",
    );
    fails(&["shot", "--screen", "design", "--out", out], "is a table): --model NAME");
    fails(&["shot", "--screen", "throws", "--out", out], "the throws screen needs a throws file: --throws FILE");
    fails(
        &["shot", "--screen", "throws", "--throws", "/nonexistent/t.csv", "--out", out],
        "Throws file: /nonexistent/t.csv",
    );
    fails_usage(&["shot", "--screen", "nosuch", "--out", out], "invalid value 'nosuch' for '--screen <SCREEN>'");
    fails(&["shot", "--screen", "graph", "--graph", "nosuch", "--out", out], "unknown graph 'nosuch'");
    assert!(!std::path::Path::new(out).exists(), "nothing written");
}

#[test]
fn cautions_are_printed_and_the_flight_still_flies() {
    let o = javelin(&["fly", "--wind", "9"]);
    assert!(o.status.success());
    assert!(stderr(&o).contains("caution: Wind Vw = 9 m/s is unusual"));
}

#[test]
fn models_list_show_and_check() {
    let o = javelin(&["models", "list"]);
    let t = stdout(&o);
    for name in ["apollo-men-800", "aerodyne-ladies-600", "old-rules-men-800"] {
        assert!(t.contains(name));
    }
    let o = javelin(&["models", "show", "apollo-men-800"]);
    assert!(stdout(&o).contains("CG from tip          0.99 m"));
    let o = javelin(&["models", "check", "models/apollo-men-800.toml", "models/aerodyne-ladies-600.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).matches(": ok: ").count(), 2);

    let dir = crate::common::tmp().join(format!("javelin-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    let text = std::fs::read_to_string("models/apollo-men-800.toml").unwrap().replace("mass_kg = 0.8", "mass_kg = -1");
    std::fs::write(&bad, text).unwrap();
    let o = javelin(&["models", "check", "models/apollo-men-800.toml", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("bad.toml:13: javelin.mass_kg: -1 kg is not plausible for a javelin: expected 0.1 to 5 kg"),
        "{e}"
    );
    assert!(e.contains("1 of 2 model files are invalid"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn optimise_json_and_map_csv() {
    let o = javelin(&["optimise", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for k in ["angle_deg", "attack_deg", "pitch_rate_dps", "range_m"] {
        assert!(v["optimum"][k].is_number() && v["input"][k].is_number(), "{k}");
    }
    assert!(v["evaluations"].as_u64().unwrap() <= 300);
    assert!(v["optimum"]["range_m"].as_f64() > v["input"]["range_m"].as_f64());
    assert_eq!(v["sensitivity"]["input"].as_array().unwrap().len(), 6);

    let o = javelin(&["optimise", "--hold", "pitch-rate", "--valid-only"]);
    assert!(o.status.success());
    assert!(stdout(&o).contains("q(0)       deg/s       0.00       0.00"));

    let o = javelin(&["map", "--x", "angle:25:45:5", "--y", "attack:-5:10:4"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t = stdout(&o);
    assert_eq!(t.lines().count(), 1 + 20);
    assert!(t.starts_with("angle_deg,attack_deg,range_m,first_contact"));
    assert!(stderr(&o).contains("best on the grid"));
}

#[test]
fn help_prints_every_input_and_the_presets() {
    let t = stdout(&javelin(&["help"]));
    for s in ["Nominal speed VN", "Release angle psi(0)", "Pitch rate q(0)", "Wind Vw", "Elite man", "Windy day"] {
        assert!(t.contains(s), "{s}");
    }
    let t = stdout(&javelin(&["help", "pitch-rate"]));
    assert!(t.contains("limits -1000 to 1000 deg/s"));
}

/// The map's CSV writes each range as `{:.4}` would, each q(0) as `{:.3}`, and the axes' values as the JSON
/// gives them: the same map as CSV and JSON, cell by cell (the CSV's cells are written without the CSV
/// writer, for speed).
#[test]
fn the_maps_csv_cells_are_its_json_numbers_as_written_with_four_decimals() {
    let dir = std::env::temp_dir().join(format!("javelin-map-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("map.json");
    for (args, q) in [
        (vec!["--x", "angle:-10:80:12", "--y", "speed:5:40:9", "--wind", "-12"], false),
        (vec!["--x", "angle:20:50:7", "--y", "attack:-10:20:4", "--optimise-pitch-rate"], true),
    ] {
        let csv = javelin(&[&["map"][..], &args].concat());
        assert!(csv.status.success(), "{}", stderr(&csv));
        std::fs::remove_file(&json).ok();
        let o = javelin(&[&["map"][..], &args, &["--out", json.to_str().unwrap()]].concat());
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let (xs, ys) = (v["x"]["values"].as_array().unwrap(), v["y"]["values"].as_array().unwrap());
        let text = stdout(&csv);
        let mut lines = text.lines().skip(1);
        for (j, y) in ys.iter().enumerate() {
            for (i, x) in xs.iter().enumerate() {
                let cells: Vec<&str> = lines.next().unwrap().split(',').collect();
                assert_eq!(cells[0].parse::<f64>().unwrap(), x.as_f64().unwrap());
                assert_eq!(cells[1].parse::<f64>().unwrap(), y.as_f64().unwrap());
                let range = &v["range_m"][j][i];
                assert_eq!(cells[2], range.as_f64().map_or(String::new(), |r| format!("{r:.4}")), "({i}, {j})");
                assert_eq!(cells[3], v["first_contact"][j][i].as_str().unwrap_or(""));
                if q {
                    assert_eq!(cells[4], format!("{:.3}", v["pitch_rate_dps"][j][i].as_f64().unwrap()));
                }
            }
        }
        assert!(lines.next().is_none());
    }
    std::fs::remove_dir_all(&dir).ok();
}
